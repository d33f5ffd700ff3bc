"""--warm-start: a previous solution starts the solve (ocp.warmstart)."""
from __future__ import annotations

import subprocess
import sys

import pytest

import ocp
from ocp.errors import OcpError
from ocp.output.report import save
from ocp.solver.driver import solve


@pytest.mark.parametrize("name", ["goddard", "golf_swing"])
def test_same_mesh_warm_start_converges_at_once(root, tmp_path, solve_config, name):
    """Re-solving the same NLP from its own primal-dual solution (warm_start_init_point) is a
    KKT point already: at most 2 iterations (goddard 22 cold, golf 72) and the same cost to
    1e-9. The golf config scales the NLP (solver.scaling: bounds), so its saved unscaled
    multipliers must be scaled back on the way in (lam_hat = lam_g / S, z_hat = D lam_x)."""
    cold = solve_config(name)
    save(cold, tmp_path)
    warm = solve(ocp.load_config(root / f"configs/{name}.yaml"), quiet=True,
                 warm_start_from=tmp_path)
    assert warm.warm_start == "same mesh" and warm.success
    assert warm.iterations <= 2 < cold.iterations
    assert abs(warm.cost - cold.cost) < 1e-9 * abs(cold.cost)


def test_interpolated_warm_start_saves_iterations(root, tmp_path, solve_config):
    """The four-bar's 100-interval solution interpolated onto 200 intervals (states, controls,
    projected onto Phi = 0) converges in fewer iterations than the cold start (measured 6 vs
    15) to the same optimum (1e-7 relative)."""
    coarse = solve_config("four_bar")
    save(coarse, tmp_path)
    cfg = ocp.load_config(root / "configs/four_bar.yaml", ["transcription.intervals=200"])
    cold = solve(cfg, quiet=True)
    warm = solve(cfg, quiet=True, warm_start_from=tmp_path)
    assert warm.warm_start == "interpolated" and warm.success
    assert warm.iterations < cold.iterations
    assert abs(warm.cost - cold.cost) < 1e-7 * cold.cost


def test_warm_start_from_nothing_is_an_input_error(root, tmp_path):
    """A directory without solution.npz: exit 2 with a one-line message, no traceback."""
    with pytest.raises(OcpError, match="solution.npz"):
        solve(ocp.load_config(root / "configs/hager.yaml"), quiet=True,
                        warm_start_from=tmp_path)
    p = subprocess.run([sys.executable, "-m", "ocp", "solve", str(root / "configs/hager.yaml"),
                        "--quiet", "--out", str(tmp_path / "o"), "--warm-start", str(tmp_path)],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "solution.npz" in p.stderr and "Traceback" not in p.stderr
