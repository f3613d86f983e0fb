r"""Closed-form fixed-path minimum time under velocity bounds only.

:math:`T = \int \max_i |q_i'(s)|/V_i\,ds` is an *infimum*: the optimal speed
:math:`\dot s = 1/\max_i(|q_i'|/V_i)` is not zero at the ends, so a
rest-to-rest motion reaches it only with velocity jumps.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import combinations

import numpy as np

from ..bounds import JointBounds
from ..errors import InvalidInputError
from ..paths import PolynomialPath


def _real_roots(poly: np.polynomial.Polynomial, lo=0.0, hi=1.0) -> list[float]:
    if poly.degree() < 1 or np.allclose(poly.coef, 0):
        return []
    r = np.atleast_1d(poly.roots())
    return [float(x.real) for x in r if abs(x.imag) <= 1e-10 and lo < x.real < hi]


@dataclass(frozen=True)
class VelocityMinTime:
    r"""Closed-form fixed-path minimum time with velocity bounds only."""

    T: float
    breakpoints: tuple[float, ...]
    active_joint: tuple[int, ...]
    sdot: object = field(repr=False)
    note: str = ("infimum: the optimal path speed is non-zero at s = 0 and s = 1, so a "
                 "rest-to-rest motion reaches this time only with velocity jumps at the ends")


def min_time_velocity(path: PolynomialPath, V) -> VelocityMinTime:
    r"""Closed-form :math:`T = \int_0^1 \max_i |q_i'(s)|/V_i\,ds` for a polynomial path.

    Breakpoints are the roots of every :math:`q_i'` (sign changes) and of
    :math:`q_i'/V_i \pm q_j'/V_j` (changes of the active joint); on each piece
    the integrand is :math:`\sigma q_k'/V_k` for a fixed joint and sign, whose
    integral is :math:`\sigma (q_k(b) - q_k(a))/V_k`.
    """
    if not isinstance(path, PolynomialPath):
        raise InvalidInputError("path: the closed form needs a PolynomialPath")
    V = JointBounds(V).v
    if V.size != path.dof:
        raise InvalidInputError(f"V: {V.size} bounds for a {path.dof}-joint path")
    r = [path.joint_polynomial(i, 1) / V[i] for i in range(path.dof)]
    pts = {0.0, 1.0}
    for i in range(path.dof):
        pts.update(_real_roots(r[i]))
    for i, j in combinations(range(path.dof), 2):
        pts.update(_real_roots(r[i] - r[j]))
        pts.update(_real_roots(r[i] + r[j]))
    bps = sorted(pts)
    q = [path.joint_polynomial(i, 0) for i in range(path.dof)]
    total, active = 0.0, []
    for a, b in zip(bps[:-1], bps[1:]):
        m = 0.5 * (a + b)
        vals = [abs(ri(m)) for ri in r]
        k = int(np.argmax(vals))
        sign = 1.0 if r[k](m) >= 0 else -1.0
        total += sign * (q[k](b) - q[k](a)) / V[k]
        active.append(k)

    def sdot(s):
        s = np.asarray(s, dtype=float)
        return 1.0 / np.max(np.abs(path(s, 1)) / V, axis=-1)

    return VelocityMinTime(float(total), tuple(bps), tuple(active), sdot)
