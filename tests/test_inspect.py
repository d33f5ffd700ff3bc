"""`ocp inspect`: geometry counts equal the hand counts; singular configurations are flagged."""
from __future__ import annotations

import json
import subprocess
import sys

import pytest

REQUIRED = {"n", "c", "dim_Qc", "rank_Jc", "sigma_min_Jc", "singular", "cyclic_coordinates",
            "redundancy"}


def _inspect(*args):
    r = subprocess.run([sys.executable, "-m", "ocp", "inspect", *map(str, args), "--json"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


@pytest.mark.parametrize("problem, n, c", [
    ("four_bar", 3, 2),                  # three angles, two loop-closure equations
    ("four_bar_bodies_relative", 3, 2),  # tree of three revolutes, one cut revolute (2 eqs)
    ("four_bar_bodies_absolute", 9, 8),  # 3 bodies x (x, y, theta), 4 revolutes x 2 eqs
    ("cart_pole", 2, 0),
    ("golf_swing", 5, 1),                # hub, left shoulder, wrist, right shoulder, elbow; grip on shaft
    ("five_bar", 4, 2),                  # two motors, two elbows; the end-point joint closes the loop
    ("double_stance", 7, 4),             # floating torso (3) + 2 hips + 2 knees; two pinned ankles
    ("golf_swing_muscles", 5, 1),        # the same chain as golf_swing, driven by 12 muscles
])
def test_counts_match_hand_count(root, problem, n, c):
    """n, c, dim Q_c = n - c and rank Jc = c (regular) as counted by hand for each mechanism;
    the M-orthogonal complement of ker Jc equals range(M^-1 Jc^T) to 1e-6."""
    rep = _inspect(root / "problems" / f"{problem}.yaml")
    assert REQUIRED <= set(rep)
    assert (rep["n"], rep["c"], rep["dim_Qc"], rep["rank_Jc"]) == (n, c, n - c, c)
    assert rep["singular"] is False
    assert rep["m_orthogonal_complement_error"] < 1e-6
    assert len(rep["tangent_basis"]) == n - c


RHOMBUS = """
name: flat_four_bar
parameters: {l: 1.0}
mechanics:
  coordinates: [th1, th2, th3]
  kinetic_energy: "0.5*(th1_dot^2 + th2_dot^2 + th3_dot^2)"
  constraints:
    loop_x: "l*cos(th1) + l*cos(th2) - l*cos(th3) - l"
    loop_y: "l*sin(th1) + l*sin(th2) - l*sin(th3)"
  generalized_forces: {th1: tau}
states:
  th1: {guess: 0}
  th2: {guess: 0}
  th3: {guess: 0}
controls: {tau: {}}
time: {final: 1}
objective: {running: "tau^2"}
"""


def test_flattened_four_bar_is_flagged_singular(tmp_path):
    """A four-bar with equal links (l, l, l, ground l) laid flat (all angles 0) has
    Jc = [[0, 0, 0], [l, l, -l]]: rank 1 < c = 2, smallest singular value 0: flagged singular."""
    p = tmp_path / "flat.yaml"
    p.write_text(RHOMBUS)
    rep = _inspect(p)
    assert rep["singular"] is True and rep["rank_Jc"] == 1 and rep["sigma_min_Jc"] < 1e-12


def test_aligned_passive_links_detected(tmp_path):
    """Driven by th1, the four-bar's passive block Jc[:, (th2, th3)] loses rank when coupler and
    rocker align (th2 = th3): with equal links th1 = 0, th2 = th3 = pi/2 lies on Q_c (the
    folded rhombus), Jc = [[0, -l, l], [l, 0, 0]] has full rank 2, but its passive block
    [[-l, l], [0, 0]] is singular: the crank cannot drive the mechanism there."""
    text = RHOMBUS.replace("th2: {guess: 0}", "th2: {guess: \"pi/2\"}") \
        .replace("th3: {guess: 0}", "th3: {guess: \"pi/2\"}")
    p = tmp_path / "aligned.yaml"
    p.write_text(text)
    rep = _inspect(p)
    assert rep["singular"] is False and rep["rank_Jc"] == 2
    assert rep["projected_max_abs_Phi"] < 1e-12
    assert rep["sigma_min_Jc_passive"] < 1e-9


def test_inspect_along_solution(root, solve_config, tmp_path):
    """--solution DIR reports the smallest singular value of Jc over the solution's nodes; the
    four-bar crank-rocker stays regular (sigma_min > 0.1)."""
    from ocp.output.report import save
    save(solve_config("four_bar"), tmp_path)
    rep = _inspect(root / "problems/four_bar.yaml", "--solution", tmp_path)
    along = rep["along_solution"]
    assert along["nodes"] == 101 and along["min_rank_Jc"] == 2
    assert along["sigma_min_Jc_min"] > 0.1 and along["singular_nodes"] == []
