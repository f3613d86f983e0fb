r"""Path pre-processing: pieces in the local variable, stop points, breakpoint types.

A *stop point* is a parameter where every moving joint has :math:`q_i' = 0`.  Interior
stop points are found as clustered real roots of one joint's :math:`q_i'` (the one
of highest degree), refined as a simple root of the :math:`(m-1)`-th derivative
(least squares over the joints) and accepted if every moving joint vanishes there to
the cluster's multiplicity.  The path is split at each of them, so that every stop
point is a piece boundary, and each boundary gets a type:

* ``"rest"``: the motion comes to rest (reversal, cusp, curved stop, a joint that
  moves on one side only, and with ``corner="stop"`` every :math:`q'` jump);
* ``"pass"``: a locally straight stop where the direction continues: :math:`b \to
  \infty` and the squared joint velocities are carried across;
* ``"regular"``: an ordinary breakpoint (:math:`b` continuous).

References
----------
.. [1] Z. Shiller and H.-H. Lu, 1992 (singular points);
   Q.-C. Pham, "A general, fast, and robust implementation of the time-optimal path
   parameterization algorithm", IEEE Trans. Robotics 30(6), 2014 (zero-inertia points).
"""

from __future__ import annotations

import numpy as np

from .polynomials import _POW2, amax, conv, pder, pval, shift, stack
from .roots import _eigvals

#: A joint moves on a piece if some non-constant coefficient exceeds this fraction of
#: its largest coefficient (rounding of a constant joint in shifted pieces is ~1e-16).
MOVE_TOL = 1e-13
#: A pair's cross term q_i'' q_j' - q_j'' q_i' is identically zero (straight segment)
#: below this fraction of the products of the factors' sizes.
PAIR_ZERO = 1e-11
#: Roots of q_i' whose imaginary part or distance outside [0, 1] is below this are
#: candidate stop points; roots closer than this are one multiple root (a double root
#: of a cubic's derivative splits to ~sqrt(eps) = 1e-8, far below 1e-4).
ROOT_CLUSTER = 1e-4
#: A candidate stop point is accepted if every moving joint's q' (and its derivatives
#: up to the multiplicity) vanishes to this relative size, 10^(2o) looser per order o
#: (a root refined to ~1e-12 leaves derivative residues of that order times the scale).
STOP_TOL = 1e-8
#: Relative size below which q' at a piece end counts as zero (a stop at a breakpoint).
END_ZERO = 1e-10
#: Taylor-order tolerances of the stop classification (multiplicity / straightness).
ORDER_TOL_P, ORDER_TOL_PAIR = 1e-10, 1e-9
#: Unit directions of arrival and departure agree at a pass-through stop to this.
DIRECTION_TOL = 1e-7
#: Two path tangents at a breakpoint are equal (no corner) to this relative size.
CORNER_TOL = 1e-9


class Piece:
    r"""One path piece in :math:`x = (s - s_a)/L`: ``Q``, ``P = dq/ds``, ``R = d^2q/ds^2``
    per joint, the moving joints ``act`` and the curved joint pairs with their cross
    term :math:`q_i'' q_j' - q_j'' q_i'` (``pairs``), plus caches used by the passes."""

    def __init__(self, s_a, s_b, coef_u, A, V, origin: int = 0, stop: bool = False,
                 light: bool = False):
        # light: Q, P and the moving joints only (what interior_stops reads; preprocess
        # builds the full pieces, whose pair cross terms are most of its cost)
        self.cache = {}
        self.s_a, self.s_b = float(s_a), float(s_b)
        L = self.s_b - self.s_a
        self.L = L
        coef_u = np.asarray(coef_u, float)
        # origin 0: x = (s - s_a)/L in [0, 1]; origin 1: x = (s - s_b)/L in [-1, 0].  The
        # coefficients are Taylor coefficients about x = 0, so polynomials that vanish
        # there (q' at a stop) keep their relative accuracy next to it: a stop at the
        # right end is put at the origin of its piece (see preprocess).
        self.origin = origin
        self.halved = False
        self.x_lo, self.x_hi = (0.0, 1.0) if origin == 0 else (-1.0, 0.0)
        self.s_o = self.s_a if origin == 0 else self.s_b
        sc = L ** np.arange(coef_u.shape[0])
        cu = coef_u if origin == 0 else np.array([shift(coef_u[:, j], L)
                                                  for j in range(coef_u.shape[1])]).T
        self.Q = [cu[:, j] * sc for j in range(cu.shape[1])]
        self.P = [pder(q) / L for q in self.Q]
        self.dof = len(self.Q)
        # (maxima of |coefficients| as plain floats: max is exact, numpy's costs ~5 us a call)
        self.act = [j for j, q in enumerate(self.Q)
                    if len(q) > 1 and amax(q[1:]) > MOVE_TOL * max(amax(q), 1e-300)]
        if stop:
            self._exact_stop()
        if light:
            return
        self.R = [pder(p) / L for p in self.P]
        self.D = [conv(p, p) for p in self.P]
        self.A, self.V = A, V
        self.vfin = [j for j in self.act if np.isfinite(V[j])]
        self.pairs = self._pairs()
        # batches for the vectorised sign tests: moving joints' q', then pair cross terms
        polys = [self.P[j] for j in self.act] + [den for (_, _, den) in self.pairs]
        self.sign_batch = stack(polys)
        self.sign_bound = (np.abs(self.sign_batch) @ _POW2[:self.sign_batch.shape[1]]).tolist()

    def _pairs(self):
        """The curved pairs (i, j, cross term), i < j among the moving joints.  With more
        than 3 moving joints all cross terms are formed in one batch (one product per
        coefficient of q'', summed as conv sums them: the same values on the 186-problem
        baseline) and put into the cache that :meth:`cross` reads; 0.9 -> 0.45 ms of the
        7-DoF cubic's pre-processing (CPU), slower than the loop below with 2 joints."""
        act = self.act
        n = len(act)
        idx = [(a_, b_) for a_ in range(n) for b_ in range(a_ + 1, n)]
        if n > 3:
            Pm, Rm = stack([self.P[j] for j in act]), stack([self.R[j] for j in act])
            nr, npp = Rm.shape[1], Pm.shape[1]
            C = np.zeros((n, n, nr + npp - 1))
            for a in range(nr):               # C[i, j] = conv(R_i, P_j)
                C[:, :, a:a + npp] += Rm[:, a, None, None] * Pm[None, :, :]
            X = C - C.transpose(1, 0, 2)      # R_i P_j - R_j P_i
            rmax, pmax = np.abs(Rm).max(axis=1), np.abs(Pm).max(axis=1)
            sc1 = rmax[:, None] * pmax[None, :] + rmax[None, :] * pmax[:, None]
            big = (np.abs(X).max(axis=2) > PAIR_ZERO * sc1).tolist()
            dens = []
            for a_, b_ in idx:
                d = self.cache[("cross", act[a_], act[b_])] = X[a_, b_].copy()
                dens.append(d)
            big = [big[a_][b_] for a_, b_ in idx]
        else:
            rmax = [amax(self.R[j]) for j in act]
            pmax = [amax(self.P[j]) for j in act]
            dens = [self.cross(act[a_], act[b_]) for a_, b_ in idx]
            big = [amax(d) > PAIR_ZERO * (rmax[a_] * pmax[b_] + rmax[b_] * pmax[a_])
                   for (a_, b_), d in zip(idx, dens)]
        return [(act[a_], act[b_], d) for (a_, b_), d, g in zip(idx, dens, big) if g]

    def _exact_stop(self):
        r"""Make the zeros of the moving joints' :math:`q_j'` at the origin exact where
        the origin is a stop or rest point (every moving :math:`|q_j'(0)|` within END_ZERO
        of its scale): the leading Taylor coefficients of :math:`q_j'` within ORDER_TOL_P
        of its largest are set to 0 (in Q, so that Q, P and R agree).  Their residues are
        the rounding of the stop's location (4e-16 in s on a 1-DoF Hermite path: q' =
        3.3e-13 against q'' L = 0.01 on a piece of length 1.2e-5) and decided the side sign
        of q' at the rest point: the zero-velocity arc there read b < 0."""
        if not self.act or not all(abs(self.P[j][0]) <= END_ZERO * amax(self.P[j])
                                   for j in self.act):
            return
        for j in self.act:
            P, Q = self.P[j].copy(), self.Q[j].copy()
            sc = amax(P)
            o = 0
            while o < len(P) - 1 and abs(P[o]) <= ORDER_TOL_P * sc:
                P[o] = 0.0
                Q[o + 1] = 0.0
                o += 1
            self.P[j], self.Q[j] = P, Q

    def free_base(self):
        """Moving joints' q' and d(q')/dx as stacked rows, max |D_j|, row length (cached)."""
        got = self.cache.get("free_base")
        if got is None:
            n = max(len(self.P[j]) for j in self.act)
            Pm = np.zeros((len(self.act), n))
            dPm = np.zeros((len(self.act), max(n - 1, 1)))
            for r, j in enumerate(self.act):
                Pm[r, :len(self.P[j])] = self.P[j]
                dp = pder(self.P[j])
                dPm[r, :len(dp)] = dp
            Dmax = np.array([amax(self.D[j]) for j in self.act])
            got = self.cache["free_base"] = (Pm, dPm, Dmax, n)
        return got

    def s_at(self, x: float) -> float:
        """Path parameter at local coordinate x (the piece ends exactly)."""
        if x == self.x_lo:
            return self.s_a
        if x == self.x_hi:
            return self.s_b
        return self.s_o + x * self.L

    def cross(self, i: int, j: int) -> np.ndarray:
        r""":math:`q_i'' q_j' - q_j'' q_i'` (cached)."""
        key = ("cross", i, j)
        c = self.cache.get(key)
        if c is None:
            a, b = conv(self.R[i], self.P[j]), conv(self.R[j], self.P[i])
            n = max(len(a), len(b))
            c = np.zeros(n)
            c[:len(a)] += a
            c[:len(b)] -= b
            self.cache[key] = c
        return c

    def p_cubed(self, j: int) -> np.ndarray:
        """:math:`q_j'^3` (cached)."""
        key = ("p3", j)
        c = self.cache.get(key)
        if c is None:
            c = self.cache[key] = conv(self.D[j], self.P[j])
        return c


def _taylor_order(c: np.ndarray, tol: float) -> int:
    m = amax(c)
    if m == 0:
        return 10 ** 6
    return int(np.argmax(np.abs(c) > tol * m))


def stop_info(pc: Piece, x0: float):
    """Multiplicity k of a stop at ``x0`` (min over moving joints of the order of the zero
    of q_i'), leading direction of q - q(x0) and straightness; None if not a stop."""
    if not pc.act:
        return None
    ks = []
    for j in pc.act:
        o = _taylor_order(shift(pc.P[j], x0), ORDER_TOL_P)
        if o == 0:
            return None
        ks.append(o)
    k = min(ks)
    lead = np.array([shift(pc.Q[j], x0)[k + 1] if j in pc.act and len(pc.Q[j]) > k + 1 else 0.0
                     for j in range(pc.dof)])
    straight = all(_taylor_order(shift(den, x0), ORDER_TOL_PAIR) > 3 * k
                   for (_, _, den) in pc.pairs)
    return k, lead, straight


def _refine_stop(pc: Piece, z: float, kk: int) -> float:
    """Refine a stop of multiplicity kk as a simple root of the (kk-1)-th derivative of q'
    (Gauss-Newton over the moving joints)."""
    ders = []
    for m in pc.act:
        dpol = pc.P[m]
        for _ in range(kk - 1):
            dpol = pder(dpol)
        sc_ = amax(dpol)
        if sc_ > 0:
            ders.append((dpol / sc_, pder(dpol) / sc_))
    for _ in range(6):
        num = sum(pval(f, z) * pval(g, z) for f, g in ders)
        den = sum(pval(g, z) ** 2 for f, g in ders)
        if den <= 0:
            break
        z -= num / den
    return z


def _is_stop(pc: Piece, z: float, kk: int) -> bool:
    for m in pc.act:
        dpol = pc.P[m]
        sc_ = amax(dpol)
        for o in range(kk):
            if abs(pval(dpol, z)) > STOP_TOL * sc_ * max(1, 10 ** (2 * o)):
                return False
            dpol = pder(dpol)
    return True


def _trimmed_len(a: np.ndarray) -> int:
    """len(np.trim_zeros(a, "b")) (that call costs ~0.3 ms in numpy 2)."""
    v = a.tolist()
    n = len(v)
    while n and v[n - 1] == 0:
        n -= 1
    return n


def _roots_desc(p: np.ndarray) -> np.ndarray:
    """``np.roots(p)`` of descending coefficients with ``p[0] != 0``: the same companion
    matrix and LAPACK eigenvalues (roots._eigvals, which falls back to np.linalg.eigvals
    and its errors on non-finite input), without the ~60 us of per-call checks."""
    v = p.tolist()
    tz = 0
    while v[len(v) - 1 - tz] == 0:            # trailing zeros: roots at 0
        tz += 1
    n = len(v) - tz
    if n <= 1:
        return np.zeros(tz, complex)
    comp = np.zeros((1, n - 1, n - 1))
    comp[0, 0, :] = -p[1:n] / p[0]
    for k in range(n - 2):
        comp[0, k + 1, k] = 1.0
    w = _eigvals(comp)[0]
    return np.concatenate([w, np.zeros(tz, complex)]) if tz else w


def interior_stops(pc: Piece) -> list[float]:
    """Local coordinates of the interior stop points of a piece."""
    j0 = max(pc.act, key=lambda j: _trimmed_len(pc.P[j]))
    pj = pc.P[j0][:_trimmed_len(pc.P[j0])]
    if len(pj) <= 1:
        return []
    rts = sorted(r.real for r in _roots_desc(pj[::-1])
                 if abs(r.imag) < ROOT_CLUSTER
                 and pc.x_lo - ROOT_CLUSTER < r.real < pc.x_hi + ROOT_CLUSTER)
    clusters = []
    for r in rts:
        if clusters and r - clusters[-1][-1] < ROOT_CLUSTER:
            clusters[-1].append(r)
        else:
            clusters.append([r])
    cuts = []
    for cl in clusters:
        z = _refine_stop(pc, float(np.mean(cl)), len(cl))
        if pc.x_lo + 1e-9 < z < pc.x_hi - 1e-9 and _is_stop(pc, z, len(cl)):
            cuts.append(z - pc.x_lo)
    return sorted(set(round(c, 14) for c in cuts))


def _zero_speed_at(pc: Piece, x: float) -> bool:
    """Every moving joint has q' = 0 at x (to END_ZERO relative)."""
    return all(abs(pval(pc.P[j], x)) <= END_ZERO * amax(pc.P[j]) for j in pc.act)


def _boundary_type(L_: Piece, R_: Piece, corner: str) -> str:
    zl = _zero_speed_at(L_, L_.x_hi)
    zr = _zero_speed_at(R_, R_.x_lo)
    if zl and zr:
        il, ir = stop_info(L_, L_.x_hi), stop_info(R_, R_.x_lo)
        if il is None or ir is None:
            return "rest"
        (kl, cl, stl), (_, cr, str_) = il, ir
        dl = cl * (-1.0) ** kl                  # arrival direction
        nl, nr = np.linalg.norm(dl), np.linalg.norm(cr)
        same = nl > 0 and nr > 0 and np.linalg.norm(dl / nl - cr / nr) < DIRECTION_TOL
        return "pass" if (same and stl and str_) else "rest"
    if zl or zr:
        return "rest"
    if corner == "stop":
        pl = np.array([pval(L_.P[j], L_.x_hi) for j in range(L_.dof)])
        pr = np.array([pval(R_.P[j], R_.x_lo) for j in range(R_.dof)])
        if np.linalg.norm(pl - pr) > CORNER_TOL * max(np.linalg.norm(pl), np.linalg.norm(pr)):
            return "rest"
    return "regular"


def preprocess(pieces, A, V, corner: str):
    """Split at interior stop points, drop pieces where nothing moves, type the boundaries.

    Returns ``(pieces, btype)`` with ``btype[k]`` the type of the boundary before piece
    ``k`` (``btype[0]`` and ``btype[n]`` are ``"rest"``)."""
    parts = []                                # (s_a, s_b, coefficients in s - s_a)
    for p in pieces:
        sa, sb = float(p.s_a), float(p.s_b)
        coef = np.asarray(p.coef, float)
        if coef.ndim == 1:
            coef = coef[:, None]
        if not sb > sa:
            continue
        pc = Piece(sa, sb, coef, A, V, light=True)
        if not pc.act:
            continue
        cuts = interior_stops(pc)
        if not cuts:
            parts.append((sa, sb, coef, pc))
            continue
        u_cuts = [0.0] + [c * pc.L for c in cuts] + [pc.L]
        for a_, b_ in zip(u_cuts[:-1], u_cuts[1:]):
            if b_ - a_ <= 1e-14 * pc.L:
                continue
            cs = np.array([shift(coef[:, j], a_) for j in range(coef.shape[1])]).T
            parts.append((sa + a_, sa + b_ if b_ < pc.L else sb, cs, None))
    split = []
    parts = [pt for pt in parts if pt[3] is None or pt[3].act]
    for n_, (sa, sb, cs, pc) in enumerate(parts):
        # every stop at the origin of its piece's coordinate: a piece with a stop at its
        # right end gets origin 1; one with stops at both ends is halved.  The final rest
        # state counts as a stop: b -> 0 there, and a braking arc of length dx next to
        # x = 1 is placed only to ulp(1)/dx relative in b (5e-8 at dx = 2e-9: a velocity
        # bound exceeded by 1.3e-7 at the junction on a straight path)
        if pc is None:
            pc = Piece(sa, sb, cs, A, V, light=True)
        if not pc.act:
            continue
        last = n_ == len(parts) - 1
        zl, zr = _zero_speed_at(pc, 0.0), _zero_speed_at(pc, 1.0)
        if last and not zr and not zl:      # (not next to a pass-through stop: see the
            zl, zr = n_ == 0, True           # module notes)
        elif n_ == 0 and zr and not zl:
            zl = True                        # the initial rest, a stop at the right
        elif last and zl and not zr:
            zr = True                        # the final rest, a stop at the left
        # (the zeros of q' at a stop or rest point at the origin made exact: Piece(stop=))
        if not zr:
            split.append(Piece(sa, sb, cs, A, V, 0, zl))
            continue
        if not zl:
            split.append(Piece(sa, sb, cs, A, V, 1, True))
            continue
        h = 0.5 * (sb - sa)
        split.append(Piece(sa, sa + h, cs, A, V, 0, True))
        ch = np.array([shift(cs[:, j], h) for j in range(cs.shape[1])]).T
        split.append(Piece(sa + h, sb, ch, A, V, 1, True))
        split[-1].halved = True              # its left end is no breakpoint of the path
    split = [p for p in split if p.act]
    n = len(split)
    btype = ["rest"] + [_boundary_type(split[k - 1], split[k], corner) for k in range(1, n)]
    return split, btype + ["rest"]
