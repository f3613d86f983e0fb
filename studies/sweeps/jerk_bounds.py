r"""Sweep ``jerk-bounds``: J on a log grid (every joint), exam path and UR5 problem.

Rows per point: ``fixed-path-jerk`` (the jerk-limited optimum along the path),
``fixed-path-phase-plane`` (the V+A time: a lower bound, approached as J grows) and
``ruckig-path`` (ruckig along the path: an upper bound).  The ratio column is
relative to the V+A time.  The V+A warm start does not depend on J: it is
computed once per problem and worker.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

import numpy as np

from planning.bounds import JointBounds
from planning.paths import cubic_hermite_path
from planning.references.jerk import fixed_path_jerk, va_warm_start
from planning.solvers.ruckig_adapter import ruckig_path_timing
from studies.io import timed
from studies.sweeps.common import EXTRA, by_method, guard, result_row, row, stats_table
from studies.sweeps.engine import ParameterSpace

NAME = "jerk-bounds"
COLUMNS = EXTRA + ["problem", "J_scale", "T_va"]
DEFAULT_POINTS = 4
DESCRIPTION = ("J from 10 to 1e5 rad/s^3 (log grid, --points values; UR5: the study's J "
               "ratios scaled so that joint 1 has J) on the exam path and the UR5 problem")
PROBLEMS = ("exam", "ur5")


#: grid of the sweep's jerk-limited solves: the curve's shape at half the default N (0.52 %
#: above the converged optimum 1.74052 s on the exam path; the comparison uses the default)
SWEEP_N = 50


@cache
def _problem(name: str):
    r"""``(path, V, A, J_ratios, bc, warm)`` of a problem."""
    if name == "exam":
        path = cubic_hermite_path([np.pi / 2, np.pi], [0, 0], [-2.5, 2.5], [-0.3, -0.1])
        V, A, Jr = (2.0, 3.0), (10.0, 10.0), np.ones(2)
        from planning.verify import BoundaryConditions

        q = path(np.array([0.0, 1.0]))
        bc = BoundaryConditions(tuple(q[0]), tuple(q[1]), rest=True)
    else:
        from studies.compare.ur5 import ur5_problem

        path, _, _, VA, VAJ, bc = ur5_problem()
        V, A, Jr = VA.velocity, VA.acceleration, VAJ.j / VAJ.j[0]
    warm = va_warm_start(path, JointBounds(V, A, tuple(Jr)))
    return path, V, A, Jr, bc, warm


def space(points) -> ParameterSpace:
    return ParameterSpace(grid={"J": list(np.round(np.geomspace(10.0, 1e5, points), 6)),
                                "problem_id": [float(k) for k in range(len(PROBLEMS))]})


def point(point, settings):
    r"""One (J, problem): the jerk-limited optimum and its two brackets."""
    name = PROBLEMS[int(point["problem_id"])]          # grid values are numbers
    path, V, A, Jr, bc, warm = _problem(name)
    B = JointBounds(V, A, tuple(point["J"] * Jr))
    ref = warm.T_va
    extra = {"problem": name, "J_scale": point["J"], "T_va": ref}
    rows = [row("fixed-path-phase-plane", ref, ref, status="optimal", **extra)]
    for name, call in (("fixed-path-jerk", lambda: fixed_path_jerk(path, B, warm=warm,
                                                                   n=SWEEP_N)),
                       ("ruckig-path", lambda: ruckig_path_timing(path, B))):
        def one(name=name, call=call):
            res, t = timed(call)
            return result_row(name, res, ref, B, bc, t, **extra)
        rows.append(guard(name, ref, one))
    return rows


def figures(rows, out: Path, baseline=None):
    r"""T against J (log x) per problem, V+A time as a horizontal line; summary table."""
    from studies.plotting import plt, save  # the main process only

    probs = sorted({r["problem"] for r in rows if r.get("problem")})
    fig, axes = plt.subplots(1, max(1, len(probs)), figsize=(5.2 * max(1, len(probs)), 4.0),
                             squeeze=False)
    for ax, prob in zip(axes[0], probs):
        rs = [r for r in rows if r.get("problem") == prob]
        for m, mr in by_method(rs).items():
            mr = sorted((r for r in mr if r["T"] is not None), key=lambda r: r["J_scale"])
            if m == "fixed-path-phase-plane":
                if mr:
                    ax.axhline(mr[0]["T"], color="k", ls="--", label="V+A time (lower bound)")
                continue
            label = {"ruckig-path": "ruckig-path (upper bound)"}.get(m, m)
            ax.plot([r["J_scale"] for r in mr], [r["T"] for r in mr], marker="o", label=label)
        ax.set(xscale="log", xlabel="J [rad/s^3]" + (" (joint 1)" if prob == "ur5" else ""),
               ylabel="T [s]", title=f"{prob}: minimum time against the jerk bound")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    cap = ("Minimum time along the path against the jerk bound J: fixed-path-jerk (the "
           "jerk-limited optimum, verified) between the V+A optimum (dashed, the lower bound it "
           "approaches as J grows) and ruckig along the path (an upper bound, far slower at "
           "small J). A missing point is a solve that failed and says so in the CSV.")
    return [save(fig, out / "jerk-bounds_T.png", caption=cap)], stats_table(rows)
