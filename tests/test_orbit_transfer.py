"""The dymos two-burn orbit raise (issue 13: a multi-burn orbit transfer with a coast phase),
configs/finite_burn_orbit_raise.yaml: burn1, coast, burn2 from the circular orbit r = 1 DU to
r = 3 DU in canonical units (mu = 1), least delta-v.

Source of the statement and of the asserted number: OpenMDAO/dymos,
dymos/examples/finite_burn_orbit_raise/finite_burn_eom.py (the ODE) and
dymos/examples/finite_burn_orbit_raise/test/test_ex_two_burn_orbit_raise.py (phases, bounds,
linkages, objective; ``assert_near_equal(deltav[-1], 0.3995, tolerance=2.0E-3)``, the only
value the dymos tests assert). Everything else below is checked against analytic facts of the
problem (rocket equation, Kepler invariants, Hohmann bound, costate equations), not recorded
numbers, except where a docstring says "recorded".
"""
from __future__ import annotations

import math
import textwrap

import numpy as np
import pytest

import ocp

C = 1.5          # exhaust velocity, DU/TU (dymos traj parameter c)
A0 = 0.1         # initial thrust acceleration, DU/TU^2 (burn1 accel fix_initial at 0.1)
R_TARGET = 3.0   # final radius, DU (r_target=3.0)
DYMOS_DV, DYMOS_RTOL = 0.3995, 2.0e-3


@pytest.fixture(scope="module")
def raise_(root):
    return ocp.load_config(root / "configs/finite_burn_orbit_raise.yaml").solve(quiet=True)


def _phase(result, name):
    return next(p for p in result.phases if p.problem.endswith("." + name))


def _state(phase, name):
    return phase.trajectory.x[phase.compiled.model.state_names.index(name)]


def _lam(phase, name):
    return phase.pmp.costates.lam[phase.compiled.model.state_names.index(name)]


def test_delta_v_is_dymos_value(raise_):
    """J = deltav(tf) = 0.3995 within rtol 2e-3 (dymos's assertion), the cost is the last
    phase's final deltav, and it agrees to 1e-7 relative with the mesh limit 0.39948783 (recorded
    here: Radau 80 x degree 4 gives 0.3994878273, Hermite-Simpson 80 0.3994878243)."""
    r = raise_
    assert r.status == "optimal", r.message
    assert [p.problem.split(".")[-1] for p in r.phases] == ["burn1", "coast", "burn2"]
    assert abs(r.cost - DYMOS_DV) <= DYMOS_RTOL * DYMOS_DV
    assert abs(_state(_phase(r, "burn2"), "deltav")[-1] - r.cost) < 1e-12
    assert abs(r.cost - 0.39948783) <= 1e-7 * 0.39948783
    assert r.checks.max_defect < 1e-8 and r.checks.max_constraint_violation < 1e-8


def test_end_state_is_the_target_circular_orbit(raise_):
    """At tf: r = 3, vr = 0, vt = sqrt(mu/r) = sqrt(1/3) (burn2's fix_final states); the phases
    are contiguous in time (the dymos time linkage) and their durations lie in dymos's
    duration bounds (burn1 [0.5, 10], coast [0.5, 50], burn2 [0.5, 10]). Times recorded here
    (mesh-converged to the digits given; dymos asserts none): burn1 ends at 2.2348, the coast
    at 9.6134, tf = 10.8857 TU."""
    b1, co, b2 = (_phase(raise_, n) for n in ("burn1", "coast", "burn2"))
    assert abs(_state(b2, "r")[-1] - R_TARGET) < 1e-9
    assert abs(_state(b2, "vr")[-1]) < 1e-9
    assert abs(_state(b2, "vt")[-1] - math.sqrt(1 / R_TARGET)) < 1e-9
    assert b1.trajectory.t[0] == 0.0
    assert abs(co.trajectory.t[0] - b1.trajectory.t[-1]) < 1e-12
    assert abs(b2.trajectory.t[0] - co.trajectory.t[-1]) < 1e-12
    d1, dc, d2 = (p.trajectory.t[-1] - p.trajectory.t[0] for p in (b1, co, b2))
    assert 0.5 <= d1 <= 10 and 0.5 <= dc <= 50 and 0.5 <= d2 <= 10
    assert abs(b1.tf - 2.2348) < 1e-4 and abs(co.tf - 9.6134) < 1e-4
    assert abs(b2.tf - 10.8857) < 1e-4


def test_rocket_equation_across_the_coast(raise_):
    """accel' = accel^2/c and deltav' = accel integrate to 1/accel = 1/a0 - t/c and
    deltav = c ln(accel/a0) on a burn. With accel linked burn1.final -> burn2.initial (skipping
    the coast, which has no accel) and deltav continuous through the coast (deltav' = 0),
    deltav(tf) = c ln(accel(tf)/a0) = -c ln(1 - a0 (T1 + T2)/c), T1, T2 the burn durations
    (to 1e-8: the Radau degree-3 quadrature error of these smooth arcs)."""
    b1, co, b2 = (_phase(raise_, n) for n in ("burn1", "coast", "burn2"))
    assert abs(_state(b2, "accel")[0] - _state(b1, "accel")[-1]) < 1e-12
    dv_coast = _state(co, "deltav")
    assert np.ptp(dv_coast) < 1e-12 and abs(dv_coast[0] - _state(b1, "deltav")[-1]) < 1e-12
    T = sum(p.trajectory.t[-1] - p.trajectory.t[0] for p in (b1, b2))
    dv = raise_.cost
    assert abs(dv - C * math.log(_state(b2, "accel")[-1] / A0)) < 1e-8
    assert abs(dv + C * math.log(1 - A0 * T / C)) < 1e-8


def test_coast_is_a_kepler_arc_and_beats_no_hohmann(raise_):
    """On the coast (no thrust) the angular momentum r vt and the energy (vr^2 + vt^2)/2 - 1/r
    are constant (to 1e-7 at the nodes). The impulsive Hohmann transfer 1 -> 3 DU is the lower
    bound, dv_H = (sqrt(2*3/4) - 1) + sqrt(1/3) (1 - sqrt(2/4)) = 0.393847; the finite burns pay
    a gravity loss of 1.43 % over it (between 0 and 2 %)."""
    co = _phase(raise_, "coast")
    r, vr, vt = (_state(co, n) for n in ("r", "vr", "vt"))
    assert np.ptp(r * vt) < 1e-7
    assert np.ptp(0.5 * (vr**2 + vt**2) - 1 / r) < 1e-7
    dv_h = (math.sqrt(1.5) - 1) + math.sqrt(1 / 3) * (1 - math.sqrt(0.5))
    assert abs(dv_h - 0.393847) < 1e-6
    assert 0 < raise_.cost / dv_h - 1 < 0.02


def test_pontryagin_checks_per_phase(raise_):
    """Every phase passes its Pontryagin certificate (stationarity and minimum condition in the
    burns; the coast has no control, so only the H and costate checks; transversality and the
    free-time condition with the linkage multipliers). Analytic costates: deltav enters neither
    f nor any constraint but the cost, so lambda_deltav = dJ/ddeltav(tf) = 1 on every phase;
    theta is cyclic and free at tf, so lambda_theta = 0; accel is free at tf, so
    lambda_accel(tf) = 0, and its costate is continuous across the coast through the
    skip linkage: its row g = burn1.final.accel - burn2.initial.accel = 0 with multiplier nu
    enters the Lagrangian as nu g, so (the sign opposite to a continuity row
    x_next - x_prev, lambda = -nu) lambda_accel(burn1 end) = lambda_accel(burn2 start) = +nu
    (each to 1e-6)."""
    from ocp.output.serialise import summary
    phases = {n: _phase(raise_, n) for n in ("burn1", "coast", "burn2")}
    for name, p in phases.items():
        failed = {k: c for k, c in p.pmp.checks.items() if not c["pass"]}
        assert not failed, (name, failed)
        assert np.abs(_lam(p, "deltav") - 1).max() < 1e-6
        assert np.abs(_lam(p, "theta")).max() < 1e-6
    assert {"stationarity", "minimum_condition"} <= set(phases["burn1"].pmp.checks)
    assert {"stationarity", "minimum_condition"} <= set(phases["burn2"].pmp.checks)
    assert not {"stationarity", "minimum_condition"} & set(phases["coast"].pmp.checks)
    lam_end1, lam_start2 = _lam(phases["burn1"], "accel")[-1], _lam(phases["burn2"], "accel")[0]
    nu = summary(raise_)["linkages"]["linkages[0]"]["multiplier"][0]
    assert abs(lam_end1 - lam_start2) < 1e-6 and abs(lam_end1 - nu) < 1e-6
    assert abs(_lam(phases["burn2"], "accel")[-1]) < 1e-6


def test_interval_derivatives_use_each_phase_own_dynamics(tmp_path):
    """x' = u on [0, 1], x' = 2u on [1, 2], x(0) = 0, x(2) = 1, min int u^2: u = 1/5 then 2/5,
    J = 1/5 (analytic, Lagrange: u_b = 2 u_a, u_a + 2 u_b = 1), with the default interval
    derivatives: each phase's own (they were keyed by the interval Function's name, the same
    in every phase, so both phases got x' = 2u: J = 1/8 with phase a's defect 2.5e-2)."""
    (tmp_path / "p.yaml").write_text(textwrap.dedent("""\
        name: two_plants
        states: {x: {}}
        controls: {u: {}}
        dynamics: {x: u}
        phases:
          a: {states: {x: {initial: 0}}, time: {final: 1}}
          b: {dynamics: {x: "2*u"}, states: {x: {final: 1}}, time: {final: 2}}
        objective: {running: "u^2"}
        """))
    (tmp_path / "c.yaml").write_text(
        "problem: p.yaml\ntranscription: {method: hermite-simpson, intervals: 10}\n")
    r = ocp.load_config(tmp_path / "c.yaml").solve(quiet=True)
    assert abs(r.cost - 0.2) < 1e-9 and r.checks.max_defect < 1e-9
