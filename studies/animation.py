r"""Motion you can watch: the 2R arm of exercise 3 moving along its path for the key
methods side by side, on one clock, written as an animated GIF, and a still strip of
the same motions for Markdown readers.

The frames are rendered by matplotlib with blitting (the static axes once, the moving
artists per frame: ``FuncAnimation`` with ``PillowWriter`` redraws the whole figure
two or three times per frame, ten times slower) and written by Pillow, the library
``PillowWriter`` itself uses.

Drawn from the trajectories the comparison returned (nothing is solved here): each
panel shows the arm at the same instant t, so the faster method visibly arrives
first; under the arms the joint speed over its bound grows with the clock.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from studies.palette import BOUND, method_color
from studies.plotting import plt
from studies.plotting import save as _save


def _links(tr, t, l1, l2):
    r"""Elbow and tip positions of the 2R arm along ``tr`` at times ``t`` (held at the
    end after arrival)."""
    q = np.asarray(tr(np.clip(t, 0.0, tr.duration), 0))
    e = l1 * np.stack([np.cos(q[:, 0]), np.sin(q[:, 0])], axis=1)
    p = e + l2 * np.stack([np.cos(q[:, 0] + q[:, 1]), np.sin(q[:, 0] + q[:, 1])], axis=1)
    return e, p


def _speed(tr, t, V):
    r"""max_i |dq_i/dt| / V_i at ``t`` (zero after arrival)."""
    qd = np.asarray(tr(np.clip(t, 0.0, tr.duration), 1))
    r = np.max(np.abs(qd) / V, axis=1)
    return np.where(t <= tr.duration, r, 0.0)


def _box(paths, l1, l2):
    r"""Axis limits holding the base and every tip path, with a margin."""
    pts = np.vstack([np.zeros((1, 2))] + [np.asarray(p) for p in paths])
    lo, hi = pts.min(axis=0) - 0.35, pts.max(axis=0) + 0.35
    return (lo[0], hi[0]), (lo[1], hi[1])


def _arm_axes(ax, l1, l2, box):
    th = np.linspace(0, 2 * np.pi, 200)
    for r in (l1 + l2, abs(l1 - l2)):
        ax.plot(r * np.cos(th), r * np.sin(th), color="0.85", lw=0.8)
    ax.plot([0], [0], "s", color="0.3", ms=5)
    ax.set(aspect="equal", xlim=box[0], ylim=box[1], xticks=[], yticks=[])
    ax.grid(False)
    for sp in ax.spines.values():
        sp.set_visible(False)


def _defaults(l1, l2):
    if l1 is None or l2 is None:
        from studies.exam.data import EX3
        l1, l2 = EX3["l1"], EX3["l2"]
    return float(l1), float(l2)


def arm_animation(comparison, out: Path, methods=None, *, l1=None, l2=None, fps: int = 12,
                  name: str = "arm_motion", dpi: int = 90) -> list[Path]:
    r"""``out/NAME.gif`` (the animation) and ``out/NAME_strip.png`` (the still strip)."""
    from PIL import Image

    from studies.compare.figures import key_methods

    data, trajs = comparison.json, comparison.trajectories
    methods = list(methods or key_methods(data, trajs))
    l1, l2 = _defaults(l1, l2)
    V = np.asarray(data["velocity"], float)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    Tmax = max(trajs[m][0].duration for m in methods)
    n = len(methods)
    fine = np.linspace(0, Tmax, 400)
    paths = {m: _links(trajs[m][0], fine, l1, l2)[1] for m in methods}
    lim = _box(paths.values(), l1, l2)
    speeds = {m: _speed(trajs[m][0], fine, V) for m in methods}

    fig = plt.figure(figsize=(2.1 * n, 4.6), dpi=dpi)
    gs = fig.add_gridspec(2, n, height_ratios=(2.1, 1.0))
    arms, tips, trails, titles = [], [], [], []
    for k, m in enumerate(methods):
        ax = fig.add_subplot(gs[0, k])
        _arm_axes(ax, l1, l2, lim)
        ax.plot(*paths[m].T, color="0.75", lw=0.8, ls=":")
        c = method_color(m)
        (arm,) = ax.plot([], [], "-o", color=c, lw=3, ms=4, mfc="white")
        (trail,) = ax.plot([], [], color=c, lw=1.5)
        (tip,) = ax.plot([], [], "o", color=c, ms=5)
        titles.append(ax.set_title(" \n ", fontsize=8.5, color=c))
        arms.append(arm), trails.append(trail), tips.append(tip)
    sp = fig.add_subplot(gs[1, :])
    sp.axhline(1.0, **BOUND)
    curves = {m: sp.plot([], [], color=method_color(m), lw=1.6, label=m)[0] for m in methods}
    sp.set(xlim=(0, Tmax * 1.02), ylim=(0, 1.12), xlabel="time t [s]",
           ylabel="max_i |dq_i/dt| / V_i [-]")
    sp.text(Tmax * 1.01, 1.03, "bound", ha="right", va="bottom", fontsize=7, color="0.35")
    clock = fig.suptitle(" ", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.95))

    times = np.concatenate([np.arange(0, Tmax, 1.0 / fps), np.full(fps, Tmax)])
    at = {m: _links(trajs[m][0], times, l1, l2) for m in methods}   # once, vectorised
    dynamic = arms + trails + tips + titles + list(curves.values()) + [clock]

    # blitting: the static parts are drawn once, each frame redraws only what moves
    fig.canvas.draw()
    background = fig.canvas.copy_from_bbox(fig.bbox)
    frames = []
    for i, t in enumerate(times):
        for k, m in enumerate(methods):
            tr = trajs[m][0]
            e, p = at[m][0][i], at[m][1][i]
            arms[k].set_data([0, e[0], p[0]], [0, e[1], p[1]])
            tips[k].set_data([p[0]], [p[1]])
            trails[k].set_data(*paths[m][fine <= min(t, tr.duration)].T)
            done = t >= tr.duration
            titles[k].set_text(f"{m}\nT = {tr.duration:.2f} s" + ("  arrived" if done else ""))
            titles[k].set_fontweight("bold" if done else "normal")
            curves[m].set_data(fine[fine <= t], speeds[m][fine <= t])
        clock.set_text(f"the same clock for every method: t = {t:.2f} s")
        fig.canvas.restore_region(background)
        for a in dynamic:
            fig.draw_artist(a)
        frames.append(Image.fromarray(np.asarray(fig.canvas.buffer_rgba())[..., :3].copy()))
    plt.close(fig)
    gif = out / f"{name}.gif"
    pal = [f.quantize(colors=64, method=Image.Quantize.MEDIANCUT) for f in frames]
    pal[0].save(gif, save_all=True, append_images=pal[1:], duration=int(1000 / fps), loop=0,
                optimize=True)
    return [gif, arm_strip(comparison, out, methods, l1=l1, l2=l2, name=f"{name}_strip")]


def arm_strip(comparison, out: Path, methods, *, l1=None, l2=None, step: float = 0.2,
              name: str = "arm_motion_strip") -> Path:
    r"""One panel per method: the arm every ``step`` seconds of the same clock (darker
    = later), the last configuration at arrival in full colour."""
    trajs = comparison.trajectories
    l1, l2 = _defaults(l1, l2)
    n = len(methods)
    fig, axes = plt.subplots(1, n, figsize=(2.1 * n, 2.9), squeeze=False)
    Tmax = max(trajs[m][0].duration for m in methods)
    box = _box([_links(trajs[m][0], np.linspace(0, trajs[m][0].duration, 300), l1, l2)[1]
                for m in methods], l1, l2)
    for ax, m in zip(axes[0], methods):
        tr = trajs[m][0]
        _arm_axes(ax, l1, l2, box)
        times = np.append(np.arange(0.0, tr.duration, step), tr.duration)
        e, p = _links(tr, times, l1, l2)
        c = method_color(m)
        for k, t in enumerate(times):
            a = 0.15 + 0.6 * t / Tmax
            ax.plot([0, e[k, 0], p[k, 0]], [0, e[k, 1], p[k, 1]], color=c, alpha=a, lw=1.2)
        ax.plot([0, e[-1, 0], p[-1, 0]], [0, e[-1, 1], p[-1, 1]], "-o", color=c, lw=2.5,
                ms=3, mfc="white")
        ax.plot(*_links(tr, np.linspace(0, tr.duration, 300), l1, l2)[1].T, color=c, lw=1)
        ax.set_title(f"{m}\nT = {tr.duration:.2f} s", fontsize=8.5, color=c)
    return _save(fig, out / f"{name}.png", caption=(
        f"The 2R arm of exercise 3 (links {l1:g} m and {l2:g} m) every {step:g} s of the "
        "same clock, one panel per method (fainter = earlier; the bold arm is the "
        "arrival at B; the thin line is the tip's path). Fewer snapshots means a faster "
        "motion: the free-path casadi motion and the fixed-path optima arrive in about "
        "1.4-1.6 s, the uniform scaling and ruckig along the path need about 2.7-2.9 s."))


ANIMATION_CAPTION = (
    "Animation: the 2R arm of exercise 3 for one method per family, on one clock (t at "
    "the top). The dotted line is each method's tip path, the solid trail what it has "
    "covered so far; 'arrived' marks the end of the motion. Below, the largest joint "
    "speed over its bound grows with the clock: the fast methods ride the bound (1).")
