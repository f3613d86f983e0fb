r"""``python -m studies compare``: every minimum-time method on exercise 3, verified.

One row per method; every trajectory is judged by :func:`planning.verify.verify`
against the bounds of the problem it solves, and its ``T`` is compared with
the exact reference for that problem:

* fixed path, velocity bounds only: the closed-form infimum;
* fixed path, velocity and acceleration bounds: the phase-plane reference;
* free path (any path from q_A to q_B at rest): the bang-bang lower bound
  (which ignores the tangents, so it is only a bound);
* jerk-limited rows: the velocity-acceleration reference (a lower bound).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from kinematics.robots import planar_2r
from planning.bounds import JointBounds
from planning.grids import gridpoints
from planning.references.bang_bang import bang_bang_bound
from planning.references.phase_plane import phase_plane
from planning.references.uniform_scaling import min_uniform_time, scale_to_bounds
from planning.references.velocity import min_time_velocity
from planning.results import MinTimeResult
from planning.solvers.casadi_fixed_path import fixed_path_min_time
from planning.solvers.casadi_free_path import Cone, free_path_min_time
from planning.solvers.ruckig_adapter import ruckig_joint_space, ruckig_path_timing
from planning.solvers.toppra_adapter import toppra_min_time
from planning.timing import LAWS, cubic_law
from planning.trajectory import PathTrajectory
from planning.verify import verify
from studies.exam.data import EX3
from studies.exam.scaling import exam_uniform_scaling_time
from studies.exam.tangent import tangent_problem
from studies.io import timed

DEFAULT_ACCEL = (10.0, 10.0)
DEFAULT_JERK = (100.0, 100.0)
DEFAULT_CONE = (20.0, 0.10)            # half-angle [deg], fraction of the motion
CONE_SETTINGS = ((30.0, 0.10), (10.0, 0.10), (20.0, 0.05), (20.0, 0.20))


def scaled_to_bounds(result: MinTimeResult, bounds: JointBounds, report) -> MinTimeResult:
    r"""The result's trajectory uniformly slowed down until the verifier passes."""
    sc, k = scale_to_bounds(result.trajectory, report)
    return MinTimeResult(result.method + "-scaled", result.status, sc.duration, sc,
                         result.solve_time_s, result.iterations,
                         result.message + f"; uniformly time-scaled by {k:.6f} to pass the "
                         "verifier", {**result.details, "scale": k})


def run_comparison(accel=DEFAULT_ACCEL, jerk=DEFAULT_JERK, repeats: int = 5,
                   cones=CONE_SETTINGS, prob=None) -> dict:
    r"""All rows of ``compare.json`` (plain data) plus the trajectories for the figures."""
    prob = tangent_problem() if prob is None else prob
    V = JointBounds(EX3["V"])
    VA = JointBounds(EX3["V"], accel)
    VAJ = JointBounds(EX3["V"], accel, jerk)
    path = prob.path
    bc = prob.boundary_conditions()
    bc_cone = prob.boundary_conditions(direction_tol_deg=DEFAULT_CONE[0])
    table = planar_2r(prob.l1, prob.l2)

    def fk_sym(q):
        return table.fk_symbolic(q)[0][:2, 3]

    T_vel = min_time_velocity(path, V.v)
    pp, t_pp = timed(lambda: phase_plane(path, VA), max(1, repeats // 2))
    refs = {"fixed-path V": T_vel.T, "fixed-path V+A": pp.T,
            "free path V+A (lower bound)": bang_bang_bound(prob.q_A, prob.q_B, VA),
            "V+A+J (lower bound: fixed-path V+A)": pp.T}
    rows, trajs = [], {}

    def add(method, path_kind, timing_kind, result, problem, bounds, *, bcs=bc, note="",
            solve_time=None, traj=None, profile=None):
        T = result if isinstance(result, float) else result.T
        traj = traj if traj is not None else (None if isinstance(result, float)
                                              else result.trajectory)
        row = {"method": method, "path": path_kind, "timing": timing_kind,
               "problem": problem, "T": T, "reference": refs[problem],
               "ratio_to_reference": None if T is None else T / refs[problem],
               "solve_time_s": solve_time, "note": note,
               "status": "optimal" if isinstance(result, float) else result.status.value,
               "message": "" if isinstance(result, float) else result.message}
        if traj is not None:
            rep = verify(traj, bounds, bcs)
            full = verify(traj, VAJ if traj.max_order >= 3 else VA)
            row.update(verified=rep.feasible and rep.positions_ok, feasible=rep.feasible,
                       worst_violation=rep.max_violation,
                       tangents_honoured=bool(rep.directions_ok),
                       departure_angle_deg=rep.boundary["departure_direction_deg"][0],
                       arrival_angle_deg=rep.boundary["arrival_direction_deg"][0],
                       peak_qdot_over_V=full.ratios["velocity"],
                       peak_qddot_over_A=full.ratios.get("acceleration"),
                       peak_jerk_over_J=full.ratios.get("jerk"))
            trajs[method] = (traj, profile)
        else:
            row.update(verified=None, feasible=None, worst_violation=None,
                       tangents_honoured=None, peak_qdot_over_V=None, peak_qddot_over_A=None,
                       peak_jerk_over_J=None)
        rows.append(row)
        return row

    law = cubic_law()
    Ts, t = timed(lambda: exam_uniform_scaling_time(path, law, V.v), repeats)
    tr = PathTrajectory(path, law, Ts)
    add("exam-uniform-scaling", "exam cubic (tangents)", "cubic law, eq. (23) T*", Ts,
        "fixed-path V", V, solve_time=t, traj=tr, profile=_law_profile(law, Ts))
    for name in ("cubic", "quintic", "trapezoidal"):
        lw = LAWS[name]()
        r, t = timed(lambda lw=lw: min_uniform_time(path, lw, V), repeats)
        add(f"uniform-scaling-{name}", "exam cubic (tangents)",
            f"{lw.name} law, exact minimum uniform T", r.T, "fixed-path V", V, solve_time=t,
            traj=PathTrajectory(path, lw, r.T), profile=_law_profile(lw, r.T))
    _, t = timed(lambda: min_time_velocity(path, V.v), repeats)
    add("fixed-path-velocity-closed-form", "exam cubic (tangents)",
        "sdot = velocity limit curve", T_vel.T, "fixed-path V", V, solve_time=t,
        note="infimum: needs velocity jumps at the rest-to-rest ends (no trajectory)")
    s_fine = gridpoints(2000, "chebyshev")
    add("fixed-path-phase-plane", "exam cubic (tangents)", "phase-plane optimum", pp.T,
        "fixed-path V+A", VA, solve_time=t_pp, traj=pp.trajectory(),
        note="reference (its own trajectory verified: t(s) integrated, s(t) Hermite)",
        profile=(s_fine, pp.profile(s_fine)))
    for b, key in ((V, "fixed-path V"), (VA, "fixed-path V+A")):
        r, t = timed(lambda b=b: toppra_min_time(path, b), repeats)
        note = "rest-to-rest with velocity-only bounds: sdot jumps over the first interval" \
            if b is V else ""
        row = add(r.method, "exam cubic (tangents)", "TOPP-RA", r, key, b, solve_time=t,
                  note=note, profile=(r.trajectory and _toppra_profile(r)))
        if r.ok and not row["feasible"]:
            rep = verify(r.trajectory, b, bc)
            sc = scaled_to_bounds(r, b, rep)
            add(sc.method, "exam cubic (tangents)", "TOPP-RA, time-scaled", sc, key, b,
                solve_time=t, note="toppra output slowed down to pass the verifier")
    r, t = timed(lambda: toppra_min_time(path, VA, n=800, extrapolate=True), repeats)
    if r.ok and "T_extrapolated" in r.details:
        add("toppra-vel-acc-richardson", "exam cubic (tangents)", "TOPP-RA, 800 and 400 "
            "intervals, Richardson", r.details["T_extrapolated"], "fixed-path V+A", VA,
            solve_time=t, note="an estimate of the optimum from two toppra solves "
                               "(2 T_800 - T_400): a number, not a trajectory")
    for b, key in ((V, "fixed-path V"), (VA, "fixed-path V+A")):
        r, t = timed(lambda b=b: fixed_path_min_time(path, b), repeats)
        add(r.method, "exam cubic (tangents)", "Verscheure NLP (IPOPT)", r, key, b,
            solve_time=t, profile=(r.trajectory.s, r.trajectory.sdot) if r.ok else None,
            note="acceleration constraints at interval midpoints" if b is VA else "")
    r, t = timed(lambda: fixed_path_min_time(path, VA, acc_at="ends"), repeats)
    r = MinTimeResult(r.method + "-ends", r.status, r.T, r.trajectory, r.solve_time_s,
                      r.iterations, r.message, r.details)
    add(r.method, "exam cubic (tangents)", "Verscheure NLP (IPOPT)", r, "fixed-path V+A", VA,
        solve_time=t, note="acceleration constraints at both interval ends (conservative)",
        profile=(r.trajectory.s, r.trajectory.sdot) if r.ok else None)
    # free path: default cone, then a few cone settings (warm-started)
    init = PathTrajectory(path, cubic_law(), min_uniform_time(path, cubic_law(), VA).T)

    def free(ang, frac, bounds=VA, warm=None):
        return free_path_min_time(prob.q_A, prob.q_B, bounds, fk=fk_sym,
                                  departure=Cone(prob.dp_A, ang, frac),
                                  arrival=Cone(prob.dp_B, ang, frac), initial=init, warm=warm)

    r0, t = timed(lambda: free(*DEFAULT_CONE), max(1, repeats // 2))
    add("casadi-free-path", "free (joint-space NLP)",
        f"multiple shooting, cone {DEFAULT_CONE[0]:g} deg over {100 * DEFAULT_CONE[1]:g} %",
        r0, "free path V+A (lower bound)", VA, bcs=bc_cone, solve_time=t,
        note="tangents enforced as cones over a finite arc; direction tolerance = cone "
             "half-angle")
    cone_rows = []
    for ang, frac in cones:
        r, t = timed(lambda a=ang, f=frac: free(a, f, warm=r0), 1)
        bcs = prob.boundary_conditions(direction_tol_deg=ang)
        cone_rows.append(add(f"casadi-free-path[{ang:g}deg,{100 * frac:g}%]",
                             "free (joint-space NLP)", "multiple shooting (warm start)", r,
                             "free path V+A (lower bound)", VA, bcs=bcs, solve_time=t))
    rj, t = timed(lambda: free(*DEFAULT_CONE, bounds=VAJ), 1)
    add("casadi-free-path-jerk", "free (joint-space NLP)", "multiple shooting, jerk bounds",
        rj, "V+A+J (lower bound: fixed-path V+A)", VAJ, bcs=bc_cone, solve_time=t,
        note="velocity bounded at nodes and interval midpoints")
    r, t = timed(lambda: ruckig_path_timing(path, VAJ), repeats)
    add("ruckig-path", "exam cubic (tangents)", "ruckig jerk-limited s(t)", r,
        "V+A+J (lower bound: fixed-path V+A)", VAJ, solve_time=t,
        note="path limits derived from the joint bounds (provably feasible, conservative)")
    r, t = timed(lambda: ruckig_joint_space(prob.q_A, prob.q_B, VAJ), repeats)
    add("ruckig-joint-space", "STRAIGHT joint path (ignores tangents)",
        "ruckig, phase synchronisation", r, "V+A+J (lower bound: fixed-path V+A)", VAJ,
        solve_time=t, note="straight joint path: ignores the Cartesian tangents")
    bb = refs["free path V+A (lower bound)"]
    add("bang-bang-bound", "none (per-joint bound)", "bang-coast-bang per joint", bb,
        "free path V+A (lower bound)", VA, solve_time=None,
        note="lower bound of any rest-to-rest motion; ignores tangents (no trajectory)")
    return {"rows": rows, "velocity": list(V.v), "accel": list(VA.a), "jerk": list(VAJ.j),
            "references": refs, "cone_default": {"half_angle_deg": DEFAULT_CONE[0],
                                                "fraction": DEFAULT_CONE[1]},
            "_trajectories": trajs}


def _law_profile(law, T):
    tau = np.linspace(0, 1, 801)
    return law(tau), law(tau, 1) / T


def _toppra_profile(r):
    return (r.details["gridpoints"], r.details["sdot"]) if "sdot" in r.details else None


COLUMNS = ["method", "path", "timing", "T", "ratio_to_reference", "problem", "verified",
           "worst_violation", "tangents_honoured", "peak_qdot_over_V", "peak_qddot_over_A",
           "solve_time_s", "note"]


def _cell(v):
    if v is None:
        return "n/a"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, list):
        return "/".join(f"{x:.4f}" for x in v)
    return str(v)


def write_outputs(data: dict, out: Path, figures: bool = True) -> list[Path]:
    r"""``compare.json``, ``compare.csv``, ``compare.md`` and the figures."""
    import csv

    from studies.io import md_table, write_json

    out.mkdir(parents=True, exist_ok=True)
    plain = {k: v for k, v in data.items() if not k.startswith("_")}
    files = [write_json(out / "compare.json", plain)]
    with open(out / "compare.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(COLUMNS)
        for r in data["rows"]:
            w.writerow([_cell(r.get(c)) for c in COLUMNS])
    files.append(out / "compare.csv")
    figs = []
    if figures:
        from studies.compare.figures import compare_figures
        figs = compare_figures(data, out / "figures")
    lines = ["# Minimum-time methods on exercise 3", "",
             f"Bounds: V = {data['velocity']} rad/s, A = {data['accel']} rad/s^2, "
             f"J = {data['jerk']} rad/s^3. Every trajectory is judged by the same verifier "
             "(exact peak search plus dense sampling, tolerance 1e-6 relative); `T` is "
             "compared with the exact reference of the problem the method solves.", "",
             "References: " + "; ".join(f"{k}: {v:.6f} s"
                                        for k, v in data["references"].items()), "",
             md_table([c.replace("_", " ") for c in COLUMNS],
                      [[_cell(r.get(c)) for c in COLUMNS] for r in data["rows"]]), ""]
    lines += [f"![{f.stem}](figures/{f.name})" for f in figs]
    (out / "compare.md").write_text("\n".join(lines) + "\n")
    files.append(out / "compare.md")
    return files + figs
