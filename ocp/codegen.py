"""Compile small SX Functions to C shared libraries, cached on disk by a hash of the model.

The per-interval Functions of a transcription (values, Jacobian, Lagrangian Hessian) do not
depend on the number of intervals, so one compilation serves every mesh of a model: the cache
key is a SHA-256 of the Functions' serialisation, the CasADi version and the compiler flags.
The library is written to a temporary name and renamed into place (atomic), so parallel
solves never load a half-written file. Cache directory: $OCP_CACHE_DIR, else
$XDG_CACHE_HOME/ocp, else ~/.cache/ocp.
"""
from __future__ import annotations

import hashlib
import os
from pathlib import Path

import casadi as ca

FLAGS = ("-O1", "-fPIC", "-shared")
"""Compiler flags: -O1 compiles the large generated expressions several times faster than
-O2/-O3 for the same evaluation speed on these straight-line codes."""


class CodegenUnavailable(RuntimeError):
    """No working C compiler, or the compilation failed."""


def cache_dir() -> Path:
    """Where compiled libraries are kept."""
    if os.environ.get("OCP_CACHE_DIR"):
        return Path(os.environ["OCP_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "ocp"


def compiler() -> str | None:
    """The C compiler to use: $CC, else cc, gcc or clang on the PATH."""
    import shutil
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


def _load(names, so: Path) -> list[ca.Function]:
    # finite differences only so that CasADi can build (never evaluate, see ocp.assembly) the
    # derivative Functions nlpsol creates by default
    return [ca.external(n, str(so), {"enable_fd": True}) for n in names]


def compile_functions(make, names: list[str], key: str,
                      on_compile=None) -> tuple[list[ca.Function], bool]:
    """The Functions ``make()`` returns (named ``names``) as compiled externals, and whether
    the library came from the cache under ``key``; on a hit ``make`` is never called (the
    derivative Functions cost more to build and hash than to load). Raises
    CodegenUnavailable without a working compiler. ``on_compile(path)`` is called before a
    compilation (it can take tens of seconds for a large mechanism). A cached library is
    used even when no compiler is installed any more."""
    so = cache_dir() / f"ocp_{key[:24]}.so"
    if so.exists():
        return _load(names, so), True
    cc = compiler()
    if cc is None:
        raise CodegenUnavailable("no C compiler found (set CC, or install cc/gcc/clang)")
    if on_compile is not None:
        on_compile(so)
    functions = make()
    try:
        _build(functions, cc, so, key)
    except OSError as exc:   # an unwritable cache directory, a vanished compiler
        raise CodegenUnavailable(f"cannot build in {so.parent}: {exc}") from None
    return _load(names, so), False


def _build(functions: list, cc: str, so: Path, key: str) -> None:
    """Generate, compile and atomically place the library ``so``."""
    import subprocess
    import tempfile
    so.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=so.parent) as tmp:
        cg = ca.CodeGenerator(f"ocp_{key[:24]}.c", {"with_header": False})
        for f in functions:
            cg.add(f)
        src = cg.generate(tmp + os.sep)
        tmp_so = Path(tmp) / so.name
        run = subprocess.run([cc, *FLAGS, src, "-o", str(tmp_so), "-lm"],
                             capture_output=True, text=True)
        if run.returncode != 0:
            raise CodegenUnavailable(f"{cc} failed: {run.stderr.strip()[:500]}")
        os.replace(tmp_so, so)
