r"""The optimal motion :math:`q(t) = q(s(t))` of a phase-plane result.

:math:`s(t)` is exact: :math:`t(s)` is closed form on acceleration and velocity arcs
(:math:`|\Delta\dot q_i|/A_i`, :math:`|\Delta q_j|/V_j`) and Gauss-Legendre on arcs along
the maximum velocity curve, inverted by bisection to rounding.  Joint velocities and
accelerations on closed-form arcs use cancellation-free formulas, e.g. on an
acceleration arc of joint :math:`i`:
:math:`\dot q_m = q_m' \sqrt{N}/|q_i'|`,
:math:`\ddot q_m = (\sigma A_i q_m' q_i'^2 + N (q_m'' q_i' - q_i'' q_m'))/q_i'^3`,
with exact Laurent limits where :math:`q_i' = 0`.
"""

from __future__ import annotations

import math

import numpy as np

from ...trajectory import Trajectory
from .polynomials import laurent, laurent_value, padd, pvals, side_sign

#: |q_j'| below this fraction of its maximum next to a zero-inertia or rest end (b finite):
#: the closed forms divide rounding by q_j'^3, so the generic formula with the deflated
#: b and b' (Arc.b, Arc.db) is used instead (accurate to ~1e-13 there).
NEAR_ZERO = 1e-2
#: The same elsewhere (next to a pass-through stop b -> inf and the closed forms, whose
#: numerator does not vanish, stay accurate much closer to the zero of q_j').
NEAR_ZERO_PASS = 1e-6


class PhasePlaneTrajectory(Trajectory):
    """q(t) for the optimal parametrisation; ``__call__(t, order)`` for order 0, 1, 2."""

    max_order = 2

    def __init__(self, result):
        self._r = result
        self.duration = float(result.T)
        self.dof = int(result.path.dof)
        t0 = result._t0
        self._t0 = t0
        tb = list(t0) + [result.T]
        if result.arcs:
            tb += list(result.t_of_s(np.array(result.breakpoints, float)))
        tb = np.unique(np.clip(np.array(tb, float), 0.0, result.T))
        self._bps = tuple(float(t) for t in tb)
        self._tables = {}               # arc index -> Arc.time_table(), built when first used

    @property
    def breakpoints(self) -> tuple[float, ...]:
        return self._bps

    def sample(self, n: int = 1001):
        r"""``(t, q, qd, qdd)`` on ``n`` uniform times."""
        t = np.linspace(0, self.duration, n)
        return t, self(t, 0), self(t, 1), self(t, 2)

    def s_of_t(self, t):
        """Path parameter at time t."""
        t = np.asarray(t, float)
        s = self._s_of_t_idx(t.ravel())[0]
        return s.reshape(t.shape)

    def _s_of_t_idx(self, t):
        arcs = self._r.arcs
        t = np.clip(np.asarray(t, float), 0.0, self.duration)
        idx = np.clip(np.searchsorted(self._t0, t, side="right") - 1, 0, len(arcs) - 1)
        s = np.empty(t.shape)
        tl = t - self._t0[idx]
        for i in np.unique(idx):
            m = idx == i
            a = arcs[i]
            if i not in self._tables:
                self._tables[i] = a.time_table()
            s[m] = a.pc.s_o + a.x_of_t(tl[m], table=self._tables.get(i)) * a.pc.L
        return s, idx, tl

    def __call__(self, t, order: int = 0):
        t = self._check_t(t)
        if order not in (0, 1, 2):
            from ...errors import InvalidInputError
            raise InvalidInputError(f"order: must be 0..2, got {order!r}")
        if not self._r.arcs:
            q0 = self._r.path(np.array(self._r.path.s_range[0]), 0)
            out = np.zeros(t.shape + (self.dof,))
            return out + (q0 if order == 0 else 0.0)
        s, idx, tl = self._s_of_t_idx(t.ravel())
        out = np.zeros(s.shape + (self.dof,))
        for i in np.unique(idx):
            m = idx == i
            out[m] = _eval_q(self._r.arcs[i], s[m], order, tl[m])
        return out.reshape(t.shape + (self.dof,))


def _eval_q(a, s, order, tl):
    """q, qdot or qddot at the path parameters s (times tl into the arc) of arc a."""
    pc = a.pc
    x = np.clip((s - pc.s_o) / pc.L, a.xa, a.xb)
    if order == 0:
        return np.stack([pvals(pc.Q[j], x) for j in range(pc.dof)], axis=-1)
    if a.kind in ("accel", "decel", "velocity"):
        return _exact_qd(a, x, order, tl)
    with np.errstate(all="ignore"):
        b = a.n_vals(x) / a.d_vals(x)
        db = a.db(pc.s_o + x * pc.L)
    bad = ~(np.isfinite(b) & np.isfinite(db))
    if np.any(bad):
        w = a.xb - a.xa
        x = np.where(bad, np.clip(x, a.xa + 1e-9 * w, a.xb - 1e-9 * w), x)
        with np.errstate(all="ignore"):
            b = a.n_vals(x) / a.d_vals(x)
            db = a.db(pc.s_o + x * pc.L)
    b = np.maximum(b, 0.0)
    out = np.empty(x.shape + (pc.dof,))
    for j in range(pc.dof):
        p = pvals(pc.P[j], x)
        out[:, j] = p * np.sqrt(b) if order == 1 else pvals(pc.R[j], x) * b + p * 0.5 * db
    return out


def _cross_terms(a):
    """q_m'' q_j' - q_j'' q_m' per joint m for the arc's joint j (exact zeros kept)."""
    if a.cross is None:
        pc, j = a.pc, a.joint
        cross = []
        for m in range(pc.dof):
            cr = padd(np.convolve(pc.R[m], pc.P[j]), -np.convolve(pc.R[j], pc.P[m]))
            sc = (np.abs(pc.R[m]).max() * np.abs(pc.P[j]).max()
                  + np.abs(pc.R[j]).max() * np.abs(pc.P[m]).max())
            cross.append(np.zeros(1) if np.abs(cr).max() <= 1e-12 * sc else cr)
        a.cross = cross
    return a.cross


def _closed_form(a, xs, order, cross, tl=None):
    r"""Joint derivatives on a closed-form arc (may be inf/nan where q_j' = 0).  With the
    times ``tl`` the saturating joint's speed is the exact :math:`v_0 + \sigma A_j t`."""
    pc, j = a.pc, a.joint
    Pj = pvals(pc.P[j], xs)
    res = np.zeros((len(xs), pc.dof))
    with np.errstate(all="ignore"):
        if a.kind == "velocity":
            Vj = a.V[j]
            for m in range(pc.dof):
                Pm = pvals(pc.P[m], xs)
                res[:, m] = Pm * Vj / np.abs(Pj) if order == 1 else \
                    Vj * Vj * pvals(cross[m], xs) / Pj ** 3
        else:
            if tl is None:
                N = a.n_of(xs)
            else:
                N = (a.v0 + a.sign * a.A[j] * np.clip(tl, 0.0, a.duration)) ** 2
            sg = float(a.sign) * a.A[j]
            for m in range(pc.dof):
                Pm = pvals(pc.P[m], xs)
                res[:, m] = Pm * np.sqrt(N) / np.abs(Pj) if order == 1 else \
                    (sg * Pm * Pj * Pj + N * pvals(cross[m], xs)) / Pj ** 3
            if order == 2:
                res[:, j] = sg
    return res, Pj


def _generic(a, xb_, order):
    """q' sdot, q'' b + q' b'/2 with the exact limits of b and b'."""
    pc = a.pc
    sb = pc.s_o + xb_ * pc.L
    bb, dbb = a.b(sb), a.db(sb)
    gen = np.zeros((len(xb_), pc.dof))
    for m in range(pc.dof):
        gen[:, m] = pvals(pc.P[m], xb_) * np.sqrt(np.maximum(bb, 0.0)) if order == 1 else \
            pvals(pc.R[m], xb_) * bb + pvals(pc.P[m], xb_) * 0.5 * dbb
    return gen


def _pass_limit(a, xx, m, order):
    """Exact limit of joint m's derivative at a pass-through stop (b = inf)."""
    pc, j = a.pc, a.joint
    if a.kind == "velocity":
        num = (a.V[j] ** 2 * padd(np.convolve(pc.R[m], pc.P[j]), -np.convolve(pc.P[m], pc.R[j]))
               if order == 2 else a.V[j] ** 2 * pc.D[m])
    else:
        num = (padd(float(a.sign) * a.A[j] * np.convolve(pc.P[m], pc.D[j]),
                    np.convolve(a.N, padd(np.convolve(pc.R[m], pc.P[j]),
                                          -np.convolve(pc.R[j], pc.P[m]))))
               if order == 2 else np.convolve(pc.D[m], a.N))
    den = np.convolve(pc.D[j], pc.P[j]) if order == 2 else pc.D[j]
    if np.abs(num).max() == 0:
        v = 0.0
    else:
        L = laurent(num, den, xx)
        v = laurent_value(L) if L is not None else math.nan
    if order == 1:
        sgn = side_sign(pc.P[m], xx, 1 if xx < 0.5 * (a.xa + a.xb) else -1)
        v = sgn * math.sqrt(max(v, 0.0))
    return v


def _exact_qd(a, x, order, tl):
    r"""Joint velocities / accelerations on closed-form arcs without cancellation.

    Near a zero of the saturating joint's q' the generic formula with the exact limits
    of b and b' is used, at a pass-through stop (b = inf) the Laurent limits of the
    rational forms; points where neither is finite are moved inside the arc by 1e-6 of
    its length."""
    pc, j = a.pc, a.joint
    cross = _cross_terms(a)
    res, Pj = _closed_form(a, x, order, cross, tl)
    thr = np.full(x.shape, NEAR_ZERO_PASS)
    at_pass = np.zeros(x.shape, bool)
    which = a._near_end(x)
    for k, e in enumerate(a.ends):
        if e[1] >= 0:
            thr[which == k] = NEAR_ZERO
        else:
            at_pass |= which == k
    bad = ~np.all(np.isfinite(res), axis=1) | (np.abs(Pj) <= thr * np.abs(pc.P[j]).max())
    if not bad.any():
        return res
    # b finite near the point: generic formula with the deflated b, b'; next to a
    # pass-through stop (b -> inf) that formula cancels, the rational limits are used
    ib = np.nonzero(bad & ~at_pass)[0]
    if ib.size:
        gen = _generic(a, x[ib], order)
        okg = np.all(np.isfinite(gen), axis=1)
        res[ib[okg]] = gen[okg]
        bad[ib[okg]] = False
    for n in np.nonzero(bad)[0]:
        vals = [_pass_limit(a, float(x[n]), m, order) for m in range(pc.dof)]
        res[n] = vals
        bad[n] = not np.all(np.isfinite(vals))
    if bad.any():
        w = a.xb - a.xa
        xs = np.clip(x[bad], a.xa + 1e-6 * w, a.xb - 1e-6 * w)
        res[bad] = _closed_form(a, xs, order, cross)[0]
    if order == 2 and a.kind != "velocity":
        res[:, j] = a.sign * a.A[j]           # the saturating joint, exactly
    return res
