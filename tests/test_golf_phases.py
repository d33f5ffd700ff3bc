"""The golf swing with its backswing (issue 13, problems/golf_swing_phases.yaml): address at
rest (left arm and club in line down the plane) -> top of the backswing at rest at a free
t1 (the shaft past vertical) -> impact at tf = 1.2 s, maximising the clubhead speed with the
shipped problem's impact conditions. No published optimum: recorded (this project)."""
from __future__ import annotations

import numpy as np
import pytest

from ocp.output.serialise import summary

COST = 76.460632           # recorded (this project), m/s
T1 = 0.689827              # recorded (this project), s
SINGLE_PHASE = 61.6537     # configs/golf_swing.yaml: from a fixed top, 0.3 s downswing


@pytest.fixture(scope="module")
def res(solve_config):
    return solve_config("golf_swing_phases")


def test_cost_and_free_transition(res):
    """Optimal, J = 76.4606 m/s (rel 1e-5); t1 = 0.68983 s strictly inside [0.2, 1.0]. Better
    than the single phase's 61.6537 m/s: the top pose is free (the single-phase top at rest
    is one candidate) and the downswing gets 0.51 s instead of 0.3 s (the model has no
    torque-velocity limit, so a longer downswing is faster)."""
    assert res.status == "optimal" and len(res.phases) == 2
    assert abs(res.cost - COST) <= 1e-5 * COST
    assert res.cost > SINGLE_PHASE
    t1 = res.phases[0].trajectory.t[-1]
    assert abs(t1 - T1) < 1e-4
    assert 0.2 + 1e-3 < t1 < 1.0 - 1e-3
    assert res.phases[1].trajectory.t[0] == pytest.approx(t1, abs=1e-12)
    assert res.phases[1].trajectory.t[-1] == pytest.approx(1.2, abs=1e-12)


def test_states_continuous_and_a_real_backswing(res):
    """All ten states continuous at t1; the backswing starts with arm and club hanging down
    (3 pi / 2) at rest, ends at rest with the shaft past vertical (angle(club) <= pi/2)."""
    b, d = res.phases
    assert np.abs(b.trajectory.x[:, -1] - d.trajectory.x[:, 0]).max() < 1e-8
    assert b.outputs["club_angle"][0] == pytest.approx(1.5 * np.pi, abs=1e-8)
    assert b.outputs["club_angle"][-1] <= np.pi / 2 + 1e-8
    assert b.outputs["clubhead_speed"][-1] < 1e-6
    assert d.outputs["clubhead_speed"][-1] == pytest.approx(res.cost, rel=1e-10)
    assert b.checks.max_phi_nodes < 1e-8 and d.checks.max_phi_nodes < 1e-8


def test_hamiltonian_continuous_at_the_free_transition(res):
    """The time row's multiplier nu (about -4.2e-6) equals H at the end of the backswing and
    at the start of the downswing to 2e-5 (of a downswing H that reaches ~26 in magnitude):
    H is continuous and ~0, i.e. the fixed total time of 1.2 s is not binding here."""
    nu = summary(res)["linkages"]["time back->down"]["multiplier"][0]
    Hb, Hd = (p.pmp.hamiltonian for p in res.phases)
    assert np.abs(Hb - nu).max() < 2e-5, (Hb, nu)
    assert np.abs(Hd[:2] - nu).max() < 2e-5, (Hd[:2], nu)


def test_pmp_checks_per_phase(res):
    """Every Pontryagin check of both phases passes (the downswing's costate equation at
    8.2e-3 of 1e-2, with warnings: the spine, wrist and right-elbow bounds are touched at a
    few nodes)."""
    for p in res.phases:
        assert all(c["pass"] for c in p.pmp.checks.values()), p.pmp.checks


def test_energy_balance_per_phase(res):
    """Work of the joint torques = change of T + V per phase, to 1e-4 of the gross work."""
    for p in summary(res)["phases"]:
        e = p["mechanics"]["energy_balance"]
        assert abs(e["work_of_inputs"] - e["delta_energy"]) <= 1e-4 * e["gross_work"], p["name"]
