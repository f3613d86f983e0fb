r"""Exercise 3 of the exam: joint path, timing law, feasibility, minimum times."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kinematics.robots import planar_2r_det
from planning.bounds import JointBounds
from planning.cartesian import CartesianImage, angle_between, singular_points
from planning.feasibility import peak_report
from planning.paths import straight_path
from planning.references.phase_plane import phase_plane
from planning.references.uniform_scaling import min_uniform_time
from planning.references.velocity import min_time_velocity
from planning.timing import LAWS, cubic_law
from planning.trajectory import PathTrajectory
from studies.exam.data import EX3
from studies.exam.scaling import exam_uniform_scaling_time, exam_velocity_check
from studies.exam.tangent import TangentProblem, tangent_problem


@dataclass(frozen=True)
class Exercise3:
    r"""``json``: the ``exercise3`` section of ``exam.json``; the rest: what the
    figures draw (computed once, here)."""

    json: dict
    problem: TangentProblem
    V: np.ndarray
    straight: PathTrajectory          # Fig. 7: straight joint path, T = 2 s
    straight_image: CartesianImage    # Fig. 8
    trajectories: dict                # {"T = 2 s": ..., "T* (eq. 23)": ...}: the cubic law
    velocity_reference: object        # min_time_velocity result (velocity limit curve)
    phase_plane: dict                 # accel case key -> phase_plane result


def exercise3() -> Exercise3:
    r"""Every answer of exercise 3 and the objects behind its figures."""
    prob = tangent_problem()
    path, law = prob.path, cubic_law()
    V = JointBounds(EX3["V"])
    m, where = path.max_abs_derivative(1)
    limiting = int(np.argmax(m / V.v))
    check = exam_velocity_check(path, law, EX3["T"], limiting)
    rep2 = peak_report(PathTrajectory(path, law, EX3["T"]), V)
    T_star = exam_uniform_scaling_time(path, law, V.v)
    rep_star = peak_report(PathTrajectory(path, law, T_star), V)
    uniform = {name: min_uniform_time(path, LAWS[name](), V).T for name in LAWS}
    vel = min_time_velocity(path, V.v)
    acc, pps = {}, {}
    for key, A in EX3["accel_cases"].items():
        r = pps[key] = phase_plane(path, JointBounds(V.v, A))
        acc[key] = {"T": r.T, "status": r.status, "switching_points": list(r.switching_points)}
    img = prob.image
    vmin, smin = img.min_speed()
    sing = singular_points(path, lambda q: planar_2r_det(q, prob.l1, prob.l2))
    # the trap of Fig. 8: a straight joint path leaves A in the opposite direction
    straight_q = straight_path(prob.q_A, prob.q_B)
    straight = CartesianImage(straight_q, prob.fk, prob.jacobian)
    js = {
        "q_A": prob.q_A, "q_B": prob.q_B, "dq_A": prob.dq_A, "dq_B": prob.dq_B,
        "coefficients": path.coefficients,
        "max_abs_dq_ds": m, "s_at_max": where, "s_star": check.s_star,
        "limiting_joint": limiting + 1,
        "tau_star": check.tau_star, "t_star": check.t_star,
        "exam_check_qdot2": check.qdot_at_t_star,
        "peak_qdot_T2": [p.value for p in rep2.peaks[1]],
        "t_peak_qdot_T2": [p.t for p in rep2.peaks[1]],
        "violated_T2": list(rep2.violated[1]),
        "T_star_exam": T_star, "sdot_max_T_star": law.max_speed() / T_star,
        "peak_qdot_T_star": [p.value for p in rep_star.peaks[1]],
        "T_min_uniform": uniform,
        "T_min_fixed_path_velocity": vel.T,
        "T_min_fixed_path_velocity_note": vel.note,
        "T_min_fixed_path_vel_acc": acc,
        "min_abs_dp_ds": vmin, "s_at_min_abs_dp_ds": smin, "q_at_min_abs_dp_ds": path(smin),
        "singular_points_s": sing, "abs_dp_ds_at_singular_points": [img.speed(x) for x in sing],
        "departure_angle_deg": np.degrees(angle_between(img.direction("start"), prob.dp_A)),
        "arrival_angle_deg": np.degrees(angle_between(img.direction("end"), prob.dp_B)),
        "straight_path_departure_angle_deg": np.degrees(
            angle_between(straight.direction("start"), prob.dp_A)),
    }
    trajs = {"T = 2 s": PathTrajectory(path, law, EX3["T"]),
             "T* (eq. 23)": PathTrajectory(path, law, T_star)}
    return Exercise3(js, prob, V.v, PathTrajectory(straight_q, law, EX3["T"]), straight,
                     trajs, vel, pps)
