r"""Polynomial kernels of the phase-plane solver: shifts, Taylor/Laurent series, roots.

Every polynomial is a 1-D float array of ascending coefficients in the piece-local
variable :math:`x = (s - s_a)/L \in [0, 1]`; batches are 2-D arrays, one row each.
The event search (:func:`earliest_root`) finds the first real root of many
polynomials at once: it shifts them to the current point, removes exact leading
zeros, screens out rows that provably have no root on the search interval, and
takes the companion-matrix eigenvalues of the rest in one batched call, polished by
Newton steps.

References
----------
.. [1] Z. Shiller and H.-H. Lu, "Computation of path constrained time optimal motions
   with dynamic singularities", J. Dyn. Sys., Meas., Control 114(1), 1992 (exact
   treatment of 0/0 limits at singular points, used here through Laurent series).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.linalg import _umath_linalg

#: Largest polynomial length handled by the binomial table (degree 63: products of
#: four cubic factors have degree 12, so this is never reached in practice).
NB = 64
_BIN = np.zeros((NB, NB))
for _m in range(NB):
    for _k in range(_m + 1):
        _BIN[_k, _m] = math.comb(_m, _k)
_EXP = np.arange(NB)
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
            pw = _SHIFT_POW[n] = np.maximum(_EXP[None, :n] - _EXP[:n, None], 0)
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
    if len(a) < len(b):
        a, b = b, a
    r = a.copy()
    r[:len(b)] += b
    return r


def psub(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Difference of two coefficient arrays of any lengths."""
    return padd(a, -b)


def pder(a: np.ndarray) -> np.ndarray:
    """Derivative (in x) of a coefficient array."""
    if len(a) == 1:
        return np.zeros(1)
    return a[1:] * _EXP[1:len(a)]


def amax(a: np.ndarray) -> float:
    """max |a_k| of a non-empty coefficient array, as a plain float (exact, like
    ``np.abs(a).max()``, without numpy's ~5 us per call on a few coefficients)."""
    return max(map(abs, a.tolist()))


def pval(a: np.ndarray, x: float) -> float:
    """Value at a scalar ``x`` (Horner in Python floats: faster than numpy for n <= 13)."""
    r = 0.0
    for c in a[::-1].tolist():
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


def laurent(N: np.ndarray, D: np.ndarray, x0: float, K: int = N_LAURENT):
    r"""Laurent expansion of :math:`N/D` at :math:`x_0`.

    Returns ``(p, c)`` with :math:`N/D = v^p \sum_k c_k v^k`, or ``None`` if
    :math:`D \equiv 0`.  An identically zero numerator gives ``p = 10**6``.
    """
    return laurent_shifted(shift(N, x0), shift(D, x0), K)


def laurent_shifted(n: np.ndarray, d: np.ndarray, K: int = N_LAURENT):
    """:func:`laurent` from the Taylor coefficients ``n``, ``d`` about the point."""
    i_d = first_significant(d)
    if i_d >= len(d):
        return None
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


def compare(La, Lb, d: int) -> int:
    """-1 if curve a lies below curve b just beyond the point in direction d, 0 if tied."""
    pa, ca = La
    pb, cb = Lb
    p0 = min(pa, pb)
    sc = max(max(map(abs, ca)), max(map(abs, cb)))
    for p in range(p0, p0 + N_LAURENT):
        a = ca[p - pa] if 0 <= p - pa < N_LAURENT else 0.0
        b = cb[p - pb] if 0 <= p - pb < N_LAURENT else 0.0
        sg = 1.0 if (d > 0 or p % 2 == 0) else -1.0
        diff = (a - b) * sg
        tol = CMP_REL * (abs(a) + abs(b)) + CMP_ABS * sc
        if diff < -tol:
            return -1
        if diff > tol:
            return 1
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
    v = (C @ (x0 ** _EXP[:C.shape[1]])).tolist()
    bl = bound.tolist() if isinstance(bound, np.ndarray) else bound
    out = []
    for r, vr in enumerate(v):                # np.sign and the near test, in plain floats
        if abs(vr) <= SIGN_ZERO * bl[r]:
            out.append(side_sign(C[r], x0, d))
        else:
            out.append(1.0 if vr > 0 else (-1.0 if vr < 0 else (0.0 if vr == 0 else vr)))
    return np.array(out)


def _lead_index(C: np.ndarray, tol: float) -> np.ndarray:
    A_ = np.abs(C)
    mx = A_.max(axis=1)
    idx = np.argmax(A_ > tol * mx[:, None], axis=1)
    idx[mx == 0.0] = C.shape[1]             # no significant coefficient (tol < 1)
    return idx


def _roots_rows(C: np.ndarray) -> np.ndarray:
    """Complex roots of each row (nonzero top coefficient), shape ``(rows, deg)``."""
    m, n = C.shape
    deg = n - 1
    if deg == 1:
        return (-C[:, 0] / C[:, 1])[:, None].astype(complex)
    comp = np.zeros((m, deg, deg))
    comp[:, 0, :] = -C[:, -2::-1] / C[:, -1:]
    idx = np.arange(deg - 1)
    comp[:, idx + 1, idx] = 1.0
    with np.errstate(all="ignore"):
        return np.linalg.eigvals(comp)


def _newton(Cr: np.ndarray, t: np.ndarray, steps: int = 2) -> np.ndarray:
    """Polish roots ``t`` of rows ``Cr`` by Newton steps (limited to small corrections)."""
    tp = Cr.shape[1]
    dC = Cr[:, 1:] * _EXP[1:tp]
    if Cr.shape[0] <= 8:
        # the same operations with the per-root scalars as plain floats: powers by the
        # running product (as np.vander), the sums by the same einsum
        tl = t.tolist()
        for _ in range(steps):
            rows = []
            for tk in tl:
                p = 1.0
                r = [1.0]
                for _k in range(tp - 1):
                    p = p * tk
                    r.append(p)
                rows.append(r)
            pw = np.array(rows)
            f = np.einsum("ij,ij->i", Cr, pw).tolist()
            g = np.einsum("ij,ij->i", dC, pw[:, :tp - 1]).tolist()
            new = []
            for tk, fk, gk in zip(tl, f, g):
                step = fk / gk if gk != 0 else 0.0
                new.append(tk - (step if abs(step) <= 1e-3 * (1 + abs(tk)) else 0.0))
            tl = new
        return np.array(tl)
    for _ in range(steps):
        pw = np.vander(t, tp, increasing=True)
        f = np.einsum("ij,ij->i", Cr, pw)
        g = np.einsum("ij,ij->i", dC, pw[:, :tp - 1])
        with np.errstate(all="ignore"):
            step = np.where(g != 0, f / g, 0.0)
        t = t - np.where(np.abs(step) <= 1e-3 * (1 + np.abs(t)), step, 0.0)
    return t


#: Newton moves a root by at most 1e-3 (1 + |t|) per step (two steps): candidates further
#: than this above the smallest cannot become the earliest root, and are polished only if
#: none of the nearer ones is a valid root.
POLISH_MARGIN = 5e-3


_SUBDIAG: dict = {}


def _eigvals(comp: np.ndarray) -> np.ndarray:
    """Complex eigenvalues of a stack of companion matrices: LAPACK's geev through numpy's
    gufunc, without ``np.linalg.eigvals``' per-call checks (~80 us each here); an input
    or a result that is not finite goes through ``np.linalg.eigvals`` itself, which raises
    its usual errors (non-finite input, no convergence)."""
    w = None
    if np.isfinite(comp[:, 0, :]).all():    # (the other rows are 0 / 1)
        try:
            with np.errstate(invalid="raise"):
                w = _umath_linalg.eigvals(comp, signature="d->D")
        except FloatingPointError:
            w = None
    if w is None or not np.isfinite(w).all():
        with np.errstate(all="ignore"):
            return np.linalg.eigvals(comp)
    return w


def _subdiagonal(D: int) -> np.ndarray:
    """D x D matrix with ones on the subdiagonal (cached)."""
    M = _SUBDIAG.get(D)
    if M is None:
        M = _SUBDIAG[D] = np.eye(D, k=-1)
    return M


def _real_roots(C: np.ndarray, off: float, hi_t: float, index: bool = False,
                width: int = 0):
    """Candidate real roots in about (T_MIN, hi_t] of the rows of ``C`` (variable t - off),
    as ``(rows, roots)`` (one row of coefficients per root), or None.

    All rows go to one batched eigenvalue call: a row of lower degree d has its companion
    matrix in the leading d x d block and zeros elsewhere (a block-diagonal matrix: the
    padding adds exact zero eigenvalues, isolated by LAPACK's balancing, which are
    dropped; a genuine root at exactly 0 was divided out before)."""
    A_ = np.abs(C)
    sig = A_ > 1e-14 * A_.max(axis=1, keepdims=True)
    top = C.shape[1] - np.argmax(sig[:, ::-1], axis=1)
    keep = top >= 2
    if not keep.any():
        return None
    kept = np.nonzero(keep)[0]
    if kept.size < C.shape[0]:
        C, top = C[keep], top[keep]
    n = max(int(top.max()), width)           # width: that of a larger batch (same padding)
    Ct = C[:, :n]
    m, D = Ct.shape[0], n - 1
    deg = top - 1
    if D == 1:
        r = (-Ct[:, 0] / Ct[:, 1])[:, None].astype(complex)
    elif deg.min() == D:                      # one degree: the plain companion matrices
        comp = np.broadcast_to(_subdiagonal(D), (m, D, D)).copy()
        comp[:, 0, :] = -Ct[:, -2::-1] / Ct[:, -1:]
        r = _eigvals(comp)
    else:
        # first companion row of a row of degree g: -C[g-1], ..., -C[0], then zeros, over
        # its leading coefficient: a window of the reversed, zero-padded row
        ar = np.arange(m)
        lead = Ct[ar, deg]
        Z = np.zeros((m, n + D))
        Z[:, :n] = -Ct[:, ::-1]
        comp = np.zeros((m, D, D))
        comp[:, 0, :] = Z[ar[:, None], (n - deg)[:, None] + _EXP[None, :D]] / lead[:, None]
        idx = _EXP[:D - 1]
        comp[:, idx + 1, idx] = (idx[None, :] < (deg - 1)[:, None])
        r = _eigvals(comp)
    re, im = r.real, r.imag
    if off != 0.0:
        re_o = re + off
    else:
        re_o = re
    # (finite: the range tests exclude non-finite real parts, the imaginary-part test
    # non-finite imaginary parts)
    ok = (np.abs(im) <= IMAG_TOL * (1 + np.abs(re))) & ((re != 0) | (im != 0)) \
        & (re_o > T_MIN - 1e-6) & (re_o <= hi_t + 1e-6)
    rows, cols = np.nonzero(ok)
    if not rows.size:
        return None
    if index:
        return Ct[rows], re[rows, cols], kept[rows]
    return Ct[rows], re[rows, cols]


def _polish_min(cands: list, off: float, hi_t: float) -> float:
    """The smallest valid root (in (T_MIN, hi_t] after Newton polish) among candidates
    ``[(rows, roots), ...]``, polishing the nearest first (see ``POLISH_MARGIN``)."""
    best = math.inf
    while cands:
        r0 = min(float(t.min()) for _, t in cands)
        lim = r0 + POLISH_MARGIN * (1 + abs(r0))
        rest = []
        for Cr, t in cands:
            near = t <= lim
            if near.any():
                tt = _newton(Cr[near], t[near]) + off
                tt = tt[(tt > T_MIN) & (tt <= hi_t)]
                if tt.size:
                    best = min(best, float(tt.min()))
            if not near.all():
                rest.append((Cr[~near], t[~near]))
        if best < math.inf:
            break
        cands = rest
    return best


#: Batches of more rows than this are searched in stages (see :func:`_first_root_batch`).
STAGE_ROWS = 8
#: Fractions of the search interval of the stages (the last is the whole interval).
STAGES = (1.0 / 16.0, 0.25, 1.0)


def _first_root_batch(C: np.ndarray, off: float, hi_t: float) -> float:
    """Smallest real root in (T_MIN, hi_t] of rows of ``C`` (variable t - off).

    Large batches are searched in stages of growing intervals [0, h]: the eigenvalues
    are taken only of the rows that may vanish on [0, h] (Bernstein screen,
    :func:`_no_root_screen`); a root found at t <= h is the earliest, since the other
    rows have none there.  The roots of each row are those of the single batched call
    (each row's companion matrix and its padding are the same), so the result is that
    of one call on all rows, at a fraction of the eigenvalue work (the roots usually
    lie far apart on the interval and the next event is near)."""
    m = C.shape[0]
    if m <= STAGE_ROWS and off == 0.0:         # a few rows: the plain-float route
        return _first_root_small(C.tolist(), C.shape[1], hi_t)
    if off != 0.0:
        got = _real_roots(C, off, hi_t)
        return math.inf if got is None else _polish_min([got], off, hi_t)
    A_ = np.abs(C)
    sig = A_ > 1e-14 * A_.max(axis=1, keepdims=True)
    n = int((C.shape[1] - np.argmax(sig[:, ::-1], axis=1)).max())
    C = C[:, :n]                              # the width one call would use (padding D)
    done = np.zeros(m, bool)
    cands = []
    for frac in STAGES:
        h = hi_t * frac
        live = ~done
        if frac < 1.0:
            live &= ~_no_root_screen(C, h)
        idx = np.nonzero(live)[0]
        if idx.size:
            if idx.size <= STAGE_ROWS:
                cands += _cands_small(C[idx].tolist(), hi_t, width=n)
            else:
                got = _real_roots(C[idx], 0.0, hi_t, width=n)
                if got is not None:
                    cands += list(zip(got[0].tolist(), got[1].tolist()))
            done[idx] = True
        if cands:
            best = _polish_lists(list(cands), hi_t)
            if best <= h or frac == 1.0:
                return best
    return math.inf


def _bernstein_matrix(n: int) -> np.ndarray:
    """Power-to-Bernstein conversion on [0, 1] for polynomials of length n (cached)."""
    M = _BERN.get(n)
    if M is None:
        deg = n - 1
        M = np.zeros((n, n))
        for i in range(n):
            for k in range(i + 1):
                M[i, k] = math.comb(i, k) / math.comb(deg, k)
        M = _BERN[n] = M.T.copy()
    return M


_BERN: dict = {}


def _no_root_screen(C: np.ndarray, span: float) -> np.ndarray:
    r"""Rows with provably no root on :math:`t \in [0, span]`: every Bernstein coefficient
    on that interval has the same strict sign (exact and conservative; the convex hull
    property of the Bernstein form)."""
    n = C.shape[1]
    B = (C * span ** _EXP[:n]) @ _bernstein_matrix(n)
    mn, mx = B.min(axis=1), B.max(axis=1)
    tol = 1e-14 * np.maximum(mx, -mn)        # = 1e-14 max|B|
    return (mn > tol) | (mx < -tol)


def _deflate_far(C: np.ndarray, xe: float, small: bool = False) -> np.ndarray:
    """Divide out the zeros of every row at the far end xe of the search (in x).

    Done in the original coordinates, where the zeros at a piece end are exact (x = 0)
    or one unit shift away (x = 1): dividing out the root at the current point first
    would perturb a multiple root at the far end into spurious nearby roots."""
    F = C if xe == 0.0 else shift_rows(C, xe)
    if small:                                 # the test below in plain floats
        if all(abs(r[0]) > SIGN_ZERO * max(map(abs, r)) for r in F.tolist()):
            return C
    A_ = np.abs(F)
    mx = A_.max(axis=1)
    if (A_[:, 0] > SIGN_ZERO * mx).all():   # no row vanishes at xe (j = 0 everywhere)
        return C
    j = _lead_index(F, SIGN_ZERO)
    if not j.any():
        return C
    n = C.shape[1]
    out = C.copy()
    for jr in np.unique(j):
        if jr == 0:
            continue
        rows = j == jr
        g = np.zeros((int(rows.sum()), n))
        if jr < n:
            g[:, :n - jr] = F[rows, jr:]
        out[rows] = g if xe == 0.0 else shift_rows(g, -xe)
    return out[j < n - 1]                     # rows that keep a non-constant factor


def _drop_leading(C: np.ndarray, i0: np.ndarray) -> np.ndarray:
    """Row r of ``C`` shifted left by ``i0[r]`` columns (zeros come in on the right)."""
    m, n = C.shape
    Z = np.zeros((m, 2 * n))
    Z[:, :n] = C
    return Z[np.arange(m)[:, None], _EXP[None, :n] + i0[:, None]]


def earliest_root(C: np.ndarray, x0: float, d: int, span: float,
                  deflate_far: bool = True, local: bool = False) -> float:
    r"""Smallest :math:`t \in (0, span]`, :math:`t = d (x - x_0)`, at which some row of the
    batch ``C`` (shape ``(m, n)``) vanishes; ``inf`` if none.

    With ``deflate_far`` the zeros at the far end :math:`x_0 + d\,span` (a piece end) are
    divided out first (:func:`_deflate_far`): they are not events.  Rows are then shifted
    to :math:`x_0` (and reflected for ``d < 0``), exact zeros at the current point
    (leading zero coefficients) are divided out, rows without a root on the interval are
    screened out (:func:`_no_root_screen`), the rest go to the batched eigenvalues.
    With ``local`` the rows are given as Taylor coefficients about :math:`x_0` already.
    """
    if span <= 0.0 or C.shape[0] == 0 or C.shape[1] < 2:
        return math.inf
    small = C.shape[0] * C.shape[1] <= SMALL_BATCH
    if deflate_far:
        xe = x0 + d * span
        xr = round(xe)                        # a piece end: -1, 0 or 1, exactly
        xe = float(xr) if abs(xe - xr) <= 1e-15 else xe
        C = _deflate_far(C, xe - x0 if local else xe, small)
        if C.shape[0] == 0:
            return math.inf
    n = C.shape[1]
    if not local:
        C = shift_rows(C, x0)
    if small:
        return _earliest_small(C.tolist(), n, d, span)
    if d < 0:
        C = C * (-1.0) ** _EXP[:n]
    i0 = _lead_index(C, SIGN_ZERO)
    for r in np.nonzero(i0)[0]:               # small, but not a zero at the point
        i0[r] = lead_zeros(C[r], SIGN_ZERO)
    keep = i0 < n - 1
    C, i0 = C[keep], i0[keep]
    if i0.any():                              # divide out the zeros at the current point
        C = _drop_leading(C, i0)
    hi_t = span * (1 + 1e-12) + 1e-14
    C = C[~_no_root_screen(C, hi_t)]
    if C.shape[0] == 0:
        return math.inf
    best = _first_root_batch(C, 0.0, hi_t)
    return min(best, span) if best < math.inf else math.inf


#: Batches of at most this many coefficients (rows x columns) take the plain-float path
#: of :func:`earliest_root` (:func:`_earliest_small`): the same operations, without the
#: fixed cost of ~40 numpy calls on tiny arrays.
SMALL_BATCH = 160


def _earliest_small(rows: list, n: int, d: int, span: float) -> float:
    """:func:`earliest_root` after the shift, for a small batch given as lists: the same
    arithmetic in plain floats (matrix products, the eigenvalues and Newton's sums stay
    numpy calls on the same arrays), so the same result."""
    if d < 0:                                 # reflection: times (-1)^k
        rows = [[v if k % 2 == 0 else -v for k, v in enumerate(r)] for r in rows]
    out = []
    for r in rows:                            # divide out the zeros at the current point
        ac = [abs(v) for v in r]
        mx = max(ac)
        if mx == 0.0:
            continue                          # i0 = n: no factor left
        t = SIGN_ZERO * mx
        i0 = 0
        while not ac[i0] > t:
            i0 += 1
        if i0:
            i0 = lead_zeros(r, SIGN_ZERO)
        if i0 >= n - 1:
            continue
        out.append(r[i0:] + [0.0] * i0 if i0 else r)
    if not out:
        return math.inf
    hi_t = span * (1 + 1e-12) + 1e-14
    B = ((np.array(out) * hi_t ** _EXP[:n]) @ _bernstein_matrix(n)).tolist()
    live = []
    for r, b in zip(out, B):                  # the Bernstein screen (_no_root_screen)
        mn, mx = min(b), max(b)
        tol = 1e-14 * max(mx, -mn)
        if not (mn > tol or mx < -tol):
            live.append(r)
    if not live:
        return math.inf
    if len(live) > STAGE_ROWS:
        best = _first_root_batch(np.array(live), 0.0, hi_t)
    else:
        best = _first_root_small(live, n, hi_t)
    return min(best, span) if best < math.inf else math.inf


def _first_root_small(rows: list, n: int, hi_t: float) -> float:
    """:func:`_real_roots` and :func:`_polish_min` (offset 0) on a few rows, as lists."""
    return _polish_lists(_cands_small(rows, hi_t), hi_t)


def _cands_small(rows: list, hi_t: float, width: int = 0) -> list:
    """:func:`_real_roots` (offset 0) on a few rows given as lists: ``[(row, root), ...]``
    (``width``: the row width of the batch the rows belong to, as there)."""
    kept, tops = [], []
    for r in rows:
        thr = 1e-14 * max(map(abs, r))
        top = len(r)
        for j in range(len(r) - 1, -1, -1):
            if abs(r[j]) > thr:
                top = j + 1
                break
        if top >= 2:
            kept.append(r)
            tops.append(top)
    if not kept:
        return []
    n_ = max(max(tops), width)
    D = n_ - 1
    Ct = [r[:n_] for r in kept]
    cands = []
    if D == 1:
        for c in Ct:
            re = -c[0] / c[1]
            if (re != 0) and re > T_MIN - 1e-6 and re <= hi_t + 1e-6:
                cands.append((c, re))
        return cands
    firsts, subs = [], []
    same = min(tops) == n_
    for c, top in zip(Ct, tops):
        g = top - 1
        lead = c[g]
        first = [-c[g - 1 - k] / lead for k in range(g)]
        if not same:
            first += [0.0 / lead] * (D - g)
        firsts.append(first)
        subs.append(_companion_template(D, D if same else g))
    comps = np.array(subs)                    # the subdiagonal ones (first rows zero)
    comps[:, 0, :] = firsts
    ev = _eigvals(comps).tolist()
    for c, zs in zip(Ct, ev):
        for z in zs:
            re, im = z.real, z.imag
            if abs(im) <= IMAG_TOL * (1 + abs(re)) and (re != 0 or im != 0) \
                    and re > T_MIN - 1e-6 and re <= hi_t + 1e-6:
                cands.append((c, re))
    return cands


_COMP_TEMPLATE: dict = {}


def _companion_template(D: int, g: int) -> np.ndarray:
    """D x D zeros with ones at (i + 1, i) for i < g - 1 (the subdiagonal of a padded
    companion matrix of degree g), cached."""
    M = _COMP_TEMPLATE.get((D, g))
    if M is None:
        M = np.zeros((D, D))
        for i in range(min(g - 1, D - 1)):
            M[i + 1, i] = 1.0
        _COMP_TEMPLATE[(D, g)] = M
    return M


def _polish_lists(cands: list, hi_t: float) -> float:
    """:func:`_polish_min` (offset 0) on candidates ``[(row, root), ...]``."""
    best = math.inf
    while cands:
        r0 = min(t for _, t in cands)
        lim = r0 + POLISH_MARGIN * (1 + abs(r0))
        near = [ct for ct in cands if ct[1] <= lim]
        cands = [ct for ct in cands if not ct[1] <= lim]
        tt = _newton(np.array([c for c, _ in near]), np.array([t for _, t in near]))
        valid = [v for v in tt.tolist() if v > T_MIN and v <= hi_t]
        if valid:
            best = min(best, min(valid))
        if best < math.inf:
            break
    return best


def earliest_roots_each(C: np.ndarray, x0: float, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    r"""Per row r of ``C``: the smallest :math:`t = x - x_0` in :math:`(0, hi_r]` with
    :math:`t \ge lo_r` at which the row vanishes (``inf`` if none): :func:`earliest_root`
    (direction +1, no far-end deflation) for many rows with their own intervals at once."""
    m, n = C.shape
    out = np.full(m, math.inf)
    if m == 0 or n < 2:
        return out
    C = shift_rows(C, x0)
    i0 = _lead_index(C, SIGN_ZERO)
    for r in np.nonzero(i0)[0]:
        i0[r] = lead_zeros(C[r], SIGN_ZERO)
    keep = np.nonzero(i0 < n - 1)[0]
    C, i0 = C[keep], i0[keep]
    if i0.any():
        C = _drop_leading(C, i0)
    hi_t = hi[keep] * (1 + 1e-12) + 1e-14
    lo_t = lo[keep] - 1e-12
    B = (C * hi_t[:, None] ** _EXP[:n]) @ _bernstein_matrix(n)
    tol = 1e-14 * np.abs(B).max(axis=1)
    scr = np.all(B > tol[:, None], axis=1) | np.all(B < -tol[:, None], axis=1)
    if scr.all():
        return out
    live = np.nonzero(~scr)[0]
    got = _real_roots(C[live], 0.0, float(hi_t[live].max()), index=True)
    if got is None:
        return out
    Cr, t, ri = got
    tt = _newton(Cr, t)
    row = live[ri]
    ok = (tt > T_MIN) & (tt <= hi_t[row]) & (tt >= lo_t[row])
    best = np.full(len(keep), math.inf)
    np.minimum.at(best, row[ok], tt[ok])
    out[keep] = np.minimum(best, hi[keep])
    out[keep[~np.isfinite(best)]] = math.inf
    return out


def stack(polys) -> np.ndarray:
    """Rows of a batch from coefficient arrays of different lengths (zero-padded)."""
    n = max(len(p) for p in polys)
    out = np.zeros((len(polys), n))
    for r, p in enumerate(polys):
        out[r, :len(p)] = p
    return out
