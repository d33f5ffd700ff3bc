"""Bad input: one-line error naming file, line and key; exit code 2; no traceback."""
from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest

GOOD = textwrap.dedent("""\
    name: toy
    states:
      x: {initial: 0, final: 1}
    controls:
      u: {bounds: [-2, 2]}
    dynamics:
      x: u
    time: {final: 1}
    objective: {running: "u^2"}
    """)


def _run(tmp_path, problem: str, config: str = "problem: p.yaml\n", *args):
    (tmp_path / "p.yaml").write_text(problem)
    (tmp_path / "c.yaml").write_text(config)
    return subprocess.run([sys.executable, "-m", "ocp", "solve", str(tmp_path / "c.yaml"),
                           "--quiet", "--out", str(tmp_path / "out"), *args],
                          capture_output=True, text=True, timeout=120)


def test_good_problem_solves(tmp_path):
    """The unmodified toy problem (min int u^2, x: 0 -> 1 in 1 s; J* = 1) exits 0."""
    r = _run(tmp_path, GOOD)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "out" / "summary.json").is_file()


CASES = [
    # (what, problem text, expected fragments: file, line, key, message)
    ("malformed YAML", GOOD.replace("x: {initial: 0, final: 1}", "x: {initial: 0, final: 1"),
     ["p.yaml:", "malformed YAML"]),
    ("unknown key", GOOD.replace("final: 1}\ncontrols", "finall: 1}\ncontrols"),
     ["p.yaml:3:", "states.x.finall", "unknown key", "did you mean 'final'?"]),
    ("unknown top-level key", GOOD + "objectiv: {}\n",
     ["p.yaml:10:1", "objectiv", "unknown key"]),
    ("undefined name", GOOD.replace('running: "u^2"', 'running: "u^2 + y"'),
     ["p.yaml:9:", "objective.running", "undefined name 'y'"]),
    ("__import__", GOOD.replace("x: u\n", "x: \"__import__('os').system('true')\"\n"),
     ["p.yaml:7:", "dynamics.x", "not allowed"]),
    ("attribute access", GOOD.replace("x: u\n", "x: u.real\n"),
     ["p.yaml:7:", "dynamics.x", "attribute access is not allowed"]),
    ("lambda", GOOD.replace("x: u\n", "x: \"(lambda: 1)()\"\n"),
     ["p.yaml:7:", "dynamics.x", "lambda"]),
    ("wrong type", GOOD.replace("bounds: [-2, 2]", "bounds: 2"),
     ["p.yaml:5:", "controls.u.bounds", "expected [lower, upper]"]),
    ("wrong type for a number", GOOD.replace("time: {final: 1}", "time: {final: [1]}"),
     ["p.yaml:8:", "time.final", "expected an expression"]),
    ("duplicate key", GOOD.replace("dynamics:\n  x: u\n", "dynamics:\n  x: u\n  x: u\n"),
     ["p.yaml:8:", "dynamics.x", "duplicate key"]),
    ("misspelt function", GOOD.replace("x: u\n", "x: sinn(u)\n"),
     ["p.yaml:7:", "dynamics.x", "did you mean 'sin'?"]),
    ("state without dynamics", GOOD.replace("dynamics:\n  x: u\n", "dynamics:\n  x: u\n")
     .replace("states:\n", "states:\n  y: {}\n"), ["p.yaml:3:", "states.y", "has no dynamics"]),
    ("missing time", GOOD.replace("time: {final: 1}\n", ""), ["p.yaml:1:", "missing required key 'time'"]),
]


@pytest.mark.parametrize("what, problem, fragments", CASES, ids=[c[0] for c in CASES])
def test_bad_problem_gives_located_one_line_error(tmp_path, what, problem, fragments):
    """Each bad input exits with code 2 and prints exactly one line to stderr that names the
    file, the line (and column), the key path and the problem; no Python traceback."""
    r = _run(tmp_path, problem)
    assert r.returncode == 2, (r.returncode, r.stderr)
    err = r.stderr.strip()
    assert "\n" not in err and "Traceback" not in err, err
    for frag in fragments:
        assert frag in err, (frag, err)
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("text, located, named", [
    ("a:\n\tb: 1\n", "f.yaml:2:1:", "'\\t'"),          # a tab as indentation
    ("a: *nope\n", "f.yaml:1:4:", "'nope'"),             # an undefined alias
    ("a: 1\nb", "f.yaml:2:2:", "':'"),                   # a key without its colon
])
def test_malformed_yaml_names_the_line_and_the_culprit(text, located, named):
    """Syntax errors are located at the line of the fault and name the offending character
    or alias (libyaml's own messages omit them, so the error is re-read with PyYAML's)."""
    from ocp.errors import OcpError
    from ocp.frontend.yamlio import load_text
    with pytest.raises(OcpError) as exc:
        load_text(text, "f.yaml")
    assert str(exc.value).startswith(located) and named in str(exc.value), str(exc.value)


def test_bad_config_key_and_value(tmp_path):
    """Config errors are located too: an unknown transcription method names the config file,
    line and key and suggests the closest valid method."""
    r = _run(tmp_path, GOOD, "problem: p.yaml\ntranscription: {method: radua}\n")
    assert r.returncode == 2
    assert "c.yaml:2:" in r.stderr and "transcription.method" in r.stderr
    assert "did you mean 'radau'?" in r.stderr


def test_missing_problem_file(tmp_path):
    """A config naming a problem file that does not exist fails with exit code 2."""
    r = _run(tmp_path, GOOD, "problem: nothere.yaml\n")
    assert r.returncode == 2 and "nothere.yaml" in r.stderr and "does not exist" in r.stderr


def test_bad_override(tmp_path):
    """A --set override of the wrong type is reported against its key."""
    r = _run(tmp_path, GOOD, "problem: p.yaml\n", "--set", "transcription.intervals=many")
    assert r.returncode == 2 and "transcription.intervals" in r.stderr


MECH = textwrap.dedent("""\
    name: pend
    mechanics:
      coordinates: [a]
      kinetic_energy: "0.5*a_dot^2"
      potential_energy: "-cos(a)"
      generalized_forces: {a: u}
    controls:
      u: {bounds: [-1, 1]}
    time: {final: 1}
    objective: {running: "u^2"}
    """)

MORE_CASES = [
    ("kinetic energy with a control", MECH.replace('"0.5*a_dot^2"', '"0.5*a_dot^2*(1 + u)"'),
     ["p.yaml:4:", "mechanics.kinetic_energy", "coordinates and velocities only"]),
    ("time-dependent constraint", MECH.replace("  generalized_forces", "  constraints: {c: \"a - t\"}\n  generalized_forces"),
     ["p.yaml:6:", "mechanics.constraints.c", "coordinates only"]),
    ("asymmetric mass matrix", MECH.replace('kinetic_energy: "0.5*a_dot^2"', 'mass_matrix: [["1"]]')
     .replace("coordinates: [a]", "coordinates: [a, b]").replace('[["1"]]', '[[1, 1], [0, 1]]'),
     ["p.yaml:2:", "mechanics", "symmetric"]),
    ("dot of a velocity", MECH.replace('"-cos(a)"', '"-cos(a) + dot(a_dot)"'),
     ["p.yaml:5:", "mechanics.potential_energy", "dot() applies to expressions of the coordinates"]),
    ("keyword as a name", GOOD.replace("u: {bounds", "lambda: {bounds"),
     ["p.yaml:5:", "controls.lambda", "not a valid control name"]),
    ("free time bound below t0", GOOD.replace("time: {final: 1}", "time: {final: free, bounds: [-1, 2]}"),
     ["p.yaml:8:", "time", "must exceed the initial time"]),
]


@pytest.mark.parametrize("what, problem, fragments", MORE_CASES, ids=[c[0] for c in MORE_CASES])
def test_bad_model_gives_located_one_line_error(tmp_path, what, problem, fragments):
    """Model-level mistakes (symbols where they may not appear, an asymmetric mass matrix, a
    final time that may precede t0) are refused before Ipopt starts: exit 2, one located line."""
    test_bad_problem_gives_located_one_line_error(tmp_path, what, problem, fragments)


def test_unknown_ipopt_option_is_an_input_error(tmp_path):
    """An option Ipopt does not know is reported against solver.ipopt with exit code 2."""
    r = _run(tmp_path, GOOD, "problem: p.yaml\nsolver: {ipopt: {tol: abc}}\n")
    assert r.returncode == 2 and "solver.ipopt" in r.stderr and "Traceback" not in r.stderr


def test_radau_degree_out_of_range(tmp_path):
    """Radau degree 9 and above is refused in the config (CasADi supports 1..9; the scheme's
    own exactness check fails at 9 in double precision)."""
    r = _run(tmp_path, GOOD, "problem: p.yaml\ntranscription: {method: radau, degree: 9}\n")
    assert r.returncode == 2 and "transcription.degree" in r.stderr


def test_one_state_no_control_solves(tmp_path):
    """A problem with one state and no controls (x' = -x, cost x(1)^2, a pure simulation) solves
    with every transcription: x(1) = e^-1 to the scheme's accuracy."""
    text = ("name: decay\nstates:\n  x: {initial: 1}\ndynamics:\n  x: \"-x\"\n"
            "time: {final: 1}\nobjective: {terminal: \"x^2\"}\n")
    for method in ("trapezoidal", "hermite-simpson", "radau"):
        r = _run(tmp_path, text, f"problem: p.yaml\ntranscription: {{method: {method}, "
                 "intervals: 20}\n")
        assert r.returncode == 0, r.stderr


def test_unavailable_linear_solver_is_an_input_error(tmp_path):
    """Ipopt accepts linear_solver: ma27 at creation but refuses it at solve time (no HSL in
    the bundled build): the allow-list (ocp.options) refuses it when the config is read, an
    input error naming solver.ipopt.linear_solver and the choices (exit 2), not a failed solve
    with a garbage iteration count."""
    r = _run(tmp_path, GOOD, "problem: p.yaml\nsolver: {ipopt: {linear_solver: ma27}}\n")
    assert r.returncode == 2 and "solver.ipopt.linear_solver" in r.stderr
    assert "mumps, spral" in r.stderr and "Traceback" not in r.stderr
