r"""The second comparison problem: a UR5 through 5 waypoints, every fixed-path method.

The path is the C^2 cubic spline (not-a-knot, chord-length knots) through five
joint configurations of a UR5 (published standard D-H parameters, see
:func:`kinematics.arms.ur5`), at rest at the first and the last.  Bounds: the
datasheet's joint speed, 180 deg/s for every joint; the datasheet gives no joint
accelerations, so the study uses the values below (stated in the output).

Rows: the reference (exact phase plane), the velocity closed form, uniform
scaling with each law, toppra and casadi (default output repaired, and ``-raw``),
``toppra-direct`` (toppra used as its documentation shows: its own
``SplineInterpolator`` on the same waypoints and knots, default gridpoints),
ruckig along the path, and, when the bounds include jerk, ``fixed-path-jerk``.
"""

from __future__ import annotations

import time

import numpy as np

from kinematics.arms import ur5
from planning.bounds import JointBounds
from planning.results import MinTimeResult, Status
from planning.retime import retime
from planning.trajectory import FunctionTrajectory
from planning.verify import BoundaryConditions, verify
from planning.waypoints import waypoint_path
from studies.compare.methods import piecewise_note
from studies.io import timed

PROBLEM = "ur5-waypoints"
#: Five UR5 configurations [rad]: a pick-and-place sweep over the table.
WAYPOINTS = np.array([
    [0.0, -1.5708, 1.5708, -1.5708, -1.5708, 0.0],
    [0.6, -1.2, 1.3, -1.7, -1.5708, 0.3],
    [1.2, -0.9, 1.0, -1.6, -1.3, 0.8],
    [1.8, -1.3, 1.6, -1.9, -1.5708, 1.2],
    [2.4, -1.8, 2.1, -1.8, -1.5708, 1.5708],
])
#: UR5 datasheet: 180 deg/s on every joint.
VELOCITY = (np.pi,) * 6
#: Not on the datasheet: the study's choice (shoulder/elbow slower than the wrist).
ACCELERATION = (8.0, 8.0, 8.0, 15.0, 15.0, 15.0)
JERK = (80.0, 80.0, 80.0, 150.0, 150.0, 150.0)
#: Grid of toppra and casadi here: 200 Chebyshev intervals (+2.3e-3 over the reference)
#: keep toppra under 50 ms and casadi under 500 ms (CPU, 2 cores); their default adaptive
#: grid of 2500 intervals gives +2.1e-4 in about 0.5 s and 5 s.
SOLVER_OPTIONS = {"toppra": {"n": 200}, "casadi": {"n": 200}}
P_VA = "UR5 spline V+A"
P_VAJ = "UR5 spline V+A+J"
P_V = "UR5 spline V"


def ur5_problem():
    r"""``(path, robot, bounds_V, bounds_VA, bounds_VAJ, boundary_conditions)``."""
    path = waypoint_path(WAYPOINTS)
    robot = ur5()
    bc = BoundaryConditions(tuple(WAYPOINTS[0]), tuple(WAYPOINTS[-1]), rest=True)
    return (path, robot, JointBounds(VELOCITY), JointBounds(VELOCITY, ACCELERATION),
            JointBounds(VELOCITY, ACCELERATION, JERK), bc)


def toppra_direct(bounds: JointBounds) -> MinTimeResult:
    r"""toppra as its documentation uses it: ``SplineInterpolator`` on the waypoints and the
    same knots, default gridpoints, ``ParametrizeConstAccel``."""
    import toppra
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    knots = np.array(waypoint_path(WAYPOINTS).breakpoints)
    t0 = time.perf_counter()
    path = toppra.SplineInterpolator(knots, WAYPOINTS)
    v, a = bounds.v, bounds.a
    cons = [constraint.JointVelocityConstraint(np.stack([-v, v], axis=1)),
            constraint.JointAccelerationConstraint(np.stack([-a, a], axis=1))]
    inst = algo.TOPPRA(cons, path, parametrizer="ParametrizeConstAccel")
    traj = inst.compute_trajectory()
    dt = time.perf_counter() - t0
    if traj is None:
        return MinTimeResult("toppra-direct", Status.FAILED, None, None, dt, None,
                             "toppra returned no trajectory")
    T = float(traj.duration)
    # toppra's own time grid: sddot is constant between these times (its breakpoints)
    knots = tuple(float(x) for x in getattr(traj, "_ts", ())[1:-1])
    ft = FunctionTrajectory(lambda t, o: traj(np.atleast_1d(t), o).reshape(np.shape(t) + (6,)),
                            T, 6, 2, knots)
    return MinTimeResult("toppra-direct", Status.SUCCESS, T, ft, dt, None,
                         "toppra.SplineInterpolator + TOPPRA defaults")


def _row(method: str, res: MinTimeResult | None, T, ref: float, problem: str, bounds, bc,
         t: float | None, note: str = "") -> tuple[dict, object]:
    traj = None if res is None else res.trajectory
    row = {"method": method, "path": "UR5 cubic spline through 5 waypoints",
           "timing": "" if res is None else res.message, "problem": problem, "T": T,
           "reference": ref, "ratio_to_reference": None if T is None else T / ref,
           "solve_time_s": t, "note": note,
           "status": "optimal" if res is None else res.status.value,
           "message": "" if res is None else res.message}
    if traj is None:
        row.update(verified=None, feasible=None, worst_violation=None, tangents_honoured=None,
                   peak_qdot_over_V=None, peak_qddot_over_A=None, peak_jerk_over_J=None)
        return row, None
    rep = verify(traj, bounds, bc)
    row.update(verified=rep.feasible and rep.positions_ok, feasible=rep.feasible,
               worst_violation=rep.max_violation, tangents_honoured=None,
               peak_qdot_over_V=rep.ratios["velocity"],
               peak_qddot_over_A=rep.ratios.get("acceleration"),
               peak_jerk_over_J=rep.ratios.get("jerk"), reasons=list(rep.reasons))
    return row, traj


def run_ur5(repeats: int = 3, jerk: bool = True):
    r"""Every fixed-path method on the UR5 problem: ``(json, trajectories)``."""
    path, robot, V, VA, VAJ, bc = ur5_problem()
    rows, trajs = [], {}

    def add(method, res, ref, problem, bounds, t, note="", T=None):
        T = (None if res is None else res.T) if T is None else T
        row, traj = _row(method, res, T, ref, problem, bounds, bc, t, note)
        rows.append(row)
        if traj is not None:
            trajs[method] = (traj, None)

    ref, t_ref = timed(lambda: retime(path, VA, "reference"), repeats)
    vel, t_vel = timed(lambda: retime(path, V, "reference"), repeats)
    refs = {P_V: vel.T, P_VA: ref.T}
    add("fixed-path-phase-plane", ref, ref.T, P_VA, VA, t_ref, "reference (exact phase plane)")
    add("fixed-path-velocity-closed-form", None, vel.T, P_V, V, t_vel,
        "infimum: needs velocity jumps at the rest-to-rest ends (no trajectory)", T=vel.T)
    for law in ("cubic", "quintic", "trapezoidal"):
        r, t = timed(lambda law=law: retime(path, VA, f"uniform-{law}"), repeats)
        add(f"uniform-scaling-{law}", r, ref.T, P_VA, VA, t)
    for name, method in (("toppra-vel-acc", "toppra"), ("casadi-fixed-path-vel-acc", "casadi")):
        r, t = timed(lambda m=method: retime(path, VA, m, **SOLVER_OPTIONS[m]), repeats)
        add(name, r, ref.T, P_VA, VA, t, f"repaired between grid points; "
            f"{r.details.get('n') if r.details else '?'} Chebyshev intervals (the toolkit's "
            "default adaptive grid of 2500 is ~10x more accurate and slower)")
        raw = r.details.get("raw") if r.details else None
        if raw is not None:
            add(name + "-raw", raw, ref.T, P_VA, VA, t, "unrepaired output")
    r, t = timed(lambda: toppra_direct(VA), repeats)
    add("toppra-direct", r, ref.T, P_VA, VA, t,
        "toppra used as documented: SplineInterpolator on the same waypoints and knots")
    r, t = timed(lambda: retime(path, VAJ, "ruckig"), repeats)
    add("ruckig-path", r, ref.T, P_VAJ, VAJ, t,
        "ratio to the V+A reference, a lower bound of any jerk-limited motion")
    if jerk:
        rj, t = timed(lambda: retime(path, VAJ, "reference"), 1)
        add("fixed-path-jerk", rj, ref.T, P_VAJ, VAJ, t,
            "jerk-limited optimum along the path; ratio to the V+A reference")
        r, t = timed(lambda: retime(path, VAJ, "ruckig", reference=rj), 1)
        add("ruckig-path-piecewise", r, ref.T, P_VAJ, VAJ, t, piecewise_note(r, rj))
    positions = robot.position(path(np.linspace(*path.s_range, 201)))
    data = {"problem": PROBLEM, "rows": rows, "velocity": list(V.v), "accel": list(VA.a),
            "jerk": list(VAJ.j), "references": refs, "waypoints": WAYPOINTS.tolist(),
            "knots": list(path.breakpoints),
            "cartesian_path_length_m": float(np.sum(np.linalg.norm(np.diff(positions, axis=0),
                                                                   axis=1))),
            "bounds_source": "velocity: UR5 datasheet (180 deg/s); acceleration and jerk: "
                             "the study's choice (the datasheet gives none)"}
    return data, trajs


#: the methods drawn in the UR5 figure (one per family)
KEY_METHODS = ("fixed-path-phase-plane", "toppra-vel-acc", "casadi-fixed-path-vel-acc",
               "toppra-direct", "fixed-path-jerk", "ruckig-path")


def ur5_figures(data: dict, trajs: dict, out) -> list:
    r"""Joint speeds over their bounds against time for one method per family (one panel
    per joint, shared axes), and the end-effector path in the base frame."""
    from studies.palette import method_color
    from studies.plotting import plt, save

    V = np.asarray(data["velocity"])
    fig, axes = plt.subplots(2, 3, figsize=(10, 5.2), sharex=True, sharey=True)
    for m in KEY_METHODS:
        if m not in trajs:
            continue
        traj = trajs[m][0]
        t = np.linspace(0, traj.duration, 600)
        qd = traj(t, 1) / V
        for j, ax in enumerate(axes.flat):
            ax.plot(t, qd[:, j], color=method_color(m), lw=1.3,
                    ls="--" if m == "toppra-direct" else "-", label=m if j == 0 else None)
    for j, ax in enumerate(axes.flat):
        ax.axhline(1, color="#555555", ls=":", lw=0.9)
        ax.axhline(-1, color="#555555", ls=":", lw=0.9)
        ax.set_title(f"joint {j + 1}")
        if j >= 3:
            ax.set_xlabel("time t [s]")
        if j % 3 == 0:
            ax.set_ylabel("joint speed / bound [-]")
    fig.legend(loc="lower center", ncol=3, fontsize=8.5)
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    figs = [save(fig, out / "compare_ur5_joint_speeds.png", tight=False,
                 caption="UR5 through 5 waypoints: each joint's speed over its bound (dotted "
                         "lines: the bound) for one method per family, on one time axis. "
                         "Where no curve reaches the bound, joint accelerations limit the "
                         "motion (the speed ramps are straight lines); a curve that ends "
                         "earlier arrives earlier, and the fixed-path methods coincide.")]
    path, robot, *_ = ur5_problem()
    s = np.linspace(*path.s_range, 400)
    p = robot.position(path(s))
    w = robot.position(WAYPOINTS)
    fig, ax = plt.subplots(1, 2, figsize=(9, 3.8))
    for k, (i, j, lab) in enumerate(((0, 1, "x-y (top view)"), (0, 2, "x-z (side view)"))):
        ax[k].plot(p[:, i], p[:, j], color="#0072B2", label="end-effector path")
        ax[k].plot(w[:, i], w[:, j], "o", color="#D55E00", label="waypoints")
        ax[k].set_xlabel("xyz"[i] + " [m]")
        ax[k].set_ylabel("xyz"[j] + " [m]")
        ax[k].set_title(lab)
        ax[k].set_aspect("equal", adjustable="datalim")
    ax[0].legend()
    figs.append(save(fig, out / "compare_ur5_cartesian.png",
                     caption="The UR5's end-effector along the joint spline (forward "
                             "kinematics of the published D-H parameters), through the five "
                             "waypoints: the Cartesian check of the path."))
    return figs


def ur5_markdown(data: dict, figs: list) -> str:
    r"""The text of ``compare-ur5-waypoints.md``."""
    from studies.markdown import figure_links, md_table, num

    head = ["method", "T [s]", "ratio to its reference", "reference", "verified",
            "worst violation", "solve time [ms]", "note"]
    rows = []
    for r in data["rows"]:
        rows.append([r["method"], num(r["T"], 6), num(r["ratio_to_reference"], 6),
                     r["problem"],
                     "n/a" if r["verified"] is None else ("yes" if r["verified"] else "**no**"),
                     num(r["worst_violation"], 2),
                     num(None if r["solve_time_s"] is None else 1e3 * r["solve_time_s"], 3),
                     r["note"] or "; ".join(r.get("reasons") or [])])
    lines = ["# Minimum-time methods on a UR5 through 5 waypoints", "",
             f"Path: the C^2 cubic spline (not-a-knot, chord-length knots) through "
             f"{len(data['waypoints'])} UR5 configurations, at rest at both ends; end-effector "
             f"path length {num(data['cartesian_path_length_m'])} m. Bounds: V = "
             f"{num(data['velocity'])} rad/s, A = {num(data['accel'])} rad/s^2, J = "
             f"{num(data['jerk'])} rad/s^3 ({data['bounds_source']}). Every trajectory is "
             "judged by the same verifier; `T` is compared with the exact reference of the "
             "problem the method solves.", "",
             "References: " + "; ".join(f"{k}: {num(v, 7)} s"
                                        for k, v in data["references"].items()), "",
             md_table(head, rows), ""]
    lines += figure_links(figs)
    return "\n".join(lines) + "\n"
