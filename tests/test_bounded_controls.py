"""Bounded controls with known structure: bang-bang, bang-singular (costs and arcs)."""
from __future__ import annotations

import numpy as np


def test_min_time_double_integrator_switches_once_at_t1(solve_config):
    """Time-optimal rest-to-rest move: tf = 2 and u = +1 on [0, 1), -1 on (1, 2]. With 20
    Hermite-Simpson intervals the switch falls on a node; away from it the control sits on
    its bounds to 1e-6."""
    r = solve_config("min_time_double_integrator")
    assert abs(r.tf - 2.0) < 1e-6
    t, u = r.trajectory.t, r.trajectory.u[0]
    assert np.abs(u[t < 1 - 1e-6] - 1).max() < 1e-6
    assert np.abs(u[t > 1 + 1e-6] + 1).max() < 1e-6
    assert np.abs(r.trajectory.x[0] - np.where(t <= 1, t ** 2 / 2, 1 - (2 - t) ** 2 / 2)).max() < 1e-6


def test_singular_lq_bang_then_singular(solve_config):
    """min int x^2, x' = u, |u| <= 1, x(0) = 1: u = -1 on [0, 1) then the singular control
    u = 0 on [1, 2], so x = 1 - t then 0. With piecewise-constant controls (50 Hermite-Simpson
    intervals, the junction on a node) the states match to 1e-4 (1.4e-5 measured, at the
    junction); the control is off by at most 1e-3 in the two intervals next to the junction,
    where a junction transient decays by a factor ~0.27 per interval, and by less than 1e-4
    farther than 0.1 from it."""
    r = solve_config("singular_lq")
    t, x, u = r.trajectory.t, r.trajectory.x[0], r.trajectory.u[0]
    assert np.abs(x - np.maximum(1 - t, 0)).max() < 1e-4
    assert np.abs(u[t < 1 - 1e-9] + 1).max() < 1e-3
    assert np.abs(u[t > 1 + 1e-9]).max() < 1e-3
    assert np.abs(u[t < 0.9] + 1).max() < 1e-4 and np.abs(u[t > 1.1]).max() < 1e-4


def test_hermite_simpson_node_controls_ring_on_singular_arc(solve_config):
    """The reason piecewise-constant controls are needed: with free node and midpoint controls
    the singular arc of the same problem carries node/midpoint oscillations of order 0.1..1
    (measured by this project), while the piecewise-constant solution stays within 1e-4 of u = 0."""
    r = solve_config("singular_lq", "transcription.controls=node")
    t, U = r.trajectory.t_stage, r.trajectory.U[0]
    ringing = np.abs(U[t > 1.1]).max()
    assert ringing > 0.05


def test_catalyst_mixing_structure(solve_config):
    """Catalyst mixing (COPS 3.0): u = 1 before t1 = 0.136297, u = 0 after t2 = 0.725222,
    singular (strictly inside (0, 1)) in between. Checked 0.02 away from the junctions, to
    1e-3 on the bang arcs (|sigma| is small there, so the barrier keeps u ~ mu/|sigma| off)."""
    r = solve_config("catalyst_mixing")
    t, u = r.trajectory.t, r.trajectory.u[0]
    assert np.abs(u[t < 0.116] - 1).max() < 1e-3
    assert np.abs(u[(t > 0.745) & (t < 1)]).max() < 1e-3
    mid = u[(t > 0.156) & (t < 0.705)]
    assert mid.min() > 0.05 and mid.max() < 0.95
