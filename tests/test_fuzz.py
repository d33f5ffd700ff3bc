"""Property-based robustness of the expression compiler and the problem loader: every
generated or mutated input either compiles or fails with the project's own error type."""
from __future__ import annotations

import casadi as ca
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ocp.errors import OcpError, Where
from ocp.frontend.expr import Scope, compile_expr, compile_relation
from ocp.frontend.spec import problem_from_text

W = Where("fuzz.yaml", 1, 1, "dynamics.x")
x, y = ca.SX.sym("x"), ca.SX.sym("y")
SCOPE = Scope({"x": x, "y": y, "a": 2.0})

ATOMS = st.sampled_from(["x", "y", "a", "t", "pi", "1", "0", "2.5", "1e-3", "1e308", "-1",
                         "__import__", "os", "x.real", "[1]", "'s'", "lambda: 1", "dot(x)"])
OPS = st.sampled_from([" + ", " - ", " * ", " / ", " ^ ", " ** ", " < ", " == ", " and ",
                       " if ", " @ ", "", ".", ",", "("])
FUNCS = st.sampled_from(["sin", "cos", "exp", "log", "sqrt", "atan2", "min", "if_else",
                         "norm", "eval", "open", "getattr", "pos", "speed"])


@st.composite
def expressions(draw, depth=0):
    """Grammar-shaped expressions with injected junk (operators, names, brackets)."""
    if depth > 4 or draw(st.booleans()):
        return draw(ATOMS)
    kind = draw(st.integers(0, 3))
    a = draw(expressions(depth=depth + 1))
    if kind == 0:
        return f"({a}{draw(OPS)}{draw(expressions(depth=depth + 1))})"
    if kind == 1:
        args = ", ".join(draw(st.lists(expressions(depth=depth + 1), min_size=0, max_size=3)))
        return f"{draw(FUNCS)}({args})"
    if kind == 2:
        return f"-{a}"
    return f"{a}{draw(OPS)}"


def _compiles_or_ocp_error(fn, text):
    try:
        fn(text, SCOPE, W)
    except OcpError:
        pass


@settings(max_examples=4000, deadline=None, suppress_health_check=list(HealthCheck))
@given(expressions())
def test_generated_expressions(text):
    """Grammar-shaped and junk-injected expressions: compile, or raise OcpError; never any
    other exception (4000 per run)."""
    _compiles_or_ocp_error(compile_expr, text)
    _compiles_or_ocp_error(compile_relation, text)


@settings(max_examples=3000, deadline=None, suppress_health_check=list(HealthCheck))
@given(st.text(max_size=80))
def test_arbitrary_text(text):
    """Arbitrary unicode text as an expression: compiles or raises OcpError (3000 per run)."""
    _compiles_or_ocp_error(compile_expr, text)


GOOD = ("name: toy\nstates:\n  x: {initial: 0, final: 1}\ncontrols:\n  u: {bounds: [-2, 2]}\n"
        "dynamics:\n  x: u\ntime: {final: 1}\nobjective: {running: \"u^2\"}\n")


@settings(max_examples=3000, deadline=None, suppress_health_check=list(HealthCheck))
@given(st.integers(0, len(GOOD) - 1), st.integers(0, 5), st.text(max_size=6))
def test_mutated_problem_files(pos, cut, insert):
    """A valid problem file with a span replaced by random text: the loader and model compiler
    accept it or raise OcpError (3000 mutated files per run)."""
    from ocp.model.compile import compile_model
    text = GOOD[:pos] + insert + GOOD[pos + cut:]
    try:
        compile_model(problem_from_text(text, "mutated.yaml"))
    except OcpError:
        pass
