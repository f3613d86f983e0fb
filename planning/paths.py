r"""Joint-space paths :math:`q(s)`, :math:`s \in [0, 1]`, and their Cartesian images.

A path is any object with ``path(s, order)`` returning :math:`q^{(order)}(s)`
(``order`` 0..3), as toppra's paths are called.  The exam's path is the cubic
of eq. (15)-(17) with tangents obtained from Cartesian ones through the
Jacobian pseudoinverse (eq. (14)).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from kinematics.numeric import minimize_along
from kinematics.validation import as_array

from .errors import InvalidInputError, InvalidTangentError

S_TOL = 1e-12


def check_s(s) -> np.ndarray:
    r"""Validate path parameters: finite and inside :math:`[0, 1]`."""
    s = as_array("s", s)
    if np.any(s < -S_TOL) or np.any(s > 1 + S_TOL):
        raise InvalidInputError(f"s: the path parameter must lie in [0, 1], got {s}")
    return np.clip(s, 0.0, 1.0)


@dataclass(frozen=True)
class PolynomialPath:
    r"""Polynomial joint path :math:`q(s) = \sum_k c_k s^k`, :math:`s \in [0, 1]`.

    Parameters
    ----------
    coefficients : array_like, shape ``(degree + 1, dof)``
        Ascending powers: row ``k`` is :math:`c_k` (the exam's :math:`a_k`).
    """

    coefficients: np.ndarray

    def __post_init__(self):
        c = as_array("coefficients", self.coefficients, shape=(None, None))
        object.__setattr__(self, "coefficients", c)

    @property
    def dof(self) -> int:
        return self.coefficients.shape[1]

    @property
    def degree(self) -> int:
        return self.coefficients.shape[0] - 1

    def derivative_coefficients(self, order: int) -> np.ndarray:
        r"""Coefficients (ascending) of :math:`q^{(order)}(s)`, shape ``(deg+1-order, dof)``."""
        c = self.coefficients
        for _ in range(order):
            if len(c) == 1:
                return np.zeros((1, self.dof))
            c = c[1:] * np.arange(1, len(c))[:, None]
        return c

    def __call__(self, s, order: int = 0) -> np.ndarray:
        if order not in (0, 1, 2, 3, 4):
            raise InvalidInputError(f"order: must be 0..4, got {order!r}")
        s = check_s(s)
        c = self.derivative_coefficients(order)
        out = np.zeros(s.shape + (self.dof,))
        for row in c[::-1]:                       # Horner
            out = out * s[..., None] + row
        return out

    def joint_polynomial(self, i: int, order: int = 0) -> np.polynomial.Polynomial:
        """``numpy.polynomial.Polynomial`` of joint ``i``'s derivative of the given order."""
        return np.polynomial.Polynomial(self.derivative_coefficients(order)[:, i])

    def max_abs_derivative(self, order: int = 1):
        r"""Exact :math:`\max_{s\in[0,1]} |q_i^{(order)}(s)|` per joint: ``(values, s_at)``.

        Candidates are the end points and the real roots of the next
        derivative in :math:`[0, 1]`.
        """
        vals, where = [], []
        for i in range(self.dof):
            p, dp = self.joint_polynomial(i, order), self.joint_polynomial(i, order + 1)
            cand = [0.0, 1.0] + [r.real for r in np.atleast_1d(dp.roots())
                                 if abs(r.imag) < 1e-12 and 0 <= r.real <= 1]
            k = int(np.argmax([abs(p(c)) for c in cand]))
            vals.append(abs(p(cand[k])))
            where.append(cand[k])
        return np.array(vals), np.array(where)


def cubic_hermite_path(q_a, q_b, dq_a, dq_b) -> PolynomialPath:
    r"""Cubic joint path with :math:`q(0), q(1), q'(0), q'(1)` given (eq. (16)-(17)).

    :math:`q(s) = q_A + q'_A s + (3\Delta - 2q'_A - q'_B) s^2 + (-2\Delta + q'_A + q'_B) s^3`,
    :math:`\Delta = q_B - q_A`.
    """
    q_a = as_array("q_a", q_a, shape=(None,))
    n = q_a.size
    q_b = as_array("q_b", q_b, shape=(n,))
    dq_a = as_array("dq_a", dq_a, shape=(n,))
    dq_b = as_array("dq_b", dq_b, shape=(n,))
    D = q_b - q_a
    return PolynomialPath(np.stack([q_a, dq_a, 3 * D - (2 * dq_a + dq_b),
                                    -2 * D + (dq_a + dq_b)]))


def straight_path(q_a, q_b) -> PolynomialPath:
    r"""Straight joint segment :math:`q_A + (q_B - q_A) s` (degree 1; no tangents)."""
    q_a = as_array("q_a", q_a, shape=(None,))
    q_b = as_array("q_b", q_b, shape=(q_a.size,))
    return PolynomialPath(np.stack([q_a, q_b - q_a]))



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
    u, v = np.asarray(u, float), np.asarray(v, float)
    c = float(u @ v / (np.linalg.norm(u) * np.linalg.norm(v)))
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
