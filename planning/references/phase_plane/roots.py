r"""Event search of the phase-plane solver: the first real root of many polynomials.

:func:`earliest_root` shifts a batch of polynomials (rows of ascending coefficients in
the piece-local variable, see :mod:`.polynomials`) to the current point, removes exact
leading zeros, screens out rows that provably have no root on the search interval
(Bernstein bounds), and takes the companion-matrix eigenvalues of the rest in one
batched call (in stages for large batches; plain floats for small ones), polished by
Newton steps; :func:`earliest_roots_each` does it per row.
"""

from __future__ import annotations

import math

import numpy as np
from numpy._core._multiarray_umath import c_einsum
from numpy.linalg import _umath_linalg

from .bracket_roots import first_root as _bracket_first
from .bracket_roots import first_root_batch as _bracket_batch
from .bracket_roots import first_roots_each as _bracket_each
from .polynomials import _EXP, _EXPF, IMAG_TOL, SIGN_ZERO, T_MIN, lead_zeros, shift_rows


def _lead_index(C: np.ndarray, tol: float) -> np.ndarray:
    A_ = np.abs(C)
    mx = A_.max(axis=1)
    idx = (A_ > tol * mx[:, None]).argmax(axis=1)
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
    dC = Cr[:, 1:] * _EXPF[1:tp]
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
            f = c_einsum("ij,ij->i", Cr, pw).tolist()
            g = c_einsum("ij,ij->i", dC, pw[:, :tp - 1]).tolist()
            new = []
            for tk, fk, gk in zip(tl, f, g):
                step = fk / gk if gk != 0 else 0.0
                new.append(tk - (step if abs(step) <= 1e-3 * (1 + abs(tk)) else 0.0))
            tl = new
        return np.array(tl)
    for _ in range(steps):
        pw = np.vander(t, tp, increasing=True)
        f = c_einsum("ij,ij->i", Cr, pw)
        g = c_einsum("ij,ij->i", dC, pw[:, :tp - 1])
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
    top = C.shape[1] - sig[:, ::-1].argmax(axis=1)
    keep = top >= 2
    if not keep.any():
        return None
    kept = keep.nonzero()[0]
    if kept.size < C.shape[0]:
        C, top = C[keep], top[keep]
    n = max(int(top.max()), width)           # width: that of a larger batch (same padding)
    Ct = C[:, :n]
    m, D = Ct.shape[0], n - 1
    deg = top - 1
    if D == 1:
        r = (-Ct[:, 0] / Ct[:, 1])[:, None].astype(complex)
    elif deg.min() == D:                      # one degree: the plain companion matrices
        comp = np.empty((m, D, D))
        comp[...] = _subdiagonal(D)           # (np.broadcast_to(...).copy(): ~8 us more)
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
    rows, cols = ok.nonzero()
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
        return _first_root_small(C.tolist(), C.shape[1], hi_t, _bernstein(C, hi_t))
    if off != 0.0:
        got = _real_roots(C, off, hi_t)
        return math.inf if got is None else _polish_min([got], off, hi_t)
    # the bracket search first, on the full rows (as the plain-float route has them)
    r = _bracket_batch(C, _bernstein_np(C, hi_t), hi_t)
    if r is not None:                         # certain (see bracket_roots)
        return r
    A_ = np.abs(C)
    sig = A_ > 1e-14 * A_.max(axis=1, keepdims=True)
    n = int((C.shape[1] - sig[:, ::-1].argmax(axis=1)).max())
    C = C[:, :n]                              # the width one call would use (padding D)
    done = np.zeros(m, bool)
    cands = []
    sure = math.inf                           # roots certain by the bracket search
    for frac in STAGES:
        h = hi_t * frac
        live = ~done
        if frac < 1.0:
            live &= ~_no_root_screen(C, h)
        idx = live.nonzero()[0]
        if idx.size:
            if idx.size <= STAGE_ROWS:
                Ci = C[idx]
                r = _bracket_first(Ci.tolist(), _bernstein(Ci, hi_t), hi_t)
                if r is None:
                    cands += _cands_small(Ci.tolist(), hi_t, width=n)
                else:
                    sure = min(sure, r)
            else:
                got = _real_roots(C[idx], 0.0, hi_t, width=n)
                if got is not None:
                    cands += list(zip(got[0].tolist(), got[1].tolist()))
            done[idx] = True
        if cands or sure < math.inf:
            best = min(_polish_lists(list(cands), hi_t), sure)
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


def _bernstein_np(C: np.ndarray, span: float) -> np.ndarray:
    """Bernstein coefficients of the rows of ``C`` on [0, span]."""
    return (C * span ** _EXPF[:C.shape[1]]) @ _bernstein_matrix(C.shape[1])


def _bernstein(C: np.ndarray, span: float) -> list:
    """Bernstein coefficients of the rows of ``C`` on [0, span], as lists."""
    return _bernstein_np(C, span).tolist()


def _no_root_screen(C: np.ndarray, span: float) -> np.ndarray:
    r"""Rows with provably no root on :math:`t \in [0, span]`: every Bernstein coefficient
    on that interval has the same strict sign (exact and conservative; the convex hull
    property of the Bernstein form)."""
    n = C.shape[1]
    B = (C * span ** _EXPF[:n]) @ _bernstein_matrix(n)
    mn, mx = B.min(axis=1), B.max(axis=1)
    tol = 1e-14 * np.maximum(mx, -mn)        # = 1e-14 max|B|
    return (mn > tol) | (mx < -tol)


def _deflate_far(C: np.ndarray, xe: float, small: bool = False) -> np.ndarray:
    """Divide out the zeros of every row at the far end xe of the search (in x).

    Done in the original coordinates, where the zeros at a piece end are exact (x = 0)
    or one unit shift away (x = 1): dividing out the root at the current point first
    would perturb a multiple root at the far end into spurious nearby roots."""
    return _deflate_far_sel(C, xe, small)[0]


def _deflate_far_sel(C: np.ndarray, xe: float, small: bool = False):
    """:func:`_deflate_far` and the mask of the rows it keeps (None: all)."""
    F = C if xe == 0.0 else shift_rows(C, xe)
    if small:                                 # the test below in plain floats
        if all(abs(r[0]) > SIGN_ZERO * max(map(abs, r)) for r in F.tolist()):
            return C, None
    A_ = np.abs(F)
    mx = A_.max(axis=1)
    if (A_[:, 0] > SIGN_ZERO * mx).all():   # no row vanishes at xe (j = 0 everywhere)
        return C, None
    j = _lead_index(F, SIGN_ZERO)
    if not j.any():
        return C, None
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
    sel = j < n - 1                           # rows that keep a non-constant factor
    return out[sel], sel


def _drop_leading(C: np.ndarray, i0: np.ndarray) -> np.ndarray:
    """Row r of ``C`` shifted left by ``i0[r]`` columns (zeros come in on the right)."""
    m, n = C.shape
    Z = np.zeros((m, 2 * n))
    Z[:, :n] = C
    return Z[np.arange(m)[:, None], _EXP[None, :n] + i0[:, None]]


def earliest_root(C: np.ndarray, x0: float, d: int, span: float,
                  deflate_far: bool = True, local: bool = False, nonzero=None) -> float:
    r"""Smallest :math:`t \in (0, span]`, :math:`t = d (x - x_0)`, at which some row of the
    batch ``C`` (shape ``(m, n)``) vanishes; ``inf`` if none.

    With ``deflate_far`` the zeros at the far end :math:`x_0 + d\,span` (a piece end) are
    divided out first (:func:`_deflate_far`): they are not events.  Rows are then shifted
    to :math:`x_0` (and reflected for ``d < 0``), exact zeros at the current point
    (leading zero coefficients) are divided out, rows without a root on the interval are
    screened out (:func:`_no_root_screen`), the rest go to the batched eigenvalues.
    With ``local`` the rows are given as Taylor coefficients about :math:`x_0` already.
    ``nonzero`` (a boolean per row, or None) marks rows known not to vanish at
    :math:`x_0` (their value there is no cancellation, see :func:`.arcs.free_event_nonzero`):
    their small leading coefficients are not divided out as zeros at the point.
    """
    if span <= 0.0 or C.shape[0] == 0 or C.shape[1] < 2:
        return math.inf
    small = C.shape[0] * C.shape[1] <= SMALL_BATCH
    if deflate_far:
        xe = x0 + d * span
        xr = round(xe)                        # a piece end: -1, 0 or 1, exactly
        xe = float(xr) if abs(xe - xr) <= 1e-15 else xe
        C, sel = _deflate_far_sel(C, xe - x0 if local else xe, small)
        if nonzero is not None and sel is not None:
            nonzero = nonzero[sel]
        if C.shape[0] == 0:
            return math.inf
    n = C.shape[1]
    if not local:
        C = shift_rows(C, x0)
    if small:
        return _earliest_small(C.tolist(), n, d, span,
                               None if nonzero is None else nonzero.tolist())
    if d < 0:
        C = C * (-1.0) ** _EXPF[:n]
    i0 = _lead_index(C, SIGN_ZERO)
    for r in i0.nonzero()[0]:                 # small, but not a zero at the point
        i0[r] = 0 if nonzero is not None and nonzero[r] else lead_zeros(C[r], SIGN_ZERO)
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


def _earliest_small(rows: list, n: int, d: int, span: float, nonzero=None) -> float:
    """:func:`earliest_root` after the shift, for a small batch given as lists: the same
    arithmetic in plain floats (matrix products, the eigenvalues and Newton's sums stay
    numpy calls on the same arrays), so the same result."""
    if d < 0:                                 # reflection: times (-1)^k
        rows = [[v if k % 2 == 0 else -v for k, v in enumerate(r)] for r in rows]
    out = []
    for k, r in enumerate(rows):              # divide out the zeros at the current point
        i0 = _lead_order(r, n, nonzero is not None and nonzero[k])
        if i0 is not None:
            out.append(r[i0:] + [0.0] * i0 if i0 else r)
    if not out:
        return math.inf
    hi_t = span * (1 + 1e-12) + 1e-14
    B = ((np.array(out) * hi_t ** _EXPF[:n]) @ _bernstein_matrix(n)).tolist()
    live, liveB = [], []
    for r, b in zip(out, B):                  # the Bernstein screen (_no_root_screen)
        mn, mx = min(b), max(b)
        tol = 1e-14 * max(mx, -mn)
        if not (mn > tol or mx < -tol):
            live.append(r)
            liveB.append(b)
    if not live:
        return math.inf
    if len(live) > STAGE_ROWS:
        best = _first_root_batch(np.array(live), 0.0, hi_t)
    else:
        best = _first_root_small(live, n, hi_t, liveB)
    return min(best, span) if best < math.inf else math.inf


def _first_root_small(rows: list, n: int, hi_t: float, B=None) -> float:
    """:func:`_real_roots` and :func:`_polish_min` (offset 0) on a few rows, as lists;
    first the bracket search of :mod:`.bracket_roots` where their Bernstein coefficients
    on [0, hi_t] ``B`` are given (its root where it is certain)."""
    if B is not None:
        r = _bracket_first(rows, B, hi_t)
        if r is not None:
            return r
    return _polish_lists(_cands_small(rows, hi_t), hi_t)


def _cands_small(rows: list, hi_t: float, width: int = 0, index: bool = False) -> list:
    """:func:`_real_roots` (offset 0) on a few rows given as lists: ``[(row, root), ...]``
    (``width``: the row width of the batch the rows belong to, as there; with ``index``
    ``[(row, root, index of the row in rows), ...]``)."""
    kept, tops, ks = [], [], []
    for k, r in enumerate(rows):
        thr = 1e-14 * max(map(abs, r))
        top = len(r)
        for j in range(len(r) - 1, -1, -1):
            if abs(r[j]) > thr:
                top = j + 1
                break
        if top >= 2:
            kept.append(r)
            tops.append(top)
            ks.append(k)
    if not kept:
        return []
    n_ = max(max(tops), width)
    D = n_ - 1
    Ct = [r[:n_] for r in kept]
    cands = []
    if D == 1:
        for c, k in zip(Ct, ks):
            re = -c[0] / c[1]
            if (re != 0) and re > T_MIN - 1e-6 and re <= hi_t + 1e-6:
                cands.append((c, re, k) if index else (c, re))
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
    for c, zs, k in zip(Ct, ev, ks):
        for z in zs:
            re, im = z.real, z.imag
            if abs(im) <= IMAG_TOL * (1 + abs(re)) and (re != 0 or im != 0) \
                    and re > T_MIN - 1e-6 and re <= hi_t + 1e-6:
                cands.append((c, re, k) if index else (c, re))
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


def earliest_roots_each(C: np.ndarray, x0: float, lo: np.ndarray, hi: np.ndarray,
                        nonzero=None) -> np.ndarray:
    r"""Per row r of ``C``: the smallest :math:`t = x - x_0` in :math:`(0, hi_r]` with
    :math:`t \ge lo_r` at which the row vanishes (``inf`` if none): :func:`earliest_root`
    (direction +1, no far-end deflation) for many rows with their own intervals at once
    (``nonzero`` as there)."""
    m, n = C.shape
    out = np.full(m, math.inf)
    if m == 0 or n < 2:
        return out
    C = shift_rows(C, x0)
    if m <= STAGE_ROWS:                       # a few rows: the plain-float route
        return _roots_each_small(C.tolist(), n, lo.tolist(), hi.tolist(),
                                 None if nonzero is None else list(nonzero))
    i0 = _lead_index(C, SIGN_ZERO)
    for r in i0.nonzero()[0]:
        i0[r] = 0 if nonzero is not None and nonzero[r] else lead_zeros(C[r], SIGN_ZERO)
    keep = (i0 < n - 1).nonzero()[0]
    C, i0 = C[keep], i0[keep]
    if i0.any():
        C = _drop_leading(C, i0)
    hi_t = hi[keep] * (1 + 1e-12) + 1e-14
    lo_t = lo[keep] - 1e-12
    B = (C * hi_t[:, None] ** _EXPF[:n]) @ _bernstein_matrix(n)
    tol = 1e-14 * np.abs(B).max(axis=1)
    scr = np.all(B > tol[:, None], axis=1) | np.all(B < -tol[:, None], axis=1)
    if scr.all():
        return out
    live = (~scr).nonzero()[0]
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


def _lead_order(r: list, n: int, nonzero: bool):
    """The order of the zero of row ``r`` (n coefficients, plain floats) at the current
    point (its leading coefficients below SIGN_ZERO of the largest, confirmed by
    :func:`lead_zeros` unless the row is known ``nonzero`` there), or None when no factor
    of degree >= 1 is left (an all-zero row included)."""
    mx = max(map(abs, r))
    if mx == 0.0:
        return None
    t = SIGN_ZERO * mx
    if abs(r[0]) > t:                          # (the common case: no zero at the point)
        return None if n <= 1 else 0
    ac = [abs(v) for v in r]
    i0 = 0
    while not ac[i0] > t:
        i0 += 1
    if i0:
        i0 = 0 if nonzero else lead_zeros(r, SIGN_ZERO)
    return None if i0 >= n - 1 else i0


def _roots_each_small(rows: list, n: int, lo: list, hi: list, nonzero=None) -> np.ndarray:
    """:func:`earliest_roots_each` after the shift for a few rows given as lists: the
    Bernstein screen in plain floats, then the bracket search of :mod:`.bracket_roots`
    (each row's first root at or beyond its lower bound, where certain) or else the same
    eigenvalues and Newton steps as the batched route."""
    out = [math.inf] * len(rows)
    kr, kc, khi, klo = [], [], [], []
    for k, r in enumerate(rows):              # divide out the zeros at the current point
        i0 = _lead_order(r, n, nonzero is not None and nonzero[k])
        if i0 is None:
            continue
        kr.append(k)
        kc.append(r[i0:] + [0.0] * i0 if i0 else r)
        khi.append(hi[k] * (1 + 1e-12) + 1e-14)
        klo.append(lo[k] - 1e-12)
    if not kc:
        return np.array(out)
    B = ((np.array(kc) * np.array(khi)[:, None] ** _EXPF[:n]) @ _bernstein_matrix(n)).tolist()
    live = []
    for q, b in enumerate(B):                 # the Bernstein screen, per row's interval
        tol = 1e-14 * max(map(abs, b))
        if not (all(v > tol for v in b) or all(v < -tol for v in b)):
            live.append(q)
    if not live:
        return np.array(out)
    got = _bracket_each([kc[q] for q in live], [B[q] for q in live], [khi[q] for q in live],
                        [klo[q] for q in live])
    if got is not None:                       # certain (see bracket_roots)
        for q, v in zip(live, got):
            if v < math.inf:
                out[kr[q]] = min(v, hi[kr[q]])
        return np.array(out)
    cands = _cands_small([kc[q] for q in live], max(khi[q] for q in live), index=True)
    if not cands:
        return np.array(out)
    tt = _newton(np.array([c for c, _, _ in cands]), np.array([t for _, t, _ in cands]))
    best = [math.inf] * len(kc)
    for (_, _, li), v in zip(cands, tt.tolist()):
        q = live[li]
        if v > T_MIN and v <= khi[q] and v >= klo[q] and v < best[q]:
            best[q] = v
    for q, k in enumerate(kr):
        if best[q] < math.inf:
            out[k] = min(best[q], hi[k])
    return np.array(out)
