r"""Breakpoints where a motion along a path has to be at rest, and the path split there.

Where :math:`q_i'` jumps (a corner) the joint velocity :math:`q_i'\dot s` jumps unless
:math:`\dot s = 0`: with a finite acceleration or jerk bound of joint i the motion stops
there.  Where :math:`q_i''` jumps (a C^1 path, e.g. a Hermite spline) the joint
acceleration :math:`q_i''\dot s^2 + q_i'\ddot s` jumps unless :math:`\dot s = 0`, and then
:math:`\ddot s = 0` too (arriving needs :math:`\ddot s \le 0`, leaving :math:`\ge 0`):
with a finite jerk bound of joint i the motion stops there.  The jerk-limited methods
(``fixed-path-jerk``, ``ruckig-path``) solve the parts between such knots as separate
rest-to-rest problems.
"""

from __future__ import annotations

import numpy as np

from .bounds import JointBounds
from .paths import PiecewisePolynomialPath, exact_pieces

#: A jump of q' or q'' at a breakpoint larger than this fraction of the larger side's
#: value (per joint) is a jump.
JUMP_TOL = 1e-9


def stop_knots(path, bounds: JointBounds, method: str = "a jerk-limited method"):
    r"""Interior breakpoints where a motion within ``bounds`` has to be at rest (module
    notes): q' jumps on a joint with a finite acceleration or jerk bound, or q'' jumps on
    a joint with a finite jerk bound."""
    pieces = exact_pieces(path, method)
    need = {1: np.isfinite(bounds.a) | np.isfinite(bounds.j), 2: np.isfinite(bounds.j)}
    out = []
    for L, R in zip(pieces[:-1], pieces[1:]):
        for order in (1, 2):
            dl = np.polynomial.polynomial.polyval(L.s_b - L.s_a, L.derivative(order))
            dr = R.derivative(order)[0]
            jump = np.abs(dl - dr) > JUMP_TOL * np.maximum(np.abs(dl), np.abs(dr))
            if np.any(jump & need[order]):
                out.append(float(L.s_b))
                break
    return out


def split_at(path, knots, method: str = "a jerk-limited method"):
    r"""The parts of ``path`` between consecutive ``knots`` (breakpoints of ``path``), as
    paths on the same parameter, and the index of each part's first piece in ``path``."""
    pieces = exact_pieces(path, method)
    groups, first, cur = [], [], []
    for k, p in enumerate(pieces):
        if not cur:
            first.append(k)
        cur.append(p)
        if p.s_b in knots:
            groups.append(cur)
            cur = []
    if cur:
        groups.append(cur)
    return [PiecewisePolynomialPath.from_segments([(p.s_a, p.s_b, p.coef) for p in g])
            for g in groups], first
