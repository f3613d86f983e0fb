r"""Sweep ``accel-bounds``: A1 = A2 = A on a log grid; every V+A method."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from planning.bounds import JointBounds
from planning.references.bang_bang import bang_bang_bound
from planning.references.phase_plane import phase_plane
from planning.references.velocity import min_time_velocity
from planning.solvers.casadi_fixed_path import fixed_path_min_time
from planning.solvers.casadi_free_path import Cone, free_path_min_time
from planning.solvers.ruckig_adapter import ruckig_path_timing
from planning.solvers.toppra_adapter import toppra_min_time
from studies.exam.data import EX3
from studies.io import timed
from studies.sweeps.common import (
    EXTRA,
    by_method,
    fk_sym,
    guard,
    problem,
    result_row,
    row,
    stats_table,
)
from studies.sweeps.engine import ParameterSpace

NAME = "accel-bounds"
COLUMNS = EXTRA + ["velocity_infimum"]
DEFAULT_POINTS = 13
DESCRIPTION = "A1 = A2 = A from 1 to 1000 rad/s^2 (log grid, --points values)"



def space(points) -> ParameterSpace:
    return ParameterSpace(grid={"A": list(np.round(np.geomspace(1.0, 1000.0, points), 10))})


def point(point, settings):
    r"""One point: one row per method."""
    prob = problem()
    A = point["A"]
    VA = JointBounds(EX3["V"], (A, A))
    bc = prob.boundary_conditions()
    path = prob.path
    r, t = timed(lambda: phase_plane(path, VA))
    ref = r.T
    vel_inf = min_time_velocity(path, VA.v).T
    rows = [row("fixed-path-phase-plane", ref, ref, traj=r.trajectory(), bounds=VA, bc=bc,
                 t=t, velocity_infimum=vel_inf)]
    calls = {
        "toppra-vel-acc": lambda: toppra_min_time(path, VA),
        "casadi-fixed-path-vel-acc": lambda: fixed_path_min_time(path, VA, n=200),
        "ruckig-path": lambda: ruckig_path_timing(path, VA),
    }
    for name, call in calls.items():
        def one(name=name, call=call):
            res, t = timed(call)
            return result_row(name, res, ref, VA, bc, t, velocity_infimum=vel_inf)
        rows.append(guard(name, ref, one))
    bb = bang_bang_bound(prob.q_A, prob.q_B, VA)

    def free():
        res, t = timed(lambda: free_path_min_time(
            prob.q_A, prob.q_B, VA, fk=fk_sym(), departure=Cone(prob.dp_A, 20, 0.1),
            arrival=Cone(prob.dp_B, 20, 0.1)))
        return result_row("casadi-free-path", res, bb, VA,
                           prob.boundary_conditions(direction_tol_deg=20), t,
                           velocity_infimum=vel_inf)
    rows.append(guard("casadi-free-path", bb, free))
    rows.append(row("bang-bang-bound", bb, bb, velocity_infimum=vel_inf))
    return rows


def figures(rows, out: Path, baseline=None):
    r"""The figures and the summary table (Markdown) of the rows."""
    from studies.palette import method_color
    from studies.plotting import plt, save  # the main process only

    fig, ax = plt.subplots(figsize=(7, 4.2))
    for k, (m, rs) in enumerate(by_method(rows).items()):
        rs = sorted((r for r in rs if r["T"] is not None), key=lambda r: r["A"])
        # coinciding methods stay visible: wide solid below, thin dashed above
        ax.plot([r["A"] for r in rs], [r["T"] for r in rs], marker="o"[: k % 2] or ".",
                ms=4, lw=max(0.8, 3.0 - 0.5 * k), ls=("-", "--", "-.", ":")[k % 4],
                color=method_color(m), label=m, zorder=2 + k)
    inf = sorted({(r["A"], r["velocity_infimum"]) for r in rows
                  if r.get("velocity_infimum") is not None})
    if inf:
        ax.axhline(inf[0][1], color="k", ls="--", label="velocity-only infimum")
    ax.set(xscale="log", xlabel="acceleration bound A1 = A2 [rad/s²]",
           ylabel="minimum time T [s]", title="Minimum time against the acceleration bound")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7.5)
    return [save(fig, out / "accel-bounds_T.png", caption=(
        "Accel-bounds sweep: the minimum time of each method as the acceleration bound "
        "grows; every fixed-path method falls towards the velocity-only infimum (dashed), "
        "reached only in the limit of unbounded acceleration."))], stats_table(rows)
