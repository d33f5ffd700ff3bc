"""Every shipped config solves to optimality and its cost matches the `expect` it cites."""
from __future__ import annotations

import pytest

from conftest import CONFIGS

import ocp


@pytest.mark.parametrize("path", CONFIGS, ids=[p.stem for p in CONFIGS])
def test_config_solves_and_matches_expected_cost(path, solve_config):
    """|J - J_ref| <= atol + rtol |J_ref| with J_ref and the tolerance from the config's
    `expect` block (each cites an analytic value, a publication, or a recorded run)."""
    cfg = ocp.load_config(path)
    assert cfg.expect is not None, f"{path.name} has no expect block"
    assert cfg.expect.source, f"{path.name}: expect.cost needs a source"
    r = solve_config(path.stem)
    assert r.status == "optimal", r.message
    e = cfg.expect
    assert abs(r.cost - e.cost) <= e.atol + e.rtol * abs(e.cost), (r.cost, e.cost)
    assert r.checks.max_defect < 1e-7
    assert r.checks.max_constraint_violation < 1e-7


@pytest.mark.parametrize("path", CONFIGS, ids=[p.stem for p in CONFIGS])
def test_optimum_reintegrates(path, solve_config):
    """Re-integrating x' = f(x, u) with CVODES from every node, with the collocation control,
    lands on the next node: the transcription solves the stated ODE. The tolerance is the
    scheme's local error at the config's mesh (trapezoidal O(h^3) is the loosest); where
    the invariants are enforced at every node the interval ends also carry the projection
    slack (of the same order), so the bound is 10x looser there."""
    r = solve_config(path.stem)
    tol = {"trapezoidal": 1e-2, "hermite-simpson": 1e-3, "radau": 1e-4}
    tol = tol[r.compiled.config.transcription.method]
    nlp = r.compiled.nlp
    if any(v.w_index["slack"].size for v in (nlp.phases or (nlp,))):
        tol *= 10
    err = r.checks.max_reintegration_error
    assert err is not None and err < tol
