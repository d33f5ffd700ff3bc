"""NLP derivatives assembled from per-interval derivative Functions (no AD through the MX graph).

Every input of interval k's Function is a linear function of the decision vector,
z_k = A_k w + b_k (nodes, stages, controls and slacks are entries of w; node times and steps
are linear in t0 and tf), so with G_k(z_k) the interval's constraints and
q_k(z_k) its cost quadrature:
    jac_g  = [d g_head/dw; blockdiag(dG_k/dz_k) A; d g_tail/dw]
    grad_f = s grad phi + s A^T [dq_k/dz_k]_k
    hess_L = A^T blockdiag(hess_z(s sigma q_k + mu_k . G_k)) A + hess_w(head, tail, phi terms)
where s is the objective sense and mu_k interval k's constraint multipliers. The three small
SX Functions of z_k (values, Jacobian, Lagrangian Hessian) are mapped over the mesh and can
be compiled to C once per model (``ocp.nlp.codegen``); only the few boundary terms use CasADi's
MX differentiation. The blockdiag nonzeros are exactly the mapped outputs' nonzeros in
order, so each global matrix is one sparse product with the constant A.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from ..transcription.layout import Intervals


@dataclass(frozen=True)
class IntervalDerivatives:
    """The interval's value, Jacobian and Lagrangian-Hessian Functions of the stacked z."""
    value: ca.Function     # z -> (G (nG), q (1))
    jacobian: ca.Function   # z -> dG/dz (nG x nz)
    gradient: ca.Function   # z -> dq/dz (nz)
    hessian: ca.Function    # (z, mu (nG), sigma) -> hess_z(sigma q + mu . G) (nz x nz)


NAMES = ("interval_value", "interval_jacobian", "interval_gradient", "interval_hessian")


def interval_derivatives(interval: ca.Function) -> IntervalDerivatives:
    """Value, Jacobian and Hessian Functions of the transcription's interval Function
    (outputs defect, path, inv, quad) as Functions of its stacked inputs."""
    args = {n: ca.SX.sym(n, interval.sparsity_in(n)) for n in interval.name_in()}
    z = ca.vertcat(*[ca.vec(a) for a in args.values()])   # in the Function's input order
    out = interval.call(args)
    G, quad = ca.vertcat(out["defect"], out["path"], out["inv"]), out["quad"]
    mu, sigma = ca.SX.sym("mu", G.numel()), ca.SX.sym("sigma")
    Hl, _ = ca.hessian(sigma * quad + ca.dot(mu, G), z)
    return IntervalDerivatives(
        ca.Function("interval_value", [z], [G, quad], ["z"], ["G", "q"]),
        ca.Function("interval_jacobian", [z], [ca.jacobian(G, z)], ["z"], ["dG"]),
        ca.Function("interval_gradient", [z], [ca.gradient(quad, z)], ["z"], ["dq"]),
        ca.Function("interval_hessian", [z, mu, sigma], [Hl], ["z", "mu", "sigma"], ["H"]))


def _blockdiag(block_out: ca.MX, sp: ca.Sparsity, N: int) -> ca.MX:
    """blockdiag of the N blocks a mapped call returned side by side (same nonzero order)."""
    return ca.MX(ca.diagcat(*[sp] * N), ca.vec(block_out.nz[:]))


def assemble(w: ca.MX, segments: list, derivatives: list, terminal: ca.MX,
             sense: float) -> tuple[dict, dict]:
    """The NLP dict {x, f, g} and nlpsol's grad_f / jac_g / hess_lag Functions.

    ``segments``: the constraints in order, each an MX of w (boundary rows: differentiated by
    CasADi) or :class:`Intervals` (rows from a mapped interval Function, differentiated by its
    IntervalDerivatives: ``derivatives`` holds one per Intervals segment, in order); a phase
    contributes [its head, its intervals, its tail], a multi-phase NLP one triple per phase
    and its linkages. ``terminal``: the Mayer terms (unsigned), f = sense (terminal + the
    intervals' quadratures)."""
    g_parts, jac_parts, H_int, quad, grad_q = [], [], 0, 0, 0
    lam_f = ca.MX.sym("lam_f")
    rows = sum(int(seg.shape[0]) if isinstance(seg, ca.MX) else
               seg.N * seg.interval.nnz_out("defect") + seg.N * seg.interval.nnz_out("path")
               + seg.N * seg.interval.nnz_out("inv") for seg in segments)
    blocks = iter(derivatives)
    lam_g = ca.MX.sym("lam_g", rows)
    boundary, off = sense * lam_f * terminal, 0
    for seg in segments:
        if isinstance(seg, ca.MX):
            n = int(seg.shape[0])
            g_parts.append(seg)
            jac_parts.append(ca.jacobian(seg, w))
            if n:
                boundary = boundary + ca.dot(lam_g[off:off + n], seg)
            off += n
            continue
        fns, N = next(blocks), seg.N
        Z = ca.vertcat(*[ca.repmat(a, 1, N) if a.shape[1] == 1 and N > 1 else a
                         for a in seg.args])
        nz = Z.shape[0]
        # z_k = A_k w + b_k: constant, since every input is linear in w
        A = ca.DM(ca.Function("A", [w], [ca.jacobian(ca.vec(Z), w)])(np.zeros(w.shape[0])))
        Zw = ca.reshape(ca.mtimes(A, w) + ca.DM(ca.Function("b", [w], [ca.vec(Z)])(0)), nz, N)
        G, q = fns.value.map(N)(Zw)
        nG = G.shape[0]
        g_parts.append(ca.vec(G))
        quad = quad + ca.sum2(q)
        jac_parts.append(ca.mtimes(_blockdiag(fns.jacobian.map(N)(Zw),
                                              fns.jacobian.sparsity_out(0), N), A))
        grad_q = grad_q + ca.mtimes(A.T, ca.vec(fns.gradient.map(N)(Zw)))
        mu = ca.reshape(lam_g[off:off + N * nG], nG, N)
        Hb = fns.hessian.map(N)(Zw, mu, sense * lam_f)
        H_int = H_int + ca.mtimes(A.T, ca.mtimes(_blockdiag(Hb, fns.hessian.sparsity_out(0),
                                                            N), A))
        off += N * nG
    f = sense * (terminal + quad)
    g = ca.vertcat(*g_parts)
    nlp = {"x": w, "f": f, "g": g}
    jac = ca.vertcat(*jac_parts)
    grad = sense * (ca.gradient(terminal, w) + grad_q)
    H_bnd, _ = ca.hessian(boundary, w)
    p = ca.MX.sym("p", 0, 1)
    options = {
        "calc_lam_p": False, "calc_lam_x": False, "calc_f": False, "calc_g": False,
        "grad_f": ca.Function("nlp_grad_f", [w, p], [f, grad], ["x", "p"], ["f", "grad"]),
        "jac_g": ca.Function("nlp_jac_g", [w, p], [g, jac], ["x", "p"], ["g", "jac"]),
        "hess_lag": ca.Function("nlp_hess_l", [w, p, lam_f, lam_g],
                                [ca.triu(H_int + H_bnd)],
                                ["x", "p", "lam_f", "lam_g"], ["hess"]),
    }
    return nlp, options


def nlp_functions(nlp, derivatives: str = "interval", codegen: str = "auto",
                  log=None) -> tuple:
    """The NLP dict, the nlpsol derivative options and a record of how they were made.

    ``derivatives``: "interval" (assembled from per-interval Functions, above) or "graph"
    (CasADi differentiates the whole MX graph). ``codegen``: "auto" (compile the interval
    Functions to C when a compiler works, else evaluate them as SX), "on" (compiler
    required), "off". ``log(message)`` hears of a compilation before it starts."""
    import time
    if derivatives == "graph" or not nlp.parts:
        return nlp.problem, {}, {"derivatives": "graph", "codegen": "off"}
    start = time.perf_counter()
    p = nlp.parts
    blocks = [seg for seg in p["segments"] if isinstance(seg, Intervals)]
    derivatives, hows = [], []
    for block in blocks:   # one interval Function per phase, each with its own derivatives
        fns, how = _derivatives(block, codegen, log)
        derivatives.append(fns)
        hows.append(how)
    info = {"derivatives": "interval", "codegen": hows[0] if len(set(hows)) == 1 else
            "; ".join(f"phase {i + 1}: {h}" for i, h in enumerate(hows)),
            "codegen_time_s": time.perf_counter() - start}
    problem, options = assemble(p["w"], p["segments"], derivatives, p["terminal"], p["sense"])
    return problem, options, info


def _derivatives(block: Intervals, codegen: str, log) -> tuple[IntervalDerivatives, str]:
    """The interval's derivative Functions: compiled C (cached per model) or SX, and how."""
    from .codegen import CodegenUnavailable, auto_reason, compile_functions, model_hash
    interval = block.interval
    if codegen == "off":
        return interval_derivatives(interval), "off"
    # keyed by the interval Function and the code that differentiates it (this file)
    key = model_hash([interval], Path(__file__).read_text())
    try:
        compiled, how = compile_functions(
            lambda: list(dataclasses.astuple(interval_derivatives(interval))),
            list(NAMES), key,
            None if log is None else lambda where: log(
                f"compiling the interval derivatives to C (once per model, {where})"),
            None if codegen == "on" else lambda functions: auto_reason(functions, block.N))
        return IntervalDerivatives(*compiled), how
    except CodegenUnavailable as exc:
        if codegen == "on":
            raise
        return interval_derivatives(interval), f"unavailable ({exc})"
