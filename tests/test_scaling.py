"""Variable and defect scaling of the NLP (ocp.scaling): w = D w_hat, g_hat = S g."""
from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

import ocp
from ocp.nlp.assembly import nlp_functions
from ocp.nlp.scaling import from_bounds, scale_problem
from ocp.nlp.build import compile_config


def _nlp(name, overrides=()):
    return compile_config(ocp.load_config(f"configs/{name}.yaml", list(overrides))).nlp


def test_scales_come_from_the_bounds_and_defects_are_scaled_like_their_states(root,
                                                                             monkeypatch):
    """Cart-pole: x has bounds [-dmax, dmax] = [-2, 2] -> D = 2; th has only its final value
    pi -> D = pi; x_dot, th_dot have only zero boundary values and a zero guess -> D = 1;
    u has bounds [-20, 20] -> D = 20. Every defect row of a state carries S = 1 / D_state
    and any other constraint S = 1."""
    monkeypatch.chdir(root)
    nlp = _nlp("cart_pole", ["transcription.intervals=6"])
    sc = from_bounds(nlp)
    want = {0: 2.0, 1: np.pi, 2: 1.0, 3: 1.0}
    for i, d in want.items():
        ix = np.concatenate([nlp.w_index["x"][i].ravel(), nlp.w_index["X_int"][i].ravel()])
        assert np.allclose(sc.D[ix], d)
        assert np.allclose(sc.S[nlp.g_index["defect"][i].ravel()], 1.0 / d)
    assert np.allclose(sc.D[nlp.w_index["u"].ravel()], 20.0)
    other = np.setdiff1d(np.arange(sc.S.size), nlp.g_index["defect"].ravel())
    assert np.all(sc.S[other] == 1.0)   # none here: boundary values are bounds on w


@pytest.mark.parametrize("name, overrides", [
    ("golf_swing", ["transcription.intervals=4"]),            # mechanism, pc controls, slacks
    ("goddard", ["transcription.intervals=8"]),               # free final time
])
def test_scaled_derivatives_are_the_chain_rule_of_the_original(root, monkeypatch, name,
                                                               overrides):
    """With w = D w_hat and g_hat = S g: f_hat(w_hat) = f(D w_hat), grad f_hat = D grad f,
    jac g_hat = S J D and hess L_hat(w_hat, lam_hat) = D H(D w_hat, S lam_hat) D. Checked
    entry by entry at a random point (1e-12 relative), and for the plain graph (no
    derivative options), whose AD must give the same Jacobian."""
    monkeypatch.chdir(root)
    nlp = _nlp(name, overrides)
    sc = from_bounds(nlp)
    assert not sc.identity
    problem, opts, _ = nlp_functions(nlp, "interval", "off")
    sproblem, sopts = scale_problem(problem, opts, sc)
    rng = np.random.default_rng(1)
    wh = nlp.w0 / sc.D + 0.05 * rng.standard_normal(sc.D.size)
    w = sc.D * wh
    lam_f, lam = 0.3, rng.standard_normal(sc.S.size)
    D, S = sc.D, sc.S
    f0, gf0 = (ca.DM(v).full() for v in opts["grad_f"](w, []))
    g0, J0 = (ca.DM(v).full() for v in opts["jac_g"](w, []))
    H0 = ca.DM(opts["hess_lag"](w, [], lam_f, S * lam)).full()
    f1, gf1 = (ca.DM(v).full() for v in sopts["grad_f"](wh, []))
    g1, J1 = (ca.DM(v).full() for v in sopts["jac_g"](wh, []))
    H1 = ca.DM(sopts["hess_lag"](wh, [], lam_f, lam)).full()

    def close(a, b):
        return np.abs(a - b).max() <= 1e-12 * max(1.0, np.abs(a).max())
    assert close(f0, f1) and close(S[:, None] * g0, g1)
    assert close(D[:, None] * gf0, gf1)
    assert close(S[:, None] * J0 * D[None, :], J1)
    assert close(D[:, None] * H0 * D[None, :], H1)
    gproblem, _ = scale_problem(problem, {}, sc)
    Jg = ca.Function("J", [gproblem["x"]], [ca.jacobian(gproblem["g"], gproblem["x"])])
    assert close(ca.DM(Jg(wh)).full(), J1)


def test_scaled_and_unscaled_solves_agree_in_cost_and_multipliers(root, monkeypatch):
    """Cart-pole (40 intervals), a unique optimum: solver.scaling bounds and none reach the
    same cost (1e-9 relative), the same trajectory (1e-6), and, once mapped back with
    lam_g = S lam_hat and lam_x = z_hat / D, the same constraint multipliers and hence
    the same costates (1e-5 relative to their largest entry)."""
    monkeypatch.chdir(root)
    res = {s: ocp.load_config("configs/cart_pole.yaml",
                              ["transcription.intervals=40", f"solver.scaling={s}"]
                              ).solve(quiet=True) for s in ("bounds", "none")}
    a, b = res["bounds"], res["none"]
    assert a.success and b.success
    assert a.timing["scaling"] == "bounds" and b.timing["scaling"] == "none"
    assert abs(a.cost - b.cost) <= 1e-9 * abs(b.cost)
    assert np.abs(a.w - b.w).max() <= 1e-6 * max(1.0, np.abs(b.w).max())
    assert np.abs(a.lam_g - b.lam_g).max() <= 1e-5 * np.abs(b.lam_g).max()
    la, lb = a.pmp.costates.lam, b.pmp.costates.lam
    assert np.abs(la - lb).max() <= 1e-5 * np.abs(lb).max()


def test_a_problem_already_of_order_one_is_reported_unscaled(root, monkeypatch):
    """Catalyst mixing: every bound and guess is of magnitude 1 or 0, so D = S = 1 and
    solver.scaling: bounds hands Ipopt the NLP unchanged; the summary says so."""
    monkeypatch.chdir(root)
    nlp = _nlp("catalyst_mixing", ["transcription.intervals=10"])
    assert from_bounds(nlp).identity
    r = ocp.load_config("configs/catalyst_mixing.yaml",
                        ["transcription.intervals=10", "solver.scaling=bounds"]).solve(quiet=True)
    assert r.success and r.timing["scaling"] == "none"
