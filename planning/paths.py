r"""Joint-space paths :math:`q(s)`, :math:`s \in [0, 1]`, and their Cartesian images.

A path is any object with ``path(s, order)`` returning :math:`q^{(order)}(s)`
(``order`` 0..3), as toppra's paths are called.  The exam's path is the cubic
of eq. (15)-(17) with tangents obtained from Cartesian ones through the
Jacobian pseudoinverse (eq. (14)).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kinematics.validation import as_array

from .errors import InvalidInputError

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
