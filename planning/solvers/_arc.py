r"""The grid solvers' path in a (regularised, weighted) joint-space arc length.

Why
---
A grid solver's profile has :math:`b = \dot u^2` linear in the path parameter on each
interval.  On an acceleration-limited arc the exact :math:`b` is
:math:`\dot q_i^2 / q_i'^2`: where :math:`|q_i'|` is small against :math:`|q_i''| h`
(after a knot where :math:`q''` jumps, next to a monotone stop's window, near a
reversal) it changes by a large factor across one interval.  A linear :math:`b` that
keeps the acceleration bound at *every* point of an interval then has
:math:`b_{k+1}/b_k \ge 1 - 2h|q_i''/q_i'|` (the row at the interval's left end), against
:math:`e^{-2h|q_i''/q_i'|}` exactly: the loss compounds over the stiff stretch and is
first order in h.  Measured on the 1-DoF C^1 Hermite problem s5_15 (q'' jumps 20x at
a knot where q' = -1): +26 % with 766 intervals, +21.6 % with 2662 bisected ones; the
raw midpoint optimum looked accurate (+1e-4) only by exceeding the bound between its
gridpoints by up to 375x.

What
----
:class:`ArcPath` reparametrises the solver path :math:`P(v)`, :math:`v \in [0, 1]`, by
:math:`\sigma(v) = \int_0^v w`, :math:`w = \sqrt{\|c \odot P'\|^2 + \delta^2}`,
:math:`c_i = 1/A_i`, :math:`\delta` = ``ARC_REG`` times the largest
:math:`\|c \odot P'\|`.  In :math:`\sigma` the weighted tangent has a norm close to 1, so
:math:`b` varies like the joint speeds themselves (a straight path becomes a line in
:math:`\sigma`, whatever its stop points).  The map
:math:`v(\sigma)` is a quintic Hermite interpolant of :math:`v`,
:math:`dv/d\sigma = 1/w`, :math:`d^2v/d\sigma^2 = -w'/w^3` at its nodes (one-sided at
the breakpoints of P), so it is :math:`C^2` and the derivatives of
:math:`Q(\sigma) = P(v(\sigma))` are exact for the map actually used (any monotone
map is a valid reparametrisation: the motion is the same path).  The map's nodes are
bisected until :math:`w\,dv/d\sigma` is within ``ARC_FIT`` of 1 (monotone) on every
interval; every node is a breakpoint of Q (its third derivative jumps there).

Used (by :func:`arc_path`) on paths with monotone stop points and no reversal, V+A
(on paths with reversals when a trial solve shows it pays, see there):
there the stop window's edges made b ~ 1/q'^2 stiff.  Measured (toppra n=400, casadi
n=200, repaired): s5_25 (2-DoF) toppra +1.1 % -> +3.9e-5, casadi +2.2 % -> +2.9e-5;
s5_26 (1-DoF) toppra +3.4 % -> +6.0e-5, casadi +1.8 % -> +4.0e-5; toppra's default
grid on s5_25 +10.5 % -> +9.1e-6.  Not used on other paths: on the 2R cubic benchmark path it costs
toppra's default 2.7x the CPU time and +9.4e-5 instead of +3.9e-5.
"""

from __future__ import annotations

import numpy as np

#: Regularisation of the arc length, relative to the largest weighted |q'| (the map stays
#: smooth through reversals, where dq/dsigma would otherwise flip sign in a corner).
ARC_REG = 1e-3
#: Largest |w dv/dsigma - 1| accepted on an interval of the map (else it is bisected).
ARC_FIT = 1e-3
#: Initial map nodes (Chebyshev) and most bisection rounds.
ARC_NODES = 64
ARC_ROUNDS = 40
_GL = np.polynomial.legendre.leggauss(8)


def _quintic(y0, y1, H):
    r"""Coefficients (ascending in t in [0, 1]) of the quintic with value, first and
    second derivative (in sigma) ``y0`` at t=0 and ``y1`` at t=1, ``H`` the step."""
    a0, a1, a2 = y0[0], y0[1] * H, 0.5 * y0[2] * H ** 2
    p, d, s = y1[0], y1[1] * H, y1[2] * H ** 2
    r0 = p - a0 - a1 - a2
    r1 = d - a1 - 2 * a2
    r2 = s - 2 * a2
    a3 = 10 * r0 - 4 * r1 + 0.5 * r2
    a4 = -15 * r0 + 7 * r1 - r2
    a5 = 6 * r0 - 3 * r1 + 0.5 * r2
    return np.stack([a0, a1, a2, a3, a4, a5], axis=-1)


def _eval(c, t, H, order):
    r"""Order-``order`` derivative in sigma of the quintics ``c`` at local ``t``."""
    if order == 0:
        k = np.arange(6)
        return np.sum(c * t[:, None] ** k, axis=1)
    if order == 1:
        k = np.arange(1, 6)
        return np.sum(c[:, 1:] * k * t[:, None] ** (k - 1), axis=1) / H
    k = np.arange(2, 6)
    return np.sum(c[:, 2:] * k * (k - 1) * t[:, None] ** (k - 2), axis=1) / H ** 2


class ArcPath:
    r"""``P`` (a :class:`~planning.solvers._common.SolverPath`) in the weighted arc length
    (module docstring).  The same interface: ``(u, order)`` for orders 0..2,
    ``breakpoints``, ``s_of_u``, ``u_of_s``, ``stops``, ``path``, ``dof``, ``exact``."""

    def __init__(self, P, weights):
        self.base, self.path, self.stops, self.dof = P, P.path, P.stops, P.dof
        self.exact, self.s_range = P.exact, (0.0, 1.0)
        self.c = np.asarray(weights, float)
        bps = np.array(sorted({0.0, 1.0, *P.breakpoints}))
        v = np.unique(np.concatenate([bps, 0.5 - 0.5 * np.cos(np.linspace(0, np.pi,
                                                                         ARC_NODES + 1))]))
        x = np.linspace(0.0, 1.0, 65)
        wmax = float(np.max(np.linalg.norm(P(x, 1) * self.c, axis=1)))
        self.delta = ARC_REG * (wmax if wmax > 0 else 1.0)
        for _ in range(ARC_ROUNDS):
            self._build(v)
            bad = self._misfit()
            if not np.any(bad):
                break
            v = np.unique(np.concatenate([v, 0.5 * (v[:-1] + v[1:])[bad]]))
        self.ok = not np.any(self._misfit())
        # every node of the map is a breakpoint (Q''' jumps there: a grid node keeps the
        # profile's acceleration smooth between nodes); P's own breakpoints are among them
        self.breakpoints = tuple(float(x) for x in self.un)

    def _w(self, v):
        d1, d2 = self.base(v, 1) * self.c, self.base(v, 2) * self.c
        w = np.sqrt(np.sum(d1 ** 2, axis=1) + self.delta ** 2)
        return w, np.sum(d1 * d2, axis=1) / w

    def _build(self, v):
        h = np.diff(v)
        # one-sided at P's nodes (P's second derivative may jump there), by 1e-14 only:
        # dv/dsigma = 1/w must agree on both sides of a node to rounding (it is the
        # velocity's factor; a node of the map is a breakpoint of the profile)
        e = np.minimum(1e-14, 1e-3 * h)
        w0, dw0 = self._w(v[:-1] + e)                    # right-sided at the left ends
        w1, dw1 = self._w(v[1:] - e)                     # left-sided at the right ends
        gx, gw = _GL
        pts = v[:-1, None] + h[:, None] * 0.5 * (gx + 1)
        wq = self._w(pts.ravel())[0].reshape(pts.shape)
        H = 0.5 * h * (wq @ gw)                          # sigma steps
        self.v, self.H = v, H
        self.sig = np.concatenate([[0.0], np.cumsum(H)])
        self.total = float(self.sig[-1])
        self.un = self.sig / self.total
        self.coef = _quintic((v[:-1], 1 / w0, -dw0 / w0 ** 3),
                             (v[1:], 1 / w1, -dw1 / w1 ** 3), H)

    def _misfit(self):
        t = np.array([0.25, 0.5, 0.75])
        n = self.H.size
        k = np.repeat(np.arange(n), t.size)
        tt = np.tile(t, n)
        vv = _eval(self.coef[k], tt, self.H[k], 0)
        d1 = _eval(self.coef[k], tt, self.H[k], 1)
        d2 = _eval(self.coef[k], tt, self.H[k], 2)
        inside = (vv > self.v[k]) & (vv < self.v[k + 1])
        w, dw = self._w(np.clip(vv, 0.0, 1.0))
        fit = np.maximum(np.abs(d1 * w - 1.0),            # dv/dsigma and its change
                         np.abs(d2 + dw / w ** 3) * self.H[k] * w)
        bad = ~inside | (d1 <= 0) | (fit > ARC_FIT)
        return np.any(bad.reshape(n, t.size), axis=1) & (np.diff(self.v) > 1e-13)

    def _locate(self, u):
        u = np.clip(np.asarray(u, float).reshape(-1), 0.0, 1.0)
        # a point within rounding (1e-15) of a node is at the node: its right side, as
        # the breakpoints of P are (one-sided values are asked 1e-9 of a step inside)
        k = np.clip(np.searchsorted(self.un, u + 1e-15, side="right") - 1, 0,
                    self.H.size - 1)
        t = np.clip((u - self.un[k]) / (self.un[k + 1] - self.un[k]), 0.0, 1.0)
        return k, t

    def v_of_u(self, u):
        k, t = self._locate(u)
        return np.clip(_eval(self.coef[k], t, self.H[k], 0), 0.0, 1.0)

    def _u_of_v(self, v):
        v = float(v)
        k = int(np.clip(np.searchsorted(self.v, v, side="right") - 1, 0, self.H.size - 1))
        lo, hi = 0.0, 1.0                 # the quintic is increasing on [0, 1] (checked)
        c = self.coef[k:k + 1]
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            if _eval(c, np.array([mid]), self.H[k], 0)[0] < v:
                lo = mid
            else:
                hi = mid
        return self.un[k] + 0.5 * (lo + hi) * (self.un[k + 1] - self.un[k])

    def u_of_s(self, s: float) -> float:
        return self._u_of_v(self.base.u_of_s(s))

    def s_of_u(self, u) -> np.ndarray:
        u = np.asarray(u, float)
        return self.base.s_of_u(self.v_of_u(u)).reshape(u.shape)

    def __call__(self, u, order: int = 0) -> np.ndarray:
        u = np.asarray(u, float)
        shape = u.shape
        k, t = self._locate(u)
        c, H = self.coef[k], self.H[k]
        v = np.clip(_eval(c, t, H, 0), 0.0, 1.0)
        if order == 0:
            out = self.base(v, 0)
        else:
            # P's derivatives one-sided inside map interval k (P may jump at its nodes)
            # (a shift of 1e-14 clears P's rounding at its nodes; more would show as a
            # mismatch between the derivatives and the positions)
            e = np.minimum(1e-14, 1e-3 * (self.v[k + 1] - self.v[k]))
            v = np.clip(v, self.v[k] + e, self.v[k + 1] - e)
            d1 = _eval(c, t, H, 1)[:, None] * self.total
            out = self.base(v, 1) * d1
            if order == 2:
                d2 = _eval(c, t, H, 2)[:, None] * self.total ** 2
                out = self.base(v, 2) * d1 ** 2 + self.base(v, 1) * d2
            elif order != 1:
                from ..errors import InvalidInputError
                raise InvalidInputError(f"order: the solver path has derivatives 0..2, "
                                        f"got {order}")
        return out.reshape(shape + (self.dof,))


#: Intervals of the trial solves that decide the map on a path with reversals (arc_path).
ARC_TRIAL_N = 100
#: On a path with reversals the map is used when it shortens the trial solve's T by more
#: than this (relative): elsewhere the path's own parameter is as good and cheaper.
ARC_GAIN = 1e-2


def arc_path(P, bounds, arc=True, trial=None):
    r"""``P`` in the weighted arc length (:class:`ArcPath`), weights :math:`1/A_i` (0 for
    an infinite :math:`A_i`), or ``P`` itself: without a finite acceleration bound, on a
    path without stop points, if the map does not fit, or (below) on a path with
    reversals where the map does not pay.

    * Monotone stop points (``P.stops``) and no reversal: the map (measured in the module
      docstring).
    * Reversals (the motion stops and turns; ``arc=True``): decided by trial.  Near a
      reversal :math:`b = \dot u^2` is smooth in the path's own parameter
      (:math:`b \to \min_i A_i/|q_i''|`) but not in the regularised arc length (the
      tangent turns round in a zone of width about :math:`\delta^2`), while after a knot
      where :math:`q''` jumps next to a small :math:`|q'|` only the map keeps b smooth.
      Both parametrisations are solved by toppra (repaired, Chebyshev grid of
      ``ARC_TRIAL_N``); the map is kept if its T is shorter by more than ``ARC_GAIN``.
      Measured on the reversal paths of random_problems(3, 8) and (5, 30) (toppra n=400 /
      default): the 1-DoF C^1 Hermite s5_15 +30 % / +22 % without the map, +1.3 % /
      +0.12 % with it; on the cusps and reversals the map moves the default's 2e-6 ..
      3e-4 either way (both verified) and costs up to 2x the CPU time.  (It once failed
      there, "not controllable": toppra's LP scaling, fixed by
      :func:`~planning.solvers.toppra_adapter.unit_rows`; and an overshoot between two
      samples in the zone, fixed in :func:`~planning.solvers._common.interval_ratios`.)
    * ``arc="always"``: the map whenever there are stop points (the trial's second
      solve); ``arc=False`` is handled by the callers (no map).

    ``trial(arc)`` is the caller's toppra solve of the path on the Chebyshev grid of
    ``ARC_TRIAL_N`` with that ``arc`` option (passed in: this module is imported by the
    toppra adapter); without it a path with reversals keeps ``P``."""
    a = np.asarray(bounds.a, float)
    fin = np.isfinite(a)
    if not np.any(fin):
        return P
    from ._grids import reversal_points_u
    rev = reversal_points_u(P)
    if not P.stops and not rev:
        return P
    Q = ArcPath(P, np.where(fin, 1.0 / np.where(fin, a, 1.0), 0.0))
    if not Q.ok:
        return P
    if not rev or arc == "always":
        return Q
    if trial is None:
        return P
    plain, mapped = trial(False), trial("always")
    if mapped.ok and (not plain.ok or mapped.T < plain.T * (1.0 - ARC_GAIN)):
        return Q
    return P
