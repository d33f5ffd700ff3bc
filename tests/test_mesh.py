"""mesh_refinement: split intervals by their local error, re-solve warm (ocp.mesh)."""
from __future__ import annotations

import numpy as np
import pytest

import ocp
from ocp.errors import OcpError
from ocp.solver.mesh import local_errors, split


def test_split_follows_the_error_model():
    """Interval k is split into m_k = clip(ceil((e_k/tol)^(1/(p+1))), 2, 4) equal parts when
    e_k > tol, kept otherwise; the fractions stay increasing from 0 to 1."""
    mesh = np.array([0.0, 0.25, 0.5, 1.0])
    err = np.array([1e-9, 3e-6, 1e3])          # tol 1e-6, order 4: kept, 2 parts, 4 parts
    new = split(mesh, err, 1e-6, 4)
    assert np.allclose(new, [0, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875, 1.0])
    assert new[0] == 0.0 and new[-1] == 1.0 and (np.diff(new) > 0).all()


def test_four_bar_refined_mesh_beats_uniform(root):
    """Four-bar from 20 uniform Hermite-Simpson intervals to local error tol = 1e-7 (CVODES
    re-integration per interval, relative to each state's size): it converges, with fewer
    than 120 intervals (measured 92), while a uniform mesh of 200 intervals still has
    6.0e-7; its cost agrees with the recorded 463.29614 to 1e-6 relative."""
    cfg = ocp.load_config(root / "configs/four_bar.yaml",
                          ["transcription.intervals=20", "mesh_refinement.tolerance=1e-7"])
    r = cfg.solve(quiet=True)
    mr = r.mesh_refinement
    assert mr["converged"] and mr["max_error"] <= 1e-7 and mr["intervals"] < 120
    assert r.compiled.nlp.N == mr["intervals"] == len(mr["mesh"]) - 1
    assert [h["intervals"] for h in mr["history"]] == sorted(h["intervals"]
                                                             for h in mr["history"])
    assert abs(r.cost - 463.29614) < 1e-6 * 463.29614
    uniform = ocp.load_config(root / "configs/four_bar.yaml",
                              ["transcription.intervals=200"]).solve(quiet=True)
    assert local_errors(uniform).max() > 1e-7


@pytest.mark.parametrize("value, message", [
    ("{tolerance: -1}", "must be positive"),
    ("{tolerence: 1e-6}", "did you mean"),
    ("{max_iterations: 3}", "tolerance"),
])
def test_bad_mesh_refinement_is_an_input_error(tmp_path, root, value, message):
    """mesh_refinement needs a positive tolerance; unknown keys get a suggestion."""
    (tmp_path / "c.yaml").write_text(f"problem: {root}/problems/hager.yaml\n"
                                     f"mesh_refinement: {value}\n")
    with pytest.raises(OcpError, match=message):
        ocp.load_config(tmp_path / "c.yaml")
