r"""The jerk-limited motion as a trajectory: exact :math:`s(t)`, :math:`q(t) = q(s(t))`."""

from __future__ import annotations

import numpy as np

from ...paths import derivative_coefficients
from ...trajectory import Trajectory


class JerkTrajectory(Trajectory):
    r"""Path traversed with a piecewise-polynomial :math:`s(t)` (breakpoints at the nodes).

    On interval :math:`k` (duration :math:`h_k`, :math:`\tau = t - t_k`) the path
    jerk is :math:`\dddot s = u_k + u'_k\tau`, so :math:`s` is a quartic in
    :math:`\tau`; joint derivatives by the chain rule with the polynomial of the
    path piece the interval belongs to (the one the NLP used).
    :meth:`joint_polynomials` gives the exact compositions for the peak search.

    Parameters
    ----------
    path : Path with ``pieces``
    t : array, nodes [s] (``t[0] = 0``)
    s, sdot, sddot : arrays, node states
    u, u1 : arrays, path jerk at the interval start and its slope
    piece : array of int, the path piece of each interval
    """

    max_order = 3

    def __init__(self, path, t, s, sdot, sddot, u, u1, piece):
        self.path = path
        self.t = np.asarray(t, float)
        self.s, self.sd, self.sdd = (np.asarray(a, float) for a in (s, sdot, sddot))
        self.u, self.u1 = np.asarray(u, float), np.asarray(u1, float)
        self.piece = np.asarray(piece, int)
        self._coef = [[derivative_coefficients(p.coef, k) for k in range(4)]
                      for p in path.pieces]
        self._sa = np.array([p.s_a for p in path.pieces])

    @property
    def duration(self) -> float:
        return float(self.t[-1])

    @property
    def dof(self) -> int:
        return int(self.path.dof)

    @property
    def breakpoints(self) -> tuple[float, ...]:
        return tuple(float(x) for x in self.t)

    def local(self, k, tau):
        r""":math:`s, \dot s, \ddot s, \dddot s` at ``tau`` after node ``k`` (exact)."""
        u, u1 = self.u[k], self.u1[k]
        s0, v0, a0 = self.s[k], self.sd[k], self.sdd[k]
        return (s0 + tau * (v0 + tau * (a0 / 2 + tau * (u / 6 + tau * u1 / 24))),
                v0 + tau * (a0 + tau * (u / 2 + tau * u1 / 6)),
                a0 + tau * (u + tau * u1 / 2), u + u1 * tau)

    def states(self, t):
        r"""``(k, s, sdot, sddot, sdddot)`` at times ``t``."""
        t = self._check_t(t)
        k = np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, self.u.size - 1)
        return (k, *self.local(k, t - self.t[k]))

    def _qderivs(self, k, s):
        out = [np.empty(s.shape + (self.dof,)) for _ in range(4)]
        pc = self.piece[k]
        for p in np.unique(pc):
            m = pc == p
            w = s[m] - self._sa[p]
            for o in range(4):
                c = self._coef[p][o]
                acc = np.zeros(w.shape + (self.dof,)) + c[-1]
                for a in c[-2::-1]:
                    acc = acc * w[..., None] + a
                out[o][m] = acc
        return out

    def __call__(self, t, order: int = 0) -> np.ndarray:
        if order not in (0, 1, 2, 3):
            from ...errors import InvalidInputError

            raise InvalidInputError(f"order: must be 0..3, got {order!r}")
        shape = np.shape(t)
        k, s, sd, sdd, u = (np.atleast_1d(a) for a in self.states(np.ravel(t)))
        d0, d1, d2, d3 = self._qderivs(k, s)
        sd, sdd, u = sd[:, None], sdd[:, None], u[:, None]
        r = (d0, d1 * sd, d2 * sd**2 + d1 * sdd, d3 * sd**3 + 3 * d2 * sd * sdd + d1 * u)[order]
        return r.reshape(shape + (self.dof,))

    def joint_polynomials(self, joint: int):
        r"""Exact pieces ``[(t_a, t_b, q_joint(t))]``: the joint polynomial composed with
        the quartic :math:`s(\tau)`, as a ``Polynomial`` with domain :math:`[t_a, t_b]`
        and window :math:`[0, h]` (evaluated in the local time, well conditioned)."""
        P = np.polynomial.Polynomial
        out = []
        for k in range(self.u.size):
            a, b = self.t[k], self.t[k + 1]
            p = self.piece[k]
            sl = P([self.s[k] - self._sa[p], self.sd[k], self.sdd[k] / 2, self.u[k] / 6,
                    self.u1[k] / 24])
            q = P(self._coef[p][0][:, joint])(sl)
            out.append((a, b, P(q.coef, domain=[a, b], window=[0.0, b - a])))
        return out
