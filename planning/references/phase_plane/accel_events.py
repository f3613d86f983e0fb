"""Acceleration events located on the accurate forms of the curves (moved out of
:mod:`.passes`, unchanged, with the late-event case of :func:`_polish_accel_event`)."""

from __future__ import annotations

import math

from .arcs import D_ZERO, curve_n_at, curve_value
from .polynomials import pval


def _slope(c, x0):
    """db/dx of curve c at x0, or None where D(x0) is (nearly) zero."""
    dv = c.d_at(x0)
    if abs(dv) <= D_ZERO * c.dmax():
        return None
    n0, nx = curve_n_at(c, x0)
    dx = c.d_der_at(x0)
    return (nx * dv - n0 * dx) / (dv * dv)


#: Relative distance of a joint's acceleration along a followed member of the maximum
#: velocity curve from its bound, at an event point of the backward pass, below which the
#: point is polished onto the exact crossing (see :func:`_polish_accel_event`).
ACC_NEAR = 1e-4
#: Largest move of that polish (in x): the event rows' location error (1.3e-11 seen);
#: next to a pole of a velocity curve a joint's acceleration crosses its bound within
#: 1e-9 of events of another kind, which a larger move would displace (velocity 320 times
#: its bound on the scale-disparity problem of the tests).
ACC_XMAX = 1e-10
#: Where the bound is exceeded at xn (the event located late, 1.2e-4 over seen), a move
#: up to this far in x (7e-9 back toward x seen, 1.8e-9 beyond xn) and excesses up to
#: ACC_LATE; a move beyond xn by more than ACC_XMAX is kept by the backward pass only if
#: no other event of the curve lies in between (Solver._no_event).
ACC_XLATE, ACC_LATE = 1e-6, 1e-2


def _joint_accels(pc, c, x):
    """Joint accelerations q_m'' b + q_m' b'/2 along curve c at x (from b = N/D and its
    slope in their accurate forms), or None where the slope is undefined."""
    b, sl = curve_value(c, x), _slope(c, x)
    if sl is None or not math.isfinite(b):
        return None
    h = 0.5 * sl / pc.L
    return [pval(pc.R[m], x) * b + pval(pc.P[m], x) * h for m in pc.act]


def _polish_accel_event(pc, A, c, x, xn, d, acc=None):
    """The event point xn of the backward pass along a member c of the maximum velocity
    curve, moved onto the nearby point where a joint's acceleration along c reaches its
    bound (secant steps on |q_m_ddot| - A_m evaluated from the accurate forms, within
    ACC_XMAX in x), where it is within ACC_NEAR of the bound there but not to 1e-12.

    The event rows (:func:`.arcs.curve_events`, e.g. V_j^2 cross(m, j) -+ A_m q_j'^3 on a
    velocity curve) are expanded products: where q_j' is small they cancel (values ~1e-7
    against coefficients ~1e3), and the root is located only to ~1e-11 in x.  At a tangency
    of the curve with the acceleration arc of joint m the forward pass then reads the slopes
    1.4e-8 apart there, the first-order gap of the curvature times the location error, and
    follows the curve on while it needs up to 1.34 A_m (seen on a Hermite path, V_0 1e3
    below the other bounds); elsewhere the segment of U ended late, 1.35e-5 over the bound
    (hence ACC_NEAR = 1e-4).  Also on free arcs (their own joint excepted).  Where the
    bound is exceeded at xn (the event late: 1.2e-4 over on a velocity curve next to its
    pole, 4.8e-4 on a decel arc with q_i' 0.004 at its anchor, the event rows cancelling)
    the move may reach ACC_XLATE (in either direction: on a velocity curve the side
    already passed may be the one over the bound, 1.35e-5 at xn, the crossing 1.8e-9
    beyond), and the accurate form's noise there (5e-11 seen) is accepted up to 1e-6 of
    the excess.  The iterate nearest the bound is kept, not the last: once the secant has
    converged its steps are ulps of x, driven by the accurate form's noise, and can walk
    away (a 7-DoF Hermite path with V_0 1e3 below the other bounds, the event 6.6e-11 late,
    1.3e-7 over: the first step reached -3.2e-13, five more ended at 1.4e-12, beyond the
    1e-12 acceptance, and the late event stayed: rejected by the self-check).  ``acc``:
    the joint accelerations along c at xn, if computed already."""
    def setup(g):                            # (first step, reach, iterations) or None
        if not 1e-12 < abs(g) <= (ACC_LATE if g > 0 else ACC_NEAR):
            return None
        return ((-1e-9 * d, ACC_XLATE, 6) if g > 0 else (1e-9 * d, ACC_XMAX, 4))

    return _nearest_crossing(pc, A, c, xn, acc, setup, lambda xm, gm, g: (
        abs(gm) <= max(1e-12, 1e-6 * g) and d * (xm - x) > 0.0))


def _nearest_crossing(pc, A, c, xn, acc, setup, accept):
    """The point nearest xn where a joint's acceleration along c reaches its bound, by
    :func:`_secant` from xn, or xn: ``setup(g)`` gives the secant's first step, reach and
    iterations for a joint whose acceleration ratio minus 1 at xn is g (None: not that
    joint), ``accept(x, ratio - 1, g)`` judges its result.  A free arc's own joint is at
    its bound and left out.  ``acc``: the joint accelerations along c at xn, or None."""
    acc = _joint_accels(pc, c, xn) if acc is None else acc
    if acc is None:
        return xn
    best = None
    for n, m in enumerate(pc.act):
        g = abs(acc[n]) / A[m] - 1.0
        if m == c.joint and c.kind != "velocity" or (st := setup(g)) is None:
            continue
        got = _secant(pc, A, c, n, m, math.copysign(1.0, acc[n]), xn, g, *st)
        if got is None or not accept(*got, g) or not pc.x_lo <= got[0] <= pc.x_hi:
            continue
        if best is None or abs(got[0] - xn) < abs(best - xn):
            best = got[0]
    return xn if best is None else best


def _secant(pc, A, c, n, m, sgn, xn, g, h, reach, iters):
    """Secant steps from xn (where joint m's signed acceleration ratio minus 1 is g) onto
    its bound along c, first step h, within ``reach`` of xn: (x, ratio - 1) of the iterate
    nearest the bound, or None (left the reach, slope undefined, no iterate)."""
    xm, gm = xn, g
    best_m = None                            # the iterate nearest the bound (see above)
    for _ in range(iters):
        a2 = _joint_accels(pc, c, xm + h)
        if a2 is None:
            break
        g2 = sgn * a2[n] / A[m] - 1.0
        if g2 == gm:
            break
        step = -gm * h / (g2 - gm)
        if not math.isfinite(step) or abs(xm + step - xn) > reach:
            return None
        xm += step
        a1 = _joint_accels(pc, c, xm)
        if a1 is None:
            return None
        gm = sgn * a1[n] / A[m] - 1.0
        if best_m is None or abs(gm) < abs(best_m[1]):
            best_m = (xm, gm)
        h = -step if step != 0.0 else h
        if abs(gm) <= 1e-13 or step == 0.0:
            break
    return best_m


def _reach_early_crossing(pc, A, c, xn, d, acc=None):
    """Where :func:`_polish_accel_event` leaves the event point xn of the backward pass
    along c: the nearest point ahead of xn (direction d, within ACC_XLATE) where a joint
    whose acceleration along c is below its bound at xn (by up to ACC_LATE, relative)
    reaches it, or xn.  The event rows' root can fall short of the crossing as
    well as beyond it (next to a pole of a velocity curve, 1.6e-8 early in x, 2.4e-4 below
    the bound, seen); the curve's next step then starts 1.6e-8 before the crossing, where
    the cancelling row's leading coefficient reads as a zero at the point and is divided
    out: the crossing is lost and c followed on to 7.9 times the bound.  The caller keeps
    the move only if following c there is admissible: no event row of c vanishes in
    between (``Solver._no_event``) and :func:`admissible_at` the new point."""
    return _nearest_crossing(
        pc, A, c, xn, acc,
        lambda g: (1e-9 * d, ACC_XLATE, 8) if -ACC_LATE <= g < -1e-12 else None,
        lambda xm, gm, g: abs(gm) <= 1e-12 and d * (xm - xn) > 0.0)


def accel_event_points(pc, A, c, x, xn, d):
    """(:func:`_polish_accel_event`, :func:`_reach_early_crossing` where the polish leaves
    xn, else xn) from one evaluation of the joint accelerations at xn."""
    acc = _joint_accels(pc, c, xn)
    if acc is None:
        return xn, xn
    xp = _polish_accel_event(pc, A, c, x, xn, d, acc)
    return (xp, xn) if xp != xn else (xn, _reach_early_crossing(pc, A, c, xn, d, acc))


def admissible_at(pc, A, c, cset, xp, match_rel):
    """c may be followed to xp: every joint's acceleration along c within its bound there
    (to 1e-9; a free arc's own joint excepted) and no maximum-velocity-curve candidate of
    ``cset`` below c there by more than ``match_rel`` (relative)."""
    acc = _joint_accels(pc, c, xp)
    bc = curve_value(c, xp)
    if acc is None or not (math.isfinite(bc) and bc > 0):
        return False
    if any(abs(a) > A[m] * (1 + 1e-9) for a, m in zip(acc, pc.act)
           if not (m == c.joint and c.kind != "velocity")):
        return False
    return all(not v < bc * (1 - match_rel) for v in cset.values(xp) if math.isfinite(v))
