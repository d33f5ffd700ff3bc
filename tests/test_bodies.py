"""Planar multibody form: relative and absolute coordinates describe the same mechanics."""
from __future__ import annotations

import json

import numpy as np
import pytest

import ocp

REL, ABS = "four_bar_bodies_relative", "four_bar_bodies_absolute"


def test_relative_absolute_and_energy_forms_agree_on_cost(solve_config):
    """The four-bar in relative joint coordinates (n = 3, c = 2), absolute body coordinates
    (n = 9, c = 8) and the hand-written energy form (three absolute angles) is one mechanism:
    the optimal costs agree to 1e-5 relative (Hermite-Simpson, 100 intervals each)."""
    costs = [solve_config(n).cost for n in (REL, ABS, "four_bar")]
    assert max(costs) - min(costs) < 1e-5 * min(costs), costs


def test_relative_and_absolute_trajectories_and_forces_agree(solve_config):
    """Crank angle: relative `crank_pivot` equals absolute `crank_theta` at the nodes (1e-4 rad).
    Joint reaction forces: in absolute coordinates every joint force is a multiplier lam, in
    relative coordinates the tree joints' forces come from Newton's law on the subtree they
    carry; they agree to 1e-3 of the largest force."""
    r, a = solve_config(REL), solve_config(ABS)
    mr, ma = r.compiled.model, a.compiled.model
    th_r = r.trajectory.x[mr.state_names.index("crank_pivot")]
    th_a = a.trajectory.x[ma.state_names.index("crank_theta")]
    assert np.abs(th_r - th_a).max() < 1e-4
    for joint in ("crank_pivot", "elbow", "rocker_pivot", "closure"):
        Fr, Fa = r.forces.joints[joint], a.forces.joints[joint]
        assert np.abs(Fr - Fa).max() < 1e-3 * np.abs(Fr).max(), joint


def test_absolute_mass_matrix_is_constant_diagonal(solve_config):
    """In absolute coordinates M = diag(m, m, I) per body, independent of q."""
    import casadi as ca
    mech = solve_config(ABS).compiled.model.mech
    assert not ca.depends_on(mech.M, mech.q)
    M = np.array(ca.evalf(mech.M))
    assert np.allclose(M, np.diag(np.diag(M)))
    assert np.allclose(np.diag(M)[:3], [1.0, 1.0, 1.0 / 12])


@pytest.mark.parametrize("name", [REL, ABS, "four_bar", "cart_pole", "golf_swing", "five_bar",
                                  "double_stance"])
def test_work_of_inputs_equals_energy_change(solve_config, name):
    """Ideal constraints do no work: int (B u) . qd dt = (T + V)(tf) - (T + V)(t0) along every
    mechanics solution; with the scheme's stage quadrature they agree to 1e-4 of the gross
    work int |B u . qd| dt (the five-bar moves rest to rest without gravity: dE = 0)."""
    f = solve_config(name).forces
    assert abs(f.work - f.delta_energy) < 1e-4 * f.gross_work, (f.work, f.delta_energy)


def test_applied_force_split_is_m_orthogonal(solve_config):
    """F = F_t + F_n with F_n in range(Jc^T) and Jc M^-1 F_t = 0 at every node."""
    import casadi as ca
    r = solve_config(REL)
    mech = r.compiled.model.mech
    f = ca.Function("MJ", [mech.q], [mech.M, mech.Jc])
    for k in range(0, r.trajectory.x.shape[1], 17):
        M, Jc = (np.array(a) for a in f(r.trajectory.x[:3, k]))
        Ft, Fn = r.forces.F_t[:, k], r.forces.F_n[:, k]
        assert np.abs(Jc @ np.linalg.solve(M, Ft)).max() < 1e-9
        mu = np.linalg.lstsq(Jc.T, Fn, rcond=None)[0]
        assert np.abs(Jc.T @ mu - Fn).max() < 1e-9


PENDULUM = """
name: body_pendulum
parameters: {m: 2.0, l: 0.75, g: 9.81}
mechanics:
  coordinates: MODE
  gravity: [0, "-g"]
  bodies:
    bob: {mass: m, com: [0, "-l"], inertia: 0.01}
  joints:
    pivot: {type: revolute, parent: ground, child: bob}
  actuators: {pivot: tau}
STATES
controls: {tau: {}}
time: {final: 0.5}
objective: {running: "tau^2"}
outputs:
  bob_height: "pos_y(bob)"
  bob_speed: "speed(bob)"
"""
STATES = {"relative": "states:\n  pivot: {initial: 0}\n  pivot_dot: {initial: 0}\n",
          "absolute": "states:\n  bob_x: {initial: 0}\n  bob_y: {initial: \"-l\"}\n"
                      "  bob_theta: {initial: 0}\n  bob_x_dot: {initial: 0}\n"
                      "  bob_y_dot: {initial: 0}\n  bob_theta_dot: {initial: 0}\n"}


@pytest.mark.parametrize("mode", ["relative", "absolute"])
def test_hanging_pendulum_pivot_force_equals_weight(tmp_path, mode):
    """A body hanging at rest below a revolute pivot: the optimum is tau = 0 and the pivot
    force on the body is its weight reversed, (0, m g) = (0, 19.62) N, at every node, whether
    it comes from a multiplier (absolute) or from Newton's law on the body (relative)."""
    (tmp_path / "p.yaml").write_text(PENDULUM.replace("MODE", mode).replace("STATES", STATES[mode]))
    (tmp_path / "c.yaml").write_text("problem: p.yaml\ntranscription: {intervals: 10}\n")
    r = ocp.load_config(tmp_path / "c.yaml").solve(quiet=True)
    assert r.status == "optimal"
    assert np.allclose(r.forces.joints["pivot"], np.array([[0.0], [2.0 * 9.81]]), atol=1e-8)
    assert np.allclose(r.outputs["bob_height"], -0.75)
    assert np.allclose(r.outputs["bob_speed"], 0, atol=1e-8)


def test_summary_reports_joint_forces_and_energy(solve_config, tmp_path):
    """summary.json of a bodies problem carries joint forces, the applied-force split and the
    energy balance; solution.npz the force arrays."""
    from ocp.output.report import save
    save(solve_config(REL), tmp_path)
    s = json.loads((tmp_path / "summary.json").read_text())
    assert set(s["mechanics"]["joint_forces"]) == {"crank_pivot", "elbow", "rocker_pivot", "closure"}
    assert s["mechanics"]["energy_balance"]["delta_energy"] > 0
    sol = np.load(tmp_path / "solution.npz")
    assert sol["force/closure"].shape == (2, 101)
