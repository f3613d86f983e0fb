r"""Figures and summary tables of the sweeps (matplotlib, Agg)."""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path

import numpy as np

from studies.io import md_table
from studies.plotting import plt
from studies.plotting import save as _save


def _by_method(rows):
    out = defaultdict(list)
    for r in rows:
        out[r["method"]].append(r)
    return out


def _stats_table(rows) -> str:
    body = []
    for m, rs in _by_method(rows).items():
        ok = [r for r in rs if r["T"] is not None]
        ver = [r for r in rs if r["verified"] is True]
        ratios = [r["ratio"] for r in ok if r.get("ratio") is not None]
        times = [r["solve_time_s"] for r in rs if r.get("solve_time_s") is not None]
        body.append([m, len(rs), len(ok), len(ver) if any(r["verified"] is not None
                                                            for r in rs) else "n/a",
                     f"{np.median(ratios):.5f}" if ratios else "n/a",
                     f"{np.max(ratios):.5f}" if ratios else "n/a",
                     f"{1e3 * np.median(times):.2f}" if times else "n/a"])
    return md_table(["method", "points", "solved", "verified", "median ratio", "max ratio",
                     "median time [ms]"], body)


def velocity_bounds(rows, out: Path):
    figs = []
    methods = [m for m in _by_method(rows) if m != "fixed-path-velocity-closed-form"]
    v1 = sorted({r["V1"] for r in rows})
    v2 = sorted({r["V2"] for r in rows})
    fig, axes = plt.subplots(1, len(methods) + 1, figsize=(4 * (len(methods) + 1), 3.6))
    ref = np.full((len(v2), len(v1)), np.nan)
    for r in rows:
        if r["method"] == "fixed-path-velocity-closed-form" and r["T"] is not None:
            ref[v2.index(r["V2"]), v1.index(r["V1"])] = r["T"]
    im = axes[0].pcolormesh(v1, v2, ref, shading="auto")
    fig.colorbar(im, ax=axes[0])
    axes[0].set(title="exact T (closed form) [s]", xlabel="V1", ylabel="V2")
    for ax, m in zip(axes[1:], methods):
        z = np.full_like(ref, np.nan)
        for r in rows:
            if r["method"] == m and r.get("ratio") is not None:
                z[v2.index(r["V2"]), v1.index(r["V1"])] = r["ratio"]
        im = ax.pcolormesh(v1, v2, z, shading="auto")
        fig.colorbar(im, ax=ax)
        ax.set(title=f"{m}: T / exact", xlabel="V1")
    figs.append(_save(fig, out / "velocity-bounds_heatmaps.png"))
    return figs, _stats_table(rows)


def tangent_magnitudes(rows, out: Path):
    ma = sorted({r["mag_A"] for r in rows})
    mb = sorted({r["mag_B"] for r in rows})
    figs, lines = [], []
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    best = {}
    for ax, m in zip(axes, ("exam-uniform-scaling", "fixed-path-velocity-closed-form",
                            "fixed-path-phase-plane")):
        z = np.full((len(mb), len(ma)), np.nan)
        for r in rows:
            if r["method"] == m and r["T"] is not None:
                z[mb.index(r["mag_B"]), ma.index(r["mag_A"])] = r["T"]
        im = ax.pcolormesh(ma, mb, z, shading="auto")
        ax.set(xscale="log", yscale="log", xlabel="|dp/ds| at A", ylabel="|dp/ds| at B",
               title=f"{m} T [s]")
        ax.plot([5.0], [1.0], "w*", ms=10)
        fig.colorbar(im, ax=ax)
        if np.any(np.isfinite(z)):
            k = np.nanargmin(z)
            best[m] = (ma[k % len(ma)], mb[k // len(ma)], float(np.nanmin(z)))
            ax.plot([best[m][0]], [best[m][1]], "r+", ms=12)
    figs.append(_save(fig, out / "tangent-magnitudes_T.png"))
    from studies.exam.data import EX3
    from studies.sweeps.studies import tangent_magnitudes as fn
    exam_rows = {r["method"]: r["T"] for r in fn({"mag_A": 5.0, "mag_B": 1.0}, {})}
    body = []
    for m, (a, b, T) in best.items():
        e = exam_rows.get(m)
        body.append([m, f"{a:.3g}", f"{b:.3g}", f"{T:.4f}", f"{e:.4f}" if e else "n/a",
                     f"{100 * (1 - T / e):.1f} %" if e else "n/a"])
    lines.append(md_table(["method", "best |dp/ds| at A", "best |dp/ds| at B", "best T [s]",
                           f"T with the exam's (5, 1), V = {EX3['V']}", "faster by"], body))
    lines.append("")
    lines.append(_stats_table(rows))
    return figs, "\n".join(lines)


def accel_bounds(rows, out: Path):
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for m, rs in _by_method(rows).items():
        rs = sorted((r for r in rs if r["T"] is not None), key=lambda r: r["A"])
        ax.plot([r["A"] for r in rs], [r["T"] for r in rs], marker=".", label=m)
    inf = sorted({(r["A"], r["velocity_infimum"]) for r in rows
                  if r.get("velocity_infimum") is not None})
    if inf:
        ax.axhline(inf[0][1], color="k", ls="--", label="velocity-only infimum")
    ax.set(xscale="log", xlabel="A [rad/s^2]", ylabel="T [s]",
           title="Minimum time against the acceleration bound")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    return [_save(fig, out / "accel-bounds_T.png")], _stats_table(rows)


def grid_resolution(rows, out: Path):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    body = []
    for (acc, ax) in zip((0.0, 10.0), axes):
        for m, rs in _by_method([r for r in rows if r["A"] == acc]).items():
            rs = sorted((r for r in rs if r.get("rel_error")), key=lambda r: r["N"])
            if len(rs) < 2:
                continue
            N = np.array([r["N"] for r in rs])
            e = np.array([r["rel_error"] for r in rs])
            slope = np.polyfit(np.log(N), np.log(e), 1)[0]
            ax.loglog(N, e, marker="o", label=f"{m} (slope {slope:.2f})")
            body.append([m, "velocity only" if acc == 0 else f"A = {acc:g}", f"{slope:.2f}",
                         f"{e[-1]:.2e} at N = {int(N[-1])}",
                         f"{1e3 * rs[-1]['solve_time_s']:.1f}"])
        ax.set(xlabel="N", ylabel="|T - T_ref| / T_ref",
               title="velocity only" if acc == 0 else f"A = {acc:g} rad/s^2")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    figs = [_save(fig, out / "grid-resolution_convergence.png")]
    fig, ax = plt.subplots(figsize=(6, 4))
    for m, rs in _by_method(rows).items():
        rs = sorted((r for r in rs if r.get("solve_time_s") and r["A"] == 10.0),
                    key=lambda r: r["N"])
        ax.loglog([r["N"] for r in rs], [r["solve_time_s"] for r in rs], marker="o", label=m)
    ax.set(xlabel="N", ylabel="solve time [s]", title="Solve time, A = 10")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    figs.append(_save(fig, out / "grid-resolution_time.png"))
    return figs, md_table(["method", "problem", "fitted slope", "finest error",
                           "time at finest [ms]"], body)


def random_tasks(rows, out: Path):
    by = _by_method(rows)
    names = list(by)
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    data = [[r["ratio"] for r in by[m] if r.get("ratio") is not None] for m in names]
    axes[0].boxplot([d if d else [np.nan] for d in data])
    axes[0].set_xticks(range(1, len(names) + 1), names, rotation=60, ha="right", fontsize=7)
    axes[0].set(ylabel="T / reference", title="Time ratio to the reference")
    succ = [np.mean([r["T"] is not None for r in by[m]]) for m in names]
    ver = [np.mean([r["verified"] is True for r in by[m]]) for m in names]
    x = np.arange(len(names))
    axes[1].bar(x - 0.2, succ, 0.4, label="solved")
    axes[1].bar(x + 0.2, ver, 0.4, label="verified")
    axes[1].set_xticks(x, names, rotation=60, ha="right", fontsize=7)
    axes[1].set(ylim=(0, 1.05), title="Success and verification rates")
    axes[1].legend(fontsize=7)
    return [_save(fig, out / "random-tasks_distributions.png")], _stats_table(rows)


FIGURES = {"velocity-bounds": velocity_bounds, "tangent-magnitudes": tangent_magnitudes,
           "accel-bounds": accel_bounds, "grid-resolution": grid_resolution,
           "random-tasks": random_tasks}
