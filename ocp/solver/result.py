"""The outcome of one solve: an immutable record with a status, the trajectories, the checks
and the certificate (its files: ocp.output.serialise)."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..nlp.build import Compiled

if TYPE_CHECKING:  # the analysis modules load after the solve, when a result is built
    from ..analysis.checks import Checks, Trajectory
    from ..analysis.forces import ForceReport
    from ..analysis.pmp import PMPReport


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
    mesh_refinement: dict | None = None          # ocp.solver.mesh.MeshRefinement.summary()
    analysis_errors: tuple = ()                  # ({"step", "error"}, ...) of failed reports

    @property
    def message(self) -> str:
        return ("solved to optimality" if self.status == "optimal"
                else f"solve did not converge: {self.status} (Ipopt: {self.ipopt_status})")
