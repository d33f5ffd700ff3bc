"""Mechanism drawings from a results directory: a strip of stick-figure snapshots and an
animated GIF (matplotlib animation, Pillow writer) with the fastest marker's path traced."""
from __future__ import annotations

from pathlib import Path

import numpy as np


def _bodies(sol: dict) -> dict:
    return {k[5:]: sol[k] for k in sol if k.startswith("body/")}


def _traced(bodies: dict):
    """The body point that travels farthest (the clubhead on the golf swing)."""
    best, length = None, -1.0
    for name, P in bodies.items():
        for j in range(P.shape[1]):
            L = np.sum(np.hypot(*np.diff(P[:, j, :], axis=1)))
            if L > length:
                best, length = (name, j), L
    return best


def _limits(bodies: dict, ground: np.ndarray):
    pts = np.concatenate([P.reshape(2, -1) for P in bodies.values()] + [ground], axis=1)
    lo, hi = pts.min(axis=1), pts.max(axis=1)
    pad = 0.08 * max(hi - lo) + 1e-9
    return lo - pad, hi + pad


def _draw(ax, bodies, ground, k, lo, hi):
    for name, P in bodies.items():
        ax.plot(P[0, :, k], P[1, :, k], "-o", ms=2.5, lw=2)
    if ground.size:
        ax.plot(ground[0], ground[1], "k^", ms=6)
    ax.plot([0], [0], "k^", ms=6)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")


def strip_figure(summary: dict, sol: dict, snapshots: int = 6):
    """A row of snapshots of the mechanism at evenly spaced nodes."""
    import matplotlib.pyplot as plt
    bodies = _bodies(sol)
    if not bodies:
        return None
    ground = sol.get("ground/markers", np.zeros((2, 0)))
    lo, hi = _limits(bodies, ground)
    K = sol["t"].size
    ks = np.linspace(0, K - 1, snapshots).round().astype(int)
    fig, axes = plt.subplots(1, snapshots, figsize=(2.4 * snapshots, 2.8), squeeze=False)
    tu = summary["variables"]["time_unit"]
    for ax, k in zip(axes[0], ks):
        _draw(ax, bodies, ground, k, lo, hi)
        ax.set_title(f"t = {sol['t'][k]:.3g} {tu}", fontsize=9)
        ax.set_xlabel("x [m]")
    axes[0][0].set_ylabel("y [m]")
    fig.suptitle(f"{summary['problem']}: snapshots")
    fig.tight_layout()
    return fig


def write_gif(summary: dict, sol: dict, path: Path, frames: int = 40, fps: int = 20) -> int:
    """Animated GIF of the motion with the traced point's path; returns the frame count."""
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation, PillowWriter
    bodies = _bodies(sol)
    ground = sol.get("ground/markers", np.zeros((2, 0)))
    lo, hi = _limits(bodies, ground)
    K = sol["t"].size
    ks = np.linspace(0, K - 1, min(frames, K)).round().astype(int)
    name, j = _traced(bodies)
    trace = bodies[name][:, j, :]
    fig, ax = plt.subplots(figsize=(4.5, 4.5))

    def frame(i):
        ax.clear()
        k = ks[i]
        ax.plot(trace[0, :k + 1], trace[1, :k + 1], "r-", lw=1, alpha=0.7)
        _draw(ax, bodies, ground, k, lo, hi)
        ax.set_title(f"{summary['problem']}  t = {sol['t'][k]:.3f} "
                     f"{summary['variables']['time_unit']}", fontsize=9)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")

    anim = FuncAnimation(fig, frame, frames=len(ks))
    anim.save(path, writer=PillowWriter(fps=fps))
    plt.close(fig)
    return len(ks)
