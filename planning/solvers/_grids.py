r"""Grids of the grid solvers: graded grids towards stop points, refinement by local
stiffness, and the adaptive grid of the V+A default (split from
:mod:`planning.solvers._common`)."""

from __future__ import annotations

import numpy as np

from ..bounds import JointBounds
from ..grids import gridpoints
from ._common import (
    SolverPath,
    _candidates,
    _speed_scale,
    grid_with_breakpoints,
)

# ----------------------------------------------------------------- graded grid
#: Geometric ratio and depth of the mesh grading towards a stop point (see graded_grid).
GRADE_RATIO = 0.5
GRADE_LEVELS = 14


def stop_points(path) -> list[float]:
    r"""Every :math:`s^*` (interior, in a piece or at a breakpoint) where all :math:`q_i'`
    vanish: reversals, cusps and monotone stops alike (exact paths; empty otherwise)."""
    pieces = getattr(path, "pieces", None)
    if pieces is None:
        return []
    m1 = _speed_scale(path, pieces)          # sampled: the scale of the 1e-8 test
    act = m1 > 0
    if not np.any(act):
        return []
    s0, s1 = path.s_range
    tol = 1e-8 * m1[act]
    out = []
    for p in pieces:
        h = p.s_b - p.s_a
        c = np.asarray(p.coef, float)
        k = np.arange(1, c.shape[0])
        d1c = k[:, None] * c[1:]                 # q' coefficients, ascending, all joints
        # all q_i' vanish at a stop: the roots of one moving joint's q' (and q'', as a
        # double root may come out as a complex pair) are the only candidates
        lead = int(np.argmax(np.max(np.abs(c[1:]), axis=0)))
        xs = np.array(_candidates(p, (lead,)) + [0.0, h])   # and the piece ends
        d1 = (xs[:, None] ** (k - 1)) @ d1c
        hit = np.all(np.abs(d1[:, act]) <= tol, axis=1)
        out += [p.s_a + float(x) for x in xs[hit]]
    out = sorted(s for s in out if s0 + 1e-9 * (s1 - s0) < s < s1 - 1e-9 * (s1 - s0))
    merged = []
    for s in out:
        if not merged or s - merged[-1] > 1e-7 * (s1 - s0):
            merged.append(s)
    return merged


def reversal_points_u(P: SolverPath) -> list[float]:
    r"""The stop points of ``P.path`` that ``P`` leaves alone (the motion stops or turns
    there), in :math:`u`."""
    done = [st.s for st in P.stops]
    s0, s1 = P.path.s_range
    return [P.u_of_s(s) for s in stop_points(P.path)
            if all(abs(s - d) > 1e-7 * (s1 - s0) for d in done)]


def graded_grid(g: np.ndarray, points, ratio: float = GRADE_RATIO,
                levels: int = GRADE_LEVELS) -> np.ndarray:
    r"""Grid ``g`` graded geometrically towards each of ``points`` (in :math:`u`).

    At a stop point the optimal :math:`b = \dot u^2` has a singular arc (the acceleration
    rows lose their :math:`a` coefficient: :math:`q' = 0`), and a grid of spacing h there
    costs O(h) in T (first order, whatever the order elsewhere).  Nodes
    :math:`u^* \pm h r^k`, k = 0..``levels``, h the local spacing of ``g``, confine that
    error to :math:`O(h r^{levels})` for ``2 levels`` extra nodes per point; ``g``'s nodes
    within h of :math:`u^*` are replaced."""
    pts = np.array(sorted(p for p in points if 0.0 < p < 1.0))
    if pts.size == 0:
        return g
    keep = np.ones(g.size, bool)
    add = [pts]
    for p in pts:
        k = int(np.clip(np.searchsorted(g, p), 1, g.size - 1))
        h = g[k] - g[k - 1]
        keep[1:-1] &= np.abs(g[1:-1] - p) > h
        d = h * ratio ** np.arange(levels + 1)
        add += [p - d, p + d]
    out = np.unique(np.concatenate([g[keep]] + add))
    return out[(out >= 0.0) & (out <= 1.0)]


#: Largest grid step, in units of the local path length scale |q_i'|/|q_i''| (refine_grid).
STEP_SCALE = 0.25
#: Bisection rounds of refine_grid (the interval at a stop point shrinks by 2 each round).
REFINE_ROUNDS = 12


def _stiffness(P, x, bounds: JointBounds) -> np.ndarray:
    r""":math:`\max_i |q_i''|/|q_i'|` at ``x`` over the joints whose :math:`|q_i''|/A_i` is at
    least 1 % of the largest (a joint with a negligible curvature never pins
    :math:`\ddot u`)."""
    d1, d2 = np.abs(P(x, 1)), np.abs(P(x, 2))
    fin = np.isfinite(bounds.a)
    w = np.where(fin, d2 / np.where(fin, bounds.a, 1.0), 0.0)
    act = w >= 0.01 * np.max(w, axis=1, keepdims=True)
    with np.errstate(divide="ignore", invalid="ignore"):
        rho = np.where(act & (d2 > 0), d2 / d1, 0.0)
    return np.max(np.nan_to_num(rho, nan=0.0, posinf=1e300), axis=1)


def refine_grid(P, g: np.ndarray, bounds: JointBounds, c: float = STEP_SCALE,
                rounds: int = REFINE_ROUNDS) -> np.ndarray:
    r"""Bisect the intervals of ``g`` whose step exceeds ``c`` times the local length
    scale :math:`|q_i'|/|q_i''|` of the path (acceleration bounds only).

    With :math:`\ddot u` constant on an interval, the acceleration row at its start pins
    :math:`a \approx -q_i''b/q_i'` (to within :math:`A_i/|q_i'|`), so
    :math:`b_{k+1} \approx b_k(1 - 2h\,q_i''/q_i')`: a step above :math:`|q_i'/(2q_i'')|`
    forces b (the speed) far down, an O(1) error that a finer uniform grid removes only
    slowly (first order).  That happens where :math:`q_i'` is small against
    :math:`q_i''`: around every stop point (:math:`q' \to 0`, the bisection grades the
    mesh geometrically towards it) and after a breakpoint where :math:`q''` jumps."""
    if not bounds.has_acceleration:
        return g
    t = np.array([1e-9, 0.25, 0.5, 0.75, 1 - 1e-9])
    for _ in range(rounds):
        h = np.diff(g)
        x = g[:-1, None] + h[:, None] * t
        rho = _stiffness(P, x.ravel(), bounds).reshape(x.shape).max(axis=1)
        bad = h * rho > c
        if not np.any(bad):
            break
        g = np.unique(np.concatenate([g, 0.5 * (g[:-1] + g[1:])[bad]]))
    return g


# ----------------------------------------------------------------- adaptive grid
#: Intervals of the first (coarse) solve of the adaptive grid, as a fraction of n.
ADAPT_COARSE = 0.1
#: An interval counts as acceleration-limited when its largest |q_i''|/A_i at an end is
#: at least this (adaptive_indicator).
ADAPT_ACTIVE = 0.9
#: An interval rides the velocity limit when b at both ends is within this of the limit.
ADAPT_VEL_ON = 1e-2
#: Cap of the per-interval constraint variation in the indicator (an interval holding an
#: accel/decel switch varies by up to 2: it needs no more nodes than a stiff arc).
ADAPT_CAP = 0.2
#: Count a row's bulge inside an interval (at the ADAPT_INNER points) in the indicator.
ADAPT_MID = True
ADAPT_INNER = (0.5,)


def adaptive_indicator(P, u: np.ndarray, sdot: np.ndarray, bounds: JointBounds):
    r"""Per-interval estimates of the time a feasible constant-:math:`\ddot u` profile
    loses on interval k: ``(e_acc, e_vel)``, both :math:`\varepsilon_k \Delta t_k / 2`.

    * Acceleration-limited arcs: the exact :math:`b^* = \dot u^2` is curved, a linear
      :math:`b` is not, so the active row :math:`g_i = (q_i' a_k + q_i'' b)/A_i` varies
      across the interval by :math:`\varepsilon_k \approx |q_i' b^{*\prime\prime}| h_k / 2`
      and a profile with :math:`g_i \le 1` everywhere lies below the bound by
      :math:`\varepsilon_k / 2` on average: a loss :math:`O(h_k^2)` (first order in
      total).  :math:`\varepsilon_k` is the change of the active row between the two ends
      (one-sided derivatives) or, if larger (``ADAPT_MID``), the excess of the largest
      row at the interval's midpoint over the active row's larger end: a row at its
      bound at both ends but curved between them varies by nothing at the ends (the
      blind problem random_problems(11, 30) s11_29: the coarse interval before the knot
      at s = 0.0887 had :math:`\varepsilon_k` = 8e-9 and held the largest loss of the
      default grid; toppra's default +1.86e-3 -> +1.12e-3, s10_6 +4.55e-3 -> +3.06e-3).
      0 where no joint is near its acceleration bound.
    * Switches: an interval whose two ends are on different kinds of arc (acceleration
      row active at one end only, or on the velocity limit at one end only) counts as
      an acceleration-limited one of variation ``ADAPT_CAP``.
    * Velocity-limited arcs (both ends on the limit curve
      :math:`\min_i V_i^2/q_i'^2`): the linear :math:`b` misses the curved limit at the
      midpoint by :math:`\varepsilon_k = O(h_k^2)` relative (above it: repaired; below:
      slower), a loss :math:`O(h_k^3)`.
    """
    n = u.size - 1
    b = sdot ** 2
    h = np.diff(u)
    with np.errstate(divide="ignore"):
        dt = 2 * h / (sdot[1:] + sdot[:-1])
    dt = np.where(np.isfinite(dt), dt, 0.0)
    um = 0.5 * (u[:-1] + u[1:])
    with np.errstate(divide="ignore", invalid="ignore"):
        lim = [np.min(np.where(d > 0, (bounds.v / d) ** 2, np.inf), axis=1)
               for d in (np.abs(P(u[:-1] + 1e-9 * h, 1)), np.abs(P(um, 1)),
                         np.abs(P(u[1:] - 1e-9 * h, 1)))]
        v0, v1 = b[:-1] >= (1 - ADAPT_VEL_ON) * lim[0], b[1:] >= (1 - ADAPT_VEL_ON) * lim[2]
        on = v0 & v1
        eps_v = np.abs(0.5 * (b[:-1] + b[1:]) / lim[1] - 1.0)
    e_vel = np.where(on & np.isfinite(eps_v), 0.5 * np.minimum(eps_v, ADAPT_CAP) * dt, 0.0)
    if not bounds.has_acceleration:
        return np.where(v0 != v1, 0.5 * ADAPT_CAP * dt, 0.0), e_vel
    a = np.diff(b) / (2 * h)
    mask = np.isfinite(bounds.a)
    A = bounds.a[mask]

    def rows(x, bb):
        return (P(x, 1)[:, mask] * a[:, None] + P(x, 2)[:, mask] * bb[:, None]) / A

    g0, g1 = rows(u[:-1] + 1e-9 * h, b[:-1]), rows(u[1:] - 1e-9 * h, b[1:])
    # the rows inside (the linear b): their largest |g| over ADAPT_INNER points
    gm = np.max([np.max(np.abs(rows(u[:-1] + t * h, (1 - t) * b[:-1] + t * b[1:])), axis=1)
                 for t in ADAPT_INNER], axis=0)
    act = np.maximum(np.abs(g0), np.abs(g1))
    i = np.argmax(act, axis=1)
    k = np.arange(n)
    eps = np.abs(g1[k, i] - g0[k, i])
    if ADAPT_MID:      # the row's bulge between the ends (equal ends: zero variation)
        eps = np.maximum(eps, gm - act[k, i])
    eps = np.minimum(eps, ADAPT_CAP)
    # an interval whose ends are on different kinds of arc holds a switch between an
    # acceleration-limited and a velocity-limited or free arc: linear b cuts that corner,
    # a first-order loss like a stiff acceleration arc's (counted at the cap)
    a0 = np.max(np.abs(g0), axis=1) >= ADAPT_ACTIVE
    a1 = np.max(np.abs(g1), axis=1) >= ADAPT_ACTIVE
    sw = (a0 != a1) | (v0 != v1)
    eps = np.where(sw, ADAPT_CAP, eps)
    e_acc = np.where((act[k, i] >= ADAPT_ACTIVE) | sw, 0.5 * eps * dt, 0.0)
    return e_acc, e_vel


def adaptive_grid(u: np.ndarray, indicator, n: int) -> np.ndarray:
    r"""Grid ``u`` with interval k split into :math:`m_k` equal parts, :math:`\sum m_k \le n`,
    ``indicator = (e_acc, e_vel)`` from :func:`adaptive_indicator` (the nodes of ``u``,
    hence its breakpoints, are kept).

    Split in m parts, an interval loses :math:`e^{acc}/m` (first order) plus
    :math:`e^{vel}/m^2` (second order); the sum is smallest for
    :math:`e^{acc}/m^2 + 2e^{vel}/m^3 = \mu` on every interval, one :math:`\mu` for all,
    found by bisection: :math:`m_k = 1 + \lfloor x_k \rfloor`, :math:`x_k` the root of
    that equation (taken as the larger of its two one-term roots)."""
    ea = np.maximum(np.asarray(indicator[0], float), 0.0)
    ev = np.maximum(np.asarray(indicator[1], float), 0.0)
    ni = u.size - 1
    if n <= ni or not np.any((ea > 0) | (ev > 0)):
        return u

    def parts(mu):
        return np.maximum(np.sqrt(ea / mu), np.cbrt(2 * ev / mu))

    emax = max(np.max(ea), np.max(ev))
    lo, hi = np.log10(emax) - 40, np.log10(emax) + 1        # bisection on log10(mu)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if ni + np.sum(np.floor(parts(10 ** mid))) > n:
            lo = mid
        else:
            hi = mid
    m = 1 + np.floor(parts(10 ** hi)).astype(int)
    k = np.repeat(np.arange(ni), m)
    j = np.arange(k.size) - np.repeat(np.cumsum(m) - m, m)
    return np.concatenate([u[k] + (u[k + 1] - u[k]) * j / m[k], u[-1:]])


#: Fraction of the adaptive grid's nodes on a plain Chebyshev grid (a floor on the
#: resolution where the coarse solve sees no loss; measured: with none, the 7-DoF C^1
#: Hermite path s5_6 is +5.7 % at n = 400 against +0.6 % on the Chebyshev grid).
ADAPT_BASE = 0.25
#: Fewest intervals of the coarse solve (the 7-DoF Hermite path s3_6 at n = 400: +8.7 %
#: from a coarse grid of 40, q'' jumps at its knots).
ADAPT_MIN = 100


def coarse_grid(P, n: int) -> np.ndarray:
    r"""The grid of the adaptive grid's first solve: Chebyshev,
    ``max(ADAPT_MIN, ADAPT_COARSE * n)`` intervals, with the breakpoints."""
    return grid_with_breakpoints(gridpoints(max(ADAPT_MIN, int(ADAPT_COARSE * n)),
                                            "chebyshev"), P.breakpoints)


def mixed_grid(P, g0: np.ndarray, sdot0: np.ndarray, bounds: JointBounds, n: int):
    r"""The adaptive grid of about ``n`` intervals: a Chebyshev grid of ``ADAPT_BASE * n``
    (with the breakpoints) merged with the coarse grid ``g0`` split by the estimated
    loss of its solution ``sdot0`` (:func:`adaptive_indicator`, :func:`adaptive_grid`) to
    the other ``(1 - ADAPT_BASE) n``."""
    nb = max(2, int(ADAPT_BASE * n))
    base = grid_with_breakpoints(gridpoints(nb, "chebyshev"), P.breakpoints)
    extra = adaptive_grid(g0, adaptive_indicator(P, g0, sdot0, bounds), n - nb)
    g = np.unique(np.concatenate([base, extra]))
    keep = np.concatenate([[True], np.diff(g[:-1]) > 1e-9 * np.max(np.diff(g)), [True]])
    return g[keep]
