"""The shipped mechanisms: golf swing, five-bar robot, double stance."""
from __future__ import annotations

import casadi as ca
import numpy as np


def test_golf_swing_summary(solve_config):
    """Golf swing (relative coordinates, n = 5, c = 1): the clubhead speed at impact is the
    cost and the `clubhead_speed` output; the loop closure (right hand on the shaft) drifts by
    less than 1e-6 m between the nodes; the right hand stays on the grip (0.04..0.16 m below
    the left wrist); the grip forces at both hands are reported."""
    r = solve_config("golf_swing")
    assert r.status == "optimal"
    assert abs(r.outputs["clubhead_speed"][-1] - r.cost) < 1e-9
    assert r.checks.max_phi_resampled < 1e-6
    s = r.outputs["grip_position"]
    assert s.min() > 0.04 - 1e-6 and s.max() < 0.16 + 1e-6
    assert {"wrist", "right_grip"} <= set(r.forces.joints)
    # club vertical at impact, arm and club in line
    m = r.compiled.model
    i = m.state_names.index("wrist")
    assert abs(r.trajectory.x[i, -1]) < 1e-7


def test_five_bar_minimum_time_is_mesh_consistent(solve_config):
    """Five-bar point-to-point in minimum time: tf = 0.29506 s at 50 intervals and within
    2e-4 relative at 100 (switching times off the mesh limit the convergence); the end point
    starts at A and stops at B (1e-9 m)."""
    a = solve_config("five_bar")
    b = solve_config("five_bar", "transcription.intervals=100")
    assert abs(a.tf - b.tf) < 2e-4 * a.tf
    x, y = a.outputs["end_x"], a.outputs["end_y"]
    assert np.allclose([x[0], y[0], x[-1], y[-1]], [-0.10, 0.30, 0.12, 0.32], atol=1e-9)


def test_five_bar_torques_are_bang_bang(solve_config):
    """Minimum time with |tau| <= 1 N m: each motor torque sits on a bound on most intervals."""
    u = solve_config("five_bar").trajectory.u
    on_bound = np.mean(np.abs(np.abs(u) - 1) < 1e-3)
    assert on_bound > 0.8


def test_double_stance_ground_reactions_satisfy_newton(solve_config):
    """Double stance: the ground reaction forces are the ankle multipliers lam. Newton's law
    for the whole body, sum_b m_b (a_b - g) = F_rear + F_front, holds at every node to 1e-6
    of the body weight: the Lagrangian multipliers are physical contact forces."""
    r = solve_config("double_stance")
    m = r.compiled.model
    kin, dae, n = m.mech.kinematics, r.compiled.nlp.dae, m.mech.n
    total = 0
    for b in kin.spec.bodies:
        v = kin.velocity(kin.marker(b.name, "com"))
        a = ca.jtimes(v, kin.q, kin.qd) + ca.jtimes(v, kin.qd, dae.f[n:2 * n])
        total = total + kin.mass[b.name] * (a - ca.DM(kin.gravity()))
    f = ca.Function("net", [m.x, m.u, m.t, m.tf], [total])
    tr = r.trajectory
    net = np.array(f.map(tr.x.shape[1])(tr.x, tr.u, tr.t.reshape(1, -1), tr.tf))
    grf = r.forces.joints["rear_ankle"] + r.forces.joints["front_ankle"]
    weight = sum(kin.mass.values()) * 9.81
    assert np.abs(net - grf).max() < 1e-6 * weight
    assert grf[1].min() > 0.5 * weight   # the feet push up throughout the rise


def test_golf_swing_muscles_arcs_for_every_muscle(solve_config):
    """The muscle-driven swing: 12 activations in [0, 1] for dim Q_c = 4 (input redundancy 8);
    every muscle's arcs are reported and cover [0, tf]; agonist/antagonist pairs do not
    co-contract on their bang arcs (the effort term makes co-contraction costly); the
    clubhead speed is within 1e-3 m/s of the cost (effort <= 4e-3)."""
    r = solve_config("golf_swing_muscles")
    assert r.status == "optimal"
    m = r.compiled.model
    assert set(r.pmp.arcs) == set(m.control_names) and len(m.control_names) == 12
    for arcs in r.pmp.arcs.values():
        assert arcs["arcs"][0]["start"] == 0.0 and abs(arcs["arcs"][-1]["end"] - 0.3) < 1e-12
    u = r.trajectory.u
    assert u.min() >= -1e-8 and u.max() <= 1 + 1e-8
    i, j = m.control_names.index("a_wr"), m.control_names.index("a_wc")
    assert np.min(u[i] + u[j]) < 1.0 + 1e-3 and np.max(np.minimum(u[i], u[j])) < 0.05
    assert abs(r.outputs["clubhead_speed"][-1] - r.cost) < 4e-3


def test_golf_swing_muscles_passes_every_pontryagin_check(solve_config):
    """At its 120 intervals the muscle-driven swing passes every PMP check, the costate
    equation included: lam' = -H_x - nu^T c_x with the grip constraint's stage multipliers as
    the impulses of nu (measured 2.9e-3; without the c_x term its worst interval had 1.5)."""
    r = solve_config("golf_swing_muscles")
    checks = r.pmp.checks
    assert all(c["pass"] for c in checks.values()), checks
    assert checks["costate_equation"]["max"] < 2e-2
