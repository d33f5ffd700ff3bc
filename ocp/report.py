"""Result -> files and text: summary.json, solution.npz (written atomically), a summary table."""
from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path

import numpy as np

from .solve import Result


def _atomic_write(path: Path, write) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _jsonable(v):
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: _jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_jsonable(x) for x in v]
    if isinstance(v, np.generic):
        return _jsonable(v.item())
    return v


def save(result: Result, out_dir: str | Path, extra: dict | None = None) -> Path:
    """Write ``summary.json`` (plus ``extra`` keys) and ``solution.npz`` into ``out_dir``,
    each atomically."""
    out = Path(out_dir)
    text = json.dumps(_jsonable({**result.summary(), **(extra or {})}), indent=2).encode()
    _atomic_write(out / "summary.json", lambda fh: fh.write(text))
    arrays = result.solution_arrays()
    _atomic_write(out / "solution.npz", lambda fh: np.savez(fh, **arrays))
    return out


def _derivatives_line(t: dict) -> str:
    if not t:
        return "-"
    where = {"compiled": "compiled C (now)", "cached": "compiled C (cache)",
             "off": "SX"}.get(t.get("codegen"), t.get("codegen", "?"))
    scaled = {"bounds": "; scaled from the bounds", "none": "; unscaled"}.get(
        t.get("scaling"), "")
    return (f"{t.get('derivatives')} ({where}){scaled}; evaluations "
            f"{100 * t.get('evaluation_fraction', 0):.0f}% of the solve")


def _mesh_line(mr: dict) -> str:
    path = " -> ".join(f"{h['intervals']} ({h['max_error']:.1e})" for h in mr["history"])
    return f"{'converged' if mr['converged'] else 'NOT converged'}: intervals (max error) {path}"


def summary_table(result: Result) -> str:
    """A short plain-text table of the solve."""
    s = result.summary()
    rows = [("problem", s["problem"]), ("status", s["status"]),
            ("cost", f"{s['cost']:.10g}"), ("final time", f"{s['tf']:.6g}"),
            ("iterations", str(s["iterations"])),
            ("build / solve time", f"{s['build_time_s']:.2f} s / {s['solve_time_s']:.2f} s"),
            ("derivatives", _derivatives_line(s.get("timing", {}))),
            *([("mesh refinement", _mesh_line(s["mesh_refinement"]))]
              if s.get("mesh_refinement") else []),
            ("max defect", f"{s['max_defect']:.2e}"),
            ("max constraint violation", f"{s['max_constraint_violation']:.2e}"),
            ("max re-integration error", "failed" if s["max_reintegration_error"] is None
             else f"{s['max_reintegration_error']:.2e}")]
    if "holonomic" in s:
        h = s["holonomic"]
        rows.append(("max |Phi| nodes / resampled",
                     f"{h['max_phi_nodes']:.2e} / {h['max_phi_resampled']:.2e}"))
        rows.append(("max |Jc qd| nodes / resampled",
                     f"{h['max_jc_qd_nodes']:.2e} / {h['max_jc_qd_resampled']:.2e}"))
    if "expect" in s:
        e = s["expect"]
        ok = abs(s["cost"] - e["cost"]) <= e["atol"] + e["rtol"] * abs(e["cost"])
        rows.append(("expected cost", f"{e['cost']:.10g} (rel. error {e['relative_error']:.1e}, "
                     f"{'within' if ok else 'OUTSIDE'} tolerance)"))
    width = max(len(k) for k, _ in rows)
    text = "\n".join(f"  {k:<{width}}  {v}" for k, v in rows)
    return text + pmp_table(s)


def refinement_table(r: dict) -> str:
    """The structure refinement's outcome, as text."""
    if r.get("status") == "not applicable":
        return f"\n  structure refinement: not applicable ({r['reason']})"
    sw = ", ".join(f"{t:.8g}" for t in r["switching_times"])
    return (f"\n  structure refinement ({len(r['phases'])} phases, {r['intervals']} intervals): "
            f"{r['status']}, cost {r['cost']:.10g}\n    switching times: {sw}")


def pmp_table(s: dict) -> str:
    """The Pontryagin checks and the arcs of every bounded control, as text."""
    if "pmp" not in s:
        return ""
    lines = ["", "  Pontryagin checks (value / tolerance):"]
    for name, c in s["pmp"].items():
        lines.append(f"    {name:<28} {c['value']:.2e} / {c['tol']:.0e}  "
                     f"{'pass' if c['pass'] else 'FAIL'}")
    for w in s.get("pmp_warnings", []):
        lines.append(f"    warning: {w}")
    for u, a in s.get("arcs", {}).items():
        arcs = ", ".join(f"{x['kind']} [{x['start']:.5g}, {x['end']:.5g}]" for x in a["arcs"])
        lines.append(f"  arcs of {u}{' (CHATTERING)' if a['chattering'] else ''}: {arcs}")
        if a["switching_times"]:
            sw = ", ".join(f"{x['t']:.5g} +- {x['uncertainty']:.1g}" for x in a["switching_times"])
            lines.append(f"    switching times: {sw}")
        for sa in a.get("singular_arcs", []):
            if sa["max_law_error"] is not None:
                lines.append(f"    singular [{sa['start']:.4g}, {sa['end']:.4g}]: |u - u_s| <= "
                             f"{sa['max_law_error']:.1e} of the range, Legendre-Clebsch "
                             f"{sa['glc_min']:.3g} ({'ok' if sa['glc_ok'] else 'VIOLATED'})")
    return "\n".join(lines)
