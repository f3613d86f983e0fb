r"""ruckig adapter: jerk-limited profiles (Berscheid & Kroeger 2021).

Two uses:

* :func:`ruckig_path_timing`: a jerk-limited timing law :math:`s(t)` along a fixed
  path whose joint bounds provably hold.  Two candidates; the faster one is returned:

  - **one profile** with path-speed, -acceleration and -jerk limits derived from the
    joint bounds (triangle inequality on :math:`\dot q = q'\dot s`,
    :math:`\ddot q = q''\dot s^2 + q'\ddot s`,
    :math:`\dddot q = q'''\dot s^3 + 3q''\dot s\ddot s + q'\dddot s` with the path's
    exact maxima of :math:`|q^{(k)}|` on sub-intervals); the split of the budgets is
    optimised by a search over the speed fraction.  Always computed.
  - **piecewise profiles** (only with a ``reference``): :math:`s` is split into
    segments; at each segment boundary the state :math:`(s, \dot s, \ddot s)` is the
    reference's (a jerk-limited motion along the path, e.g. ``fixed-path-jerk``)
    slowed down by a factor :math:`\lambda` (:math:`\dot s/\lambda`,
    :math:`\ddot s/\lambda^2`); ruckig computes the time-optimal 1-D profile between
    consecutive states with limits taken locally (the slowed reference's ranges on
    the segment, the speed capped by the joint velocity bounds through the segment's
    exact :math:`\max|q'|`).  Those limits are a heuristic; **the guarantee is a
    certificate** (:func:`certify_timing`): on every cubic piece of the composed
    :math:`s(t)` the joint velocity, acceleration and jerk are enclosed by interval
    arithmetic (exact ranges of :math:`\dot s, \ddot s` on the piece, exact ranges of
    :math:`q', q'', q'''` over the :math:`s` it covers), pieces are bisected in time
    until the enclosure proves every bound, and a candidate counts only if every
    piece is proven.  :math:`\lambda` is the smallest certified value found by a
    bracket and a bisection.

* :func:`ruckig_joint_space`: point-to-point in joint space at rest with phase
  synchronisation: a **straight joint path that ignores the Cartesian tangents**.

A dropped constraint is passed to ruckig as ``inf``, never as a huge number;
``RuckigError`` becomes :class:`~planning.errors.SolverFailedError`.
ruckig is imported lazily.
"""

from __future__ import annotations

import time

import numpy as np
from scipy.interpolate import PPoly
from scipy.optimize import minimize_scalar

from kinematics.validation import as_array

from ..bounds import JointBounds
from ..errors import InvalidInputError, SolverFailedError
from ..knots import split_at, stop_knots
from ..paths import exact_pieces, real_roots
from ..results import MinTimeResult, Status
from ..trajectory import ppoly_trajectory
from ._common import check_inputs, verified_or_failed
from ._timed_path import _PPolyTiming, _TimedPath


def _ruckig():
    try:
        import ruckig
    except ImportError as exc:  # pragma: no cover - ruckig is a dependency
        raise SolverFailedError("ruckig is not installed: pip install ruckig") from exc
    return ruckig


def _solve(start, goal, v, a, j, sync: bool):
    rk = _ruckig()
    n = len(start)
    inp = rk.InputParameter(n)
    inp.current_position, inp.target_position = list(start), list(goal)
    inp.current_velocity = inp.current_acceleration = [0.0] * n
    inp.target_velocity = inp.target_acceleration = [0.0] * n
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = list(v), list(a), list(j)
    if sync:
        inp.synchronization = rk.Synchronization.Phase
    otg, traj = rk.Ruckig(n), rk.Trajectory(n)
    try:
        res = otg.calculate(inp, traj)
    except rk.RuckigError as exc:
        raise SolverFailedError(f"ruckig rejected the input: {exc}") from exc
    if res not in (rk.Result.Working, rk.Result.Finished):
        raise SolverFailedError(f"ruckig failed: {res}")
    return traj


def _to_ppoly(traj) -> PPoly:
    r"""Exact piecewise-cubic representation of a ruckig trajectory (rest start).

    Each degree of freedom's profile has 7 phases of constant jerk ``prof.j[k]``
    starting from the state ``(prof.p[k], prof.v[k], prof.a[k])``; the union of all
    phase boundaries is the breakpoint set (zero-length phases drop out)."""
    knots = {0.0, float(traj.duration)}
    per_dof = []
    for prof in traj.profiles[0]:
        t = np.concatenate([[0.0], np.cumsum(prof.t)])
        knots.update(float(x) for x in t if x < traj.duration)
        per_dof.append((t, prof))
    x = np.array(sorted(knots))
    c = np.zeros((4, x.size - 1, len(per_dof)))
    for d, (t, prof) in enumerate(per_dof):
        for k in range(x.size - 1):
            a0 = x[k]
            ph = int(np.clip(np.searchsorted(t, a0, side="right") - 1, 0, 6))
            dt = a0 - t[ph]
            j, a, v, p = prof.j[ph], prof.a[ph], prof.v[ph], prof.p[ph]
            # state at a0, then the cubic with constant jerk j
            pa = p + v * dt + a * dt**2 / 2 + j * dt**3 / 6
            va = v + a * dt + j * dt**2 / 2
            aa = a + j * dt
            c[:, k, d] = [j / 6, aa / 2, va, pa]
    return PPoly(c, x)


def ruckig_joint_space(q_a, q_b, bounds: JointBounds) -> MinTimeResult:
    r"""Time-optimal jerk-limited rest-to-rest motion in joint space, phase-synchronised.

    The result follows the **straight joint path** from ``q_a`` to ``q_b``: it
    ignores any Cartesian departure/arrival tangent.
    """
    if not isinstance(bounds, JointBounds):
        raise InvalidInputError(f"bounds: expected JointBounds, got {type(bounds).__name__}")
    q_a = as_array("q_a", q_a, shape=(bounds.n,))
    q_b = as_array("q_b", q_b, shape=(bounds.n,))
    t0 = time.perf_counter()
    try:
        traj = _solve(q_a, q_b, bounds.v, bounds.a, bounds.j, sync=True)
    except SolverFailedError as exc:
        return MinTimeResult("ruckig-joint-space", Status.FAILED, None,
                             solve_time_s=time.perf_counter() - t0, message=str(exc))
    dt = time.perf_counter() - t0
    pp = _to_ppoly(traj)
    return MinTimeResult("ruckig-joint-space", Status.SUCCESS, float(traj.duration),
                         ppoly_trajectory(pp), dt, None,
                         "ruckig, phase synchronisation: straight joint path, ignores tangents",
                         {"path": "straight joint path (tangents ignored)"})


#: Sub-intervals per path piece on which the path's derivative maxima are taken.
CELLS_PER_PIECE = 32


def _cell_maxima(path, cells: int = CELLS_PER_PIECE) -> np.ndarray:
    r"""Exact :math:`\max |q_i^{(k)}|` on each of ``cells`` equal sub-intervals of every
    piece: array ``(3, n_cells, dof)`` for k = 1, 2, 3 (ends and interior critical
    points of each sub-interval)."""
    pieces = exact_pieces(path, "ruckig along the path")
    out = []
    for p in pieces:
        h = p.s_b - p.s_a
        edges = np.linspace(0.0, h, cells + 1)
        M = np.zeros((3, cells, p.coef.shape[1]))
        for i in range(p.coef.shape[1]):
            for k in (1, 2, 3):
                f = p.joint(i, k)
                crit = np.array(real_roots(p.joint(i, k + 1), 0.0, h))
                vals_e = np.abs(f(edges))
                m = np.maximum(vals_e[:-1], vals_e[1:])
                if crit.size:
                    cell = np.clip(np.searchsorted(edges, crit) - 1, 0, cells - 1)
                    np.maximum.at(m, cell, np.abs(f(crit)))
                M[k - 1, :, i] = m
        out.append(M)
    return np.concatenate(out, axis=1)


def path_limits(path, bounds: JointBounds, fraction: float, maxima=None):
    r"""Path limits :math:`(\dot s_{max}, \ddot s_{max}, \dddot s_{max})` that imply the joint
    bounds, with :math:`\dot s_{max}` a ``fraction`` of its velocity-only maximum.

    The triangle inequalities :math:`|q_i''|\dot s^2 + |q_i'|\ddot s \le A_i` and
    :math:`|q_i^{(3)}|\dot s^3 + 3|q_i''|\dot s\ddot s + |q_i'|\dddot s \le J_i` are imposed
    on every sub-interval with that sub-interval's exact maxima of :math:`|q_i^{(k)}|`
    (``maxima`` from :func:`_cell_maxima`): provably safe, and less conservative
    than path-wide maxima when :math:`q'` and :math:`q''` peak in different places.
    """
    M1, M2, M3 = _cell_maxima(path) if maxima is None else maxima
    v, a, j = bounds.v, bounds.a, bounds.j
    with np.errstate(divide="ignore", invalid="ignore"):
        vmax = float(np.min(np.where(M1 > 0, v / M1, np.inf)))
        if not np.isfinite(vmax):
            # no velocity bound binds (V = inf on every moving joint): the fraction is of
            # the speed at which the acceleration or jerk term alone uses the whole budget,
            # min(sqrt(A_i/max|q_i''|), cbrt(J_i/max|q_i'''|)) (blind random_problems(140,
            # 30) s140_15: inf * fraction left no positive limits: "infeasible")
            vmax = float(np.min(np.concatenate([
                np.where(M2 > 0, np.sqrt(a / M2), np.inf).ravel(),
                np.where(M3 > 0, np.cbrt(j / M3), np.inf).ravel()])))
        sd = fraction * vmax
        need_a = M2 * sd ** 2
        ra = np.where(M1 > 0, (a - need_a) / M1, np.where(need_a <= a, np.inf, -np.inf))
        sdd = float(np.min(ra))
        need_j = M3 * sd ** 3 + 3 * M2 * sd * sdd
        rj = np.where(M1 > 0, (j - need_j) / M1, np.where(need_j <= j, np.inf, -np.inf))
        sddd = float(np.min(np.nan_to_num(rj, nan=np.inf, posinf=np.inf)))
    return float(sd), sdd, sddd


#: Segments of the piecewise candidate (uniform in s, path breakpoints added).
DEFAULT_SEGMENTS = 320
#: Time bisections of one cubic piece of s(t) before the certificate gives up on it.
CERT_DEPTH = 10
#: Relative slack of the certificate (rounding of ruckig's states, ~1e-12).
CERT_TOL = 1e-9
#: Relative widening of the per-segment ruckig limits beyond the reference's ranges.
LIMIT_MARGIN = 1e-3
#: Samples of the reference motion (boundary states and per-segment ranges).
REF_SAMPLES = 20001


class _Ranges:
    r"""Exact ranges of :math:`q', q'', q'''` of a polynomial path over any intervals
    :math:`[s_a, s_b]` (ends and the interior roots of the next derivative)."""

    def __init__(self, path):
        self.path = path
        self.pieces = exact_pieces(path, "ruckig along the path")
        self.crit = [[[np.array(real_roots(p.joint(i, k + 1), 0.0, p.s_b - p.s_a))
                       for k in (1, 2, 3)] for i in range(p.coef.shape[1])]
                     for p in self.pieces]

    def __call__(self, sa, sb):
        sa, sb = np.asarray(sa, float), np.asarray(sb, float)
        lo = np.full((3, sa.size, self.path.dof), np.inf)
        hi = np.full((3, sa.size, self.path.dof), -np.inf)
        for p, crit in zip(self.pieces, self.crit):
            a, b = np.maximum(sa, p.s_a), np.minimum(sb, p.s_b)
            idx = np.where(a <= b)[0]
            if not idx.size:
                continue
            ua, ub = a[idx] - p.s_a, b[idx] - p.s_a
            for i in range(self.path.dof):
                for k in (1, 2, 3):
                    f = p.joint(i, k)
                    fa, fb = f(ua), f(ub)
                    lk, hk = np.minimum(fa, fb), np.maximum(fa, fb)
                    for c in crit[i][k - 1]:
                        inside = (ua < c) & (c < ub)
                        lk = np.where(inside, np.minimum(lk, f(c)), lk)
                        hk = np.where(inside, np.maximum(hk, f(c)), hk)
                    lo[k - 1, idx, i] = np.minimum(lo[k - 1, idx, i], lk)
                    hi[k - 1, idx, i] = np.maximum(hi[k - 1, idx, i], hk)
        return lo, hi


def _imul(a, b, c, d):
    r"""Interval product :math:`[a, b] \cdot [c, d]` (elementwise)."""
    p = np.stack(np.broadcast_arrays(a * c, a * d, b * c, b * d))
    return p.min(axis=0), p.max(axis=0)


def _cubic_state(C, t):
    r"""Position, velocity, acceleration of the cubics ``C`` (rows j/6, a/2, v, p) at ``t``."""
    c3, c2, c1, c0 = C
    return (((c3 * t + c2) * t + c1) * t + c0, (3 * c3 * t + 2 * c2) * t + c1,
            6 * c3 * t + 2 * c2)


def certify_timing(path, bounds: JointBounds, s_t: PPoly, *, ranges=None,
                   depth: int = CERT_DEPTH, tol: float = CERT_TOL, first_failure=False):
    r"""Prove the joint bounds of :math:`q(s(t))` for a piecewise-cubic ``s_t``.

    On each cubic piece (bisected in time up to ``depth`` times where needed) the exact
    ranges of :math:`\dot s` (ends and vertex), :math:`\ddot s` (ends) and the constant
    :math:`\dddot s`, with the exact ranges of :math:`q_i', q_i'', q_i'''` over the
    :math:`s` the piece covers, give interval enclosures of :math:`\dot q_i, \ddot q_i,
    \dddot q_i`; a piece is proven when every enclosure lies within the bounds
    (relative slack ``tol``).  A piece fails at once where :math:`\dot s < 0` or where
    the exact joint derivatives at a sub-piece's start exceed a bound.

    Returns ``(ok, ratios)``: ``ok[k]`` for every piece of ``s_t``; ``ratios`` the
    largest enclosure/bound (velocity, acceleration, jerk) over the proven sub-pieces.
    ``first_failure``: stop at the first piece that fails (``ok`` is then complete only
    as a verdict on the whole, ``ok.all()``).
    """
    rng = _Ranges(path) if ranges is None else ranges
    C = s_t.c.reshape(4, -1).copy()
    n = C.shape[1]
    ok = np.ones(n, bool)
    ta, tb, orig = np.zeros(n), np.diff(s_t.x), np.arange(n)
    bnd = (bounds.v, bounds.a, bounds.j)
    worst = np.zeros(3)
    for d in range(depth + 1):
        c3, c2, c1, c0 = C
        (sa, va, aa), (sb, vb, ab) = (_cubic_state(C, t) for t in (ta, tb))
        with np.errstate(divide="ignore", invalid="ignore"):
            tv = np.where(c3 != 0, -c2 / (3 * c3), np.nan)
        vv = (3 * c3 * tv + 2 * c2) * tv + c1
        inside = (tv > ta) & (tv < tb)
        vl = np.where(inside, np.minimum(np.minimum(va, vb), vv), np.minimum(va, vb))
        vh = np.where(inside, np.maximum(np.maximum(va, vb), vv), np.maximum(va, vb))
        dead = vl < -tol * max(float(np.max(vh)), 1e-300)
        vl = np.maximum(vl, 0.0)
        jj = 6 * c3
        sq = np.clip(sa, *path.s_range)
        d1, d2, d3 = path(sq, 1), path(sq, 2), path(sq, 3)
        V, A, J = (z[:, None] for z in (va, aa, jj))
        point = (d1 * V, d2 * V**2 + d1 * A, d3 * V**3 + 3 * d2 * V * A + d1 * J)
        lo, hi = rng(np.minimum(sa, sb), np.maximum(sa, sb))
        (a1, a2, a3), (b1, b2, b3) = lo, hi
        vl_, vh_, al_, ah_ = (z[:, None] for z in (vl, vh, np.minimum(aa, ab),
                                                     np.maximum(aa, ab)))
        qv = _imul(a1, b1, vl_, vh_)
        x2, y2 = _imul(a2, b2, vl_**2, vh_**2), _imul(a1, b1, al_, ah_)
        x3, t1 = _imul(a3, b3, vl_**3, vh_**3), _imul(a2, b2, vl_, vh_)
        t2, y3 = _imul(*t1, al_, ah_), _imul(a1, b1, J, J)
        encl = (qv, (x2[0] + y2[0], x2[1] + y2[1]),
                (x3[0] + 3 * t2[0] + y3[0], x3[1] + 3 * t2[1] + y3[1]))
        with np.errstate(divide="ignore", invalid="ignore"):
            r = np.stack([np.nan_to_num(np.maximum(-e[0], e[1]) / b, nan=0.0).max(axis=1)
                          for e, b in zip(encl, bnd)])
            pr = np.stack([np.nan_to_num(np.abs(p) / b, nan=0.0).max(axis=1)
                           for p, b in zip(point, bnd)])
        bad = np.any(r > 1 + tol, axis=0)
        dead |= np.any(pr > 1 + tol, axis=0) | (bad & (d == depth))
        ok[orig[dead]] = False
        if first_failure and dead.any():
            return ok, worst
        good = ~bad & ~dead
        if good.any():
            worst = np.maximum(worst, r[:, good].max(axis=1))
        keep = bad & ~dead & ok[orig]
        if not keep.any():
            break
        tm = 0.5 * (ta[keep] + tb[keep])
        ta, tb = np.concatenate([ta[keep], tm]), np.concatenate([tm, tb[keep]])
        C = np.concatenate([C[:, keep], C[:, keep]], axis=1)
        orig = np.concatenate([orig[keep], orig[keep]])
    return ok, worst


def _reference_samples(path, reference):
    r"""``(t, s, sdot, sddot, sdddot)`` of a reference motion along ``path``: a
    :class:`~planning.results.MinTimeResult` or trajectory with ``states(t)`` (as
    ``fixed-path-jerk``'s :class:`~planning.references.jerk.JerkTrajectory`)."""
    tr = getattr(reference, "trajectory", reference)
    if not hasattr(tr, "states") or not hasattr(tr, "duration"):
        raise InvalidInputError("reference: expected a fixed-path-jerk result or a trajectory "
                                f"with states(t), got {type(reference).__name__}")
    if getattr(tr, "path", path) is not path and tuple(tr.path.s_range) != tuple(path.s_range):
        raise InvalidInputError("reference: its path's s_range differs from the path's")
    t = np.linspace(0.0, float(tr.duration), REF_SAMPLES)
    _, s, sd, sdd, sddd = (np.asarray(x, float) for x in tr.states(t))
    return t, np.maximum.accumulate(s), np.maximum(sd, 0.0), sdd, sddd


def _segment_limits(ref, edges, lam, vcap):
    r"""Boundary states and ruckig limits of every segment for the slowdown ``lam``."""
    _, s, sd, sdd, sddd = ref
    K = edges.size - 1
    v = np.interp(edges, s, sd) / lam
    a = np.interp(edges, s, sdd) / lam**2
    v[[0, -1]] = a[[0, -1]] = 0.0
    seg = np.clip(np.searchsorted(edges, s, side="right") - 1, 0, K - 1)
    vmax, amax, amin, jmax = (np.full(K, x) for x in (0.0, 1e-9, -1e-9, 0.0))
    np.maximum.at(vmax, seg, sd / lam)
    np.maximum.at(amax, seg, sdd / lam**2)
    np.minimum.at(amin, seg, sdd / lam**2)
    np.maximum.at(jmax, seg, np.abs(sddd) / lam**3)
    v0, v1, a0, a1 = v[:-1], v[1:], a[:-1], a[1:]
    # a margin of LIMIT_MARGIN: ruckig's numerics fail where an end state sits on a limit
    vmax = np.minimum(np.maximum(vmax, np.maximum(v0, v1)) * (1 + LIMIT_MARGIN), vcap)
    amax = np.maximum(amax, np.maximum(a0, a1)) * (1 + LIMIT_MARGIN)
    amin = np.minimum(amin, np.minimum(a0, a1)) * (1 + LIMIT_MARGIN)
    # ruckig accepts an end state only if it is reachable within the limits from before
    # (start) and after (target): jerk and speed raised just enough
    with np.errstate(divide="ignore", invalid="ignore"):
        need_j = np.maximum(np.where(a1 > 0, a1**2 / (2 * v1), 0.0),
                            np.where(a0 < 0, a0**2 / (2 * v0), 0.0))
    jmax = np.maximum(jmax * (1 + LIMIT_MARGIN),
                      np.nan_to_num(need_j, posinf=np.inf) * (1 + 1e-3))
    jmax = np.maximum(jmax, 1e-9 * max(float(np.max(jmax)), 1e-300))
    vmax = np.maximum.reduce([vmax, (v1 + np.minimum(a1, 0)**2 / (2 * jmax)) * (1 + 1e-3),
                              (v0 + np.maximum(a0, 0)**2 / (2 * jmax)) * (1 + 1e-3)])
    return v, a, vmax, amin, amax, jmax


def _segment_profile(otg, inp, traj, x0, x1, lim):
    r"""ruckig from state ``x0`` to ``x1`` (position, velocity, acceleration) under
    ``lim`` = (vmax, amin, amax, jmax) with :math:`\dot s \ge 0`; the profile or None."""
    rk = _ruckig()
    inp.current_position, inp.current_velocity, inp.current_acceleration = ([x] for x in x0)
    inp.target_position, inp.target_velocity, inp.target_acceleration = ([x] for x in x1)
    inp.max_velocity, inp.min_acceleration, inp.max_acceleration, inp.max_jerk = (
        [x] for x in lim)
    inp.min_velocity = [0.0]
    try:
        res = otg.calculate(inp, traj)
    except rk.RuckigError:
        return None
    if res not in (rk.Result.Working, rk.Result.Finished):
        return None
    return traj.profiles[0][0]


def _compose(edges, v, a, lims):
    r"""The piecewise-cubic s(t) through the boundary states, or None if a segment fails."""
    rk = _ruckig()
    otg, inp, traj = rk.Ruckig(1), rk.InputParameter(1), rk.Trajectory(1)
    x, cs, T = [0.0], [], 0.0
    for k in range(edges.size - 1):
        prof = _segment_profile(otg, inp, traj, (edges[k], v[k], a[k]),
                                (edges[k + 1], v[k + 1], a[k + 1]), [z[k] for z in lims])
        if prof is None or abs(float(traj.duration) - float(np.sum(prof.t))) > \
                1e-12 * max(float(traj.duration), 1.0):
            return None                 # a brake pre-phase (start state outside the limits)
        pt, pj, pa, pv, pp = prof.t, prof.j, prof.a, prof.v, prof.p   # each read copies
        for ph in range(7):
            if pt[ph] > 0:
                T += pt[ph]
                x.append(T)
                cs.append([pj[ph] / 6, pa[ph] / 2, pv[ph], pp[ph]])
    if not cs:
        return None
    c, x = np.array(cs).T, np.array(x)
    # ruckig's profiles reach their target positions to ~1e-8, and its phase positions
    # hide that by jumps: the positions are re-chained from the start (s(t) continuous,
    # as the verifier's consistency check needs) and every coefficient is scaled by the
    # same factor (1 - O(1e-8)) so that s(t) ends exactly at the end of the path
    dt = np.diff(x)
    inc = ((c[0] * dt + c[1]) * dt + c[2]) * dt
    L, total = edges[-1] - edges[0], float(np.sum(inc))
    if not abs(total - L) <= 1e-7 * L:
        return None
    c[:3] *= L / total
    c[3] = edges[0] + np.concatenate([[0.0], np.cumsum(inc * (L / total))[:-1]])
    return PPoly(c[:, :, None], x)


def piecewise_timing(path, bounds: JointBounds, reference, segments: int = DEFAULT_SEGMENTS):
    r"""The piecewise candidate (module notes): ``(T, s_t, details)`` or ``None`` when no
    slowdown up to 8x gives a certified timing on ``segments`` nor on half as many."""
    path = check_inputs(path, bounds, "ruckig along the path")
    if int(segments) < 1:
        raise InvalidInputError(f"segments: need at least 1, got {segments!r}")
    ref = _reference_samples(path, reference)
    for k in (int(segments), int(segments) // 2):       # the second: a fallback
        res = _piecewise(path, bounds, ref, max(k, 1))
        if res is not None:
            return res
    return None


def _piecewise(path, bounds, ref, segments):
    s0, s1 = path.s_range
    edges = np.unique(np.concatenate([np.linspace(s0, s1, int(segments) + 1),
                                      path.breakpoints]))
    rng = _Ranges(path)
    lo, hi = rng(edges[:-1], edges[1:])
    m1 = np.maximum(np.abs(lo[0]), np.abs(hi[0]))
    with np.errstate(divide="ignore"):
        vcap = np.where(m1 > 0, bounds.v / m1, np.inf).min(axis=1)
    tried = {}

    def attempt(lam):
        if lam not in tried:
            v, a, *lims = _segment_limits(ref, edges, lam, vcap)
            s_t = _compose(edges, v, a, lims)
            if s_t is not None:
                ok, ratios = certify_timing(path, bounds, s_t, ranges=rng, first_failure=True)
                s_t = (s_t, ratios) if ok.all() else None
            tried[lam] = s_t
        return tried[lam]

    lo_l, hi_l = 1.0, None
    for lam in (1.0, 1.02, 1.05, 1.1, 1.2, 1.4, 1.8, 2.6, 4.0, 8.0):
        if attempt(lam) is not None:
            hi_l = lam
            break
        lo_l = lam
    if hi_l is None:
        return None
    while hi_l > 1.0 and hi_l - lo_l > 2e-3 * hi_l:
        mid = 0.5 * (lo_l + hi_l)
        if attempt(mid) is not None:
            hi_l = mid
        else:
            lo_l = mid
    s_t, ratios = tried[hi_l]
    return float(s_t.x[-1]), s_t, {"slowdown": hi_l, "segments": edges.size - 1,
                                   "certified_ratios": tuple(float(r) for r in ratios),
                                   "attempts": len(tried)}


def _stopping_at_knots(path, bounds, knots, t0, reference, segments):
    r"""The one-profile timing of each part of ``path`` between its stop knots
    (:func:`planning.knots.stop_knots`), at rest at every knot, composed into one s(t);
    with a ``reference`` (at rest there too) also the piecewise candidate on the whole
    path (its segment edges include the knots); the faster verified one."""
    cs, xs, T, parts = [], [0.0], 0.0, []
    for sub in split_at(path, knots, "ruckig along the path")[0]:
        r = ruckig_path_timing(sub, bounds)
        parts.append({"s_range": sub.s_range, "T": r.T, "status": str(r.status),
                      "speed_fraction": r.details.get("speed_fraction")})
        if not r.ok:
            return MinTimeResult("ruckig-path", r.status, None,
                                 solve_time_s=time.perf_counter() - t0,
                                 message=f"part s in [{sub.s_range[0]:.6g}, "
                                         f"{sub.s_range[1]:.6g}] (between stop knots): "
                                         f"{r.message}",
                                 details={"stop_knots": knots, "parts": parts})
        pp = r.trajectory.timing.pp
        cs.append(pp.c)
        xs.extend(float(x) + T for x in pp.x[1:])
        T += r.T
    xs[-1] = T
    s_t = PPoly(np.concatenate(cs, axis=1), np.array(xs))
    details = {"candidate": "one profile per part, at rest at the stop knots",
               "stop_knots": knots, "parts": parts, "T_one_profile": T}
    note = (f"ruckig jerk-limited s(t), at rest at {len(knots)} stop knot(s) where q' or q'' "
            f"jumps (one profile per part, path limits implied by the joint bounds)")
    res = verified_or_failed(MinTimeResult(
        "ruckig-path", Status.SUCCESS, T, _TimedPath(path, _PPolyTiming(s_t), T),
        time.perf_counter() - t0, None, note, details), bounds)
    if reference is None:
        return res
    details["piecewise"], pw = _try_piecewise(path, bounds, reference, segments)
    if pw is None or (res.ok and pw[0] >= res.T):
        return res
    pres = verified_or_failed(MinTimeResult(
        "ruckig-path", Status.SUCCESS, pw[0], _TimedPath(path, _PPolyTiming(pw[1]), pw[0]),
        time.perf_counter() - t0, None,
        "piecewise ruckig s(t) between slowed states of the reference (at rest at the stop "
        "knots), certified by interval enclosures of the joint derivatives",
        {**details, "candidate": "piecewise"}), bounds)
    return pres if pres.ok else res


def ruckig_path_timing(path, bounds: JointBounds, *, reference=None,
                       segments: int = DEFAULT_SEGMENTS) -> MinTimeResult:
    r"""Jerk-limited timing law along ``path`` whose joint bounds provably hold.

    ``path`` is any exact path (polynomial pieces, any ``s_range``, N joints);
    ``bounds`` must have one entry per joint.

    * The one-profile candidate (module notes) is always computed.  Its speed fraction
      is searched over the whole range :math:`(0, 1]` (a log scan, then a bounded
      refinement around the best feasible value), so a feasible problem is never
      reported infeasible: as the fraction tends to 0 the acceleration and jerk budgets
      tend to :math:`\min A_i/|q_i'|` and :math:`\min J_i/|q_i'|`, which are positive.
    * With ``reference`` (a ``fixed-path-jerk`` result along the same path, or a
      trajectory with ``states(t)``) and acceleration and jerk bounds, the piecewise
      candidate on ``segments`` segments is computed too; it is used only if it is
      certified and faster.  This is the only dependency on ``fixed-path-jerk``: a
      failed reference (status not ok, no trajectory) or no certified slowdown falls
      back to the one-profile candidate, and ``details["piecewise"]`` says why.

    ``details``: ``candidate`` (``"one profile"`` or ``"piecewise"``),
    ``speed_fraction``, ``limits`` (path speed, acceleration, jerk of the one-profile
    candidate), ``cells`` (sub-intervals of its local maxima), ``T_one_profile``,
    ``piecewise`` (``slowdown``, ``segments``, ``certified_ratios``, ``attempts``, ``T``,
    or a ``note``).
    """
    path = check_inputs(path, bounds, "ruckig along the path")
    exact_pieces(path, "ruckig along the path")
    s0, s1 = path.s_range
    t0 = time.perf_counter()
    knots = stop_knots(path, bounds, "ruckig along the path")
    if knots:
        return _stopping_at_knots(path, bounds, knots, t0, reference, segments)
    maxima = _cell_maxima(path)
    cache = {}

    def duration(frac):
        frac = float(frac)
        if frac not in cache:
            sd, sdd, sddd = path_limits(path, bounds, frac, maxima)
            if not (sd > 0 and sdd > 0 and sddd > 0 and np.isfinite(sd)):
                cache[frac] = (np.inf, None)
            else:
                try:
                    traj = _solve([s0], [s1], [sd], [sdd], [sddd], sync=False)
                    cache[frac] = (float(traj.duration), traj)
                except SolverFailedError:      # ruckig's numerics at extreme limits
                    cache[frac] = (np.inf, None)
        return cache[frac]

    try:
        if bounds.has_acceleration or bounds.has_jerk:
            scan = np.geomspace(1e-4, 1.0, 41)
            Ts = np.array([duration(f)[0] for f in scan])
            if np.all(~np.isfinite(Ts)):
                frac = 1.0
            else:
                k = int(np.argmin(Ts))
                lo, hi = scan[max(k - 1, 0)], scan[min(k + 1, scan.size - 1)]
                big = 10.0 * float(Ts[k])          # finite penalty: no inf in the search

                def obj(f):
                    T = duration(f)[0]
                    return T if np.isfinite(T) else big * (1.0 + f)

                res = minimize_scalar(obj, bounds=(lo, hi), method="bounded",
                                      options={"xatol": 1e-7 * hi})
                frac = float(res.x) if duration(res.x)[0] <= Ts[k] else float(scan[k])
        else:
            frac = 1.0
        T, traj = duration(frac)
    except SolverFailedError as exc:
        return MinTimeResult("ruckig-path", Status.FAILED, None,
                             solve_time_s=time.perf_counter() - t0, message=str(exc))
    details = {"candidate": "one profile", "speed_fraction": frac,
               "limits": path_limits(path, bounds, frac, maxima), "cells": maxima.shape[1],
               "T_one_profile": T if traj is not None else None}
    s_t = None if traj is None else _to_ppoly(traj)
    note = "ruckig jerk-limited s(t) with path limits implied by the joint bounds " \
           "(local maxima of the path derivatives on sub-intervals)"
    if reference is not None:
        details["piecewise"], pw = _try_piecewise(path, bounds, reference, segments)
        if pw is not None and (s_t is None or pw[0] < T):
            T, s_t = pw[0], pw[1]
            details["candidate"] = "piecewise"
            note = ("piecewise ruckig s(t) between slowed states of the reference, "
                    "certified by interval enclosures of the joint derivatives")
    dt = time.perf_counter() - t0
    if s_t is None:
        return MinTimeResult("ruckig-path", Status.INFEASIBLE, None, solve_time_s=dt,
                             message="no positive path limits satisfy the joint bounds",
                             details=details)
    out = _TimedPath(path, _PPolyTiming(s_t), T)
    return verified_or_failed(MinTimeResult("ruckig-path", Status.SUCCESS, T, out, dt, None,
                                            note, details), bounds)


def _try_piecewise(path, bounds, reference, segments):
    r"""``(details, (T, s_t) or None)`` of the piecewise candidate; never raises for a
    failed reference (the fallback is the one-profile candidate)."""
    if not (bounds.has_acceleration and bounds.has_jerk):
        return {"note": "needs acceleration and jerk bounds"}, None
    status = getattr(reference, "status", None)
    if status is not None and (not reference.ok or reference.trajectory is None):
        return {"note": f"reference not usable: status {status}, "
                        f"{getattr(reference, 'message', '')}"}, None
    res = piecewise_timing(path, bounds, reference, segments)
    if res is None:
        return {"note": "no certified slowdown up to 8x"}, None
    return {**res[2], "T": res[0]}, res[:2]


__all__ = ["ruckig_joint_space", "ruckig_path_timing", "path_limits", "certify_timing",
           "piecewise_timing"]
