r"""Sweep ``grid-resolution``: toppra's and casadi's error and time against the grid size N."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np

from planning.bounds import JointBounds
from planning.references.phase_plane import phase_plane
from planning.references.velocity import min_time_velocity
from planning.solvers.casadi_fixed_path import fixed_path_min_time
from planning.solvers.toppra_adapter import toppra_min_time
from studies.exam.data import EX3
from studies.io import timed
from studies.markdown import md_table
from studies.sweeps.common import EXTRA, by_method, guard, problem, result_row
from studies.sweeps.engine import ParameterSpace

NAME = "grid-resolution"
COLUMNS = EXTRA + ["rel_error"]
DEFAULT_POINTS = 8
DESCRIPTION = ("grid size N from 25 to 3200 (--points values), velocity-only (A = 0) and "
               "A = 10")



def space(points) -> ParameterSpace:
    Ns = sorted({int(round(x)) for x in np.geomspace(25, 3200, points)})
    return ParameterSpace(grid={"N": Ns, "A": [0.0, 10.0]})


@lru_cache(maxsize=4)
def _reference(acc):
    prob = problem()
    if acc:
        return phase_plane(prob.path, JointBounds(EX3["V"], (acc, acc))).T
    return min_time_velocity(prob.path, EX3["V"]).T


def point(point, settings):
    r"""One point: one row per method."""
    prob = problem()
    n, acc = int(point["N"]), point["A"]
    b = JointBounds(EX3["V"], (acc, acc) if acc else None)
    ref = _reference(acc)
    rows = []
    for name, call in (
            ("toppra-chebyshev", lambda: toppra_min_time(prob.path, b, n=n)),
            ("toppra-uniform", lambda: toppra_min_time(prob.path, b, n=n, grid="uniform")),
            ("casadi-fixed-path", lambda: fixed_path_min_time(prob.path, b, n=n))):
        def one(name=name, call=call):
            res, t = timed(call)
            row = result_row(name, res, ref, b, None, t)
            row["rel_error"] = None if res.T is None else abs(res.T - ref) / ref
            return row
        rows.append(guard(name, ref, one))
    return rows


def figures(rows, out: Path, baseline=None):
    r"""The figures and the summary table (Markdown) of the rows."""
    from studies.plotting import plt, save  # the main process only

    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    body = []
    for (acc, ax) in zip((0.0, 10.0), axes):
        for m, rs in by_method([r for r in rows if r["A"] == acc]).items():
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
        ax.set(xlabel="grid intervals N [-]", ylabel="relative error |T - T_ref| / T_ref [-]",
               title="velocity only" if acc == 0 else f"A = {acc:g} rad/s^2")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    figs = [save(fig, out / "grid-resolution_convergence.png", caption=(
        "Grid-resolution sweep: relative error of toppra's and casadi's minimum time "
        "against the number N of grid intervals (log-log), with the fitted convergence "
        "slope of each method in the legend."))]
    fig, ax = plt.subplots(figsize=(6, 4))
    for m, rs in by_method(rows).items():
        rs = sorted((r for r in rs if r.get("solve_time_s") and r["A"] == 10.0),
                    key=lambda r: r["N"])
        ax.loglog([r["N"] for r in rs], [r["solve_time_s"] for r in rs], marker="o", label=m)
    ax.set(xlabel="grid intervals N [-]", ylabel="solve time [s]", title="Solve time, A = 10")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    figs.append(save(fig, out / "grid-resolution_time.png", caption=(
        "Grid-resolution sweep: solve time against the number N of grid intervals "
        "(log-log): the price of each digit of accuracy in the previous figure.")))
    return figs, md_table(["method", "problem", "fitted slope", "finest error",
                           "time at finest [ms]"], body)
