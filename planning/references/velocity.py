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
from ..paths import check_dof, exact_pieces, real_roots
from ..results import Status


@dataclass(frozen=True)
class VelocityMinTime:
    r"""Closed-form fixed-path minimum time with velocity bounds only.

    ``breakpoints`` are the parameters where the active joint or its sign
    changes (and the path's own breakpoints); ``active_joint[k]`` binds on
    ``[breakpoints[k], breakpoints[k + 1]]`` (-1: no joint moves there).
    """

    T: float
    breakpoints: tuple[float, ...]
    active_joint: tuple[int, ...]
    sdot: object = field(repr=False)
    status: Status = Status.OPTIMAL
    message: str = ("infimum: the optimal path speed is non-zero at the ends, so a "
                    "rest-to-rest motion reaches this time only with velocity jumps at the ends")

    @property
    def note(self) -> str:
        return self.message


def min_time_velocity(path, V) -> VelocityMinTime:
    r"""Closed-form :math:`T = \int \max_i |q_i'(s)|/V_i\,ds` for a piecewise-polynomial path.

    On each piece, the breakpoints are the roots of every :math:`q_i'` (sign
    changes) and of :math:`q_i'/V_i \pm q_j'/V_j` (changes of the active joint);
    between them the integrand is :math:`\sigma q_k'/V_k` for a fixed joint and
    sign, whose integral is :math:`\sigma (q_k(b) - q_k(a))/V_k`: exact up to the
    polynomial root finding.

    Parameters
    ----------
    path : PolynomialPath or PiecewisePolynomialPath
    V : array_like, shape ``(dof,)`` or JointBounds
        Velocity bounds [rad/s]; ``inf`` for a joint without a bound.

    Returns
    -------
    VelocityMinTime

    Raises
    ------
    InvalidInputError
        A path without polynomial pieces, bounds of another joint count.
    """
    pieces = exact_pieces(path, "the velocity closed form")
    V = V.v if isinstance(V, JointBounds) else JointBounds(V).v
    V = check_dof("V", V, path.dof)
    joints = [i for i in range(path.dof) if np.isfinite(V[i])]
    total, bps, active = 0.0, [pieces[0].s_a], []
    for p in pieces:
        h = p.s_b - p.s_a
        r = {i: p.joint(i, 1) / V[i] for i in joints}
        q = {i: p.joint(i, 0) for i in joints}
        pts = {0.0, h}
        for i in joints:
            pts.update(real_roots(r[i], 0.0, h))
        for i, j in combinations(joints, 2):
            pts.update(real_roots(r[i] - r[j], 0.0, h))
            pts.update(real_roots(r[i] + r[j], 0.0, h))
        loc = sorted(pts)
        for a, b in zip(loc[:-1], loc[1:]):
            m = 0.5 * (a + b)
            vals = [abs(r[i](m)) for i in joints]
            if not vals or max(vals) == 0.0:
                active.append(-1)
            else:
                k = joints[int(np.argmax(vals))]
                sign = 1.0 if r[k](m) >= 0 else -1.0
                total += sign * (q[k](b) - q[k](a)) / V[k]
                active.append(k)
            bps.append(p.s_a + b)

    def sdot(s):
        s = np.asarray(s, dtype=float)
        with np.errstate(divide="ignore"):
            return 1.0 / np.max(np.abs(path(s, 1)) / V, axis=-1)

    return VelocityMinTime(float(total), tuple(bps), tuple(active), sdot)
