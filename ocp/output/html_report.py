"""Results directory -> report.html: one self-contained page (figures embedded as base64)
with the problem summary, the summary table, the Pontryagin checks and arcs, every figure."""
from __future__ import annotations

import base64
import html
import json
from pathlib import Path

from .report import pmp_table


def write_report(results: str | Path, figure_paths) -> Path:
    """Write RESULTS/report.html (atomically) from summary.json and the given figure files
    (this drawing's, never whatever else lies in RESULTS/plots/)."""
    from .bundle import atomic_write, read_summary
    results = Path(results)
    s = read_summary(results)
    rows = "".join(f"<tr><th>{html.escape(k)}</th><td>{html.escape(_fmt(s[k]))}</td></tr>"
                   for k in ("problem", "status", "cost", "tf", "iterations", "build_time_s",
                             "solve_time_s", "max_defect", "max_constraint_violation",
                             "max_reintegration_error") if k in s)
    checks = "".join(
        f"<tr><th>{html.escape(k)}</th><td>{_num(v['value'], '.3e')}</td>"
        f"<td>{_num(v['tol'], '.0e')}</td>"
        f"<td class='{'ok' if v['pass'] else 'bad'}'>{'pass' if v['pass'] else 'FAIL'}</td></tr>"
        for k, v in s.get("pmp", {}).items())
    figures = []
    for p in figure_paths:
        mime = {".png": "image/png", ".gif": "image/gif", ".svg": "image/svg+xml"}.get(p.suffix)
        if mime:
            data = base64.b64encode(p.read_bytes()).decode()
            figures.append(f"<figure><img alt='{p.stem}' src='data:{mime};base64,{data}'>"
                           f"<figcaption>{html.escape(p.name)}</figcaption></figure>")
    page = f"""<!doctype html><html><head><meta charset="utf-8">
<title>{html.escape(s['problem'])}: ocp report</title>
<style>body{{font-family:sans-serif;max-width:1100px;margin:2em auto}}
table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:3px 8px;text-align:left}}
.ok{{color:#060}}.bad{{color:#b00;font-weight:bold}}img{{max-width:100%}}
pre{{background:#f6f6f6;padding:8px}}</style></head><body>
<h1>{html.escape(s['problem'])}</h1>
<p>config {html.escape(str(s.get('config')))}, problem {html.escape(str(s.get('problem_file')))},
transcription {html.escape(json.dumps(s.get('transcription')))}</p>
<h2>Summary</h2><table>{rows}</table>
<h2>Pontryagin checks</h2><table><tr><th>check</th><th>value</th><th>tolerance</th>
<th></th></tr>{checks}</table>
<h2>Arcs</h2><pre>{html.escape(pmp_table(s))}</pre>
<h2>Figures</h2>{''.join(figures)}
</body></html>"""
    out = results / "report.html"
    atomic_write(out, lambda fh: fh.write(page.encode("utf-8")))
    return out


def _num(v, spec: str) -> str:
    """A number as ``spec`` formats it; null (a non-finite value in summary.json) as such."""
    return format(v, spec) if isinstance(v, (int, float)) else html.escape(str(v))


def _fmt(v) -> str:
    return f"{v:.10g}" if isinstance(v, float) else str(v)
