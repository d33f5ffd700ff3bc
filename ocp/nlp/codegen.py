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
import tempfile
from pathlib import Path

import casadi as ca

from ..signals import raising
from .cache_store import (  # noqa: F401 (cache_dir, trusted_cache_dir: the module's API)
    _Bad, _DIR, _FILE, _open_at, _open_cache, _proc_path, _remove, _remove_stale, _sha256_fd, _verify, _warn, cache_dir, trusted_cache_dir)
from .compile_cost import (  # noqa: F401 (re-exported: ocp.nlp.codegen's API)
    COMPILE_FIXED_S, COMPILE_S_PER_INSTRUCTION, COMPILE_BRANCH_COEFF, COMPILE_BRANCH_POWER, SAVING_S_PER_INSTRUCTION, ITERATIONS, FREE_COMPILE_S, REUSE, estimate_compile_s, estimate_saving_s, decide, auto_reason)

FLAGS = ("-O1", "-fPIC", "-shared")
"""Compiler flags: -O1 compiles the large generated expressions several times faster than
-O2/-O3 for the same evaluation speed on these straight-line codes."""

class CodegenUnavailable(RuntimeError):
    """No working C compiler, or the compilation failed."""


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
