r"""Figures of the method comparison (matplotlib, Agg), drawn from what
:func:`studies.compare.run.run_comparison` returned (nothing is solved here).

Colours come from :mod:`studies.palette` (one colour per family, a shade per method),
so a method has the same colour in every figure and in the animation.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from studies.palette import BOUND, FAMILIES, JOINT_STYLES, REFERENCE_STYLES, family, method_color
from studies.plotting import plt
from studies.plotting import save as _save


def _max_ratio(v) -> float:
    return float(np.max(v)) if v is not None else float("nan")


def key_methods(data: dict, trajectories: dict) -> list[str]:
    r"""One method per family (analytic, phase plane, toppra, casadi, ruckig): the first
    row of the family that has a trajectory, preferring, in this order, rows that pass the
    verifier, honour the tangents and keep every bound of the comparison (acceleration
    included, so a velocity-only row with 1e4 x A does not stand for its family)."""
    out = []
    for fam in FAMILIES:
        rows = [r for r in data["rows"] if family(r["method"]) == fam
                and r["method"] in trajectories]
        if not rows:
            continue

        def score(r):
            acc = r.get("peak_qddot_over_A")
            within_a = acc is not None and _max_ratio(acc) <= 1 + 1e-6
            return (not r.get("verified"), not r.get("tangents_honoured"), not within_a)
        out.append(min(rows, key=score)["method"])
    return out


LINE_STYLES = ("-", "--", "-", "-.", "-", ":")


def _label(name: str, T: float) -> str:
    return f"{name} (T = {T:.3f} s)"


def velocity_over_bound(data, trajectories, methods, path: Path) -> Path:
    r"""|dq_i/dt| / V_i against time for ``methods``, one panel per joint (shared axes,
    one legend)."""
    V = np.asarray(data["velocity"], float)
    n = len(V)
    fig, axes = plt.subplots(1, n, figsize=(10, 4.2), sharex=True, sharey=True, squeeze=False)
    axes = axes[0]
    for k, name in enumerate(methods):
        tr, _ = trajectories[name]
        t = np.linspace(0, tr.duration, 600)
        qd = np.asarray(tr(t, 1))
        for i, ax in enumerate(axes):
            # methods that coincide (phase plane and toppra) stay visible: wide below,
            # dashed above
            ax.plot(t, np.abs(qd[:, i]) / V[i], color=method_color(name),
                    lw=3.2 - 0.45 * k, ls=LINE_STYLES[k % len(LINE_STYLES)], zorder=2 + k,
                    label=_label(name, tr.duration) if i == 0 else None)
    for i, ax in enumerate(axes):
        ax.axhline(1.0, **BOUND, label="bound |dq/dt| = V" if i == 0 else None)
        ax.set(xlabel="time t [s]", title=f"joint {i + 1} (V{i + 1} = {V[i]:g} rad/s)",
               ylim=(0, 1.15))
    axes[0].set_ylabel("|dq_i/dt| / V_i  [-]")
    fig.legend(*axes[0].get_legend_handles_labels(), loc="lower center", ncol=3,
               bbox_to_anchor=(0.5, 0.0))
    fig.tight_layout(rect=(0, 0.17, 1, 1))
    return _save(fig, path, tight=False, caption=(
        "Joint speed as a fraction of its bound, against time, for one method per family. "
        "A curve touching 1 uses the whole bound there; the time-optimal methods ride the "
        "bound of one joint or the other for most of the motion, the uniform scalings touch "
        "it once, and the earlier a curve ends, the faster the method arrives."))


def phase_plane_figure(data, trajectories, path: Path) -> Path | None:
    r"""ds/dt against s for every fixed-path method that has a profile, under the
    velocity limit curve min_i V_i / |q_i'(s)| of the path the trajectories follow."""
    every = {m: p for m, (_, p) in trajectories.items() if p is not None}
    if not every:
        return None
    # a few strong lines: the key methods, one row per other family (an acceleration-
    # bounded one first), and one velocity-only optimum (it rides the limit curve)
    problem = {r["method"]: r.get("problem") or "" for r in data["rows"]}
    keep = [m for m in key_methods(data, trajectories) if m in every]
    for fam in FAMILIES:
        rows = [m for m in every if family(m) == fam]
        if rows and fam != "analytic" and not any(family(k) == fam for k in keep):
            keep.append(min(rows, key=lambda m: "A" not in problem[m]))
    vel = [m for m in every if family(m) != "analytic" and "A" not in problem[m]]
    if vel and not any("A" not in problem[k] and family(k) != "analytic" for k in keep):
        keep.append(vel[0])
    profiles = {m: every[m] for m in keep} or every
    V = np.asarray(data["velocity"], float)
    fig, ax = plt.subplots(figsize=(9, 4.2))
    bounded = [m for m in profiles if "A" in problem[m]] or list(profiles)
    inner = [profiles[m][1][(profiles[m][0] > 0.03) & (profiles[m][0] < 0.97)]
             for m in bounded]
    peak = max(float(np.nanmax(x)) for x in inner if len(x))
    with_path = next((tr for tr, _ in trajectories.values() if hasattr(tr, "path")), None)
    if with_path is not None:
        s = np.linspace(0, 1, 1501)
        dq = np.abs(np.asarray(with_path.path(s, 1)))
        with np.errstate(divide="ignore"):
            lim = np.min(V / dq, axis=1)
        ax.fill_between(s, lim, 10 * peak, color="0.9", lw=0)
        ax.plot(s, lim, color="0.35", lw=1.3, ls=(0, (4, 2)), zorder=10,
                label="velocity limit curve min_i V_i / |q_i'(s)|")
    order = sorted(profiles, key=lambda m: (FAMILIES.index(family(m)), m))
    for k, m in enumerate(order):
        s_, sd = profiles[m]
        T = trajectories[m][0].duration
        ax.plot(s_, sd, color=method_color(m), lw=2.8 - 0.35 * k,
                ls=LINE_STYLES[k % len(LINE_STYLES)], label=_label(m, T), zorder=2 + k)
    ax.set(xlabel="path parameter s [-]", ylabel="path speed ds/dt [1/s]", xlim=(0, 1),
           ylim=(0, 1.3 * peak), title="Phase plane of the fixed-path methods")
    fig.legend(*ax.get_legend_handles_labels(), loc="lower center", ncol=2)
    fig.tight_layout(rect=(0, 0.2, 1, 1))
    return _save(fig, path, tight=False, caption=(
        "Phase plane: how fast each fixed-path method moves along the path (ds/dt) at each "
        "point s. No velocity-feasible motion can enter the grey region above the velocity "
        "limit curve. Velocity-only optima follow that curve (and jump at the rest-to-rest "
        "ends); acceleration bounds round the profile off below it; the uniform scalings "
        "stay far below it, which is why they are about twice as slow."))


def _references(data) -> list[tuple[str, float]]:
    r"""The references, equal values merged into one line (labels joined)."""
    merged: dict[float, list[str]] = {}
    for k, v in data["references"].items():
        key = next((x for x in merged if abs(x - v) <= 1e-12 * max(1.0, abs(v))), v)
        merged.setdefault(key, []).append(k)
    return [(" = ".join(names), v) for v, names in merged.items()]


def time_bars(data, path: Path) -> Path:
    r"""T per method (bars, family colours); hatched: the verifier rejects it; a diamond
    and no bar: a number without a trajectory; dashed lines: the references."""
    rows = [r for r in data["rows"] if r.get("T") is not None]
    fig, ax = plt.subplots(figsize=(10, 0.3 * len(rows) + 2.4))
    y = np.arange(len(rows))[::-1]
    for yi, r in zip(y, rows):
        c = method_color(r["method"])
        if r.get("verified") is None:
            ax.plot(r["T"], yi, "D", color=c, ms=6, mec="k", mew=0.6)
        elif r["verified"]:
            ax.barh(yi, r["T"], color=c, height=0.7)
        else:
            ax.barh(yi, r["T"], color="white", edgecolor=c, hatch="////", height=0.7, lw=1.2)
        ax.text(r["T"] * 1.005 + 0.01, yi, f"{r['T']:.3f}", va="center", fontsize=7.5)
    for (name, v), st in zip(_references(data), REFERENCE_STYLES * 3):
        ax.axvline(v, lw=1.3, **st, label=f"reference {name}: {v:.4f} s", zorder=3)
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    handles, _ = ax.get_legend_handles_labels()
    handles += [Patch(facecolor="0.45", label="trajectory passes the verifier"),
                Patch(facecolor="white", edgecolor="0.3", hatch="////",
                      label="trajectory rejected by the verifier"),
                Line2D([], [], marker="D", ls="", color="0.45", mec="k",
                       label="a number, no trajectory (infimum, bound, estimate)")]
    ax.set_yticks(y, [r["method"] for r in rows], fontsize=8)
    ax.set(xlabel="motion time T [s]", xlim=(0, 1.1 * max(r["T"] for r in rows)),
           ylim=(-0.7, len(rows) - 0.3))
    ax.grid(axis="y", visible=False)
    fig.legend(handles=handles, loc="lower center", ncol=2, fontsize=8)
    fig.tight_layout(rect=(0, 1.6 / (0.3 * len(rows) + 2.4), 1, 1))
    return _save(fig, path, tight=False, caption=(
        "Motion time of every method; colour = family (blue analytic, black phase plane, "
        "green toppra, purple casadi, orange ruckig). Solid bars pass the verifier, hatched "
        "bars are rejected by it, diamonds are numbers without a trajectory. Vertical lines "
        "are the references: a fixed-path method is measured against a fixed-path line, "
        "a free-path method against the free-path bound."))


def compare_figures(comparison, out: Path, prefix: str = "compare") -> list[Path]:
    r"""Joint speed over bound for the key methods, the phase plane, the time bars."""
    data, trajs = comparison.json, comparison.trajectories
    out = Path(out)
    figs = []
    keys = key_methods(data, trajs)
    if keys:
        figs.append(velocity_over_bound(data, trajs, keys,
                                        out / f"{prefix}_velocity_over_bound.png"))
    pp = phase_plane_figure(data, trajs, out / f"{prefix}_phase_plane.png")
    if pp is not None:
        figs.append(pp)
    figs.append(time_bars(data, out / f"{prefix}_T_bars.png"))
    return figs


__all__ = ["compare_figures", "key_methods", "JOINT_STYLES"]
