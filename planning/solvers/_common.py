r"""What the grid solvers (toppra, casadi fixed path) share.

* :func:`check_inputs`: any :class:`~planning.paths.Path` (exact or a
  :class:`~planning.paths.CallablePath`), bounds of the same joint count.
* :class:`SolverPath`: the path handed to the solvers, on :math:`u \in [0, 1]`,
  with the path's breakpoints mapped to :math:`u`.  Away from monotone stop
  points it is the path itself, linearly rescaled.
* The repair between gridpoints (:func:`interval_ratios`, :func:`tighten`,
  :func:`worst_rows`) and the adaptive grid (:func:`adaptive_indicator`,
  :func:`adaptive_grid`, :func:`mixed_grid`): a feasible profile with constant
  :math:`\ddot u` per interval loses time of order :math:`h^2` per interval on an
  acceleration-limited arc (first order in total, whatever the rows imposed), so the
  default grid puts its nodes where a coarse solve shows that loss.

Monotone stop points
--------------------
At an interior :math:`s^*` where every :math:`q_i'` vanishes to even order
:math:`m` (the leading term :math:`e_{m+1}(s - s^*)^{m+1}` keeps its direction:
the path does not reverse), the time-optimal motion passes through with
:math:`\dot s \to \infty`, which no grid on :math:`b = \dot s^2` represents.
Inside a window :math:`|s - s^*| \le w` the path is reparametrised by a map
:math:`\sigma(\tau)`, :math:`\tau = s - s^*`, with
:math:`d\sigma/d\tau = \alpha(m+1)\tau^m f(\tau)\varphi(\tau)`, :math:`\alpha =
w^{-m}/(m+1)`: :math:`f = \hat e\cdot q'/(|e_{m+1}|(m+1)\tau^m)` is the path's speed
along the stop's direction :math:`\hat e = e_{m+1}/|e_{m+1}|` divided by its leading
term (:math:`f(0) = 1`), and :math:`\varphi = 1 + c(|\tau|/w)^{m+1}`, one c per side,
makes :math:`ds/d\sigma = 1` at the window edges (the map is :math:`C^1`; the edges
become breakpoints where :math:`d^2q/d\sigma^2` may jump);
:class:`~planning.solvers._window.StopWindow`.  :math:`dq/d\sigma = (q'/\tau^m) /
(\alpha(m+1)f\varphi)` is finite and non-zero at :math:`\sigma^*`: the solvers see an
ordinary point, and the trajectory :math:`q(s(\sigma(t)))` is the same motion.  Inside
the window the path is evaluated from its exact Taylor expansion about :math:`s^*`, the
factors :math:`\tau^m` divided out analytically (no cancellation).

Why this map: its :math:`d^2q/d\sigma^2` is :math:`(N_\perp\varphi/\tau^m -
(q'/\tau^m) f\varphi'/\tau^m)/(\dots)` with :math:`N = (q'/\tau^m)'f - (q'/\tau^m)f'`,
whose :math:`\hat e` component is exactly zero; :math:`\varphi'/\tau^m` is a constant.  So
:math:`d^2q/d\sigma^2` is bounded unless the path leaves the line :math:`\hat e` at
:math:`s^*` (:math:`N_\perp \ne 0`: infinite joint-space curvature, the motion must
slow down, and the solvers see that from the samples).  The plain power map
:math:`\sigma - \sigma^* = \alpha\,\mathrm{sign}(\tau)|\tau|^{m+1}` (used before; it is
this map with f = 1) has :math:`d^2q/d\sigma^2 \sim |\tau|^{-m}` for every term of q of
degree :math:`> m + 1`, curved or not: on the 1-DoF quartic :math:`q' = (s-.3)^2(s-.7)`
(V = A = 1) the repaired casadi output then exceeded the acceleration bound by 539 %
between its nodes (FAILED by verify()), toppra's default was +15.7 %; with this map
+3.4e-4 and +7.3e-4 (verified).  A global arc length (:mod:`planning.solvers._arc`) does
not remove the singularity: :math:`|q'| \to 0` at the stop makes its :math:`dq/d\sigma`
vanish (regularised) or its map singular there, so it is applied on top of this map.
For pieces of degree :math:`\le m + 1` (every cubic) f = 1, c = 0 and the map is the
power map (closed forms, bit-identical): :math:`q(\sigma)` is linear near :math:`s^*`.
The window is halved until f is within [1/2, 2] on it
(:func:`~planning.solvers._window.window_width`: the map is monotone).  At a reversal (odd
:math:`m`) the motion has to stop and nothing is changed.  Stop points at a breakpoint
are reparametrised only when both sides have the same even order and the same leading
coefficient.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..bounds import JointBounds
from ..errors import InvalidInputError
from ..paths import as_path
from ..results import MinTimeResult, Status
from ..verify import verify
from ._window import StopWindow, window_width

#: Relative size under which a Taylor coefficient of q' counts as zero (stop detection).
STOP_TOL = 1e-7
#: Samples per grid interval when measuring the overshoot between gridpoints.
SAMPLES_PER_INTERVAL = 13
#: A repaired profile aims at peak/bound <= 1 - REPAIR_MARGIN (sampling error margin).
REPAIR_MARGIN = 1e-8
#: Repair acts on an interval whose measured peak/bound exceeds 1 + REPAIR_TRIGGER
#: (10x below the verifier's default tolerance 1e-6).
REPAIR_TRIGGER = 1e-7
#: After the last allowed re-solve, a residual peak/bound - 1 up to this (the verifier's
#: default tolerance) is accepted; above it the result is FAILED.
RESIDUAL_TOL = 1e-6


def verified_or_failed(res, bounds: JointBounds):
    """The last line of defence of a repaired output: :func:`planning.verify.verify` (exact
    peak search, derivative consistency) on the trajectory before it is reported as a
    success.  One that ``verify`` rejects, because a singular reparametrisation hid a peak
    from the repair's sampled check, is returned as ``Status.FAILED`` with T None and
    verify's reasons; its trajectory stays in ``details["unverified"]`` (tens of ms)."""
    if not res.ok or res.trajectory is None:
        return res
    rep = verify(res.trajectory, bounds)
    if rep.feasible:
        return res
    why = "; ".join(rep.reasons) or f"worst violation {rep.worst_violation}"
    return MinTimeResult(res.method, Status.FAILED, None, solve_time_s=res.solve_time_s,
                         iterations=res.iterations,
                         message=f"output rejected by verify(): {why} ({res.message})",
                         details={**res.details, "unverified": res.trajectory,
                                  "T_unverified": res.T})


def check_inputs(path, bounds, method: str):
    r"""``path`` as a Path and ``bounds`` checked against its joint count."""
    path = as_path(path)
    if not isinstance(bounds, JointBounds):
        raise InvalidInputError(f"bounds: expected JointBounds, got {type(bounds).__name__}")
    if bounds.n != path.dof:
        raise InvalidInputError(f"bounds: {bounds.n} joints for a {path.dof}-joint path "
                                f"({method})")
    return path


# ----------------------------------------------------------------- stop points
@dataclass(frozen=True)
class Stop:
    r"""A monotone stop point: :math:`s^*`, order ``m`` of the zero of q', window
    half-width ``w`` and the Taylor coefficients about :math:`s^*` on each side."""

    s: float
    m: int
    w: float
    left: np.ndarray
    right: np.ndarray

    @property
    def alpha(self) -> float:
        return self.w ** (-self.m) / (self.m + 1)


def _shift(coef: np.ndarray, x: float) -> np.ndarray:
    r"""Ascending coefficients of the same polynomial in :math:`\tau = u - x`."""
    deg = coef.shape[0] - 1
    out = np.zeros_like(coef)
    from math import comb
    for j in range(deg + 1):
        for k in range(j + 1):
            out[k] += coef[j] * comb(j, k) * x ** (j - k)
    return out


def _zero_order(e: np.ndarray, ell: float) -> int:
    r"""Order m of the zero of q' at the expansion point (e ascending in tau)."""
    mags = np.array([np.max(np.abs(e[k])) * ell ** k for k in range(e.shape[0])])
    ref = max(np.max(mags[1:]) if mags.size > 1 else 0.0, 1e-300)
    for k in range(1, e.shape[0]):
        if mags[k] > STOP_TOL * ref:
            return k - 1
    return e.shape[0]


def _candidates(piece, joints=None, orders=(1, 2)):
    h = piece.s_b - piece.s_a
    out = []
    for i in range(piece.coef.shape[1]) if joints is None else joints:
        for order in orders:
            p = piece.joint(i, order)
            c = np.trim_zeros(p.coef, "b")
            if c.size < 2:
                continue
            for r in np.atleast_1d(np.polynomial.Polynomial(c).roots()):
                if abs(r.imag) <= 1e-6 * h and -1e-9 * h <= r.real <= h * (1 + 1e-9):
                    out.append(float(np.clip(r.real, 0.0, h)))
    return out


def _stop_in_piece(piece, x, m1, m_ok):
    r"""``(x, m, e)`` if all q' vanish at local ``x`` (polished), else None."""
    h = piece.s_b - piece.s_a
    e = _shift(piece.coef, x)
    if e.shape[0] < 2:
        return None
    act = m1 > 0
    if np.any(np.abs(e[1, act]) > 1e-8 * m1[act]):
        return None
    m = _zero_order(e[:, act], h)
    if m < 1 or m >= e.shape[0] - 1 or not m_ok(m):
        return None
    # polish: the simple root of q^{(m)} of the joint with the largest leading term
    i = int(np.argmax(np.abs(e[m + 1]) * act))
    poly = piece.joint(i, m)
    dpoly = poly.deriv()
    for _ in range(3):
        d = dpoly(x)
        if d != 0:
            x = float(np.clip(x - poly(x) / d, 0.0, h))
    e = _shift(piece.coef, x)
    e[1:m + 1] = 0.0
    return x, m, e


def _speed_scale(path, pieces) -> np.ndarray:
    r"""Per joint, the largest :math:`|q_i'|` on 9 samples of every piece: the scale of the
    stop tests (relative 1e-8; the exact maximum, a root search, cost 4 of toppra's 50 ms
    on a 6-DoF spline)."""
    x = np.linspace(0.0, 1.0, 9)
    s = np.concatenate([p.s_a + (p.s_b - p.s_a) * x for p in pieces])
    return np.max(np.abs(path(np.clip(s, *path.s_range), 1)), axis=0)


def monotone_stops(path) -> list[Stop]:
    r"""Interior monotone stop points of an exact path (empty for other paths)."""
    pieces = getattr(path, "pieces", None)
    if pieces is None:
        return []
    m1 = _speed_scale(path, pieces)
    if not np.any(m1 > 0):
        return []
    s0, s1 = path.s_range
    found = []            # (s, m, left coef, right coef, lo, hi): window limits
    for p in pieces:
        h = p.s_b - p.s_a
        # a stop needs q_i' = 0 for every joint, so the roots of one moving joint's q' and
        # q'' (a double root may come out as a complex pair) are the only candidates
        lead = int(np.argmax(np.max(np.abs(p.coef[1:]), axis=0)))    # moves in this piece
        xs = sorted(set(round(x / h, 9) * h for x in _candidates(p, (lead,))))
        for x in xs:
            if x <= 1e-9 * h or x >= h * (1 - 1e-9):
                continue                   # at a breakpoint: handled below
            st = _stop_in_piece(p, x, m1, lambda m: m % 2 == 0)
            if st is not None:
                x, m, e = st
                found.append((p.s_a + x, m, e, e, p.s_a, p.s_b))
    for k in range(len(pieces) - 1):       # interior breakpoints
        pl, pr = pieces[k], pieces[k + 1]
        sl = _stop_in_piece(pl, pl.s_b - pl.s_a, m1, lambda m: m % 2 == 0)
        sr = _stop_in_piece(pr, 0.0, m1, lambda m: m % 2 == 0)
        if sl is None or sr is None or sl[1] != sr[1]:
            continue
        m = sl[1]
        el, er = sl[2], sr[2]
        el[:m + 1] = er[:m + 1] = 0.0
        lead = np.max(np.abs(er[m + 1]))
        if np.max(np.abs(el[m + 1] - er[m + 1])) > 1e-9 * max(lead, 1e-300):
            continue
        el[0] = er[0] = pr.coef[0]
        found.append((pr.s_a, m, el, er, pl.s_a, pr.s_b))
    found.sort(key=lambda f: f[0])
    merged = []
    for f in found:                        # the same stop from several candidate roots
        if not merged or f[0] - merged[-1][0] > 1e-7 * (s1 - s0):
            merged.append(f)
    found = merged
    stops = []
    for j, (s, m, el, er, lo, hi) in enumerate(found):
        gaps = [s - lo, hi - s]
        if j:
            gaps.append(s - found[j - 1][0])
        if j + 1 < len(found):
            gaps.append(found[j + 1][0] - s)
        w = window_width(m, 0.5 * min(gaps), el, er)
        if w > 0:
            stops.append(Stop(float(s), int(m), float(w), el, er))
    return stops


# ----------------------------------------------------------------- solver path
class SolverPath:
    r"""The path as the grid solvers see it: parameter :math:`u \in [0, 1]`.

    ``s_of_u`` maps back to the original parameter; ``breakpoints`` are the
    original breakpoints, the stop windows' edges and the stop points, in :math:`u`.
    Derivatives up to order 2.
    """

    def __init__(self, path, stops=()):
        self.path = path
        self.stops = tuple(stops)
        self.dof = path.dof
        s0, s1 = path.s_range
        # segments in s: linear pieces and windows, with their sigma offsets
        edges, sig = [s0], [0.0]
        self._win = []                      # (sigma_c, window map)
        for st in self.stops:
            a = st.s - st.w
            sig.append(sig[-1] + (a - edges[-1]))
            edges.append(a)
            win = StopWindow(0.0, st)
            sc = sig[-1] + win.hl
            win.sc = sc
            self._win.append((sc, win))
            edges.append(st.s + st.w)
            sig.append(sc + win.hr)
        sig.append(sig[-1] + (s1 - edges[-1]))
        edges.append(s1)
        self._edges, self._sig = np.array(edges), np.array(sig)
        self.length = float(sig[-1])        # sigma range [0, length]
        bps = [self.u_of_s(b) for b in path.breakpoints]
        bps += [x / self.length for x in self._sig]
        bps += [sc / self.length for sc, _ in self._win]
        self.breakpoints = tuple(sorted({min(max(float(b), 0.0), 1.0) for b in bps}))
        self.s_range = (0.0, 1.0)
        self.exact = getattr(path, "pieces", None) is not None

    def u_of_s(self, s: float) -> float:
        s = float(s)
        for sc, win in self._win:
            if abs(s - win.st.s) <= win.st.w:
                return (sc + win.u_sigma(s - win.st.s)) / self.length
        k = int(np.clip(np.searchsorted(self._edges, s, side="right") - 1, 0,
                        self._edges.size - 2))
        return (self._sig[k] + (s - self._edges[k])) / self.length

    def s_of_u(self, u) -> np.ndarray:
        sigma = np.asarray(u, float) * self.length
        s = np.interp(sigma, self._sig, self._edges)        # exact on the linear parts
        for sc, win in self._win:
            inside = (sigma - sc >= -win.hl) & (sigma - sc <= win.hr)
            s[inside] = win.st.s + win.tau(sigma[inside] - sc)
        return s

    def __call__(self, u, order: int = 0) -> np.ndarray:
        if order not in (0, 1, 2):
            raise InvalidInputError(f"order: the solver path has derivatives 0..2, got {order}")
        u = np.asarray(u, float)
        shape = u.shape
        u = np.clip(u.reshape(-1), 0.0, 1.0)
        s = np.clip(self.s_of_u(u), *self.path.s_range)
        out = self.path(s, order).reshape(u.size, self.dof) * self.length ** order
        sigma = u * self.length
        for sc, win in self._win:
            # right-continuous at the window edges, like PPoly
            inside = (sigma >= sc - win.hl) & (sigma < sc + win.hr)
            if np.any(inside):
                out[inside] = self._window(win, s[inside] - win.st.s, order) \
                    * self.length ** order
        return out.reshape(shape + (self.dof,))

    @staticmethod
    def _window(win: StopWindow, tau: np.ndarray, order: int) -> np.ndarray:
        st = win.st
        m, al = st.m, st.alpha
        if order > 0 and not win.power:
            return win.derivs(tau, order)
        out = np.zeros((tau.size, st.left.shape[1]))
        for side, e in ((tau < 0, st.left), (tau >= 0, st.right)):
            t = tau[side][:, None]
            if order == 0:
                out[side] = sum(e[k] * t ** k for k in range(e.shape[0]))
                continue
            tt = np.where(np.abs(t) > 0, t, 0.0)
            acc = np.zeros((t.shape[0], e.shape[1]))
            for k in range(m + 1, e.shape[0]):
                if order == 1:
                    acc = acc + k * e[k] * tt ** (k - 1 - m)
                elif k >= m + 2:
                    p = k - 2 - 2 * m
                    tg = tt if p >= 0 else np.where(np.abs(tt) > 1e-9 * st.w, tt,
                                                    1e-9 * st.w)
                    acc = acc + k * (k - 1 - m) * e[k] * tg ** p
            out[side] = acc / (al * (m + 1)) ** order
        return out


def solver_path(path) -> SolverPath:
    return SolverPath(path, monotone_stops(path))


def grid_with_breakpoints(g: np.ndarray, breakpoints) -> np.ndarray:
    r"""Grid ``g`` on [0, 1] with the breakpoints inserted; grid points closer than a
    quarter of the local spacing to a breakpoint are dropped."""
    bps = np.array([b for b in breakpoints if 0.0 < b < 1.0])
    if bps.size == 0:
        return g
    keep = np.ones(g.size, bool)
    for b in bps:
        k = int(np.searchsorted(g, b))
        for j in (k - 1, k):
            if 0 < j < g.size - 1:
                hloc = g[min(j + 1, g.size - 1)] - g[max(j - 1, 0)]
                if abs(g[j] - b) < 0.125 * hloc:
                    keep[j] = False
    out = np.unique(np.concatenate([g[keep], bps]))
    return out


def time_scale(P: SolverPath, bounds: JointBounds, u: np.ndarray) -> float:
    r"""A rough motion time [s]: the solvers work on the parameter :math:`w = \lambda u`,
    :math:`\lambda` this time, so that :math:`\dot w^2 = O(1)` whatever the bounds' scale."""
    um = 0.5 * (u[:-1] + u[1:])
    du = np.diff(u)
    d1 = np.abs(P(um, 1))
    with np.errstate(divide="ignore", invalid="ignore"):
        tv = float(np.sum(du * np.max(d1 / bounds.v, axis=1)))
        ta = 0.0
        if bounds.has_acceleration:
            dist = np.sum(du[:, None] * d1, axis=0)
            fin = np.isfinite(bounds.a)
            ta = float(2 * np.sqrt(np.max(dist[fin] / bounds.a[fin])))
    T = max(tv, ta)
    return T if np.isfinite(T) and T > 0 else 1.0


# ----------------------------------------------------------------- overshoot
def _vertices(R: np.ndarray):
    r"""Every interior sample of ``R`` (intervals, samples, joints) that is a local
    maximum, with the vertex of the parabola through it and its two neighbours:
    ``(interval, sample, joint, vertex)`` arrays (only the vertices inside the three
    samples' span of a downward parabola)."""
    y0, y1, y2 = R[:, :-2], R[:, 1:-1], R[:, 2:]
    k = np.nonzero((y1 > y0) & (y1 >= y2))
    a, m, c = y0[k], y1[k], y2[k]
    den = a - 2 * m + c
    with np.errstate(divide="ignore", invalid="ignore"):
        vert = m - 0.125 * (c - a) ** 2 / den
        off = 0.5 * (a - c) / den                    # vertex offset, in samples
    ok = (den < 0) & np.isfinite(vert) & (np.abs(off) <= 1.0)
    return k[0][ok], k[1][ok] + 1, k[2][ok], vert[ok]


def _peak(R: np.ndarray) -> np.ndarray:
    r"""Largest value along axis 1 of samples ``R`` (intervals, samples, joints), refined
    by the vertex of the parabola through each local maximum and its neighbours (every
    one, not only the largest sample's: measured, an interval of s5_19 in the arc-length
    map had its largest sample at an end, 0.9999976, and an interior bump to 1.000018
    between two samples)."""
    out = np.max(R, axis=(1, 2))
    i, _, _, v = _vertices(R)
    np.maximum.at(out, i, v)
    return out


def _best_samples(R: np.ndarray) -> np.ndarray:
    r"""Per interval of ``R`` (intervals, samples, joints), the sample with the largest value
    or local vertex (:func:`_vertices`), over all joints."""
    flat = np.max(R, axis=2)
    i, j, _, v = _vertices(R)
    np.maximum.at(flat, (i, j), v)
    return np.argmax(flat, axis=1)


def _profile_ratios(P, u, b, bounds, k, tt, kind):
    r"""peak/bound ratios (m, s, dof) of velocity or acceleration on intervals ``k`` at the
    local parameters ``tt`` (m, s) of the constant-:math:`\ddot u` profile."""
    h = (u[1:] - u[:-1])[k]
    pts = u[k][:, None] + h[:, None] * tt
    b0, b1 = b[k], b[k + 1]
    bb = np.maximum(b0[:, None] + (b1 - b0)[:, None] * tt, 0.0)
    d1 = P(pts.ravel(), 1).reshape(pts.shape + (P.dof,))
    if kind == "v":
        return np.abs(d1) * np.sqrt(bb)[..., None] / bounds.v
    acc = ((b1 - b0) / (2 * h))[:, None, None]
    d2 = P(pts.ravel(), 2).reshape(pts.shape + (P.dof,))
    with np.errstate(invalid="ignore"):
        r = np.abs(d2 * bb[..., None] + d1 * acc) / bounds.a
    return np.where(np.isfinite(bounds.a), r, 0.0)


def interval_ratios(P, u: np.ndarray, sdot: np.ndarray, bounds: JointBounds,
                    samples: int = SAMPLES_PER_INTERVAL, zooms: int = 2):
    r"""Largest peak/bound of velocity and acceleration inside each grid interval of the
    constant-:math:`\ddot u` profile (:math:`b` linear in :math:`u`), sampled just inside
    both ends (so the one-sided path derivatives at breakpoints are used); on intervals
    the samples are refined by parabolas through every local maximum and, within 1 % of
    a bound, the best sample or vertex is zoomed into ``zooms`` times (9 points over its
    two neighbours' span)."""
    n = u.size - 1
    t = np.linspace(0.0, 1.0, samples)
    t[0], t[-1] = 1e-9, 1 - 1e-9
    b = sdot ** 2
    allk = np.arange(n)
    out = []
    for kind in ("v", "a"):
        if kind == "a" and not bounds.has_acceleration:
            out.append(np.zeros(n))
            continue
        R = _profile_ratios(P, u, b, bounds, allk, np.broadcast_to(t, (n, samples)), kind)
        r = _peak(R)
        near = np.flatnonzero(r > 0.99)
        if near.size:
            tt = np.broadcast_to(t, (near.size, samples))
            Rn = R[near]
            for _ in range(zooms):          # into the best sample or local vertex
                j = _best_samples(Rn)
                rows = np.arange(near.size)
                lo = tt[rows, np.maximum(j - 1, 0)]
                hi = tt[rows, np.minimum(j + 1, tt.shape[1] - 1)]
                tt = lo[:, None] + (hi - lo)[:, None] * np.linspace(0, 1, 9)[None]
                Rn = _profile_ratios(P, u, b, bounds, near, tt, kind)
                r[near] = np.maximum(r[near], _peak(Rn))
        out.append(r)
    return out[0], out[1]


def tighten(fv: np.ndarray, fa: np.ndarray, rv: np.ndarray, ra: np.ndarray) -> bool:
    r"""Per-interval bound factors: where the measured peak/bound exceeds 1, divide the
    factor by its square (aiming at :math:`1 - ` ``REPAIR_MARGIN``).  Returns whether anything
    changed."""
    lim = 1.0 - REPAIR_MARGIN
    changed = False
    for f, r in ((fv, rv), (fa, ra)):
        bad = r > 1.0 + REPAIR_TRIGGER
        if np.any(bad):
            f[bad] = f[bad] * (lim / r[bad]) ** 2      # over-correct: fewer re-solves
            changed = True
    return changed


def spread_to_neighbours(f: np.ndarray) -> None:
    r"""Give the neighbours of each tightened interval half its tightening (in log, the
    square root of its factor), in place.  A re-solve moves the profile, so the overshoot
    reappears next to the intervals just tightened; anticipating it saves a re-solve (on
    the 6-DoF spline: 1 re-solve instead of 2, T + 6e-7 relative)."""
    r = np.sqrt(f)
    f[1:] = np.minimum(f[1:], r[:-1])
    f[:-1] = np.minimum(f[:-1], r[1:])


def node_factors(f: np.ndarray) -> np.ndarray:
    r"""Per-node factor from per-interval factors: the smaller of the adjacent intervals."""
    out = np.ones(f.size + 1)
    out[:-1] = f
    out[1:] = np.minimum(out[1:], f)
    return out


CALLABLE_NOTE = ("path given as a function (no polynomial pieces): the solver works from "
                 "samples at the gridpoints, its accuracy is the grid's and the bounds "
                 "are checked only on samples between gridpoints")


def worst_rows(P, u: np.ndarray, sdot: np.ndarray, bounds: JointBounds, idx: np.ndarray,
               kind: str, samples: int = 65):
    r"""The constraint row at the worst point of each interval in ``idx`` (cutting planes).

    On interval k the constant-:math:`\ddot u` profile has :math:`b(t) = (1-t)b_k + t b_{k+1}`,
    :math:`t \in [0, 1]`, so each bound at a fixed point is linear in
    :math:`(a_k, b_k, b_{k+1})`, :math:`a_k = (b_{k+1} - b_k)/(2h_k)`:

    * ``kind="v"``: :math:`((1-t)b_k + t b_{k+1})\max_i(q_i'(u_t)/V_i)^2 \le 1`,
    * ``kind="a"``: :math:`|q_i'(u_t)a_k + q_i''(u_t)((1-t)b_k + t b_{k+1})|/A_i \le 1`
      for the worst joint i.

    The worst point is found on ``samples`` points (one-sided at the ends) and refined by
    the vertex of a parabola.  Returns ``(alpha, beta, gamma)`` (arrays over ``idx``, in
    the units of :math:`u`): the row is :math:`\alpha a_k + \beta b_k + \gamma b_{k+1}`.
    """
    idx = np.asarray(idx, int)
    h = (u[1:] - u[:-1])[idx]
    t = np.linspace(0.0, 1.0, samples)
    t[0], t[-1] = 1e-9, 1 - 1e-9
    b = sdot ** 2
    b0, b1 = b[idx], b[idx + 1]
    acc = (b1 - b0) / (2 * h)

    def ratios(tt):                                    # tt: (m, s) -> (m, s, dof)
        pts = u[idx][:, None] + h[:, None] * tt
        d1 = P(pts.ravel(), 1).reshape(pts.shape + (P.dof,))
        bb = np.maximum(b0[:, None] + (b1 - b0)[:, None] * tt, 0.0)
        if kind == "v":
            return np.abs(d1) * np.sqrt(bb)[..., None] / bounds.v, d1, None
        d2 = P(pts.ravel(), 2).reshape(pts.shape + (P.dof,))
        with np.errstate(invalid="ignore"):
            r = np.abs(d2 * bb[..., None] + d1 * acc[:, None, None]) / bounds.a
        return np.where(np.isfinite(bounds.a), r, 0.0), d1, d2

    R, _, _ = ratios(np.broadcast_to(t, (idx.size, samples)))
    flat = R.reshape(idx.size, -1).copy()               # the best sample or local vertex
    i, js, ji, v = _vertices(R)
    np.maximum.at(flat, (i, js * P.dof + ji), v)
    j = np.argmax(flat, axis=1)
    js, ji = np.divmod(j, P.dof)
    rows = np.arange(idx.size)
    tbest = t[js]
    inner = (js > 0) & (js < samples - 1)
    jc = np.clip(js, 1, samples - 2)
    y0, y1, y2 = R[rows, jc - 1, ji], R[rows, jc, ji], R[rows, jc + 1, ji]
    den = y0 - 2 * y1 + y2
    with np.errstate(divide="ignore", invalid="ignore"):
        off = 0.5 * (y0 - y2) / den
    ok = inner & (den < 0) & np.isfinite(off) & (np.abs(off) <= 1.0)
    tbest = np.where(ok, t[jc] + np.where(ok, off, 0.0) * (t[1] - t[0]), tbest)
    tbest = np.clip(tbest, 1e-9, 1 - 1e-9)
    _, d1, d2 = ratios(tbest[:, None])
    d1 = d1[:, 0][rows, ji]
    if kind == "v":
        w = (d1 / bounds.v[ji]) ** 2
        return np.zeros(idx.size), (1 - tbest) * w, tbest * w
    d2 = d2[:, 0][rows, ji]
    A = bounds.a[ji]
    return d1 / A, (1 - tbest) * d2 / A, tbest * d2 / A
