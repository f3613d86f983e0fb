r"""Closed-loop simulation of a tracking law and the decay rates of its errors."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kinematics.validation import as_array, positive

from ..errors import InvalidInputError
from .frenet import FrenetTracker


@dataclass(frozen=True)
class TrackingSimulation:
    r"""Closed-loop result: samples of time, joints, errors and diagnostics."""

    t: np.ndarray
    q: np.ndarray
    qdot: np.ndarray
    e: np.ndarray
    e_F: np.ndarray
    p: np.ndarray
    p_d: np.ndarray
    sigma_min: np.ndarray
    det_J: np.ndarray
    damped_used: bool
    status: str
    message: str

    @property
    def error_norm(self) -> np.ndarray:
        return np.linalg.norm(self.e, axis=-1)


def simulate(tracker: FrenetTracker, q0, t_end: float, *, n_out: int = 601,
             rtol: float = 1e-10, atol: float = 1e-12) -> TrackingSimulation:
    r"""Integrate :math:`\dot q = u(t, q)` with scipy ``solve_ivp`` (DOP853)."""
    from scipy.integrate import solve_ivp

    q0 = as_array("q0", q0, shape=(None,))
    t_end = positive("t_end", t_end)
    t_eval = np.linspace(0.0, t_end, n_out)
    sol = solve_ivp(lambda t, q: tracker(t, q), (0.0, t_end), q0, method="DOP853",
                    t_eval=t_eval, rtol=rtol, atol=atol)
    if not sol.success:
        return TrackingSimulation(*(np.empty(0),) * 9, False, "failed", sol.message)
    t, q = sol.t, sol.y.T
    p, J = _batched(tracker.position, q, (3,)), _batched(tracker.jacobian, q, (3, 3))
    s = np.array([tracker.timing(x)[0] for x in t])
    p_d = tracker.curve(s)
    R = tracker.curve.frenet(s)
    e = p_d - p
    e_F = np.einsum("kji,kj->ki", R, e)
    qdot = np.array([tracker(x, y) for x, y in zip(t, q)])
    sv = np.linalg.svd(J, compute_uv=False)
    damped = bool(tracker.damping is not None and np.any(sv[:, -1] < tracker.singular_tol))
    return TrackingSimulation(t, q, qdot, e, e_F, p, p_d, sv[:, -1], np.linalg.det(J),
                              damped, "success", sol.message)


def _batched(fn, q, shape):
    """Evaluate ``fn`` on a batch of configurations (one call if it supports batches)."""
    try:
        out = np.asarray(fn(q), dtype=float)
        if out.shape == (len(q),) + shape:
            return out
    except Exception:  # noqa: BLE001 - a user function that only takes one q
        pass
    return np.array([np.asarray(fn(x), dtype=float) for x in q])


def decay_rates(t, e_F, floor: float = 1e-9) -> np.ndarray:
    r"""Exponential rate of each error component by a log-linear least-squares fit.

    Uses the samples where :math:`|e_i| > floor` (relative to its initial value
    when that is larger than 1), returns ``nan``-free rates or raises if a
    component never rises above the floor.
    """
    t = as_array("t", t, shape=(None,))
    e_F = as_array("e_F", e_F, shape=(t.size, None))
    rates = []
    for i in range(e_F.shape[1]):
        a = np.abs(e_F[:, i])
        m = a > floor
        if m.sum() < 3:
            raise InvalidInputError(
                f"e_F: component {i} stays below {floor:g}, its decay rate is undefined")
        slope, _ = np.polyfit(t[m], np.log(a[m]), 1)
        rates.append(-slope)
    return np.array(rates)
