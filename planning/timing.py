r"""Rest-to-rest timing laws in doubly normalised form :math:`s(\tau)`, :math:`\tau = t/T`.

A :class:`TimingLaw` is piecewise polynomial in :math:`\tau` with exact
derivatives; time derivatives follow as :math:`d^k s/dt^k = s^{(k)}(\tau)/T^k`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kinematics.errors import InvalidInputError
from kinematics.validation import as_array

P = np.polynomial.Polynomial


@dataclass(frozen=True)
class TimingLaw:
    r"""Piecewise-polynomial :math:`s(\tau)` on :math:`[0, 1]`.

    Parameters
    ----------
    breakpoints : tuple of float
        :math:`0 = \tau_0 < \dots < \tau_m = 1`.
    pieces : tuple of numpy.polynomial.Polynomial
        ``pieces[k]`` is :math:`s(\tau)` on :math:`[\tau_k, \tau_{k+1}]` (in absolute τ).
    name : str
    """

    breakpoints: tuple[float, ...]
    pieces: tuple[P, ...]
    name: str = "timing law"

    def __post_init__(self):
        b = as_array("breakpoints", self.breakpoints, shape=(None,))
        if b.size != len(self.pieces) + 1 or b[0] != 0 or b[-1] != 1 or np.any(np.diff(b) <= 0):
            raise InvalidInputError("breakpoints: need 0 = t0 < ... < tm = 1, one more than pieces")
        object.__setattr__(self, "breakpoints", tuple(float(x) for x in b))

    def _piece_index(self, tau: np.ndarray) -> np.ndarray:
        return np.clip(np.searchsorted(self.breakpoints, tau, side="right") - 1,
                       0, len(self.pieces) - 1)

    def __call__(self, tau, order: int = 0) -> np.ndarray:
        r""":math:`d^{order} s / d\tau^{order}` at ``tau`` (scalar or array in [0, 1])."""
        tau = as_array("tau", tau)
        if np.any(tau < -1e-12) or np.any(tau > 1 + 1e-12):
            raise InvalidInputError(f"tau: normalised time must lie in [0, 1], got {tau}")
        tau = np.clip(tau, 0.0, 1.0)
        idx = self._piece_index(tau)
        out = np.zeros_like(tau)
        for k, p in enumerate(self.pieces):
            m = idx == k
            if np.any(m):
                out[m] = p.deriv(order)(tau[m]) if order else p(tau[m])
        return out if out.ndim else float(out)

    def max_speed(self) -> float:
        r""":math:`\max_\tau s'(\tau)` (exact: roots of :math:`s''` per piece)."""
        best = 0.0
        for (a, b), p in zip(zip(self.breakpoints[:-1], self.breakpoints[1:]), self.pieces):
            d1, d2 = p.deriv(1), p.deriv(2)
            cand = [a, b] + [r.real for r in np.atleast_1d(d2.roots())
                             if abs(r.imag) < 1e-12 and a <= r.real <= b]
            best = max(best, max(abs(d1(c)) for c in cand))
        return float(best)

    def invert(self, s: float) -> float:
        r"""The :math:`\tau` with :math:`s(\tau) = s` (monotone laws), by Brent's method."""
        from scipy.optimize import brentq

        s = float(as_array("s", s, shape=()))
        if not 0 <= s <= 1:
            raise InvalidInputError(f"s: must lie in [0, 1], got {s}")
        if s in (0.0, 1.0):
            return s
        return float(brentq(lambda t: self(t) - s, 0.0, 1.0, xtol=1e-15))


def cubic_law() -> TimingLaw:
    r"""Eq. (21): :math:`s = 3\tau^2 - 2\tau^3` (rest-to-rest, max speed 1.5)."""
    return TimingLaw((0.0, 1.0), (P([0, 0, 3, -2]),), "cubic")


def quintic_law() -> TimingLaw:
    r""":math:`s = 10\tau^3 - 15\tau^4 + 6\tau^5` (rest-to-rest, zero end accelerations)."""
    return TimingLaw((0.0, 1.0), (P([0, 0, 0, 10, -15, 6]),), "quintic")


def trapezoidal_law(accel_fraction: float = 1 / 3) -> TimingLaw:
    r"""Bang-coast-bang speed: accelerate over a fraction :math:`\kappa` of the motion.

    Peak speed :math:`1/(1-\kappa)`, acceleration :math:`1/(\kappa(1-\kappa))`.
    """
    k = float(as_array("accel_fraction", accel_fraction, shape=()))
    if not 0 < k <= 0.5:
        raise InvalidInputError(f"accel_fraction: must be in (0, 0.5], got {k!r}")
    v = 1.0 / (1.0 - k)
    a = v / k
    acc = P([0, 0, a / 2])
    dec = P([1 - a / 2, a, -a / 2])                       # 1 - a (1 - tau)^2 / 2
    if k == 0.5:
        return TimingLaw((0.0, 0.5, 1.0), (acc, dec), "trapezoidal(0.5)")
    coast = P([a * k * k / 2 - v * k, v])
    return TimingLaw((0.0, k, 1 - k, 1.0), (acc, coast, dec), f"trapezoidal({k:.4g})")


def law_from_speed_samples(tau, speed, name: str = "sampled speed") -> TimingLaw:
    r"""Law whose speed :math:`s'(\tau)` is piecewise linear through samples.

    The samples are scaled by their integral so that :math:`s(1) = 1`; speeds
    must be non-negative with at least one positive value.
    """
    tau = as_array("tau", tau, shape=(None,))
    speed = as_array("speed", speed, shape=(tau.size,))
    if tau.size < 2 or tau[0] != 0 or tau[-1] != 1 or np.any(np.diff(tau) <= 0):
        raise InvalidInputError("tau: need increasing samples from 0 to 1")
    if np.any(speed < 0) or not np.any(speed > 0):
        raise InvalidInputError("speed: must be non-negative and not all zero")
    v = speed / np.max(speed)              # normalise first: no overflow for huge samples
    total = float(np.sum((v[1:] + v[:-1]) * np.diff(tau)) / 2)
    v = v / total
    pieces, s0 = [], 0.0
    for k in range(tau.size - 1):
        t0, t1, v0, v1 = tau[k], tau[k + 1], v[k], v[k + 1]
        slope = (v1 - v0) / (t1 - t0)
        # s(t) = s0 + v0 (t - t0) + slope (t - t0)^2 / 2, expanded in absolute t
        pieces.append(P([s0 - v0 * t0 + slope * t0 * t0 / 2, v0 - slope * t0, slope / 2]))
        s0 += (v0 + v1) * (t1 - t0) / 2
    return TimingLaw(tuple(tau), tuple(pieces), name)


LAWS = {"cubic": cubic_law, "quintic": quintic_law, "trapezoidal": trapezoidal_law}
