"""Unicode names (issue 12, finding 7): identifiers are NFKC-normalised everywhere, as
Python's parser normalises the identifiers of the expressions, and two spellings of one name
are an input error instead of silently becoming one variable."""
from __future__ import annotations

import json
import subprocess
import sys

import pytest

from ocp.frontend.config import apply_overrides
from ocp.errors import OcpError
from ocp.frontend.spec import problem_from_text
from ocp.frontend.yamlio import load_text

from test_bad_input import GOOD


def _solve(tmp_path, problem: str, *args):
    (tmp_path / "p.yaml").write_text(problem, encoding="utf-8")
    (tmp_path / "c.yaml").write_text("problem: p.yaml\n")
    return subprocess.run([sys.executable, "-m", "ocp", "solve", str(tmp_path / "c.yaml"),
                           "--quiet", "--out", str(tmp_path / "out"), *args],
                          capture_output=True, text=True, timeout=120)


def test_ligature_and_plain_state_names_collide(tmp_path):
    """States 'ﬁ' (the U+FB01 ligature) and 'fi' used to become one variable in the
    expressions (a wrong answer with exit 0); now exit 2 naming both lines."""
    problem = GOOD.replace("  x: {initial: 0, final: 1}\n",
                           "  x: {initial: 0, final: 1}\n  ﬁ: {initial: 0}\n  fi: {initial: 1}\n"
                           ).replace("  x: u\n", "  x: u\n  ﬁ: fi\n  fi: -fi\n")
    r = _solve(tmp_path, problem)
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr
    assert "p.yaml:5:" in r.stderr and "states.fi" in r.stderr
    assert "'ﬁ' (line 4) and 'fi' (line 5) are the same name after Unicode NFKC " \
           "normalisation" in r.stderr


def test_fullwidth_names_work_in_fullwidth_expressions(tmp_path):
    """A fullwidth state and control ('ｘ', 'ｕ') used in fullwidth in the dynamics and the
    cost solve like x and u (min int u^2, x: 0 -> 1 in 1 s, J* = 1), reported as x and u."""
    problem = GOOD.replace("  x: {", "  ｘ: {").replace("  u: {", "  ｕ: {").replace(
        "  x: u\n", "  ｘ: ｕ\n").replace('"u^2"', '"ｕ^2"')
    assert "ｘ" in problem and "ｕ^2" in problem
    r = _solve(tmp_path, problem)
    assert r.returncode == 0, r.stderr
    s = json.loads((tmp_path / "out/summary.json").read_text())
    assert abs(s["cost"] - 1.0) < 1e-6
    assert [v["name"] for v in s["variables"]["states"]] == ["x"]
    assert [v["name"] for v in s["variables"]["controls"]] == ["u"]


def test_collision_across_sections_names_both_spellings():
    """A parameter 'ﬁ' and a state 'fi' are in different mappings: the clash check compares
    normalised names and its message gives both spellings and lines."""
    text = "parameters:\n  ﬁ: 2\n" + GOOD.replace("  x: {initial: 0, final: 1}\n",
                                                    "  x: {initial: 0, final: 1}\n  fi: {}\n"
                                                    ).replace("  x: u\n", "  x: u\n  fi: 0\n")
    with pytest.raises(OcpError) as err:
        problem_from_text(text, "p.yaml")
    msg = str(err.value)
    assert msg.startswith("p.yaml:6:") and "states.fi" in msg
    assert "'ﬁ' (line 2) and 'fi' (line 6) are the same name after Unicode NFKC" in msg


def test_duplicate_spelled_identically_is_still_a_duplicate_key():
    """The same key twice keeps the old 'duplicate key' message (not the Unicode one)."""
    with pytest.raises(OcpError, match="duplicate key 'a' .first on line 2."):
        load_text("m:\n  a: 1\n  a: 2\n", "d.yaml")


MECH = """\
name: pendulum
parameters: {m: 1, l: 1, g: 9.81}
mechanics:
  coordinates: [COORDS]
  kinetic_energy: "0.5*m*l^2*th_dot^2"
  potential_energy: "-m*g*l*cos(th)"
  generalized_forces: {th: tau}
controls:
  tau: {bounds: [-5, 5]}
time: {final: 1}
objective: {running: "tau^2"}
"""


def test_coordinates_given_as_values_are_normalised():
    """Names given as values (the coordinates list) are normalised: a fullwidth 'ｔｈ'
    is the coordinate th that the energies and generalized_forces use."""
    spec = problem_from_text(MECH.replace("COORDS", "ｔｈ"), "m.yaml")
    assert spec.mechanics.coordinates == ("th",)
    assert spec.state_names == ("th", "th_dot")


def test_coordinates_that_collide_after_normalisation_are_refused():
    """[ﬁ, fi] as coordinates: one name twice, reported with both spellings and lines."""
    with pytest.raises(OcpError) as err:
        problem_from_text(MECH.replace("COORDS", "ﬁ, fi"), "m.yaml")
    assert "'ﬁ' (line 4) and 'fi' (line 4) are the same name after Unicode NFKC" in \
        str(err.value)
    assert str(err.value).startswith("m.yaml:4:")


def test_body_and_joint_names_given_as_values_are_normalised(root):
    """In the bodies form, a joint's parent written in fullwidth ('ｇｒｏｕｎｄ') names
    the ground, and a body key in fullwidth is the body its plain-spelled joints name."""
    text = (root / "problems/four_bar_bodies_relative.yaml").read_text()
    assert "parent: ground" in text
    spec = problem_from_text(text.replace("parent: ground", "parent: ｇｒｏｕｎｄ", 1), "fb.yaml")
    assert any(j.parent == "ground" for j in spec.mechanics.multibody.joints)


def test_muscle_activation_value_is_normalised(root):
    """A muscle's activation named by a value in fullwidth is the declared plain control."""
    text = (root / "problems/golf_swing_muscles.yaml").read_text()
    import re
    m = re.search(r"activation: (\w+)", text)
    assert m, "the shipped muscle problem names an activation"
    name = m.group(1)
    wide = "".join(chr(ord(c) + 0xFEE0) if "!" <= c <= "~" else c for c in name)
    spec = problem_from_text(text.replace(f"activation: {name}", f"activation: {wide}", 1),
                             "gm.yaml")
    assert name in {mu.activation for mu in spec.mechanics.muscles}


def test_set_key_paths_are_normalised():
    """--set ｔｒａｎｓｃｒｉｐｔｉｏｎ.intervals=7 sets transcription.intervals (as the
    file's keys are normalised), so it cannot create a second, invisible key."""
    tree = apply_overrides(load_text("transcription: {intervals: 50}\n", "c.yaml"),
                           ["ｔｒａｎｓｃｒｉｐｔｉｏｎ.intervals=7"])
    assert tree.data == {"transcription": {"intervals": 7}}
