r"""Sweep ``random-tasks``: seeded random start/goal pairs and tangents in the 2R workspace."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from planning.bounds import JointBounds
from planning.references.bang_bang import bang_bang_bound
from planning.references.phase_plane import phase_plane
from planning.references.velocity import min_time_velocity
from planning.solvers.casadi_fixed_path import fixed_path_min_time
from planning.solvers.casadi_free_path import Cone, free_path_min_time
from planning.solvers.ruckig_adapter import ruckig_joint_space, ruckig_path_timing
from planning.solvers.toppra_adapter import toppra_min_time
from planning.timing import cubic_law
from planning.trajectory import PathTrajectory
from studies.exam.data import EX3
from studies.exam.scaling import exam_uniform_scaling_time
from studies.exam.tangent import tangent_problem
from studies.io import timed
from studies.sweeps.common import (
    EXTRA,
    by_method,
    fk_sym,
    guard,
    result_row,
    row,
    stats_table,
)
from studies.sweeps.engine import ParameterSpace

NAME = "random-tasks"
COLUMNS = EXTRA
DEFAULT_POINTS = 24
DESCRIPTION = ("seeded random A, B, tangent directions and magnitudes in the 2R workspace "
               "(--points samples)")



def space(points) -> ParameterSpace:
    return ParameterSpace(random={"rA": (1.05, 2.95, "lin"), "thA": (-math.pi, math.pi, "lin"),
                                  "rB": (1.05, 2.95, "lin"), "thB": (-math.pi, math.pi, "lin"),
                                  "dirA": (-math.pi, math.pi, "lin"),
                                  "dirB": (-math.pi, math.pi, "lin"),
                                  "magA": (0.5, 5.0, "log"), "magB": (0.5, 5.0, "log")},
                          samples=points, seed=2024)


def point(point, settings):
    r"""One point: one row per method."""
    l1, l2 = EX3["l1"], EX3["l2"]
    A = (point["rA"] * math.cos(point["thA"]), point["rA"] * math.sin(point["thA"]))
    B = (point["rB"] * math.cos(point["thB"]), point["rB"] * math.sin(point["thB"]))
    dA = (point["magA"] * math.cos(point["dirA"]), point["magA"] * math.sin(point["dirA"]))
    dB = (point["magB"] * math.cos(point["dirB"]), point["magB"] * math.sin(point["dirB"]))
    prob = tangent_problem(l1, l2, A, B, dA, dB)
    V, VA = JointBounds(EX3["V"]), JointBounds(EX3["V"], EX3["accel_cases"]["10"])
    VAJ = JointBounds(EX3["V"], EX3["accel_cases"]["10"], (100.0, 100.0))
    bc = prob.boundary_conditions()
    path = prob.path
    ref_v = min_time_velocity(path, V.v).T
    rows = [row("fixed-path-velocity-closed-form", ref_v, ref_v)]
    pp, t = timed(lambda: phase_plane(path, VA))
    ref_a = pp.T
    rows.append(row("fixed-path-phase-plane", ref_a, ref_a, traj=pp.trajectory(),
                     bounds=VA, bc=bc, t=t))
    Ts = exam_uniform_scaling_time(path, cubic_law(), V.v)
    rows.append(row("exam-uniform-scaling", Ts, ref_v, traj=PathTrajectory(path, cubic_law(), Ts),
                     bounds=V, bc=bc))
    bb = bang_bang_bound(prob.q_A, prob.q_B, VA)
    calls = {
        "toppra-velocity": (lambda: toppra_min_time(path, V), ref_v, V, bc),
        "toppra-vel-acc": (lambda: toppra_min_time(path, VA), ref_a, VA, bc),
        "casadi-fixed-path-vel-acc": (lambda: fixed_path_min_time(path, VA, n=200), ref_a, VA,
                                      bc),
        "casadi-free-path": (lambda: free_path_min_time(
            prob.q_A, prob.q_B, VA, fk=fk_sym(), departure=Cone(dA, 20, 0.1),
            arrival=Cone(dB, 20, 0.1)), bb, VA,
            prob.boundary_conditions(direction_tol_deg=20)),
        "ruckig-path": (lambda: ruckig_path_timing(path, VAJ), ref_a, VAJ, bc),
        "ruckig-joint-space": (lambda: ruckig_joint_space(prob.q_A, prob.q_B, VAJ), bb, VAJ,
                               bc),
    }
    for name, (call, ref, b, bcs) in calls.items():
        def one(name=name, call=call, ref=ref, b=b, bcs=bcs):
            res, t = timed(call)
            return result_row(name, res, ref, b, bcs, t)
        rows.append(guard(name, ref, one))
    return rows


def figures(rows, out: Path, baseline=None):
    r"""The figures and the summary table (Markdown) of the rows."""
    from studies.plotting import plt, save  # the main process only

    by = by_method(rows)
    names = list(by)
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    data = [[r["ratio"] for r in by[m] if r.get("ratio") is not None] for m in names]
    axes[0].boxplot([d if d else [np.nan] for d in data])
    axes[0].set_xticks(range(1, len(names) + 1), names, rotation=60, ha="right", fontsize=7)
    axes[0].set(xlabel="method", ylabel="T / reference [-]", title="Time ratio to the reference")
    succ = [np.mean([r["T"] is not None for r in by[m]]) for m in names]
    ver = [np.mean([r["verified"] is True for r in by[m]]) for m in names]
    x = np.arange(len(names))
    axes[1].bar(x - 0.2, succ, 0.4, label="solved")
    axes[1].bar(x + 0.2, ver, 0.4, label="verified")
    axes[1].set_xticks(x, names, rotation=60, ha="right", fontsize=7)
    axes[1].set(xlabel="method", ylabel="share of the tasks [-]", ylim=(0, 1.05),
                title="Success and verification rates")
    axes[1].legend(fontsize=7)
    return [save(fig, out / "random-tasks_distributions.png", caption=(
        "Random-tasks sweep: over seeded random start/goal pairs and tangents, the "
        "distribution of each method's time over its reference (left) and the share of "
        "tasks each method solved and passed the verifier (right)."))], stats_table(rows)
