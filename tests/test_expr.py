"""The expression compiler: the grammar it accepts, what it refuses, and that it never evaluates."""
from __future__ import annotations

import math

import casadi as ca
import pytest

from ocp.errors import OcpError, Where
from ocp.frontend.expr import Scope, compile_expr, compile_number, compile_relation

W = Where("p.yaml", 4, 7, "dynamics.v")
x, y = ca.SX.sym("x"), ca.SX.sym("y")
SCOPE = Scope({"x": x, "y": y, "a": 2.0})


def value(text, xv=0.3, yv=-1.2):
    e = compile_expr(text, SCOPE, W)
    return float(ca.Function("f", [x, y], [e])(xv, yv))


@pytest.mark.parametrize("text, expected", [
    ("a*x^2 + 1", 2 * 0.3 ** 2 + 1),                 # ^ is power, with power's precedence
    ("-x^2", -(0.3 ** 2)),                           # unary minus binds looser than power
    ("2^3^2", 2 ** 9),                               # right associative
    ("(a + x)/(y - 1)", (2.3) / (-2.2)),
    ("atan2(y, x) + sqrt(abs(y))", math.atan2(-1.2, 0.3) + math.sqrt(1.2)),
    ("min(x, y) + max(x, y)", 0.3 - 1.2),
    ("if_else(x < 0.5, 1, 2)", 1.0),
    ("exp(log(a)) + tanh(0) + cosh(0) + sinh(0)", 3.0),
    ("pi", math.pi),
    ("3", 3.0),
])
def test_accepted_grammar(text, expected):
    """Whitelisted syntax compiles to SX with the usual mathematical meaning."""
    assert value(text) == pytest.approx(expected, rel=1e-14)


@pytest.mark.parametrize("text, message", [
    ("__import__('os')", "not allowed"),
    ("x.real", "attribute access"),
    ("x[0]", "subscripting"),
    ("(lambda: 1)()", "lambda"),
    ("[i for i in x]", "comprehension"),
    ("f'{x}'", "f-string"),
    ("sin(x=1)", "keyword"),
    ("sin(*x)", "starred"),
    ("'abc'", "only numbers"),
    ("x if y else 1", "if_else"),
    ("x and y", "if_else"),
    ("open('f')", "unknown function"),
    ("sin(x, y)", "takes 1 argument"),
    ("z + 1", "undefined name 'z'"),
    ("dot(x)", "dot() is not available"),
    ("x +", "syntax error"),
    ("(" * 5000 + "x" + ")" * 5000, "nested"),
    ("-" * 5000 + "x", "nested"),
    ("x" * 30000, "longer than"),
])
def test_refused_with_located_error(text, message):
    """Everything outside the grammar is an OcpError naming file, line, key and the cause."""
    with pytest.raises(OcpError) as err:
        compile_expr(text, SCOPE, W)
    assert str(err.value).startswith("p.yaml:4:7: dynamics.v: ")
    assert message in str(err.value)


def test_huge_power_does_not_hang():
    """9**9**9**9 is folded in floating point (inf), never as a Python big integer; as a
    parameter it is refused as non-finite."""
    with pytest.raises(OcpError, match="evaluates to inf"):
        compile_number("9**9**9**9", Scope({}), W)


def test_relations_chained_and_constant_sides():
    """'lo <= e <= hi' with constant ends becomes two rows on e with shifted bounds;
    'a == b' is an equality; constants move to the bounds."""
    (r,) = compile_relation("x <= a", SCOPE, W)
    assert (r.lb, r.ub) == (-math.inf, 2.0)
    lo, hi = compile_relation("-1 <= x - y <= 1", SCOPE, W)
    assert (lo.lb, lo.ub, hi.lb, hi.ub) == (-1.0, math.inf, -math.inf, 1.0)
    (eq,) = compile_relation("x == y", SCOPE, W)
    assert (eq.lb, eq.ub) == (0.0, 0.0)
    with pytest.raises(OcpError, match="not a relation"):
        compile_relation("x + 1", SCOPE, W)


def test_no_eval_in_package(root):
    """Static guard: the package never calls eval or exec."""
    import re
    for path in (root / "ocp").rglob("*.py"):
        for line in path.read_text().splitlines():
            if line.strip().startswith("def eval(self"):   # CasADi's Callback.eval method
                continue
            assert not re.search(r"(^|[^.\w])(eval|exec)\(", line), (path, line)
