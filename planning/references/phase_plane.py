r"""Exact minimum time along a fixed path: the references every solver is judged by.

* :func:`min_time_velocity`: velocity bounds only,
  :math:`T = \int_0^1 \max_i |q_i'(s)|/V_i\,ds` in closed form for polynomial
  paths (exact breakpoints, exact integrals of every piece).  It is an
  *infimum*: the optimal speed :math:`\dot s = 1/\max_i(|q_i'|/V_i)` is not zero
  at the ends, so a rest-to-rest motion reaches it only with velocity jumps.
* :func:`phase_plane`: velocity and acceleration bounds, by numerical
  integration of the maximum acceleration and deceleration curves in the
  :math:`(s, x = \dot s^2)` plane under the maximum velocity curve, with
  switching points found by bisection (Bobrow, Dubowsky & Gibson 1985;
  Pfeiffer & Johanni 1987).
* :func:`phase_plane_grid`: a brute-force forward-backward pass on a uniform
  grid (first order in the grid step), used as an independent check.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from ..bounds import JointBounds
from ..errors import InfeasibleBoundsError, InvalidInputError
from ..paths import PolynomialPath


# ---------------------------------------------------------------- phase plane
class _PhasePlane:
    """Constraint geometry in the (s, x = sdot^2) plane for velocity and acceleration."""

    def __init__(self, path, bounds: JointBounds):
        self.path, self.V, self.A = path, bounds.v, bounds.a
        if isinstance(path, PolynomialPath):          # fast path: no per-call validation
            self._c1 = path.derivative_coefficients(1)
            self._c2 = path.derivative_coefficients(2)
            self._scalar = [(list(self._c1[::-1, i]), list(self._c2[::-1, i]), float(self.A[i]))
                            for i in range(path.dof)]
        else:
            self._c1 = None

    def derivs(self, s):
        s = np.asarray(s, dtype=float)
        if self._c1 is None:
            return self.path(s, 1), self.path(s, 2)
        pv = np.polynomial.polynomial.polyval
        return pv(s, self._c1).T, pv(s, self._c2).T

    def mvc_terms(self, s):
        r"""Every bound on :math:`x` as a row ``(k, len(s))``: one per joint for the
        velocity bounds, then the acceleration bounds (joints at rest on the path,
        then each ordered pair of joints)."""
        s = np.atleast_1d(np.asarray(s, dtype=float))
        d1, d2 = self.derivs(s)
        n = d1.shape[-1]
        rows = []
        with np.errstate(divide="ignore", invalid="ignore"):
            for i in range(n):
                rows.append(np.where(d1[:, i] != 0, (self.V[i] / d1[:, i]) ** 2, np.inf))
            for i in range(n):
                rows.append(np.where((d1[:, i] == 0) & (d2[:, i] != 0),
                                     self.A[i] / np.abs(d2[:, i]), np.inf))
            for i in range(n):
                for j in range(n):
                    if i != j:
                        c = d2[:, i] / d1[:, i] - d2[:, j] / d1[:, j]
                        lim = (self.A[i] / np.abs(d1[:, i]) + self.A[j] / np.abs(d1[:, j])) / -c
                        rows.append(np.where(np.isfinite(c) & (c < 0), lim, np.inf))
        return np.array(rows)

    def mvc(self, s):
        r"""Maximum velocity curve :math:`x_{max}(s)` (velocity and acceleration parts)."""
        return np.min(self.mvc_terms(s), axis=0)

    def accel_ranges(self, s, x):
        r"""``(u_min, u_max)`` of :math:`\ddot s` allowed at each (s, x), vectorised."""
        lo, hi = self.accel_candidates(s, x)
        return np.max(lo, axis=-1), np.min(hi, axis=-1)

    def accel_candidates(self, s, x):
        r"""Per-joint lower and upper bounds on :math:`\ddot s`, each ``(len(s), n)``."""
        d1, d2 = self.derivs(np.atleast_1d(s))
        x = np.asarray(x, dtype=float)[..., None]
        with np.errstate(divide="ignore", invalid="ignore"):
            lo = (-self.A * np.sign(d1) - d2 * x) / d1
            hi = (self.A * np.sign(d1) - d2 * x) / d1
        zero = d1 == 0
        return (np.where(zero, -np.inf, np.minimum(lo, hi)),
                np.where(zero, np.inf, np.maximum(lo, hi)))

    def minimax_accel(self, s: float, x: float) -> float:
        r"""The :math:`\ddot s` minimising :math:`\max_i |q_i'\ddot s + q_i'' x| / A_i`
        (convex, piecewise linear: the minimum is at a crossing of two pieces)."""
        d1, d2 = self.derivs(np.array([s]))
        a, b = d1[0] / self.A, d2[0] * x / self.A
        cand = [0.0]
        for i in range(a.size):
            if a[i] != 0:
                cand.append(-b[i] / a[i])
            for j in range(i + 1, a.size):
                for sg in (1.0, -1.0):
                    den = a[i] - sg * a[j]
                    if den != 0:
                        cand.append((sg * b[j] - b[i]) / den)
        cand = np.array(cand)
        worst = np.max(np.abs(a[None] * cand[:, None] + b[None]), axis=1)
        return float(cand[int(np.argmin(worst))])

    def accel_range(self, s, x):
        r"""Scalar ``(u_min, u_max)`` at one (s, x): plain floats, the ODE's hot path."""
        s = float(np.asarray(s).reshape(-1)[0])
        if self._c1 is None:
            lo, hi = self.accel_ranges(s, x)
            return float(lo[0]), float(hi[0])
        lo, hi = -math.inf, math.inf
        for c1, c2, A in self._scalar:
            d1 = 0.0
            for c in c1:
                d1 = d1 * s + c
            d2 = 0.0
            for c in c2:
                d2 = d2 * s + c
            if d1 == 0.0:
                continue
            a, b = (-A - d2 * x) / d1, (A - d2 * x) / d1
            if d1 < 0:
                a, b = b, a
            lo, hi = max(lo, a), min(hi, b)
        return lo, hi


@dataclass(frozen=True)
class PhasePlaneResult:
    r"""Optimal :math:`\dot s(s)` along a fixed path under velocity and acceleration bounds."""

    T: float
    status: str
    s: np.ndarray = field(repr=False)
    sdot: np.ndarray = field(repr=False)
    switching_points: tuple[float, ...] = ()
    profile: object = field(default=None, repr=False)
    mvc: object = field(default=None, repr=False)
    message: str = ""
    path: object = field(default=None, repr=False)
    sddot: object = field(default=None, repr=False)
    breakpoints: tuple = ()

    def trajectory(self, n: int = 4000):
        r"""The optimal motion as a trajectory: :math:`t(s)` integrated piece by piece
        (Gauss-Legendre), :math:`s(t)` a cubic Hermite spline through
        :math:`(t_k, s_k, \dot s_k)`, and :math:`\dot q = q'\dot s(s)`,
        :math:`\ddot q = q''\dot s^2 + q'\ddot s(s)` from the profile itself."""
        from scipy.interpolate import CubicHermiteSpline

        from ..grids import gridpoints
        from ..trajectory import FunctionTrajectory

        sk = np.unique(np.concatenate([gridpoints(n, "chebyshev"),
                                       np.asarray(self.breakpoints, dtype=float)]))
        dt = _piece_times(lambda s: self.profile(s) ** 2, sk)
        tk = np.concatenate([[0.0], np.cumsum(dt)])
        spline = CubicHermiteSpline(tk, sk, self.profile(sk))
        path, prof, acc = self.path, self.profile, self.sddot

        def f(t, order):
            t = np.atleast_1d(t)
            s = np.clip(spline(t), 0.0, 1.0)
            if order == 0:
                return path(s)
            sd = prof(s)[:, None]
            if order == 1:
                return path(s, 1) * sd
            return path(s, 2) * sd**2 + path(s, 1) * acc(s)[:, None]

        return FunctionTrajectory(f, float(tk[-1]), path.dof, 2, tuple(tk[1:-1]))


def _integrate(pp, s0, x0, direction, rtol):
    """Max-accel (direction +1) or max-decel (-1, backwards) curve from (s0, x0)."""
    end = 1.0 if direction > 0 else 0.0
    if abs(end - s0) < 1e-15:
        return None

    def rhs(s, x):
        lo, hi = pp.accel_range(s, max(x[0], 0.0))
        return [2 * (hi if direction > 0 else lo)]

    def hit(s, x):
        if abs(s - s0) < 1e-10:
            return -1.0
        return x[0] - float(pp.mvc(s)[0]) * (1 + 1e-12)

    hit.terminal, hit.direction = True, 1

    def floor(s, x):
        return x[0] + 1e-300 if abs(s - s0) > 1e-10 else 1.0

    floor.terminal, floor.direction = True, -1
    sol = solve_ivp(rhs, (s0, end), [x0], method="DOP853", rtol=rtol, atol=1e-13,
                    dense_output=True, events=(hit, floor))
    # A failed step (the bound on sddot blows up where some q_i' -> 0 above the MVC)
    # ends the curve where it stopped, as a hit does: the switching points beyond it
    # start the next curves.  Only a curve that made no progress at all is an error.
    if not sol.success and (sol.sol is None or len(sol.t) < 2):
        raise InfeasibleBoundsError(f"phase plane: integration failed ({sol.message})")
    s_end = float(sol.t[-1])
    return (min(s0, s_end), max(s0, s_end), sol.sol, direction)


def phase_plane(path, bounds: JointBounds, *, grid: int = 2001,
                rtol: float = 1e-11) -> PhasePlaneResult:
    r"""Time-optimal rest-to-rest :math:`\dot s(s)` under velocity and acceleration bounds.

    The optimal :math:`x^*(s) = \dot s^2` is the lower envelope of the maximum
    velocity curve (MVC), the maximum-acceleration curve from :math:`(0, 0)`,
    the maximum-deceleration curve into :math:`(1, 0)`, and the curves started
    at the switching points on the MVC: points where the MVC slope leaves the
    admissible cone :math:`[2\ddot s_{min}, 2\ddot s_{max}]`, located on a grid of
    ``grid`` points and refined by bisection.  Each integrated curve bounds every
    feasible profile on its domain (comparison theorem), and the envelope is
    feasible.  :math:`T = \int_0^1 ds / \sqrt{x^*(s)}` by adaptive quadrature.

    Returns
    -------
    PhasePlaneResult
        ``status`` is ``"optimal"``; bounds that leave no motion raise
        :class:`InfeasibleBoundsError`.
    """
    if not isinstance(bounds, JointBounds):
        raise InvalidInputError("bounds: expected JointBounds")
    if not np.all(np.isfinite(bounds.a)):
        raise InvalidInputError("bounds: the phase-plane reference needs finite acceleration "
                                "bounds for every joint; use min_time_velocity otherwise")
    pp = _PhasePlane(path, bounds)
    sg = np.linspace(0, 1, grid)
    mvc_g = pp.mvc(sg)
    if np.any(mvc_g <= 0):
        raise InfeasibleBoundsError("bounds: the maximum velocity curve touches zero")
    h = 1e-7

    def gaps(s):
        """MVC one-sided slopes minus the admissible slopes, vectorised over s:
        forward (slope to the right - 2 u_max) and backward (slope to the left - 2 u_min)."""
        s = np.clip(np.atleast_1d(s), h, 1 - h)
        x = pp.mvc(s)
        lo, hi = pp.accel_ranges(s, x)
        return (pp.mvc(s + h) - x) / h - 2 * hi, (x - pp.mvc(s - h)) / h - 2 * lo

    gf, gb = gaps(sg)
    starts, ends = [], []
    for k in range(grid - 1):
        if gf[k] <= 0 < gf[k + 1]:
            starts.append(brentq(lambda s: gaps(s)[0][0], sg[k], sg[k + 1], xtol=1e-13))
        if gb[k] < 0 <= gb[k + 1]:
            ends.append(brentq(lambda s: gaps(s)[1][0], sg[k], sg[k + 1], xtol=1e-13))
    curves = [c for c in (_integrate(pp, 0.0, 0.0, +1, rtol), _integrate(pp, 1.0, 0.0, -1, rtol))
              if c is not None]
    # From every switching point, on both of its sides, integrate both ways: every
    # curve started on the MVC bounds all feasible profiles on its domain, so extra
    # curves are harmless, and at a kink of the MVC (e.g. where some q_i' = 0) the
    # segment that needs the curve may lie on either side of the bracketed point.
    eps = 1e-9
    merged = []
    for s0 in sorted(set(starts) | set(ends)):       # one kink is bracketed twice
        if not merged or s0 - merged[-1][-1] > 1e-7:
            merged.append([s0])
        else:
            merged[-1].append(s0)
    for group in merged:
        for s1 in (max(group[0] - eps, 0.0), min(group[-1] + eps, 1.0)):
            x1 = float(pp.mvc(s1)[0])
            g_f, g_b = (float(v[0]) for v in gaps(s1))
            for direction in (+1, -1):
                # a curve that would leave the MVC upwards at once bounds nothing
                if (direction > 0 and g_f <= 0) or (direction < 0 and g_b >= 0):
                    continue
                c = _integrate(pp, s1, x1, direction, rtol)
                if c is not None and c[1] - c[0] > 1e-12:
                    curves.append(c)

    def profile(s):
        s = np.atleast_1d(np.asarray(s, dtype=float))
        x = pp.mvc(s)
        for lo, hi, f, _ in curves:
            m = (s >= lo) & (s <= hi)
            if np.any(m):
                x = np.where(m, np.minimum(x, np.maximum(f(np.where(m, s, lo))[0], 0.0)), x)
        return x

    # pieces of the envelope: where its active member changes, refined by Brent
    fine = np.linspace(0, 1, 4001)

    def member(k, s):
        """Envelope member k (0: the MVC, k >= 1: curve k-1; inf off its domain)."""
        if k == 0:
            return pp.mvc(s)
        lo, hi, f, _ = curves[k - 1]
        m = (s >= lo) & (s <= hi)
        return np.where(m, np.maximum(f(np.clip(s, lo, hi))[0], 0.0), np.inf)

    def members(s):
        s = np.atleast_1d(np.asarray(s, dtype=float))
        return np.array([member(k, s) for k in range(len(curves) + 1)])

    pts = {0.0, 1.0, *starts, *ends, *[c[0] for c in curves], *[c[1] for c in curves]}
    def along_lo(s):
        """Per-joint bounds on sddot along the envelope: the joint that limits an
        integrated curve changes at a kink of x''(s)."""
        return -pp.accel_candidates(s, profile(s))[0].T

    def along_hi(s):
        return pp.accel_candidates(s, profile(s))[1].T

    def pair(fun, i, j):
        if fun is members:                     # evaluate only the two members compared
            return lambda x: float(member(i, np.array([x]))[0] - member(j, np.array([x]))[0])
        return lambda x: float(np.subtract(*fun(x)[[i, j], 0]))

    for fun in (members, pp.mvc_terms, along_lo, along_hi):   # all kinks of the integrand
        act = np.argmin(fun(fine), axis=0)
        for k in np.flatnonzero(act[1:] != act[:-1]):
            i, j = act[k], act[k + 1]
            d = pair(fun, i, j)
            a, b = fine[k], fine[k + 1]
            if np.isfinite(d(a)) and np.isfinite(d(b)) and d(a) * d(b) < 0:
                pts.add(brentq(d, a, b, xtol=1e-14))
            else:
                pts.add(0.5 * (a + b))
    pts = sorted(p for p in pts if 0 <= p <= 1)
    T = _time_integral(profile, pts)
    xs = profile(fine)
    if not np.isfinite(T):
        raise InfeasibleBoundsError("bounds: the optimal profile reaches zero speed mid-path")
    err = abs(T - _time_integral(profile, pts, nodes=48))
    sw = tuple(sorted(starts + ends))

    def sddot(s):
        r""":math:`\ddot s(s)` of the optimal profile: the bang value on integrated
        curves, half the MVC slope where the profile slides along the MVC."""
        s = np.atleast_1d(np.asarray(s, dtype=float))
        M = members(s)
        act = np.argmin(M, axis=0)
        x = M[act, np.arange(s.size)]
        lo, hi = pp.accel_ranges(s, x)
        sp, sm = np.clip(s + h, 0, 1), np.clip(s - h, 0, 1)
        u = 0.5 * (pp.mvc(sp) - pp.mvc(sm)) / np.maximum(sp - sm, 1e-300)
        for k, c in enumerate(curves, start=1):
            u = np.where(act == k, hi if c[3] > 0 else lo, u)
        # the optimal sddot lies in the admissible interval at (s, x); the finite
        # difference of the MVC is only an estimate next to its sharp features
        # (zero-inertia points, where some q_i' = 0), so keep it inside
        u = np.clip(u, lo, np.maximum(lo, hi))
        for k in np.flatnonzero(lo > hi):       # empty by rounding, on the MVC next to
            u[k] = pp.minimax_accel(s[k], x[k])  # a zero-inertia point
        return u

    return PhasePlaneResult(float(T), "optimal", fine, np.sqrt(np.maximum(xs, 0)), sw,
                            lambda s: np.sqrt(np.maximum(profile(s), 0.0)),
                            lambda s: np.sqrt(pp.mvc(s)),
                            f"{len(curves)} curves, {len(sw)} switching points, quadrature "
                            f"error estimate {err:.1e}", path, sddot, tuple(pts))


def _time_integral(profile, pts, nodes: int = 96) -> float:
    r""":math:`\int_0^1 ds/\sqrt{x(s)}` by Gauss-Legendre on each piece.

    The first and last pieces use :math:`s = a + (b-a)\sigma^2` (resp. mirrored),
    which removes the :math:`1/\sqrt{s}` behaviour of rest-to-rest ends.
    """
    g, w = np.polynomial.legendre.leggauss(nodes)
    u, w = 0.5 * (g + 1), 0.5 * w                        # nodes on [0, 1]
    total = 0.0
    last = len(pts) - 2
    for k, (a, b) in enumerate(zip(pts[:-1], pts[1:])):
        if b - a <= 0:
            continue
        if k == 0:
            s, jac = a + (b - a) * u**2, 2 * (b - a) * u
        elif k == last:
            s, jac = b - (b - a) * u**2, 2 * (b - a) * u
        else:
            s, jac = a + (b - a) * u, np.full_like(u, b - a)
        x = profile(s)
        total += float(np.sum(w * jac / np.sqrt(np.maximum(x, 1e-300))))
    return total


def _piece_times(profile, pts, nodes: int = 12) -> np.ndarray:
    r"""Time spent on each piece ``[pts[k], pts[k+1]]`` (vectorised Gauss-Legendre, with
    the square-root substitution on the first and last piece)."""
    pts = np.asarray(pts, dtype=float)
    g, w = np.polynomial.legendre.leggauss(nodes)
    u, w = 0.5 * (g + 1), 0.5 * w
    a, b = pts[:-1, None], pts[1:, None]
    s = a + (b - a) * u[None]
    jac = np.broadcast_to(b - a, s.shape).copy()
    s[0], jac[0] = a[0] + (b[0] - a[0]) * u**2, 2 * (b[0] - a[0]) * u
    s[-1], jac[-1] = b[-1] - (b[-1] - a[-1]) * u**2, 2 * (b[-1] - a[-1]) * u
    x = profile(s.ravel()).reshape(s.shape)
    return np.sum(w * jac / np.sqrt(np.maximum(x, 1e-300)), axis=1)


def phase_plane_grid(path, bounds: JointBounds, n: int = 100_000) -> float:
    r"""Brute-force reference: forward-backward pass on ``n`` uniform intervals.

    On each interval :math:`x_{k+1} \le x_k + 2\Delta\,\ddot s_{max}(s_k, x_k)` forward and
    :math:`x_k \le x_{k+1} - 2\Delta\,\ddot s_{min}(s_{k+1}, x_{k+1})` backward, all under
    the MVC; time by the exact formula for constant :math:`\ddot s` per interval.
    First order in :math:`1/n`; independent of :func:`phase_plane`'s curve logic.
    """
    pp = _PhasePlane(path, bounds)
    s = np.linspace(0, 1, n + 1)
    ds = 1.0 / n
    xmax = pp.mvc(s)
    d1, d2 = pp.derivs(s)
    A = bounds.a

    def urange(k, x):
        with np.errstate(divide="ignore", invalid="ignore"):
            lo = (-A * np.sign(d1[k]) - d2[k] * x) / d1[k]
            hi = (A * np.sign(d1[k]) - d2[k] * x) / d1[k]
        z = d1[k] == 0
        return (np.max(np.where(z, -np.inf, np.minimum(lo, hi))),
                np.min(np.where(z, np.inf, np.maximum(lo, hi))))

    x = np.zeros(n + 1)
    for k in range(n):
        x[k + 1] = min(xmax[k + 1], x[k] + 2 * ds * urange(k, x[k])[1])
    x[n] = 0.0
    for k in range(n - 1, -1, -1):
        x[k] = min(x[k], x[k + 1] - 2 * ds * urange(k + 1, x[k + 1])[0])
    v = np.sqrt(np.maximum(x, 0))
    return float(np.sum(2 * ds / (v[1:] + v[:-1])))
