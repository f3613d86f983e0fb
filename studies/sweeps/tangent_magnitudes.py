r"""Sweep ``tangent-magnitudes``: |dp/ds| at A and B on a log grid."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from planning.bounds import JointBounds
from planning.references.phase_plane import phase_plane
from studies.exam.data import EX3
from studies.io import timed
from studies.markdown import md_table
from studies.sweeps.common import (
    EXTRA,
    guard,
    problem,
    row,
    stats_table,
    velocity_reference_rows,
)
from studies.sweeps.engine import ParameterSpace

NAME = "tangent-magnitudes"
COLUMNS = EXTRA
DEFAULT_POINTS = 6
DESCRIPTION = ("|dp/ds| at A in [0.5, 20], at B in [0.2, 10] (log grid, --points per axis)")
# the exam's own magnitudes: evaluated once beside the sweep, for the summary table
BASELINE = {"mag_A": 5.0, "mag_B": 1.0}



def space(points) -> ParameterSpace:
    mA = np.round(np.geomspace(0.5, 20.0, points), 10)
    mB = np.round(np.geomspace(0.2, 10.0, points), 10)
    return ParameterSpace(grid={"mag_A": list(mA), "mag_B": list(mB)})


def point(point, settings):
    r"""One point: one row per method."""
    prob = problem(point["mag_A"], point["mag_B"])
    VA = JointBounds(EX3["V"], EX3["accel_cases"]["10"])
    path = prob.path
    ref, bc, rows = velocity_reference_rows(prob, JointBounds(EX3["V"]))

    def pp():
        r, t = timed(lambda: phase_plane(path, VA))
        return row("fixed-path-phase-plane", r.T, r.T, traj=r.trajectory(), bounds=VA,
                    bc=bc, t=t)
    rows.append(guard("fixed-path-phase-plane", None, pp))
    return rows


def figures(rows, out: Path, baseline=None):
    r"""The T maps and the summary table; ``baseline``: the rows of :data:`BASELINE`
    (the exam's own magnitudes), computed by the run beside the sweep."""
    from studies.plotting import plt, save  # the main process only

    ma = sorted({r["mag_A"] for r in rows})
    mb = sorted({r["mag_B"] for r in rows})
    figs, lines = [], []
    fig, axes = plt.subplots(1, 3, figsize=(12, 4.3))
    best = {}
    for ax, m in zip(axes, ("exam-uniform-scaling", "fixed-path-velocity-closed-form",
                            "fixed-path-phase-plane")):
        z = np.full((len(mb), len(ma)), np.nan)
        for r in rows:
            if r["method"] == m and r["T"] is not None:
                z[mb.index(r["mag_B"]), ma.index(r["mag_A"])] = r["T"]
        im = ax.pcolormesh(ma, mb, z, shading="auto")
        ax.set(xscale="log", yscale="log", xlabel="|dp/ds| at A [m]",
               ylabel="|dp/ds| at B [m]", title=m)
        ax.plot([BASELINE["mag_A"]], [BASELINE["mag_B"]], "w*", ms=11, mec="k",
                label="the exam's tangents")
        fig.colorbar(im, ax=ax, label="T [s]")
        if np.any(np.isfinite(z)):
            k = np.nanargmin(z)
            best[m] = (ma[k % len(ma)], mb[k // len(ma)], float(np.nanmin(z)))
            ax.plot([best[m][0]], [best[m][1]], "+", color="#D55E00", ms=13, mew=2,
                    label="fastest point of the grid")
    fig.legend(*axes[0].get_legend_handles_labels(), loc="lower center", ncol=2)
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    figs.append(save(fig, out / "tangent-magnitudes_T.png", tight=False, caption=(
        "Tangent-magnitudes sweep: the minimum time of three methods against the "
        "magnitudes of the tangents at A and B (log axes). The star marks the exam's "
        "tangents, the cross the fastest grid point of each method.")))
    exam_rows = {r["method"]: r["T"] for r in baseline or []}
    body = []
    for m, (a, b, T) in best.items():
        e = exam_rows.get(m)
        body.append([m, f"{a:.3g}", f"{b:.3g}", f"{T:.4f}", f"{e:.4f}" if e else "n/a",
                     f"{100 * (1 - T / e):.1f} %" if e else "n/a"])
    exam = f"T with the exam's ({BASELINE['mag_A']:g}, {BASELINE['mag_B']:g}), V = {EX3['V']}"
    lines.append(md_table(["method", "best |dp/ds| at A", "best |dp/ds| at B", "best T [s]",
                           exam, "faster by"], body))
    lines.append("")
    lines.append(stats_table(rows))
    return figs, "\n".join(lines)
