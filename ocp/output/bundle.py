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
MAX_COMPRESSION = 20     # our arrays are stored uncompressed; a denser member is a bomb
RUN_ID = "bundle/run_id"  # the run id's array in solution.npz (no variable name has a '/')
FIGURE_SUFFIXES = (".png", ".svg", ".pdf", ".gif")
RESULT_FILES = ("summary.json", "solution.npz")
_RENAME_EXCHANGE = 2


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def new_run_id() -> str:
    return uuid.uuid4().hex


OURS = frozenset(("summary.json", "solution.npz", "plots", "report.html", "refined",
                  "ipopt.log", "compare"))
"""The entries ocp writes in a results directory; a directory with anything else is not ours."""


def _figures_only(d: Path, prefix: str = "") -> list[str]:
    """Entries of a plots/ or compare/ directory that are not figures ocp draws there."""
    return [f"{d.name}/{e.name}" for e in os.scandir(d)
            if not (e.is_file(follow_symlinks=False) and e.name.startswith(prefix)
                    and e.name.endswith(FIGURE_SUFFIXES))]


def _foreign_entries(d: Path) -> list[str]:
    """Why directory ``d`` may not be replaced: entries ocp does not write there (looked for
    inside plots/, compare/ and refined/ too), or a summary.json that is not an ocp summary
    (empty list: an empty or ocp results directory). A killed drawing's staging directory
    (.plots.tmp-*) is ocp's."""
    names = sorted(e.name for e in os.scandir(d))
    if not names:
        return []
    foreign = [n for n in names if n not in OURS and not n.startswith(".plots.tmp-")]
    for sub_dir, check in (("plots", lambda x: _figures_only(x)),
                           ("compare", lambda x: _figures_only(x, "compare_")),
                           ("refined", lambda x: [f"refined/{n}" for n in _foreign_entries(x)])):
        x = d / sub_dir
        if sub_dir in names:
            foreign += check(x) if x.is_dir() and not x.is_symlink() else [sub_dir]
    if not foreign:
        try:
            summary = read_summary(d)
        except OcpError:
            return ["summary.json (not an ocp summary)"]
        if not isinstance(summary.get("run_id"), str):
            return ["summary.json (not written by this version of ocp: no run_id)"]
    return foreign


def check_output(out: str | Path) -> Path:
    """``out`` as an absolute path where a results directory can be committed, or an
    OcpError: a file there, a directory holding anything ocp does not write there (it would
    be replaced), or a parent that cannot be created or written. Called before anything is
    built or solved, and again just before the commit."""
    out = Path(os.path.abspath(out))
    if out.is_symlink() and out.resolve().is_dir():   # a link the user made: follow it once
        out = out.resolve()
    if out.exists() or out.is_symlink():
        if not out.is_dir() or out.is_symlink():
            raise OcpError("--out names something that is not a directory", file=str(out))
        foreign = _foreign_entries(out)
        if foreign:
            shown = ", ".join(foreign[:4]) + (", ..." if len(foreign) > 4 else "")
            raise OcpError(f"--out is not an ocp results directory (it holds {shown}); "
                           "refusing to replace it", file=str(out),
                           hint="choose a new or empty directory, or remove those files")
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
        """Give the staged files the umask's permissions and swap them into place (the
        target is checked again first: a file the user put there during the solve stops the
        commit, and the run is rescued elsewhere)."""
        check_output(self.target)
        chmod_umask(self.path)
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


def chmod_umask(top: Path) -> None:
    """Directories 0777 and files 0666 less the umask, under and including ``top`` (staged
    files are created private; symlinks are left alone)."""
    mask = _umask()
    for d, _, files in os.walk(top):
        os.chmod(d, 0o777 & ~mask)
        for f in files:
            p = os.path.join(d, f)
            if not os.path.islink(p):
                os.chmod(p, 0o666 & ~mask)


def _remove(path: Path) -> None:
    """Remove what is at ``path``: a symlink itself (never its target), else the tree."""
    if os.path.islink(path) or not os.path.isdir(path):
        os.unlink(path)
    else:
        shutil.rmtree(path, ignore_errors=True)


def replace_dir(src: Path, dst: Path) -> None:
    """Put directory ``src`` at ``dst``: an existing entry there is swapped out in one step
    where the system can (renameat2 RENAME_EXCHANGE), then removed (a symlink by unlinking
    it, never through it)."""
    if os.path.lexists(dst):
        if _exchange(src, dst):
            _remove(src)      # src now names what was at dst
            return
        old = Path(tempfile.mkdtemp(dir=dst.parent, prefix=f".{dst.name}.old-"))
        os.rename(dst, old / "d")
        os.rename(src, dst)
        _remove(old / "d")
        os.rmdir(old)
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
    except (ValueError, UnicodeDecodeError, RecursionError) as exc:
        raise OcpError(f"corrupt summary.json ({str(exc)[:80]})", file=str(path)) from None
    if not isinstance(summary, dict) or not isinstance(summary.get("problem"), str):
        raise OcpError("not an ocp summary.json (no problem name)", file=str(path))
    return summary


def array_budget() -> int:
    """Bytes of arrays a results file may declare: 4 GB, or a quarter of the memory limit
    (ocp.nlp.limits) on a smaller machine."""
    from ..nlp.limits import memory_limit_bytes
    return int(min(MAX_ARRAY_BYTES, memory_limit_bytes() / 4))


def read_arrays(path: str | Path, max_bytes: int | None = None) -> dict:
    """The arrays of an .npz file: every member's npy header is read first and the declared
    sizes checked (numbers or one string only, no pickled objects, at most ``max_bytes`` in
    all, no member compressed more than MAX_COMPRESSION-fold), then the data."""
    path = Path(path)
    max_bytes = array_budget() if max_bytes is None else max_bytes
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
                    if dtype.kind not in "fiub" and info.filename != RUN_ID + ".npy":
                        raise OcpError(f"array '{info.filename[:-4][:60]}' is not numeric",
                                       file=str(path))
                    if info.compress_type != zipfile.ZIP_STORED and \
                            info.file_size > MAX_COMPRESSION * max(info.compress_size, 1):
                        raise OcpError(f"member '{info.filename[:60]}' is compressed "
                                       f"{info.file_size // max(info.compress_size, 1)}-fold "
                                       "(a zip bomb?)", file=str(path))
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
    npz_id = str(arrays.pop(RUN_ID)) if RUN_ID in arrays else None
    if not isinstance(summary.get("run_id"), str) or npz_id is None:
        raise OcpError("not written by this version of ocp (no run_id): solve again",
                       file=str(results))
    if npz_id != summary["run_id"]:
        raise OcpError("summary.json and solution.npz come from different runs "
                       f"(run ids {summary.get('run_id')} and {npz_id})", file=str(results))
    if "t" not in arrays or arrays["t"].ndim != 1:
        raise OcpError("solution.npz has no valid 't' array", file=str(results))
    _check_summary(summary, arrays, str(results))
    return summary, arrays


def _check_summary(s: dict, arrays: dict, where: str) -> None:
    """The parts of summary.json and solution.npz that readers index, checked for shape and
    type (a hand-edited or foreign file is an input error, not a KeyError in a plot)."""
    def bad(what):
        raise OcpError(f"inconsistent results: {what}", file=where)
    v = s.get("variables")
    if not isinstance(v, dict) or not isinstance(v.get("states"), list) or \
            not isinstance(v.get("controls"), list):
        bad("summary.json has no variables.states / variables.controls lists")
    K = arrays["t"].size
    for item in v["states"] + v["controls"]:
        if not isinstance(item, dict) or not isinstance(item.get("name"), str):
            bad("a variable without a name")
        a = arrays.get(item["name"])
        if a is None or a.shape != (K,):
            bad(f"solution.npz has no array '{item['name'][:40]}' of {K} values")
        bounds = item.get("bounds", [None, None])
        if not isinstance(bounds, list) or len(bounds) != 2 or not all(
                b is None or isinstance(b, (int, float)) for b in bounds):
            bad(f"bounds of '{item['name'][:40]}'")
    if not isinstance(s.get("transcription"), dict) or not isinstance(
            s["transcription"].get("controls"), str):
        bad("summary.json has no transcription record")
    arcs = s.get("arcs", {})
    if not isinstance(arcs, dict) or not all(
            isinstance(a, dict) and isinstance(a.get("arcs"), list)
            and isinstance(a.get("switching_times"), list) for a in arcs.values()):
        bad("summary.json's arcs")


def write_arrays(path: Path, arrays: dict) -> None:
    """An .npz file (np.load reads it) of ``arrays``, members stored uncompressed, written
    member by member (np.savez's keyword arguments would collide with arrays named 'file' or
    'allow_pickle')."""
    with zipfile.ZipFile(path, "x", compression=zipfile.ZIP_STORED, allowZip64=True) as z:
        for name, a in arrays.items():
            with z.open(name + ".npy", "w", force_zip64=True) as fh:
                np.lib.format.write_array(fh, np.asanyarray(a), allow_pickle=False)
