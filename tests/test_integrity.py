"""Results are never lost or mixed (issue 12, findings 3, 4, 6 and 8): one bundle per run,
--out checked before the build, post-solve failures recorded, honest checks, corrupt or
foreign result files refused."""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import textwrap
import time
import zipfile

import numpy as np
import pytest

from ocp import cli
from ocp.output.bundle import read_results

HAGER = ["--set", "transcription.intervals=8", "--set", "solver.codegen=off", "--quiet"]

# a pendulum in Cartesian coordinates with its rod constraint written twice: Jc has rank 1 of
# 2, so Jc M^-1 Jc' is singular, the first evaluation of the KKT dynamics is NaN and the force
# report's solve fails
DEPENDENT = textwrap.dedent("""\
    name: pendulum_twice
    mechanics:
      coordinates: [x, y]
      kinetic_energy: "0.5*(x_dot^2 + y_dot^2)"
      potential_energy: "9.81*y"
      constraints:
        rod: "x^2 + y^2 - 1"
        rod_again: "2*(x^2 + y^2 - 1)"
      generalized_forces: {x: "u*(-y)", y: "u*x"}
    states:
      x: {initial: 0, guess: 0}
      y: {initial: -1, guess: -1}
    controls:
      u: {bounds: [-5, 5]}
    time: {final: 1}
    objective: {running: "u^2"}
    final_constraints:
      up: "x == 1"
    """)


def _ocp(*args, cwd=None, timeout=300, env=None):
    return subprocess.run([sys.executable, "-m", "ocp", *args], capture_output=True,
                          text=True, timeout=timeout, cwd=cwd, env=env)


@pytest.fixture(scope="module")
def two_runs(tmp_path_factory, root):
    """Two finished hager solves (8 and 12 intervals) in their own results directories."""
    base = tmp_path_factory.mktemp("runs")
    for name, n in (("a", 8), ("b", 12)):
        p = _ocp("solve", str(root / "configs/hager.yaml"), "--out", str(base / name),
                 *HAGER, "--set", f"transcription.intervals={n}")
        assert p.returncode == 0, p.stderr
    return base


def _copy(src, dst):
    shutil.copytree(src, dst)
    return dst


def test_summary_and_solution_carry_one_run_id(two_runs):
    """summary.json and solution.npz of a run name the same run id, another run's differ."""
    sa, za = read_results(two_runs / "a")
    sb, _ = read_results(two_runs / "b")
    assert sa["run_id"] == str(np.load(two_runs / "a/solution.npz")["bundle/run_id"])
    assert sa["run_id"] != sb["run_id"] and len(sa["run_id"]) == 32


def test_a_mixed_pair_is_refused_by_plot_and_warm_start(two_runs, tmp_path, root):
    """solution.npz of run b next to summary.json of run a (what two separate renames left
    after a failed second write) is an input error for `plot` and `--warm-start`."""
    mixed = _copy(two_runs / "a", tmp_path / "mixed")
    shutil.copy(two_runs / "b/solution.npz", mixed / "solution.npz")
    for args in (("plot", str(mixed)),
                 ("solve", str(root / "configs/hager.yaml"), "--out", str(tmp_path / "o"),
                  *HAGER, "--warm-start", str(mixed))):
        p = _ocp(*args)
        assert p.returncode == 2 and "different runs" in p.stderr, p.stderr
        assert "Traceback" not in p.stderr


def test_a_failed_write_leaves_the_previous_run_whole(two_runs, tmp_path, monkeypatch, root):
    """When writing the new bundle fails half-way (solution.npz written, summary.json not),
    the results directory still holds the whole previous run, nothing of the new one, and
    no staging directory is left behind; the run is saved elsewhere and the exit code is 2."""
    import ocp.output.report as report_module
    out = _copy(two_runs / "a", tmp_path / "out")
    before = {f: (out / f).read_bytes() for f in ("summary.json", "solution.npz")}
    real = report_module.summary_json
    calls = []

    def failing(summary):
        calls.append(1)
        if len(calls) == 1:
            raise OSError(28, "No space left on device")
        return real(summary)
    monkeypatch.setattr(report_module, "summary_json", failing)
    code = cli.main(["solve", str(root / "configs/hager.yaml"), "--out", str(out), *HAGER])
    assert code == 2
    assert {f: (out / f).read_bytes() for f in before} == before
    assert [p.name for p in tmp_path.iterdir()] == ["out"]
    read_results(out)   # still a consistent pair


def test_out_that_is_a_file_is_refused_before_the_build(tmp_path, root):
    """--out naming a regular file fails at once (exit 2, no solve, no traceback), as does
    --out under a file and --out naming a non-empty directory that is not a results
    directory (it would be replaced)."""
    f = tmp_path / "file"
    f.write_text("keep me")
    other = tmp_path / "mine"
    other.mkdir()
    (other / "thesis.tex").write_text("keep me too")
    for out, msg in ((f, "not a directory"), (f / "sub", "cannot create"),
                     (other, "not an ocp results directory")):
        start = time.perf_counter()
        p = _ocp("solve", str(root / "configs/golf_swing.yaml"), "--out", str(out), "--quiet")
        assert p.returncode == 2 and msg in p.stderr and "Traceback" not in p.stderr, p.stderr
        assert time.perf_counter() - start < 20      # the golf swing was not solved
    assert f.read_text() == "keep me" and (other / "thesis.tex").read_text() == "keep me too"


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only directories")
def test_out_in_a_read_only_directory_is_refused(tmp_path, root):
    """--out inside a directory without write permission is exit 2 before the build."""
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    p = _ocp("solve", str(root / "configs/hager.yaml"), "--out", str(ro / "out"), *HAGER)
    assert p.returncode == 2 and "permission" in p.stderr


def test_failed_post_solve_steps_are_recorded_and_the_iterate_saved(tmp_path):
    """Dependent holonomic constraints: the KKT matrix is singular, so the dynamics are NaN
    at the first iterate (Ipopt: invalid_number, exit 5) and the force report's solve fails.
    The iterate is saved, the failure is listed under analysis_errors, and the checks are
    recomputed from the model: the defects are NaN (null in summary.json, listed under
    non_finite), not the 0 that Ipopt's last g reported."""
    (tmp_path / "p.yaml").write_text(DEPENDENT)
    (tmp_path / "c.yaml").write_text("problem: p.yaml\ntranscription: {intervals: 6}\n"
                                     "solver: {codegen: off}\n")
    p = _ocp("solve", str(tmp_path / "c.yaml"), "--out", str(tmp_path / "out"), "--quiet")
    assert p.returncode == 5, p.stderr
    assert "Traceback" not in p.stderr
    s, sol = read_results(tmp_path / "out")
    steps = {e["step"] for e in s["analysis_errors"]}
    assert "forces" in steps and all(e["error"] for e in s["analysis_errors"])
    assert s["max_defect"] is None and s["non_finite"]["max_defect"] == "nan"
    assert "max defect                     nan" in p.stdout
    assert sol["nlp/w"].size and np.isfinite(sol["x"]).all()


def test_plots_hold_only_this_runs_figures_and_never_follow_symlinks(two_runs, tmp_path):
    """An old figure in plots/ is gone after a new drawing and not embedded in report.html;
    a symlink planted at plots/states.png or at report.html is replaced, its target never
    written."""
    d = _copy(two_runs / "a", tmp_path / "d")
    (d / "plots").mkdir()
    (d / "plots/stale_mechanism.png").write_bytes(b"\x89PNG old run")
    victim = tmp_path / "victim"
    victim.write_text("precious")
    os.symlink(victim, d / "plots/states.png")
    os.symlink(victim, d / "report.html")
    p = _ocp("plot", str(d), "--what", "states")
    assert p.returncode == 0, p.stderr
    assert victim.read_text() == "precious"
    assert sorted(x.name for x in (d / "plots").iterdir()) == ["states.png"]
    assert not (d / "report.html").is_symlink()
    page = (d / "report.html").read_text()
    assert "stale_mechanism" not in page and page.count("<img") == 1


@pytest.mark.parametrize("umask, file_mode, dir_mode", [(0o022, 0o644, 0o755),
                                                       (0o077, 0o600, 0o700)])
def test_permissions_follow_the_umask(tmp_path, root, umask, file_mode, dir_mode):
    """The results directory and its files get 0777/0666 less the umask, like any tool's
    (the staging directory's private 0700 does not leak into the result)."""
    out = tmp_path / "out"
    p = subprocess.run(f"umask {umask:03o}; exec {sys.executable} -m ocp solve "
                       f"{root / 'configs/hager.yaml'} --out {out} {' '.join(HAGER)}",
                       shell=True, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert out.stat().st_mode & 0o777 == dir_mode
    for f in ("summary.json", "solution.npz"):
        assert (out / f).stat().st_mode & 0o777 == file_mode


def _declaring_4gb(path, run_id):
    """An npz whose 't' member declares 2^29 float64 values (4 GiB) but holds 16 bytes."""
    header = {"descr": "<f8", "fortran_order": False, "shape": (2**29,)}
    with zipfile.ZipFile(path, "w") as z:
        import io
        buf = io.BytesIO()
        np.lib.format.write_array_header_1_0(buf, header)
        z.writestr("t.npy", buf.getvalue() + b"\0" * 16)
        buf = io.BytesIO()
        np.lib.format.write_array(buf, np.array(run_id))
        z.writestr("bundle/run_id.npy", buf.getvalue())


@pytest.mark.parametrize("damage", ["truncated npz", "garbage summary", "4 GB declared",
                                    "pickled object", "missing t"])
def test_corrupt_results_are_input_errors(two_runs, tmp_path, root, damage):
    """A truncated solution.npz, a summary.json that is not JSON, an npz declaring a 4 GB
    array, an object array (pickle) and an npz without 't' are refused with exit 2 and a
    message by `plot`, `--warm-start` and `inspect --solution`; nothing is allocated."""
    d = _copy(two_runs / "a", tmp_path / "d")
    run_id = json.loads((d / "summary.json").read_text())["run_id"]
    if damage == "truncated npz":
        data = (d / "solution.npz").read_bytes()
        (d / "solution.npz").write_bytes(data[: len(data) // 2])
    elif damage == "garbage summary":
        (d / "summary.json").write_text("{not json")
    elif damage == "4 GB declared":
        _declaring_4gb(d / "solution.npz", run_id)
    elif damage == "pickled object":
        np.savez(d / "solution.npz", t=np.array([object()], dtype=object),
                 **{"bundle/run_id": np.array(run_id)})
    else:
        np.savez(d / "solution.npz", x=np.zeros(3), **{"bundle/run_id": np.array(run_id)})
    for args in (("plot", str(d)),
                 ("solve", str(root / "configs/hager.yaml"), "--out", str(tmp_path / "o"),
                  *HAGER, "--warm-start", str(d)),
                 ("inspect", str(root / "problems/four_bar.yaml"), "--solution", str(d))):
        p = _ocp(*args, timeout=60)
        assert p.returncode == 2 and "Traceback" not in p.stderr, (args, p.stderr)
        assert str(d) in p.stderr


def test_warm_start_from_another_problem_is_refused(two_runs, tmp_path, root):
    """A solution of lqr_scalar (another problem, same state name x and control u) does not
    start a hager solve: exit 2 naming both problems."""
    lqr = tmp_path / "lqr"
    p = _ocp("solve", str(root / "configs/lqr_scalar.yaml"), "--out", str(lqr), *HAGER)
    assert p.returncode == 0, p.stderr
    p = _ocp("solve", str(root / "configs/hager.yaml"), "--out", str(tmp_path / "o"), *HAGER,
             "--warm-start", str(lqr))
    assert p.returncode == 2 and "lqr_scalar" in p.stderr and "hager" in p.stderr, p.stderr


def test_ipopt_log_is_written_inside_the_results(tmp_path, root):
    """--ipopt-log is the one way Ipopt writes a file: DIR/ipopt.log, part of the bundle,
    recorded by its name in summary.json's ipopt_options."""
    out = tmp_path / "out"
    p = _ocp("solve", str(root / "configs/hager.yaml"), "--out", str(out), *HAGER,
             "--ipopt-log")
    assert p.returncode == 0, p.stderr
    assert "This is Ipopt version" in (out / "ipopt.log").read_text()
    s, _ = read_results(out)
    assert s["ipopt_options"]["output_file"] == "ipopt.log"
    assert s["ipopt_options"]["option_file_name"] == ""


# found by the attacker's review of the first fixes ---------------------------------------
@pytest.mark.parametrize("planted", ["another tool's summary.json", "a file added later"])
def test_out_with_files_ocp_did_not_write_is_refused(two_runs, tmp_path, root, planted):
    """A directory is replaced only when it holds nothing but what ocp writes there: with a
    foreign summary.json next to a thesis, or a note added to an earlier results directory,
    --out is refused (exit 2, before the solve) and every file stays."""
    d = tmp_path / "d"
    if planted == "a file added later":
        _copy(two_runs / "a", d)
    else:
        d.mkdir()
        (d / "summary.json").write_text('{"tool": "other"}')
    (d / "thesis.tex").write_text("precious")
    p = _ocp("solve", str(root / "configs/hager.yaml"), "--out", str(d), *HAGER)
    assert p.returncode == 2 and "thesis.tex" in p.stderr, p.stderr
    assert (d / "thesis.tex").read_text() == "precious" and (d / "summary.json").exists()


def test_a_file_written_into_out_during_the_solve_stops_the_commit(tmp_path, root,
                                                                  monkeypatch, capsys):
    """The target is checked again just before the commit: a file the user writes there while
    ocp solves is kept, the run goes to a rescue directory, exit 2."""
    import ocp.output.report as report_module
    out = tmp_path / "out"
    out.mkdir()
    real = report_module.write_result

    def user_writes_then(result, directory, *args, **kw):
        (out / "notes.txt").write_text("mine")
        return real(result, directory, *args, **kw)
    monkeypatch.setattr(report_module, "write_result", user_writes_then)
    code = cli.main(["solve", str(root / "configs/hager.yaml"), "--out", str(out), *HAGER])
    assert code == 2 and (out / "notes.txt").read_text() == "mine"
    assert sorted(x.name for x in out.iterdir()) == ["notes.txt"]
    rescued = capsys.readouterr().err.split("saved them to ")[1].split(" instead")[0]
    read_results(rescued)   # the finished run is whole, elsewhere


def test_overlays_never_follow_a_planted_compare_symlink(two_runs, tmp_path):
    """`ocp plot A B` with A/compare a symlink to someone's directory: refused (exit 2), the
    target untouched."""
    a = _copy(two_runs / "a", tmp_path / "a")
    victim = tmp_path / "victim"
    victim.mkdir()
    (victim / "compare_states.png").write_text("keep")
    os.symlink(victim, a / "compare")
    p = _ocp("plot", str(a), str(two_runs / "b"))
    assert p.returncode == 2 and "symlink" in p.stderr, p.stderr
    assert sorted(x.name for x in victim.iterdir()) == ["compare_states.png"]
    assert (victim / "compare_states.png").read_text() == "keep"


def test_plot_follows_the_umask_and_leaves_no_staging(two_runs, tmp_path):
    """`ocp plot DIR` gives plots/ the umask's mode (0755 with 022), and replacing a plots/
    symlink removes the link itself: no .plots.tmp-* entry is left, the target untouched."""
    d = _copy(two_runs / "a", tmp_path / "d")
    victim = tmp_path / "victim"
    victim.mkdir()
    os.symlink(victim, d / "plots")
    p = subprocess.run(f"umask 022; exec {sys.executable} -m ocp plot {d} --what states",
                       shell=True, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert (d / "plots").stat().st_mode & 0o777 == 0o755 and not (d / "plots").is_symlink()
    assert not [x for x in d.iterdir() if x.name.startswith(".")]
    assert list(victim.iterdir()) == []


def _rewrite(d, summary=None, arrays=None):
    """Replace a results directory's files by a summary dict and/or arrays (same run id)."""
    s = json.loads((d / "summary.json").read_text())
    z = dict(np.load(d / "solution.npz"))
    if summary is not None:
        s = summary(s)
        (d / "summary.json").write_text(json.dumps(s))
    if arrays is not None:
        np.savez(d / "solution.npz", **arrays(z))


@pytest.mark.parametrize("damage", [
    "no run ids", "compressed bomb", "lam_x missing", "t as strings", "json nested 100k",
    "variables missing", "arcs not records", "a state missing"])
def test_crafted_results_are_input_errors(two_runs, tmp_path, root, damage):
    """Result files crafted to pass the run-id check but break a reader (the review's list):
    a pair without run ids (legacy or mixed), a deflate member declaring 100x its size, a
    missing multiplier array, strings where numbers belong, JSON nested 100,000 deep, a
    summary without its variables, arcs that are not records, a state's array missing: all
    exit 2 with the directory named, never a traceback (without lam_x the figures need
    nothing missing and the warm start interpolates instead: exit 0)."""
    d = _copy(two_runs / "a", tmp_path / "d")
    if damage == "no run ids":
        _rewrite(d, lambda s: {k: v for k, v in s.items() if k != "run_id"},
                 lambda z: {k: v for k, v in z.items() if k != "bundle/run_id"})
    elif damage == "compressed bomb":
        z = dict(np.load(d / "solution.npz"))
        z["pad"] = np.zeros(2_000_000)
        np.savez_compressed(d / "solution.npz", **z)
    elif damage == "lam_x missing":
        _rewrite(d, arrays=lambda z: {k: v for k, v in z.items() if k != "nlp/lam_x"})
    elif damage == "t as strings":
        _rewrite(d, arrays=lambda z: {**z, "t": z["t"].astype(str)})
    elif damage == "json nested 100k":
        run_id = json.loads((d / "summary.json").read_text())["run_id"]
        (d / "summary.json").write_text('{"run_id": "%s", "x": ' % run_id + "[" * 100_000
                                        + "]" * 100_000 + "}")
    elif damage == "variables missing":
        _rewrite(d, lambda s: {k: v for k, v in s.items() if k != "variables"})
    elif damage == "arcs not records":
        _rewrite(d, lambda s: {**s, "arcs": {"u": 5}})
    else:
        _rewrite(d, arrays=lambda z: {k: v for k, v in z.items() if k != "x"})
    for args in (("plot", str(d)),
                 ("solve", str(root / "configs/hager.yaml"), "--out", str(tmp_path / "o"),
                  *HAGER, "--warm-start", str(d))):
        p = _ocp(*args, timeout=60)
        if damage == "lam_x missing":   # not needed to draw; the warm start interpolates
            assert p.returncode == 0 and "Traceback" not in p.stderr, p.stderr
            continue
        assert p.returncode == 2 and "Traceback" not in p.stderr, (args, p.stderr)
        assert str(d) in p.stderr


def test_a_guess_that_overflows_is_an_input_error(tmp_path):
    """guess: exp(1000 t) is inf at the later nodes: exit 2 naming states.x.guess, not a solve
    that fails with NaN."""
    (tmp_path / "p.yaml").write_text(textwrap.dedent("""\
        name: toy
        states:
          x: {initial: 0, guess: "exp(1000*t)"}
        controls:
          u: {}
        dynamics: {x: u}
        time: {final: 1}
        objective: {running: "u^2 + x^2"}
        """))
    (tmp_path / "c.yaml").write_text("problem: p.yaml\ntranscription: {intervals: 8}\n")
    p = _ocp("solve", str(tmp_path / "c.yaml"), "--out", str(tmp_path / "o"), "--quiet")
    assert p.returncode == 2 and "states.x.guess" in p.stderr and "not finite" in p.stderr


def test_messages_escape_control_characters():
    """User text echoed in an error (a key with an ANSI escape, a bidi override, a newline)
    is printed escaped: one line, no terminal control."""
    from ocp.errors import OcpError
    text = str(OcpError("unknown key 'a\x1b[31mb\u202ec\nd'", key="x"))
    assert "\x1b" not in text and "\u202e" not in text and "\n" not in text
    assert "\\x1b[31m" in text and "\\u202e" in text


def test_absurd_integers_are_refused_cleanly(root):
    """transcription.intervals = 10^400 (beyond a float) is the size check's input error."""
    p = _ocp("solve", str(root / "configs/hager.yaml"), "--quiet", "--out", "/tmp/never",
             "--set", "transcription.intervals=1" + "0" * 400, timeout=60)
    assert p.returncode == 2 and "10^400" in p.stderr and "Traceback" not in p.stderr


# the second attacker's review ------------------------------------------------------------
@pytest.mark.parametrize("where", ["plots/my_notes.txt", "refined/thesis.tex",
                                   "compare/data.csv"])
def test_user_files_inside_ocps_subdirectories_are_kept(two_runs, tmp_path, root, where):
    """A user's file inside plots/, refined/ or compare/ of a results directory makes it
    foreign: --out refuses to replace it (exit 2) and `ocp plot` refuses to replace plots/."""
    d = _copy(two_runs / "a", tmp_path / "d")
    (d / where).parent.mkdir(exist_ok=True)
    (d / where).write_text("precious")
    p = _ocp("solve", str(root / "configs/hager.yaml"), "--out", str(d), *HAGER)
    assert p.returncode == 2 and where in p.stderr, p.stderr
    assert (d / where).read_text() == "precious"


def test_a_killed_drawings_staging_does_not_block_the_next_solve(two_runs, tmp_path, root):
    """A .plots.tmp-* left by an `ocp plot` killed with SIGKILL is ocp's own: the next solve
    into that directory replaces it."""
    d = _copy(two_runs / "a", tmp_path / "d")
    (d / ".plots.tmp-abcd1234").mkdir()
    (d / ".plots.tmp-abcd1234" / "convergence.png").write_bytes(b"")
    p = _ocp("solve", str(root / "configs/hager.yaml"), "--out", str(d), *HAGER)
    assert p.returncode == 0, p.stderr
    assert not (d / ".plots.tmp-abcd1234").exists()


@pytest.mark.parametrize("name", ["file", "allow_pickle", "run_id"])
def test_variables_named_like_savez_arguments(tmp_path, name):
    """States named file, allow_pickle or run_id (np.savez's keyword arguments, the old run-id
    key) are written and read back like any other: exit 0, the array in solution.npz."""
    (tmp_path / "p.yaml").write_text(textwrap.dedent(f"""\
        name: toy
        states:
          {name}: {{initial: 0, final: 1}}
        controls:
          u: {{}}
        dynamics: {{{name}: u}}
        time: {{final: 1}}
        objective: {{running: "u^2"}}
        """))
    (tmp_path / "c.yaml").write_text("problem: p.yaml\ntranscription: {intervals: 8}\n")
    p = _ocp("solve", str(tmp_path / "c.yaml"), "--out", str(tmp_path / "o"), "--quiet",
             "--plot")
    assert p.returncode == 0, p.stderr
    s, a = read_results(tmp_path / "o")
    assert a[name].shape == a["t"].shape and abs(a[name][-1] - 1.0) < 1e-9


@pytest.mark.parametrize("damage", ["timing a list", "pmp a list"])
def test_summary_sections_of_the_wrong_type(two_runs, tmp_path, damage):
    """summary.json sections of the wrong type (timing: [], pmp: [1]) are an input error of
    `ocp plot` (exit 2), not an AttributeError."""
    d = _copy(two_runs / "a", tmp_path / "d")
    key = damage.split()[0]
    _rewrite(d, lambda s: {**s, key: [1] if key == "pmp" else []})
    p = _ocp("plot", str(d))
    assert p.returncode == 2 and "Traceback" not in p.stderr, p.stderr
