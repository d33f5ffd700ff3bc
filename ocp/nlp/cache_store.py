"""The compiled-code cache on disk, reached only through verified file descriptors.

The cache directory is opened once (O_DIRECTORY | O_NOFOLLOW) and checked with fstat (a
directory, ours, not group/other-writable); every later step works relative to that
descriptor (dir_fd=...), and paths handed to other programs are /proc/self/fd/<fd> paths, so
renaming any ancestor cannot redirect us. An entry (``ocp_<key24>/`` with ``lib.so`` and
``manifest.json``) is verified the same way before loading: ours, regular, not writable by
others, the manifest naming the key, the library's SHA-256 read from the open descriptor.
"""
from __future__ import annotations

import hashlib
import json
import os
import stat
import sys
import time
from pathlib import Path


STALE_TMP_S = 3600.0   # .tmp-* build directories older than this are a killed build's


_warned: set = set()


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
