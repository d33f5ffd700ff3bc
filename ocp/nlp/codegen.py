"""Compile small SX Functions to C shared libraries, cached on disk by a hash of the model.

The per-interval Functions of a transcription (values, Jacobian, Lagrangian Hessian) do not
depend on the number of intervals, so one compilation serves every mesh of a model: the cache
key is a SHA-256 of the Functions' serialisation, the CasADi version and the compiler flags.
Cache directory: $OCP_CACHE_DIR, else $XDG_CACHE_HOME/ocp, else ~/.cache/ocp.

Loading a library runs its code, so the cache is verified before anything is loaded, and
everything goes through open descriptors, never through names that could be swapped:
- the directory is opened once (``O_DIRECTORY | O_NOFOLLOW``, created 0o700 when missing) and
  checked by fstat: ours, a directory, not writable by group or others; from then on every
  operation is relative to that descriptor (``dir_fd=``), and the compiler runs in
  ``/proc/self/fd/<fd>`` of the build directory, so renaming the path or any ancestor cannot
  redirect us. Otherwise (or without /proc/self/fd) a one-line warning (once per directory and
  process) and the library is built in a private temporary directory, removed once loaded;
- one entry per key, ``ocp_<key[:24]>/`` holding ``lib.so`` and ``manifest.json`` ({key,
  sha256, casadi, flags}), built in ``.tmp-*`` inside the cache and renamed into place (a
  parallel builder's entry that won the rename is kept);
- before ``casadi.external``: the entry and both files, opened ``O_NOFOLLOW`` relative to their
  directory, are ours, regular and not group/other-writable (fstat), the manifest names this
  key and the SHA-256 of the open library matches; the library is loaded through
  ``/proc/self/fd/<that descriptor>``, so the bytes hashed are the bytes loaded. A bad entry of
  ours (truncated, empty, junk, another model's) is deleted and rebuilt; anything in it that is
  not ours is left alone, with a warning, and we build elsewhere. Any failure in the cache (an
  entry vanishing, EEXIST, EACCES, ...) ends in a build elsewhere, never an exception. Old
  flat ``ocp_*.so`` are ignored.
SIGINT / SIGTERM during a compilation kill the compiler's process group, remove the temporary
directory and raise :class:`ocp.errors.Interrupted`.
"""
from __future__ import annotations

import errno
import hashlib
import json
import os
import secrets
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
    """Why a file or directory with (l/f)stat ``st`` is not trustworthy, or None."""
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


_DIR = os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW | os.O_CLOEXEC
_FILE = os.O_RDONLY | os.O_NOFOLLOW | os.O_CLOEXEC | os.O_NONBLOCK   # a FIFO never blocks


def _proc_path(fd: int) -> str | None:
    """``/proc/self/fd/<fd>`` if it resolves through the descriptor (Linux), else None."""
    path = f"/proc/self/fd/{fd}"
    try:
        a, b = os.stat(path), os.fstat(fd)
    except OSError:
        return None
    return path if (a.st_dev, a.st_ino) == (b.st_dev, b.st_ino) else None


def _open_cache() -> tuple[int | None, str | None]:
    """The cache directory, created 0o700 when missing, opened once: (its descriptor, None),
    or (None, why it is not trusted). Everything after this goes through the descriptor
    (``dir_fd=``, ``/proc/self/fd/<fd>/...``), so renaming the path or any ancestor cannot
    redirect us."""
    d = cache_dir()
    try:
        try:
            fd = os.open(d, _DIR)
        except FileNotFoundError:
            os.makedirs(d, mode=0o700, exist_ok=True)
            fd = os.open(d, _DIR)
    except OSError as exc:   # ELOOP or ENOTDIR (a symlink, a file), EACCES, ...
        try:
            problem = _owned_problem(os.lstat(d), "directory") or \
                f"cannot open it: {exc.strerror or exc}"
        except OSError:   # nothing there, and it cannot be made (under a file, say)
            problem = f"cannot create it: {exc.strerror or exc}"
        return None, problem
    try:
        problem = _owned_problem(os.fstat(fd), "directory")
        if problem is None and _proc_path(fd) is None:
            problem = "no /proc/self/fd to use it by descriptor"
    except OSError as exc:
        problem = f"cannot stat it: {exc.strerror or exc}"
    if problem:
        os.close(fd)
        return None, problem
    return fd, None


def trusted_cache_dir() -> tuple[Path, str | None]:
    """The cache directory (created 0o700 when missing) and why it is not trusted, or None."""
    fd, problem = _open_cache()
    if fd is not None:
        os.close(fd)
    return cache_dir(), problem


def _open_at(dfd: int, name: str, kind: str) -> int:
    """``name`` in the directory ``dfd`` opened without following a symlink and checked by
    fstat (ours, a ``kind``, not group/other-writable); raises _Bad (``ours``: the thing is
    ours, so a bad entry holding it may be deleted) or FileNotFoundError."""
    try:
        fd = os.open(name, _DIR if kind == "directory" else _FILE, dir_fd=dfd)
    except FileNotFoundError:
        raise
    except OSError as exc:   # ELOOP (a symlink), ENOTDIR (a file), EACCES, ...
        try:
            st = os.lstat(name, dir_fd=dfd)
        except FileNotFoundError:
            raise
        except OSError:
            raise _Bad(f"{name}: {exc.strerror or exc}", False) from None
        raise _Bad(f"{name}: {_owned_problem(st, kind) or exc.strerror or exc}",
                   st.st_uid == os.getuid()) from None
    try:
        st = os.fstat(fd)
        problem = _owned_problem(st, kind)
    except OSError as exc:
        st, problem = None, exc.strerror or str(exc)
    if problem:
        os.close(fd)
        raise _Bad(f"{name}: {problem}", st is not None and st.st_uid == os.getuid())
    return fd


def _read_fd(fd: int, limit: int | None = None) -> bytes:
    """The whole content of the open file ``fd`` (from offset 0), at most ``limit`` bytes."""
    parts, offset = [], 0
    while limit is None or offset < limit:
        chunk = os.pread(fd, 1 << 20, offset)
        if not chunk:
            break
        parts.append(chunk)
        offset += len(chunk)
    return b"".join(parts)


def _sha256_fd(fd: int) -> str:
    h, offset = hashlib.sha256(), 0
    while chunk := os.pread(fd, 1 << 20, offset):
        h.update(chunk)
        offset += len(chunk)
    return h.hexdigest()


def _verify(dfd: int, name: str, key: str) -> tuple[int, str] | None:
    """(an open descriptor of ``name/lib.so`` in the cache ``dfd``, its SHA-256) if the entry
    is a verified build of ``key``; None if it is absent; raises _Bad otherwise. The library
    is hashed through the descriptor returned, which is what gets loaded."""
    try:
        efd = _open_at(dfd, name, "directory")
    except FileNotFoundError:
        return None
    except _Bad as bad:
        raise _Bad(str(bad).split(": ", 1)[-1], bad.ours) from None
    so, ok = None, False
    try:
        try:
            so = _open_at(efd, "lib.so", "regular file")
            mfd = _open_at(efd, "manifest.json", "regular file")
        except FileNotFoundError as exc:
            raise _Bad(f"{Path(exc.filename or 'lib.so').name}: missing", True) from None
        try:
            meta = json.loads(_read_fd(mfd, 1 << 16))
            want_key, want_sha = meta["key"], meta["sha256"]
        except (OSError, ValueError, KeyError, TypeError):
            raise _Bad("manifest.json: unreadable", True) from None
        finally:
            os.close(mfd)
        if want_key != key:
            raise _Bad("manifest.json: built for another model", True)
        sha = _sha256_fd(so)
        if sha != want_sha:
            raise _Bad("lib.so: SHA-256 differs from the manifest's", True)
        ok = True
        return so, sha
    except OSError as exc:   # a read error, or the entry going away under us: rebuild
        raise _Bad(exc.strerror or str(exc), True) from None
    finally:
        os.close(efd)
        if so is not None and not ok:
            os.close(so)


def _remove(dfd: int, name: str) -> None:
    """Delete ``name`` in the directory ``dfd``: a file, a symlink (not its target) or a
    directory tree (never following a symlink); errors (it vanished, ...) are ignored."""
    try:
        st = os.lstat(name, dir_fd=dfd)
        if not stat.S_ISDIR(st.st_mode):
            os.unlink(name, dir_fd=dfd)
            return
        fd = os.open(name, _DIR, dir_fd=dfd)
    except OSError:
        return
    try:
        if os.path.samestat(os.fstat(fd), st):
            for child in os.listdir(fd):
                _remove(fd, child)
    except OSError:
        pass
    finally:
        os.close(fd)
    try:
        os.rmdir(name, dir_fd=dfd)
    except OSError:
        pass


_kept: dict[str, int] = {}
"""SHA-256 -> the open descriptor a library was loaded through, kept for the process: the
dynamic linker knows a loaded library by its path string, so ``/proc/self/fd/./<n>`` must never
name other bytes later (a reused descriptor number would silently give the first library)."""


def _load_fd(names, so: int, sha: str) -> list[ca.Function]:
    """Load the verified library open as ``so`` (consumed) through ``/proc/self/fd``: the
    bytes hashed are the bytes loaded, whatever happens to the names meanwhile."""
    import ctypes
    fd = _kept.get(sha)
    if fd is None:
        fd = so
    else:   # the same bytes are loaded already, through the kept descriptor
        os.close(so)
    # "/./": CasADi appends ".so" to a name without a dot
    path = f"/proc/self/fd/./{fd}"
    if _kept.get(sha) != fd:
        try:   # dlopen it by this exact name first: CasADi's fallbacks (./<path>) never run
            ctypes.CDLL(path)
        except OSError as exc:
            os.close(fd)
            raise RuntimeError(f"dlopen refused it: {exc}") from None
        _kept[sha] = fd
    return _load(names, path)


def _load(names, so: str) -> list[ca.Function]:
    # finite differences only so that CasADi can build (never evaluate, see ocp.nlp.assembly) the
    # derivative Functions nlpsol creates by default
    return [ca.external(n, so, {"enable_fd": True}) for n in names]


def compile_functions(make, names: list[str], key: str, on_compile=None,
                      decide=None) -> tuple[list[ca.Function], str]:
    """The Functions ``make()`` returns (named ``names``) as compiled externals and how they
    were made: "cached", "compiled", or "off (<reason>)" when ``decide(functions)`` returned
    a reason not to compile (then they are ``make()``'s own SX Functions). On a cache hit
    ``make`` is never called (the derivative Functions cost more to build and hash than to
    load). Raises CodegenUnavailable without a working compiler or when it fails.
    ``on_compile(where)`` is called before a compilation; a cached library is used even when no
    compiler is installed any more."""
    d = cache_dir()
    dfd, distrust = _open_cache()
    try:
        return _compile(make, names, key, on_compile, decide, d, dfd, distrust)
    finally:
        if dfd is not None:
            os.close(dfd)


def _compile(make, names, key, on_compile, decide, d: Path, dfd: int | None,
             distrust: str | None) -> tuple[list[ca.Function], str]:
    name = f"ocp_{key[:24]}"
    entry, distrusted = d / name, d
    if dfd is not None:
        try:
            found = _verify(dfd, name, key)
            if found is not None:
                return _load_fd(names, *found), "cached"
        except _Bad as bad:
            if bad.ours:
                _remove(dfd, name)
            else:   # never deleted: not ours
                distrust, distrusted = str(bad), entry
        except RuntimeError:   # a verified library CasADi cannot use: rebuild it
            _remove(dfd, name)
        except OSError as exc:   # anything else racing us: build elsewhere
            distrust = f"cannot use it: {exc.strerror or exc}"
        if distrust is not None:
            dfd = None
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
            if dfd is not None:
                try:
                    return _build_cached(functions, names, cc, dfd, name, key), "compiled"
                except OSError as exc:   # the cache failed us midway (races, EACCES, ENOSPC)
                    _warn(d, f"cannot build in it: {exc.strerror or exc}")
            return _build_private(functions, names, cc, key), "compiled"
    except CodegenUnavailable:
        raise
    except OSError as exc:   # an unwritable temporary directory, a vanished compiler
        raise CodegenUnavailable(f"cannot build in a temporary directory: {exc}") from None
    except RuntimeError as exc:   # CasADi refused the fresh library
        detail = " ".join(str(exc).split())[:200]
        raise CodegenUnavailable(f"cannot load the compiled library: {detail}") from None


def _build_cached(functions: list, names, cc: str, dfd: int, name: str,
                  key: str) -> list[ca.Function]:
    """Build in ``.tmp-*`` inside the cache ``dfd``, rename it to ``name`` and load the
    library through the descriptor it was hashed from."""
    _remove_stale(dfd)
    tmp = f".tmp-{secrets.token_hex(8)}"
    os.mkdir(tmp, 0o700, dir_fd=dfd)
    try:
        try:
            tfd = _open_at(dfd, tmp, "directory")
        except _Bad as bad:
            raise OSError(errno.EPERM, str(bad)) from None
        try:
            so, sha = _build(functions, cc, tfd, _proc_path(tfd) or "", key)
        finally:
            os.close(tfd)
        try:
            for attempt in range(2):
                try:
                    os.rename(tmp, name, src_dir_fd=dfd, dst_dir_fd=dfd)
                    break
                except OSError:   # an entry is there (a parallel build's, or junk of ours)
                    if attempt:
                        break
                    try:
                        found = _verify(dfd, name, key)
                    except _Bad as bad:
                        if not bad.ours:
                            break
                        _remove(dfd, name)
                        continue
                    if found is not None:   # a parallel build's: it stays, ours goes
                        os.close(found[0])
                        break
        except OSError:
            pass   # the cache entry is a nicety: the library is loaded by descriptor
        return _load_fd(names, so, sha)
    finally:
        _remove(dfd, tmp)


def _build_private(functions: list, names, cc: str, key: str) -> list[ca.Function]:
    """Build in a private temporary directory and load the library; nothing is left."""
    tmp = tempfile.mkdtemp(prefix="ocp-")
    try:
        tfd = os.open(tmp, _DIR)
        try:
            proc = _proc_path(tfd)
            so, sha = _build(functions, cc, tfd, proc or tmp, key)
        finally:
            os.close(tfd)
        if proc:
            return _load_fd(names, so, sha)
        os.close(so)
        return _load(names, os.path.join(tmp, "lib.so"))   # dlopen keeps the mapping
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def _remove_stale(dfd: int) -> None:
    """Delete our ``.tmp-*`` build directories older than STALE_TMP_S (a killed build's)."""
    now = time.time()
    for name in os.listdir(dfd):
        if not name.startswith(".tmp-"):
            continue
        try:
            st = os.lstat(name, dir_fd=dfd)
        except OSError:
            continue
        if st.st_uid == os.getuid() and now - st.st_mtime > STALE_TMP_S:
            _remove(dfd, name)


def _build(functions: list, cc: str, bfd: int, where: str, key: str) -> tuple[int, str]:
    """Generate and compile ``lib.so`` with its ``manifest.json`` in the directory open as
    ``bfd`` (``where``: a path to it, ``/proc/self/fd/<bfd>`` on Linux); (an open descriptor
    of the library, its SHA-256)."""
    if not where:
        raise OSError(errno.ENOENT, "no /proc/self/fd path for the build directory")
    src = f"ocp_{key[:24]}.c"
    cg = ca.CodeGenerator(src, {"with_header": False})
    for f in functions:
        cg.add(f)
    cg.generate(where + os.sep)
    # the compiler runs in the directory itself (chdir through the descriptor), relative names
    returncode, err = _run([cc, *FLAGS, src, "-o", "lib.so", "-lm"], where, bfd)
    try:
        os.unlink(src, dir_fd=bfd)
    except FileNotFoundError:
        pass
    if returncode != 0:
        detail = " ".join(err.split())[:300] or f"exit status {returncode}"
        raise CodegenUnavailable(f"{Path(cc).name} failed: {detail}")
    so = os.open("lib.so", _FILE, dir_fd=bfd)
    try:
        st = os.fstat(so)
        if not stat.S_ISREG(st.st_mode) or st.st_uid != os.getuid():
            raise OSError(errno.EPERM, "the compiler's lib.so is not our regular file")
        os.fchmod(so, 0o700)
        sha = _sha256_fd(so)
        manifest = {"key": key, "sha256": sha, "casadi": ca.__version__, "flags": list(FLAGS)}
        mfd = os.open("manifest.json", os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW
                      | os.O_CLOEXEC, 0o600, dir_fd=bfd)
        with os.fdopen(mfd, "w") as fh:
            fh.write(json.dumps(manifest, indent=1))
    except BaseException:
        os.close(so)
        raise
    return so, sha


def _run(cmd: list[str], cwd: str, keep_fd: int) -> tuple[int, str]:
    """Run the compiler in its own session in ``cwd`` (``keep_fd`` stays open in it, so that
    a ``/proc/self/fd/<keep_fd>`` cwd resolves); on any exception (a signal) kill its group."""
    import subprocess
    proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, errors="replace",
                            start_new_session=True, cwd=cwd, pass_fds=(keep_fd,))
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
