r"""Cartesian images of joint paths: tangents through the Jacobian, cusps, singular points."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from kinematics.numeric import minimize_along
from kinematics.validation import as_array

from .errors import InvalidInputError, InvalidTangentError


def joint_tangent(J, dp, tol: float = 1e-9) -> np.ndarray:
    r"""Minimum-norm joint tangent :math:`q' = J^{\#} p'` (eq. (14)).

    Raises
    ------
    InvalidTangentError
        If ``dp`` is not in the range of ``J`` (relative residual above ``tol``):
        at a singular configuration only some directions can be followed.
    """
    J = as_array("J", J, shape=(None, None))
    dp = as_array("dp", dp, shape=(J.shape[0],))
    dq = np.linalg.pinv(J, rcond=1e-12) @ dp
    res = float(np.linalg.norm(J @ dq - dp))
    if res > tol * max(1.0, float(np.linalg.norm(dp))):
        raise InvalidTangentError(
            f"dp {tuple(np.round(dp, 6))}: not in the range of the Jacobian "
            f"{np.round(J, 6).tolist()} (residual {res:.3g}); this Cartesian direction "
            "cannot be followed from this configuration")
    return dq


@dataclass(frozen=True)
class CartesianImage:
    r"""Cartesian image :math:`p(s) = f(q(s))`, :math:`p'(s) = J(q(s))\,q'(s)` of a path.

    ``fk`` maps ``(..., n)`` configurations to ``(..., m)`` positions and
    ``jacobian`` to ``(..., m, n)``.
    """

    path: object
    fk: object
    jacobian: object

    def __call__(self, s, order: int = 0) -> np.ndarray:
        q = self.path(s, 0)
        if order == 0:
            return np.asarray(self.fk(q))
        if order == 1:
            return np.einsum("...ij,...j->...i", self.jacobian(q), self.path(s, 1))
        raise InvalidInputError(f"order: CartesianImage supports 0 and 1, got {order!r}")

    def speed(self, s) -> np.ndarray:
        """:math:`|p'(s)|`."""
        return np.linalg.norm(self(s, 1), axis=-1)

    def min_speed(self, n: int = 4001):
        r"""Smallest :math:`|p'(s)|` on [0, 1] and where: ``(value, s)`` (cusps)."""
        return minimize_along(self.speed, 0.0, 1.0, n=n)

    def near_cusps(self, threshold: float, n: int = 4001):
        r"""Local minima of :math:`|p'(s)|` below ``threshold``: list of ``(s, value)``."""
        s = np.linspace(0, 1, n)
        v = self.speed(s)
        out = []
        for k in range(n):
            left = v[k - 1] if k > 0 else np.inf
            right = v[k + 1] if k < n - 1 else np.inf
            if v[k] <= left and v[k] <= right and v[k] < threshold:
                lo, hi = s[max(k - 1, 0)], s[min(k + 1, n - 1)]
                val, where = minimize_along(self.speed, lo, hi, n=11)
                out.append((where, val))
        return out

    def direction(self, at: str = "start", eps: float = 1e-6) -> np.ndarray:
        r"""Unit direction of actual motion at an end: of :math:`p(\epsilon) - p(0)`
        (``at="start"``) or :math:`p(1) - p(1-\epsilon)` (``"end"``).

        A displacement, not :math:`p'`: at a singular end :math:`p'` may vanish
        while the path still moves (to second order).
        """
        if at == "start":
            d = self(eps) - self(0.0)
        elif at == "end":
            d = self(1.0) - self(1.0 - eps)
        else:
            raise InvalidInputError(f"at: must be 'start' or 'end', got {at!r}")
        nrm = float(np.linalg.norm(d))
        if nrm == 0.0:
            raise InvalidInputError(f"eps: the path does not move within {eps:g} of its {at}")
        return d / nrm


def angle_between(u, v) -> float:
    r"""Angle [rad] between two non-zero vectors."""
    u = as_array("u", u, shape=(None,))
    v = as_array("v", v, shape=(u.size,))
    nu, nv = float(np.linalg.norm(u)), float(np.linalg.norm(v))
    if nu == 0.0 or nv == 0.0:
        raise InvalidInputError(f"{'u' if nu == 0.0 else 'v'}: the angle to a zero vector is "
                                "undefined")
    c = float(u @ v / (nu * nv))
    return float(np.arccos(np.clip(c, -1.0, 1.0)))


def singular_points(path, det, n: int = 4001) -> list[float]:
    r"""Parameters :math:`s` where ``det(q(s))`` (a Jacobian determinant) vanishes.

    Sign changes on ``n`` samples are refined by Brent's method; zeros touched
    without a sign change are found as sampled minima of ``|det|`` below 1e-9.
    """
    s = np.linspace(0, 1, n)
    d = np.asarray(det(path(s)))
    f = lambda x: float(np.asarray(det(path(np.array([x]))))[0])  # noqa: E731
    roots = [float(x) for x, v in zip(s, d) if abs(v) <= 1e-12]
    for k in range(n - 1):
        if d[k] * d[k + 1] < 0:
            roots.append(brentq(f, s[k], s[k + 1], xtol=1e-14))
    for k in range(1, n - 1):
        if abs(d[k]) < abs(d[k - 1]) and abs(d[k]) < abs(d[k + 1]) and d[k - 1] * d[k + 1] > 0:
            val, where = minimize_along(lambda x: np.abs(det(path(x))), s[k - 1], s[k + 1], 11)
            if val < 1e-9:
                roots.append(where)
    roots = sorted(roots)
    return [r for i, r in enumerate(roots) if i == 0 or r - roots[i - 1] > 1e-9]
