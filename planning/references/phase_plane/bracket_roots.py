r"""The first real root of a few small polynomials without eigenvalues, where it is
certain: a Bernstein subdivision search, left to right, with a bracketed Newton polish.

:func:`.roots.earliest_root` wants the smallest root in :math:`(T_{MIN}, H]` of a few
rows (Taylor coefficients in the step t, degree <= 12).  Its general route takes the
eigenvalues of every row's companion matrix (all roots, ~15 us each plus ~40 us a
call) and polishes the smallest candidates by Newton steps.  Most of these rows have
one simple root, or none, before the others': here each row's Bernstein coefficients
on :math:`[0, H]` are subdivided (de Casteljau, at midpoints), left to right:

- an interval whose coefficients have one strict sign, all larger than ``EXCLUDE_REL``
  of the largest, holds no root (convex hull property);
- an interval whose coefficients' differences (the derivative's Bernstein
  coefficients) have one strict sign, above ``MONO_REL`` of the largest coefficient,
  with end values of opposite strict signs, holds exactly one root, simple, and no
  near-real complex pair either (the derivative of a polynomial with a pair
  :math:`r \pm i\varepsilon` changes sign next to r): the root is found by Newton steps
  kept inside the bracket (bisection where a step leaves it), to convergence;
- anything else is split, up to ``MAX_DEPTH`` levels.

Intervals starting at or beyond the best root found (over all rows) are not searched.
Where an interval before that root stays undecided at the last level (a multiple or
near-multiple root: a tangency, which the eigenvalue route counts as a real root when
its imaginary part is below IMAG_TOL; a root on a subdivision point; a root at the
current point) the answer is None and the caller takes the general route, so the
result is the general route's root wherever the two could differ: the same simple
root, polished to convergence instead of by two Newton steps (a few ulp apart).

Used by :func:`.roots.earliest_root` (:func:`first_root` for a few rows,
:func:`first_root_batch` for many: its first LEVELS halvings in one product), by
:func:`.roots.earliest_roots_each` (:func:`first_roots_each`, a lower bound per row) and
by :func:`.sign_roots.prepare` (:func:`all_roots`).  A root is polished in the bracket
of level >= LEVELS that holds it (:func:`_canonical`), from that bracket only: the small,
staged and one-call routes of the event search give the same root bit for bit
(tests/planning/test_phase_plane.py::test_event_search_paths_identical).

``EXCLUDE_REL`` is far above rounding (1e-14 is the screen of the whole interval): a
pair :math:`r \pm i\varepsilon` sitting at a subdivision point leaves the end
coefficient there at about :math:`\varepsilon^2` of the interval's scale, so an
interval is excluded only where such a pair would have
:math:`\varepsilon \gtrsim 3\cdot 10^{-4}` of the interval's width, far outside
IMAG_TOL (1e-6) for the widths searched (>= 2^-MAX_DEPTH of the step).
"""

from __future__ import annotations

import math

import numpy as np

from .polynomials import _EXPF, T_MIN

#: An interval is free of roots if all its Bernstein coefficients have one sign and are
#: larger than this (relative to the largest): see the module docstring.
EXCLUDE_REL = 1e-7
#: A bracket is certain (one simple root, no near-real pair) if the differences of the
#: Bernstein coefficients exceed this relative to the largest coefficient, with one sign,
#: and the end values too (rounding of the coefficients is ~1e-15 relative).
MONO_REL = 1e-10
#: Every threshold is at least this times sum_k |c_k| H^k, the size of the terms the
#: Bernstein coefficients are made of (their rounding is ~1e-15 of it).
FLOOR_REL = 1e-12
#: Subdivision levels (the narrowest interval is 2^-MAX_DEPTH of the step).
MAX_DEPTH = 8
#: A Newton step below this (relative) is the last: the root is at rounding level
#: (the step is rounding noise, a few ulp).
CONVERGED = 2e-15
#: Newton iterations in a bracket before giving up (the general route takes over).
MAX_ITER = 100


def _split(B):
    """Bernstein coefficients of the two halves (de Casteljau at the midpoint)."""
    L = [B[0]]
    R = [B[-1]]
    cur = B
    for _ in range(len(B) - 1):
        cur = [(u + v) * 0.5 for u, v in zip(cur, cur[1:])]
        L.append(cur[0])
        R.append(cur[-1])
    R.reverse()
    return L, R


def _classify(B, floor):
    """0: no root on the interval; 1: one simple root (certain); 2: undecided (``floor``:
    the rounding floor of the row's coefficients, see FLOOR_REL)."""
    mx = max(map(abs, B))
    if mx == 0.0:
        return 2
    tol = max(EXCLUDE_REL * mx, floor)
    b0 = B[0]
    if b0 > tol:
        if min(B) > tol:
            return 0
    elif b0 < -tol:
        if max(B) < -tol:
            return 0
    mt = max(MONO_REL * mx, floor)
    bn = B[-1]
    if not ((b0 > mt and bn < -mt) or (b0 < -mt and bn > mt)):
        return 2
    dif = [v - u for u, v in zip(B, B[1:])]
    if bn > b0:
        return 1 if min(dif) > mt else 2
    return 1 if max(dif) < -mt else 2


def _hval(top, rc, t):
    """Value at t of the row with top coefficient ``top`` and the others reversed."""
    f = top
    for v in rc:
        f = f * t + v
    return f


def _polish(c, lo, hi):
    """The root of row c (Taylor coefficients, ascending) in the bracket [lo, hi], where
    c is strictly monotone with end values of opposite signs: Newton steps from the
    regula falsi point, bisection where a step leaves the bracket, until the step is
    rounding noise; None if the end values do not have opposite signs or it does not
    converge.  A function of (c, lo, hi) alone: every route through the search that
    finds the same bracket gives the same root, bit for bit."""
    top = c[-1]
    rc = c[-2::-1]
    flo, fhi = _hval(top, rc, lo), _hval(top, rc, hi)
    if not ((flo > 0.0 and fhi < 0.0) or (flo < 0.0 and fhi > 0.0)):
        return None
    pos = flo > 0.0
    t = lo - flo * (hi - lo) / (fhi - flo)
    if not lo < t < hi:
        t = 0.5 * (lo + hi)
    for _ in range(MAX_ITER):
        f = top                               # value and derivative (Horner)
        g = 0.0
        for v in rc:
            g = g * t + f
            f = f * t + v
        if f == 0.0:
            return t
        if (f > 0.0) == pos:
            lo = t
        else:
            hi = t
        step = f / g if g != 0.0 else math.inf
        tn = t - step
        if abs(step) <= CONVERGED * abs(t):
            return tn if lo <= tn <= hi else t
        if not lo < tn < hi:
            tn = 0.5 * (lo + hi)
            if tn == lo or tn == hi or tn == t:
                return t                      # the bracket is down to adjacent floats
        t = tn
    return None


def _beyond(c, a, t, floor):
    """In a bracket [a, b] where row c is monotone with one root, and a < t < b: the
    root lies clearly beyond t (c(t) has the sign of c(a), both above 1e3 floor: no
    rounding can reverse that, so the answer does not depend on which other rows set
    t)."""
    top = c[-1]
    rc = c[-2::-1]
    fa, ft = _hval(top, rc, a), _hval(top, rc, t)
    lim = 1e3 * floor
    return (fa > lim and ft > lim) or (fa < -lim and ft < -lim)


def _canonical(c, k, lev, H):
    """The bracket (k, lev) of a root (row c monotone on it, one sign change), narrowed
    to level LEVELS by the signs of c at the midpoints (Horner, at the same points on
    every route) where it is wider: the bracket the polish starts from, and so its result,
    is the same whether the search decided the row at level 0 or at LEVELS (the large
    batches start there).  ``(t, -1)`` where c vanishes exactly at a midpoint t."""
    if lev >= LEVELS:
        return k, lev
    top = c[-1]
    rc = c[-2::-1]
    pos = _hval(top, rc, k * (H * 2.0 ** -lev)) > 0.0
    while lev < LEVELS:
        lev += 1
        m = (2 * k + 1) * (H * 2.0 ** -lev)
        fm = _hval(top, rc, m)
        if fm == 0.0:
            return m, -1
        k = 2 * k + 1 if (fm > 0.0) == pos else 2 * k
    return k, lev


def _row_first(c, stack, H, floor, best, lo=-math.inf):
    """Search of one row over the intervals ``stack`` ([(k, level, Bernstein
    coefficients)]: the interval [k, k + 1] H / 2^level, the leftmost last), left to
    right: ``(first root >= lo or inf, start of an undecided interval or inf)``, the
    search stopping at the first of the two and at intervals starting at or beyond
    ``best``; intervals ending before ``lo`` are passed over."""
    while stack:
        k, lev, bb = stack.pop()
        w = H * 2.0 ** -lev
        a = k * w
        if a >= best:
            break                              # left to right: the rest lie beyond
        if (k + 1) * w < lo:
            continue
        kind = _classify(bb, floor)
        if kind == 0:
            continue
        if kind == 1:
            if best < (k + 1) * w and _beyond(c, a, best, floor):
                return math.inf, math.inf      # its root lies beyond best: not needed
            k, lev = _canonical(c, k, lev, H)
            if lev < 0:
                r = k                          # a root exactly on a subdivision point
            else:
                w = H * 2.0 ** -lev
                r = _polish(c, k * w, (k + 1) * w)
            if r is None or r <= 1e3 * T_MIN:
                return math.inf, a
            if r < lo:
                continue                       # the bracket's one root lies before lo
            return r, math.inf                 # the row's first root
        if lev >= MAX_DEPTH:
            return math.inf, a
        L, R = _split(bb)
        stack.append((2 * k + 1, lev + 1, R))
        stack.append((2 * k, lev + 1, L))
    return math.inf, math.inf


def first_root(rows, B, H):
    """The smallest root in (T_MIN, H] of the rows (lists of ascending Taylor
    coefficients in t) given their Bernstein coefficients ``B`` on [0, H]; ``inf`` if
    none; None where an interval starting before it is undecided (see the module
    docstring; the answer does not depend on the order of the rows)."""
    best = amb = math.inf
    for c, b in zip(rows, B):
        floor = 0.0
        p = 1.0
        for v in c:
            floor += abs(v) * p
            p *= H
        r, u = _row_first(c, [(0, 0, b)], H, floor * FLOOR_REL, best)
        best, amb = min(best, r), min(amb, u)
    return None if amb < best else best


def first_roots_each(rows, B, H, lo):
    """Per row: its smallest root in [lo_r, H_r] (and in (T_MIN, H_r]), given its
    Bernstein coefficients on [0, H_r] (lists), ``inf`` if none; None if any row is
    undecided there."""
    out = []
    for c, b, h, low in zip(rows, B, H, lo):
        floor = 0.0
        p = 1.0
        for v in c:
            floor += abs(v) * p
            p *= h
        r, u = _row_first(c, [(0, 0, b)], h, floor * FLOOR_REL, math.inf, low)
        if u < r:
            return None
        out.append(r)
    return out


def all_roots(c, b, H):
    """Every root of row c in (0, H] (ascending), given its Bernstein coefficients ``b``
    on [0, H]; None where an interval stays undecided (or a root lies at the point)."""
    floor = 0.0
    p = 1.0
    for v in c:
        floor += abs(v) * p
        p *= H
    floor *= FLOOR_REL
    out = []
    stack = [(0, 0, b)]
    while stack:
        k, lev, bb = stack.pop()
        kind = _classify(bb, floor)
        if kind == 0:
            continue
        if kind == 2:
            if lev >= MAX_DEPTH:
                return None
            L, R = _split(bb)
            stack.append((2 * k + 1, lev + 1, R))
            stack.append((2 * k, lev + 1, L))
            continue
        w = H * 2.0 ** -lev
        r = _polish(c, k * w, (k + 1) * w)
        if r is None or r <= 1e3 * T_MIN:
            return None
        out.append(r)
    return out


#: Levels of the first subdivision of a large batch, all rows at once (one product).
LEVELS = 3
_SPLIT_W: dict = {}


def _split_matrix(n: int) -> np.ndarray:
    """(n, 2^LEVELS n): Bernstein coefficients on [0, H] to those on the 2^LEVELS equal
    subintervals, side by side (the de Casteljau halvings as one linear map, cached)."""
    W = _SPLIT_W.get(n)
    if W is None:
        W = np.zeros((n, (2 ** LEVELS) * n))
        for k in range(n):
            parts = [[1.0 if q == k else 0.0 for q in range(n)]]
            for _ in range(LEVELS):
                parts = [h for P in parts for h in _split(P)]
            W[k] = np.concatenate(parts)
        _SPLIT_W[n] = W
    return W


def first_root_batch(C: np.ndarray, B: np.ndarray, H: float):
    """:func:`first_root` for a batch (array ``C`` of Taylor rows, ``B`` their Bernstein
    coefficients on [0, H]): the first LEVELS halvings of every row in one product, the
    intervals without roots excluded at once (a row without any interval left has no
    root); the other rows in the order of their first interval that may hold a root,
    each searched as in :func:`first_root` from there (the same brackets, narrowed to
    that level, so the same roots bit for bit), until that interval starts beyond the
    best root found."""
    m, n = C.shape
    K = 2 ** LEVELS
    S = (B @ _split_matrix(n)).reshape(m, K, n)
    floor = FLOOR_REL * (np.abs(C) @ (H ** _EXPF[:n]))
    tol = np.maximum(EXCLUDE_REL * np.abs(S).max(axis=2), floor[:, None])
    excl = (S.min(axis=2) > tol) | (S.max(axis=2) < -tol)
    first = np.where(excl.all(axis=1), K, excl.argmin(axis=1))
    w = H * 2.0 ** -LEVELS
    best = amb = math.inf
    fl = floor.tolist()
    for r in np.argsort(first, kind="stable").tolist():
        j = int(first[r])
        if j == K or j * w >= best:
            break
        # (from the intervals of level LEVELS: the brackets first_root polishes in)
        Sr = S[r].tolist()
        ex = excl[r].tolist()
        stack = [(q, LEVELS, Sr[q]) for q in range(K - 1, j - 1, -1) if not ex[q]]
        t, u = _row_first(C[r].tolist(), stack, H, fl[r], best)
        best, amb = min(best, t), min(amb, u)
    return None if amb < best else best
