"""Derivatives assembled per interval (ocp.assembly) and their compiled, cached C (ocp.codegen)."""
from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

import ocp
from ocp.nlp import codegen
from ocp.nlp.assembly import nlp_functions
from ocp.nlp.build import compile_config

CASES = [
    ("hager", ["transcription.method=radau", "transcription.intervals=6"]),
    ("goddard", ["transcription.intervals=12"]),                      # free tf, pc controls
    ("four_bar", ["transcription.intervals=8"]),                      # invariants at the nodes
    ("four_bar", ["transcription.intervals=8", "constraints.method=projection"]),   # slacks
    ("cart_pole", ["transcription.method=trapezoidal", "transcription.intervals=10"]),
    ("catalyst_mixing", ["transcription.intervals=10", "transcription.controls=node"]),
]


def _graph_and_interval(name, overrides, codegen_mode):
    nlp = compile_config(ocp.load_config(f"configs/{name}.yaml", overrides)).nlp
    graph, _, _ = nlp_functions(nlp, "graph")
    problem, opts, info = nlp_functions(nlp, "interval", codegen_mode)
    return nlp, graph, problem, opts, info


@pytest.mark.parametrize("name, overrides", CASES, ids=[f"{c[0]}-{i}" for i, c in
                                                        enumerate(CASES)])
def test_assembled_derivatives_equal_graph_ad(root, monkeypatch, tmp_path, name, overrides):
    """With z_k = A_k w + b_k, jac_g = blockdiag(dG_k/dz) A (plus the boundary rows), grad_f =
    s (grad phi + A^T dq/dz) and hess_L = A^T blockdiag(hess_z(s sigma q + mu.G)) A (plus the
    boundary terms) must equal CasADi's AD of the whole MX graph, entry by entry, at a random
    point with random multipliers (1e-9 relative to the largest entry), compiled or not."""
    monkeypatch.chdir(root)
    monkeypatch.setenv("OCP_CACHE_DIR", str(tmp_path))
    rng = np.random.default_rng(0)
    for mode in ("off", "auto"):
        nlp, graph, problem, opts, info = _graph_and_interval(name, overrides, mode)
        w = nlp.w0 + 0.1 * rng.standard_normal(nlp.w0.size)
        if nlp.w_index["tf"].size:
            w[nlp.w_index["tf"]] = abs(w[nlp.w_index["tf"]])
        lam_f, lam_g = 0.7, rng.standard_normal(nlp.lbg.size)
        x, g = graph["x"], graph["g"]
        lf, lg = ca.MX.sym("lf"), ca.MX.sym("lg", g.shape[0])
        ref = ca.Function("ref", [x, lf, lg],
                          [graph["f"], g, ca.gradient(graph["f"], x), ca.jacobian(g, x),
                           ca.triu(ca.hessian(lf * graph["f"] + ca.dot(lg, g), x)[0])])
        f0, g0, gf0, J0, H0 = [ca.DM(v).full() for v in ref(w, lam_f, lam_g)]
        f1, gf1 = [ca.DM(v).full() for v in opts["grad_f"](w, [])]
        g1, J1 = [ca.DM(v).full() for v in opts["jac_g"](w, [])]
        H1 = ca.DM(opts["hess_lag"](w, [], lam_f, lam_g)).full()
        for a, b in ((f0, f1), (g0, g1), (gf0, gf1), (J0, J1), (H0, H1)):
            assert a.shape == b.shape
            assert np.abs(a - b).max() <= 1e-9 * max(1.0, np.abs(a).max()), info


def test_compiled_library_is_cached_and_keyed_by_the_model(root, monkeypatch, tmp_path):
    """The first build compiles, the second (another N) loads the same library from the cache,
    a different model compiles its own; the libraries land in $OCP_CACHE_DIR."""
    monkeypatch.chdir(root)
    monkeypatch.setenv("OCP_CACHE_DIR", str(tmp_path))
    if codegen.compiler() is None:
        pytest.skip("no C compiler")
    infos = [_graph_and_interval(n, o, "on")[4] for n, o in (
        ("hager", ["transcription.intervals=5"]), ("hager", ["transcription.intervals=9"]),
        ("lqr_scalar", ["transcription.intervals=5"]))]
    assert [i["codegen"] for i in infos] == ["compiled", "cached", "compiled"]
    assert len(list(tmp_path.glob("ocp_*/lib.so"))) == 2
    assert len(list(tmp_path.glob("ocp_*/manifest.json"))) == 2


def test_without_a_compiler_auto_falls_back_and_on_is_an_input_error(root, monkeypatch,
                                                                      tmp_path):
    """codegen: auto evaluates the SX Functions when no compiler works (same cost); codegen: on
    is then an input error naming solver.codegen (exit 2, no traceback)."""
    import subprocess
    import sys
    monkeypatch.chdir(root)
    monkeypatch.setenv("OCP_CACHE_DIR", str(tmp_path))
    monkeypatch.setenv("PATH", "/nonexistent")
    monkeypatch.setenv("CC", "/nonexistent/cc")
    r = ocp.load_config("configs/hager.yaml").solve(quiet=True)
    assert r.timing["codegen"].startswith("unavailable") and abs(r.cost - 0.864164497769) < 1e-8
    p = subprocess.run([sys.executable, "-m", "ocp", "solve", "configs/hager.yaml", "--quiet",
                        "--out", str(tmp_path / "o"), "--set", "solver.codegen=on"],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "solver.codegen" in p.stderr and "Traceback" not in p.stderr


def test_unwritable_cache_builds_elsewhere(root, monkeypatch, tmp_path, capsys):
    """A cache path that cannot be a directory (here under a regular file) is not fatal: one
    warning line, the library is compiled in a private temporary directory, same cost."""
    monkeypatch.chdir(root)
    blocker = tmp_path / "file"
    blocker.write_text("")
    monkeypatch.setenv("OCP_CACHE_DIR", str(blocker / "cache"))
    if codegen.compiler() is None:
        pytest.skip("no C compiler")
    r = ocp.load_config("configs/hager.yaml").solve(quiet=True)
    assert r.timing["codegen"] == "compiled" and abs(r.cost - 0.864164497769) < 1e-8
    err = [line for line in capsys.readouterr().err.splitlines() if "codegen cache" in line]
    assert len(err) == 1 and "cannot create it" in err[0]
