r"""Sign changes of a piece's side-sign rows, found once per piece (path-only work), and
the backward pass's search across them.

The backward pass follows a member of the maximum velocity curve until an event; one
kind of event is a sign change of a moving joint's :math:`q_j'` or of a pair's cross
term :math:`q_i'' q_j' - q_j'' q_i'` (the rows of ``Piece.sign_batch``): there the
candidate set's signs change.  These rows depend on the path only, so their real roots
on the pieces are computed once per pass (:func:`prepare`: one batched eigenvalue call
for all pieces, Newton-polished on the rows themselves) and looked up at every event
(:func:`next_sign_change`), instead of being searched again with the state-dependent
rows at every event (on 7-DoF paths 28 of the 69 rows of each search).

Sign changes are half of the backward pass's events on 7-DoF paths (9 of 19 on a random
cubic, 23 of 40 on a 5-waypoint spline), and most of them leave the followed member as
it is (another joint's q', another pair's cross term: CARRY_GAP).  There the member is
carried on without a new decision (passes.Solver.run), and :func:`_member_search`
searches only the event rows that changed with the signs: the others had no root
before the bound the previous search found.

Zeros at the coordinate origin that are exact in the coefficients (stops and rest
points, made exact by ``Piece._exact_stop``) are divided out before the eigenvalues, so
that a multiple zero there is not split by rounding into nearby spurious roots; the
lookup ignores roots at the current point (within ``AT_POINT`` in x) and, like the
batched search's far-end deflation, roots at the far end of the search (within
``AT_END``).
"""

from __future__ import annotations

import math

import numpy as np

from .bracket_roots import all_roots
from .polynomials import _EXPF
from .roots import STAGE_ROWS, _bernstein_matrix, _cands_small, _newton, _real_roots, earliest_root

#: A root within this (in x, pieces have unit length) of the current point is the point
#: itself (the batched search divides such a zero out as a leading Taylor zero).
AT_POINT = 1e-12
#: A root within this of the far end of the search is a zero at the end (not an event;
#: the batched search deflates rows vanishing there to SIGN_ZERO = 1e-11 relative).
AT_END = 1e-11
#: The backward pass carries the followed member c of the maximum velocity curve across a
#: sign change of a row it does not depend on (another joint's q' or another pair's cross
#: term) without deciding again, where no other event row vanishes within this (relative)
#: of that point: every other candidate is continuous there (s_m q_m' = |q_m'| is) or has a
#: pole (b -> +inf), and the acceleration-event rows of c do not depend on the signs, so c
#: stays the lowest admissible curve (half of the backward events on 7-DoF paths).
CARRY_GAP = 1e-9
#: A row vanishes at a found root if its value there is below this of its terms' size.
HIT_REL = 1e-8
#: Roots of different rows closer than this are one event point (the rows changing sign
#: there are reported together).
SAME_POINT = 1e-12


def prepare(pcs) -> None:
    """The real roots of the sign rows of every piece of ``pcs`` on that piece, sorted,
    with the row of each, into ``pc.cache["sign_roots"]``: one batched eigenvalue call
    for all pieces (:func:`.roots._real_roots`, or its plain-float form for a few rows),
    each row reflected for the side x < 0 of its piece's origin, after the exact zeros
    at the origin are divided out; Newton-polished on the rows themselves.  First the
    bracket search of :mod:`.bracket_roots` on each row and side (every root simple and
    isolated: polished to convergence); the eigenvalues where it leaves a row
    undecided."""
    todo = [pc for pc in pcs if "sign_roots" not in pc.cache]
    rows, tags, found = [], [], {id(pc): ([], []) for pc in todo}
    for pc in todo:
        C = pc.sign_batch
        if C.shape[0] == 0 or C.shape[1] < 2:
            continue
        for r, row in enumerate(C.tolist()):
            lo = 0
            while lo < len(row) and row[lo] == 0.0:   # exact zeros at the origin
                lo += 1
            if lo >= len(row) - 1:
                continue
            if lo and pc.x_lo < 0.0 < pc.x_hi:        # (an interior origin: a root)
                found[id(pc)][0].append(0.0)
                found[id(pc)][1].append(r)
            c = row[lo:]
            for side, lim in ((1.0, pc.x_hi), (-1.0, -pc.x_lo)):
                if lim > 0.0:
                    rows.append(c if side > 0 else
                                [v if k % 2 == 0 else -v for k, v in enumerate(c)])
                    tags.append((pc, r, side))
    if rows:
        n = max(len(c) for c in rows)
        rows = [c + [0.0] * (n - len(c)) for c in rows]
        hi = max(max(pc.x_hi, -pc.x_lo) for pc in todo)
        got = _bracketed(rows, tags, n)
        if got is not None:                   # every row decided by the bracket search
            for q, xs in enumerate(got):
                pc, r, side = tags[q]
                for v in xs:
                    x = side * v
                    if pc.x_lo <= x <= pc.x_hi:
                        found[id(pc)][0].append(x)
                        found[id(pc)][1].append(r)
            rows = ()
    if rows:
        if len(rows) <= STAGE_ROWS:           # a few rows: the plain-float route
            got = _cands_small(rows, hi, index=True)
            if got:
                Cr = np.array([g[0] for g in got])
                t0 = np.array([g[1] for g in got])
                ri = [g[2] for g in got]
        else:
            got = _real_roots(np.array(rows), 0.0, hi, index=True)
            if got is not None:
                Cr, t0, ri = got[0], got[1], got[2].tolist()
        if got:
            for q, v in zip(ri, _newton(Cr, t0, steps=3).tolist()):
                pc, r, side = tags[q]
                x = side * v
                if pc.x_lo <= x <= pc.x_hi:
                    found[id(pc)][0].append(x)
                    found[id(pc)][1].append(r)
    for pc in todo:
        xs, rs = found[id(pc)]
        order = sorted(range(len(xs)), key=xs.__getitem__)
        pc.cache["sign_roots"] = ([xs[q] for q in order], [rs[q] for q in order])


def _bracketed(rows, tags, n):
    """All roots of each row on its side of its piece, (0, extent], by the bracket search
    of :mod:`.bracket_roots` (simple roots, polished to convergence), or None if some row
    is undecided there (a multiple root, a root at an end): then the eigenvalue route."""
    lims = [pc.x_hi if side > 0 else -pc.x_lo for pc, _, side in tags]
    B = ((np.array(rows) * np.array(lims)[:, None] ** _EXPF[:n])
         @ _bernstein_matrix(n)).tolist()
    out = []
    for c, b, lim in zip(rows, B, lims):
        got = all_roots(c, b, lim)
        if got is None:
            return None
        out.append(got)
    return out


def sign_roots(pc):
    """The sorted sign-row roots of the piece and the row of each (see :func:`prepare`)."""
    got = pc.cache.get("sign_roots")
    if got is None:
        prepare([pc])
        got = pc.cache["sign_roots"]
    return got


def next_sign_change(pc, x0: float, d: int, span: float, far: bool = True):
    r"""The smallest :math:`t \in (AT\_POINT, span]`, :math:`t = d (x - x_0)`, at which a
    sign row of the piece vanishes, and the rows vanishing there: ``(t, rows)``, or
    ``(inf, ())``.  With ``far`` roots within AT_END of the far end are no events."""
    xs, rs = sign_roots(pc)
    lim = span - AT_END if far else span * (1 + 1e-12) + 1e-14
    best = math.inf
    for v in xs:
        t = d * (v - x0)
        if AT_POINT < t <= lim and t < best:
            best = t
    if best == math.inf:
        return best, ()
    rows = tuple(r for v, r in zip(xs, rs) if abs(d * (v - x0) - best) <= SAME_POINT)
    return min(best, span), rows


def _vanishing(C, xr):
    """Keys (bytes) of the rows of ``C`` (piece coordinates) that vanish at xr to HIT_REL
    of their terms' size (the rows whose root the search found there)."""
    if not math.isfinite(xr):
        return frozenset()
    pw = xr ** _EXPF[:C.shape[1]]
    v = np.abs(C @ pw) <= HIT_REL * (np.abs(C) @ np.abs(pw))
    return frozenset(C[q].tobytes() for q in v.nonzero()[0].tolist())


def _member_search(C, x, d, span, ts, bound):
    """The first root (step from x) of the event rows ``C`` of a member of the maximum
    velocity curve followed in the backward pass, and what is known after it,
    ``(C, xb, hit)``: no row of the batch C vanishes strictly between x and xb (the root
    found), and the rows ``hit`` (None: not yet evaluated) vanish at xb.

    Where the member is carried across a sign change (``bound`` is that of the previous
    step, on the same piece), the rows that were in the previous batch have no root
    before its ``xb``: only the rows that changed with the signs (the meets with the
    candidates whose signs changed) are searched, and the result is exact if that search
    or the next sign change ``ts`` lies clearly before ``xb``, if no old row vanishes
    on the rest of the piece (xb infinite), or if the rows vanishing at xb are all
    unchanged (then xb is their root); else (and on every other step) the whole batch
    is searched."""
    if bound is not None and C.shape[0]:
        Cp, xb, hit = bound
        old = {r.tobytes() for r in Cp}
        keys = [r.tobytes() for r in C]
        new = [q for q, kq in enumerate(keys) if kq not in old]
        tb = d * (xb - x)
        tn = earliest_root(C[new], x, d, span, True) if new else math.inf
        ok = tb == math.inf or min(tn, ts) < tb * (1 - CARRY_GAP) - 1e-12
        if not ok:
            if hit is None:
                hit = _vanishing(Cp, xb)
            ok = bool(hit) and hit <= set(keys)
        if ok:
            t = min(tn, tb)
            if t == tb and t < math.inf:
                return t, (C, xb, hit)
            return t, (C, x + d * t if t < math.inf else d * math.inf, None)
    t = earliest_root(C, x, d, span, True)
    return t, (C, x + d * t if t < math.inf else d * math.inf, None)


def _sign_free(pc, c, rows):
    """The member c of the maximum velocity curve does not depend on the sign rows
    ``rows`` of the piece (moving joints' q', then the pairs' cross terms): across their
    sign change c keeps its coefficients and stays the lowest curve (see CARRY_GAP)."""
    na = len(pc.act)
    if c.kind == "velocity":
        own = {pc.act.index(c.joint)}
    elif c.kind == "mvc":
        i, j = c.pair
        own = {pc.act.index(i), pc.act.index(j)}
        own.update(na + p for p, (a_, b_, _) in enumerate(pc.pairs) if (a_, b_) == (i, j))
    else:
        return False
    return not own.intersection(rows)
