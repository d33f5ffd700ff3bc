"""Time our pipeline against hand-written CasADi formulations of the same math, in one run.

    python benchmarks/run.py [--problems cart_pole goddard four_bar golf_swing]
                             [--sizes 25 50 100 200 400 800 1600 3200] [--repeats 5]
                             [--variants ours ours_sx ours_graph hand_sx hand_mx]
                             [--out benchmarks/results]

Every measurement is a whole fresh process (import, build, solve; one thread), and the
variants are interleaved within each repeat. Modules load from bytecode, as an installed
package does (the sources are byte-compiled first; PYTHONDONTWRITEBYTECODE is dropped for
the children: compiling our modules from source would add about 30 ms to every process).
Per run: build time (YAML -> NLP and solver, or the hand building), solve time, iterations,
cost, peak memory (the child's max RSS), and the split of the solve between CasADi function
evaluations and Ipopt itself (solver.stats()).
Variants:
  ours        `ocp` as shipped, with the config's own options: derivatives assembled per
              interval, compiled C (warm cache)
  ours_cold   the same with an empty cache (the compilation paid once per model), 1 repeat
  ours_sx     derivatives assembled per interval, evaluated as SX (solver.codegen: off)
  ours_graph  CasADi's AD of the whole MX graph (solver.derivatives: graph)
  ours_scaled    as ours, with solver.scaling: bounds (variables and defects scaled)
  ours_unscaled  as ours, with solver.scaling: none (the golf_swing config scales)
  hand_sx     hand-written, everything inlined in SX (benchmarks/handwritten.py)
  hand_mx     hand-written, an SX interval Function mapped in an MX graph
  hand_mx_pivtol  hand_mx with our default mumps_pivtol 1e-4 (the hand forms use Ipopt's
              defaults otherwise)
All use Hermite-Simpson with node and midpoint controls (our configs are forced to
transcription.controls=node to match), exact Hessian, Ipopt tol 1e-8. Writes results.md
(medians, ratio of our total to the best hand-written variant per size, log-log scaling
exponents of build and solve time against N) and results.png. Never a timed unit test.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS = ["cart_pole", "goddard", "four_bar", "golf_swing"]
VARIANTS = ["ours", "ours_cold", "ours_sx", "ours_graph", "ours_scaled", "ours_unscaled",
            "hand_sx", "hand_mx", "hand_mx_pivtol"]
HAND = {"hand_sx": "sx", "hand_mx": "mx", "hand_mx_pivtol": "mx"}


def _stats_split(stats: dict, solve: float) -> dict:
    ev = sum(v for k, v in stats.items() if k.startswith("t_wall_nlp_"))
    return {"eval_s": ev, "ipopt_s": max(0.0, solve - ev)}


def child(variant: str, name: str, N: int) -> dict:
    """One measurement, inside the child process."""
    import casadi as ca
    if variant in HAND:
        sys.path.insert(0, str(ROOT / "benchmarks"))
        import handwritten
        p = handwritten.PROBLEMS[name]()
        t0 = time.perf_counter()
        prob, lbx, ubx, lbg, ubg, x0 = handwritten.build(p, N, HAND[variant])
        ipopt = {"tol": 1e-8, "print_level": 0, "sb": "yes", "max_iter": 3000}
        if variant == "hand_mx_pivtol":   # our MUMPS pivot threshold, for comparison
            ipopt["mumps_pivtol"] = 1e-4
        solver = ca.nlpsol("s", "ipopt", prob, {"ipopt": ipopt, "print_time": False})
        sense = p["sense"]
    else:
        sys.path.insert(0, str(ROOT))
        import ocp
        from ocp.nlp.scaling import make_scaling
        from ocp.nlp.build import compile_config
        from ocp.solver.ipopt import ipopt_options, make_solver
        t0 = time.perf_counter()
        sets = [f"transcription.intervals={N}", "transcription.method=hermite-simpson",
                "transcription.controls=node"]
        sets += {"ours_sx": ["solver.codegen=off"],
                 "ours_graph": ["solver.derivatives=graph"],
                 "ours_scaled": ["solver.scaling=bounds"],
                 "ours_unscaled": ["solver.scaling=none"]}.get(variant, [])
        cfg = ocp.load_config(ROOT / "configs" / f"{name}.yaml", sets)
        nlp = compile_config(cfg).nlp
        scaling = make_scaling(nlp, cfg.scaling)
        solver, _ = make_solver(nlp, cfg, ipopt_options(cfg, True), scaling)
        lbx, ubx, lbg, ubg, x0 = nlp.lbx, nlp.ubx, nlp.lbg, nlp.ubg, nlp.w0
        sense = nlp.dae.model.sense
    build = time.perf_counter() - t0
    t0 = time.perf_counter()
    if variant in HAND:
        sol = solver(x0=x0, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
    else:
        sol = scaling.solution(solver(**scaling.solver_inputs(x0, lbx, ubx, lbg, ubg)))
    solve = time.perf_counter() - t0
    st = solver.stats()
    return {"build_s": build, "solve_s": solve, "iterations": int(st["iter_count"]),
            "status": st["return_status"], "cost": float(sol["f"]) * sense,
            "peak_mb": _peak_rss_mb(), **_stats_split(st, solve)}


def measure(variant: str, name: str, N: int, cache: str, timeout: float) -> dict | None:
    """Run one child process; its whole wall time and peak memory, with its own record."""
    env = {**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
           "OCP_CACHE_DIR": cache}
    env.pop("PYTHONDONTWRITEBYTECODE", None)   # as installed: modules load from bytecode
    if variant == "ours_cold":
        env["OCP_CACHE_DIR"] = tempfile.mkdtemp(prefix="ocp-cold-")
    t0 = time.perf_counter()
    p = subprocess.Popen([sys.executable, __file__, "--child", variant, name, str(N)],
                         stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, env=env)
    try:
        out, _ = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        p.kill()
        p.communicate()
        return None
    finally:
        if variant == "ours_cold":
            shutil.rmtree(env["OCP_CACHE_DIR"], ignore_errors=True)
    wall = time.perf_counter() - t0
    try:
        rec = json.loads(out.strip().splitlines()[-1])
    except (ValueError, IndexError):
        return None
    return {**rec, "wall_s": wall}


def _peak_rss_mb() -> float:
    """This process's peak resident memory: VmHWM (reset at exec, unlike ru_maxrss, which
    keeps the forking parent's high-water mark)."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return float(line.split()[1]) / 1024.0
    except OSError:
        pass
    import resource
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def _median(runs: list, key: str) -> float:
    return statistics.median(r[key] for r in runs)


def _exponent(Ns, ts) -> float:
    import numpy as np
    pts = [(n, t) for n, t in zip(Ns, ts) if n >= 100 and t and t > 0]
    if len(pts) < 2:
        return float("nan")
    x, y = np.log([p[0] for p in pts]), np.log([p[1] for p in pts])
    return float(np.polyfit(x, y, 1)[0])


def report(results: dict, out: Path, variants: list) -> str:
    """Markdown tables and the plot from results[name][N][variant] = [runs]."""
    lines = ["Medians over the repeats; times in s; wall = the whole process (import, build, "
             "solve); eval = share of the solve spent in CasADi function evaluations.", ""]
    for name, by_n in results.items():
        lines += [f"### {name}", "", "| N | variant | wall | build | solve | eval % | iters | "
                  "cost | peak MB |", "|---|---|---|---|---|---|---|---|---|"]
        for N, by_v in sorted(by_n.items()):
            for v in variants:
                runs = [r for r in by_v.get(v, []) if r]
                if not runs:
                    lines.append(f"| {N} | {v} | (timeout/failed) | | | | | | |")
                    continue
                s = _median(runs, "solve_s")
                lines.append(f"| {N} | {v} | {_median(runs, 'wall_s'):.2f} | "
                             f"{_median(runs, 'build_s'):.2f} | {s:.2f} | "
                             f"{100 * _median(runs, 'eval_s') / max(s, 1e-12):.0f} | "
                             f"{runs[0]['iterations']} | {runs[0]['cost']:.8g} | "
                             f"{max(r['peak_mb'] for r in runs):.0f} |")
        lines += ["", "| N | ours wall / best hand wall | ours build+solve / best hand |",
                  "|---|---|---|"]
        for N, by_v in sorted(by_n.items()):
            hands = [by_v[h] for h in HAND if by_v.get(h) and all(by_v[h])]
            if not by_v.get("ours") or not hands:
                continue
            ours = by_v["ours"]
            bw = min(_median(h, "wall_s") for h in hands)
            bt = min(_median(h, "build_s") + _median(h, "solve_s") for h in hands)
            lines.append(f"| {N} | {_median(ours, 'wall_s') / bw:.2f} | "
                         f"{(_median(ours, 'build_s') + _median(ours, 'solve_s')) / bt:.2f} |")
        lines += ["", "| variant | build exponent | solve exponent (N >= 100) |", "|---|---|---|"]
        for v in variants:
            Ns = [N for N in sorted(by_n) if by_n[N].get(v) and all(by_n[N][v])]
            if len(Ns) >= 2:
                lines.append(f"| {v} | {_exponent(Ns, [_median(by_n[N][v], 'build_s') for N in Ns]):.2f}"
                             f" | {_exponent(Ns, [_median(by_n[N][v], 'solve_s') for N in Ns]):.2f} |")
        lines.append("")
    text = "\n".join(lines)
    out.mkdir(parents=True, exist_ok=True)
    (out / "results.md").write_text(text)
    (out / "results.json").write_text(json.dumps(results, indent=1))
    _plot(results, out / "results.png", variants)
    return text


def _plot(results: dict, path: Path, variants: list) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker
    fig, axes = plt.subplots(1, len(results), figsize=(4.2 * len(results), 3.8), squeeze=False)
    for ax, (name, by_n) in zip(axes[0], results.items()):
        for v in variants:
            Ns = [N for N in sorted(by_n) if by_n[N].get(v) and all(by_n[N][v])]
            if Ns:
                ax.loglog(Ns, [_median(by_n[N][v], "build_s") + _median(by_n[N][v], "solve_s")
                               for N in Ns], "o-", label=v)
        ax.set_title(name)
        Ns_all = sorted(by_n)
        ax.set_xticks(Ns_all, [str(N) for N in Ns_all])
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_xlabel("mesh intervals N")
        ax.set_ylabel("build + solve time (s)")
        ax.grid(True, which="both", alpha=0.3)
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--child", nargs=3, help=argparse.SUPPRESS)
    ap.add_argument("--problems", nargs="+", default=PROBLEMS)
    ap.add_argument("--sizes", nargs="+", type=int,
                    default=[25, 50, 100, 200, 400, 800, 1600, 3200])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--variants", nargs="+", default=VARIANTS, choices=VARIANTS)
    ap.add_argument("--timeout", type=float, default=600.0, help="seconds per process")
    ap.add_argument("--out", default=str(ROOT / "benchmarks" / "results"))
    args = ap.parse_args(argv)
    if args.child:
        print(json.dumps(child(args.child[0], args.child[1], int(args.child[2]))))
        return 0
    cache = tempfile.mkdtemp(prefix="ocp-bench-cache-")
    import compileall   # an installed package has its bytecode; so does the checkout here
    for d in ("ocp", "benchmarks"):
        compileall.compile_dir(ROOT / d, quiet=1)
    results: dict = {}
    for name in args.problems:
        results[name] = {}
        if "ours" in args.variants:   # fill the cache (not timed)
            measure("ours", name, args.sizes[0], cache, args.timeout)
        for N in args.sizes:
            by_v = results[name].setdefault(N, {})
            for rep in range(args.repeats):   # interleaved
                for v in args.variants:
                    if v == "ours_cold" and rep:
                        continue
                    if by_v.get(v) and by_v[v][-1] is None:
                        continue              # timed out once: do not retry
                    by_v.setdefault(v, []).append(measure(v, name, N, cache, args.timeout))
            for v in args.variants:
                runs = [r for r in by_v.get(v, []) if r]
                if runs:
                    print(f"{name} N={N} {v}: wall {_median(runs, 'wall_s'):.2f} s, build "
                          f"{_median(runs, 'build_s'):.2f} s, solve {_median(runs, 'solve_s'):.2f}"
                          f" s, {runs[0]['iterations']} it, cost {runs[0]['cost']:.8g}",
                          flush=True)
            report(results, Path(args.out), args.variants)
    shutil.rmtree(cache, ignore_errors=True)
    print(report(results, Path(args.out), args.variants))
    return 0


if __name__ == "__main__":
    sys.exit(main())
