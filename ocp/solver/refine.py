"""Structure refinement: re-solve a detected arc sequence as a multi-phase problem.

From a solve's arcs (every bounded control), the horizon is split at the union of the
switching times; in each phase a bang control is fixed at its bound and a singular or
unsaturated one is free; the phase durations are decision variables (summing to tf - t0),
so switching times are no longer tied to the mesh. Each phase is meshed uniformly with
piecewise-constant controls, and solved to Ipopt tol 1e-12: the cost is flat (second order)
in the switching times, so the default tolerance leaves them undetermined at the 1e-4 level.
A trapezoidal first solve is refined with Hermite-Simpson: with a second-order scheme the
discretisation error, not the cost, decides where a flat junction lands.
Measured: bang-bang and constant singular arcs exact (1e-9); catalyst mixing t1, t2 to 5e-6
between meshes and of the published values; Goddard t1 = 0.0235098, t2 = 0.0726711 (published
0.02351, 0.07268) at 400 refined intervals, 800 agreeing to 3.4e-7.
"""
from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass

import numpy as np

from ..nlp.build import Compiled
from ..transcription.collocation import scheme
from ..transcription.direct import transcribe
from .ipopt import solve_nlp
from .result import Result
from .warmstart import interpolate_onto


@dataclass(frozen=True)
class Refinement:
    """The refined solve and its structure."""
    result: Result
    phases: tuple          # ({"start", "end", "controls": {name: kind}}, ...)
    switching_times: tuple

    def summary(self) -> dict:
        r = self.result
        return {"status": r.status, "cost": r.cost, "iterations": r.iterations,
                "solve_time_s": r.solve_time_s, "switching_times": list(self.switching_times),
                "phases": list(self.phases), "intervals": int(r.compiled.nlp.N)}


class RefinementNotApplicable(ValueError):
    """The arcs cannot define phases (no bounded control, chattering, failed certificate)."""


def _kind_at(arcs: list, t: float) -> str:
    for a in arcs:
        if a["start"] - 1e-12 <= t <= a["end"] + 1e-12:
            return a["kind"]
    return arcs[-1]["kind"]


def refine_structure(result: Result, intervals: int | None = None,
                     quiet: bool = True) -> Refinement:
    """Re-solve ``result``'s arc sequence with the switching times as decision variables.
    ``intervals`` (default: the first solve's) are shared among the phases by duration, at
    least four per phase."""
    if result.phases:
        raise RefinementNotApplicable("a multi-phase problem: its phases are already given")
    if result.pmp is None or not result.pmp.arcs:
        raise RefinementNotApplicable("no bounded control with arcs to refine")
    if any(a["chattering"] for a in result.pmp.arcs.values()):
        raise RefinementNotApplicable("the control chatters: infinitely many switches cannot "
                                      "be given one phase each")
    comp, tr = result.compiled, result.trajectory
    m, nlp0 = comp.model, comp.nlp
    t0, tf = tr.t[0], tr.tf
    cuts = sorted({s["t"] for a in result.pmp.arcs.values() for s in a["switching_times"]})
    edges = [t0] + [c for c in cuts if t0 < c < tf] + [tf]
    edges = [e for i, e in enumerate(edges) if i == 0 or e - edges[i - 1] > 1e-9]
    phases = []
    for a, b in zip(edges[:-1], edges[1:]):
        mid = 0.5 * (a + b)
        phases.append({"start": float(a), "end": float(b),
                       "controls": {u: _kind_at(arc["arcs"], mid)
                                    for u, arc in result.pmp.arcs.items()}})
    total = intervals or nlp0.N
    counts = [max(4, int(round(total * (p["end"] - p["start"]) / (tf - t0)))) for p in phases]
    start = time.perf_counter()
    # the cost is flat in a switching time, so the phase meshes' discretisation error is
    # what pins it: trapezoidal (order 2) let Goddard's t1 slide to 0.012 (true 0.0235)
    # with the singular phase's control on its bound; Hermite-Simpson pins it to 3e-7
    sch = nlp0.scheme if nlp0.scheme.exact_degree >= 3 else scheme("hermite-simpson")
    nlp = transcribe(nlp0.dae, sch, 0, "piecewise-constant",
                     tuple((n, p["end"] - p["start"]) for n, p in zip(counts, phases)))
    # the cost is flat in a switching time (second order), so Ipopt's default tolerance
    # leaves the time undetermined at the 1e-4 level: solve the refined problem tightly
    ipopt = {**comp.config.ipopt, "tol": min(1e-12, comp.config.ipopt.get("tol", 1.0)),
             "acceptable_tol": 1e-12}
    comp = Compiled(dataclasses.replace(comp.config, ipopt=ipopt), m, nlp,
                    time.perf_counter() - start)
    lbx, ubx, w0 = nlp.lbx.copy(), nlp.ubx.copy(), nlp.w0.copy()
    first = np.concatenate([[0], np.cumsum(counts)])
    for p, ph in enumerate(phases):
        for name, kind in ph["controls"].items():
            i = m.control_names.index(name)
            cols = nlp.w_index["u"][i, first[p]:first[p + 1]]
            if kind in ("lower", "upper"):
                lbx[cols] = ubx[cols] = m.u_lb[i] if kind == "lower" else m.u_ub[i]
    # guess: the first solve, interpolated onto the phase meshes
    w0 = np.clip(interpolate_onto(nlp, w0, tr.t, tr.x, tr.u), lbx, ubx)
    idx = nlp.w_index
    refined = solve_nlp(comp, w0, lbx, ubx, quiet)
    d = refined.w[idx["durations"]]
    times = tuple(float(t0 + s) for s in np.cumsum(d)[:-1])
    out = []
    for ph, a, b in zip(phases, [t0] + list(times), list(times) + [refined.tf]):
        out.append({"start": float(a), "end": float(b), "controls": ph["controls"]})
    return Refinement(refined, tuple(out), times)
