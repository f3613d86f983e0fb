r"""Closed-form curves of the phase plane and the polynomials whose roots are events.

With :math:`b = \dot s^2`, every curve the solver follows is a rational function
:math:`b = N(x)/D(x)` on one piece:

* acceleration arc of joint :math:`i` (:math:`\ddot q_i = \sigma A_i`): the joint speed
  squared is affine in :math:`q_i`, :math:`q_i'^2 b = C + 2\sigma A_i q_i`, so
  :math:`N = C + 2\sigma A_i q_i`, :math:`D = q_i'^2`; the time spent is
  :math:`|\Delta \dot q_i|/A_i`;
* velocity arc of joint :math:`j`: :math:`N = V_j^2`, :math:`D = q_j'^2`, time
  :math:`|\Delta q_j|/V_j`;
* acceleration part of the maximum velocity curve for the pair :math:`(i, j)`:
  :math:`b = (A_i|q_j'| + A_j|q_i'|)/|q_i'' q_j' - q_j'' q_i'|` (signs fixed on each
  side of the current point).

Events are roots of polynomials: another joint's acceleration limit becomes binding
(:func:`free_events`, :func:`curve_events`), a velocity limit is reached, two curves
meet, or a sign changes.  Their coefficient batches depend on the current state only
through one constant, so they are built once per piece, joint and sign and cached
(``Piece.cache``).

References
----------
.. [1] J. E. Bobrow, S. Dubowsky and J. S. Gibson, "Time-optimal control of robotic
   manipulators along specified paths", Int. J. Robotics Research 4(3), 1985.
.. [2] K. G. Shin and N. D. McKay, "Minimum-time control of robotic manipulators with
   geometric path constraints", IEEE Trans. Automatic Control 30(6), 1985.
.. [3] F. Pfeiffer and R. Johanni, "A concept for manipulator trajectory planning",
   IEEE J. Robotics and Automation 3(2), 1987.
"""

from __future__ import annotations

import math

import numpy as np

from .polynomials import (
    _EXPF,
    CROSS_NEAR,
    SIGN_ZERO,
    SQUARE_ZERO,
    amax,
    conv,
    cross_order,
    first_significant,
    laurent_shifted,
    laurent_value,
    lead_zeros,
    padd,
    pval,
    shift,
    shift_rows,
    side_signs_both,
    square_series,
    stack,
)
from .stops import Piece

#: |D(x)| below this fraction of max|D| means x is a zero of D: the value of N/D is then
#: taken from the Laurent series (0/0 limits at zero-inertia and stop points).
D_ZERO = 1e-10
#: An acceleration-event polynomial with all coefficients below this fraction of its
#: parts' size is identically zero (the curve saturates that joint all along).
EVENT_ZERO = 1e-10


class Curve:
    """A rational curve b = N/D on one piece, with what it is (kind, joint, sign, pair)."""

    __slots__ = ("N", "D", "kind", "joint", "sigma", "pair", "useg", "cst", "key", "x0",
                 "nloc", "dp", "_dmax", "_dpx", "_dx", "_nlx", "fac", "memo")

    def __init__(self, N, D, kind, joint=-1, sigma=0.0, pair=None, useg=None, cst=0.0,
                 key=None, x0=None, nloc=None, dp=None, dmax=None, dpx=None, fac=None,
                 memo=None):
        self.N, self.D, self.kind, self.joint, self.sigma = N, D, kind, joint, sigma
        #: series already computed, by point: {x: Laurent series}, {("d", x): d_lead}
        #: (the curve's coefficients never change; shared by copies of the same curve)
        self.memo = {} if memo is None else memo
        # derived coefficients, computed once when first needed (see dmax(), slope parts)
        self._dmax, self._dpx, self._dx, self._nlx = dmax, dpx, None, None
        self.pair, self.useg, self.cst, self.key = pair, useg, cst, key
        #: N as Taylor coefficients about its anchor x0, the point the curve was started
        #: from: free arcs have N = w_j + 2 sigma A_j (q_j(x) - q_j(x0)), which is small
        #: next to a rest point, where the global form cst + 2 sigma A_j q_j(x) cancels
        #: (relative error ~1e-8 at 1e-4 from the rest point); anchored, N is exact at
        #: the state and accurate around it.  Other curves: anchor 0, nloc = N.
        if nloc is None:
            x0, nloc = 0.0, N
        self.x0, self.nloc = x0, nloc
        #: q_j' where D = q_j'^2 (acceleration and velocity arcs of joint j): D is then
        #: evaluated as a square, without the cancellation of its expanded coefficients
        #: next to a zero of q_j' (relative error ~1e-10 where |q_j'| ~ 1e-3 max|q_j'|)
        self.dp = dp
        #: the factors of D where D is a pair's cross term (see polynomials.cross_order)
        self.fac = fac

    def d_at(self, x: float) -> float:
        """D at x."""
        if self.dp is not None:
            return pval(self.dp, x) ** 2
        return pval(self.D, x)

    def d_series(self, x: float) -> np.ndarray:
        """Taylor coefficients of D about x."""
        if self.dp is not None:
            p = shift(self.dp, x)
            return conv(p, p)
        return shift(self.D, x)

    def d_lead(self, x: float):
        """Taylor coefficients of D about x and the order of D's zero there (None: decided
        by :func:`first_significant`; from q_j' where D = q_j'^2, see square_series)."""
        got = self.memo.get(("d", x))
        if got is None:
            if self.dp is not None:
                got = square_series(shift(self.dp, x))
            else:
                d = shift(self.D, x)
                got = (d, cross_order(self.fac, x)) if self.fac is not None and \
                    abs(d[0]) <= CROSS_NEAR * amax(d) else (d, None)
            self.memo[("d", x)] = got
        return got

    def n_lead(self, x: float, m=None):
        """Taylor coefficients of N about x and the order of N's zero there (None: decided
        by :func:`first_significant`).  A free arc started from rest (N(x0) = w_j = 0) has
        N = 2 sigma A_j (q_j - q_j(x0)), whose zero at x0 is one order above that of q_j':
        decided with D's (square_series on the same q_j'), so that N/D's limit there is
        that of its factors, not of two rounding tests (a reversal whose q_j' residue
        passed one and not the other read as a pole, b = -inf at the rest point)."""
        n = self.n_series(x)
        if x == self.x0 and self.dp is not None and self.kind in ("accel", "decel") \
                and n[0] == 0.0:           # (m: q_j''s zero order there, if known)
            return n, 1 + (lead_zeros(shift(self.dp, x), SQUARE_ZERO) if m is None else m)
        return n, None

    def n_series(self, x: float) -> np.ndarray:
        """Taylor coefficients of N about x."""
        return self.nloc.copy() if x == self.x0 else shift(self.nloc, x - self.x0)

    def n_at(self, x: float) -> float:
        """N at x."""
        return pval(self.nloc, x - self.x0)

    def dmax(self) -> float:
        """max |D| (the scale of the tests D(x) ~ 0)."""
        v = self._dmax
        if v is None:
            v = self._dmax = amax(self.D)
        return v

    def d_der_at(self, x: float) -> float:
        """dD/dx at x (as 2 dp dp' where D = dp^2)."""
        if self.dp is not None:
            if len(self.dp) <= 1:
                return 0.0
            if self._dpx is None:
                self._dpx = self.dp[1:] * _EXPF[1:len(self.dp)]
            return 2.0 * pval(self.dp, x) * pval(self._dpx, x)
        if len(self.D) <= 1:
            return 0.0
        if self._dx is None:
            self._dx = self.D[1:] * _EXPF[1:len(self.D)]
        return pval(self._dx, x)

    def nx_at(self, x: float) -> float:
        """dN/dx at x (from the anchored N)."""
        nl = self.nloc
        if len(nl) <= 1:
            return 0.0
        if self._nlx is None:
            self._nlx = nl[1:] * _EXPF[1:len(nl)]
        return pval(self._nlx, x - self.x0)


def curve_series(c: Curve, x0: float):
    """Laurent series of c's b = N/D at x0 (:func:`laurent`) from the anchored N (computed
    once per point: the passes compare the same curves at an event point repeatedly)."""
    L = c.memo.get(x0, False)
    if L is False:
        d, i_d = c.d_lead(x0)
        n, i_n = c.n_lead(x0, None if i_d is None or c.dp is None else i_d // 2)
        L = c.memo[x0] = laurent_shifted(n, d, i_n=i_n, i_d=i_d)
    return L


def curve_n_at(c: Curve, x0: float) -> tuple[float, float]:
    """N and dN/dx at x0 (from the anchored N)."""
    return pval(c.nloc, x0 - c.x0), c.nx_at(x0)


class Segment:
    """A curve followed on [xa, xb] of piece k."""

    __slots__ = ("k", "xa", "xb", "curve")

    def __init__(self, k, xa, xb, curve):
        self.k, self.xa, self.xb, self.curve = k, xa, xb, curve


class CandidateSet:
    """The maximum-velocity-curve candidates on one side of a point, as stacked N, D rows
    (``Nm``, ``Dm``) with what each row is (``kinds``, ``joints``, ``pairs``); the
    :class:`Curve` objects are made only when asked for (:meth:`curve`)."""

    __slots__ = ("Nm", "Dm", "Dscale", "events", "kinds", "joints", "pairs", "dps", "_curves",
                 "n", "_dlim", "facs")

    def __init__(self, Nm, Dm, kinds, joints, pairs, dps, facs=None, dscale=None):
        self.Nm, self.Dm = Nm, Dm
        self.kinds, self.joints, self.pairs, self.dps = kinds, joints, pairs, dps
        self.facs = facs if facs is not None else [None] * len(kinds)
        self.n = len(kinds)
        self.Dscale = dscale if dscale is not None else \
            (np.abs(Dm).max(axis=1) if self.n else np.zeros(0))
        self._curves = [None] * self.n
        self._dlim = None
        self.events = {}

    def curve(self, r: int) -> Curve:
        """Candidate r as a :class:`Curve`."""
        c = self._curves[r]
        if c is None:
            c = self._curves[r] = Curve(self.Nm[r], self.Dm[r], self.kinds[r], self.joints[r],
                                        0.0, self.pairs[r], dp=self.dps[r],
                                        fac=self.facs[r])
        return c

    @property
    def curves(self) -> list:
        return [self.curve(r) for r in range(self.n)]

    def values(self, x: float) -> list:
        """b of every candidate at x (inf where undefined), as a list."""
        if not self.n:
            return []
        n, m = self.Nm.shape[1], self.Dm.shape[1]
        pw = x ** _EXPF[:max(n, m)]
        dv = (self.Dm @ pw[:m]).tolist()
        nv = (self.Nm @ pw[:n]).tolist()
        sc = self._dlim
        if sc is None:
            sc = self._dlim = (D_ZERO * self.Dscale).tolist()
        return [curve_value(self.curve(r), x) if abs(d) <= sc[r] else nv[r] / d
                for r, d in enumerate(dv)]


def curve_value(c: Curve, x: float) -> float:
    """b = N/D at x, with the exact limit where D vanishes."""
    dv = c.d_at(x)
    if abs(dv) > D_ZERO * c.dmax():
        return c.n_at(x) / dv
    L = curve_series(c, x)
    return math.inf if L is None else laurent_value(L)


def signs(pc: Piece, x0: float, d: int) -> np.ndarray:
    """Side signs of the moving joints' q' and of the pair cross terms beyond x0 (kept
    per point where they hold on both sides: the forward pass meets the backward pass's
    event points again)."""
    got = pc.cache.get(("sg", x0))
    if got is not None:
        return got
    bound = pc.cache.get("sign_bound")
    if bound is None:
        bound = pc.cache["sign_bound"] = np.asarray(pc.sign_bound, float)
    sg, both = side_signs_both(pc.sign_batch, bound, x0, d)
    if both:
        pc.cache[("sg", x0)] = sg
    return sg


def free_curve(pc: Piece, A, x0: float, w, d: int, sp: float, j: int) -> Curve:
    """The maximum acceleration (d > 0) / deceleration (d < 0) arc of joint j (side sign
    ``sp`` of q_j') through the state w at x0, anchored there."""
    sig = sp if d > 0 else -sp
    N0 = pc.cache.get(("N0", j, sig))
    if N0 is None:
        N0 = pc.cache[("N0", j, sig)] = 2.0 * sig * A[j] * pc.Q[j]
    fd = pc.cache.get(("fd", j))
    if fd is None:
        P = pc.P[j]
        fd = pc.cache[("fd", j)] = (amax(pc.D[j]),
                                    P[1:] * _EXPF[1:len(P)] if len(P) > 1 else None)
    q0 = pval(pc.Q[j], x0)
    cst = w[j] - 2.0 * sig * A[j] * q0
    N = N0.copy()
    N[0] += cst
    nloc = shift(N0, x0)
    nloc[0] = w[j]                            # = cst + 2 sig A_j q_j(x0), without rounding
    return Curve(N, pc.D[j], "accel" if d > 0 else "decel", j, sig, cst=cst,
                 x0=x0, nloc=nloc, dp=pc.P[j], dmax=fd[0], dpx=fd[1])


def free_curves(pc: Piece, A, x0: float, w, d: int, sg) -> list:
    """Maximum acceleration (d > 0) / deceleration (d < 0) arcs through the state w."""
    return [free_curve(pc, A, x0, w, d, sg[n], j) for n, j in enumerate(pc.act)
            if sg[n] != 0.0]


def free_slopes(pc: Piece, A, x0: float, b0: float, d: int, sg):
    r"""Slopes db/dx at x0 of the free arcs through the state (x0, b0), all moving joints
    at once, for the side signs ``sg``: with :math:`p = q_j'(x_0)`,
    :math:`N = q_j'^2 b_0 + 2\sigma A_j (q_j - q_j(x_0))`, :math:`D = q_j'^2`,
    :math:`b' = (N' D - N D')/D^2`.  Returns ``(slopes, joints_n, degenerate_n)``:
    indices into ``pc.act`` of the joints with a nonzero side sign and :math:`D(x_0)`
    clear of zero, and of those where :math:`D(x_0)` is near zero (their arc's value there
    is a 0/0 limit: to be matched through its series)."""
    Pm, dPm, Dmax, nP = pc.free_base()
    na = len(pc.act)
    pw = x0 ** _EXPF[:nP]
    P_ = (Pm @ pw).tolist()
    dP_ = (dPm @ pw[:dPm.shape[1]]).tolist()
    Dl = pc.cache.get("Dmax_list")
    if Dl is None:
        Dl = pc.cache["Dmax_list"] = Dmax.tolist()
    Al = pc.cache.get("A_act")
    if Al is None:
        Al = pc.cache["A_act"] = [float(A[j]) for j in pc.act]
    sgl = sg[:na].tolist()
    L = pc.L
    slopes, nz, degen = [], [], []
    # the same elementwise operations as the vectorised form, in plain floats (na <= 7)
    for n in range(na):
        sp = sgl[n]
        if sp == 0.0:
            continue
        p = P_[n]
        dv = p * p
        if dv <= D_ZERO * Dl[n]:
            degen.append(n)
            continue
        sig = sp if d > 0 else -sp
        w = dv * b0
        nx = 2.0 * sig * Al[n] * p * L            # dN/dx = 2 sigma A_j dq_j/dx
        dx = 2.0 * p * dP_[n]
        num, den = nx * dv - w * dx, dv * dv
        if den == 0.0:                            # dv*dv underflows: numpy's x/0
            slopes.append(math.copysign(math.inf, num) if num != 0 else math.nan)
        else:
            slopes.append(num / den)
        nz.append(n)
    return slopes, nz, degen


def _mvc_base(pc: Piece, A, V):
    """Sign-independent parts of the candidate rows of a piece (cached)."""
    got = pc.cache.get("mvc_base")
    if got is not None:
        return got
    pos = {j: n for n, j in enumerate(pc.act)}
    vj = list(pc.vfin)
    npair = len(pc.pairs)
    rows = [pc.D[j] for j in vj] + [den for (_, _, den) in pc.pairs]
    wd = max([len(r) for r in rows] + [1])
    wn = max([len(pc.P[j]) for j in pc.act] + [1])
    Dv = np.zeros((len(vj), wd))
    for r, j in enumerate(vj):
        Dv[r, :len(pc.D[j])] = pc.D[j]
    Nv = np.zeros((len(vj), wn))
    Nv[:, 0] = [V[j] ** 2 for j in vj]
    M1, M2, DEN = np.zeros((npair, wn)), np.zeros((npair, wn)), np.zeros((npair, wd))
    for n, (i, j, den) in enumerate(pc.pairs):
        M1[n, :len(pc.P[j])] = A[i] * pc.P[j]
        M2[n, :len(pc.P[i])] = A[j] * pc.P[i]
        DEN[n, :len(den)] = den
    pi = np.array([pos[i] for (i, _, _) in pc.pairs], int)
    pj = np.array([pos[j] for (_, j, _) in pc.pairs], int)
    # the sign-independent parts of what each candidate set holds: pairs, the cross-term
    # factors, max |D| of each row (the signs are +-1: |s D| = |D|), q_j' of the rows
    rest = ([(i, j) for (i, j, _) in pc.pairs],
            [(pc.R[i], pc.P[j], pc.R[j], pc.P[i]) for (i, j, _) in pc.pairs],
            np.abs(Dv).max(axis=1), np.abs(DEN).max(axis=1), [pc.P[j] for j in vj])
    got = pc.cache["mvc_base"] = (vj, Nv, Dv, M1, M2, DEN, pi, pj, rest)
    return got


def mvc_candidates(pc: Piece, A, V, sg) -> CandidateSet:
    """Velocity curves and pair acceleration curves with the side signs ``sg`` (cached):
    :math:`N = A_i s_j q_j' + A_j s_i q_i'`, :math:`D = s_d (q_i'' q_j' - q_j'' q_i')`."""
    key = ("mvc", sg.tobytes())
    cs = pc.cache.get(key)
    if cs is not None:
        return cs
    vj, Nv, Dv, M1, M2, DEN, pi, pj, (prs, fac0, dsv, dsp, dpv) = _mvc_base(pc, A, V)
    na = len(pc.act)
    sd = sg[na:na + len(pi)]
    sdl = sd.tolist()
    kl = [n for n, v in enumerate(sdl) if v != 0.0]
    if len(kl) == len(sdl):                  # every pair (the same rows, no gathers)
        si, sj = sg[pi], sg[pj]
        Np = sj[:, None] * M1 + si[:, None] * M2
        Dp = sd[:, None] * DEN
        dk = dsp
    else:
        keep = np.array(kl, int)
        si, sj = sg[pi[keep]], sg[pj[keep]]
        Np = sj[:, None] * M1[keep] + si[:, None] * M2[keep]
        Dp = sd[keep, None] * DEN[keep]
        dk = dsp[keep]
    Nm = np.concatenate([Nv, Np])
    Dm = np.concatenate([Dv, Dp])
    nk = len(kl)
    kinds = ["velocity"] * len(vj) + ["mvc"] * nk
    joints = list(vj) + [-1] * nk
    pairs = [None] * len(vj) + [prs[n] for n in kl]
    dps = dpv + [None] * nk
    facs = [None] * len(vj) + [fac0[n] + (sdl[n],) for n in kl]
    # max |D| per row: from the cached row maxima where every sign is +-1 (else computed)
    dsc = np.concatenate([dsv, dk]) if all(sdl[n] in (1.0, -1.0) for n in kl) else None
    cs = pc.cache[key] = CandidateSet(Nm, Dm, kinds, joints, pairs, dps, facs, dsc)
    return cs


def state_w(pc: Piece, x: float, b0: float) -> np.ndarray:
    """Squared joint velocities q_j'^2 b at x."""
    w = np.zeros(pc.dof)
    for j in pc.act:
        w[j] = pval(pc.P[j], x) ** 2 * b0
    return w


def curve_w(pc: Piece, c: Curve, x: float) -> np.ndarray:
    """Limits of q_j'^2 N/D at x (finite at a pass-through stop where b -> inf)."""
    w = np.zeros(pc.dof)
    n, i_n = c.n_lead(x)
    if i_n is None:
        i_n = first_significant(n)
    d, i_d = c.d_lead(x)
    for j in pc.act:
        Dj, o_j = square_series(shift(pc.P[j], x))
        num = conv(Dj, n)
        L = laurent_shifted(num, d, i_n=o_j + i_n if i_n < len(n) else len(num), i_d=i_d)
        w[j] = laurent_value(L) if L is not None else math.inf
    return w


def _free_event_parts(pc: Piece, A, V, i: int, sigma: float):
    """Event batch of an acceleration arc of joint i as Mb + N * Mm (N its numerator,
    ``*`` the product of polynomials), cached per joint and sign."""
    key = ("free", i, sigma)
    got = pc.cache.get(key)
    if got is not None:
        return got
    Pi2 = pc.D[i]
    Pi3 = pc.p_cubed(i)
    rb, rm = [], []
    for m in pc.act:
        if m == i:
            continue
        X = pc.cross(m, i)                    # q_m'' q_i' - q_i'' q_m'
        base = sigma * A[i] * conv(pc.P[m], Pi2)
        am = A[m] * Pi3
        rb += [padd(base, -am), padd(base, am)]
        rm += [X, X]
    for m in pc.vfin:
        if m == i:
            rb.append(np.array([-V[m] ** 2]))
            rm.append(np.array([1.0]))
        else:
            rb.append(-V[m] ** 2 * Pi2)
            rm.append(pc.D[m])
    if not rb:
        got = (np.zeros((0, 2)), np.zeros((0, 2)))
    else:
        got = (stack(rb), stack(rm))
    pc.cache[key] = got
    return got


def free_events(pc: Piece, A, V, c: Curve) -> np.ndarray:
    r"""Batch of event polynomials along an acceleration arc, as Taylor coefficients about
    the arc's anchor ``c.x0``: :math:`|\ddot q_m| = A_m` for the other joints,
    :math:`|\dot q_m| = V_m`.  Built from the anchored numerator, so that they keep their
    accuracy next to rest points (where the global form of N cancels)."""
    Mb, Mm = _free_event_parts(pc, A, V, c.joint, c.sigma)
    if Mb.shape[0] == 0:
        return Mb
    x0 = c.x0
    B = shift_rows(Mb, x0)
    Mn = conv_rows(c.nloc, shift_rows(Mm, x0))
    n = max(B.shape[1], Mn.shape[1])
    out = np.zeros((B.shape[0], n))
    out[:, :B.shape[1]] = B
    out[:, :Mn.shape[1]] += Mn
    return out


#: A velocity-limit event row of a free arc does not vanish at the arc's start if its two
#: terms there differ by more than this (relative): the arc does not start on that
#: velocity curve (the passes treat curves within MATCH_REL = 1e-8 as through a point).
START_GAP = 1e-7


def free_event_nonzero(pc: Piece, V, c: Curve, A=None, C=None) -> np.ndarray:
    r"""Rows of :func:`free_events` known not to vanish at the arc's start ``c.x0``: the
    velocity limits of the joints m whose velocity curve the arc does not start on
    (away from zeros of q_i' and q_m'),
    :math:`|w_i D_m(x_0) - V_m^2 D_i(x_0)| > START\_GAP\,(w_i D_m + V_m^2 D_i)` (no
    cancellation: the value is no rounding residue of a zero).  Their constant term can
    be far below the largest coefficient of the row when the bounds differ by orders of
    magnitude (V_m = 1e-6 with the other terms ~1: 1e-13 relative, read as a zero at the
    point, and a velocity limit reached 5e-8 later was missed); the acceleration rows
    are left to the Taylor test.  With ``A`` and the batch ``C``, so are the acceleration
    rows (q_i'^3 (q_m_ddot -+ A_m)) whose value at x0 is small against the row's
    largest coefficient (below SIGN_ZERO) where | |q_m_ddot| - A_m | exceeds START_GAP
    of its terms (q_m_ddot from q_i_ddot = sigma A_i on the arc): high Taylor coefficients
    (3e4) left a genuine 2.9e-9 read as a zero, an acceleration limit reached 1.8e-5 later
    missed (5.5 % over)."""
    i = c.joint
    na = sum(1 for m in pc.act if m != i)
    out = np.zeros(2 * na + len(pc.vfin), bool)
    w = float(c.nloc[0])
    Di = pval(pc.P[i], c.x0) ** 2
    dz = pc.cache.get("d_zero")              # D_ZERO max|D_j| per joint (path only)
    if dz is None:
        dz = pc.cache["d_zero"] = [D_ZERO * amax(Dj) for Dj in pc.D]
    if not (math.isfinite(w) and Di > dz[i]):
        return out                            # next to a zero of q_i' (a stop): Taylor test
    for r, m in enumerate(pc.vfin):
        Dm = 1.0 if m == i else pval(pc.P[m], c.x0) ** 2
        if m != i and not Dm > dz[m]:
            continue
        t1 = V[m] ** 2 * (1.0 if m == i else Di)
        t2 = w * Dm
        out[2 * na + r] = abs(t2 - t1) > START_GAP * (abs(t1) + abs(t2))
    if C is None or not na:
        return out
    Ca = np.abs(C[:2 * na])
    small = Ca[:, 0] <= SIGN_ZERO * Ca.max(axis=1)
    if not small.any():
        return out
    pi = pval(pc.P[i], c.x0)
    b0 = w / Di
    h = (c.sigma * A[i] - pval(pc.R[i], c.x0) * b0) / pi     # q_i_ddot = sigma A_i
    for n, m in enumerate(m for m in pc.act if m != i):
        if small[2 * n] or small[2 * n + 1]:
            t1, t2 = pval(pc.R[m], c.x0) * b0, pval(pc.P[m], c.x0) * h
            far = abs(abs(t1 + t2) - A[m]) > START_GAP * (abs(t1) + abs(t2) + A[m])
            out[2 * n] = out[2 * n + 1] = far
    return out


def curve_events(pc: Piece, A, V, c: Curve) -> np.ndarray:
    """Batch: q_m_ddot = +-A_m along a followed curve N/D (a = b'/2); cached per curve."""
    key = ("cev", c.kind, c.joint, c.pair, c.N.tobytes(), c.D.tobytes())
    got = pc.cache.get(key)
    if got is not None:
        return got
    out = []
    if c.kind == "velocity":
        j = c.joint
        Pj3 = pc.p_cubed(j)
        V2 = V[j] ** 2
        for m in pc.act:
            base = V2 * pc.cross(m, j)
            out += [padd(base, -A[m] * Pj3), padd(base, A[m] * Pj3)]
    else:
        N, D = c.N, c.D
        Nx, Dx = N[1:] * _EXPF[1:len(N)], D[1:] * _EXPF[1:len(D)]
        W = padd(conv(Nx, D) if len(N) > 1 else np.zeros(1),
                 -conv(N, Dx) if len(D) > 1 else np.zeros(1)) / pc.L
        D2 = conv(D, D)
        ND = conv(N, D)
        d2max = amax(D2)
        for m in pc.act:
            base = padd(conv(pc.P[m], W), 2.0 * conv(pc.R[m], ND))
            sc = amax(base) + 2 * A[m] * d2max
            for sgn in (1.0, -1.0):
                e = padd(base, -sgn * 2.0 * A[m] * D2)
                if amax(e) > EVENT_ZERO * sc:
                    out.append(e)
    got = pc.cache[key] = stack(out) if out else np.zeros((0, 2))
    return got


def conv_rows(a: np.ndarray, M: np.ndarray) -> np.ndarray:
    """Convolution of ``a`` with every row of ``M`` (one matrix product)."""
    n, la = M.shape[1], len(a)
    T = np.zeros((n, n + la - 1))
    for k in range(n):
        T[k, k:k + la] = a
    return M @ T


def follow_events(pc: Piece, A, V, c: Curve, cset: CandidateSet) -> np.ndarray:
    """Events while following a maximum-velocity-curve member c in the backward pass:
    acceleration limits and meeting another member (cached per set); the sign changes,
    which depend on the path only, are looked up apart (:mod:`.sign_roots`)."""
    key = (c.kind, c.joint, c.pair, c.D.tobytes())
    got = cset.events.get(key)
    if got is not None:
        return got
    keep = [r for r in range(cset.n)
            if not (cset.kinds[r] == c.kind and cset.joints[r] == c.joint
                    and cset.pairs[r] == c.pair)]
    parts = [curve_events(pc, A, V, c)]
    if keep:
        a = conv_rows(c.N, cset.Dm[keep])
        b = conv_rows(c.D, cset.Nm[keep])
        n = max(a.shape[1], b.shape[1])
        meet = np.zeros((len(keep), n))
        meet[:, :a.shape[1]] += a
        meet[:, :b.shape[1]] -= b
        parts.append(meet)
    n = max(p.shape[1] for p in parts)
    got = np.zeros((sum(p.shape[0] for p in parts), n))
    r = 0
    for p in parts:
        got[r:r + p.shape[0], :p.shape[1]] = p
        r += p.shape[0]
    cset.events[key] = got
    return got


__all__ = ["Curve", "curve_series", "curve_n_at", "Segment", "CandidateSet", "curve_value",
           "signs", "free_curve", "free_curves", "free_slopes",
           "mvc_candidates", "state_w", "curve_w", "free_events", "curve_events",
           "follow_events", "free_event_nonzero",
           "first_significant",
           "shift"]
