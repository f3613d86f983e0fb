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

``EXCLUDE_REL`` is far above rounding (1e-14 is the screen of the whole interval): a
pair :math:`r \pm i\varepsilon` sitting at a subdivision point leaves the end
coefficient there at about :math:`\varepsilon^2` of the interval's scale, so an
interval is excluded only where such a pair would have
:math:`\varepsilon \gtrsim 3\cdot 10^{-4}` of the interval's width, far outside
IMAG_TOL (1e-6) for the widths searched (>= 2^-MAX_DEPTH of the step).
"""

from __future__ import annotations

import math

from .polynomials import T_MIN

#: An interval is free of roots if all its Bernstein coefficients have one sign and are
#: larger than this (relative to the largest): see the module docstring.
EXCLUDE_REL = 1e-7
#: A bracket is certain (one simple root, no near-real pair) if the differences of the
#: Bernstein coefficients exceed this relative to the largest coefficient, with one sign,
#: and the end values too (rounding of the coefficients is ~1e-15 relative).
MONO_REL = 1e-10
#: Subdivision levels (the narrowest interval is 2^-MAX_DEPTH of the step).
MAX_DEPTH = 8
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


def _classify(B):
    """0: no root on the interval; 1: one simple root (certain); 2: undecided."""
    mx = max(map(abs, B))
    if mx == 0.0:
        return 2
    tol = EXCLUDE_REL * mx
    b0 = B[0]
    if b0 > tol:
        if min(B) > tol:
            return 0
    elif b0 < -tol:
        if max(B) < -tol:
            return 0
    mt = MONO_REL * mx
    bn = B[-1]
    if not ((b0 > mt and bn < -mt) or (b0 < -mt and bn > mt)):
        return 2
    dif = [v - u for u, v in zip(B, B[1:])]
    if bn > b0:
        return 1 if min(dif) > mt else 2
    return 1 if max(dif) < -mt else 2


def _polish(c, lo, hi, flo, fhi):
    """The root of row c (Taylor coefficients, ascending) in the bracket [lo, hi], where
    c is strictly monotone and c(lo) has the sign of ``flo`` (``flo``, ``fhi``: the end
    values, for the first point, by regula falsi): Newton steps, bisection
    where a step leaves the bracket, until the step is below the last bits; None if it
    does not converge."""
    rc = c[::-1]
    dc = [k * v for k, v in enumerate(c)][:0:-1]
    pos = flo > 0
    t = 0.5 * (lo + hi) if fhi == flo else lo - flo * (hi - lo) / (fhi - flo)
    if not lo < t < hi:
        t = 0.5 * (lo + hi)
    for _ in range(MAX_ITER):
        f = 0.0
        for v in rc:
            f = f * t + v
        g = 0.0
        for v in dc:
            g = g * t + v
        if f == 0.0:
            return t
        if (f > 0.0) == pos:
            lo = t
        else:
            hi = t
        step = f / g if g != 0.0 else math.inf
        tn = t - step
        if abs(step) <= 4e-16 * abs(t):
            return tn if lo <= tn <= hi else t
        if not lo < tn < hi:
            tn = 0.5 * (lo + hi)
            if tn == lo or tn == hi:
                return t
        t = tn
    return None


def first_root(rows, B, H):
    """The smallest root in (T_MIN, H] of the rows (lists of ascending Taylor
    coefficients in t) given their Bernstein coefficients ``B`` on [0, H]; ``inf`` if
    none; None where the subdivision leaves it undecided (see the module docstring)."""
    best = math.inf
    for c, b in zip(rows, B):
        stack = [(0.0, H, b, 0)]
        while stack:
            a, w, bb, depth = stack.pop()
            if a >= best:
                break                          # left to right: the rest lie beyond
            kind = _classify(bb)
            if kind == 0:
                continue
            if kind == 1:
                r = _polish(c, a, min(a + w, H), bb[0], bb[-1])
                if r is None or r <= 1e3 * T_MIN:
                    return None
                if r < best:
                    best = r
                break                          # the row's first root
            if depth >= MAX_DEPTH:
                return None
            L, R = _split(bb)
            h = 0.5 * w
            stack.append((a + h, h, R, depth + 1))
            stack.append((a, h, L, depth + 1))
    return best
