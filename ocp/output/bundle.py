"""Results directories as bundles: written whole into a private staging directory, committed at
once, and read back only after checking that their files belong to one run.

A run's files (summary.json, solution.npz, plots/, report.html, refined/, ipopt.log) are
written into ``.<name>.tmp-XXXX`` next to the target (mode 0700 while being written, so no one
else can plant a symlink in it) and the whole directory replaces the target in one
``renameat2(RENAME_EXCHANGE)`` (Linux; elsewhere two renames, the target missing for an
instant): a reader sees the whole old run or the whole new one, never a mix. summary.json and
solution.npz carry the same ``run_id``; :func:`read_results` refuses a pair that does not
match. Files and directories get the permissions the umask gives, like any other tool's.

Reading is bounded: summary.json at most :data:`MAX_SUMMARY_BYTES`, solution.npz at most
:data:`MAX_ARRAY_BYTES` in all, declared array sizes checked from the npy headers before
anything is allocated, no pickled objects.
"""
from __future__ import annotations

import ctypes
import json
import os
import shutil
import stat
import tempfile
import uuid
import zipfile
from pathlib import Path

import numpy as np

from ..errors import OcpError

MAX_SUMMARY_BYTES = 64 * 2**20
MAX_ARRAY_BYTES = 4 * 2**30
RESULT_FILES = ("summary.json", "solution.npz")
_RENAME_EXCHANGE = 2


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def new_run_id() -> str:
    return uuid.uuid4().hex


def check_output(out: str | Path) -> Path:
    """``out`` as an absolute path where a results directory can be committed, or an
    OcpError: a file there, a directory that is not a results directory (and not empty), or a
    parent that cannot be created or written. Called before anything is built or solved."""
    out = Path(os.path.abspath(out))
    if out.is_symlink() and out.resolve().is_dir():   # a link the user made: follow it once
        out = out.resolve()
    if out.exists() or out.is_symlink():
        if not out.is_dir() or out.is_symlink():
            raise OcpError("--out names something that is not a directory", file=str(out))
        entries = [e.name for e in os.scandir(out)]
        if entries and "summary.json" not in entries:
            raise OcpError("--out is a directory that is not an ocp results directory "
                           "(no summary.json); refusing to replace it", file=str(out),
                           hint="choose an empty or new directory")
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OcpError(f"cannot create the results directory's parent: {exc.strerror}",
                       file=str(out.parent)) from None
    if not os.access(out.parent, os.W_OK | os.X_OK):
        raise OcpError("cannot write results here (no write permission)", file=str(out.parent))
    return out


class Bundle:
    """A results directory being written. ``path`` is the staging directory (write there);
    :meth:`commit` puts it at ``target`` in one step, :meth:`discard` removes it."""

    def __init__(self, target: str | Path, run_id: str | None = None):
        self.target = check_output(target)
        self.run_id = run_id or new_run_id()
        try:
            self.path = Path(tempfile.mkdtemp(dir=self.target.parent,
                                              prefix=f".{self.target.name}.tmp-"))
        except OSError as exc:
            raise OcpError(f"cannot write results here: {exc.strerror}",
                           file=str(self.target.parent)) from None
        self.committed = False

    def commit(self) -> Path:
        """Give the staged files the umask's permissions and swap them into place."""
        mask = _umask()
        for d, dirs, files in os.walk(self.path):
            os.chmod(d, 0o777 & ~mask)
            for f in files:
                p = os.path.join(d, f)
                if not os.path.islink(p):
                    os.chmod(p, 0o666 & ~mask)
        replace_dir(self.path, self.target)
        self.committed = True
        return self.target

    def discard(self) -> None:
        if not self.committed:
            shutil.rmtree(self.path, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.discard()
        return False


def replace_dir(src: Path, dst: Path) -> None:
    """Put directory ``src`` at ``dst`` (an existing directory there is swapped out in one
    step where the system can, then removed)."""
    if os.path.lexists(dst):
        if _exchange(src, dst):
            shutil.rmtree(src, ignore_errors=True)      # src now holds the old directory
            return
        old = Path(tempfile.mkdtemp(dir=dst.parent, prefix=f".{dst.name}.old-"))
        os.rename(dst, old / "d")
        os.rename(src, dst)
        shutil.rmtree(old, ignore_errors=True)
        return
    os.rename(src, dst)


def _exchange(a: Path, b: Path) -> bool:
    """renameat2(a, b, RENAME_EXCHANGE): swap two paths atomically (Linux >= 3.15)."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        fn = libc.renameat2
    except (OSError, AttributeError):
        return False
    AT_FDCWD = -100
    return fn(AT_FDCWD, os.fsencode(a), AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE) == 0


def atomic_write(path: Path, write) -> None:
    """Write a file through ``write(fh)`` into a new temporary file next to ``path`` and
    rename it over ``path`` (which replaces a symlink there rather than writing through it)."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


# reading ------------------------------------------------------------------------------------
def _read_capped(path: Path, cap: int) -> bytes:
    try:
        st = os.stat(path)
        if not stat.S_ISREG(st.st_mode):
            raise OcpError("not a regular file", file=str(path))
        if st.st_size > cap:
            raise OcpError(f"file larger than {cap // 2**20} MB", file=str(path))
        with open(path, "rb") as fh:
            data = fh.read(cap + 1)
    except OSError as exc:
        raise OcpError(f"cannot read file: {exc.strerror}", file=str(path)) from None
    if len(data) > cap:
        raise OcpError(f"file larger than {cap // 2**20} MB", file=str(path))
    return data


def read_summary(results: str | Path) -> dict:
    """summary.json of a results directory, size-capped and checked to be a JSON object."""
    path = Path(results) / "summary.json"
    try:
        summary = json.loads(_read_capped(path, MAX_SUMMARY_BYTES))
    except (ValueError, UnicodeDecodeError) as exc:
        raise OcpError(f"corrupt summary.json ({str(exc)[:80]})", file=str(path)) from None
    if not isinstance(summary, dict) or not isinstance(summary.get("problem"), str):
        raise OcpError("not an ocp summary.json (no problem name)", file=str(path))
    return summary


def read_arrays(path: str | Path, max_bytes: int = MAX_ARRAY_BYTES) -> dict:
    """The arrays of an .npz file: every member's npy header is read first and the declared
    sizes checked (no pickled objects, at most ``max_bytes`` in all), then the data."""
    path = Path(path)
    try:
        st = os.stat(path)
    except OSError as exc:
        raise OcpError(f"cannot read file: {exc.strerror}", file=str(path)) from None
    if not stat.S_ISREG(st.st_mode):
        raise OcpError("not a regular file", file=str(path))
    out, total = {}, 0
    try:
        with zipfile.ZipFile(path) as z:
            for info in z.infolist():
                if not info.filename.endswith(".npy"):
                    raise OcpError(f"unexpected member '{info.filename[:60]}' (not an array)",
                                   file=str(path))
                with z.open(info) as fh:
                    version = np.lib.format.read_magic(fh)
                    read_header = (np.lib.format.read_array_header_1_0 if version == (1, 0)
                                   else np.lib.format.read_array_header_2_0)
                    shape, _, dtype = read_header(fh)
                    if dtype.hasobject:
                        raise OcpError("arrays of Python objects are not read", file=str(path))
                    size = int(np.prod(shape, dtype=object)) * dtype.itemsize
                    total += size
                    if total > max_bytes:
                        raise OcpError(f"arrays declare more than {max_bytes / 2**30:.0f} GB",
                                       file=str(path))
                with z.open(info) as fh:
                    out[info.filename[:-4]] = np.lib.format.read_array(fh, allow_pickle=False)
    except OcpError:
        raise
    except (zipfile.BadZipFile, ValueError, EOFError, OSError, KeyError) as exc:
        raise OcpError(f"corrupt or truncated array file ({str(exc)[:80]})",
                       file=str(path)) from None
    return out


def read_results(results: str | Path) -> tuple[dict, dict]:
    """(summary, arrays) of a results directory, checked to come from the same run."""
    results = Path(results)
    for name in RESULT_FILES:
        if not (results / name).is_file():
            raise OcpError("not a results directory (summary.json and solution.npz "
                           "expected)", file=str(results))
    summary = read_summary(results)
    arrays = read_arrays(results / "solution.npz")
    npz_id = str(arrays.pop("run_id")) if "run_id" in arrays else None
    if npz_id != summary.get("run_id"):
        raise OcpError("summary.json and solution.npz come from different runs "
                       f"(run ids {summary.get('run_id')} and {npz_id})", file=str(results))
    for key in ("t",):
        if key not in arrays or arrays[key].ndim != 1:
            raise OcpError(f"solution.npz has no valid '{key}' array", file=str(results))
    return summary, arrays
