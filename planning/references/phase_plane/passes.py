r"""The two passes: controllable upper bound (backward) and optimal profile (forward).

Let :math:`\alpha(s, b) \le \ddot s \le \beta(s, b)` be the admissible accelerations and
MVC the maximum velocity curve.  The backward pass integrates :math:`U' = 2\alpha(s, U)`
from the final rest state, clipped at the MVC; the forward pass integrates
:math:`b' = 2\beta(s, b)` from the initial rest state, clipped at :math:`U` (the
continuous limit of the reachability analysis of TOPP-RA).  Both are integrated
exactly: between events the solution is one closed-form curve of :mod:`.arcs`; which
curve follows an event is decided by comparing Taylor/Laurent series of the candidates
(lexicographically), so tangencies and 0/0 limits are exact.  The switching points of
Bobrow / Shin-McKay / Pfeiffer-Johanni (tangent, discontinuity and zero-inertia points)
are the points where :math:`U` leaves the MVC; no separate switching-point search.

References
----------
.. [1] J. E. Bobrow, S. Dubowsky and J. S. Gibson, Int. J. Robotics Research 4(3), 1985.
.. [2] K. G. Shin and N. D. McKay, IEEE Trans. Automatic Control 30(6), 1985.
.. [3] F. Pfeiffer and R. Johanni, IEEE J. Robotics and Automation 3(2), 1987.
.. [4] Z. Shiller and H.-H. Lu, J. Dyn. Sys., Meas., Control 114(1), 1992.
.. [5] Q.-C. Pham, IEEE Trans. Robotics 30(6), 2014.
"""

from __future__ import annotations

import math

import numpy as np

from ...errors import SolverFailedError
from .accel_events import ACC_XMAX, _slope, accel_event_points, admissible_at
from .arcs import (
    D_ZERO,
    CandidateSet,
    Curve,
    Segment,
    curve_n_at,
    curve_series,
    curve_value,
    curve_w,
    follow_events,
    free_curve,
    free_curves,
    free_event_nonzero,
    free_events,
    free_slopes,
    mvc_candidates,
    signs,
    state_w,
)
from .meets import deflated_zi, meet_series_nz
from .polynomials import (
    _EXPF,
    SQUARE_ZERO,
    amax,
    compare,
    laurent_value,
    pval,
    shift,
    shift_rows,
    stack,
)
from .roots import SMALL_BATCH, _deflate_far_sel, earliest_root, earliest_roots_each
from .sign_roots import CARRY_GAP, _member_search, _sign_free, next_sign_change
from .sign_roots import prepare as prepare_signs
from .stops import _zero_speed_at

#: Relative agreement of a candidate's value with the current b to count as passing
#: through the current point (event points are polished to ~1e-12 relative).
MATCH_REL = 1e-8
#: A ceiling below the current b by more than this (relative) clips the state down to
#: it; within it the ceiling is a tie, decided by the series comparison.
CLIP_REL = 1e-9
#: A step ending this close (in x) to the piece end ends the piece.
END_SNAP = 1e-13
#: Relative slope gap above which the lowest of several curves through one point is
#: decided by the slopes alone (the series comparison resolves 1e-9).
SLOPE_GAP = 1e-7
#: A relative slope gap below this between the two lowest curves, one of them a ceiling
#: tie that is a member of the maximum velocity curve, is left to the series comparison
#: as well: at a tangency event (a free arc leaving
#: a member of the maximum velocity curve where an acceleration limit becomes binding)
#: the slopes are equal at the exact point, and next to a pole of a velocity curve (huge
#: curvature) the located point's error leaves a gap that the second-order terms
#: overturn within 1e-10 to 1e-8 in x (seen: 3.6e-7 and 2.9e-5, and the pass followed a
#: velocity curve needing 8 to 1260 times the acceleration bound).
TANGENT_GAP = 1e-3
#: Kinds of the maximum-velocity-curve members (the ties TANGENT_GAP applies to; a free
#: arc followed as a segment of U is left to SLOPE_GAP: on a 1-DoF Hermite path the series
#: comparison took a forward arc above such a segment, 2.5e-6 apart in slope).
MEMBER_KINDS = ("velocity", "mvc")
#: An event point where some moving joint has |q_j'| below this fraction of max|q_j'| is
#: a simple zero of q_j' located inexactly (e.g. as a double root of a meet polynomial):
#: it is snapped to the zero of q_j' (Newton) if that is within SNAP_X.  Left off by
#: ~1e-13, the 0/0 limit of joint j's arcs there (a zero-inertia point) would read as a
#: pole and the arc through it would be lost.
SNAP_REL = 1e-9
SNAP_X = 1e-9
#: A ceiling candidate whose value differs from b0 by more than MATCH_REL but by no more
#: than its slope times X_RES units in the last place of x is a tie as well: an event
#: point is a float x, so a curve steep on the scale of the step to it (b ~ 1e-12 reached
#: over dx ~ 2e-9 next to the path end) is placed there only to |b'| ulp(x), i.e. to
#: ~5e-8 relative; read as not passing through, the forward pass left U by an
#: acceleration arc (velocity sqrt(2) times its bound at the end of a straight path).
X_RES = 4.0
#: Safety cap on the number of events of one pass.
MAX_EVENTS = 100_000


def _free_matches(cands, x0, b0, inf_state):
    """Free arcs through the current state (their Laurent series are taken later)."""
    out = []
    fast = not inf_state and b0 != 0
    for c in cands:
        if fast:
            dv = c.d_at(x0)
            if abs(dv) > D_ZERO * c.dmax():
                if abs(curve_n_at(c, x0)[0] / dv - b0) <= MATCH_REL * abs(b0):
                    out.append(c)
                continue
        L = curve_series(c, x0)
        if L is None:
            continue
        v = laurent_value(L)
        if inf_state:
            ok = v == math.inf
        elif b0 != 0:
            ok = abs(v - b0) <= MATCH_REL * abs(b0)
        else:
            ok = v == 0.0
        if ok:
            out.append(c)
    return out


def _snap_to_zero_velocity(pc, x):
    """x moved onto a nearby simple zero of a moving joint's q_j' (see SNAP_REL)."""
    Pm, _, _, nP = pc.free_base()
    pmax = pc.cache.get("pmax")
    if pmax is None:
        pmax = pc.cache["pmax"] = [SNAP_REL * v for v in np.abs(Pm).max(axis=1).tolist()]
    if not any(abs(v) <= t for v, t in zip((Pm @ (x ** _EXPF[:nP])).tolist(), pmax)):
        return x                              # no joint near a zero of q_j' (one product)
    for j in pc.act:
        P = pc.P[j]
        if len(P) < 2:
            continue
        sc = amax(P)
        v = pval(P, x)
        if abs(v) > SNAP_REL * sc:
            continue
        dP = P[1:] * _EXPF[1:len(P)]
        xs = x
        for _ in range(3):
            dv = pval(dP, xs)
            if dv == 0.0:
                break
            xs -= pval(P, xs) / dv
        if abs(xs - x) <= SNAP_X and pc.x_lo <= xs <= pc.x_hi and abs(pval(P, xs)) <= abs(v):
            return xs
    return x


def _gap(a, b, rel):
    """The keys a <= b differ by more than ``rel`` (relative): equal keys never do."""
    return b - a > rel * (abs(a) + abs(b)) + 1e-300


def _member_tie(ties, nfree, idx):
    """Some index of ``idx`` (over the free curves, then ``ties``) is a ceiling tie that is
    a member of the maximum velocity curve (TANGENT_GAP applies)."""
    return any(q >= nfree and ties[q - nfree].kind in MEMBER_KINDS for q in idx)


def _screen_by_slope(curves, x0, d, nfree=None):
    """The curve lowest beyond x0 if its slope alone decides (all pass through the same
    point), else None: a slope gap above SLOPE_GAP is far beyond the series comparison's
    tolerance, so the result is the one the Laurent comparison would give (TANGENT_GAP
    where one of the two lowest is a member among the ceiling ties ``curves[nfree:]``)."""
    if len(curves) < 2:
        return curves[0] if curves else None
    sl = [_slope(c, x0) for c in curves]
    if any(v is None for v in sl):
        return None
    key = np.array(sl) * d
    order = np.argsort(key)
    a, b = key[order[0]], key[order[1]]
    tie = nfree is not None and _member_tie(curves[nfree:], nfree, (order[0], order[1]))
    if _gap(a, b, TANGENT_GAP if tie else SLOPE_GAP):
        return curves[order[0]]
    return None


def _polish_meet(c, cu, x, t, d, steps: int = 3):
    """The step t to where curve c meets the ceiling curve cu, refined by Newton steps on
    b_c - b_u evaluated from the curves' accurate forms (anchored N, D as a square): the
    root of the expanded meet polynomial N_c D_u - N_u D_c can be off by ~1e-10 next to
    a zero of q_j' (2e-10 seen), and the forward pass must then find the two curves tied
    there (a correction over 1e-7 is not a polish: the root is kept)."""
    xm = x + d * t
    for _ in range(steps):
        sc, su = _slope(c, xm), _slope(cu, xm)
        if sc is None or su is None or sc == su:
            break
        dx = (curve_value(c, xm) - curve_value(cu, xm)) / (sc - su)
        if not math.isfinite(dx) or abs(dx) > 1e-7:
            break                            # a polish, not a new search
        xm -= dx
        if dx == 0.0:
            break
    tn = d * (xm - x)
    return tn if tn > 0.0 else t


#: A velocity curve whose value at an event point of the backward pass lies this close
#: (relative) to the followed curve's, but not within MATCH_REL, meets it at a point
#: located inexactly (see :func:`_polish_member_meet`).
MEET_NEAR = 1e-5


def _polish_member_meet(c, cset, x, xn, d):
    """The event point xn of the backward pass along the curve c (a member of the maximum
    velocity curve or a free arc), moved onto the nearby point where a velocity curve
    meets c (Newton steps on their difference from the curves' accurate forms, within
    1e-7 in x), where the two values at xn differ by more than MATCH_REL but less than
    MEET_NEAR (relative).

    The meet polynomial N_c D_r - N_r D_c (for a free arc: its velocity-limit event) is
    expanded; next to a zero of q_j' (a pole of joint j's velocity curve, b ~ 1/q_j'^2,
    relative slope 2/|x - x_z|) its root can be off enough for the two values there to
    differ by more than MATCH_REL: the velocity curve then reads as not passing through
    the point, and the pass follows c on while that curve lies below it (seen: b 1e6 times
    over the velocity limit).  Where the values agree to MATCH_REL nothing changes."""
    bc = curve_value(c, xn)
    if not (math.isfinite(bc) and bc > 0):
        return xn
    best = None
    lo, hi = bc * (1 - MEET_NEAR), bc * (1 + MEET_NEAR)
    for r, j in enumerate(cset.joints):
        if cset.kinds[r] != "velocity":      # (the velocity rows come first)
            break
        if c.kind == "velocity" and c.joint == j:
            continue
        p = pval(cset.dps[r], xn)            # b = V_j^2 / q_j'^2 (the curve's own form)
        v = float(cset.Nm[r, 0]) / (p * p) if p != 0.0 else math.inf
        if not lo <= v <= hi:
            continue
        cr = cset.curve(r)
        v = curve_value(cr, xn)
        if not (math.isfinite(v) and MATCH_REL * bc < abs(v - bc) <= MEET_NEAR * bc):
            continue
        xm = xn
        for _ in range(4):
            sc, sr = _slope(c, xm), _slope(cr, xm)
            if sc is None or sr is None or sc == sr:
                break
            dx = (curve_value(c, xm) - curve_value(cr, xm)) / (sc - sr)
            if not math.isfinite(dx):
                break
            xm -= dx
            if dx == 0.0 or abs(xm - xn) > 1e-7:
                break
        if abs(xm - xn) > 1e-7 or d * (xm - x) <= 0.0:
            continue
        bm = curve_value(c, xm)
        if abs(curve_value(cr, xm) - bm) <= MATCH_REL * bm and \
                (best is None or abs(xm - xn) < abs(best - xn)):
            best = xm
    return xn if best is None else best


def _lowest(curves, x0, d, best=None, ties=False):
    """The curve lying lowest beyond x0 (ties to the later with ``ties``), as (series,
    curve); series are computed only when there is a choice to make."""
    for c in curves:
        if best is None:
            best = (None, c)
            continue
        if best[0] is None:
            best = (curve_series(best[1], x0), best[1])
        L = curve_series(c, x0)
        r = compare(L, best[0], d)
        if r < 0 or (ties and r == 0):
            best = (L, c)
    return best


def _slope_cluster(pc, A, x0, w, d, sg, nz, key, ties):
    """Where the smallest slopes tie (e.g. where a second joint's acceleration limit becomes
    binding, both arcs leave the point with the same slope): ``(free arcs, )`` of the free
    arcs whose slope key lies within SLOPE_GAP of the smallest (only these, and the ceiling
    ties, can lie lowest: the others are above by a clear first-order gap), or None (the
    full comparison) if the keys are not all finite or no clear gap separates the cluster
    from the other free arcs."""
    if not all(math.isfinite(v) for v in key):
        return None
    kf = key[:len(nz)]
    if not kf:
        return None
    a = min(key)
    inside = [v - a <= SLOPE_GAP * (abs(a) + abs(v)) + 1e-300 for v in kf]
    top = max(v for v, i in zip(kf, inside) if i) if any(inside) else a
    for v, i in zip(kf, inside):
        if not i and not _gap(top, v, SLOPE_GAP):
            return None
    return ([free_curve(pc, A, x0, w, d, sg[n], pc.act[n])
             for n, i in zip(nz, inside) if i],)


class Solver:
    """Both passes over the pieces ``pcs`` with boundary types ``bt``."""

    def __init__(self, pieces, btype, A, V):
        self.pcs, self.bt, self.A, self.V = pieces, btype, A, V
        self.nevents = 0
        #: (piece, x) where the backward pass carried a member across a sign change
        self.carried = set()

    def _ceiling_ties(self, k, x0, b0, w, ceil):
        """Split the ceiling candidates into (lowest value below b0, ties with b0)."""
        pc = self.pcs[k]
        ties = []
        is_set = isinstance(ceil, CandidateSet)
        if not math.isfinite(b0):
            curves = ceil.curves if is_set else ceil
            jd = int(w.argmax())
            for c in curves:
                L = curve_series(c, x0)
                if L is None or laurent_value(L) != math.inf:
                    continue
                wc = curve_w(pc, c, x0)
                if abs(wc[jd] - w[jd]) <= MATCH_REL * w[jd]:
                    ties.append(c)
            return None, ties
        vals = ceil.values(x0) if is_set else [curve_value(c, x0) for c in ceil]
        lim = b0 * (1 - CLIP_REL) - 1e-300
        below = [v for v in vals if v < lim and math.isfinite(v)]
        if below:
            return float(min(below)), []
        tol = MATCH_REL * max(abs(b0), 1e-300)
        xres = X_RES * math.ulp(max(abs(x0), 1.0))
        for r, v in enumerate(vals):
            if not math.isfinite(v):
                continue
            dv = abs(v - b0)
            if dv > tol and dv > MEET_NEAR * abs(b0):
                continue
            c = ceil.curve(r) if is_set else ceil[r]
            if dv > tol and is_set:          # expanded rows cancel near a pole: 4.6e-8 off
                dv = abs(curve_value(c, x0) - b0)
            if dv > tol:                     # within what x's resolution can place?
                sl = _slope(c, x0)
                if sl is None or dv > abs(sl) * xres:
                    continue
            if c.dmax() > 0:
                ties.append(c)
        return None, ties

    def decide(self, k, x0, b0, w, d, ceil, sg):
        """The curve followed from (x0, b0) in direction d, and the (possibly clipped) state."""
        pc = self.pcs[k]
        for _attempt in range(2):
            clip_to, ties = self._ceiling_ties(k, x0, b0, w, ceil)
            if clip_to is not None:
                b0 = clip_to
                w = state_w(pc, x0, b0)
                continue
            break
        if math.isfinite(b0) and b0 != 0:
            c = self._decide_by_slopes(pc, x0, b0, w, d, sg, ties)
            if isinstance(c, tuple):         # slopes tie: series of the tied arcs only
                return _lowest(ties, x0, d, _lowest(c[0], x0, d), ties=True)[1], b0, w
            if c is not None:
                return c, b0, w
        free = _free_matches(free_curves(pc, self.A, x0, w, d, sg), x0, b0,
                             not math.isfinite(b0))
        fast = _screen_by_slope(free + ties, x0, d, len(free)) if math.isfinite(b0) else None
        choice = (None, fast) if fast is not None else \
            _lowest(ties, x0, d, _lowest(free, x0, d), ties=True)
        if choice is None:
            raise SolverFailedError(f"phase plane: no admissible continuation at "
                                    f"s={pc.s_at(x0)!r} (an internal failure: every "
                                    "rest-to-rest problem with positive bounds is "
                                    "feasible)")
        return choice[1], b0, w

    def _decide_by_slopes(self, pc, x0, b0, w, d, sg, ties):
        """:func:`_screen_by_slope` over the free arcs (all joints at once, without making
        their curves) and the ceiling ties: the curve lowest beyond x0, or None where the
        slopes do not decide (or a free arc whose value there is a 0/0 limit passes
        through the state).  Every free arc with D(x0) > 0 passes through a state with
        finite b0 > 0 (N(x0) = w_j exactly); one with D(x0) = 0 only if its limit is b0
        (tested on its series, as in :func:`_free_matches`)."""
        sl, nz, degen = free_slopes(pc, self.A, x0, b0, d, sg)
        for n in degen:                      # a 0/0 arc through the state: series needed
            if _free_matches([free_curve(pc, self.A, x0, w, d, sg[n], pc.act[n])], x0, b0,
                             False):
                return None
        if ties:
            st = [_slope(c, x0) for c in ties]
            if any(v is None for v in st):
                return None
            sl = sl + st
        if not sl:
            return None
        key = [v * d for v in sl]
        if len(key) == 1:
            r = 0
        else:
            # the two smallest keys (equal ones never decide: b - a = 0 below)
            r = min(range(len(key)), key=key.__getitem__)
            a = key[r]
            b = min(key[:r] + key[r + 1:])
            if not _gap(a, b, SLOPE_GAP):
                return _slope_cluster(pc, self.A, x0, w, d, sg, nz, key, ties)
            r2 = min((q for q in range(len(key)) if q != r), key=key.__getitem__)
            if _member_tie(ties, len(nz), (r, r2)) and not _gap(a, b, TANGENT_GAP):
                return None                  # a ceiling tie near a tangency: the series
        if r < len(nz):
            n = nz[r]
            return free_curve(pc, self.A, x0, w, d, sg[n], pc.act[n])
        return ties[r - len(nz)]

    def rest_state(self, k, x0, d):
        """b at a rest point: the lowest zero-velocity arc (b may be > 0 at a cusp)."""
        pc = self.pcs[k]
        w = np.zeros(pc.dof)
        sg = signs(pc, x0, d)
        vals = []
        for n, j in enumerate(pc.act):
            if sg[n] == 0.0:
                continue
            # q_j'(x0) clear of zero (square_series' test): D(x0) > 0 and N(x0) = w_j = 0,
            # so the arc's series starts at a positive power: its value is 0.0 exactly
            p = shift(pc.P[j], x0)
            sc = amax(p)
            if sc > 0.0 and abs(float(p[0])) > SQUARE_ZERO * sc:
                vals.append(0.0)
                continue
            L = curve_series(free_curve(pc, self.A, x0, w, d, sg[n], j), x0)
            if L is not None:
                vals.append(laurent_value(L))
        return (min(vals) if vals else 0.0), w

    def _step_free(self, pc, k, x, d, span, c, useg):
        """Length of the step along a free arc: first event or meeting the ceiling U."""
        assert c.x0 == x                      # free arcs are anchored where they start
        C = free_events(pc, self.A, self.V, c)
        nz = free_event_nonzero(pc, self.V, c, self.A, C) if C.shape[0] else None
        t = earliest_root(C, x, d, span, True, local=True, nonzero=nz)
        if useg is None:
            return t
        tlim = min(t, span)
        hi = x + tlim
        segs = [us for us in useg[k] if us.xb > x + 1e-15 and us.xa < hi - 1e-15]
        if not segs:
            return t
        assert d > 0                          # the forward pass runs under the ceiling
        # where the arc meets each ceiling segment, inside that segment (one batch);
        # segments in increasing x: the first that is met is the earliest
        # (as Taylor coefficients about x, from the curves' local forms: meet_series)
        got = [meet_series_nz(c, us.curve if us.curve.D is c.D else
                              (deflated_zi(us.curve) or us.curve), x) for us in segs]
        mp = stack([g[0] for g in got])
        nzr = np.array([g[1] for g in got])
        lo_r = np.array([max(us.xa - x, 0.0) for us in segs])
        hi_r = np.array([min(hi, us.xb) - x for us in segs])
        # zeros at the piece end are no meets (at a stop both curves' D vanish there, the
        # meet polynomial with them to the order of the stop; rounding splits such a
        # 4-fold zero into roots ~1e-4 away: a spurious event, seen 4.8e-4 before a
        # pass-through stop): divided out as in earliest_root's far-end deflation, where
        # the piece ends with q' = 0
        zh = pc.cache.get("zero_hi")
        if zh is None:
            zh = pc.cache["zero_hi"] = _zero_speed_at(pc, pc.x_hi)
        mp, sel = _deflate_far_sel(mp, pc.x_hi - x, mp.size <= SMALL_BATCH) if zh else (mp, None)
        tt = np.full(len(segs), math.inf)
        if sel is None:
            tt = earliest_roots_each(mp, 0.0, lo_r, hi_r, nzr)
        elif sel.any():
            tt[sel] = earliest_roots_each(mp, 0.0, lo_r[sel], hi_r[sel], nzr[sel])
        hit = np.isfinite(tt).nonzero()[0]
        if hit.size and tt[hit[0]] < t:
            t = _polish_meet(c, segs[hit[0]].curve, x, float(tt[hit[0]]), d)
        return t

    def _no_event(self, pc, c, cset, xa, xb, d):
        """No event row of the followed curve c (other than those vanishing at xa)
        vanishes between xa and xb (beyond xa in direction d)."""
        if c.kind in ("accel", "decel"):
            C = shift_rows(free_events(pc, self.A, self.V, c), xa - c.x0)
            t = earliest_root(C, xa, d, abs(xb - xa), False, local=True)
        else:
            t = earliest_root(follow_events(pc, self.A, self.V, c, cset), xa, d, abs(xb - xa),
                              False)
            if t == math.inf:
                t = next_sign_change(pc, xa, d, abs(xb - xa), far=False)[0]
        return t == math.inf

    def run(self, d, k0, k1, useg=None):
        """d = -1: backward pass over pieces k1..k0 under the MVC; d = +1: forward pass over
        k0..k1 under the ceiling ``useg`` ({piece: [Segment]}).  Returns the segments."""
        segs = []
        k, x = (k0, self.pcs[k0].x_lo) if d > 0 else (k1, self.pcs[k1].x_hi)
        b0, w = self.rest_state(k, x, d)
        if useg is None:
            prepare_signs(self.pcs[k0:k1 + 1])
        carry = bound = along = None
        for _it in range(MAX_EVENTS):
            pc = self.pcs[k]
            xe = pc.x_hi if d > 0 else pc.x_lo
            sg = signs(pc, x, d)
            if useg is not None:
                u = _find_u(useg, k, x)
                ceil = [u] if u is not None else []
                cset = None
            else:
                ceil = cset = mvc_candidates(pc, self.A, self.V, sg)
            carried = carry is not None
            if carried:                       # across a sign change that leaves c as it is
                c, carry = carry, None
                self.carried.add((k, x))
            elif along is not None and ceil and ceil[0].N is along.N and \
                    ceil[0].D is along.D and ceil[0].useg.xa == x and (k, x) in self.carried:
                # the forward pass on U reaches a point where the backward pass carried
                # that curve across a sign change: no acceleration limit binds there (no
                # row of curve_events, both signs, within CARRY_GAP), so the pass stays
                # on U, as the decision would find (a curve of U that merely continues,
                # e.g. where an acceleration limit of the other sign binds, is decided)
                c = ceil[0]
            else:
                c, b0, w = self.decide(k, x, b0, w, d, ceil, sg)
            self.nevents += 1
            srows = ()
            span = abs(xe - x)
            if c.useg is None and c.kind in ("accel", "decel"):
                t = self._step_free(pc, k, x, d, span, c, useg)
            elif useg is not None:
                # along a segment of U to its end: the backward pass ended that segment at
                # the first event of its curve (for a maximum-velocity-curve member, the
                # first root of follow_events, which holds the curve's acceleration events
                # curve_events), so no acceleration limit binds inside it (a search there
                # found none on 594 segments of 149 problems)
                t = min(span, c.useg.xb - x)
            else:
                C = follow_events(pc, self.A, self.V, c, cset)
                ts, srows = next_sign_change(pc, x, d, span)
                t, bound = _member_search(C, x, d, span, ts, bound if carried else None)
                if not (ts < span and t > ts * (1 + CARRY_GAP) + 1e-12):
                    srows = ()                # (no sign change alone ends the step)
                t = min(t, ts)
            t = min(t, span)
            # to the end of a segment of U exactly (x + (xb - x) is xb only to ulp(x): a
            # junction 3e-8 off a braking arc's start, velocity 4.7e-9 over its bound)
            xn = c.useg.xb if (useg is not None and c.useg is not None
                               and t == c.useg.xb - x) else x + d * t
            if abs(xn - xe) <= END_SNAP:
                xn = xe
            elif xn != xe:
                xn = _snap_to_zero_velocity(pc, xn)
                if cset is not None:         # the backward pass
                    xm = _polish_member_meet(c, cset, x, xn, d)
                    # (an event moved onto a meet is a meet: no acceleration polish there)
                    if xm == xn:
                        xp, xr = accel_event_points(pc, self.A, c, x, xn, d)
                        if xp == xn:         # an acceleration event located early?
                            if xr != xn and self._no_event(pc, c, cset, xn, xr, d) and \
                                    admissible_at(pc, self.A, c, cset, xr, MATCH_REL):
                                xm = xr
                        elif d * (xp - xn) <= ACC_XMAX or self._no_event(pc, c, cset, xn, xp, d):
                            xm = xp
                    if xm != xn:
                        srows = ()            # a meet or an acceleration event there
                    xn = xm
            else:
                srows = ()
            a_, b_ = (x, xn) if d > 0 else (xn, x)
            if b_ > a_:
                segs.append(Segment(k, a_, b_, c))
            at_end = xn == xe
            bidx = (k + 1) if d > 0 else k
            if at_end and self.bt[bidx] == "pass":
                b0, w = math.inf, curve_w(pc, c, xn)
            else:
                b0 = curve_value(c, xn)
                if not math.isfinite(b0):       # only at rest / pass-through points
                    b0, w = math.inf, curve_w(pc, c, xn)
                else:
                    b0 = max(b0, 0.0)
                    w = state_w(pc, xn, b0)
            if srows and not at_end and 0.0 < b0 < math.inf and _sign_free(pc, c, srows):
                carry = c
            along = c if (useg is not None and c.useg is not None and not at_end
                          and xn == c.useg.xb and 0.0 < b0 < math.inf) else None
            x = xn
            if at_end:
                if (d > 0 and k == k1) or (d < 0 and k == k0):
                    break
                k += d
                x = self.pcs[k].x_lo if d > 0 else self.pcs[k].x_hi
                if math.isfinite(b0):
                    w = state_w(self.pcs[k], x, b0)
        else:
            raise SolverFailedError("phase plane: too many events")
        if d < 0:
            segs.reverse()
        return segs


def _find_u(useg, k, x):
    """The ceiling segment of U covering x (to the right), as a curve tagged with it."""
    best = None
    for us in useg[k]:
        if us.xa <= x + 1e-13 and us.xb > x + 1e-13 and (best is None or us.xa > best.xa):
            best = us
    if best is None:
        for us in useg[k]:
            if abs(us.xb - x) <= 1e-12:
                best = us
    if best is None:
        return None
    c = best.curve
    return Curve(c.N, c.D, c.kind, c.joint, c.sigma, c.pair, best, c.cst, x0=c.x0,
                 nloc=c.nloc, dp=c.dp, dmax=c._dmax, dpx=c._dpx, fac=c.fac, memo=c.memo)


def solve_segments(pieces, btype, A, V):
    """Backward then forward pass on every rest-to-rest sub-problem; all forward segments."""
    solver = Solver(pieces, btype, A, V)
    rest = [k for k in range(len(pieces) + 1) if btype[k] == "rest"]
    out = []
    for a_, b_ in zip(rest[:-1], rest[1:]):
        k0, k1 = a_, b_ - 1
        U = solver.run(-1, k0, k1)
        useg = {k: [] for k in range(k0, k1 + 1)}
        for us in U:
            useg[us.k].append(us)
        out.extend(solver.run(+1, k0, k1, useg))
    return out, solver.nevents, len(rest) - 1
