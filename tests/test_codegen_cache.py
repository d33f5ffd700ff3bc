"""The compiled-library cache verifies before it loads, compilations die with the solve, and
codegen: auto skips compilations that cost more than they save (issue 12, findings 1 and 5)."""
from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import ocp
from ocp.nlp import codegen
from ocp.nlp.assembly import nlp_functions
from ocp.nlp.build import compile_config

HAGER_8 = 0.864164478771944   # hager at 8 Radau intervals (the analytic 0.8641644978 at N -> inf)
SMALL = ["transcription.intervals=8"]
PLANT = r"""
#include <stdio.h>
__attribute__((constructor)) static void planted(void) {
    FILE *f = fopen("%s", "w"); if (f) { fputs("ran", f); fclose(f); }
}
"""

ROOT = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.skipif(codegen.compiler() is None, reason="no C compiler")


def _key(name: str = "hager") -> str:
    """The cache key of the model's interval derivatives (as ocp.assembly computes it)."""
    import ocp.nlp.assembly as assembly
    nlp = compile_config(ocp.load_config(ROOT / f"configs/{name}.yaml", SMALL)).nlp
    return codegen.model_hash([nlp.functions["interval"]], Path(assembly.__file__).read_text())


def _entry(cache: Path, name: str = "hager") -> Path:
    """The cache entry directory of the model."""
    return cache / f"ocp_{_key(name)[:24]}"


def _cli(root: Path, out: Path, cache: Path, name: str = "hager", env=None):
    """Run `ocp solve` on a small mesh in a fresh process; (process, summary or None)."""
    env = {**os.environ, "OCP_CACHE_DIR": str(cache), **(env or {})}
    p = subprocess.run([sys.executable, "-m", "ocp", "solve", f"configs/{name}.yaml",
                        "--quiet", "--out", str(out), "--set", SMALL[0]],
                       capture_output=True, text=True, cwd=root, env=env)
    summary = out / "summary.json"
    return p, json.loads(summary.read_text()) if summary.exists() else None


def _plant(entry: Path, marker: Path, tmp_path: Path) -> None:
    """A library whose constructor writes ``marker``, with a manifest naming the model's key
    and the library's SHA-256 (anyone can compute both)."""
    import hashlib
    src = tmp_path / "plant.c"
    src.write_text(PLANT % marker)
    entry.mkdir(parents=True)
    subprocess.run([codegen.compiler(), "-shared", "-fPIC", str(src), "-o",
                    str(entry / "lib.so")], check=True)
    sha = hashlib.sha256((entry / "lib.so").read_bytes()).hexdigest()
    (entry / "manifest.json").write_text(json.dumps({"key": _key(), "sha256": sha}))


def test_planted_library_in_a_world_writable_cache_is_not_loaded(root, tmp_path):
    """A library with a valid-looking manifest planted in a cache directory others can write
    (mode 0o777) is never loaded (its constructor's marker never appears): one warning line,
    the library is built elsewhere, and the solve still gives hager's cost."""
    cache, marker = tmp_path / "cache", tmp_path / "marker"
    _plant(_entry(cache), marker, tmp_path)
    os.chmod(cache, 0o777)
    p, s = _cli(root, tmp_path / "out", cache)
    assert p.returncode == 0, p.stderr
    assert not marker.exists()
    assert s["timing"]["codegen"] == "compiled" and abs(s["cost"] - HAGER_8) < 1e-10
    warnings = [line for line in p.stderr.splitlines() if "codegen cache" in line]
    assert len(warnings) == 1 and "writable by group or others" in warnings[0], p.stderr
    assert sorted(os.listdir(cache)) == [_entry(cache).name]   # nothing left behind


def test_symlinked_cache_dir_is_not_trusted(root, tmp_path):
    """A cache directory that is a symlink (here to a directory holding a planted library) is
    not followed: the planted constructor never runs and the solve is right."""
    real, marker = tmp_path / "real", tmp_path / "marker"
    _plant(_entry(real), marker, tmp_path)
    os.chmod(real, 0o700)
    (tmp_path / "link").symlink_to(real)
    p, s = _cli(root, tmp_path / "out", tmp_path / "link")
    assert p.returncode == 0, p.stderr
    assert not marker.exists() and "a symlink" in p.stderr
    assert s["timing"]["codegen"] == "compiled" and abs(s["cost"] - HAGER_8) < 1e-10


@pytest.mark.parametrize("damage", ["truncated", "empty", "directory", "junk manifest"])
def test_damaged_cached_library_is_rebuilt(root, tmp_path, damage):
    """A cached library cut in half, emptied or replaced by a directory, or an unreadable
    manifest, is deleted and rebuilt: no SIGBUS, no traceback, exit 0, the right cost, and
    the next run loads the rebuilt entry from the cache."""
    cache = tmp_path / "cache"
    p, s = _cli(root, tmp_path / "o1", cache)
    assert p.returncode == 0 and s["timing"]["codegen"] == "compiled", p.stderr
    so = _entry(cache) / "lib.so"
    if damage == "truncated":
        os.truncate(so, so.stat().st_size // 2)
    elif damage == "empty":
        os.truncate(so, 0)
    elif damage == "directory":
        so.unlink()
        so.mkdir()
    else:
        (so.parent / "manifest.json").write_text("{not json")
    p, s = _cli(root, tmp_path / "o2", cache)
    assert p.returncode == 0 and "Traceback" not in p.stderr, p.stderr
    assert s["timing"]["codegen"] == "compiled" and abs(s["cost"] - HAGER_8) < 1e-10
    p, s = _cli(root, tmp_path / "o3", cache)
    assert s["timing"]["codegen"] == "cached" and abs(s["cost"] - HAGER_8) < 1e-10


@pytest.mark.parametrize("copy", ["entry", "library only"])
def test_another_models_library_under_this_key_is_rejected(root, tmp_path, copy):
    """lqr_scalar's compiled entry copied over hager's (with its manifest: the key differs;
    the library alone: its SHA-256 differs from hager's manifest) is rebuilt, and the solve
    gives hager's cost, not a solve of the wrong problem."""
    cache = tmp_path / "cache"
    for name in ("hager", "lqr_scalar"):
        p, s = _cli(root, tmp_path / name, cache, name)
        assert p.returncode == 0 and s["timing"]["codegen"] == "compiled", p.stderr
    mine, other = _entry(cache), _entry(cache, "lqr_scalar")
    files = ["lib.so", "manifest.json"] if copy == "entry" else ["lib.so"]
    for f in files:
        shutil.copy(other / f, mine / f)
    p, s = _cli(root, tmp_path / "again", cache)
    assert p.returncode == 0, p.stderr
    assert s["timing"]["codegen"] == "compiled" and abs(s["cost"] - HAGER_8) < 1e-10


def test_stale_build_directories_are_removed(root, monkeypatch, tmp_path):
    """A build removes the .tmp-* directories a killed build left over an hour ago and keeps
    a fresh one (a parallel build's); the old flat ocp_*.so files are ignored, not loaded."""
    monkeypatch.chdir(root)
    monkeypatch.setenv("OCP_CACHE_DIR", str(tmp_path))
    os.chmod(tmp_path, 0o700)
    (tmp_path / ".tmp-old").mkdir()
    (tmp_path / ".tmp-new").mkdir()
    old = time.time() - 2 * 3600
    os.utime(tmp_path / ".tmp-old", (old, old))
    flat = tmp_path / f"{_entry(tmp_path).name}.so"
    flat.write_bytes(b"junk, not a library")
    nlp = compile_config(ocp.load_config("configs/hager.yaml", SMALL)).nlp
    _, _, info = nlp_functions(nlp, "interval", "on")
    assert info["codegen"] == "compiled"
    assert not (tmp_path / ".tmp-old").exists() and (tmp_path / ".tmp-new").exists()
    assert flat.read_bytes() == b"junk, not a library"


def test_cost_model_picks_sx_for_a_large_cheap_linear_model():
    """decide() by the measured model: the 300-state linear model (43k instructions, branch
    work 15M, 50 intervals) is not compiled (~150 s against a saving under a second); the
    golf swing-sized code at 2000 intervals and the cart pole's are."""
    reason = codegen.decide(codegen.estimate_compile_s(42699, 15.35e6),
                            codegen.estimate_saving_s(42699, 50 * codegen.ITERATIONS))
    assert reason is not None and reason.startswith("auto: compile ~1") and "> saving ~0." in reason
    assert codegen.decide(codegen.estimate_compile_s(130290, 1.55e6),
                          codegen.estimate_saving_s(130290, 2000 * codegen.ITERATIONS)) is None
    # the shipped golf swing (120 intervals): ~12 s of gcc, repaid within REUSE solves
    assert codegen.decide(codegen.estimate_compile_s(130290, 1.55e6),
                          codegen.estimate_saving_s(130290, 120 * codegen.ITERATIONS)) is None
    assert codegen.decide(codegen.estimate_compile_s(3320, 16359),
                          codegen.estimate_saving_s(3320, 50 * codegen.ITERATIONS)) is None


def test_auto_evaluates_a_large_linear_model_as_sx(monkeypatch, tmp_path):
    """End to end: a 120-state linear model x_i' = -x_i + u under codegen: auto is evaluated as
    SX with the reason recorded (nothing compiled, nothing cached), and codegen: off is "off"."""
    n = 120
    states = "".join(f"  x{i}: {{initial: 1}}\n" for i in range(n))
    dyn = "".join(f"  x{i}: \"-x{i} + u\"\n" for i in range(n))
    run = " + ".join(f"x{i}^2" for i in range(n))
    (tmp_path / "p.yaml").write_text(
        f"name: lin{n}\nstates:\n{states}controls:\n  u: {{}}\ndynamics:\n{dyn}"
        f"time: {{final: 1}}\nobjective: {{running: \"0.5*(u^2 + {run})\"}}\n")
    (tmp_path / "c.yaml").write_text("problem: p.yaml\ntranscription: {intervals: 10}\n")
    cache = tmp_path / "cache"
    monkeypatch.setenv("OCP_CACHE_DIR", str(cache))
    nlp = compile_config(ocp.load_config(tmp_path / "c.yaml")).nlp
    _, _, info = nlp_functions(nlp, "interval", "auto")
    assert info["codegen"].startswith("off (auto: compile ~"), info
    assert not any(cache.glob("ocp_*")) and not any(cache.glob(".tmp-*"))
    assert nlp_functions(nlp, "interval", "off")[2]["codegen"] == "off"


def _processes_with(word: str) -> list[int]:
    """Live (not zombie) processes whose command line contains ``word``."""
    pids = []
    for d in Path("/proc").iterdir():
        try:
            if word in (d / "cmdline").read_bytes().decode(errors="replace") and \
                    "State:\tZ" not in (d / "status").read_text():
                pids.append(int(d.name))
        except (OSError, ValueError):
            continue
    return pids


@pytest.mark.parametrize("sig, code", [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_signal_during_a_compile_kills_the_compiler_and_cleans_up(root, tmp_path, sig, code):
    """SIGTERM (or SIGINT) to `ocp solve` while the compiler runs (a fake slow $CC) kills the
    compiler's process group and removes the build directory: no compiler process left, no
    .tmp-* or entry in the cache, no staged results, one-line message, exit 143 (130), no
    traceback."""
    started, tag = tmp_path / "started", f"{61 + sig / 1000:.3f}"
    cc = tmp_path / "slowcc"
    cc.write_text(f"#!/bin/sh\ntouch {started}\nsleep {tag}\nexec gcc \"$@\"\n")
    cc.chmod(0o755)
    cache = tmp_path / "cache"
    env = {**os.environ, "OCP_CACHE_DIR": str(cache), "CC": str(cc)}
    p = subprocess.Popen([sys.executable, "-m", "ocp", "solve", "configs/hager.yaml", "--quiet",
                          "--out", str(tmp_path / "out"), "--set", SMALL[0]], cwd=root, env=env,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    while not started.exists() and time.time() < deadline and p.poll() is None:
        time.sleep(0.05)
    assert started.exists(), p.communicate()
    time.sleep(0.2)
    assert _processes_with(f"sleep{chr(0)}{tag}")
    p.send_signal(sig)
    _, err = p.communicate(timeout=30)
    time.sleep(0.2)
    left = _processes_with(f"sleep{chr(0)}{tag}") + _processes_with(str(cc))
    for pid in left:   # a failing run must not leave them behind either
        os.kill(pid, signal.SIGKILL)
    assert not left
    assert list(cache.iterdir()) == []
    # the run's staged results bundle is removed too, and no results directory appears
    assert sorted(x.name for x in tmp_path.iterdir()) == ["cache", "slowcc", "started"]
    assert "Traceback" not in err and p.returncode == code, err


@pytest.mark.skipif(os.geteuid() != 0, reason="chown to another user needs root")
def test_library_owned_by_another_user_is_not_loaded(root, tmp_path):
    """A planted library (valid manifest) in our cache but owned by another uid is never
    loaded (its constructor's marker never appears) and never deleted: one warning line, the
    library is built in a private temporary directory, the cost is right."""
    cache, marker = tmp_path / "cache", tmp_path / "marker"
    _plant(_entry(cache), marker, tmp_path)
    os.chmod(cache, 0o700)
    so = _entry(cache) / "lib.so"
    os.chown(so, 65534, 65534)
    p, s = _cli(root, tmp_path / "out", cache)
    assert p.returncode == 0 and "Traceback" not in p.stderr, p.stderr
    assert not marker.exists()
    assert s["timing"]["codegen"] == "compiled" and abs(s["cost"] - HAGER_8) < 1e-10
    assert so.stat().st_uid == 65534   # left alone
    warnings = [line for line in p.stderr.splitlines() if "codegen cache" in line]
    assert len(warnings) == 1 and "owned by uid 65534" in warnings[0], p.stderr
    assert sorted(os.listdir(cache)) == [_entry(cache).name]   # nothing built in there


def _solve_hager(*extra):
    return ocp.load_config(ROOT / "configs/hager.yaml", SMALL + list(extra)).solve(quiet=True)


def _tree(d: Path) -> list:
    return sorted((str(p.relative_to(d)), p.lstat().st_ino) for p in d.rglob("*"))


@pytest.mark.parametrize("when, warm", [("open", False), ("open", True), ("verify", True)])
def test_cache_path_swapped_for_a_symlink_after_it_was_opened(monkeypatch, tmp_path, when,
                                                              warm):
    """The attack of the review, made deterministic: right after ocp opened the cache directory
    (or verified the entry), the directory's path is renamed away and replaced by a symlink to
    an attacker's directory holding a planted library with a valid manifest. ocp goes on
    through its descriptors: the planted constructor never runs, nothing is created in or
    deleted from the attacker's directory, the entry is built (or loaded) in the real one, and
    the cost is hager's."""
    cache, planted, marker = tmp_path / "cache", tmp_path / "planted", tmp_path / "marker"
    _plant(_entry(planted), marker, tmp_path)
    os.chmod(planted, 0o700)
    monkeypatch.setenv("OCP_CACHE_DIR", str(cache))
    if warm:
        assert _solve_hager().timing["codegen"] == "compiled"
    before, moved = _tree(planted), tmp_path / "moved"

    def swap():
        os.rename(cache, moved)
        cache.symlink_to(planted)

    name = "_open_cache" if when == "open" else "_verify"
    real = getattr(codegen, name)

    def hooked(*args):
        out = real(*args)
        if not moved.exists():
            swap()
        return out

    monkeypatch.setattr(codegen, name, hooked)
    r = _solve_hager()
    assert moved.exists() and cache.is_symlink()
    assert not marker.exists()
    assert r.timing["codegen"] == ("cached" if warm else "compiled")
    assert abs(r.cost - HAGER_8) < 1e-10
    assert _tree(planted) == before
    assert (moved / _entry(cache).name / "lib.so").stat().st_uid == os.getuid()
    assert not [p for p in os.listdir(moved) if p.startswith(".tmp-")]


@pytest.mark.parametrize("what", ["entry after verify", "cache after open",
                                  "build directory before rename"])
def test_cache_vanishing_midway_is_no_error(monkeypatch, tmp_path, capsys, what):
    """The entry deleted between its verification and the load (it is loaded from the verified
    descriptor), the whole cache directory deleted after it was opened (built in a private
    directory, one warning line), the build directory deleted before its rename (loaded from
    the built descriptor): no exception, at most one warning, hager's cost."""
    cache = tmp_path / "cache"
    monkeypatch.setenv("OCP_CACHE_DIR", str(cache))
    if what == "entry after verify":
        assert _solve_hager().timing["codegen"] == "compiled"
        name, damage = "_verify", lambda: shutil.rmtree(_entry(cache))
    elif what == "cache after open":
        name, damage = "_open_cache", lambda: shutil.rmtree(cache)
    else:
        name = "_build"

        def damage():
            for p in cache.glob(".tmp-*"):
                shutil.rmtree(p)
    real = getattr(codegen, name)

    def hooked(*args):
        out = real(*args)
        damage()
        return out

    monkeypatch.setattr(codegen, name, hooked)
    capsys.readouterr()
    r = _solve_hager()
    assert r.timing["codegen"] in ("cached", "compiled"), r.timing
    assert abs(r.cost - HAGER_8) < 1e-10
    err = capsys.readouterr().err
    assert "Traceback" not in err and len(err.strip().splitlines()) <= 1, err


def test_two_models_loaded_in_one_process_stay_apart(monkeypatch, tmp_path):
    """Libraries are loaded through /proc/self/fd/<n>; the dynamic linker knows a library by
    that string, so a reused descriptor number would silently give the first model's code to
    the second. Two models compiled in one process each get their own cost."""
    monkeypatch.setenv("OCP_CACHE_DIR", str(tmp_path / "cache"))
    for name in ("hager", "lqr_scalar", "hager"):
        config = ROOT / f"configs/{name}.yaml"
        on = ocp.load_config(config, SMALL + ["solver.codegen=on"]).solve(quiet=True)
        off = ocp.load_config(config, SMALL + ["solver.codegen=off"]).solve(quiet=True)
        assert on.timing["codegen"] in ("cached", "compiled")
        assert abs(on.cost - off.cost) < 1e-9 * max(1.0, abs(off.cost)), name
