"""Compile small SX Functions to C shared libraries, cached on disk by a hash of the model.

The per-interval Functions of a transcription (values, Jacobian, Lagrangian Hessian) do not
depend on the number of intervals, so one compilation serves every mesh of a model: the cache
key is a SHA-256 of the Functions' serialisation, the CasADi version and the compiler flags.
Cache directory: $OCP_CACHE_DIR, else $XDG_CACHE_HOME/ocp, else ~/.cache/ocp.

Loading a library runs its code, so the cache is verified before anything is loaded:
- the directory must be ours, a real directory (lstat: no symlink), not writable by group or
  others (it is created 0o700); otherwise a one-line warning (once per directory and process)
  and the library is built in a private temporary directory and removed once loaded;
- one entry per key, ``ocp_<key[:24]>/`` holding ``lib.so`` and ``manifest.json`` ({key,
  sha256, casadi, flags}), built in ``.tmp-*`` inside the cache and renamed into place (a
  parallel builder that won the rename is verified and used);
- before ``casadi.external``: the entry and both files are ours, regular (not symlinks) and
  not group/other-writable, the manifest names this key and the library's SHA-256 matches.
  A bad entry of ours (truncated, empty, junk, another model's) is deleted and rebuilt; one
  that is not ours is left alone and we build elsewhere. Old flat ``ocp_*.so`` are ignored.
SIGINT / SIGTERM during a compilation kill the compiler's process group, remove the temporary
directory and raise :class:`ocp.errors.Interrupted`.
"""
from __future__ import annotations

import hashlib
import json
import os
import shutil
import stat
import sys
import tempfile
import time
from pathlib import Path

import casadi as ca

from ..signals import raising

FLAGS = ("-O1", "-fPIC", "-shared")
"""Compiler flags: -O1 compiles the large generated expressions several times faster than
-O2/-O3 for the same evaluation speed on these straight-line codes."""

# The cost model of ``codegen: auto`` (measured 2026-12-15 on the 2-core Intel Xeon build
# machine, gcc 12.2 -O1, CasADi 3.8.2; models: the shipped hager, cart_pole, four_bar and
# golf_swing configs and synthetic linear models x_i' = -x_i + u with 50, 100 and 300 states and
# a dense 30-state one; see benchmarks/RESULTS.md, "codegen: auto"). Per model, with I the
# total SX instructions of the four interval Functions and B the sum over them of
# (input + output nonzeros) x work-vector size (each nonzero is a branch in the generated C,
# and gcc's SSA updates cost per branch and live variable), gcc takes
#     t = 0.08 s + 55 us * I + 1.1e-9 s * B**1.55
# within a factor 1.5 from 0.09 s (hager) to 211 s and 3.5 GB (300 linear states, I = 43k,
# where a linear-in-I model predicts 2 s). Compiled C saves 4.3 ns per instruction and
# evaluation over CasADi's SX virtual machine (golf swing 4.3, four_bar 4.6, cart_pole 1.6,
# linear 50 states 1.3), and a solve evaluates each interval Function about once per Ipopt
# iteration (shipped configs: 11 to 180 iterations; ITERATIONS is the estimate).
COMPILE_FIXED_S, COMPILE_S_PER_INSTRUCTION = 0.08, 55e-6
COMPILE_BRANCH_COEFF, COMPILE_BRANCH_POWER = 1.1e-9, 1.55
SAVING_S_PER_INSTRUCTION = 4.3e-9
ITERATIONS = 100
FREE_COMPILE_S = 5.0   # auto compiles whatever is estimated to take less than this
REUSE = 3              # solves of one model that a cached library is expected to serve

STALE_TMP_S = 3600.0   # .tmp-* build directories older than this are a killed build's
_warned: set = set()


class CodegenUnavailable(RuntimeError):
    """No working C compiler, or the compilation failed."""


class _Bad(Exception):
    """A cache entry that must not be loaded; ``ours``: we may delete it."""

    def __init__(self, reason: str, ours: bool):
        super().__init__(reason)
        self.ours = ours


def cache_dir() -> Path:
    """Where compiled libraries are kept."""
    if os.environ.get("OCP_CACHE_DIR"):
        return Path(os.environ["OCP_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "ocp"


def compiler() -> str | None:
    """The C compiler to use: $CC, else cc, gcc or clang on the PATH."""
    for name in filter(None, (os.environ.get("CC"), "cc", "gcc", "clang")):
        path = shutil.which(name)
        if path:
            return path
    return None


def model_hash(functions: list[ca.Function], salt: str = "") -> str:
    """A key for the compiled code of ``functions`` (or of Functions derived from them by
    code that ``salt`` identifies): changes whenever their math does."""
    h = hashlib.sha256()
    h.update(ca.__version__.encode())
    h.update(" ".join(FLAGS).encode())
    h.update(salt.encode())
    for f in functions:
        h.update(f.name().encode())
        h.update(f.serialize().encode())
    return h.hexdigest()


def _warn(where: Path, reason: str) -> None:
    if (str(where), reason) not in _warned:
        _warned.add((str(where), reason))
        print(f"ocp: warning: not using the codegen cache {where} ({reason}); compiling in a "
              "private temporary directory instead", file=sys.stderr, flush=True)


def _owned_problem(st: os.stat_result, kind: str) -> str | None:
    """Why a file or directory with lstat ``st`` is not trustworthy, or None."""
    want = stat.S_ISDIR if kind == "directory" else stat.S_ISREG
    if stat.S_ISLNK(st.st_mode):
        return "a symlink"
    if not want(st.st_mode):
        return f"not a {kind}"
    if st.st_uid != os.getuid():
        return f"owned by uid {st.st_uid}, not {os.getuid()}"
    if st.st_mode & 0o022:
        return f"writable by group or others (mode {stat.S_IMODE(st.st_mode):o})"
    return None


def trusted_cache_dir() -> tuple[Path, str | None]:
    """The cache directory (created 0o700 when missing) and why it is not trusted, or None."""
    d = cache_dir()
    try:
        try:
            st = os.lstat(d)
        except FileNotFoundError:
            os.makedirs(d, mode=0o700, exist_ok=True)
            st = os.lstat(d)
    except OSError as exc:
        return d, f"cannot create it: {exc.strerror or exc}"
    return d, _owned_problem(st, "directory")


def _verify(entry: Path, key: str) -> Path | None:
    """``entry/lib.so`` if the entry is a verified build of ``key``, None if absent; raises
    _Bad otherwise."""
    try:
        st = os.lstat(entry)
    except FileNotFoundError:
        return None
    except OSError as exc:
        raise _Bad(f"cannot stat it: {exc.strerror}", False) from None
    problem = _owned_problem(st, "directory")
    if problem:   # ours (a symlink or junk we made, say) is deleted, never followed
        raise _Bad(problem, st.st_uid == os.getuid())
    so, manifest = entry / "lib.so", entry / "manifest.json"
    for path in (so, manifest):
        try:
            problem = _owned_problem(os.lstat(path), "regular file")
        except OSError as exc:
            problem = exc.strerror or str(exc)
        if problem:
            raise _Bad(f"{path.name}: {problem}", True)
    try:
        meta = json.loads(manifest.read_text())
        want_key, want_sha = meta["key"], meta["sha256"]
    except (OSError, ValueError, KeyError, TypeError):
        raise _Bad("manifest.json: unreadable", True) from None
    if want_key != key:
        raise _Bad("manifest.json: built for another model", True)
    if hashlib.sha256(so.read_bytes()).hexdigest() != want_sha:
        raise _Bad("lib.so: SHA-256 differs from the manifest's", True)
    return so


def _remove(path: Path) -> None:
    """Delete a file, a symlink (not its target) or a directory tree of ours."""
    try:
        if stat.S_ISDIR(os.lstat(path).st_mode):
            shutil.rmtree(path, ignore_errors=True)
        else:
            os.unlink(path)
    except OSError:
        pass


def _load(names, so: Path) -> list[ca.Function]:
    # finite differences only so that CasADi can build (never evaluate, see ocp.nlp.assembly) the
    # derivative Functions nlpsol creates by default
    return [ca.external(n, str(so), {"enable_fd": True}) for n in names]


def compile_functions(make, names: list[str], key: str, on_compile=None,
                      decide=None) -> tuple[list[ca.Function], str]:
    """The Functions ``make()`` returns (named ``names``) as compiled externals and how they
    were made: "cached", "compiled", or "off (<reason>)" when ``decide(functions)`` returned
    a reason not to compile (then they are ``make()``'s own SX Functions). On a cache hit
    ``make`` is never called (the derivative Functions cost more to build and hash than to
    load). Raises CodegenUnavailable without a working compiler or when it fails.
    ``on_compile(where)`` is called before a compilation; a cached library is used even when no
    compiler is installed any more."""
    d, distrust = trusted_cache_dir()
    entry = d / f"ocp_{key[:24]}"
    distrusted = d
    if distrust is None:
        try:
            so = _verify(entry, key)
            if so is not None:
                return _load(names, so), "cached"
        except _Bad as bad:
            if bad.ours:
                _remove(entry)
            else:
                distrust, distrusted = str(bad), entry
        except RuntimeError:   # a verified library CasADi cannot use: rebuild it
            _remove(entry)
    cc = compiler()
    if cc is None:
        raise CodegenUnavailable("no C compiler found (set CC, or install cc/gcc/clang)")
    functions = make()
    reason = decide(functions) if decide is not None else None
    if reason:
        return functions, f"off ({reason})"
    if distrust is not None:
        _warn(distrusted, distrust)
    if on_compile is not None:
        on_compile(f"cached as {entry}" if distrust is None
                   else "in a private temporary directory")
    try:
        with raising():
            if distrust is None:
                return _build_cached(functions, names, cc, d, entry, key), "compiled"
            tmp = tempfile.mkdtemp(prefix="ocp-")
            try:
                return _load(names, _build(functions, cc, Path(tmp), key)), "compiled"
            finally:   # dlopen keeps the mapping: nothing is left behind
                shutil.rmtree(tmp, ignore_errors=True)
    except OSError as exc:   # an unwritable cache directory, a vanished compiler
        where = d if distrust is None else "a temporary directory"
        raise CodegenUnavailable(f"cannot build in {where}: {exc}") from None
    except RuntimeError as exc:   # CasADi refused the fresh library
        detail = " ".join(str(exc).split())[:200]
        raise CodegenUnavailable(f"cannot load the compiled library: {detail}") from None


def _build_cached(functions: list, names, cc: str, d: Path, entry: Path,
                  key: str) -> list[ca.Function]:
    """Build in ``d/.tmp-*``, rename it to ``entry`` and load it."""
    _remove_stale(d)
    tmp = Path(tempfile.mkdtemp(prefix=".tmp-", dir=d))
    try:
        so = _build(functions, cc, tmp, key)
        for _ in range(2):
            try:
                os.rename(tmp, entry)
                return _load(names, entry / "lib.so")
            except OSError:   # a parallel build won the rename, or junk of ours is there
                try:
                    winner = _verify(entry, key)
                    if winner is not None:
                        return _load(names, winner)
                except _Bad as bad:
                    if not bad.ours:
                        break
                    _remove(entry)
        return _load(names, so)   # from the temporary directory, removed once loaded
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)


def _remove_stale(d: Path) -> None:
    """Delete our ``.tmp-*`` build directories older than STALE_TMP_S (a killed build's)."""
    now = time.time()
    for p in d.glob(".tmp-*"):
        try:
            st = os.lstat(p)
        except OSError:
            continue
        if st.st_uid == os.getuid() and now - st.st_mtime > STALE_TMP_S:
            _remove(p)


def _build(functions: list, cc: str, out: Path, key: str) -> Path:
    """Generate and compile ``out/lib.so`` with its ``manifest.json``; the library's path."""
    cg = ca.CodeGenerator(f"ocp_{key[:24]}.c", {"with_header": False})
    for f in functions:
        cg.add(f)
    src = cg.generate(str(out) + os.sep)
    so = out / "lib.so"
    returncode, err = _run([cc, *FLAGS, src, "-o", str(so), "-lm"])
    os.unlink(src)
    if returncode != 0:
        detail = " ".join(err.split())[:300] or f"exit status {returncode}"
        raise CodegenUnavailable(f"{Path(cc).name} failed: {detail}")
    manifest = {"key": key, "sha256": hashlib.sha256(so.read_bytes()).hexdigest(),
                "casadi": ca.__version__, "flags": list(FLAGS)}
    (out / "manifest.json").write_text(json.dumps(manifest, indent=1))
    os.chmod(so, 0o700)
    return so


def _run(cmd: list[str]) -> tuple[int, str]:
    """Run the compiler in its own session; on any exception (a signal) kill its group."""
    import subprocess
    proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, errors="replace",
                            start_new_session=True)
    try:
        out, _ = proc.communicate()
    except BaseException:
        _kill_group(proc)
        raise
    return proc.returncode, out


def _kill_group(proc) -> None:
    import signal
    import subprocess
    for sig, wait in ((signal.SIGTERM, 2.0), (signal.SIGKILL, None)):
        try:
            os.killpg(proc.pid, sig)
        except (ProcessLookupError, PermissionError):
            pass
        try:   # then SIGKILL whatever is left of the group, leader gone or not
            proc.wait(wait)
        except subprocess.TimeoutExpired:
            pass


def estimate_compile_s(instructions: int, branch_work: float) -> float:
    """gcc -O1 seconds for code of ``instructions`` SX instructions and ``branch_work``
    (sum of (input + output nonzeros) x work size), by the measured model above."""
    return (COMPILE_FIXED_S + COMPILE_S_PER_INSTRUCTION * instructions
            + COMPILE_BRANCH_COEFF * branch_work ** COMPILE_BRANCH_POWER)


def estimate_saving_s(instructions: int, evaluations: float) -> float:
    """Seconds compiled C saves over SX for ``evaluations`` calls of all the Functions."""
    return SAVING_S_PER_INSTRUCTION * instructions * evaluations


def decide(compile_s: float, saving_s: float) -> str | None:
    """None to compile, else why not ("auto: compile ~89 s > saving ~0.9 s x 3 solves").
    The library is cached per model, so it serves every later solve of the model on any
    mesh: a compile repaid within REUSE solves is worth it (the golf swing: ~12 s against
    ~6.7 s saved per solve)."""
    if compile_s <= FREE_COMPILE_S or compile_s <= REUSE * saving_s:
        return None
    return (f"auto: compile ~{_secs(compile_s)} s > saving ~{_secs(saving_s)} s "
            f"x {REUSE} solves")


def auto_reason(functions: list[ca.Function], intervals: int) -> str | None:
    """decide() for the SX ``functions``, each evaluated ``intervals`` times per iteration."""
    instructions = sum(f.n_instructions() for f in functions)
    branch_work = sum((f.nnz_in() + f.nnz_out()) * f.sz_w() for f in functions)
    return decide(estimate_compile_s(instructions, branch_work),
                  estimate_saving_s(instructions, intervals * ITERATIONS))


def _secs(x: float) -> str:
    return f"{x:.0f}" if x >= 10 else f"{x:.1f}" if x >= 0.1 else f"{x:.2g}"
