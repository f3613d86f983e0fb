r"""Exercise 4 (c-d): the Frenet-frame tracking law, verified by closed-loop simulation."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from kinematics.robots import spatial_3r
from kinematics.transforms import skew
from planning.tracking.curves import frame_angular_velocity
from planning.tracking.frenet import ConstantSpeed, FrenetTracker
from planning.tracking.simulation import decay_rates, simulate
from studies.exam.data import EX4, exam_helix


def exam_tracker(gains=None) -> FrenetTracker:
    d = EX4
    robot = spatial_3r(d["d1"], d["a2"], d["a3"])
    return FrenetTracker.for_dh(exam_helix(), ConstantSpeed(d["v"]), robot,
                                d["K"] if gains is None else gains)


@lru_cache(maxsize=1)
def exam_simulation():
    return simulate(exam_tracker(), EX4["q0"], EX4["t_end"])


def exam_printed_law(tracker: FrenetTracker, t: float, q) -> np.ndarray:
    r"""Eq. (32) exactly as printed: :math:`J^{-1}(\dot p_d + S(\omega)e - R_F K_F R_F^T e)`.

    Kept only to explain erratum E4; it is not the law the toolkit uses.
    """
    p_d, pdot, R, w = tracker.reference(t)
    e = p_d - tracker.position(np.asarray(q, float))
    u = pdot + skew(w) @ e - R @ np.diag(tracker.gains) @ R.T @ e
    return np.linalg.solve(tracker.jacobian(np.asarray(q, float)), u)


def exercise4_tracking() -> dict:
    tr = exam_tracker()
    q0 = np.array(EX4["q0"])
    _, _, R0, w0 = tr.reference(0.0)
    sim = exam_simulation()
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
