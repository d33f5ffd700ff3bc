"""The Ipopt options a solve config may set (``solver.ipopt``): an allow-list, typed and ranged.

Ipopt options can reach the file system (``output_file`` truncates any file,
``option_file_name`` reads one, an ``ipopt.opt`` in the working directory is obeyed silently)
and take values that are never meant (an integer that wraps at 2**31, a NaN tolerance). So a
config may set only the numerical options below, each checked here with the file, line and
key of the value; the ones that touch files are refused with the reason, and
``option_file_name`` is always "" (no ``ipopt.opt`` is read). :func:`nlpsol_options` builds
the options actually passed, which :func:`effective` records for summary.json.

The table is Ipopt 3.14's own option documentation (``print_options_documentation``, as
bundled with CasADi 3.6+), less the HSL and Pardiso solvers the bundled build lacks and the
options listed in :data:`REFUSED`. ``real`` values must be finite; ``int`` values must be at
most 2**31 - 1 (Ipopt's integers are 32-bit); a ``yes|no`` option also takes a YAML boolean.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..errors import did_you_mean
from .yamlio import View

INT_MAX = 2**31 - 1

TABLE = """
# Termination
tol, s_max, max_wall_time, max_cpu_time, dual_inf_tol, constr_viol_tol, compl_inf_tol = real >0
acceptable_tol, acceptable_dual_inf_tol, acceptable_constr_viol_tol = real >0
acceptable_compl_inf_tol, diverging_iterates_tol = real >0
max_iter, acceptable_iter = int >=0
acceptable_obj_change_tol, mu_target = real >=0
# Output
print_level = int >=0 <=12
print_timing_statistics, print_info_string = yes|no
inf_pr_output = internal|original
print_frequency_iter = int >=1
print_frequency_time = real >=0
# NLP
fixed_variable_treatment = make_parameter|make_parameter_nodual|make_constraint|relax_bounds
dependency_detector = none|mumps
dependency_detection_with_rhs, honor_original_bounds, check_derivatives_for_naninf = yes|no
jacobian_approximation, gradient_approximation = exact|finite-difference-values
findiff_perturbation = real >0
kappa_d, bound_relax_factor = real >=0
# NLP Scaling
nlp_scaling_method = none|gradient-based
obj_scaling_factor, nlp_scaling_max_gradient = real >0
nlp_scaling_obj_target_gradient, nlp_scaling_constr_target_gradient = real >=0
nlp_scaling_min_value = real >=0
# Initialization
bound_push, slack_bound_push, bound_mult_init_val = real >0
bound_frac, slack_bound_frac = real >0 <=0.5
constr_mult_init_max = real >=0
bound_mult_init_method = constant|mu-based
least_square_init_primal, least_square_init_duals = no|yes
# Warm Start
warm_start_init_point = no|yes
warm_start_bound_push, warm_start_slack_bound_push, warm_start_mult_bound_push = real >0
warm_start_bound_frac, warm_start_slack_bound_frac = real >0 <=0.5
warm_start_mult_init_max, warm_start_target_mu = real
# Miscellaneous
timing_statistics = yes|no
# Barrier Parameter Update
mu_max_fact, mu_max, mu_min, filter_max_margin, adaptive_mu_monotone_init_factor = real >0
mu_init, barrier_tol_factor, sigma_max = real >0
adaptive_mu_globalization = kkt-error|obj-constr-filter|never-monotone-mode
adaptive_mu_kkterror_red_iters, quality_function_max_section_steps = int >=0
adaptive_mu_kkterror_red_fact, filter_margin_fact, mu_linear_decrease_factor = real >0 <1
tau_min = real >0 <1
adaptive_mu_kkt_norm_type, quality_function_norm_type = 1-norm|2-norm-squared|max-norm|2-norm
mu_strategy = monotone|adaptive
mu_oracle = probing|loqo|quality-function
fixed_mu_oracle = probing|loqo|quality-function|average_compl
mu_superlinear_decrease_power = real >1 <2
sigma_min = real >=0
quality_function_centrality = none|log|reciprocal|cubed-reciprocal|cubic
quality_function_section_sigma_tol, quality_function_section_qf_tol = real >=0 <1
# Line Search
line_search_method = filter|cg-penalty|penalty
alpha_red_factor, gamma_phi, gamma_theta, alpha_min_frac, rho = real >0 <1
accept_every_trial_step, skip_corr_if_neg_curv, skip_corr_in_monotone_mode = yes|no
accept_after_max_steps = int >=-1
alpha_for_y = primal|bound-mult|min|max|full|min-dual-infeas|safer-min-dual-infeas|
    primal-and-full|dual-and-full|acceptor
alpha_for_y_tol, tiny_step_tol, tiny_step_y_tol, slack_move = real >=0
watchdog_shortened_iter_trigger, max_soc, max_filter_resets = int >=0
watchdog_trial_iter_max, filter_reset_trigger = int >=1
theta_max_fact, theta_min_fact, delta, kappa_soc, corrector_compl_avrg_red_fact = real >0
nu_init, nu_inc, kappa_sigma, recalc_y_feas_tol = real >0
eta_phi = real >0 <0.5
s_phi, s_theta, obj_max_inc = real >1
corrector_type = none|affine|primal-dual
soc_method = int >=0 <=1
recalc_y = no|yes
# Linear Solver
linear_solver = mumps|spral
linear_system_scaling = none|slack-based
linear_scaling_on_demand = yes|no
# Step Calculation
mehrotra_algorithm, fast_step_computation, neg_curv_test_reg, perturb_always_cd = yes|no
min_refinement_steps, max_refinement_steps = int >=0
residual_ratio_max, residual_ratio_singular, residual_improvement_factor = real >0
max_hessian_perturbation, first_hessian_perturbation = real >0
neg_curv_test_tol, min_hessian_perturbation, jacobian_regularization_value = real >=0
jacobian_regularization_exponent = real >=0
perturb_inc_fact_first, perturb_inc_fact = real >1
perturb_dec_fact = real >0 <1
# Restoration Phase
expect_infeasible_problem, start_with_resto = yes|no
expect_infeasible_problem_ctol, soft_resto_pderror_reduction_factor = real >=0
resto_proximity_weight, bound_mult_reset_threshold, constr_mult_reset_threshold = real >=0
resto_failure_feasibility_threshold = real >=0
expect_infeasible_problem_ytol, resto_penalty_parameter = real >0
max_soft_resto_iters, max_resto_iter = int >=0
required_infeasibility_reduction = real >=0 <1
# Hessian Approximation
limited_memory_aug_solver = sherman-morrison|extended
limited_memory_max_history = int >=0
limited_memory_update_type = bfgs|sr1
limited_memory_initialization = scalar1|scalar2|scalar3|scalar4|constant
limited_memory_init_val, limited_memory_init_val_max, limited_memory_init_val_min = real >0
limited_memory_max_skipping = int >=1
hessian_approximation = exact|limited-memory
hessian_approximation_space = nonlinear-variables|all-variables
# Derivative Checker
derivative_test = none|first-order|second-order|only-second-order
derivative_test_first_index = int >=-2
derivative_test_perturbation, derivative_test_tol = real >0
derivative_test_print_all = yes|no
point_perturbation_radius = real >=0
# SPRAL Linear Solver
spral_cpu_block_size, spral_nemin = int >=1
spral_gpu_perf_coeff, spral_small, spral_small_subtree_threshold = real >0
spral_ignore_numa = no|yes
spral_max_load_inbalance = real >1
spral_min_gpu_work = real >=0
spral_order = metis|matching
spral_pivot_method = aggressive|block|threshold
spral_print_level = int >=-1
spral_scaling = none|mc64|auction|matching|ruiz|dynamic
spral_scaling_1, spral_scaling_2, spral_scaling_3 = none|mc64|auction|matching|ruiz
spral_switch_1, spral_switch_2, spral_switch_3 = never|at_start|at_start_reuse|on_demand|
    on_demand_reuse|high_delay|high_delay_reuse|od_hd|od_hd_reuse
spral_u, spral_umax = real >0 <=0.5
spral_use_gpu = yes|no
# Mumps Linear Solver
mumps_print_level, mumps_mem_percent = int >=0
mumps_pivtol, mumps_pivtolmax = real >=0 <=1
mumps_permuting_scaling, mumps_pivot_order = int >=0 <=7
mumps_scaling = int >=-2 <=77
mumps_dep_tol = real
"""

_FILES = "names a file Ipopt would read or write, and a config never touches the file system"
_CLAIM = "asserts a structure of the NLP that ocp builds itself; a wrong claim gives wrong answers"
REFUSED = {
    "output_file": _FILES + " (use ocp solve --ipopt-log: DIR/ipopt.log in the results)",
    "file_print_level": "sets the detail of the Ipopt log file, which only ocp opens",
    "file_append": "appends to the Ipopt log file, which only ocp opens",
    "option_file_name": _FILES + " (ocp always sets it to '', so no ipopt.opt is read)",
    "hsllib": "loads a shared library from a path",
    "pardisolib": "loads a shared library from a path",
    "print_options_documentation": "prints Ipopt's manual instead of solving",
    "print_options_mode": "formats Ipopt's manual",
    "print_advanced_options": "prints Ipopt's manual",
    "print_user_options": "summary.json records the options passed to Ipopt ('ipopt_options')",
    "skip_finalize_solution_call": "ocp needs the solution Ipopt finalises",
    "nlp_lower_bound_inf": "ocp passes infinite bounds as inf",
    "nlp_upper_bound_inf": "ocp passes infinite bounds as inf",
    "num_linear_variables": _CLAIM, "grad_f_constant": _CLAIM, "jac_c_constant": _CLAIM,
    "jac_d_constant": _CLAIM, "hessian_constant": _CLAIM,
    "replace_bounds": "changes the bound multipliers that ocp's checks read",
    "warm_start_same_structure": "needs a re-solve inside one Ipopt instance; use --warm-start",
    "warm_start_entire_iterate": "needs a warm-start iterate CasADi does not provide; use "
                                 "--warm-start",
}
"""Ipopt options that a config may not set, with the reason given in the error."""

NO_BUILD = ("ma27_", "ma57_", "ma77_", "ma86_", "ma97_", "pardiso_")

DEFAULTS = {"tol": 1e-8, "max_iter": 3000, "sb": "yes",
            # MUMPS pivot threshold, by measurement (benchmarks/RESULTS.md): Ipopt's 1e-6
            # lets iterative refinement fail on long meshes, and each failure costs another
            # factorisation (golf swing, 400 intervals: 456 -> 159 iterations)
            "mumps_pivtol": 1e-4}
"""The project's Ipopt defaults (``print_level`` is 5, or 0 when quiet)."""


@dataclass(frozen=True)
class Option:
    """One allowed Ipopt option: ``int``, ``real`` or a choice of words, with its range."""
    name: str
    kind: str                       # "int" | "real" | "choice"
    bounds: tuple = ()              # ((">=" | ">" | "<=" | "<", number), ...)
    choices: tuple = ()
    section: str = ""

    @property
    def yes_no(self) -> bool:
        return set(self.choices) == {"yes", "no"}

    def read(self, v: View):
        """The validated value at ``v`` (a located :class:`OcpError` if it is not)."""
        if self.kind == "choice":
            if self.yes_no and isinstance(v.value, bool):   # YAML reads yes/no as booleans
                return "yes" if v.value else "no"
            return v.text(self.choices)
        limits = {">=": "minimum", "<=": "maximum", ">": "above", "<": "below"}
        kw = {limits[op]: x for op, x in self.bounds}
        if self.kind == "real":
            return v.number(**kw)
        lo, hi = kw.get("minimum", -INT_MAX), min(kw.get("maximum", INT_MAX), INT_MAX)
        return v.integer(lo, hi)

    def describe(self) -> str:
        """The type and range in words, as the documentation table shows them."""
        if self.kind == "choice":
            return "yes/no" if self.yes_no else " / ".join(self.choices)
        rng = ", ".join(f"{op} {x:g}" for op, x in self.bounds)
        return self.kind + (f" {rng}" if rng else "")

    def json_schema(self) -> dict:
        """The value's JSON Schema (draft 2020-12)."""
        if self.kind == "choice":
            return {"enum": [*self.choices, True, False] if self.yes_no else list(self.choices)}
        keys = {">=": "minimum", "<=": "maximum", ">": "exclusiveMinimum", "<": "exclusiveMaximum"}
        out = {"type": "integer" if self.kind == "int" else "number"}
        out.update({keys[op]: x for op, x in self.bounds})
        if self.kind == "int":
            out["maximum"] = min(out.get("maximum", INT_MAX), INT_MAX)
            out.setdefault("minimum", -INT_MAX)
        return out


def _parse_table(text: str) -> dict[str, Option]:
    out, section = {}, ""
    for line in text.replace("|\n    ", "|").strip().splitlines():
        if line.startswith("#"):
            section = line[1:].strip()
            continue
        names, _, spec = line.partition(" = ")
        kind, *rest = spec.split()
        for name in names.split(", "):
            if kind in ("int", "real"):
                bounds = []
                for r in rest:
                    op = r[:2] if r[1] == "=" else r[:1]
                    bounds.append((op, (int if kind == "int" else float)(r[len(op):])))
                out[name] = Option(name, kind, tuple(bounds), section=section)
            else:
                out[name] = Option(name, "choice", choices=tuple(kind.split("|")),
                                   section=section)
    return out


ALLOWED: dict[str, Option] = _parse_table(TABLE)
"""name -> :class:`Option`: every Ipopt option a config may set."""


def check_name(v: View, name: str) -> Option:
    """The :class:`Option` called ``name``, or a located error: refused (why), not in this
    Ipopt build, or unknown (with a did-you-mean)."""
    if name in ALLOWED:
        return ALLOWED[name]
    if name in REFUSED:
        raise v.error(f"Ipopt option '{name}' is refused: {REFUSED[name]}")
    if name.startswith(NO_BUILD):
        raise v.error(f"Ipopt option '{name}' is for a linear solver the bundled Ipopt "
                      "lacks (it has mumps and spral)")
    raise v.error(f"unknown or unsupported Ipopt option '{name}'",
                  did_you_mean(name, ALLOWED) or "the allowed options are listed in "
                  "docs/language.md, section 4")


def read_ipopt(v: View) -> dict:
    """Validate the ``solver.ipopt`` mapping at ``v``: name -> value as Ipopt takes it."""
    out = {}
    for name, ov in v.mapping().items():
        out[name] = check_name(ov, str(name)).read(ov)
    return out


def log_options(path) -> dict:
    """Ipopt options that write Ipopt's full log to ``path``: the only way ``output_file`` is
    ever set (the caller picks a path inside the results directory)."""
    return {"output_file": str(Path(path)), "file_print_level": 5}


def nlpsol_options(ipopt: dict, max_wall_time: float | None, quiet: bool,
                   log=None) -> dict:
    """nlpsol options: the (validated) config options over the project defaults,
    ``solver.max_wall_time`` unless ``ipopt.max_wall_time`` is given, ``print_level`` 0 when
    ``quiet``, the log file when ``log`` is a path, and never an options file."""
    out = {**DEFAULTS, "print_level": 0 if quiet else 5}
    if max_wall_time is not None:
        out["max_wall_time"] = float(max_wall_time)
    out.update(ipopt)
    if log is not None:
        out.update(log_options(log))
    if quiet:
        out["print_level"] = 0
    return {"ipopt": seal(out), "print_time": False}


def seal(ipopt: dict) -> dict:
    """``ipopt`` with ``option_file_name`` set to "": Ipopt then reads no ``ipopt.opt`` from
    the working directory (left unset, it obeys one silently)."""
    return {**ipopt, "option_file_name": ""}


def effective(nlpsol_opts: dict) -> dict:
    """The Ipopt options of an nlpsol options dict, sorted by name, as summary.json records
    them (project defaults, config, warm-start additions: what Ipopt was given)."""
    return {k: nlpsol_opts.get("ipopt", {})[k] for k in sorted(nlpsol_opts.get("ipopt", {}))}


def json_schema() -> dict:
    """JSON Schema of ``solver.ipopt``: exactly the allowed names, each with its type."""
    return {"type": "object", "additionalProperties": False,
            "properties": {n: o.json_schema() for n, o in ALLOWED.items()}}


def doc_table() -> str:
    """The Markdown table of the allowed options by Ipopt's section (docs/language.md)."""
    rows, sections = ["| Ipopt section | Options (type, range) |", "|---|---|"], {}
    for o in ALLOWED.values():
        sections.setdefault(o.section, []).append(f"`{o.name}` ({o.describe()})")
    rows += [f"| {s} | {', '.join(items)} |" for s, items in sections.items()]
    return "\n".join(rows)
