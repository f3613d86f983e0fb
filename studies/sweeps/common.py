r"""Row helpers shared by the sweep studies: one CSV row per method, verified."""

from __future__ import annotations

from collections import defaultdict
from functools import lru_cache

import numpy as np

from kinematics.robots import planar_2r
from planning.bounds import JointBounds
from planning.references.velocity import min_time_velocity
from planning.results import MinTimeResult
from planning.timing import cubic_law
from planning.trajectory import PathTrajectory
from planning.verify import verify
from studies.exam.data import EX3
from studies.exam.scaling import exam_uniform_scaling_time
from studies.exam.tangent import tangent_problem
from studies.io import timed
from studies.markdown import md_table

EXTRA = ["reference", "ratio", "worst_violation", "tangents_honoured"]


@lru_cache(maxsize=8)
def problem(mA=None, mB=None):
    r"""The exam's tangent problem, or the same with tangent magnitudes ``mA``, ``mB``."""
    if mA is None:
        return tangent_problem()
    return tangent_problem(dp_A=(mA, 0.0), dp_B=(0.0, -mB))


@lru_cache(maxsize=1)
def fk_sym():
    r"""The exam's 2R forward kinematics as a casadi expression (the free-path NLP)."""
    table = planar_2r(EX3["l1"], EX3["l2"])
    return lambda q: table.fk_symbolic(q)[0][:2, 3]


def row(method, T, ref, *, traj=None, bounds=None, bc=None, status="optimal", t=None,
        error="", **extra):
    verified, worst, tang = None, None, None
    if traj is not None:
        rep = verify(traj, bounds, bc, samples=1001)
        verified, worst, tang = rep.feasible and rep.positions_ok, rep.max_violation, \
            rep.directions_ok
    return {"method": method, "T": T, "verified": verified, "status": status,
            "solve_time_s": t, "error": error, "reference": ref,
            "ratio": None if (T is None or ref is None) else T / ref,
            "worst_violation": worst, "tangents_honoured": tang, **extra}


def result_row(method, res: MinTimeResult, ref, bounds, bc, t, **extra):
    if not res.ok:
        return row(method, None, ref, status=res.status.value, t=t, error=res.message, **extra)
    return row(method, res.T, ref, traj=res.trajectory, bounds=bounds, bc=bc,
               status=res.status.value, t=t, **extra)


def guard(method, ref, fn):
    r"""Run one method; an exception becomes a failed row, not a failed point."""
    try:
        return fn()
    except Exception as exc:  # noqa: BLE001
        return row(method, None, ref, status="error", error=f"{type(exc).__name__}: {exc}")


def velocity_reference_rows(prob, V: JointBounds):
    r"""The closed-form velocity-only reference and the exam's T* (eq. (23)) rows."""
    path, bc = prob.path, prob.boundary_conditions()
    ref, t_ref = timed(lambda: min_time_velocity(path, V.v).T)
    Ts, t = timed(lambda: exam_uniform_scaling_time(path, cubic_law(), V.v))
    return ref, bc, [row("fixed-path-velocity-closed-form", ref, ref, t=t_ref),
                     row("exam-uniform-scaling", Ts, ref,
                         traj=PathTrajectory(path, cubic_law(), Ts), bounds=V, bc=bc, t=t)]


# ---------------------------------------------------------------- summaries
def by_method(rows):
    out = defaultdict(list)
    for r in rows:
        out[r["method"]].append(r)
    return out


def stats_table(rows) -> str:
    body = []
    for m, rs in by_method(rows).items():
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
