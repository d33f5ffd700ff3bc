"""Input crafted to reach a traceback (issue 12, the attacker's review): YAML tags, dates and
5000-digit integers in files and --set, problem names that are paths or terminal escapes, an
empty --out, and the Pontryagin checks of an iterate far from optimal."""
from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from test_bad_input import GOOD


def _run(tmp_path, problem: str, *args, config="problem: p.yaml\n"):
    (tmp_path / "p.yaml").write_text(problem)
    (tmp_path / "c.yaml").write_text(config)
    return subprocess.run([sys.executable, "-m", "ocp", "solve", str(tmp_path / "c.yaml"),
                           "--quiet", "--out", str(tmp_path / "out"), *args],
                          capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("value, message", [
    ("!!python/object:os.system x", "not os.system"),
    ("!!binary aGVsbG8=", "not binary"),
    ("2001-13-45", "not timestamp"),
    ("1" + "0" * 5000, "cannot read this value"),
])
def test_values_a_file_may_not_hold(tmp_path, value, message):
    """A YAML tag (python/object, binary), a date and an integer of 5000 digits are located
    input errors in a problem file and through --set, never constructed, never a traceback."""
    p = _run(tmp_path, GOOD + f"description: {value}\n")
    assert p.returncode == 2 and message in p.stderr and "p.yaml:10:" in p.stderr, p.stderr
    p = _run(tmp_path, GOOD, "--set", f"description={value}")
    assert p.returncode == 2 and message in p.stderr and "Traceback" not in p.stderr, p.stderr


@pytest.mark.parametrize("name", ["../../evil", "/tmp/x", "a\x1b[31mb", "a\u202eb", ".hidden",
                                  "x" * 101])
def test_problem_names_are_plain_file_names(tmp_path, name):
    """The problem's name names results/<name> and is printed: a path, an escape sequence, a
    bidi override, a hidden name or an over-long one is an input error (exit 2), and nothing
    is written outside the working directory."""
    import json
    (tmp_path / "p.yaml").write_text(GOOD.replace("name: toy", f"name: {json.dumps(name)}"))
    (tmp_path / "c.yaml").write_text("problem: p.yaml\n")
    p = subprocess.run([sys.executable, "-m", "ocp", "solve", "c.yaml", "--quiet"],
                       capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert p.returncode == 2 and "not a valid problem name" in p.stderr, p.stderr
    assert "\x1b" not in p.stderr and "\u202e" not in p.stderr
    assert sorted(x.name for x in tmp_path.iterdir()) == ["c.yaml", "p.yaml"]


def test_empty_out_is_an_input_error(tmp_path):
    """--out '' is refused (it used to fall back silently to the config's output)."""
    (tmp_path / "p.yaml").write_text(GOOD)
    (tmp_path / "c.yaml").write_text("problem: p.yaml\n")
    p = subprocess.run([sys.executable, "-m", "ocp", "solve", str(tmp_path / "c.yaml"),
                        "--out", ""], capture_output=True, text=True, timeout=60)
    assert p.returncode == 2 and "--out is empty" in p.stderr


def test_pmp_checks_of_a_far_from_optimal_iterate(root):
    """Stopped after 5 iterations the golf swing's controls satisfy the minimum condition at
    no node, so no node is left to measure H's spread on: the check is NaN and fails, it
    does not raise (it was 'zero-size array to reduction operation' in analysis_errors)."""
    import ocp
    r = ocp.load_config(root / "configs/golf_swing.yaml",
                        ["solver.ipopt.max_iter=5", "solver.codegen=off"]).solve(quiet=True)
    assert r.status == "iteration_limit" and r.analysis_errors == ()
    h = r.pmp.checks["hamiltonian_constant"]
    assert np.isnan(h["value"]) and h["pass"] is False


@pytest.mark.parametrize("key", ["expect.cost", "expect.rtol", "solver.ipopt.tol",
                                 "constraints.alpha", "solver.ipopt.max_iter"])
def test_four_thousand_digit_numbers(tmp_path, key):
    """A 4000-digit integer (under Python's 4300-digit parsing limit, far over a float) is a
    located input error wherever a number is read, with the number elided in the message."""
    p = _run(tmp_path, GOOD, "--set", f"{key}=" + "9" * 4000,
             config="problem: p.yaml\nexpect: {cost: 1}\n")
    assert p.returncode == 2 and "Traceback" not in p.stderr, p.stderr
    assert "9" * 100 not in p.stderr and "4000 digits" in p.stderr


def test_mapping_tags_are_refused(tmp_path):
    """A tag on a mapping or a list (!!set, !!python/object:os.system {...}, !!omap) is a
    located input error, like a tag on a scalar, never data built under another type."""
    for tag in ("!!set", "!!python/object:os.system", "!!omap"):
        p = _run(tmp_path, GOOD.replace("dynamics:\n  x: u\n", f"dynamics: {tag} {{x: u}}\n"))
        assert p.returncode == 2 and "plain" in p.stderr, (tag, p.stderr)


def test_outputs_with_any_unicode_name(tmp_path):
    """An output named Ω (a valid identifier CasADi refuses as a Function name) is reported
    like any other, not dropped with an analysis error."""
    import json
    p = _run(tmp_path, GOOD + 'outputs: {"Ω": "x + u"}\n')
    assert p.returncode == 0, p.stderr
    s = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert s["analysis_errors"] == [] and "Ω" in s["outputs"]
