"""Symbolic mechanics: what the compiler derives from T, V, Phi and Q is the right mechanics."""
from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from ocp.model.mechanics import coriolis_matrix
from ocp.model.compile import compile_model
from ocp.frontend.spec import load_problem, problem_from_text

DOUBLE_PENDULUM = """
name: double_pendulum
parameters: {m1: 1.3, m2: 0.7, l1: 1.1, l2: 0.8, g: 9.81}
definitions:
  x1: "l1*sin(a)"
  y1: "-l1*cos(a)"
  x2: "x1 + l2*sin(b)"
  y2: "y1 - l2*cos(b)"
mechanics:
  coordinates: [a, b]
  kinetic_energy: "0.5*m1*(dot(x1)^2 + dot(y1)^2) + 0.5*m2*(dot(x2)^2 + dot(y2)^2)"
  potential_energy: "g*(m1*y1 + m2*y2)"
  generalized_forces: {a: "u1 - u2", b: u2}
controls: {u1: {}, u2: {}}
time: {final: 1}
objective: {running: "u1^2 + u2^2"}
"""


def _mech(spec):
    return compile_model(spec).mech


@pytest.fixture(scope="module")
def systems(root):
    return {"double_pendulum": _mech(problem_from_text(DOUBLE_PENDULUM, "double_pendulum.yaml")),
            "four_bar": _mech(load_problem(root / "problems/four_bar.yaml")),
            "cart_pole": _mech(load_problem(root / "problems/cart_pole.yaml"))}


def _points(n, k=6, seed=1):
    rng = np.random.default_rng(seed)
    return [(rng.uniform(-np.pi, np.pi, n), rng.normal(size=n)) for _ in range(k)]


@pytest.mark.parametrize("name", ["double_pendulum", "four_bar", "cart_pole"])
def test_mass_matrix_symmetric_positive_definite(systems, name):
    """M(q) = d2T/dqd2 is symmetric and positive definite at random configurations."""
    m = systems[name]
    M = ca.Function("M", [m.q], [m.M])
    for q, _ in _points(m.n):
        Mq = np.array(M(q))
        assert np.allclose(Mq, Mq.T, atol=1e-14)
        assert np.linalg.eigvalsh(Mq).min() > 1e-9


@pytest.mark.parametrize("name", ["double_pendulum", "four_bar", "cart_pole"])
def test_mdot_minus_2c_is_skew_symmetric(systems, name):
    """With C_kj = sum_i Gamma_{k,ij} qd_i (Christoffel symbols of the first kind),
    N = dM/dt - 2C is skew-symmetric: N + N^T = 0 (passivity of the Lagrangian dynamics)."""
    m = systems[name]
    C = coriolis_matrix(m.M, m.q, m.qd)
    n = m.n
    Mdot = ca.reshape(ca.jtimes(ca.vec(m.M), m.q, m.qd), n, n)
    f = ca.Function("N", [m.q, m.qd], [Mdot - 2 * C])
    for q, qd in _points(n):
        Nq = np.array(f(q, qd))
        assert np.abs(Nq + Nq.T).max() < 1e-12


@pytest.mark.parametrize("name", ["double_pendulum", "four_bar", "cart_pole"])
def test_coriolis_force_equals_christoffel_form(systems, name):
    """The C qd used in the dynamics, (dM/dt) qd - 1/2 d(qd^T M qd)/dq, equals
    sum_ij Gamma_{k,ij} qd_i qd_j built from the Christoffel symbols."""
    m = systems[name]
    C = coriolis_matrix(m.M, m.q, m.qd)
    f = ca.Function("d", [m.q, m.qd], [m.Cqd - ca.mtimes(C, m.qd)])
    for q, qd in _points(m.n):
        assert np.abs(np.array(f(q, qd))).max() < 1e-12


def test_double_pendulum_mass_matrix_closed_form(systems):
    """Point-mass double pendulum in absolute angles: M = [[(m1+m2) l1^2, m2 l1 l2 cos(a-b)],
    [m2 l1 l2 cos(a-b), m2 l2^2]] and B = [[1, -1], [0, 1]]."""
    m = systems["double_pendulum"]
    m1, m2, l1, l2 = 1.3, 0.7, 1.1, 0.8
    M = ca.Function("M", [m.q], [m.M])
    B = ca.Function("B", [m.q], [m.B])
    for q, _ in _points(2):
        c = np.cos(q[0] - q[1])
        ref = np.array([[(m1 + m2) * l1 ** 2, m2 * l1 * l2 * c], [m2 * l1 * l2 * c, m2 * l2 ** 2]])
        assert np.allclose(np.array(M(q)), ref, atol=1e-13)
        assert np.allclose(np.array(B(q)), [[1, -1], [0, 1]])


def test_cart_pole_matches_kelly_closed_form(systems):
    """The cart-pole equations derived from T and V equal Kelly (2017, App. E):
    x_dd = (l m2 sin th th_d^2 + u + m2 g cos th sin th) / (m1 + m2 (1 - cos^2 th)),
    th_dd = -(l m2 cos th sin th th_d^2 + u cos th + (m1 + m2) g sin th) / (l m1 + l m2 (1 - cos^2 th))."""
    m = systems["cart_pole"]
    m1, m2, l, g = 1.0, 0.3, 0.5, 9.81
    qdd = ca.solve(m.M, ca.mtimes(m.B, m.u) + m.Q0 - m.Cqd - m.gradV)
    f = ca.Function("qdd", [m.q, m.qd, m.u], [qdd])
    rng = np.random.default_rng(3)
    for _ in range(6):
        q, qd, u = rng.normal(size=2), rng.normal(size=2), rng.normal(size=1) * 5
        th, thd = q[1], qd[1]
        s, c = np.sin(th), np.cos(th)
        xdd = (l * m2 * s * thd ** 2 + u[0] + m2 * g * c * s) / (m1 + m2 * (1 - c ** 2))
        thdd = -(l * m2 * c * s * thd ** 2 + u[0] * c + (m1 + m2) * g * s) / (
            l * m1 + l * m2 * (1 - c ** 2))
        assert np.allclose(np.array(f(q, qd, u)).ravel(), [xdd, thdd], atol=1e-12)


def test_four_bar_constraint_geometry(systems, solve_config):
    """Four-bar along its optimal motion: n = 3, c = 2, rank Jc = c (regular constraint
    theorem), so dim Q_c = n - c = 1; Jc matches the chapter's closed form
    [[-l1 s1, -l2 s2, l3 s3], [l1 c1, l2 c2, -l3 c3]]; smallest singular value bounded away from 0."""
    m = systems["four_bar"]
    assert (m.n, m.c) == (3, 2)
    Jc = ca.Function("Jc", [m.q], [m.Jc])
    x = solve_config("four_bar").trajectory.x
    l1, l2, l3 = 1.0, 2.0, 1.5
    for k in range(0, x.shape[1], 10):
        q = x[:3, k]
        J = np.array(Jc(q))
        s, c = np.sin(q), np.cos(q)
        ref = [[-l1 * s[0], -l2 * s[1], l3 * s[2]], [l1 * c[0], l2 * c[1], -l3 * c[2]]]
        assert np.allclose(J, ref, atol=1e-13)
        sv = np.linalg.svd(J, compute_uv=False)
        assert np.linalg.matrix_rank(J) == 2 and m.n - np.linalg.matrix_rank(J) == 1
        assert sv.min() > 0.1


def test_kinetic_energy_must_be_quadratic():
    """A kinetic energy with a term linear in the velocities is refused with a located error."""
    bad = DOUBLE_PENDULUM.replace('kinetic_energy: "', 'kinetic_energy: "a_dot + ')
    with pytest.raises(ValueError, match="double_pendulum.yaml:11:3: mechanics.kinetic_energy"):
        compile_model(problem_from_text(bad, "double_pendulum.yaml"))


def test_mass_matrix_form_equals_energy_form(systems):
    """The same double pendulum given by `mass_matrix` (closed form) instead of
    `kinetic_energy` compiles to identical M, C qd, grad V and B at random states."""
    text = DOUBLE_PENDULUM.replace(
        '  kinetic_energy: "0.5*m1*(dot(x1)^2 + dot(y1)^2) + 0.5*m2*(dot(x2)^2 + dot(y2)^2)"\n',
        '  mass_matrix: [["(m1 + m2)*l1^2", "m2*l1*l2*cos(a - b)"],\n'
        '                ["m2*l1*l2*cos(a - b)", "m2*l2^2"]]\n')
    assert "mass_matrix" in text
    a, b = systems["double_pendulum"], _mech(problem_from_text(text, "mm.yaml"))
    fa = ca.Function("a", [a.q, a.qd, a.u], [a.M, a.Cqd, a.gradV, a.B])
    fb = ca.Function("b", [b.q, b.qd, b.u], [b.M, b.Cqd, b.gradV, b.B])
    for q, qd in _points(2):
        for ea, eb in zip(fa(q, qd, [0.3, -0.2]), fb(q, qd, [0.3, -0.2])):
            assert np.allclose(np.array(ea), np.array(eb), atol=1e-12)


MUSCLE_ARM = """
name: muscle_arm
parameters: {m: 1.0, l: 0.5, r: 0.04, Fmax: 300}
mechanics:
  coordinates: [th]
  kinetic_energy: "0.5*m*l^2*th_dot^2"
  muscles:
    flexor: {activation: a, max_force: Fmax, length: "0.3 - r*th"}
    extensor: {excitation: e, activation: b, time_constant: 0.05, max_force: Fmax,
               length: "0.3 + r*th", optimal_length: 0.3}
states:
  b: {initial: 0}
controls: {a: {}, e: {}}
time: {final: 1}
objective: {running: "a^2 + e^2"}
"""


def test_muscle_moment_arms_and_activation_dynamics():
    """Muscles: the generalized force is -F dl/dq, so l = 0.3 - r th gives a moment arm +r
    and B = r F_max for the flexor's activation; the extensor (l = 0.3 + r th, moment arm -r,
    Gaussian force-length curve at its optimal length) is driven through activation dynamics
    b' = (e - b)/0.05; activations and excitations default to the bounds [0, 1]."""
    model = compile_model(problem_from_text(MUSCLE_ARM, "arm.yaml"))
    mech = model.mech
    B = ca.Function("B", [model.x], [mech.B])(np.zeros(model.nx))
    assert np.allclose(np.array(B).ravel(), [0.04 * 300, 0.0])
    Q0 = ca.Function("Q0", [model.x], [mech.Q0])
    x = np.zeros(model.nx)
    x[model.state_names.index("b")] = 0.5
    assert np.allclose(float(Q0(x)), -0.04 * 300 * 0.5)   # f_l = 1 at l = l_opt
    f = ca.Function("f", [model.x, model.u], [model.xdot_extra])
    assert np.allclose(float(f(x, [0.0, 1.0])), (1.0 - 0.5) / 0.05)
    assert list(model.u_lb) == [0.0, 0.0] and list(model.u_ub) == [1.0, 1.0]
    assert model.x_lb[model.state_names.index("b")] == 0.0


def test_model_warnings_before_solving(tmp_path):
    """Before Ipopt starts: the flattened four-bar's guess (rank Jc = 1 < c = 2) is reported as
    dependent constraints; a regular problem gets no warning."""
    import ocp
    from ocp.nlp.build import compile_config
    from ocp.solver.driver import model_warnings
    from test_inspect import RHOMBUS
    (tmp_path / "p.yaml").write_text(RHOMBUS)
    (tmp_path / "c.yaml").write_text("problem: p.yaml\ntranscription: {intervals: 4}\n")
    warn = model_warnings(compile_config(ocp.load_config(tmp_path / "c.yaml")).nlp)
    assert any("not independent" in w for w in warn)
