r"""The exam report: every answer of the exam computed by the library.

``python -m studies exam [--out DIR]`` writes ``DIR/exam.json``, ``DIR/exam.md``
and ``DIR/figures/*.png``.  Each ``exerciseN()`` function returns the JSON
section of that exercise; nothing here is typed in except the problem data of
:mod:`studies.exam.data`.
"""

from __future__ import annotations

import numpy as np

from kinematics import (
    JointLimits,
    PlanarCamera,
    ik_cylindrical,
    ik_ppr,
    left_null_space,
    null_space,
    pointing_angle,
    triangulate,
)
from kinematics.numeric import minimize_along
from kinematics.robots import (
    cylindrical,
    spatial_3r,
    spatial_3r_jacobian,
    spatial_3r_singular_distance,
)
from kinematics.workspace import sample_workspace, spatial_3r_workspace
from studies.exam.data import EX1, EX2, EX4, exam_helix


def exercise1() -> dict:
    r"""Stereo triangulation (eq. (2)-(8)) and PPR inverse kinematics."""
    d = EX1
    cam1 = PlanarCamera((d["L"], d["H"]), d["alpha1"], d["f1"])
    cam2 = PlanarCamera((d["L"], -d["H"]), d["alpha2"], d["f2"])
    tri = triangulate(cam1, d["d1"], cam2, d["d2"])
    # "points toward the origin of the camera frame in C2": the direction
    # from P to that origin, computed in the base frame.
    alpha_d = pointing_angle(tri.b_p, cam2.position)
    sol = ik_ppr([*tri.b_p, alpha_d], d["ell"])
    return {"A": tri.A, "b": tri.b, "c2_p": tri.c2_p, "c1_p": tri.c1_p, "b_p": tri.b_p,
            "b_p_via_c1": cam1.to_base(tri.c1_p), "alpha_d": alpha_d,
            "alpha_d_deg": np.degrees(alpha_d), "q": sol[0].as_array(),
            "ik_unique": len(sol) == 1}


def exercise2() -> dict:
    r"""Cylindrical robot: D-H table, symbolic FK, IK, Jacobian null spaces."""
    robot = cylindrical()
    sym = robot.symbolic_strings()
    q_s = np.array(EX2["q_s"])
    Js = robot.position_jacobian(q_s)
    lim = JointLimits(*zip(*EX2["limits"]))
    sols = ik_cylindrical(EX2["p_d"], lim)
    # item c: how many IK solutions comply with the limits, over the primary workspace
    pts = sample_workspace(robot.position, lim, 2000, seed=7)
    counts = [len(ik_cylindrical(p, lim).within_limits()) for p in pts]
    return {"dh_table": robot.rows(), "joint_kinds": robot.kinds,
            "T03_symbolic": sym["T0n"], "det_J": sym["det_J"],
            "q_s": q_s, "J_s": Js, "null_J": null_space(Js), "null_JT": left_null_space(Js),
            "p_d": EX2["p_d"], "ik_solutions": sols.as_array(),
            "ik_solutions_within_limits": [s.q for s in sols.within_limits()],
            "ik_limits": EX2["limits"],
            "workspace_ik_count": {"samples": len(counts), "min": min(counts),
                                   "max": max(counts)}}


def exercise4() -> dict:
    r"""3R arm on a helix, items a-b: workspace, singularities, initial error."""
    d = EX4
    robot = spatial_3r(d["d1"], d["a2"], d["a3"])
    helix = exam_helix()
    shell = spatial_3r_workspace(d["d1"], d["a2"], d["a3"])
    s_end = helix.s_range[1]
    dist_ws, s_ws = minimize_along(lambda s: shell.distance_to_boundary(helix(s)), 0, s_end,
                                   n=30001)
    dist_sing, s_sing = minimize_along(
        lambda s: spatial_3r_singular_distance(helix(s), d["d1"], d["a2"], d["a3"]),
        0, s_end, n=30001)
    q0 = np.array(d["q0"])
    p0 = robot.position(q0)
    pd0 = helix(0.0)
    C = np.array(shell.center)
    return {"p0": p0, "pd0": pd0, "e0": pd0 - p0,
            "on_trajectory_at_t0": bool(np.linalg.norm(pd0 - p0) < 1e-9),
            "workspace_ok": bool(dist_ws > 0),
            "min_distance_to_workspace_boundary": {"value": dist_ws, "s": s_ws},
            "dist_lowest": np.linalg.norm(helix(0.0) - C),
            "dist_highest": np.linalg.norm(helix(s_end) - C),
            "min_distance_to_singularity": {
                "value": dist_sing, "s": s_sing,
                "measure": "Cartesian distance [m] from the helix to the singular set "
                           "(outer sphere |p-C| = a2+a3, inner sphere |p-C| = |a2-a3|, "
                           "joint-1 axis px = py = 0)"},
            "J0": spatial_3r_jacobian(q0, d["a2"], d["a3"])}
