"""How an NLP is laid out: the runs of constraints it is made of (head rows, a mapped interval
Function, tail rows), which the derivative assembly (ocp.nlp.assembly) reads."""
from __future__ import annotations

from dataclasses import dataclass

import casadi as ca


@dataclass(frozen=True)
class Intervals:
    """A run of the NLP's constraints made by one interval Function mapped over a mesh:
    ``args`` its inputs as MX of w, one column per interval (a 1 x 1 argument is shared)."""
    interval: ca.Function
    args: tuple

    @property
    def N(self) -> int:
        return max(int(a.shape[1]) for a in self.args)
