r"""Sweep ``random-waypoints``: seeded random N-DoF waypoint paths, every fixed-path method.

Each point draws (from its own seed) a robot of 1 to 7 joints, 3 to 6 waypoints, a
spline end condition, velocity bounds spread over up to three decades and
acceleration bounds; the path is :func:`planning.waypoints.waypoint_path`.  Every
method's output is verified and its time compared with the exact phase-plane
reference of the same path.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from planning.bounds import JointBounds
from planning.retime import retime
from planning.verify import BoundaryConditions
from planning.waypoints import waypoint_path
from studies.io import timed
from studies.sweeps.common import EXTRA, by_method, guard, result_row, row, stats_table
from studies.sweeps.engine import ParameterSpace

NAME = "random-waypoints"
COLUMNS = EXTRA + ["dof", "waypoints"]
DEFAULT_POINTS = 6
DESCRIPTION = ("seeded random N-DoF paths (1-7 joints) through 3-6 random waypoints, "
               "bounds up to 1e3 apart (--points samples)")
METHODS = ("toppra", "casadi", "uniform-quintic")
BCS = ("not-a-knot", "natural", "clamped")


def space(points) -> ParameterSpace:
    return ParameterSpace(random={"u": (0.0, 1.0, "lin")}, samples=points, seed=77)


def problem(u: float):
    r"""The random problem of parameter ``u`` in [0, 1): ``(path, bounds, bc, dof, m)``."""
    rng = np.random.default_rng(int(u * 2**31))
    dof = int(rng.integers(1, 8))
    m = int(rng.integers(3, 7))
    w = np.cumsum(rng.uniform(-1.0, 1.0, (m, dof)), axis=0)
    path = waypoint_path(w, bc=str(rng.choice(BCS)))
    V = 10 ** rng.uniform(-1.0, 2.0, dof) * rng.uniform(0.5, 2.0)
    A = V * 10 ** rng.uniform(0.0, 1.0, dof)
    bc = BoundaryConditions(tuple(w[0]), tuple(w[-1]), rest=True)
    return path, JointBounds(V, A), bc, dof, m


def point(point, settings):
    r"""One point: the reference and one row per method."""
    path, VA, bc, dof, m = problem(point["u"])
    ref, t = timed(lambda: retime(path, VA, "reference"))
    extra = {"dof": dof, "waypoints": m}
    rows = [result_row("fixed-path-phase-plane", ref, ref.T, VA, bc, t, **extra)]
    if not ref.ok:
        return rows
    for method in METHODS:
        def one(method=method):
            res, t = timed(lambda: retime(path, VA, method))
            return result_row(method, res, ref.T, VA, bc, t, **extra)
        rows.append(guard(method, ref.T, one))
    vel = retime(path, JointBounds(VA.v), "reference")
    rows.append(row("fixed-path-velocity-closed-form", vel.T, ref.T, **extra))
    return rows


def figures(rows, out: Path, baseline=None):
    r"""Time ratio to the reference against the number of joints, per method."""
    from studies.palette import method_color
    from studies.plotting import plt, save  # the main process only

    fig, ax = plt.subplots(figsize=(7, 4))
    for k, (m, rs) in enumerate(by_method(rows).items()):
        rs = [r for r in rs if r.get("ratio") is not None]
        if not rs:
            continue
        x = np.array([float(r["dof"]) for r in rs]) + 0.08 * (k - 2)
        ax.plot(x, [r["ratio"] for r in rs], "o", ms=5, color=method_color(m), label=m,
                mfc="none" if any(r["verified"] is False for r in rs) else None)
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set(xlabel="joints of the random path [-]", ylabel="T / phase-plane reference [-]",
           yscale="log", title="Random waypoint paths")
    ax.legend(fontsize=8)
    figs = [save(fig, Path(out) / f"{NAME}_ratios.png",
                 caption="Each point is one random waypoint path: its method's time over the "
                         "exact phase-plane time of the same path (1 is optimal; the "
                         "velocity closed form lies below, as an infimum). Numerical methods "
                         "sit just above 1; uniform scaling is far slower.")]
    return figs, stats_table(rows)
