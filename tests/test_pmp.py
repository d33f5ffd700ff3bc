"""Pontryagin certificate: costates against analytic ones (with their rates), switching
structure against published values, and every check's pass/fail on the shipped problems."""
from __future__ import annotations

import json

import numpy as np
import pytest

E3 = np.exp(3.0)


def _slope(Ns, errs):
    return np.polyfit(np.log(1.0 / np.array(Ns)), np.log(errs), 1)[0]


@pytest.mark.parametrize("method, overrides, order", [
    ("trapezoidal", (), 1.7),
    ("hermite-simpson", (), 3.7),
    ("radau", ("transcription.degree=3",), 4.7),
])
def test_hager_costate_error_falls_at_scheme_rate(solve_config, method, overrides, order):
    """Hager: lambda*(t) = -u*(t) = -2 (e^(3t) - e^3) / (e^(3t/2) (2 + e^3)). The node costates
    (discrete adjoint from the interval Lagrangians) converge at the scheme's order: measured
    slopes 1.9 / 4.0 / 5.0 over N = 4..32 (asserted >= 1.7 / 3.7 / 4.7)."""
    Ns, errs = [4, 8, 16, 32], []
    for N in Ns:
        r = solve_config("hager", f"transcription.method={method}", f"transcription.intervals={N}",
                         *overrides)
        t = r.pmp.costates.t
        exact = -2 * (np.exp(3 * t) - E3) / (np.exp(1.5 * t) * (2 + E3))
        errs.append(np.abs(r.pmp.costates.lam[0] - exact).max())
    assert _slope(Ns, errs) > order, errs


@pytest.mark.parametrize("method, order", [("hermite-simpson", 3.7), ("radau", 4.7)])
def test_lqr_costate_error_falls_at_scheme_rate(solve_config, method, order):
    """Scalar LQR with a terminal weight: the node costates approach lambda* = P x* =
    (3 e^(4 - 2t) - e^(2t)) / (1 + e^4) at the scheme's rate over N = 5..40 (Hermite-Simpson
    order 4, Radau degree 3 order 5; asserted 3.7 and 4.7); transversality lambda(tf) =
    s_f x(tf) is part of that."""
    Ns, errs = [5, 10, 20, 40], []
    for N in Ns:
        r = solve_config("lqr_scalar", f"transcription.method={method}",
                         f"transcription.intervals={N}")
        t = r.pmp.costates.t
        exact = (3 * np.exp(4 - 2 * t) - np.exp(2 * t)) / (1 + np.exp(4))
        errs.append(np.abs(r.pmp.costates.lam[0] - exact).max())
    assert _slope(Ns, errs) > order, errs


def test_lqr_costate_is_riccati(solve_config):
    """Scalar LQR: lambda*(t) = P(t) x*(t) = (3 e^(4 - 2t) - e^(2t)) / (1 + e^4); Hermite-Simpson
    with 40 intervals gives it to 1e-6 at the nodes (1.6e-8 measured); the control law
    u* = -lambda (b = r = 1) holds to 1e-3 (6e-4 measured: Hermite-Simpson node controls
    converge at order 2, the costates at order 4)."""
    r = solve_config("lqr_scalar")
    t = r.pmp.costates.t
    exact = (3 * np.exp(4 - 2 * t) - np.exp(2 * t)) / (1 + np.exp(4))
    assert np.abs(r.pmp.costates.lam[0] - exact).max() < 1e-6
    assert np.abs(r.trajectory.u[0] + r.pmp.costates.lam[0]).max() < 1e-3


def test_bryson_denham_costate_with_jumps(solve_config):
    """Bryson-Denham (l = 1/9), direct adjoining: lambda_x = +18 on [0, 1/3), 0 on the boundary
    arc, -18 on (2/3, 1]; lambda_v = 6 (1 - 3t), 0, 6 (3t - 2). Checked away from the junctions
    (one interval) to 1e-3 relative to 18."""
    r = solve_config("bryson_denham")
    t, lam = r.pmp.costates.t, r.pmp.costates.lam
    h = t[1] - t[0]
    a, b, c = t < 1 / 3 - h, (t > 1 / 3 + h) & (t < 2 / 3 - h), t > 2 / 3 + h
    assert np.abs(lam[0, a] - 18).max() < 0.018 and np.abs(lam[0, c] + 18).max() < 0.018
    assert np.abs(lam[0, b]).max() < 0.018
    assert np.abs(lam[1, a] - 6 * (1 - 3 * t[a])).max() < 0.018
    assert np.abs(lam[1, c] - 6 * (3 * t[c] - 2)).max() < 0.018


SMOOTH = ["hager", "lqr_scalar", "bryson_denham", "brachistochrone", "cart_pole", "four_bar",
          "catalyst_mixing", "goddard", "min_time_double_integrator", "singular_lq", "fuller"]


@pytest.mark.parametrize("name", SMOOTH)
def test_every_pmp_check_passes(solve_config, name):
    """Each Pontryagin check (H constant on autonomous problems, H = -dPhi/dtf at a free final
    time, dH/du = 0 where u is interior, u = argmin H over the bounds, lambda' = -dH/dx,
    lambda(tf) = dphi/dx + multipliers) passes at its stated tolerance."""
    checks = solve_config(name).pmp.checks
    failed = {k: v for k, v in checks.items() if not v["pass"]}
    assert not failed, failed


def _arcs(r, control):
    a = r.pmp.arcs[control]
    return [x["kind"] for x in a["arcs"]], [s["t"] for s in a["switching_times"]], a


def test_min_time_double_integrator_one_switch_at_1(solve_config):
    """Bang-bang: upper then lower, one switch at t = 1 (within one interval, h = 0.1), and
    H = -dPhi/dtf = -1 along the solution (the free-final-time condition)."""
    r = solve_config("min_time_double_integrator")
    kinds, ts, _ = _arcs(r, "u")
    assert kinds == ["upper", "lower"] and abs(ts[0] - 1.0) <= 0.1
    assert r.pmp.checks["hamiltonian_free_final_time"]["pass"]


def test_singular_lq_bang_then_singular(solve_config):
    """u = -1 (lower) then singular u = 0 from t = 1 (within one interval, h = 0.04); the
    singular law u_s = 0 (from sigma'' = -2u = 0) matches the NLP control and the Legendre-
    Clebsch coefficient -d(sigma'')/du = 2 > 0; lambda = (1 - t)^2 on [0, 1] to 1e-4."""
    r = solve_config("singular_lq")
    kinds, ts, a = _arcs(r, "u")
    assert kinds == ["lower", "singular"] and abs(ts[0] - 1.0) <= 0.04 + 1e-9
    sa = a["singular_arcs"][0]
    assert sa["max_law_error"] < 1e-3 and sa["glc_ok"] and abs(sa["glc_min"] - 2.0) < 1e-6
    t, lam = r.pmp.costates.t, r.pmp.costates.lam[0]
    first = t <= 1.0
    assert np.abs(lam[first] - (1 - t[first]) ** 2).max() < 1e-4


def test_catalyst_mixing_structure_and_costates(solve_config):
    """COPS catalyst mixing: upper -> singular -> lower with t1 = 0.136297, t2 = 0.725222 within
    one interval (h = 0.01); lambda(0) = (0.951944, 0.899995) to 1e-4; on the singular arc the
    feedback law matches the piecewise-constant control to 2e-2 of the range and the
    Legendre-Clebsch coefficient is positive."""
    r = solve_config("catalyst_mixing")
    kinds, ts, a = _arcs(r, "u")
    assert kinds == ["upper", "singular", "lower"]
    assert abs(ts[0] - 0.136297) <= 0.01 and abs(ts[1] - 0.725222) <= 0.01
    assert np.allclose(r.pmp.costates.lam[:, 0], [0.951944, 0.899995], atol=1e-4)
    sa = a["singular_arcs"][0]
    assert sa["max_law_error"] < 2e-2 and sa["glc_ok"]


def test_goddard_bang_singular_bang(solve_config):
    """Goddard (COPS 3.0): T = Tmax -> singular -> 0 with t2 = 0.07268 within one interval
    (trapezoidal, 400 piecewise-constant intervals, h ~ 5e-4) and t1 = 0.02351 within two
    (measured 0.02286 with trapezoidal 400, Hermite-Simpson 200 and 400, Radau 200: the cost is
    flat in t1); lambda(0) = (-4.5729, -0.17430, -0.06225) (for J = -h(tf))
    to 0.5 %."""
    r = solve_config("goddard")
    kinds, ts, a = _arcs(r, "T")
    h = r.trajectory.h.max()
    assert kinds == ["upper", "singular", "lower"]
    assert abs(ts[1] - 0.07268) <= h and abs(ts[0] - 0.02351) <= 2 * h
    assert np.allclose(r.pmp.costates.lam[:, 0], [-4.5729, -0.17430, -0.06225], rtol=5e-3)
    assert a["singular_arcs"][0]["glc_ok"]


def test_fuller_chattering_reported(solve_config):
    """Fuller's problem chatters: switches accumulate geometrically (ratio 0.2421) into a
    singular arc. The report says chattering, and the first switching times match the
    analytic 0.10289, 0.23069, 0.26163 within one interval (h = 0.005)."""
    r = solve_config("fuller")
    kinds, ts, a = _arcs(r, "w")
    assert a["chattering"] is True
    assert np.allclose(ts[:3], [0.10289, 0.23069, 0.26163], atol=0.005)


def test_summary_has_pmp_and_arcs(solve_config, tmp_path):
    """summary.json: `pmp` maps each check to {value, tol, pass}; `arcs` maps each bounded
    control to {chattering, arcs: [{kind, start, end}]}; solution.npz has the costates."""
    from ocp.output.report import save
    save(solve_config("catalyst_mixing"), tmp_path)
    s = json.loads((tmp_path / "summary.json").read_text())
    for check in s["pmp"].values():
        assert {"value", "tol", "pass"} <= set(check)
    arcs = s["arcs"]["u"]
    assert isinstance(arcs["chattering"], bool)
    assert all({"kind", "start", "end"} <= set(a) for a in arcs["arcs"])
    sol = np.load(tmp_path / "solution.npz")
    assert sol["costate/x1"].shape == sol["t"].shape
