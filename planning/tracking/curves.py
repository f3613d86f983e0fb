r"""Parametric Cartesian curves :math:`p_d(s)` with derivatives and Frenet frames."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kinematics.errors import DegenerateGeometryError, InvalidInputError
from kinematics.validation import as_array, positive


class Curve:
    r"""Base class: subclasses implement ``derivative(s, order)`` for orders 0-3.

    ``s`` may be a scalar or an array ``(k,)``; results are ``(3,)`` or ``(k, 3)``.
    """

    s_range: tuple[float, float] = (0.0, 1.0)

    def __call__(self, s, order: int = 0) -> np.ndarray:
        return self.derivative(s, order)

    def derivative(self, s, order: int = 0) -> np.ndarray:  # pragma: no cover
        raise NotImplementedError

    def _check_s(self, s):
        s = as_array("s", s)
        lo, hi = self.s_range
        if np.any(s < lo - 1e-12) or np.any(s > hi + 1e-12):
            raise InvalidInputError(f"s: must lie in [{lo}, {hi}], got {s}")
        return s

    def frenet(self, s, curvature_tol: float = 1e-9) -> np.ndarray:
        r"""Frenet frame :math:`R_F(s) = (t, n, b)` as columns, ``(..., 3, 3)``.

        :math:`t = p'/|p'|`, :math:`b = p' \times p'' / |p' \times p''|`,
        :math:`n = b \times t`.  Raises :class:`DegenerateGeometryError` where
        the curve is straight (curvature below ``curvature_tol``) or stationary.
        """
        d1, d2 = self.derivative(s, 1), self.derivative(s, 2)
        speed = np.linalg.norm(d1, axis=-1)
        cr = np.cross(d1, d2)
        crn = np.linalg.norm(cr, axis=-1)
        if np.any(speed <= curvature_tol):
            raise DegenerateGeometryError(
                f"s: the curve is stationary (|p'(s)| = {speed.min():.3g}), no tangent")
        if np.any(crn / speed**3 <= curvature_tol):
            raise DegenerateGeometryError(
                f"s: the curve is straight there (curvature {(crn / speed**3).min():.3g} "
                f"<= {curvature_tol:g}), the Frenet normal is undefined")
        t = d1 / speed[..., None]
        b = cr / crn[..., None]
        n = np.cross(b, t)
        return np.stack([t, n, b], axis=-1)


@dataclass(frozen=True)
class Helix(Curve):
    r"""Helix of eq. (26): :math:`(r\cos 2\pi s, r\sin 2\pi s, h_0 + h s)`,
    :math:`s \in [0, s_{end}]` (metres)."""

    r: float
    h0: float
    h: float
    s_end: float = 1.0

    def __post_init__(self):
        positive("r", self.r)
        as_array("h0", self.h0, shape=())
        as_array("h", self.h, shape=())
        positive("s_end", self.s_end)

    @property
    def s_range(self):
        return (0.0, float(self.s_end))

    def symbolic(self, s):
        r"""The curve as a casadi expression of the symbol ``s``."""
        import casadi as ca

        w = 2 * np.pi
        return ca.vertcat(self.r * ca.cos(w * s), self.r * ca.sin(w * s), self.h0 + self.h * s)

    def derivative(self, s, order: int = 0) -> np.ndarray:
        s = self._check_s(s)
        w = 2 * np.pi
        c, sn = np.cos(w * s), np.sin(w * s)
        z = np.zeros_like(s)
        if order == 0:
            return np.stack([self.r * c, self.r * sn, self.h0 + self.h * s], -1)
        if order not in (1, 2, 3):
            raise InvalidInputError(f"order: must be 0..3, got {order!r}")
        k = self.r * w**order
        xy = {1: (-sn, c), 2: (-c, -sn), 3: (sn, -c)}[order]
        zc = self.h + z if order == 1 else z
        return np.stack([k * xy[0], k * xy[1], zc], -1)


def frame_angular_velocity(curve: Curve, s, sdot, R=None) -> np.ndarray:
    r"""Angular velocity [rad/s] of the Frenet frame moving along ``curve`` at speed
    :math:`\dot s` (base-frame components): the Darboux vector
    :math:`\omega = \dot s\,|p'|\,(\tau\,t + \kappa\,b)`, with curvature
    :math:`\kappa = |p' \times p''|/|p'|^3` and torsion
    :math:`\tau = (p' \times p'')\cdot p'''/|p' \times p''|^2`.

    For the helix of eq. (26) this is :math:`(0, 0, 2\pi\dot s)` (exercise 4).
    """
    R = curve.frenet(s) if R is None else R
    d1, d2, d3 = curve.derivative(s, 1), curve.derivative(s, 2), curve.derivative(s, 3)
    cr = np.cross(d1, d2)
    cr2 = np.sum(cr * cr, axis=-1)
    speed = np.linalg.norm(d1, axis=-1)
    kappa = np.sqrt(cr2) / speed**3
    tau = np.sum(cr * d3, axis=-1) / cr2
    w = np.asarray(sdot)[..., None] * speed[..., None] * (
        tau[..., None] * R[..., :, 0] + kappa[..., None] * R[..., :, 2])
    return w


class SymbolicCurve(Curve):
    r"""A curve given as a function of ``s`` written with casadi operations.

    ``fn(s)`` receives a casadi ``SX`` scalar and returns three expressions
    (``ca.cos``, ``ca.sin``, arithmetic...); derivatives up to order 3 come
    from casadi automatic differentiation.

    Examples
    --------
    >>> import casadi as ca
    >>> ellipse = SymbolicCurve(lambda s: [0.4 * ca.cos(s), 0.2 * ca.sin(s), 0.5 + 0 * s],
    ...                         (0.0, 6.28))
    """

    def __init__(self, fn, s_range=(0.0, 1.0)):
        import casadi as ca

        lo, hi = (float(x) for x in as_array("s_range", s_range, shape=(2,)))
        if not hi > lo:
            raise InvalidInputError(f"s_range: need lo < hi, got {s_range!r}")
        self.s_range = (lo, hi)
        s = ca.SX.sym("s")
        try:
            p = ca.vertcat(*fn(s)) if isinstance(fn(s), (list, tuple)) else ca.SX(fn(s))
        except Exception as exc:  # the user's function is not traceable by casadi
            raise InvalidInputError(
                f"fn: could not evaluate the curve on a casadi symbol ({exc})") from exc
        if p.shape != (3, 1):
            raise InvalidInputError(f"fn: must return 3 components, got shape {p.shape}")
        self._fn = fn
        ders = [p]
        for _ in range(3):
            ders.append(ca.jacobian(ders[-1], s))
        self._f = ca.Function("curve", [s], ders)

    def symbolic(self, s):
        import casadi as ca

        out = self._fn(s)
        return ca.vertcat(*out) if isinstance(out, (list, tuple)) else ca.SX(out)

    def derivative(self, s, order: int = 0) -> np.ndarray:
        if order not in (0, 1, 2, 3):
            raise InvalidInputError(f"order: must be 0..3, got {order!r}")
        s = self._check_s(s)
        flat = np.atleast_1d(s).ravel()
        out = np.array([np.array(self._f(x)[order]).ravel() for x in flat])
        return out.reshape(s.shape + (3,))
