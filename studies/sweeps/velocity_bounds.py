r"""Sweep ``velocity-bounds``: the V1 x V2 grid; fixed-path methods against the closed form.

toppra and casadi run once per point with the velocity caps of
:func:`planning.solvers._caps.velocity_caps` (the bounds hold between gridpoints by
construction, no repair re-solve): :func:`~planning.solvers.toppra_adapter.toppra_min_time_velocity`
and :func:`~planning.solvers.casadi_fixed_path.fixed_path_min_time_velocity`.  Their
shortfall against the closed form is second order in the grid step (``ratio`` column).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from planning.bounds import JointBounds
from planning.references.uniform_scaling import min_uniform_time
from planning.solvers.casadi_fixed_path import fixed_path_min_time_velocity
from planning.solvers.toppra_adapter import toppra_min_time_velocity
from planning.timing import cubic_law
from planning.trajectory import PathTrajectory
from studies.io import timed
from studies.sweeps.common import (
    EXTRA,
    by_method,
    guard,
    problem,
    result_row,
    row,
    stats_table,
    velocity_reference_rows,
)
from studies.sweeps.engine import ParameterSpace

NAME = "velocity-bounds"
COLUMNS = EXTRA
DEFAULT_POINTS = 10
DESCRIPTION = "V1 x V2 grid in [0.5, 5] rad/s (--points values per axis)"
#: What changes the rows beside the grid (part of the sweep's identity): the grid size of
#: toppra and casadi and how their bounds hold between gridpoints.
SETTINGS = {"n": 200, "between_gridpoints": "velocity caps"}


def space(points) -> ParameterSpace:
    v = np.round(np.linspace(0.5, 5.0, points), 10)
    return ParameterSpace(grid={"V1": list(v), "V2": list(v)})


def point(point, settings):
    r"""One point: one row per method (``settings``: :data:`SETTINGS`, the defaults)."""
    n = int(settings.get("n", SETTINGS["n"]))
    prob = problem()
    V = JointBounds((point["V1"], point["V2"]))
    path = prob.path
    ref, bc, rows = velocity_reference_rows(prob, V)
    u, t = timed(lambda: min_uniform_time(path, cubic_law(), V))
    rows.append(row("uniform-scaling-cubic", u.T, ref,
                     traj=PathTrajectory(path, cubic_law(), u.T), bounds=V, bc=bc, t=t))
    for name, call in (("toppra-velocity", lambda: toppra_min_time_velocity(path, V, n=n)),
                       ("casadi-fixed-path-velocity",
                        lambda: fixed_path_min_time_velocity(path, V, n=n))):
        def one(name=name, call=call):
            r, t = timed(call)
            return result_row(name, r, ref, V, bc, t)
        rows.append(guard(name, ref, one))
    return rows


def figures(rows, out: Path, baseline=None):
    r"""The figures and the summary table (Markdown) of the rows."""
    # imported here, not at the top: the workers, which import this module for point(),
    # never load matplotlib
    from studies.plotting import plt, save

    figs = []
    methods = [m for m in by_method(rows) if m != "fixed-path-velocity-closed-form"]
    v1 = sorted({r["V1"] for r in rows})
    v2 = sorted({r["V2"] for r in rows})
    cols = min(2, len(methods) + 1)
    nrow = -(-(len(methods) + 1) // cols)
    fig, axes = plt.subplots(nrow, cols, figsize=(9.5, 3.9 * nrow), squeeze=False)
    for ax in axes.ravel()[len(methods) + 1:]:
        ax.axis("off")
    axes = axes.ravel()
    ref = np.full((len(v2), len(v1)), np.nan)
    for r in rows:
        if r["method"] == "fixed-path-velocity-closed-form" and r["T"] is not None:
            ref[v2.index(r["V2"]), v1.index(r["V1"])] = r["T"]
    im = axes[0].pcolormesh(v1, v2, ref, shading="auto")
    fig.colorbar(im, ax=axes[0], label="T [s]")
    axes[0].set(title="exact minimum time (closed form)", xlabel="V1 [rad/s]",
                ylabel="V2 [rad/s]")
    for ax, m in zip(axes[1:], methods):
        z = np.full_like(ref, np.nan)
        for r in rows:
            if r["method"] == m and r.get("ratio") is not None:
                z[v2.index(r["V2"]), v1.index(r["V1"])] = r["ratio"]
        im = ax.pcolormesh(v1, v2, z, shading="auto")
        fig.colorbar(im, ax=ax, label="T / exact [-]")
        ax.set(title=m, xlabel="V1 [rad/s]", ylabel="V2 [rad/s]")
    figs.append(save(fig, out / "velocity-bounds_heatmaps.png", caption=(
        "Velocity-bounds sweep: the exact fixed-path minimum time over the grid of joint "
        "velocity bounds (first panel), and each method's time divided by it (the others; "
        "1 = optimal). The uniform scaling stays near 2 everywhere; toppra and casadi "
        "stay within a fraction of a percent.")))
    return figs, stats_table(rows)
