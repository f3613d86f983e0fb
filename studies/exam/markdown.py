r"""``exam.md``: the exam's answers beside the printed ones."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from studies.exam.checks import agree, rows
from studies.exam.data import PRINTED
from studies.markdown import figure_links, fmt, md_table, num

HEADER = ["quantity", "computed (verified)", "printed in the exam", "agrees to printed digits"]

#: (section, key) -> the erratum of docs/errata.md that explains a disagreement
ERRATA = {("exercise1", "q"): "E1", ("exercise3", "s_at_min_abs_dp_ds"): "E2",
          ("exercise3", "min_abs_dp_ds"): "E2", ("exercise3", "peak_qdot2_T2"): "E3",
          ("exercise4", "qdot0"): "E4"}


def erratum(eid: str) -> str:
    r"""The agree cell of a row an erratum explains: no, with a link to it."""
    return f"**no**: erratum [{eid}](errata.md)"


def _link_errata(section: str, body: list[list[str]]) -> list[list[str]]:
    r"""Rows whose check says no get the link to their erratum."""
    for r in body:
        key = r[0].strip("`")
        if r[3].startswith("**no**"):
            eid = ERRATA.get((section, key))
            r[3] = erratum(eid) if eid else "**no** (see [the errata](errata.md))"
    return body


def dh_table(rows_, kinds: str) -> str:
    r"""The D-H table with its joint variables: theta_i = q_i (+ offset) for a revolute
    joint, d_i = q_i (+ offset) for a prismatic one; angles in rad, lengths in m."""
    def var(i, offset, unit):
        off = float(offset)
        if off == 0:
            return f"q{i}"
        return f"q{i} {'+' if off > 0 else '-'} {num(abs(off), 4)}" + (
            f" ({num(abs(off) * 180 / np.pi, 4)} deg)" if unit == "rad" else "")
    body = []
    for i, ((alpha, a, d, theta), k) in enumerate(zip(rows_, kinds), start=1):
        body.append([str(i), "revolute" if k == "R" else "prismatic",
                     f"{num(alpha, 4)}" + (f" ({num(np.degrees(alpha), 4)} deg)" if alpha
                                           else ""),
                     num(a, 4), var(i, d, "m") if k == "P" else num(d, 4),
                     var(i, theta, "rad") if k == "R" else
                     f"{num(theta, 4)}" + (f" ({num(np.degrees(theta), 4)} deg)" if theta
                                           else "")])
    return md_table(["joint i", "type", "alpha_i [rad]", "a_i [m]", "d_i [m]",
                     "theta_i [rad]"], body)


def exam_markdown(data: dict, figures: list[Path]) -> str:
    r"""The text of ``exam.md`` (links: ``errata.md`` and ``figures/`` beside it)."""
    lines = ["# Robotics 1, February 16, 2024: the exam recomputed", "",
             "Every number below is computed by the toolkit from the exam's data "
             "(`studies/exam/exam_data.json`). Where a computed value disagrees with the "
             "printed one, the computed value is verified by an independent route and the "
             "discrepancy is explained in [the errata](errata.md) (a copy of "
             "`docs/errata.md`, written beside this file).", ""]
    if "exercise1" in data:
        e = data["exercise1"]
        lines += ["## Exercise 1: stereo triangulation and PPR inverse kinematics", "",
                  md_table(HEADER, _link_errata("exercise1", rows(
                      "exercise1", e, {"A": 6, "b": 6, "c2_p": 4, "c1_p": 4, "b_p": 4,
                                       "alpha_d": 4, "q": 4}))), "",
                  f"Both camera chains give the base point {fmt(e['b_p'])} and "
                  f"{fmt(e['b_p_via_c1'])}; the PPR inverse kinematics has a unique solution: "
                  f"{fmt(e['ik_unique'])}; alpha_d = {e['alpha_d_deg']:.2f} deg.", ""]
    if "exercise2" in data:
        e = data["exercise2"]
        lines += ["## Exercise 2: cylindrical robot", "",
                  f"D-H table (joints {e['joint_kinds']}; the joint variables q1, q2, q3 "
                  "in the column they move):", "", dh_table(e["dh_table"], e["joint_kinds"]),
                  "",
                  f"T03(q) (casadi): `{e['T03_symbolic'].replace(chr(10), ' ')}`", "",
                  f"det J(q) (casadi, equal to q3 since s1^2 + c1^2 = 1): `{e['det_J']}`", "",
                  f"At q_s = {fmt(e['q_s'])}: N(J) basis {fmt(e['null_J'])}, "
                  f"N(J^T) basis {fmt(e['null_JT'])}. Interpretation (item e): a velocity "
                  "of joint 1 alone does not move P (and keeps the robot in the singularity "
                  "q3 = 0); a Cartesian force along the N(J^T) direction, horizontal and "
                  "orthogonal to the arm, needs no joint torque: the structure balances it.",
                  "",
                  f"IK of p_d = {fmt(e['p_d'])}: all solutions {fmt(e['ik_solutions'])}; "
                  f"within the limits {fmt(e['ik_limits'])}: "
                  f"{fmt(e['ik_solutions_within_limits'])}", "",
                  f"Item c: over {e['workspace_ik_count']['samples']} points sampled in the "
                  f"primary workspace under these limits, every point has "
                  + _count(e["workspace_ik_count"]) + " within the limits (q3 > 0 rules out "
                  "the second branch).", ""]
    if "exercise3" in data:
        lines += [exercise3_markdown(data["exercise3"]), ""]
    if "exercise4" in data:
        e = data["exercise4"]
        lines += ["## Exercise 4: 3R arm tracking a helix", "",
                  md_table(HEADER, _link_errata("exercise4", rows(
                      "exercise4", e, {"p0": 4, "pd0": 4, "e0": 4, "dist_lowest": 4,
                                       "dist_highest": 4, "J0": 4, "RF0": 4, "omega": 4,
                                       "gain_base_frame": 4, "qdot0": 4}))), "",
                  f"Whole helix inside the workspace: {fmt(e['workspace_ok'])} (minimum "
                  f"distance to the boundary "
                  f"{e['min_distance_to_workspace_boundary']['value']:.4f} m at s = "
                  f"{e['min_distance_to_workspace_boundary']['s']:.4f}, checked along the "
                  "whole helix).",
                  "",
                  f"Minimum distance to a singularity: "
                  f"{e['min_distance_to_singularity']['value']:.4f} m at s = "
                  f"{e['min_distance_to_singularity']['s']:.4f} "
                  f"({e['min_distance_to_singularity']['measure']}).", ""]
        if "decay_rates" in e:
            lines += [f"Closed-loop simulation ({e['simulation']['solver']}, rtol "
                      f"{e['simulation']['rtol']:g}): measured decay rates (t, n, b) "
                      f"{fmt(e['decay_rates'])} 1/s against the commanded "
                      f"{fmt(e['decay_rates_commanded'], 1)}; error norm at t = 3 s: "
                      f"{e['max_error_at_T']:.3e} m; min |det J| along the motion "
                      f"{e['min_abs_det_J']:.4f}.", "",
                      f"The exam's eq. (32) as printed gives q-dot(0) = "
                      f"{fmt(e['qdot0_printed_law'])} (the printed numbers), but its two "
                      "feedback terms have the wrong signs: the law verified by simulation "
                      f"gives {fmt(e['qdot0'])} (erratum E4).", ""]
    if figures:
        lines += ["## Figures", ""]
        lines += figure_links(figures)
    return "\n".join(lines) + "\n"


def _count(c: dict) -> str:
    lo, hi = c["min"], c["max"]
    n = f"exactly {lo}" if lo == hi else f"between {lo} and {hi}"
    return f"{n} IK solution{'' if lo == hi == 1 else 's'}"


def exercise3_markdown(e: dict) -> str:
    r"""The exercise-3 section of ``exam.md``."""
    keys = {"q_A": 4, "q_B": 4, "dq_A": 4, "dq_B": 4, "coefficients": 4, "max_abs_dq_ds": 4,
            "s_at_max": 4, "tau_star": 4, "exam_check_qdot2": 4, "T_star_exam": 4,
            "sdot_max_T_star": 4}
    body = rows("exercise3", e, keys)
    p = PRINTED["exercise3"]
    # the errata, where they apply: the printed cusp (E2) and the printed peak (E3)
    body.append(["true peak |dq2/dt| for T = 2 s (`peak_qdot_T2[1]`)",
                 fmt(e["peak_qdot_T2"][1]), f"{fmt(p['exam_check_qdot2'])} (the check at "
                 "t*, read as the peak)", erratum("E3")])
    body.append(["`min_abs_dp_ds` (min |dp/ds| [m])", fmt(e["min_abs_dp_ds"]),
                 "0 (a cusp, p'(s) = 0)", erratum("E2")])
    body.append(["`s_at_min_abs_dp_ds`", fmt(e["s_at_min_abs_dp_ds"]),
                 f"{fmt(p['s_at_min_abs_dp_ds'], 1)} (cusp with q2 = 0)", erratum("E2")])
    body.append(["peak dq2/dt at T* (`peak_qdot_T_star[1]`)", fmt(e["peak_qdot_T_star"][1]),
                 fmt(p["peak_qdot2_T_star"]),
                 agree(e["peak_qdot_T_star"][1], p["peak_qdot2_T_star"], 4)])
    acc = e["T_min_fixed_path_vel_acc"]
    lines = ["## Exercise 3: 2R rest-to-rest planning under velocity bounds", "",
             md_table(HEADER, body), "",
             f"True peaks for T = 2 s (exact root finding): |dq/dt| = "
             f"{fmt(e['peak_qdot_T2'])} rad/s at t = {fmt(e['t_peak_qdot_T2'])} s; violated: "
             f"{fmt(e['violated_T2'])}. The exam's check (product at t*) gives "
             f"{e['exam_check_qdot2']:.4f}, a lower bound of the true peak.", "",
             "| minimum time | T [s] |", "|---|---|",
             f"| exam, uniform scaling of the cubic law, eq. (23) | {e['T_star_exam']:.6f} |"]
    lines += [f"| exact uniform scaling, {k} law | {v:.6f} |"
              for k, v in e["T_min_uniform"].items()]
    lines += [f"| fixed path, velocity bounds only (closed form, infimum) | "
              f"{e['T_min_fixed_path_velocity']:.6f} |"]
    lines += [f"| fixed path, V and A = ({k}, {k}) rad/s^2 (phase plane) | {v['T']:.6f} |"
              for k, v in acc.items()]
    lines += ["", f"Note: {e['T_min_fixed_path_velocity_note']}.", "",
              f"Cartesian path: min |dp/ds| = {e['min_abs_dp_ds']:.4f} m at s = "
              f"{e['s_at_min_abs_dp_ds']:.4f} (a near-cusp, q = "
              f"{fmt(e['q_at_min_abs_dp_ds'])}); departure/arrival direction errors "
              f"{e['departure_angle_deg']:.2e} / {e['arrival_angle_deg']:.2e} deg; a straight "
              f"joint path would leave A at {e['straight_path_departure_angle_deg']:.2f} deg "
              "from the required direction (the trap of Fig. 8).", ""]
    lines += ["The exam's analytical solution is compared with toppra, ruckig and casadi "
              "minimum-time methods, all judged by the same verifier, in "
              "[compare.md](compare.md) (written by `python -m studies compare` into the "
              "same output folder).", ""]
    return "\n".join(lines)
