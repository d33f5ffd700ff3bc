"""The linear-algebra defaults chosen by measurement (benchmarks/RESULTS.md)."""
import pytest

import ocp
from ocp.solver.ipopt import ipopt_options


def _golf(pivtol=None, scaling="none"):
    sets = ["transcription.intervals=240", f"solver.scaling={scaling}"]
    if pivtol is not None:
        sets.append(f"solver.ipopt.mumps_pivtol={pivtol}")
    return ocp.load_config("configs/golf_swing.yaml", sets).solve(quiet=True)


def test_project_default_pivot_threshold_and_override(root, monkeypatch):
    """mumps_pivtol defaults to 1e-4, and solver.ipopt still overrides it."""
    monkeypatch.chdir(root)
    assert ipopt_options(ocp.load_config("configs/hager.yaml"), True)["ipopt"][
        "mumps_pivtol"] == 1e-4
    cfg = ocp.load_config("configs/hager.yaml", ["solver.ipopt.mumps_pivtol=1e-6"])
    assert ipopt_options(cfg, True)["ipopt"]["mumps_pivtol"] == 1e-6


def test_golf_swing_on_a_long_mesh_converges_in_few_iterations(root, monkeypatch):
    """Golf swing, Hermite-Simpson with 240 intervals, unscaled. With MUMPS pivot threshold 1e-6
    (Ipopt's default) iterative refinement of the KKT solves fails at many iterations and
    Ipopt takes 320 iterations (873 factorisations, measured); with the project's 1e-4 it
    takes 103 (149 factorisations). Asserted: <= 130 iterations, on the 59.92 m/s optimum
    that a cold start reaches at this mesh (the 120-interval config finds 61.65 m/s)."""
    monkeypatch.chdir(root)
    r = _golf()
    assert r.success and r.iterations <= 130
    assert abs(r.cost - 59.9247) < 1e-3


@pytest.mark.slow
def test_golf_swing_with_ipopts_pivot_threshold_needs_many_more_iterations(root, monkeypatch):
    """The counterpart of the test above: with mumps_pivtol 1e-6 the same (unscaled) solve
    needs more than twice the iterations (320 measured), at the same optimum."""
    monkeypatch.chdir(root)
    r = _golf(1e-6)
    assert r.success and r.iterations > 2 * 103
    assert abs(r.cost - 59.9247) < 1e-3


def test_scaling_from_bounds_keeps_the_long_mesh_on_the_coarse_mesh_optimum(root, monkeypatch):
    """Golf swing at 240 intervals with solver.scaling: bounds (as its config sets): states,
    controls and defects scaled to order one, Ipopt converges in 95 iterations (measured) to
    the 61.66 m/s optimum that the 120-interval config finds (unscaled it lands on 59.92 m/s,
    test above). Asserted: <= 110 iterations, cost within 1e-3 of 61.6592, and the
    Pontryagin checks pass, which needs the multipliers mapped back correctly
    (lam_g = S lam_hat, lam_x = z_hat / D)."""
    monkeypatch.chdir(root)
    r = _golf(scaling="bounds")
    assert r.success and r.iterations <= 110
    assert abs(r.cost - 61.6592) < 1e-3
    failed = {k: v for k, v in r.pmp.checks.items() if not v["pass"]}
    assert not failed, failed
