r"""The registered sweeps: ``python -m studies sweep NAME``.

Each study is a parameter space (sized by ``--points``), a per-point function
returning one row per method, extra CSV columns, and a figures/summary step.
Every method's output is judged by :func:`planning.verify.verify`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from kinematics.robots import planar_2r
from planning.bounds import JointBounds
from planning.references.bang_bang import bang_bang_bound
from planning.references.phase_plane import phase_plane
from planning.references.uniform_scaling import min_uniform_time
from planning.references.velocity import min_time_velocity
from planning.results import MinTimeResult
from planning.solvers.casadi_fixed_path import fixed_path_min_time
from planning.solvers.casadi_free_path import Cone, free_path_min_time
from planning.solvers.ruckig_adapter import ruckig_joint_space, ruckig_path_timing
from planning.solvers.toppra_adapter import toppra_min_time
from planning.timing import cubic_law
from planning.trajectory import PathTrajectory
from planning.verify import verify
from studies.exam.data import EX3
from studies.exam.scaling import exam_uniform_scaling_time
from studies.exam.tangent import tangent_problem
from studies.io import timed
from studies.sweeps.engine import ParameterSpace

EXTRA = ["reference", "ratio", "worst_violation", "tangents_honoured"]


@dataclass(frozen=True)
class Study:
    name: str
    space: object            # points -> ParameterSpace
    fn: object               # (point, settings) -> rows
    columns: list
    default_points: int
    description: str


@lru_cache(maxsize=8)
def _problem(mA=None, mB=None):
    if mA is None:
        return tangent_problem()
    return tangent_problem(dp_A=(mA, 0.0), dp_B=(0.0, -mB))




def _row(method, T, ref, *, traj=None, bounds=None, bc=None, status="optimal", t=None,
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


def _result_row(method, res: MinTimeResult, ref, bounds, bc, t, **extra):
    if not res.ok:
        return _row(method, None, ref, status=res.status.value, t=t, error=res.message,
                    **extra)
    return _row(method, res.T, ref, traj=res.trajectory, bounds=bounds, bc=bc,
                status=res.status.value, t=t, **extra)


def _guard(method, ref, fn):
    """Run one method; an exception becomes a failed row, not a failed point."""
    try:
        return fn()
    except Exception as exc:  # noqa: BLE001
        return _row(method, None, ref, status="error", error=f"{type(exc).__name__}: {exc}")


def _velocity_reference_rows(prob, V: JointBounds):
    r"""The closed-form velocity-only reference and the exam's T* (eq. (23)) rows."""
    path, bc = prob.path, prob.boundary_conditions()
    ref, t_ref = timed(lambda: min_time_velocity(path, V.v).T)
    Ts, t = timed(lambda: exam_uniform_scaling_time(path, cubic_law(), V.v))
    return ref, bc, [_row("fixed-path-velocity-closed-form", ref, ref, t=t_ref),
                     _row("exam-uniform-scaling", Ts, ref,
                          traj=PathTrajectory(path, cubic_law(), Ts), bounds=V, bc=bc, t=t)]


# ------------------------------------------------------------- velocity bounds
def velocity_bounds(point, settings):
    prob = _problem()
    V = JointBounds((point["V1"], point["V2"]))
    path = prob.path
    ref, bc, rows = _velocity_reference_rows(prob, V)
    u, t = timed(lambda: min_uniform_time(path, cubic_law(), V))
    rows.append(_row("uniform-scaling-cubic", u.T, ref,
                     traj=PathTrajectory(path, cubic_law(), u.T), bounds=V, bc=bc, t=t))
    for name, call in (("toppra-velocity", lambda: toppra_min_time(path, V, n=200)),
                       ("casadi-fixed-path-velocity",
                        lambda: fixed_path_min_time(path, V, n=200))):
        def one(name=name, call=call):
            r, t = timed(call)
            return _result_row(name, r, ref, V, bc, t)
        rows.append(_guard(name, ref, one))
    return rows


def _velocity_space(points):
    v = np.round(np.linspace(0.5, 5.0, points), 10)
    return ParameterSpace(grid={"V1": list(v), "V2": list(v)})


# ---------------------------------------------------------- tangent magnitudes
def tangent_magnitudes(point, settings):
    prob = _problem(point["mag_A"], point["mag_B"])
    VA = JointBounds(EX3["V"], EX3["accel_cases"]["10"])
    path = prob.path
    ref, bc, rows = _velocity_reference_rows(prob, JointBounds(EX3["V"]))

    def pp():
        r, t = timed(lambda: phase_plane(path, VA))
        return _row("fixed-path-phase-plane", r.T, r.T, traj=r.trajectory(1000), bounds=VA,
                    bc=bc, t=t)
    rows.append(_guard("fixed-path-phase-plane", None, pp))
    return rows


def _tangent_space(points):
    mA = np.round(np.geomspace(0.5, 20.0, points), 10)
    mB = np.round(np.geomspace(0.2, 10.0, points), 10)
    return ParameterSpace(grid={"mag_A": list(mA), "mag_B": list(mB)})


# ----------------------------------------------------------- acceleration sweep
@lru_cache(maxsize=1)
def _fk_sym():
    table = planar_2r(EX3["l1"], EX3["l2"])
    return lambda q: table.fk_symbolic(q)[0][:2, 3]


def accel_bounds(point, settings):
    prob = _problem()
    A = point["A"]
    VA = JointBounds(EX3["V"], (A, A))
    bc = prob.boundary_conditions()
    path = prob.path
    r, t = timed(lambda: phase_plane(path, VA))
    ref = r.T
    vel_inf = min_time_velocity(path, VA.v).T
    rows = [_row("fixed-path-phase-plane", ref, ref, traj=r.trajectory(1000), bounds=VA, bc=bc,
                 t=t, velocity_infimum=vel_inf)]
    calls = {
        "toppra-vel-acc": lambda: toppra_min_time(path, VA),
        "casadi-fixed-path-vel-acc": lambda: fixed_path_min_time(path, VA, n=200),
        "ruckig-path": lambda: ruckig_path_timing(path, VA),
    }
    for name, call in calls.items():
        def one(name=name, call=call):
            res, t = timed(call)
            return _result_row(name, res, ref, VA, bc, t, velocity_infimum=vel_inf)
        rows.append(_guard(name, ref, one))
    bb = bang_bang_bound(prob.q_A, prob.q_B, VA)

    def free():
        res, t = timed(lambda: free_path_min_time(
            prob.q_A, prob.q_B, VA, fk=_fk_sym(), departure=Cone(prob.dp_A, 20, 0.1),
            arrival=Cone(prob.dp_B, 20, 0.1)))
        return _result_row("casadi-free-path", res, bb, VA,
                           prob.boundary_conditions(direction_tol_deg=20), t,
                           velocity_infimum=vel_inf)
    rows.append(_guard("casadi-free-path", bb, free))
    rows.append(_row("bang-bang-bound", bb, bb, velocity_infimum=vel_inf))
    return rows


def _accel_space(points):
    return ParameterSpace(grid={"A": list(np.round(np.geomspace(1.0, 1000.0, points), 10))})


# -------------------------------------------------------------- grid resolution
@lru_cache(maxsize=4)
def _reference(acc):
    prob = _problem()
    if acc:
        return phase_plane(prob.path, JointBounds(EX3["V"], (acc, acc))).T
    return min_time_velocity(prob.path, EX3["V"]).T


def grid_resolution(point, settings):
    prob = _problem()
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
            row = _result_row(name, res, ref, b, None, t)
            row["rel_error"] = None if res.T is None else abs(res.T - ref) / ref
            return row
        rows.append(_guard(name, ref, one))
    return rows


def _grid_space(points):
    Ns = sorted({int(round(x)) for x in np.geomspace(25, 3200, points)})
    return ParameterSpace(grid={"N": Ns, "A": [0.0, 10.0]})


# ----------------------------------------------------------------- random tasks
def random_tasks(point, settings):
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
    rows = [_row("fixed-path-velocity-closed-form", ref_v, ref_v)]
    pp, t = timed(lambda: phase_plane(path, VA))
    ref_a = pp.T
    rows.append(_row("fixed-path-phase-plane", ref_a, ref_a, traj=pp.trajectory(1000),
                     bounds=VA, bc=bc, t=t))
    Ts = exam_uniform_scaling_time(path, cubic_law(), V.v)
    rows.append(_row("exam-uniform-scaling", Ts, ref_v, traj=PathTrajectory(path, cubic_law(), Ts),
                     bounds=V, bc=bc))
    bb = bang_bang_bound(prob.q_A, prob.q_B, VA)
    calls = {
        "toppra-velocity": (lambda: toppra_min_time(path, V), ref_v, V, bc),
        "toppra-vel-acc": (lambda: toppra_min_time(path, VA), ref_a, VA, bc),
        "casadi-fixed-path-vel-acc": (lambda: fixed_path_min_time(path, VA, n=200), ref_a, VA,
                                      bc),
        "casadi-free-path": (lambda: free_path_min_time(
            prob.q_A, prob.q_B, VA, fk=_fk_sym(), departure=Cone(dA, 20, 0.1),
            arrival=Cone(dB, 20, 0.1)), bb, VA,
            prob.boundary_conditions(direction_tol_deg=20)),
        "ruckig-path": (lambda: ruckig_path_timing(path, VAJ), ref_a, VAJ, bc),
        "ruckig-joint-space": (lambda: ruckig_joint_space(prob.q_A, prob.q_B, VAJ), bb, VAJ,
                               bc),
    }
    for name, (call, ref, b, bcs) in calls.items():
        def one(name=name, call=call, ref=ref, b=b, bcs=bcs):
            res, t = timed(call)
            return _result_row(name, res, ref, b, bcs, t)
        rows.append(_guard(name, ref, one))
    return rows


def _random_space(points):
    return ParameterSpace(random={"rA": (1.05, 2.95, "lin"), "thA": (-math.pi, math.pi, "lin"),
                                  "rB": (1.05, 2.95, "lin"), "thB": (-math.pi, math.pi, "lin"),
                                  "dirA": (-math.pi, math.pi, "lin"),
                                  "dirB": (-math.pi, math.pi, "lin"),
                                  "magA": (0.5, 5.0, "log"), "magB": (0.5, 5.0, "log")},
                          samples=points, seed=2024)


STUDIES = {
    "velocity-bounds": Study("velocity-bounds", _velocity_space, velocity_bounds, EXTRA, 20,
                             "V1 x V2 grid in [0.5, 5] rad/s (--points values per axis)"),
    "tangent-magnitudes": Study("tangent-magnitudes", _tangent_space, tangent_magnitudes, EXTRA,
                                10, "|dp/ds| at A in [0.5, 20], at B in [0.2, 10] "
                                "(log grid, --points per axis)"),
    "accel-bounds": Study("accel-bounds", _accel_space, accel_bounds,
                          EXTRA + ["velocity_infimum"], 13,
                          "A1 = A2 = A from 1 to 1000 rad/s^2 (log grid, --points values)"),
    "grid-resolution": Study("grid-resolution", _grid_space, grid_resolution,
                             EXTRA + ["rel_error"], 8,
                             "grid size N from 25 to 3200 (--points values), velocity-only "
                             "(A = 0) and A = 10"),
    "random-tasks": Study("random-tasks", _random_space, random_tasks, EXTRA, 40,
                          "seeded random A, B, tangent directions and magnitudes in the 2R "
                          "workspace (--points samples)"),
}
