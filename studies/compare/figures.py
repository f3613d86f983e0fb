r"""Figures of the method comparison (matplotlib, Agg)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from studies.plotting import plt
from studies.plotting import save as _save


def compare_figures(comparison, out: Path) -> list[Path]:
    r"""Joint velocities of every method, the phase plane, the time bars."""
    data, trajs = comparison.json, comparison.trajectories
    V = np.array(data["velocity"])
    figs = []
    names = list(trajs)
    cols = 3
    rows = int(np.ceil(len(names) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(12, 2.6 * rows), squeeze=False)
    for ax, name in zip(axes.ravel(), names):
        tr, _ = trajs[name]
        t = np.linspace(0, tr.duration, 600)
        qd = tr(t, 1)
        for i, c in enumerate(("tab:blue", "tab:red")):
            ax.plot(t, qd[:, i], color=c, lw=1)
            ax.axhline(V[i], color=c, ls="--", lw=0.7)
            ax.axhline(-V[i], color=c, ls="--", lw=0.7)
        ax.set_title(f"{name} (T = {tr.duration:.4f} s)", fontsize=8)
        ax.tick_params(labelsize=7)
    for ax in axes.ravel()[len(names):]:
        ax.axis("off")
    figs.append(_save(fig, out / "compare_joint_velocities.png"))
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for name, (_, prof) in trajs.items():
        if prof is not None:
            ax.plot(prof[0], prof[1], lw=1, label=name)
    ax.set(xlabel="s", ylabel="ds/dt [1/s]", title="Phase plane: each fixed-path method",
           ylim=(0, 3))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6)
    figs.append(_save(fig, out / "compare_phase_plane.png"))
    fig, ax = plt.subplots(figsize=(9, 5))
    rows = [r for r in data["rows"] if r["T"] is not None]
    ax.barh([r["method"] for r in rows], [r["T"] for r in rows],
            color=["tab:green" if r.get("verified") else "tab:gray" for r in rows])
    for (k, v), c in zip(data["references"].items(), ("k", "tab:red", "tab:blue", "tab:orange")):
        ax.axvline(v, color=c, ls="--", lw=1, label=f"{k}: {v:.4f} s")
    ax.set(xlabel="T [s]", title="Motion time per method (green: verified)")
    ax.tick_params(labelsize=7)
    ax.legend(fontsize=7)
    figs.append(_save(fig, out / "compare_T_bars.png"))
    return figs
