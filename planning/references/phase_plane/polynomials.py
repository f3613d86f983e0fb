r"""Polynomial kernels of the phase-plane solver: shifts, Taylor/Laurent series, signs.

Every polynomial is a 1-D float array of ascending coefficients in the piece-local
variable :math:`x = (s - s_a)/L \in [0, 1]`; batches are 2-D arrays, one row each.
The event search (the first real root of many polynomials at once) is in
:mod:`.roots`.

References
----------
.. [1] Z. Shiller and H.-H. Lu, "Computation of path constrained time optimal motions
   with dynamic singularities", J. Dyn. Sys., Meas., Control 114(1), 1992 (exact
   treatment of 0/0 limits at singular points, used here through Laurent series).
"""

from __future__ import annotations

import math

import numpy as np
from numpy._core.multiarray import correlate as _correlate

#: Largest polynomial length handled by the binomial table (degree 63: products of
#: four cubic factors have degree 12, so this is never reached in practice).
NB = 64
_BIN = np.zeros((NB, NB))
for _m in range(NB):
    for _k in range(_m + 1):
        _BIN[_k, _m] = math.comb(_m, _k)
_EXP = np.arange(NB)
#: The same exponents as floats, for products and powers: float64 operands skip numpy's
#: int-to-float cast (~0.8 us a call on these small arrays; the same values).
_EXPF = _EXP.astype(float)
_POW2 = 2.0 ** _EXP
#: Relative size under which a Taylor coefficient counts as an exact zero: products
#: of cubics evaluated in double precision carry ~1e-15 relative round-off; 1e-13
#: leaves two digits of margin (prototype value, checked on the closed-form tests).
TAYLOR_ZERO = 1e-13
#: Number of Laurent coefficients compared when two curves meet: enough to separate
#: curves that touch to 4th order (tangencies of cubic-path curves are at most cubic).
N_LAURENT = 5
#: Relative tolerance of a sign test (leading Taylor coefficient vs. the largest one):
#: looser than TAYLOR_ZERO because the tested polynomials are products of three
#: factors (derivative cross terms), each rounded.
SIGN_ZERO = 1e-11
#: Relative tolerance of a coefficient comparison in :func:`compare`: two Laurent
#: coefficients within 1e-9 are the same curve to the accuracy of the event points
#: (roots are polished to ~1e-12, the series coefficients lose ~3 digits).
CMP_REL = 1e-9
#: Absolute part of the comparison tolerance, relative to the largest coefficient.
CMP_ABS = 1e-13
#: Imaginary part (relative) below which an eigenvalue is a real root before polishing.
IMAG_TOL = 1e-6
#: Smallest step t accepted as an event: smaller roots are the current point itself.
T_MIN = 1e-13


_SHIFT_CACHE: dict = {}
_SHIFT_POW: dict = {}


def _shift_matrix(x0: float, n: int) -> np.ndarray:
    """Matrix M with shift(a, x0) = M @ a (memoised: many series are taken at one point)."""
    key = (x0, n)
    M = _SHIFT_CACHE.get(key)
    if M is None:
        if len(_SHIFT_CACHE) > 512:
            _SHIFT_CACHE.clear()
        pw = _SHIFT_POW.get(n)
        if pw is None:
            pw = _SHIFT_POW[n] = np.maximum(_EXPF[None, :n] - _EXPF[:n, None], 0.0)
        M = _SHIFT_CACHE[key] = _BIN[:n, :n] * (x0 ** pw)
    return M


def shift(a: np.ndarray, x0: float) -> np.ndarray:
    r"""Coefficients of :math:`a(x_0 + v)` in :math:`v`."""
    n = a.shape[-1]
    if n == 1 or x0 == 0.0:
        return a.copy()
    return _shift_matrix(float(x0), n) @ a


def shift_rows(C: np.ndarray, x0: float) -> np.ndarray:
    r"""Row-wise :func:`shift` of a batch ``C`` of shape ``(m, n)``."""
    n = C.shape[1]
    if n == 1 or x0 == 0.0:
        return C.copy()
    return C @ _shift_matrix(float(x0), n).T


def padd(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Sum of two coefficient arrays of any lengths."""
    if len(a) == len(b):
        return a + b                          # (the same sums, one call)
    if len(a) < len(b):
        a, b = b, a
    r = a.copy()
    r[:len(b)] += b
    return r


def psub(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Difference of two coefficient arrays of any lengths."""
    return padd(a, -b)


def conv(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``conv(a, b)`` of two non-empty 1-D float arrays: the same call of numpy's
    correlate, without np.convolve's argument conversion and checks (~1.2 us a call)."""
    if len(b) > len(a):
        a, b = b, a
    return _correlate(a, b[::-1], "full")


def pder(a: np.ndarray) -> np.ndarray:
    """Derivative (in x) of a coefficient array."""
    if len(a) == 1:
        return np.zeros(1)
    return a[1:] * _EXPF[1:len(a)]


def amax(a: np.ndarray) -> float:
    """max |a_k| of a non-empty coefficient array, as a plain float (exact, like
    ``np.abs(a).max()``, without numpy's ~5 us per call on a few coefficients)."""
    return max(map(abs, a.tolist()))


def pval(a: np.ndarray, x: float) -> float:
    """Value at a scalar ``x`` (Horner in Python floats: faster than numpy for n <= 13)."""
    r = 0.0
    for c in reversed(a.tolist()):
        r = r * x + c
    return r


def pvals(a: np.ndarray, x) -> np.ndarray:
    """Value at an array ``x``."""
    return np.polynomial.polynomial.polyval(x, a)


def first_significant(c: np.ndarray, tol: float = TAYLOR_ZERO) -> int:
    """Index of the first coefficient above ``tol`` times the largest (len(c) if none)."""
    ac = [abs(v) for v in (c.tolist() if isinstance(c, np.ndarray) else c)]
    m = max(ac)
    if m == 0.0:
        return len(ac)
    t = tol * m
    for i, v in enumerate(ac):              # plain floats: ~10x faster than numpy here
        if v > t:
            return i
    return 0


#: A Taylor coefficient between ``TAYLOR_ZERO`` and the given tolerance (relative to the
#: largest) counts as the residue of a zero at the point only if a simple or double zero
#: lies within ``ROOT_NEAR`` (in x) of it: :math:`|c_m/c_{m+k}|^{1/k} \le` ROOT_NEAR for
#: k = 1 or 2.  Event points are simple roots polished to ~1e-12 or double roots
#: (tangencies) located to ~1e-8; a point 1e-6 away from a double root (e.g. next to a
#: curved stop, where the pair cross terms vanish quadratically) has a small but genuine
#: value, whose sign is the side sign and which is no root.  Below ``TAYLOR_ZERO`` the
#: coefficient is rounding (zeros of higher multiplicity at rest points).
ROOT_NEAR = 1e-7


def lead_zeros(c: np.ndarray, tol: float = SIGN_ZERO) -> int:
    """Number of leading Taylor coefficients of ``c`` that are zeros of the polynomial at
    the expansion point to rounding (see ``ROOT_NEAR``); len(c) if all are."""
    ac = [abs(v) for v in (c.tolist() if isinstance(c, np.ndarray) else c)]
    sc = max(ac)
    n = len(ac)
    if sc == 0.0:
        return n
    m = 0
    while m < n and ac[m] <= tol * sc:
        if ac[m] > TAYLOR_ZERO * sc:
            near = (m + 1 < n and ac[m] <= ROOT_NEAR * ac[m + 1]) or \
                (m + 2 < n and ac[m] <= ROOT_NEAR ** 2 * ac[m + 2])
            if not near:
                break
        m += 1
    return m


#: Relative size (of the factor's largest coefficient) up to which a Taylor coefficient of
#: a factor p of D = p^2 (D = q_j'^2) can be a zero of p at the point: TAYLOR_ZERO on D's
#: coefficients, applied to p (see :func:`square_series`).
SQUARE_ZERO = math.sqrt(TAYLOR_ZERO)


def square_series(p: np.ndarray):
    r"""Taylor coefficients of :math:`D = p^2` from those of p about a point, and the
    order of D's zero there: twice the number of leading zeros of p (:func:`lead_zeros`
    with tolerance SQUARE_ZERO: a coefficient above TAYLOR_ZERO counts only with a zero of
    p within ROOT_NEAR).  Decided on D's own coefficients (TAYLOR_ZERO), a point where
    :math:`|q_j'|` is 1e-7 of its maximum next to a double zero (a pass-through stop, 3e-4
    away) read as a zero of D: b = N/D there is finite, and the pass took it for infinite
    (b = inf away from the stop: no admissible continuation)."""
    return conv(p, p), 2 * lead_zeros(p, SQUARE_ZERO)


#: A Taylor coefficient of D counts as zero only well below this fraction (relative):
#: above it D's own coefficients decide (see :func:`cross_order`).
CROSS_NEAR = 1e-6


def cross_order(fac, x: float) -> int:
    r"""Order of the zero at x of :math:`D = s (r_i p_j - r_j p_i)` (the cross term of a
    joint pair, ``fac = (r_i, p_j, r_j, p_i, s)``), decided on the factors: their shifted
    coefficients with their own leading zeros (:func:`first_significant`) set to exact
    zeros, and each product coefficient compared with TAYLOR_ZERO times its rounding scale
    :math:`\sum |r||p|` (the factors' absolute coefficients shifted by :math:`|x|`).  D's
    coefficients relative to its own largest do not decide this: where the products cancel
    (D ~ 1e-2, the products ~1e2) a rounding residue of :math:`q'` at a rest end (~1e-16
    of its scale) leaves D's constant term at 2e-13 of max|D|, read as no zero, and b = 0
    at the rest end of a clamped spline (a double zero of D, a simple one of N: a pole)."""
    ri, pj, rj, pi_, sg = fac
    ax = abs(x)
    f = []
    for a in (ri, pj, rj, pi_):
        c = shift(a, x)
        c[:first_significant(c)] = 0.0
        f.append(c)
    D = padd(conv(f[0], f[1]), -conv(f[2], f[3]))
    M = padd(conv(shift(np.abs(ri), ax), shift(np.abs(pj), ax)),
             conv(shift(np.abs(rj), ax), shift(np.abs(pi_), ax)))
    for k, (dk, mk) in enumerate(zip(D.tolist(), M.tolist())):
        if abs(dk) > TAYLOR_ZERO * mk:
            return k
    return len(D)


def laurent(N: np.ndarray, D: np.ndarray, x0: float, K: int = N_LAURENT):
    r"""Laurent expansion of :math:`N/D` at :math:`x_0`.

    Returns ``(p, c)`` with :math:`N/D = v^p \sum_k c_k v^k`, or ``None`` if
    :math:`D \equiv 0`.  An identically zero numerator gives ``p = 10**6``.
    """
    return laurent_shifted(shift(N, x0), shift(D, x0), K)


def laurent_shifted(n: np.ndarray, d: np.ndarray, K: int = N_LAURENT, i_n=None, i_d=None):
    """:func:`laurent` from the Taylor coefficients ``n``, ``d`` about the point; ``i_n``,
    ``i_d``: the orders of their zeros there where known (else :func:`first_significant`)."""
    if i_d is None or (i_d < len(d) and d[i_d] == 0.0):
        i_d = first_significant(d)
    if i_d >= len(d):
        return None
    if i_n is None:
        i_n = first_significant(n)
    if i_n >= len(n):
        return (10 ** 6, [0.0] * K)
    nn = n[i_n:].tolist()
    dd = d[i_d:].tolist()
    c = [0.0] * K
    d0 = dd[0]
    for k in range(K):
        acc = nn[k] if k < len(nn) else 0.0
        for m in range(1, min(k, len(dd) - 1) + 1):
            acc -= c[k - m] * dd[m]
        c[k] = acc / d0
    return (i_n - i_d, c)


def laurent_value(L) -> float:
    """Limit of a Laurent series at its point (``inf`` for a pole, 0 for a zero)."""
    p, c = L
    if p < 0:
        return math.inf if c[0] > 0 else -math.inf
    if p == 0:
        return float(c[0])
    return 0.0


#: Distance (in x) within which two curves through a point that cross again are not told
#: apart: the event points are located to ~1e-12 (simple roots) and to ~1e-8 next to poles
#: of velocity curves and at tangencies (see :func:`compare`).
CMP_XRES = 1e-8


def compare(La, Lb, d: int) -> int:
    """-1 if curve a lies below curve b just beyond the point in direction d, 0 if tied.

    The absolute part of the tolerance of the order-p coefficients is CMP_ABS times the
    largest coefficient of the orders up to p: the higher ones do not set it.  Next to a
    zero of q_j' (|q_j'| 8e-6 of its maximum, 1e-5 in x from it) a free arc's series has
    a radius ~1e-5 and its 4th coefficient 4.5e19: with it in the scale, a slope gap of
    2e4 read as a tie and the third coefficient chose that arc, which rose 35-fold within
    dx = 1.5e-5 while the ceiling fell (acceleration 4.5e4 times a bound).

    A gap at order p that the order p + 1 overturns within CMP_XRES of the point (the
    curves cross again there) is below the resolution of the point itself and decides
    nothing: the next order decides.  At a tangency event next to a pole of a velocity
    curve the located point leaves a slope gap of 1e-5 (relative) that the curvature
    overturns within 1.6e-9 in x; taken as the answer, the pass followed the velocity curve
    where the acceleration arc lies below it (and crossed the maximum velocity curve)."""
    pa, ca = La
    pb, cb = Lb
    p0 = min(pa, pb)
    sc = 0.0
    diffs, tols = [], []
    for p in range(p0, p0 + N_LAURENT):
        a = ca[p - pa] if 0 <= p - pa < N_LAURENT else 0.0
        b = cb[p - pb] if 0 <= p - pb < N_LAURENT else 0.0
        sg = 1.0 if (d > 0 or p % 2 == 0) else -1.0
        diffs.append((a - b) * sg)
        sc = max(sc, abs(a), abs(b))
        tols.append(CMP_REL * (abs(a) + abs(b)) + CMP_ABS * sc)
    for q, (diff, tol) in enumerate(zip(diffs, tols)):
        if abs(diff) <= tol:
            continue
        if q + 1 < len(diffs):
            nxt = diffs[q + 1]
            if abs(nxt) > tols[q + 1] and (nxt < 0) != (diff < 0) and \
                    abs(diff) < CMP_XRES * abs(nxt):
                continue
        return -1 if diff < 0 else 1
    return 0


def side_sign(P: np.ndarray, x0: float, d: int) -> float:
    """Sign of ``P`` just beyond ``x0`` in direction ``d`` (0 if identically zero)."""
    v = pval(P, x0)
    if abs(v) > SIGN_ZERO * float(np.abs(P) @ _POW2[:len(P)]):
        # |shifted coefficients| <= sum |a_k| 2^k on [0, 1]: v is the leading term
        return math.copysign(1.0, v)
    c = shift(P, x0)
    m = lead_zeros(c, SIGN_ZERO)
    if m >= len(c):
        return 0.0
    s = math.copysign(1.0, c[m])
    return s if (d > 0 or m % 2 == 0) else -s


def side_signs(C: np.ndarray, bound: np.ndarray, x0: float, d: int) -> np.ndarray:
    """:func:`side_sign` of every row of ``C``; ``bound`` = ``|C| @ 2**k`` (precomputed)."""
    return side_signs_both(C, bound, x0, d)[0]


def side_signs_both(C: np.ndarray, bound: np.ndarray, x0: float, d: int):
    """:func:`side_signs` and whether they hold on both sides of x0 (no row near a zero
    there: each sign is that of the row's value at x0, whatever the direction)."""
    v = C @ (x0 ** _EXPF[:C.shape[1]])
    out = np.sign(v)
    near = (np.abs(v) <= SIGN_ZERO * np.asarray(bound)).nonzero()[0]
    for r in near.tolist():                   # next to a zero: the shifted row's lead
        out[r] = side_sign(C[r], x0, d)
    return out, not near.size


def stack(polys, width: int | None = None) -> np.ndarray:
    """Rows of a batch from coefficient arrays of different lengths (zero-padded to the
    longest, or to ``width``)."""
    if not polys:                             # (a piece on which no joint moves)
        return np.zeros((0, width or 1))
    n = width or max(len(p) for p in polys)
    if all(len(p) == n for p in polys):
        return np.array(polys, dtype=float)
    out = np.zeros((len(polys), n))
    for r, p in enumerate(polys):
        out[r, :len(p)] = p
    return out
