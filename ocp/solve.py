"""Config -> compiled NLP -> Ipopt -> :class:`Result` (an immutable record with a status)."""
from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import casadi as ca
import numpy as np

from .assembly import nlp_functions
from .codegen import CodegenUnavailable
from .collocation import scheme
from .config import Config
from .dae import build_dae
from .errors import OcpError, SolveFailed
from .model import Model, compile_model
from .options import effective, nlpsol_options, seal
from .scaling import Scaling, make_scaling, scale_problem
from .signals import stopping
from .transcription import NLP, resolve_controls, transcribe

if TYPE_CHECKING:  # the analysis modules load after the solve, when a result is built
    from .analysis import Checks, Trajectory
    from .forces import ForceReport
    from .pmp import PMPReport

STATUS_WORDS = {
    "Solve_Succeeded": "optimal",
    "Solved_To_Acceptable_Level": "acceptable",
    "Infeasible_Problem_Detected": "infeasible",
    "Maximum_Iterations_Exceeded": "iteration_limit",
    "Maximum_WallTime_Exceeded": "wall_time_limit",
    "Maximum_CpuTime_Exceeded": "cpu_time_limit",
    "Restoration_Failed": "restoration_failed",
    "Invalid_Number_Detected": "invalid_number",
    "Search_Direction_Becomes_Too_Small": "search_direction_too_small",
    "Diverging_Iterates": "diverging",
    "User_Requested_Stop": "interrupted",
    "Error_In_Step_Computation": "step_computation_error",
    "Not_Enough_Degrees_Of_Freedom": "too_few_degrees_of_freedom",
}


@dataclass(frozen=True)
class Compiled:
    """Every artefact of the pipeline up to the NLP, with the time it took to build."""
    config: Config
    model: Model
    nlp: NLP
    build_time_s: float


@dataclass(frozen=True)
class Result:
    """Outcome of one solve: status words, cost in the problem's own sense, trajectories, checks."""
    problem: str
    status: str
    ipopt_status: str
    success: bool
    cost: float
    tf: float
    iterations: int
    build_time_s: float
    solve_time_s: float
    trajectory: Trajectory
    checks: Checks
    lam: np.ndarray                         # holonomic multipliers at the nodes (c, N + 1)
    forces: ForceReport | None              # constraint and joint forces (mechanics only)
    outputs: dict                           # output name -> values at the nodes
    pmp: PMPReport | None                   # Pontryagin certificate (None if it failed)
    w: np.ndarray = field(repr=False)
    lam_g: np.ndarray = field(repr=False)
    lam_x: np.ndarray = field(repr=False)
    compiled: Compiled = field(repr=False)
    history: dict = field(default_factory=dict, repr=False)   # Ipopt per-iteration statistics
    timing: dict = field(default_factory=dict)   # derivatives used, evaluation / Ipopt split
    warm_start: str | None = None                # None, "same mesh" or "interpolated"
    mesh_refinement: dict | None = None          # ocp.mesh.MeshRefinement.summary()
    analysis_errors: tuple = ()                  # ({"step", "error"}, ...) of failed reports

    @property
    def message(self) -> str:
        return ("solved to optimality" if self.status == "optimal"
                else f"solve did not converge: {self.status} (Ipopt: {self.ipopt_status})")

    def summary(self) -> dict:
        """The record written to summary.json."""
        cfg = self.compiled.config
        c = self.checks
        out = {
            "problem": self.problem, "status": self.status, "ipopt_status": self.ipopt_status,
            "success": self.success, "cost": self.cost, "tf": self.tf,
            "iterations": self.iterations, "build_time_s": self.build_time_s,
            "solve_time_s": self.solve_time_s,
            "timing": {k: v for k, v in self.timing.items() if k != "ipopt_options"},
            "ipopt_options": self._ipopt_options(),
            "warm_start": self.warm_start, "mesh_refinement": self.mesh_refinement,
            "max_defect": c.max_defect,
            "max_constraint_violation": c.max_constraint_violation,
            "max_bound_violation": c.max_bound_violation,
            "max_reintegration_error": c.max_reintegration_error,
            "transcription": {"method": cfg.transcription.method,
                              "intervals": int(self.compiled.nlp.N),
                              "controls": self.compiled.nlp.controls}
            | ({"degree": cfg.transcription.degree}
               if cfg.transcription.method == "radau" else {}),
            "config": cfg.file, "problem_file": cfg.problem.file,
            "overrides": list(cfg.overrides),
            "variables": self._variables(),
            "analysis_errors": list(self.analysis_errors),
        }
        if self.compiled.nlp.dae.nc:
            out["holonomic"] = {
                "constraints": list(self.compiled.model.mech.constraint_names),
                "method": cfg.constraints.method,
                "enforce": cfg.constraints.enforce, "alpha": cfg.constraints.alpha,
                "beta": cfg.constraints.beta,
                "max_phi_nodes": c.max_phi_nodes, "max_jc_qd_nodes": c.max_phid_nodes,
                "max_phi_resampled": c.max_phi_resampled,
                "max_jc_qd_resampled": c.max_phid_resampled,
            }
        if self.forces is not None:
            f = self.forces
            out["mechanics"] = {
                "energy_balance": {"work_of_inputs": f.work, "delta_energy": f.delta_energy,
                                   "gross_work": f.gross_work},
                "applied_force_split": {"max_tangent": float(f.applied_tangent.max()),
                                        "max_normal": float(f.applied_normal.max())},
                "joint_forces": {
                    name: {"max_magnitude": float(np.linalg.norm(F, axis=0).max()),
                           "initial": F[:, 0].tolist(), "final": F[:, -1].tolist()}
                    for name, F in f.joints.items()}}
        if self.pmp is not None:
            out["pmp"] = self.pmp.checks
            out["pmp_warnings"] = list(self.pmp.warnings)
            out["arcs"] = {k: {kk: vv for kk, vv in v.items()} for k, v in self.pmp.arcs.items()}
            for v in out["arcs"].values():
                for a in v["arcs"]:
                    a.pop("nodes", None)
        if self.outputs:
            out["outputs"] = {k: {"initial": float(v[0]), "final": float(v[-1]),
                                  "min": float(v.min()), "max": float(v.max())}
                              for k, v in self.outputs.items()}
        if cfg.expect is not None:
            e = cfg.expect
            out["expect"] = {"cost": e.cost, "rtol": e.rtol, "atol": e.atol, "source": e.source,
                             "relative_error": abs(self.cost - e.cost) / max(abs(e.cost), 1e-300)}
        return out

    def _ipopt_options(self) -> dict:
        """The options Ipopt was given; the log file, which lives in the results directory,
        by its name there (it was written into the bundle's staging directory)."""
        opts = dict(self.timing.get("ipopt_options", {}))
        if "output_file" in opts:
            opts["output_file"] = Path(opts["output_file"]).name
        return opts

    def _variables(self) -> dict:
        """Names, units and bounds of the states and controls (for plots and readers)."""
        m = self.compiled.model
        fin = lambda v: float(v) if np.isfinite(v) else None  # noqa: E731
        return {"time_unit": m.units.get("t", "s"),
                "states": [{"name": n, "unit": m.units.get(n, ""), "bounds": [fin(a), fin(b)]}
                           for n, a, b in zip(m.state_names, m.x_lb, m.x_ub)],
                "controls": [{"name": n, "unit": m.units.get(n, ""), "bounds": [fin(a), fin(b)]}
                             for n, a, b in zip(m.control_names, m.u_lb, m.u_ub)]}

    def _body_points(self) -> dict:
        """Bodies form: world points of each body (origin, then its markers) at the nodes,
        'body/<name>' of shape (2, points, N + 1), and the ground markers (for drawings)."""
        mech = self.compiled.model.mech
        kin = getattr(mech, "kinematics", None)
        if kin is None:
            return {}
        out, x = {}, self.trajectory.x
        for b in kin.spec.bodies:
            names = ["origin"] + [mname for mname, _ in b.markers]
            P = ca.vertcat(*[kin.marker(b.name, n) for n in names])
            vals = np.array(ca.Function("pts", [kin.q], [P]).map(x.shape[1])(x[:mech.n]))
            out[f"body/{b.name}"] = vals.reshape(len(names), 2, -1).transpose(1, 0, 2)
        ground = [kin.local[("ground", n)] for n, _ in kin.spec.ground_markers]
        out["ground/markers"] = np.array(ground).T if ground else np.zeros((2, 0))
        return out

    def essential_arrays(self) -> dict:
        """The arrays no report can fail to give: t, the states and controls at the nodes and
        stages, the raw NLP vectors (enough for plots of the variables and a warm start)."""
        m, tr = self.compiled.model, self.trajectory
        out = {"t": tr.t}
        for i, n in enumerate(m.state_names):
            out[n] = tr.x[i]
        for i, n in enumerate(m.control_names):
            out[n] = tr.u[i]
        out["stage/t"], out["stage/x"], out["stage/u"] = tr.t_stage, tr.X, tr.U
        out["nlp/w"], out["nlp/lam_g"], out["nlp/lam_x"] = self.w, self.lam_g, self.lam_x
        return out

    def solution_arrays(self) -> dict:
        """Arrays written to solution.npz: the essential ones, the constraint multipliers,
        forces, outputs, drawings, references, invariants, costates and Ipopt's history."""
        m, tr = self.compiled.model, self.trajectory
        out = self.essential_arrays()
        if m.mech is not None:
            for i, n in enumerate(m.mech.constraint_names):
                out[f"lam_{n}"] = self.lam[i]
        if self.forces is not None:
            out["mechanics/generalized_constraint_force"] = self.forces.generalized
            out["mechanics/applied_tangent"] = self.forces.F_t
            out["mechanics/applied_normal"] = self.forces.F_n
            for name, F in self.forces.joints.items():
                out[f"force/{name}"] = F
        for name, v in self.outputs.items():
            out[f"output/{name}"] = v
        out.update(self._body_points())
        for kind, name, fn in self.compiled.model.reference:   # analytic solution, nodes
            out[f"reference/{kind}/{name}"] = np.array(
                fn.map(tr.t.size)(tr.t.reshape(1, -1), tr.tf)).ravel()
        for k, v in self.checks.drift.items():   # |Phi|, |Jc qd| at the nodes and fine grid
            out[f"invariants/{k}"] = v
        if self.pmp is not None:
            for i, n in enumerate(m.state_names):
                out[f"costate/{n}"] = self.pmp.costates.lam[i]
            for i, n in enumerate(m.control_names):
                out[f"switching/{n}"] = self.pmp.sigma[i]
            out["pmp/hamiltonian"] = self.pmp.hamiltonian
        for k in ("obj", "inf_pr", "inf_du", "mu"):
            if k in self.history:
                out[f"ipopt/{k}"] = self.history[k]
        return out


def model_warnings(nlp: NLP) -> list[str]:
    """Checks at the initial guess (projected onto the invariants), before Ipopt starts:
    a mass matrix that is not positive definite, constraints that are not independent
    (rank Jc < c), an initial configuration far from Phi = 0 after the projection."""
    m = nlp.dae.model.mech
    if m is None:
        return []
    x = nlp.w0[nlp.w_index["x"]]
    q = x[:m.n]
    K = q.shape[1]
    out = []
    Ms = np.array(ca.Function("M", [m.q], [m.M]).map(K)(q)).reshape(m.n, m.n, K, order="F")
    eig = np.linalg.eigvalsh(np.transpose(Ms, (2, 0, 1))).min(axis=1)
    if (eig <= 0).any():
        out.append(f"the mass matrix is not positive definite at {int((eig <= 0).sum())} of "
                   f"{K} guessed nodes (smallest eigenvalue {eig.min():.3g})")
    if m.c:
        f = ca.Function("PJ", [m.q], [m.Phi, m.Jc]).map(K)
        Phi, Jc = (np.array(a) for a in f(q))
        J = np.transpose(Jc.reshape(m.c, m.n, K, order="F"), (2, 0, 1))
        ranks = np.linalg.matrix_rank(J, tol=1e-9)
        if (ranks < m.c).any():
            out.append(f"the holonomic constraints are not independent at "
                       f"{int((ranks < m.c).sum())} guessed nodes (rank Jc < c = {m.c})")
        if np.abs(Phi).max() > 5e-2:   # (the projected guess is clipped to the bounds)
            out.append(f"the guess stays {np.abs(Phi).max():.2e} from Phi = 0 after projection: "
                       "check the guesses of the dependent coordinates")
    return out


def compile_config(config: Config, mesh=None, dae=None) -> Compiled:
    """YAML spec -> Model -> DAE -> collocation NLP (timed); ``mesh`` (node fractions)
    replaces the uniform mesh, ``dae`` reuses an already built model and DAE."""
    start = time.perf_counter()
    if dae is None:
        dae = build_dae(compile_model(config.problem), config.constraints)
    model = dae.model
    tr = config.transcription
    sc, controls = scheme(tr.method, tr.degree), resolve_controls(dae, tr.controls)
    from .limits import check_config   # refuse a mesh too large for this machine, unbuilt
    check_config(config, dae, sc, controls, tr.intervals if mesh is None else len(mesh) - 1)
    nlp = transcribe(dae, sc, tr.intervals, controls, mesh=mesh)
    return Compiled(config, model, nlp, time.perf_counter() - start)


def ipopt_options(config: Config, quiet: bool, log=None) -> dict:
    """nlpsol options: the config's (allow-listed) Ipopt options over the project defaults,
    never an options file; ``log``: a path for Ipopt's full log (ocp.options.nlpsol_options)."""
    return nlpsol_options(config.ipopt, config.max_wall_time, quiet,
                          config.ipopt_log if log is None else log)


def solve(config: Config, quiet: bool = False, strict: bool = False,
          verbose: bool = False, warm_start_from=None) -> Result:
    """Compile ``config``, solve with Ipopt, and check the answer. ``strict`` raises on failure.
    Progress lines go to stderr unless ``quiet``; ``verbose`` shows Ipopt's own log instead.
    ``warm_start_from``: a results directory whose solution starts the solve (ocp.warmstart)."""
    if config.mesh_refinement is not None and warm_start_from is None:
        import dataclasses

        from .mesh import refine_mesh
        mr = refine_mesh(config, config.mesh_refinement["tolerance"],
                         config.mesh_refinement["max_iterations"],
                         config.mesh_refinement["max_intervals"], quiet)
        result = dataclasses.replace(mr.result, mesh_refinement=mr.summary())
        if strict and not result.success:
            raise SolveFailed(result.message)
        return result
    comp = compile_config(config)
    nlp = comp.nlp
    w0, warm = nlp.w0, None
    if warm_start_from is not None:
        from .warmstart import warm_start
        warm = warm_start(nlp, warm_start_from)
        w0 = warm.w0
    else:
        for w in model_warnings(nlp):
            if not quiet:
                print(f"ocp: warning: {w}", file=sys.stderr)
    result = solve_nlp(comp, w0, nlp.lbx, nlp.ubx, quiet, verbose, warm)
    if strict and not result.success:
        raise SolveFailed(result.message)
    return result


def make_solver(nlp: NLP, config: Config, opts: dict, scaling: Scaling,
                log=None) -> tuple[ca.Function, dict]:
    """Ipopt (nlpsol) over the NLP in the scaled variables (call it with
    ``scaling.solver_inputs``), with the config's derivatives, and the record of how they were
    made. ``opts`` are nlpsol options (:func:`ipopt_options`); ``log`` hears of a compilation.
    The record's ``ipopt_options`` are the Ipopt options passed (:func:`ocp.options.effective`)."""
    opts = {**opts, "ipopt": seal(opts.get("ipopt", {}))}   # never read ./ipopt.opt
    try:
        problem, derivative_opts, derivatives = nlp_functions(nlp, config.derivatives,
                                                              config.codegen, log)
    except CodegenUnavailable as exc:
        raise OcpError(f"solver.codegen is on but {exc}", file=config.file,
                       key="solver.codegen") from None
    problem, derivative_opts = scale_problem(problem, derivative_opts, scaling)
    try:
        solver = ca.nlpsol("ocp", "ipopt", problem, {**opts, **derivative_opts})
    except RuntimeError as exc:  # an unknown or mistyped Ipopt option
        detail = str(exc).strip().splitlines()[-1][:200]
        raise OcpError(f"Ipopt rejected the options {config.ipopt}: {detail}",
                       file=config.file, key="solver.ipopt") from None
    return solver, {**derivatives, "scaling": "none" if scaling.identity else "bounds",
                    "ipopt_options": effective(opts)}


def solve_nlp(comp: Compiled, w0, lbx, ubx, quiet: bool = False,
              verbose: bool = False, warm=None) -> Result:
    """Solve a compiled NLP from the guess w0 within the bounds [lbx, ubx]; check the answer.
    ``warm`` (an ocp.warmstart.WarmStart) adds its multipliers and Ipopt's warm-start options."""
    nlp, config = comp.nlp, comp.config
    start = time.perf_counter()
    opts = ipopt_options(config, quiet or not verbose)
    duals = {}
    if warm is not None:   # the config's own Ipopt options still win
        from .warmstart import IPOPT_PRIMAL_WARM, IPOPT_WARM
        if warm.lam_g0 is not None:
            opts["ipopt"] = {**IPOPT_WARM, **opts["ipopt"]}
            duals = {"lam_g0": warm.lam_g0, "lam_x0": warm.lam_x0}
        else:
            opts["ipopt"] = {**IPOPT_PRIMAL_WARM, **opts["ipopt"]}
    from .progress import Progress
    scaling = make_scaling(nlp, config.scaling)
    progress = Progress(nlp.w0.size, nlp.lbg.size, nlp.lbg, nlp.ubg, comp.model.sense,
                        quiet=quiet or verbose, g_scale=scaling.S)
    opts["iteration_callback"] = progress
    solver, derivatives = make_solver(
        nlp, config, opts, scaling,
        None if quiet else lambda msg: print(f"ocp: {msg}", file=sys.stderr, flush=True))
    comp = Compiled(comp.config, comp.model, nlp, comp.build_time_s + time.perf_counter() - start)
    start = time.perf_counter()
    with stopping(progress):   # a signal stops Ipopt at its next iteration, iterate kept
        sol = scaling.solution(solver(**scaling.solver_inputs(w0, lbx, ubx, nlp.lbg, nlp.ubg,
                                                              **duals)))
    solve_time = time.perf_counter() - start
    progress.close()
    stats = solver.stats()
    ipopt_status = str(stats.get("return_status", "unknown"))
    if ipopt_status == "Invalid_Option":   # a value Ipopt refuses at solve time
        raise OcpError(f"Ipopt refused an option value in {config.ipopt} (Invalid_Option), "
                       "e.g. a linear_solver this Ipopt build lacks (the bundled one has "
                       "mumps and spral)", file=config.file, key="solver.ipopt")
    status = STATUS_WORDS.get(ipopt_status, ipopt_status.lower())
    if progress.stop_requested is not None:
        status = f"interrupted ({progress.stop_requested})"
    w = np.array(sol["x"]).ravel()
    lam_g, lam_x = np.array(sol["lam_g"]).ravel(), np.array(sol["lam_x"]).ravel()
    return _result(comp, w, lam_g, lam_x, float(sol["f"]) * comp.model.sense, stats, status,
                   ipopt_status, solve_time, derivatives, warm)


def _result(comp: Compiled, w, lam_g, lam_x, cost, stats, status, ipopt_status, solve_time,
            derivatives, warm) -> Result:
    """The Result of a finished Ipopt run. Every post-solve step (checks, multipliers, forces,
    outputs, the Pontryagin certificate) runs guarded: one that fails is recorded in
    ``analysis_errors`` with its exception, and the iterate is never lost to it."""
    from .analysis import Checks, checks, evaluate_outputs, extract, multipliers_at_nodes
    from .forces import force_report
    from .pmp import pmp_report
    nlp, m = comp.nlp, comp.model
    errors: list[dict] = []

    def attempt(step: str, fn, fallback):
        try:
            with np.errstate(all="ignore"):
                return fn()
        except Exception as exc:   # noqa: BLE001 -- any failure of a report, recorded
            errors.append({"step": step, "error": f"{type(exc).__name__}: {exc}"[:400]})
            return fallback

    tr = extract(nlp, w)
    return Result(
        problem=m.name, status=status, ipopt_status=ipopt_status,
        success=bool(stats.get("success", False)) and status in ("optimal", "acceptable"),
        cost=cost, tf=tr.tf, iterations=int(stats.get("iter_count", -1)),
        build_time_s=comp.build_time_s, solve_time_s=solve_time, trajectory=tr,
        checks=attempt("checks", lambda: checks(nlp, w, tr), Checks.unavailable()),
        lam=attempt("multipliers", lambda: multipliers_at_nodes(nlp, tr),
                    np.full((nlp.dae.nc, tr.t.size), np.nan)),
        forces=attempt("forces", lambda: force_report(nlp.dae, tr, nlp.scheme.b), None)
        if m.mech is not None else None,
        outputs=attempt("outputs", lambda: evaluate_outputs(nlp, tr), {}),
        pmp=attempt("pmp", lambda: pmp_report(nlp, tr, w, lam_g, lam_x), None),
        w=w, lam_g=lam_g, lam_x=lam_x, compiled=comp,
        history={k: np.asarray(v, dtype=float) for k, v in stats.get("iterations", {}).items()},
        timing=_timing(stats, solve_time, derivatives),
        warm_start=None if warm is None else warm.source, analysis_errors=tuple(errors))


def _timing(stats: dict, solve_time: float, derivatives: dict) -> dict:
    """How the derivatives were made, and the solve time split into CasADi function
    evaluations (per function) and Ipopt itself."""
    evals = {k[len("t_wall_"):]: float(v) for k, v in stats.items()
             if k.startswith("t_wall_nlp_") and v}
    total = sum(evals.values())
    return {**derivatives, "evaluation_s": total, "ipopt_s": max(0.0, solve_time - total),
            "evaluation_fraction": total / solve_time if solve_time > 0 else 0.0,
            "evaluations": evals}
