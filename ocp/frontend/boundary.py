"""The boundary values of a multi-phase problem and the parse-time check of the expressions
that use them (``linkages:`` and the global ``objective.terminal``).

Names: ``<phase>.initial.<state>``, ``<phase>.final.<state>``, ``<phase>.t0``, ``<phase>.tf``
(``first`` and ``last`` alias the first and last phase), the parameters, ``tf`` (the last
phase's end time) and plain state names (the last phase's final values, as in a single-phase
problem). The expressions stay text; the solver compiles them with a
:class:`~ocp.frontend.expr.Scope` holding a symbol under each dotted name.
"""
from __future__ import annotations

import ast
from typing import Sequence

from ..errors import Where, did_you_mean
from .expr import CONSTANTS, FUNCTIONS, _parse, _short, dotted_name

ALIASES = ("first", "last")
EDGES = ("initial", "final")
TIMES = ("t0", "tf")


class Boundaries:
    """Phase names in time order, each phase's state names, the parameters."""

    def __init__(self, phases: Sequence[str], states: Sequence[Sequence[str]],
                 parameters: Sequence[str]):
        self.phases, self.states, self.parameters = list(phases), [list(s) for s in states], \
            list(parameters)

    def index(self, phase: str) -> int:
        if phase in ALIASES:
            return 0 if phase == "first" else len(self.phases) - 1
        return self.phases.index(phase)

    def names(self) -> dict[str, tuple[int, str, str | None]]:
        """Every dotted name -> (phase index, "initial" | "final" | "t0" | "tf", state or None);
        the aliases ``first.*`` and ``last.*`` included."""
        out: dict = {}
        for label in self.phases + list(ALIASES):
            i = self.index(label)
            for when in TIMES:
                out[f"{label}.{when}"] = (i, when, None)
            for edge in EDGES:
                for s in self.states[i]:
                    out[f"{label}.{edge}.{s}"] = (i, edge, s)
        return out

    def plain(self) -> list[str]:
        """The undotted names: the parameters, ``tf``, the last phase's states."""
        return self.parameters + ["tf"] + [s for s in self.states[-1]
                                            if s not in self.parameters]

    # checking --------------------------------------------------------------------------------
    def check(self, text, where: Where, relation: bool):
        """Refuse, with a located message, a syntax error, a non-relation (``relation``), an
        unknown phase, an unknown state of a phase, or an undefined plain name."""
        tree = _parse(text, where)
        if relation and not (isinstance(tree.body, ast.Compare) and all(
                isinstance(op, (ast.Lt, ast.LtE, ast.Gt, ast.GtE, ast.Eq))
                for op in tree.body.ops)):
            raise where.error(f"'{_short(str(text))}' is not a relation",
                              "write it with ==, <= or >=, e.g. "
                              "'first.final.x == second.initial.x'")
        self._walk(tree.body, where, text)

    def _walk(self, node, where: Where, text):
        if isinstance(node, ast.Attribute):
            chain = dotted_name(node)
            if chain is not None:
                return self._dotted(chain, where, text)
            self._fail(where, text, "attribute access is not allowed",
                       "boundary values are <phase>.t0, <phase>.tf, <phase>.initial.<state> "
                       "and <phase>.final.<state>")
        if isinstance(node, ast.Name):
            return self._plain(node.id, where, text)
        if isinstance(node, ast.Call):
            for a in node.args:
                self._walk(a, where, text)
            return
        for child in ast.iter_child_nodes(node):
            self._walk(child, where, text)

    def _fail(self, where: Where, text, message: str, hint: str | None = None):
        raise where.error(f"{message} in '{_short(str(text))}'", hint)

    def _plain(self, name: str, where: Where, text):
        if name in self.plain() or name in CONSTANTS:
            return
        if name in FUNCTIONS:
            self._fail(where, text, f"'{name}' is a function; call it as {name}(...)")
        if name in self.phases or name in ALIASES:
            self._fail(where, text, f"'{name}' is a phase; use {name}.t0, {name}.tf, "
                       f"{name}.initial.<state> or {name}.final.<state>")
        self._fail(where, text, f"undefined name '{name}'",
                   did_you_mean(name, self.plain() + list(self.names())))

    def _dotted(self, chain: list[str], where: Where, text):
        phase, rest = chain[0], chain[1:]
        dotted = ".".join(chain)
        if phase not in self.phases and phase not in ALIASES:
            self._fail(where, text, f"unknown phase '{phase}'",
                       did_you_mean(phase, self.phases + list(ALIASES))
                       or "phases: " + ", ".join(self.phases))
        i = self.index(phase)
        usage = (f"use {phase}.t0, {phase}.tf, {phase}.initial.<state> or "
                 f"{phase}.final.<state>")
        if len(rest) == 1:
            if rest[0] not in TIMES:
                self._fail(where, text, f"'{dotted}' is not a boundary value",
                           did_you_mean(rest[0], TIMES + EDGES) or usage)
            return
        if len(rest) != 2 or rest[0] not in EDGES:
            self._fail(where, text, f"'{dotted}' is not a boundary value", usage)
        if rest[1] not in self.states[i]:
            self._fail(where, text, f"'{rest[1]}' is not a state of phase "
                       f"'{self.phases[i]}'", did_you_mean(rest[1], self.states[i])
                       or "states: " + ", ".join(self.states[i]))

