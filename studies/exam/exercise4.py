r"""Exercise 4 of the exam: 3R arm on a helix.

Items a-b (workspace, singularities, initial error) and items c-d (the Frenet-frame
tracking law, verified by closed-loop simulation).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kinematics.numeric import minimize_along
from kinematics.robots import spatial_3r, spatial_3r_jacobian, spatial_3r_singular_distance
from kinematics.transforms import skew
from kinematics.workspace import spatial_3r_workspace
from planning.tracking.curves import frame_angular_velocity
from planning.tracking.frenet import ConstantSpeed, FrenetTracker
from planning.tracking.simulation import decay_rates, simulate
from studies.exam.data import EX4, exam_helix


@dataclass(frozen=True)
class Exercise4:
    r"""``json``: the ``exercise4`` section; ``simulation``: the closed-loop run."""

    json: dict
    simulation: object
    gains: tuple


def exam_tracker(gains=None) -> FrenetTracker:
    d = EX4
    robot = spatial_3r(d["d1"], d["a2"], d["a3"])
    return FrenetTracker.for_dh(exam_helix(), ConstantSpeed(d["v"]), robot,
                                d["K"] if gains is None else gains)


def exam_simulation(tracker: FrenetTracker | None = None):
    return simulate(exam_tracker() if tracker is None else tracker, EX4["q0"], EX4["t_end"])


def exam_printed_law(tracker: FrenetTracker, t: float, q) -> np.ndarray:
    r"""Eq. (32) exactly as printed: :math:`J^{-1}(\dot p_d + S(\omega)e - R_F K_F R_F^T e)`.

    Kept only to explain erratum E4; it is not the law the toolkit uses.
    """
    p_d, pdot, R, w = tracker.reference(t)
    e = p_d - tracker.position(np.asarray(q, float))
    u = pdot + skew(w) @ e - R @ np.diag(tracker.gains) @ R.T @ e
    return np.linalg.solve(tracker.jacobian(np.asarray(q, float)), u)


def items_a_b() -> dict:
    r"""Workspace, distance to singularities, initial error."""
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


def items_c_d(tr: FrenetTracker, sim) -> dict:
    r"""The tracking law at t = 0 and the measured closed-loop behaviour."""
    q0 = np.array(EX4["q0"])
    _, _, R0, w0 = tr.reference(0.0)
    rates = decay_rates(sim.t, sim.e_F)
    s0, sd0 = tr.timing(0.0)
    return {
        "RF0": R0, "omega": w0,
        "omega_check_darboux": frame_angular_velocity(tr.curve, s0, sd0),
        "gain_base_frame": tr.gain_base_frame(0.0),
        "qdot0": tr.command(0.0, q0).qdot,
        "qdot0_compiled": tr(0.0, q0),
        "qdot0_printed_law": exam_printed_law(tr, 0.0, q0),
        "decay_rates": rates, "decay_rates_commanded": list(EX4["K"]),
        "max_error_at_T": float(sim.error_norm[-1]),
        "e_F0": sim.e_F[0], "min_abs_det_J": float(np.min(np.abs(sim.det_J))),
        "min_sigma_min": float(np.min(sim.sigma_min)),
        "max_abs_qdot": np.max(np.abs(sim.qdot), axis=0),
        "simulation": {"solver": "scipy solve_ivp DOP853", "rtol": 1e-10, "atol": 1e-12,
                       "samples": int(sim.t.size), "status": sim.status},
    }


def exercise4() -> Exercise4:
    tr = exam_tracker()
    sim = exam_simulation(tr)
    return Exercise4({**items_a_b(), **items_c_d(tr, sim)}, sim, tuple(EX4["K"]))
