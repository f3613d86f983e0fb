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
    _EXP,
    first_significant,
    laurent,
    laurent_value,
    padd,
    pval,
    shift,
    side_signs,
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

    __slots__ = ("N", "D", "kind", "joint", "sigma", "pair", "useg", "cst", "key")

    def __init__(self, N, D, kind, joint=-1, sigma=0.0, pair=None, useg=None, cst=0.0,
                 key=None):
        self.N, self.D, self.kind, self.joint, self.sigma = N, D, kind, joint, sigma
        self.pair, self.useg, self.cst, self.key = pair, useg, cst, key


class Segment:
    """A curve followed on [xa, xb] of piece k."""

    __slots__ = ("k", "xa", "xb", "curve")

    def __init__(self, k, xa, xb, curve):
        self.k, self.xa, self.xb, self.curve = k, xa, xb, curve


class CandidateSet:
    """The maximum-velocity-curve candidates on one side of a point, with stacked N, D."""

    __slots__ = ("curves", "Nm", "Dm", "Dscale", "events")

    def __init__(self, curves):
        self.curves = curves
        if curves:
            self.Nm, self.Dm = stack([c.N for c in curves]), stack([c.D for c in curves])
            self.Dscale = np.abs(self.Dm).max(axis=1)
        self.events = {}

    def values(self, x: float) -> np.ndarray:
        """b of every candidate at x (inf where undefined)."""
        if not self.curves:
            return np.zeros(0)
        n, m = self.Nm.shape[1], self.Dm.shape[1]
        dv = self.Dm @ (x ** _EXP[:m])
        nv = self.Nm @ (x ** _EXP[:n])
        with np.errstate(all="ignore"):
            out = nv / dv
        for r in np.nonzero(np.abs(dv) <= D_ZERO * self.Dscale)[0]:
            out[r] = curve_value(self.curves[r], x)
        return out


def curve_value(c: Curve, x: float) -> float:
    """b = N/D at x, with the exact limit where D vanishes."""
    dv = pval(c.D, x)
    if abs(dv) > D_ZERO * np.abs(c.D).max():
        return pval(c.N, x) / dv
    L = laurent(c.N, c.D, x)
    return math.inf if L is None else laurent_value(L)


def signs(pc: Piece, x0: float, d: int) -> np.ndarray:
    """Side signs of the moving joints' q' and of the pair cross terms beyond x0."""
    return side_signs(pc.sign_batch, pc.sign_bound, x0, d)


def free_curves(pc: Piece, A, x0: float, w, d: int, sg) -> list:
    """Maximum acceleration (d > 0) / deceleration (d < 0) arcs through the state w."""
    out = []
    for n, j in enumerate(pc.act):
        sp = sg[n]
        if sp == 0.0:
            continue
        sig = sp if d > 0 else -sp
        N0 = pc.cache.get(("N0", j, sig))
        if N0 is None:
            N0 = pc.cache[("N0", j, sig)] = 2.0 * sig * A[j] * pc.Q[j]
        cst = w[j] - 2.0 * sig * A[j] * pval(pc.Q[j], x0)
        N = N0.copy()
        N[0] += cst
        out.append(Curve(N, pc.D[j], "accel" if d > 0 else "decel", j, sig, cst=cst))
    return out


def mvc_candidates(pc: Piece, A, V, sg) -> CandidateSet:
    """Velocity curves and pair acceleration curves with the side signs ``sg`` (cached)."""
    na = len(pc.act)
    key = ("mvc", sg.tobytes())
    cs = pc.cache.get(key)
    if cs is not None:
        return cs
    out = []
    for j in pc.vfin:
        out.append(Curve(np.array([V[j] ** 2]), pc.D[j], "velocity", j))
    pos = {j: n for n, j in enumerate(pc.act)}
    for n, (i, j, den) in enumerate(pc.pairs):
        sd = sg[na + n]
        if sd == 0.0:
            continue
        si, sj = sg[pos[i]], sg[pos[j]]
        N = padd(A[i] * sj * pc.P[j], A[j] * si * pc.P[i])
        out.append(Curve(N, sd * den, "mvc", -1, 0.0, (i, j)))
    cs = pc.cache[key] = CandidateSet(out)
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
    for j in pc.act:
        L = laurent(np.convolve(pc.D[j], c.N), c.D, x)
        w[j] = laurent_value(L) if L is not None else math.inf
    return w


def _free_event_parts(pc: Piece, A, V, i: int, sigma: float):
    """Event batch of an acceleration arc of joint i as M0 + C * M1 (C its constant)."""
    key = ("free", i, sigma)
    got = pc.cache.get(key)
    if got is not None:
        return got
    N0 = 2.0 * sigma * A[i] * pc.Q[i]
    Pi2 = pc.D[i]
    Pi3 = pc.p_cubed(i)
    r0, r1 = [], []
    for m in pc.act:
        if m == i:
            continue
        X = pc.cross(m, i)                    # q_m'' q_i' - q_i'' q_m'
        base0 = padd(sigma * A[i] * np.convolve(pc.P[m], Pi2), np.convolve(N0, X))
        am = A[m] * Pi3
        r0 += [padd(base0, -am), padd(base0, am)]
        r1 += [X, X]
    for m in pc.vfin:
        if m == i:
            r0.append(padd(N0, np.array([-V[m] ** 2])))
            r1.append(np.array([1.0]))
        else:
            r0.append(padd(np.convolve(pc.D[m], N0), -V[m] ** 2 * Pi2))
            r1.append(pc.D[m])
    if not r0:
        got = (np.zeros((0, 2)), np.zeros((0, 2)))
    else:
        M = stack(r0 + r1)
        got = (M[:len(r0)], M[len(r0):])
    pc.cache[key] = got
    return got


def free_events(pc: Piece, A, V, c: Curve) -> np.ndarray:
    """Batch of event polynomials along an acceleration arc: |q_m_ddot| = A_m for the
    other joints, |q_m_dot| = V_m."""
    M0, M1 = _free_event_parts(pc, A, V, c.joint, c.sigma)
    return M0 + c.cst * M1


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
        Nx, Dx = N[1:] * _EXP[1:len(N)], D[1:] * _EXP[1:len(D)]
        W = padd(np.convolve(Nx, D) if len(N) > 1 else np.zeros(1),
                 -np.convolve(N, Dx) if len(D) > 1 else np.zeros(1)) / pc.L
        D2 = np.convolve(D, D)
        ND = np.convolve(N, D)
        for m in pc.act:
            base = padd(np.convolve(pc.P[m], W), 2.0 * np.convolve(pc.R[m], ND))
            for sgn in (1.0, -1.0):
                e = padd(base, -sgn * 2.0 * A[m] * D2)
                sc = np.abs(base).max() + 2 * A[m] * np.abs(D2).max()
                if np.abs(e).max() > EVENT_ZERO * sc:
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
    acceleration limits, meeting another member, a sign change (cached per set)."""
    key = (c.kind, c.joint, c.pair, c.D.tobytes())
    got = cset.events.get(key)
    if got is not None:
        return got
    keep = [r for r, c2 in enumerate(cset.curves)
            if not (c2.kind == c.kind and c2.joint == c.joint and c2.pair == c.pair)]
    parts = [curve_events(pc, A, V, c), pc.sign_batch]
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


def meet_polynomial(c: Curve, cu: Curve) -> np.ndarray:
    """N_c D_u - N_u D_c (or N_c - N_u for a shared D): zero where the curves meet."""
    if cu.D is c.D:
        return padd(c.N, -cu.N)
    return padd(np.convolve(c.N, cu.D), -np.convolve(cu.N, c.D))


__all__ = ["Curve", "Segment", "CandidateSet", "curve_value", "signs", "free_curves",
           "mvc_candidates", "state_w", "curve_w", "free_events", "curve_events",
           "follow_events", "meet_polynomial", "first_significant", "shift"]
