"""Independent oracle for time-optimal path parametrisation (TOPP), rest to rest.

Problem: path q(s), s in [s0, s1]; bounds |q_i' sdot| <= V_i and
|q_i' sddot + q_i'' sdot^2| <= A_i; b = sdot^2, b(s0) = b(s1) = 0; minimise
T = int ds / sqrt(b).  With A=None (velocity only) the infimum is
T = int max_i |q_i'(s)| / V_i ds.

The oracle only uses ``path(s, order)``, ``path.s_range`` and ``path.breakpoints``.

Interior stop points (all q_i'(s*) = 0) -- convention
------------------------------------------------------
Only joint-space quantities are physical; sdot may be unbounded.  ``classify_stop`` sorts
each stop point (found numerically) into:

* "reversal": some leading joint's q_i' changes sign (the path retraces, or has a corner):
  qdot(t*) = 0, the motion stops; b(s*) stays finite (|q_i''| b <= A_i).  Handled on the plain
  grid, with b pinned to 0 at the stop node (no cost in the continuous limit).
* "monotone": every leading q_i' keeps its sign (the path keeps its direction) and the
  joint-space curve has finite curvature at q(s*).  The motion passes through with non-zero
  joint velocity: sdot -> inf, b = (qdot/q')^2 -> inf, T = int |q_i'|/|qdot_i| ds finite.
  Implementation: ``StopReparametrisedPath`` re-parametrises s in a window |s-s*| <= l by
  sigma - sigma* = sign(u) l |u/l|^p / p (u = s - s*, p = m + 1, m the order of the zero of q',
  observed), C^1 with G' = 1 outside the windows.  dq/dsigma is then finite and non-zero at
  sigma*, b_sigma finite, and the grid method runs unchanged on sigma (values at sigma* are
  limits: symmetric Richardson of dq/dsigma at |u| = 0.01 l, 0.02 l).  Exact for q = q0 + d u^p
  (straight line: checked against the bang-bang/trapezoid time over the total distance).
* "curved": direction kept but the curvature at q(s*) is infinite (q - q* = d u^p + e u^(p+k),
  e not parallel to d, k < p; e.g. q1 = u^3, q2 = u^3 + u^4).  |qdot|^2 kappa <= |qddot| forces
  qdot -> 0: a true stop, treated like a reversal (cross-checked against splitting the path at
  s* into two rest-to-rest problems).
``monotone="stop"`` restores the old (wrong) "always stop" convention, for comparison only.

Method (acceleration case)
--------------------------
* Mesh: knots = breakpoints + interior "stop points" (all q_i' = 0, found
  numerically).  Each knot segment is meshed by a fixed smooth map of a
  uniform parameter; next to stop points (and to path ends where q' = 0) the
  map is graded, s - s* ~ t^g, so that nested refinements keep a smooth
  error expansion.
* Discretisation ("midpoint collocation"): on interval [s_k, s_k+1] with
  midpoint m, b linear, sddot = (b_k+1 - b_k) / (2 Delta), and the
  acceleration constraint imposed at m with b(m) = (b_k + b_k+1)/2:
      |q'(m) (x - y)/(2 Delta) + q''(m) (x + y)/2| <= A,   y = b_k, x = b_k+1.
  This is linear in (y, x), second-order accurate and A-stable (which keeps
  it well behaved at zero-inertia points where q_i' -> 0).  The velocity
  limit b_k <= min V_i^2/q_i'(s_k)^2 is imposed at nodes.
* Backward pass computes the controllable set upper bound K_k (TOPP-RA style),
  forward pass is the greedy maximal-acceleration profile b_k+1 = min(K_k+1,
  max reachable) -- this is the exact optimum of the discrete problem.
* Time: T = sum 2 Delta / (sqrt b_k + sqrt b_k+1) (exact for constant sddot).
* Richardson extrapolation over nested meshes (N, 2N, 4N, 8N, ...), with the
  convergence order estimated from the data; error_estimate is the difference
  between the last two extrapolated values (or, when the observed order is
  erratic, a first-order bound from the last two raw values).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy import optimize

__all__ = ["OracleResult", "OracleUnreliableError", "oracle_time", "resolve_inertia",
           "unresolved_near_zeros", "find_stop_points", "classify_stop", "solve_on_mesh",
           "velocity_only_time", "build_mesh", "StopReparametrisedPath"]


@dataclass
class OracleResult:
    T: float
    T_estimates: list = field(default_factory=list)  # raw values on the nested meshes
    order: float = float("nan")  # observed convergence order
    error_estimate: float = float("nan")  # estimated absolute error of T
    nodes: list = field(default_factory=list)  # number of mesh intervals per level
    stop_points: tuple = ()
    reliable: bool = True  # False: a check failed (``reasons``); T is then not to be used
    converged: bool = True  # error_estimate <= tol * T (False: max_nodes reached first)
    reasons: tuple = ()

    def __float__(self):
        return float(self.T)


class OracleUnreliableError(RuntimeError):
    """The oracle cannot vouch for its value (``.result`` holds it, with ``reasons``)."""

    def __init__(self, message, result=None):
        super().__init__(message)
        self.result = result


# --------------------------------------------------------------------------- helpers
def _qd(path, s, order):
    out = np.asarray(path(np.asarray(s, float), order), float)
    return out.reshape(np.shape(s) + (path.dof,))


def find_stop_points(path, rel_tol=1e-9, n_sample=4001):
    """Points s where every |q_i'(s)| vanishes (relative to max |q'| on the path).

    Returns (interior_stop_points, start_is_stop, end_is_stop)."""
    s0, s1 = path.s_range
    bps = np.unique(np.clip(np.asarray(path.breakpoints, float), s0, s1))
    ss = np.unique(np.concatenate([np.linspace(s0, s1, n_sample), bps]))
    d1 = np.abs(_qd(path, ss, 1))
    scale = d1.max(axis=0)
    active = scale > 0
    if not active.any():
        return (), True, True
    g = (d1[:, active] / scale[active]).max(axis=1)

    def gf(x):
        return float((np.abs(_qd(path, np.array([x]), 1)[0, active]) / scale[active]).max())

    found = []
    for k in range(1, len(ss) - 1):
        if g[k] <= g[k - 1] and g[k] <= g[k + 1] and g[k] < 1e-2:
            a, b = ss[k - 1], ss[k + 1]
            # max_i |q_i'| is not smooth at the minimum: golden section (bounded) is fine
            r = optimize.minimize_scalar(gf, bounds=(a, b), method="bounded",
                                         options={"xatol": 1e-14 * max(1.0, abs(ss[k]))})
            x = float(r.x) if r.fun < g[k] else float(ss[k])
            if min(r.fun, g[k]) <= rel_tol ** 0.5 * 1e-1:
                found.append(_polish_stop(path, x, a, b, active))
    # also exact sample hits
    found = sorted(set(found))
    # merge near-duplicates
    merged = []
    for x in found:
        if merged and abs(x - merged[-1]) < 1e-9 * (s1 - s0):
            continue
        merged.append(x)
    interior = tuple(x for x in merged if s0 + 1e-9 * (s1 - s0) < x < s1 - 1e-9 * (s1 - s0))
    start = g[0] <= 1e-9
    end = g[-1] <= 1e-9
    return interior, bool(start), bool(end)


def _polish_stop(path, x, a, b, active):
    """Refine a stop point: root of the lowest derivative q_i^(k) (k=1..3) that changes sign."""
    for order in (1, 2, 3):
        ya = _qd(path, np.array([a]), order)[0]
        yb = _qd(path, np.array([b]), order)[0]
        roots = []
        for i in np.nonzero(active)[0]:
            if ya[i] * yb[i] < 0:
                def f(z, i=i, order=order):
                    return float(_qd(path, np.array([z]), order)[0, i])
                roots.append(optimize.brentq(f, a, b, xtol=1e-15, rtol=1e-15))
        if roots:
            return float(np.median(roots))
    return x


def _accel_length(path, V, A, n=2001):
    """Smallest s-distance needed to accelerate from rest to the velocity limit (rough)."""
    s0, s1 = path.s_range
    ss = np.linspace(s0, s1, n)
    d1 = np.abs(_qd(path, ss, 1))
    with np.errstate(divide="ignore", invalid="ignore"):
        bv = np.where(d1 > 0, (V / d1) ** 2, np.inf).min(axis=1)
        ua = np.where(d1 > 0, A / d1, np.inf).min(axis=1)
        ell = bv / (2 * ua)
    ell = ell[np.isfinite(ell) & (ell > 0)]
    return float(ell.min()) if ell.size else None


def _segment_map(t, a, b, grade_left, grade_right, g):
    if grade_left and grade_right:
        raise ValueError
    if grade_left:
        h = t ** g
    elif grade_right:
        h = 1.0 - (1.0 - t) ** g
    else:
        h = t
    return a + (b - a) * h


def build_mesh(path, n_base, stop_info=None, grade=1.0, min_per_seg=4, refine_level=0, ell=None):
    """Nested mesh: level l has n_base*2**l intervals (approximately, split over segments)."""
    s0, s1 = path.s_range
    if stop_info is None:
        stop_info = find_stop_points(path)
    interior, st, en = stop_info
    bps = [float(x) for x in path.breakpoints if s0 < x < s1]
    knots = sorted(set([s0, s1] + bps + list(interior)))
    stops = set(interior)
    if st:
        stops.add(s0)
    if en:
        stops.add(s1)
    # split segments that are graded at both ends
    segs = []
    for a, b in zip(knots[:-1], knots[1:]):
        gl, gr = a in stops, b in stops
        if gl and gr:
            m = 0.5 * (a + b)
            segs += [(a, m, True, False), (m, b, False, True)]
        else:
            segs.append((a, b, gl, gr))
    L = s1 - s0
    if ell is not None and ell * n_base < L:
        # geometric extra knots at rest points (ends, stop points): resolves acceleration
        # phases much shorter than the uniform spacing (e.g. V^2/A tiny), nested refinement kept
        extra = []
        for x0 in [s0, s1] + list(interior):
            dist = ell
            while dist < 2.0 * L / n_base:
                extra += [x0 - dist, x0 + dist]
                dist *= 2.0
        kk = sorted(set(knots) | {x for x in extra if s0 < x < s1})
        segs = [(a, b, False, False) for a, b in zip(kk[:-1], kk[1:])]
    pieces = []
    for a, b, gl, gr in segs:
        m = max(min_per_seg, int(math.ceil(n_base * (b - a) / L)))
        m *= 2 ** refine_level
        t = np.linspace(0.0, 1.0, m + 1)
        x = _segment_map(t, a, b, gl, gr, grade)
        pieces.append(x[:-1])
    pieces.append(np.array([s1]))
    return np.concatenate(pieces)


def _inertia_scale(path, x):
    """min_i |q_i'(x)| / (2 |q_i''(x)|): the s-length over which a joint's q_i' changes by its
    own size.  The explicit step is stable for joint i only where Delta <= this scale
    (rho_i = 2 Delta |q_i''| / |q_i'| <= 1); otherwise the discrete constraint invents a bound
    b <= A_i / (|q_i''| (1 - 1/rho_i)) that the continuous problem does not have."""
    x = np.asarray(x, float)
    d1 = np.abs(_qd(path, x, 1))
    d2 = np.abs(_qd(path, x, 2))
    with np.errstate(divide="ignore", invalid="ignore"):
        lam = np.where(d2 > 0, d1 / (2 * d2), np.inf)
    # joints that do not move (q_i' = q_i'' = 0) have no constraint
    lam = np.where((d1 == 0) & (d2 == 0), np.inf, lam)
    return lam.min(axis=-1)


def resolve_inertia(path, s, delta_min):
    """Bisect the intervals of mesh ``s`` until each is no longer than
    max(delta_min, the inertia scale at its ends and midpoint) (see ``_inertia_scale``).

    Near-zeros of some q_i' (|q_i'| small but non-zero, e.g. at a breakpoint where q_i' has a
    corner) get a geometric cluster of knots down to their scale, so that the nested uniform
    refinements of this mesh are in the asymptotic regime there; at exact zeros (zero-inertia
    and stop points) the grading stops at delta_min."""
    s = np.asarray(s, float)
    knots = [s]
    a, b = s[:-1], s[1:]
    la, lb = _inertia_scale(path, a), _inertia_scale(path, b)
    while a.size:  # breadth first, vectorised: one path call per bisection level
        m = 0.5 * (a + b)
        lm = _inertia_scale(path, m)
        lam = np.minimum(np.minimum(la, lb), lm)
        split = ((b - a) > np.maximum(delta_min, RESOLVE_FRACTION * lam)) & (b - a > 2 * delta_min)
        if not split.any():
            break
        a, b, m = a[split], b[split], m[split]
        la, lb, lm = la[split], lb[split], lm[split]
        knots.append(m)
        a, b = np.concatenate([a, m]), np.concatenate([m, b])
        la, lb = np.concatenate([la, lm]), np.concatenate([lm, lb])
    return np.unique(np.concatenate(knots))


def unresolved_near_zeros(path, A, base, s, b, rest, load_min=0.5):
    """Where the inertia grading of ``base`` stopped at its floor although the scale is not
    that of an exact zero: (s, joint) of base intervals longer than joint i's inertia scale
    (see ``_inertia_scale``) in which q_i' keeps a strict sign and, on the finest mesh ``s``
    with its profile ``b``, joint i's curvature term |q_i''| b uses at least ``load_min`` of
    A_i.  There the discrete constraint bounds b where the continuous problem does not, the
    error is not in its asymptotic regime and the extrapolated T cannot be trusted.
    Intervals touching a rest point (``rest``: ends with q' = 0, pinned stop points) and
    intervals within 4 lengths of a zero of q_i' (true zero-inertia points, where
    b <= A_i/|q_i''| is real; a zero is a sign change or |q_i'| <= 1e-6 max |q_i'|) are
    excluded."""
    a_, b_ = base[:-1], base[1:]
    m_ = 0.5 * (a_ + b_)
    d1 = [_qd(path, x, 1) for x in (a_, m_, b_)]
    d2 = [np.abs(_qd(path, x, 2)) for x in (a_, m_, b_)]
    with np.errstate(divide="ignore", invalid="ignore"):
        lam = np.min([np.where(dd > 0, np.abs(d) / (2 * dd), np.inf) for d, dd in zip(d1, d2)],
                     axis=0)
    keeps = (d1[0] * d1[1] > 0) & (d1[1] * d1[2] > 0)
    long_ = (b_ - a_)[:, None] > 1.01 * lam
    rest = np.asarray(sorted(rest), float)
    if rest.size:
        touch = np.isin(a_, rest) | np.isin(b_, rest)
        long_ &= ~touch[:, None]
    cand = np.argwhere(long_ & keeps)
    out = []
    if not cand.size:
        return out
    q2 = np.abs(_qd(path, s, 2))
    load = q2 * np.asarray(b)[:, None] / np.asarray(A, float)
    s0, s1 = path.s_range
    scale = np.max(np.abs(np.concatenate(d1)), axis=0)
    for k, i in cand:
        # a sign change (or zero) of q_i' within 4 interval lengths: the floor of the grading
        # next to an exact zero, not a near-zero
        h = b_[k] - a_[k]
        xs = np.array([max(s0, a_[k] - 4 * h), a_[k], b_[k], min(s1, b_[k] + 4 * h)])
        v = _qd(path, xs, 1)[:, i]
        v = np.where(np.abs(v) <= 1e-12 * scale[i], 0.0, v)  # rounding residue of a zero
        if np.any(v[:-1] * v[1:] <= 0):
            continue
        # a zero without a sign change (double zero, e.g. at a stop point)
        r = optimize.minimize_scalar(lambda x, i=i: abs(float(_qd(path, np.array([x]), 1)[0, i])),
                                     bounds=(xs[0], xs[-1]), method="bounded",
                                     options={"xatol": 1e-3 * h})
        if r.fun <= 1e-6 * scale[i]:
            continue
        lo, hi = np.searchsorted(s, [a_[k], b_[k]])
        if np.any(load[lo:hi + 1, i] >= load_min):
            out.append((float(m_[k]), int(i)))
    return out


def _subdivide(s, level):
    """Each interval of s split into 2**level equal parts (nested meshes)."""
    if level == 0:
        return s
    k = 2 ** level
    t = np.arange(k) / k
    inner = (s[:-1, None] + np.diff(s)[:, None] * t[None, :]).reshape(-1)
    return np.concatenate([inner, s[-1:]])


# --------------------------------------------------------------------------- discrete solve
def solve_on_mesh(path, V, A, s, return_profile=False, scheme="euler", pin_zero=None):
    """Exact optimum of the midpoint-collocation discretisation on mesh s. Returns T (and b)."""
    V = np.asarray(V, float)
    A = np.asarray(A, float)
    n = len(s) - 1
    dlt = np.diff(s)
    a_n = _qd(path, s, 1)  # at nodes
    with np.errstate(divide="ignore", invalid="ignore"):
        vm = np.where((np.abs(a_n) > 0) & np.isfinite(V), (V / np.abs(a_n)) ** 2, np.inf)
    vmvc = vm.min(axis=1)
    if scheme == "midpoint":
        m = 0.5 * (s[:-1] + s[1:])
        a = _qd(path, m, 1)
        c = _qd(path, m, 2)
        alpha = a / (2 * dlt[:, None]) + 0.5 * c  # coefficient of x = b_{k+1}
        gamma = -a / (2 * dlt[:, None]) + 0.5 * c  # coefficient of y = b_k
    else:  # "euler": constraint at s_k on (b_k, u_k), b_{k+1} = b_k + 2 Delta u_k
        a = a_n[:-1]
        c = _qd(path, s[:-1], 2)
        alpha = a / (2 * dlt[:, None])
        gamma = -a / (2 * dlt[:, None]) + c
    # |alpha x + gamma y| <= A
    nz = alpha != 0
    with np.errstate(divide="ignore", invalid="ignore"):
        w = np.where(nz, A / np.abs(alpha), np.inf)  # half width of x-interval
        r = np.where(nz, -gamma / alpha, 0.0)  # x-interval centre slope in y
        # alpha == 0: |gamma y| <= A
        ybound0 = np.where(~nz & (gamma != 0), A / np.abs(gamma), np.inf).min(axis=1)
    # interval MVC on y: lower_i(y) <= upper_j(y)  and upper_j(y) >= 0
    ri = r[:, :, None]
    rj = r[:, None, :]
    wsum = w[:, :, None] + w[:, None, :]
    dr = ri - rj
    with np.errstate(divide="ignore", invalid="ignore"):
        pb = np.where(dr > 0, wsum / dr, np.inf)
        pb = np.where(np.isfinite(wsum), pb, np.inf)
        ymvc = pb.reshape(n, -1).min(axis=1)
        nb = np.where((r < 0) & nz, w / (-r), np.inf).min(axis=1)
    ymax = np.minimum(np.minimum(ymvc, nb), np.minimum(ybound0, vmvc[:-1]))
    ymax = np.maximum(ymax, 0.0)
    if pin_zero is not None and len(pin_zero):
        # interior stop points: the motion must stop there in joint space (q' = 0 and finite sdot
        # give qdot = 0); pinning b = 0 at the node costs no time in the continuous limit.
        ymax[np.asarray(pin_zero, int)] = 0.0

    # ---- backward pass: K_k = min(ymax_k, min_{r_i>0} (K_{k+1} + w_i)/r_i)
    # prune lines; keep per interval lists of (w_i/r_i, 1/r_i) for r_i>0 and finite w
    finite = nz & np.isfinite(w)
    bl_mask = finite & (r > 0)
    fl_mask = finite
    K = np.empty(n + 1)
    K[n] = 0.0
    bint = np.where(bl_mask, w / np.where(bl_mask, r, 1.0), np.inf)
    bslope = np.where(bl_mask, 1.0 / np.where(bl_mask, r, 1.0), np.inf)
    ymax_l = ymax.tolist()
    bp1, bq1, bmul = _prune_lines(bint, bslope, np.minimum(np.append(ymax[1:], 0.0), 1e300))
    Kl = [0.0] * (n + 1)
    Kk = 0.0
    for k in range(n - 1, -1, -1):
        v = ymax_l[k]
        if k in bmul:
            for p, q in bmul[k]:
                t = p + q * Kk
                if t < v:
                    v = t
        else:
            t = bp1[k] + bq1[k] * Kk
            if t < v:
                v = t
        Kk = v
        Kl[k] = v
    K = np.asarray(Kl)
    # ---- forward pass
    fint = np.where(fl_mask, w, np.inf)
    fslope = np.where(fl_mask, r, 0.0)
    fp1, fq1, fmul = _prune_lines(fint, fslope, np.minimum(ymax, 1e300))
    b = [0.0] * (n + 1)
    bk = 0.0
    for k in range(n):
        v = Kl[k + 1]
        if k in fmul:
            for p, q in fmul[k]:
                t = p + q * bk
                if t < v:
                    v = t
        else:
            t = fp1[k] + fq1[k] * bk
            if t < v:
                v = t
        if v < 0.0:
            v = 0.0
        bk = v
        b[k + 1] = v
    b = np.asarray(b)
    sb = np.sqrt(b)
    with np.errstate(divide="ignore"):
        T = float(np.sum(2 * dlt / (sb[:-1] + sb[1:])))
    if return_profile:
        return T, b, K
    return T


def _prune_lines(p, q, xmax):
    """Lines p_ki + q_ki x (x in [0, xmax_k]) that can attain the row minimum.

    Returns (p1, q1, multi): p1/q1 float lists with the single dominant line of each row (or
    p1 = inf if the row has no finite line), and multi: dict row -> list of (p, q) for rows
    where different lines are minimal at the two ends of [0, xmax]."""
    n, d = p.shape
    fin = np.isfinite(p) & np.isfinite(q)
    finx = np.isfinite(xmax)
    xm = np.where(finx, xmax, 0.0)[:, None]
    v0 = np.where(fin, p, np.inf)
    with np.errstate(invalid="ignore"):
        v1 = np.where(fin, p + q * xm, np.inf)
    i0 = np.argmin(v0, axis=1)
    i1 = np.argmin(v1, axis=1)
    rows = np.arange(n)
    single = (i0 == i1) & finx
    # unbounded x range: the smallest slope wins eventually; keep all lines there
    p1 = np.where(fin[rows, i0], p[rows, i0], np.inf)
    q1 = np.where(fin[rows, i0], q[rows, i0], 0.0)
    multi = {}
    for k in np.nonzero(~single & fin.any(axis=1))[0].tolist():
        multi[k] = [(float(p[k, i]), float(q[k, i])) for i in range(d) if fin[k, i]]
    return p1.tolist(), q1.tolist(), multi


# --------------------------------------------------------------------------- velocity only
def velocity_only_time(path, V, rel=1e-13):
    """int max_i |q_i'|/V_i ds, with kinks located and Gauss-Legendre on smooth pieces."""
    V = np.asarray(V, float)
    s0, s1 = path.s_range
    bps = sorted(set([s0, s1] + [float(x) for x in path.breakpoints if s0 < x < s1]))
    use = np.isfinite(V)
    if not use.any():
        return 0.0
    idx = np.nonzero(use)[0]

    def f(x):
        d = np.abs(_qd(path, np.asarray(x, float), 1)[..., idx]) / V[idx]
        return d.max(axis=-1)

    def fs(x):  # signed parts, kinks at zeros of these
        d = _qd(path, np.asarray(x, float), 1)[..., idx] / V[idx]
        return d

    total = 0.0
    xg, wg = np.polynomial.legendre.leggauss(20)
    for a, b in zip(bps[:-1], bps[1:]):
        # kink candidates: zeros of q_i' and of |q_i'|/V_i - |q_j'|/V_j (sign changes on a sample)
        ss = np.linspace(a, b, 2001)
        d = fs(ss)
        funcs, cols = [], []
        for i in range(d.shape[1]):
            funcs.append(lambda x, i=i: fs(np.array([x]))[0, i])
            cols.append(d[:, i])
            for j in range(i + 1, d.shape[1]):
                funcs.append(lambda x, i=i, j=j: fs(np.array([x]))[0, i] - fs(np.array([x]))[0, j])
                cols.append(d[:, i] - d[:, j])
                funcs.append(lambda x, i=i, j=j: fs(np.array([x]))[0, i] + fs(np.array([x]))[0, j])
                cols.append(d[:, i] + d[:, j])
        kinks = [a, b]
        for fn, col in zip(funcs, cols):
            sg = np.sign(col)
            for k in np.nonzero(sg[:-1] * sg[1:] < 0)[0]:
                kinks.append(optimize.brentq(fn, ss[k], ss[k + 1], xtol=1e-15, rtol=1e-15))
        kinks = np.unique(kinks)
        for x0, x1 in zip(kinks[:-1], kinks[1:]):
            if x1 <= x0:
                continue
            # f is smooth (polynomial-like) on [x0, x1]; 20-pt GL on 4 sub-pieces
            sub = np.linspace(x0, x1, 5)
            for u0, u1 in zip(sub[:-1], sub[1:]):
                xs = 0.5 * (u1 - u0) * xg + 0.5 * (u0 + u1)
                total += 0.5 * (u1 - u0) * float(np.dot(wg, f(xs)))
    return total


# --------------------------------------------------------------------------- monotone stop points
def classify_stop(path, x, neighbours):
    """(kind, p) of an interior stop point x: "monotone", "curved" or "reversal".

    The leading joints (those whose |q_i'| is within 1e-2 of the largest at s* +- eta) decide:
    if every one keeps the sign of q_i' across x, the joint-space path keeps its direction
    ("monotone", passes through); otherwise it retraces or has a corner ("reversal", must
    stop). p = m + 1 with m the order of the zero of q' (observed from |q'| at eta, 2 eta)."""
    s0, s1 = path.s_range
    gap = min([x - s0, s1 - x] + [abs(x - y) for y in list(neighbours) + list(path.breakpoints)
                                  if abs(x - y) > 1e-12 * (s1 - s0)])
    eta = 1e-3 * gap
    d = _qd(path, np.array([x - 2 * eta, x - eta, x + eta, x + 2 * eta]), 1)
    mag = np.abs(d)
    lead = (mag[1] >= 1e-2 * mag[1].max()) | (mag[2] >= 1e-2 * mag[2].max())
    keeps = bool(np.all(np.sign(d[1, lead]) == np.sign(d[2, lead])))
    with np.errstate(divide="ignore", invalid="ignore"):
        ml = math.log2(mag[0].max() / mag[1].max())
        mr = math.log2(mag[3].max() / mag[2].max())
    if not (np.isfinite(ml) and np.isfinite(mr)):
        return "reversal", None
    m_l, m_r = round(ml), round(mr)
    if not keeps or m_l != m_r or m_l < 1 or abs(ml - m_l) > 0.2 or abs(mr - m_r) > 0.2:
        return "reversal", None
    p = m_l + 1
    # curvature of the joint-space curve at q(s*): with q - q* = d u^p + (transverse) u^(p+k),
    # the angle between the chords q*->q(s*+u) and q*->q(s*+2u) is ~ u^k and the curvature is
    # finite iff k >= p.  Infinite curvature forces |qdot| -> 0 (|qdot|^2 kappa <= |qddot|):
    # a true stop ("curved", treated like a reversal).
    k_obs = []
    for sgn in (-1.0, 1.0):
        uu = x + sgn * gap * np.array([0.0, 0.1, 0.2, 0.4])
        qq = _qd(path, uu, 0)
        ch = qq[1:] - qq[0]
        ch = ch / np.linalg.norm(ch, axis=1)[:, None]
        ang = [np.linalg.norm(ch[j + 1] - ch[j] * (ch[j] @ ch[j + 1])) for j in (0, 1)]
        if max(ang) < 1e-8:  # straight to rounding
            k_obs.append(np.inf)
        else:
            k_obs.append(math.log2(ang[1] / max(ang[0], 1e-300)))
    if min(k_obs) < p - 0.5:
        return "curved", p
    return "monotone", p


class StopReparametrisedPath:
    """path(s(sigma)) with sigma = G(s) graded at monotone stop points.

    In the window |u| <= l around each monotone stop s* (u = s - s*, q' ~ u^m, p = m + 1):
    G(s) = sigma* + sign(u) l |u/l|^p / p, so G' = |u/l|^(p-1) and dq/dsigma = q'/G' is finite
    and non-zero at s*; outside the windows G' = 1 (G is C^1, G'' jumps at the window ends,
    which are breakpoints). b_sigma = sigmadot^2 is then finite at the stop, and the usual
    grid method applies."""

    def __init__(self, path, stops):
        self.p = path
        self.dof = path.dof
        self.stops = []  # (s*, l, p, sigma*)
        s0, s1 = path.s_range
        knots = [s0, s1] + [float(b) for b in path.breakpoints if s0 < b < s1]
        for x, p, others in stops:
            near = [abs(x - y) for y in knots + list(others) if abs(x - y) > 0]
            ell = 0.5 * min(near)
            self.stops.append([x, ell, p, 0.0])
        self.stops.sort()
        for st in self.stops:
            st[3] = self._G_lin(st[0])
        self.s_range = (self._G_lin(s0), self._G_lin(s1))
        bps = set(self._G_lin(b) for b in knots)
        for x, ell, _p, sg in self.stops:
            bps |= {sg, self._G_lin(x - ell), self._G_lin(x + ell)}
        self.breakpoints = tuple(sorted(bps))

    def _G_lin(self, s):
        """G at points outside or on the border of every window (and at the stop points)."""
        out = s
        for x, ell, p, _ in self.stops:
            if s != x:
                out += (ell / p - ell) * (1.0 if s > x else -1.0) if abs(s - x) >= ell else math.nan
        return out

    def G(self, s):
        s = float(s)
        for x, ell, p, sg in self.stops:
            u = s - x
            if abs(u) <= ell:
                return sg + math.copysign(ell * abs(u / ell) ** p / p, u)
        return self._G_lin(s)

    def _inverse(self, sig):
        """s(sigma), s'(sigma), s''(sigma) (arrays)."""
        sig = np.asarray(sig, float)
        s = sig.copy()
        for _x, ell, p, sg in self.stops:
            s = s - np.sign(sig - sg) * (ell / p - ell)
        ds = np.ones_like(sig)
        dds = np.zeros_like(sig)
        for x, ell, p, sg in self.stops:
            dv = sig - sg
            w = np.abs(dv) <= ell / p
            if not w.any():
                continue
            t = np.maximum(p * np.abs(dv[w]) / ell, 1e-300)  # |u/l|^p
            sgn = np.where(dv[w] >= 0, 1.0, -1.0)
            r = t ** (1.0 / p)  # |u|/l
            s[w] = x + sgn * ell * r
            g1 = r ** (p - 1)  # G'
            g2 = sgn * (p - 1) * r ** (p - 2) / ell  # G''
            ds[w] = 1.0 / g1
            dds[w] = -g2 / g1 ** 3
        return s, ds, dds

    R_NODE = 1e-2  # |u|/l below which values are replaced by their limits (rounding)

    def _raw(self, sig, order):
        s, ds, dds = self._inverse(sig)
        s = np.clip(s, *self.p.s_range)
        if order == 0:
            return _qd(self.p, s, 0)
        q1 = _qd(self.p, s, 1)
        if order == 1:
            return q1 * ds[..., None]
        if order == 2:
            q2 = _qd(self.p, s, 2)
            return q2 * (ds ** 2)[..., None] + q1 * dds[..., None]
        raise ValueError("order must be 0, 1 or 2")

    def __call__(self, sig, order=0):
        sig = np.asarray(sig, float)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            out = self._raw(sig, order)
        if order == 0:
            return out
        flat_s = sig.reshape(-1)
        flat = out.reshape(-1, self.dof)
        for _x, ell, p, sg in self.stops:
            ds_node = ell * self.R_NODE ** p / p  # sigma offset of |u| = R_NODE l
            near = np.nonzero(np.abs(flat_s - sg) < ds_node)[0]
            if not near.size:
                continue
            if order == 1:
                # dq/dsigma is smooth in u: symmetric Richardson of the values at |u| = r, 2r
                f1 = self._raw(np.array([sg - ds_node, sg + ds_node]), 1).mean(axis=0)
                f2 = self._raw(np.array([sg - ds_node * 2 ** p, sg + ds_node * 2 ** p]),
                               1).mean(axis=0)
                flat[near] = (4 * f1 - f2) / 3
            else:
                # one-sided (the interval to the right); infinite at a curved stop, where the
                # large value correctly forces sigmadot -> 0
                flat[near] = self._raw(np.array([sg + ds_node]), 2)[0]
        return flat.reshape(out.shape)


# --------------------------------------------------------------------------- driver
RESOLVE_LEVELS = 10  # inertia grading stops at (uniform spacing) / 2**RESOLVE_LEVELS
RESOLVE_FRACTION = 1.0  # interval length <= this fraction of the inertia scale
EXPONENTS = (1.0, 1.5, 2.0, 2.5, 3.0)


def _richardson(Ts, exponents=EXPONENTS):
    """Richardson table for T_h = T + c1 h + c2 h^1.5 + c3 h^2 + ... (mesh halved each level).

    The h^1.5 term is what the first-order scheme shows at zero-inertia / stop points and at
    b = 0 ends; the expansion is verified against closed forms in the tests.
    Returns (T, observed_order_of_raw_sequence, error_estimate)."""
    Ts = [float(t) for t in Ts]
    cols = [Ts]
    for p in exponents:
        prev = cols[-1]
        if len(prev) < 2:
            break
        f = 2.0 ** p
        cols.append([(f * prev[k + 1] - prev[k]) / (f - 1) for k in range(len(prev) - 1)])
    # observed raw order from the last three raw values
    order = float("nan")
    if len(Ts) >= 3:
        d1, d2 = Ts[-2] - Ts[-3], Ts[-1] - Ts[-2]
        if d1 * d2 > 0 and abs(d2) < abs(d1):
            order = math.log2(d1 / d2)
    floor = 1e-13 * abs(Ts[-1])
    # best column: the highest one with >= 2 entries; error = spread of its last two entries,
    # but never less than the change from the previous column (guards against lucky agreement)
    best = None
    for c in range(len(cols) - 1, 0, -1):
        if len(cols[c]) >= 2:
            best = c
            break
    if best is None:
        return Ts[-1], order, abs(Ts[-1] - Ts[-2]) if len(Ts) > 1 else float("inf")
    T = cols[best][-1]
    # honest bound: the first-order-eliminated sequence converges with order >= 1.5 in all classes
    # tested, so its last change bounds its own error; the higher columns are usually better
    # but can be fooled by the non-smooth (switch-point) part of the error.
    err = max(abs(cols[best][-1] - cols[best][-2]), abs(cols[1][-1] - cols[1][-2]), floor)
    return T, order, err


def oracle_time(path, V, A=None, *, tol=1e-7, n_base=None, levels=6, max_nodes=200_000,
                grade=1.0, scheme="euler", pin_stops=True, monotone="pass", resolve=True,
                strict=True):
    """Minimum rest-to-rest traversal time of ``path`` under joint velocity (and acceleration)
    bounds.

    Returns OracleResult(T, T_estimates, order, error_estimate). ``tol`` is a relative target:
    further mesh levels are added (up to ``max_nodes`` intervals) while error_estimate > tol*T
    (``converged`` says whether it was met).  ``resolve`` grades the base mesh to the inertia
    scale of every joint (``resolve_inertia``); the trust check (``unresolved_near_zeros``)
    then raises ``OracleUnreliableError`` (``strict``) or sets ``reliable = False``.
    """
    V = np.broadcast_to(np.asarray(V, float), (path.dof,)).copy()
    if A is None:
        T = velocity_only_time(path, V)
        return OracleResult(T, [T], float("inf"), 1e-12 * max(T, 1e-300))
    A = np.broadcast_to(np.asarray(A, float), (path.dof,)).copy()
    if np.any(~(A > 0)) or np.any(~np.isfinite(A)):
        raise ValueError("A must be finite positive")
    if np.any(~(V > 0)):
        raise ValueError("V must be positive (inf allowed)")
    info = find_stop_points(path)
    interior = info[0]
    kinds = [classify_stop(path, x, interior) for x in interior]
    mono = [(x, p, interior) for x, (k, p) in zip(interior, kinds) if k == "monotone"]
    if mono and monotone != "stop":
        path = StopReparametrisedPath(path, mono)
        rev = tuple(path.G(x) for x, (k, _) in zip(interior, kinds) if k != "monotone")
        info = (rev, info[1], info[2])
    nb = len(path.breakpoints)
    if n_base is None:
        n_base = max(500, 20 * nb)
    ell = _accel_length(path, V, A)
    Ts, nodes = [], []
    lvl = 0
    res = None
    base = build_mesh(path, n_base, info, grade=grade, refine_level=0, ell=ell)
    if resolve:
        L = path.s_range[1] - path.s_range[0]
        base = resolve_inertia(path, base, L / n_base / 2 ** RESOLVE_LEVELS)
    while True:
        s = _subdivide(base, lvl)
        pin = np.searchsorted(s, np.asarray(info[0], float)) if pin_stops else None
        T_l, b_fine, _ = solve_on_mesh(path, V, A, s, return_profile=True, scheme=scheme,
                                       pin_zero=pin)
        Ts.append(T_l)
        nodes.append(len(s) - 1)
        lvl += 1
        if len(Ts) >= levels:
            T, p, err = _richardson(Ts)
            res = OracleResult(T, list(Ts), p, err, list(nodes), interior)
            if err <= tol * abs(T) or 2 * nodes[-1] > max_nodes:
                break
    res.converged = bool(res.error_estimate <= tol * abs(res.T))
    # trust check on the finest mesh: every near-zero of a loaded joint resolved
    s0, s1 = path.s_range
    rest = list(info[0]) + ([s0] if info[1] else []) + ([s1] if info[2] else [])
    bad = unresolved_near_zeros(path, A, base, s, b_fine, rest)
    if bad:
        res.reliable = False
        res.reasons = tuple(f"joint {i}'s q' near zero at s = {x:.9g} is not resolved by the "
                            f"mesh (its inertia scale is below the grading floor)"
                            for x, i in bad[:5])
        if strict:
            raise OracleUnreliableError("oracle_time: " + "; ".join(res.reasons), res)
    return res
