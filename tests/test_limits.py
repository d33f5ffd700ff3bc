"""Resource limits and non-finite constants (issue 12, finding 5 and the constant-folding point):
meshes too large for the machine, files that are not small regular files, and constant
sub-expressions that fold to inf or NaN are input errors (exit 2, one located line), found
before anything large is built or read."""
from __future__ import annotations

import os
import subprocess
import sys
import time

import casadi as ca
import pytest

from ocp.nlp import limits
from ocp.transcription.collocation import scheme
from ocp.frontend.config import load_config
from ocp.dae.index1 import build_dae
from ocp.errors import OcpError, Where
from ocp.frontend.expr import Scope, compile_expr
from ocp.model.compile import compile_model
from ocp.transcription.direct import resolve_controls, transcribe
from ocp.frontend.yamlio import MAX_FILE_BYTES, load_file, read_text

from test_bad_input import GOOD


def _ocp(*args, env=None, timeout=60):
    return subprocess.run([sys.executable, "-m", "ocp", *args], capture_output=True, text=True,
                          timeout=timeout, env={**os.environ, **(env or {})})


def _files(tmp_path, problem=GOOD, config="problem: p.yaml\n"):
    (tmp_path / "p.yaml").write_text(problem)
    (tmp_path / "c.yaml").write_text(config)
    return str(tmp_path / "c.yaml")


# --- meshes too large --------------------------------------------------------------------
@pytest.mark.parametrize("n", [10**8, 10**26])
def test_huge_mesh_is_refused_fast_with_the_estimate(tmp_path, n):
    """intervals 10^8 used to allocate for minutes and die with bad_alloc, 10^26 to end in a
    CasADi traceback: both are refused in seconds, naming the config file, the line and
    transcription.intervals, with the estimate and how to raise the limit."""
    cfg = _files(tmp_path, config=f"problem: p.yaml\ntranscription:\n  intervals: {n}\n")
    start = time.perf_counter()
    r = _ocp("solve", cfg, "--quiet", "--out", str(tmp_path / "out"))
    assert time.perf_counter() - start < 30
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert f"{cfg}:3:3: transcription.intervals: " in r.stderr
    assert "need an estimated" in r.stderr and "variables" in r.stderr
    assert "Jacobian" in r.stderr and "OCP_MAX_MEMORY_GB" in r.stderr
    assert not (tmp_path / "out").exists()


def test_limit_comes_from_the_environment(tmp_path):
    """OCP_MAX_MEMORY_GB lowers the limit (10,000 intervals of the toy problem refused at
    0.3 GB, the message naming the variable) and 'inf' lifts it; --set intervals gives no
    line (the key did not come from the file)."""
    cfg = _files(tmp_path)
    r = _ocp("solve", cfg, "--quiet", "--out", str(tmp_path / "out"),
             "--set", "transcription.intervals=10000", env={"OCP_MAX_MEMORY_GB": "0.3"})
    assert r.returncode == 2, r.stderr
    assert f"{cfg}: transcription.intervals: 10,000 intervals" in r.stderr
    assert "over the limit of 0.3 GB (OCP_MAX_MEMORY_GB=0.3)" in r.stderr
    r = _ocp("solve", cfg, "--quiet", "--out", str(tmp_path / "out"),
             "--set", "transcription.intervals=20", env={"OCP_MAX_MEMORY_GB": "inf"})
    assert r.returncode == 0, r.stderr


@pytest.mark.parametrize("value", ["lots", "0", "-1", "nan"])
def test_bad_limit_value_is_an_input_error(tmp_path, value):
    """A value of OCP_MAX_MEMORY_GB that is not a positive number: exit 2, one line naming
    the variable, no traceback."""
    r = _ocp("solve", _files(tmp_path), "--quiet", "--out", str(tmp_path / "out"),
             env={"OCP_MAX_MEMORY_GB": value})
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "OCP_MAX_MEMORY_GB" in r.stderr and "positive number" in r.stderr


def test_mesh_refinement_max_intervals_is_checked(tmp_path):
    """mesh_refinement.max_intervals is checked against the same limit before the first
    solve: the error names that key and its line."""
    cfg = _files(tmp_path, config="problem: p.yaml\nmesh_refinement:\n  tolerance: 1.0e-6\n"
                                  "  max_intervals: 100000000\n")
    r = _ocp("solve", cfg, "--quiet", "--out", str(tmp_path / "out"))
    assert r.returncode == 2, r.stderr
    assert f"{cfg}:4:3: mesh_refinement.max_intervals: 100,000,000 intervals" in r.stderr


def _built(root, name, **over):
    cfg = load_config(root / f"configs/{name}.yaml")
    dae = build_dae(compile_model(cfg.problem), cfg.constraints)
    method, degree = over.get("method", cfg.transcription.method), over.get("degree", 3)
    sc = scheme(method, degree)
    controls = resolve_controls(dae, over.get("controls", cfg.transcription.controls))
    return dae, sc, controls


@pytest.mark.parametrize("name, over", [
    ("cart_pole", {}), ("cart_pole", {"controls": "piecewise-constant"}),
    ("cart_pole", {"method": "radau", "degree": 3}), ("cart_pole", {"method": "trapezoidal"}),
    ("four_bar", {}), ("four_bar", {"method": "radau", "degree": 4}),
    ("golf_swing", {}), ("goddard", {}),
])
def test_estimate_counts_the_nlp_that_is_built(root, name, over):
    """The estimate's variables and constraints are exactly those of the NLP transcribe
    builds, and its nonzero bounds are at least the real Jacobian and Hessian nonzeros
    (interval assembly), for several schemes and control modes."""
    from ocp.nlp.assembly import nlp_functions
    dae, sc, controls = _built(root, name, **over)
    N = 7
    est = limits.estimate(dae, sc, N, controls)
    nlp = transcribe(dae, sc, N, controls)
    assert est.variables == nlp.w0.size and est.constraints == nlp.lbg.size
    _, opts, _ = nlp_functions(nlp, "interval", "off")
    assert opts["jac_g"].sparsity_out(1).nnz() <= est.jacobian_nonzeros
    assert opts["hess_lag"].sparsity_out(0).nnz() <= est.hessian_nonzeros + est.variables


def test_estimate_is_monotone_and_does_not_overflow(root):
    """Memory grows with the mesh, and N = 10^26 gives a finite float, not an overflow."""
    dae, sc, controls = _built(root, "cart_pole")
    sizes = [limits.estimate(dae, sc, n, controls).memory_bytes for n in (1, 10, 10**4, 10**26)]
    assert sizes == sorted(sizes) and sizes[-1] < float("inf")


# --- files that are not small regular files ----------------------------------------------
def test_two_gigabyte_file_is_refused_without_reading(tmp_path):
    """A 2 GB (sparse) config is refused from its size in well under a second, not read."""
    big = tmp_path / "big.yaml"
    with open(big, "wb") as f:
        f.truncate(2 * 2**30)
    start = time.perf_counter()
    with pytest.raises(OcpError, match="larger than 5 MiB"):
        load_file(big)
    assert time.perf_counter() - start < 1.0
    r = _ocp("solve", str(big), "--quiet")
    assert r.returncode == 2 and "Traceback" not in r.stderr and "big.yaml" in r.stderr


def test_file_cap_is_exact(tmp_path):
    """MAX_FILE_BYTES bytes are read; one byte more is refused."""
    f = tmp_path / "f.yaml"
    f.write_bytes(b"#" * MAX_FILE_BYTES)
    assert len(read_text(f)) == MAX_FILE_BYTES
    f.write_bytes(b"#" * (MAX_FILE_BYTES + 1))
    with pytest.raises(OcpError, match="larger than"):
        read_text(f)


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="no /dev/zero")
def test_dev_zero_is_refused(tmp_path):
    """/dev/zero as the config path or as the problem path: exit 2 at once, the message says
    it is not a regular file (it used to be read until memory ran out)."""
    r = _ocp("solve", "/dev/zero", "--quiet", timeout=20)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "/dev/zero: cannot read file: it is a device, not a regular file" in r.stderr
    cfg = _files(tmp_path, config="problem: /dev/zero\n")
    r = _ocp("solve", cfg, "--quiet", timeout=20)
    assert r.returncode == 2 and f"{cfg}:1:" in r.stderr and "not a regular file" in r.stderr


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs")
def test_fifo_and_directory_are_refused_without_blocking(tmp_path):
    """A FIFO (opening it would block until a writer comes) and a directory are refused
    from their type, before any open."""
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    with pytest.raises(OcpError, match="it is a FIFO, not a regular file"):
        load_file(fifo)
    with pytest.raises(OcpError, match="it is a directory, not a regular file"):
        load_file(tmp_path)


# --- constants that fold to inf or NaN ---------------------------------------------------
@pytest.mark.parametrize("text, fragment", [
    ("x + 1/0", "division by zero in '1 / 0'"),
    ("log(0) * x", "'log(0)' evaluates to -inf"),
    ("sqrt(-1) + x", "'sqrt(-1)' evaluates to nan"),
    ("p/(p - 1) * x", "division by zero in 'p / (p - 1)'"),
    ("x / (p - p)", "division by zero"),
    ("exp(1000) * x", "'exp(1000)' evaluates to inf"),
    ("0^-1 * x", "evaluates to inf"),
])
def test_non_finite_constant_subexpressions_are_refused(text, fragment):
    """A constant sub-expression folding to inf or NaN is a located error naming it."""
    W = Where("p.yaml", 7, 6, "dynamics.x")
    with pytest.raises(OcpError) as err:
        compile_expr(text, Scope({"x": ca.SX.sym("x"), "p": 1.0}), W)
    assert str(err.value).startswith("p.yaml:7:6: dynamics.x: ") and fragment in str(err.value)


@pytest.mark.parametrize("text", ["1/x", "x^-1", "if_else(x > 0, 1/x, 0)", "x*0 + 1",
                                  "log(p) * x", "sqrt(x)", "p/(p + 1)"])
def test_legitimate_expressions_still_compile(text):
    """Symbolic divisions and finite constants are untouched by the check."""
    compile_expr(text, Scope({"x": ca.SX.sym("x"), "p": 1.0}), Where("p.yaml", 1, 1, "k"))


@pytest.mark.parametrize("what, old, new, key", [
    ("dynamics", "  x: u\n", "  x: u + 1/0\n", "p.yaml:7:3: dynamics.x: division by zero"),
    ("cost", '"u^2"', '"u^2 + log(0)*x"', "objective.running: 'log(0)' evaluates to -inf"),
    ("path constraint", "time:", "path_constraints:\n  c: \"sqrt(-1)*x <= 1\"\ntime:",
     "path_constraints.c: 'sqrt(-1)' evaluates to nan"),
    ("parameter", "states:", "parameters: {p: 1}\nstates:",
     "dynamics.x: division by zero in 'u * p / (p - 1)'"),
])
def test_non_finite_constants_fail_the_solve_as_input_errors(tmp_path, what, old, new, key):
    """1/0 in the dynamics, log(0) in the cost, sqrt(-1) in a path constraint, p/(p - 1) with
    p = 1: exit 2 naming the key, not a solve ending in invalid_number."""
    problem = GOOD.replace(old, new)
    if what == "parameter":
        problem = problem.replace("  x: u\n", "  x: u*p/(p - 1)\n")
    assert problem != GOOD
    r = _ocp("solve", _files(tmp_path, problem), "--quiet", "--out", str(tmp_path / "out"))
    assert r.returncode == 2, r.stderr
    assert key in r.stderr and "Traceback" not in r.stderr
