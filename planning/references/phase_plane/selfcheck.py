r"""Self-check of a phase-plane result before it is reported optimal.

:func:`phase_plane` runs :func:`find_defects` on every profile it builds and raises
``SolverFailedError`` (with the unverified result attached) when it finds one, so that a
defect of the event-driven passes is reported as a failure and never as ``OPTIMAL``.

What is checked (all on the arcs as stored, which is what the trajectory evaluates):

* **structure**: the arcs tile the path (first starts at :math:`s_0`, last ends at
  :math:`s_1`, consecutive arcs meet to a few ulps), every arc lies inside its piece
  (:math:`x_{lo} \le x_a \le x_b \le x_{hi}`), its duration is finite, non-negative and
  positive when the arc has positive length, and :math:`T` is finite;
* **the profile is a motion**: :math:`b = N/D \ge 0` (the squared joint speed
  :math:`N` of an acceleration arc is not negative), the saturating joint's speed
  :math:`\mathrm{sign}(q_j')\sqrt N` moves monotonically in the arc's direction (its
  duration :math:`|\Delta \dot q_j|/A_j` is then the time spent), the saturating joint of
  a velocity arc does not turn back (its duration is :math:`|\Delta q_j|/V_j`);
* **bounds** at ``NODES`` Chebyshev-Lobatto points of each arc (both ends included: an
  event placed wrongly leaves its largest excess at the arc's end), in division-free
  form: velocity :math:`q_m'^2 N \le V_m^2 D`; acceleration on an acceleration arc of
  joint :math:`j` :math:`|\sigma A_j q_m' q_j'^2 + N(q_m'' q_j' - q_j'' q_m')| \le
  A_m |q_j'|^3`, on a velocity arc :math:`V_j^2 |q_m'' q_j' - q_j'' q_m'| \le
  A_m |q_j'|^3` (the closed forms the trajectory evaluates), on a maximum-velocity-curve
  arc :math:`|q_m'' N D + q_m' (N' D - N D')/2| \le A_m D^2`;
* **continuity** of :math:`b` at every junction where it is finite and the path is not
  at rest (:math:`\dot s` is continuous there, also across corners); at rest points
  (all :math:`q' = 0`) :math:`b` may jump and at pass-through stops it is infinite.

Reliable by construction: every compared quantity carries a bound of its rounding
error, propagated operation by operation (:class:`_Val`) from the input polynomial
values, whose error is taken from the sum of the absolute coefficients (coarse, since
the coefficients of a shifted piece or of an anchored arc carry errors of that size, not
of their own) -- so a cancellation next to a stop or a zero-inertia point widens the
tolerance instead of flagging a correct profile.  A check fails only where the excess is
larger than ``SAFETY`` times that bound.  Two tolerances are not rounding: at an arc's
two end nodes a bound may be exceeded by ``END_REL`` (1e-8) relative, since an arc ends
at an event located by root finding (measured: up to 7.6e-10 on correct profiles), and
junctions accept the passes' ties (``JUMP_REL`` relative).

Not checked: points between the nodes (a violation confined between two nodes of one arc
passes), excesses below ``END_REL`` at events, and the optimality of the profile.

Measured on the survey of random_problems seeds 30-89 (1,230 problems with acceleration
bounds; s6-check): no false rejection among the 1,191 profiles that pass verify() and a
1e-9 sampled bound check; every profile with a bound exceeded by more than 1e-8 rejected
(12: velocity 37-820 times, acceleration 1.00002-15123 times its bound at a node, a
zero-duration arc with b < 0).  Cost: about 1-1.6 ms CPU per solve (9 nodes x arcs).
"""

from __future__ import annotations

import math

import numpy as np

from .polynomials import stack

#: Unit roundoff of double precision.
EPS = float(np.finfo(float).eps)
#: Relative error (of the sum of absolute coefficients) assumed for every input
#: polynomial value: Horner's bound is deg * eps; the coefficients themselves (Taylor
#: shifts, anchored forms) add a few eps more.
IN_REL = 32 * EPS
#: A check fails only where the excess is larger than SAFETY times its rounding bound.
SAFETY = 8.0
#: Chebyshev-Lobatto nodes per arc (both ends included).
NODES = 9
#: Relative jump of b at a junction accepted as a tie (the passes accept ties with the
#: ceiling within 1e-8 relative).
JUMP_REL = 1e-7
#: Relative excess of a bound accepted at an arc's ends: an arc ends at an event (a
#: root, polished to the passes' accuracy); where the bound changes fast the value there
#: exceeds the bound by the slope times the root's error.  Measured on the 1,191 survey
#: problems (random_problems seeds 30-89) that pass verify() and a 1e-9 sampled bound
#: check: up to 7.6e-10 (interior nodes: at most 8e-4 of their rounding tolerance); on
#: the wrong profiles of that survey it caught, at least 2.4e-5.  Interior nodes get none.
END_REL = 1e-8
#: Arcs must meet to this many ulps of the path's parameter scale.
S_ULPS = 64


class _Val:
    """Values with an absolute bound of their rounding error (first-order forward
    analysis, each operation adding eps of its result)."""

    __slots__ = ("v", "e")

    def __init__(self, v, e):
        self.v, self.e = v, e

    def __add__(self, o):
        v = self.v + o.v
        return _Val(v, self.e + o.e + EPS * np.abs(v))

    def __sub__(self, o):
        v = self.v - o.v
        return _Val(v, self.e + o.e + EPS * np.abs(v))

    def __mul__(self, o):
        if not isinstance(o, _Val):           # an exact scalar (or array of them)
            v = self.v * o
            return _Val(v, self.e * np.abs(o) + EPS * np.abs(v))
        v = self.v * o.v
        return _Val(v, np.abs(self.v) * o.e + np.abs(o.v) * self.e + self.e * o.e
                    + EPS * np.abs(v))

    def abs(self):
        return _Val(np.abs(self.v), self.e)

    def sq(self):
        return self * self


def _excess(lhs: _Val, rhs: _Val, slack=0.0):
    """lhs - rhs where it exceeds SAFETY times their rounding bounds plus ``slack``
    times |rhs| (else 0)."""
    d = lhs.v - rhs.v
    return np.where(d > SAFETY * (lhs.e + rhs.e) + slack * np.abs(rhs.v), d, 0.0)


def _fmt(s: float) -> str:
    return f"{s:.10g}"


_COS = np.cos(np.pi * np.arange(NODES) / (NODES - 1))


def _where(mask, a: _Val, b: _Val) -> _Val:
    return _Val(np.where(mask, a.v, b.v), np.where(mask, a.e, b.e))


def _col(u: _Val) -> _Val:
    return _Val(u.v[:, None], u.e[:, None])


def _horner(C: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Row r of C (coefficients, ascending) evaluated at x[r]."""
    v = C[:, -1].copy()
    for k in range(C.shape[1] - 2, -1, -1):
        v = v * x + C[:, k]
    return v


def _pieces(arcs):
    """Per distinct piece: Q, P, R coefficient stacks (piece, joint, power) and the sums
    of absolute coefficients (coarse magnitudes on |x| <= 1); each arc's piece index."""
    ids, pcs, idx = {}, [], []
    for a in arcs:
        k = ids.get(id(a.pc))
        if k is None:
            k = ids[id(a.pc)] = len(pcs)
            pcs.append(a.pc)
        idx.append(k)
    n = max(len(q) for pc in pcs for q in pc.Q)
    st = [np.array([stack(getattr(pc, f), n) for pc in pcs]) for f in ("Q", "P", "R")]
    return st, [np.abs(M).sum(axis=2) for M in st], np.array(idx)


def find_defects(result, max_report: int = 4) -> list[str]:
    """What is wrong with ``result`` (a :class:`PhasePlaneResult`), as messages naming the
    check, the joint, where in s and by how much; empty when every check passes."""
    arcs = result.arcs
    A, V = (np.asarray(v, float) for v in result.bounds_va) if arcs else (None, None)
    T = result.T
    if not math.isfinite(T) or T < 0:
        return [f"T = {T!r} is not a finite non-negative time"]
    if not arcs:
        return []
    out = _structure(result)
    if out:
        return out[:max_report]
    na, K = len(arcs), NODES
    # ---- the inputs at the nodes of every arc (rows k * K + node)
    xa = np.array([a.xa for a in arcs])
    xb = np.array([a.xb for a in arcs])
    X = 0.5 * (xa + xb)[:, None] - 0.5 * (xb - xa)[:, None] * _COS[None, :]
    X[:, 0], X[:, -1] = xa, xb
    X = X.ravel()
    (_, Pst, Rst), (MQ, MP, MR), pidx = _pieces(arcs)
    rows = np.repeat(pidx, K)
    pw = X[:, None] ** np.arange(Pst.shape[2])
    P = _Val(np.einsum("rn,rdn->rd", pw, Pst[rows]), IN_REL * MP[rows])
    R = _Val(np.einsum("rn,rdn->rd", pw, Rst[rows]), IN_REL * MR[rows])
    kind = np.array([{"accel": 0, "decel": 0, "velocity": 1}.get(a.kind, 2) for a in arcs])
    jnt = np.array([0 if a.joint is None else a.joint for a in arcs])
    sig = np.array([float(a.sign) for a in arcs])
    Lc = np.array([a.pc.L for a in arcs])
    eN, eD, eW = np.zeros(na), np.zeros(na), np.zeros(na)
    mvc = [k for k in range(na) if kind[k] == 2]
    for k, a in enumerate(arcs):
        if kind[k] == 0:
            # N = w + 2 sigma A_j (q_j(x) - q_j(x_anc)): its error is that of the terms
            j = a.joint
            f = IN_REL * (1 + 2.0 ** (len(a.nl) - 1))
            eW[k] = f * abs(float(a.nl[0]))
            eN[k] = f * 4.0 * A[j] * MQ[pidx[k], j]
        elif kind[k] == 2:
            i, j = a.pair
            eN[k] = IN_REL * (A[i] * MP[pidx[k], j] + A[j] * MP[pidx[k], i])
            eD[k] = IN_REL * (MR[pidx[k], i] * MP[pidx[k], j] + MR[pidx[k], j] * MP[pidx[k], i])
    xanc = np.repeat([a.x_anc for a in arcs], K)
    # an acceleration arc's N errs by its coefficients' errors times |x - x_anc|^k (k >= 1)
    # beyond w's: near the anchor far less than on the whole piece (at 1.8e-5 from it,
    # where q_j' = 0.004, the coarse bound hid an acceleration 4.8e-4 over its bound)
    u = np.abs(X - xanc)
    near = np.where(u < 0.5, u / (1.0 - np.minimum(u, 0.5)), 1.0)
    eNn = np.repeat(eW, K) + np.repeat(eN, K) * np.where(np.repeat(kind == 0, K), near, 1.0)
    N = _Val(_horner(stack([a.nl for a in arcs])[np.repeat(np.arange(na), K)], X - xanc),
             eNn)
    r_all = np.arange(na * K)
    jr = np.repeat(jnt, K)
    Pj = _Val(P.v[r_all, jr], P.e[r_all, jr])
    Rj = _Val(R.v[r_all, jr], R.e[r_all, jr])
    D = Pj.sq()
    is_mvc = np.repeat(kind == 2, K)
    if mvc:
        rm = np.repeat(np.arange(na), K)
        deg = np.repeat([max(len(a.N), len(a.D)) for a in arcs], K)
        Dm = _Val(_horner(stack([a.D for a in arcs])[rm], X), np.repeat(eD, K))
        Nx = _Val(_horner(stack([a.nlx for a in arcs])[rm], X - xanc), np.repeat(eN, K) * deg)
        Dx = _Val(_horner(stack([a.Dx for a in arcs])[rm], X), np.repeat(eD, K) * deg)
        D = _where(is_mvc, Dm, D)
    # ---- b >= 0
    z = _Val(np.zeros(na * K), np.zeros(na * K))
    neg = np.maximum(_excess(z, N), _excess(z, D)).reshape(na, K)
    # ---- velocity: q_m'^2 N <= V_m^2 D
    vf = np.isfinite(V)
    lhs_v = P.sq() * _col(N)
    rhs_v = _col(D) * np.where(vf, V, 0.0) ** 2
    end = np.zeros((na, K))
    end[:, 0] = end[:, -1] = END_REL
    end = end.reshape(-1, 1)
    ex_v = np.where(vf, _excess(lhs_v, rhs_v, end), 0.0)
    # ---- acceleration: the closed forms of acceleration and velocity arcs ...
    cross = R * _col(Pj) - P * _col(Rj)
    c1 = np.repeat(np.where(kind == 0, sig * A[jnt], 0.0), K)
    lhs_a = (P * _col(Pj.sq() * c1) + cross * _col(N)).abs()
    Pa = Pj.abs()
    rhs_a = _col(Pa.sq() * Pa) * A
    if mvc:        # ... and q'' N D + q' (N' D - N D')/2 <= A D^2 on the limit curves
        num = (Nx * D - N * Dx) * np.repeat(0.5 / Lc, K)
        lhs_m = (R * _col(N * D) + P * _col(num)).abs()
        rhs_m = _col(D.sq()) * A
        lhs_a = _where(is_mvc[:, None], lhs_m, lhs_a)
        rhs_a = _where(is_mvc[:, None], rhs_m, rhs_a)
    ex_a = _excess(lhs_a, rhs_a, end)
    S = np.array([a.pc.s_o for a in arcs]).repeat(K) + X * Lc.repeat(K)
    tm = _time_map(kind, sig, Pj, N, na, K)
    flag = (neg.max(axis=1) > 0) | (ex_v.reshape(na, -1).max(axis=1) > 0) | \
        (ex_a.reshape(na, -1).max(axis=1) > 0) | tm
    for k in np.flatnonzero(flag):
        a = arcs[k]
        sl = slice(k * K, (k + 1) * K)
        name = f"arc {k} ({a.kind}{'' if a.joint is None else f' joint {a.joint}'})"
        if np.any(neg[k] > 0):
            n = int(np.argmax(neg[k]))
            out.append(f"{name}: b < 0 at s = {_fmt(S[sl][n])} (N = {N.v[sl][n]:.3g}, "
                       f"D = {D.v[sl][n]:.3g})")
            continue
        for what, ex, lhs, rhs, pw_ in (("velocity", ex_v, lhs_v, rhs_v, 0.5),
                                        ("acceleration", ex_a, lhs_a, rhs_a, 1.0)):
            e = ex[sl]
            if np.any(e > 0):
                n, m = np.unravel_index(np.argmax(e / np.maximum(rhs.v[sl], 1e-300)), e.shape)
                lv, rv = lhs.v[sl][n, m], rhs.v[sl][n, m]
                ratio = (lv / rv) ** pw_ if rv > 0 else math.inf
                out.append(f"{name}: joint {m} {what} {ratio:.6g} times its bound at s = "
                           f"{_fmt(S[sl][n])}")
        if tm[k]:
            what = "speed moves against the arc's acceleration" if kind[k] == 0 else \
                "position turns back"
            out.append(f"{name}: the saturating joint's {what} inside the arc "
                       f"(s in [{_fmt(a.s_a)}, {_fmt(a.s_b)}])")
        if len(out) >= max_report:
            return out[:max_report]
    out += _junctions(arcs, N, D, K)
    return out[:max_report]


def _sub(u: _Val, sl) -> _Val:
    return _Val(u.v[sl], u.e[sl])


def _structure(result) -> list[str]:
    """Tiling of the path, local ranges inside the pieces, finite positive durations."""
    out = []
    arcs = result.arcs
    s0, s1 = (float(v) for v in result.path.s_range)
    tol_s = S_ULPS * EPS * max(abs(s0), abs(s1), s1 - s0)
    if abs(arcs[0].s_a - s0) > tol_s or abs(arcs[-1].s_b - s1) > tol_s:
        out.append(f"the arcs cover s in [{_fmt(arcs[0].s_a)}, {_fmt(arcs[-1].s_b)}], "
                   f"not the path's [{_fmt(s0)}, {_fmt(s1)}]")
    for k, a in enumerate(arcs):
        name = f"arc {k} ({a.kind})"
        xtol = 4 * EPS
        if not (a.pc.x_lo - xtol <= a.xa <= a.xb <= a.pc.x_hi + xtol):
            out.append(f"{name}: local range [{a.xa!r}, {a.xb!r}] not inside its piece "
                       f"[{a.pc.x_lo}, {a.pc.x_hi}]")
        if not (math.isfinite(a.duration) and a.duration >= 0):
            out.append(f"{name}: duration {a.duration!r} at s = {_fmt(a.s_a)}")
        elif a.duration == 0 and a.s_b - a.s_a > tol_s:
            out.append(f"{name}: zero duration over s in [{_fmt(a.s_a)}, {_fmt(a.s_b)}]")
        if k and abs(a.s_a - arcs[k - 1].s_b) > tol_s:
            out.append(f"{name}: gap between arcs at s = {_fmt(a.s_a)} "
                       f"({a.s_a - arcs[k - 1].s_b:.3g})")
    return out


def _time_map(kind, sig, Pj, N, na, K) -> np.ndarray:
    """Per arc: the saturating joint's speed moves against the arc's acceleration
    (acceleration arcs) or its position turns back (velocity arcs).  Otherwise the arc's
    duration (|delta qdot_j|/A_j, |delta q_j|/V_j) is the time it takes."""
    sure = (np.abs(Pj.v) > SAFETY * Pj.e).reshape(na, K)
    sp = np.sign(Pj.v).reshape(na, K)
    v = sp * np.sqrt(np.maximum(N.v, 0.0)).reshape(na, K)
    # error of sqrt(N): <= sqrt(dN), and <= dN / (2 sqrt(N)) away from N = 0
    dn = SAFETY * N.e.reshape(na, K)
    ev = np.minimum(np.sqrt(dn), dn / (2 * np.sqrt(np.maximum(np.abs(v) ** 2, 1e-300)))) \
        + EPS * np.abs(v)
    both = sure[:, 1:] & sure[:, :-1]
    back = (sig[:, None] * np.diff(v, axis=1) < -(ev[:, 1:] + ev[:, :-1])) & both
    turn = (sp[:, 1:] != sp[:, :-1]) & both
    return np.where(kind == 0, back.any(axis=1), np.where(kind == 1, turn.any(axis=1), False))


def _junctions(arcs, N, D, K) -> list[str]:
    """b continuous where finite and the path not at rest (D at its rounding level: rest,
    pass-through and zero-inertia points are skipped)."""
    na = len(arcs)
    if na < 2:
        return []
    left = np.arange(K - 1, (na - 1) * K, K)
    right = left + 1
    dv = np.abs(D.v)
    ok = (dv[left] > 1e3 * SAFETY * D.e[left]) & (dv[right] > 1e3 * SAFETY * D.e[right])
    with np.errstate(all="ignore"):
        b = N.v / D.v
        eb = (N.e + np.abs(b) * D.e) / dv + EPS * np.abs(b)
        bl, br = b[left], b[right]
        jump = np.abs(bl - br)
        big = np.maximum(np.abs(bl), np.abs(br))
        bad = ok & (jump > SAFETY * (eb[left] + eb[right]) + JUMP_REL * big)
    return [f"b jumps by {jump[k] / big[k]:.3g} (relative) at s = {_fmt(arcs[k].s_b)} between "
            f"arc {k} ({arcs[k].kind}) and arc {k + 1} ({arcs[k + 1].kind})"
            for k in np.flatnonzero(bad)]
