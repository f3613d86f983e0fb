r"""The phase plane's sign-change lookup (``phase_plane.sign_roots``) against np.roots.

The backward pass looks the sign changes of the moving joints' :math:`q_j'` and of the
pairs' cross terms up in roots found once per piece (one batched eigenvalue call).  Here
every sign row of every piece of seeded random problems (1 to 7 joints, stops,
reversals, splines) is solved again, row by row, with ``np.roots`` (a different route:
numpy's companion matrix per row, no batching, no deflation of zeros at the origin) and
the two root sets are compared inside each piece.
"""

import numpy as np
import pytest

from planning.paths import exact_pieces
from planning.references.phase_plane import sign_roots, stops
from tests.oracle.problems import random_problems

#: Interior only: a root within this of a piece end is a stop, a rest or a junction,
#: which the lookup treats on purpose (divided out or ignored at the current point).
EDGE = 1e-9


def _reference_roots(row, lo, hi):
    c = np.trim_zeros(np.asarray(row, float), "b")
    if len(c) < 2:
        return []
    z = np.roots(c[::-1])
    z = z[np.abs(z.imag) <= 1e-6 * (1 + np.abs(z.real))].real
    return sorted(v for v in z if lo + EDGE < v < hi - EDGE)


@pytest.mark.parametrize("seed", [3, 40])
def test_sign_root_lookup_matches_np_roots(seed):
    n_pieces = n_roots = 0
    for pb in random_problems(seed, 20):
        pcs, _ = stops.preprocess(exact_pieces(pb.path, "test"), np.asarray(pb.A, float),
                                  np.asarray(pb.V, float), "continuous")
        sign_roots.prepare(pcs)
        for pc in pcs:
            n_pieces += 1
            xs, rs = pc.cache["sign_roots"]
            assert xs == sorted(xs)
            for r, row in enumerate(pc.sign_batch):
                ref = _reference_roots(row, pc.x_lo, pc.x_hi)
                got = sorted(v for v, q in zip(xs, rs)
                             if q == r and pc.x_lo + EDGE < v < pc.x_hi - EDGE)
                assert len(got) == len(ref), (pb.name, r, ref, got)
                assert np.allclose(got, ref, rtol=0, atol=1e-10), (pb.name, r, ref, got)
                n_roots += len(ref)
    assert n_pieces > 20 and n_roots > 0


def test_next_sign_change_is_the_nearest_root_ahead():
    pb = next(p for p in random_problems(3, 20) if p.path.dof >= 3)
    pcs, _ = stops.preprocess(exact_pieces(pb.path, "test"), np.asarray(pb.A, float),
                              np.asarray(pb.V, float), "continuous")
    pc = max(pcs, key=lambda p: len(sign_roots.sign_roots(p)[0]))
    xs, _ = sign_roots.sign_roots(pc)
    assert xs, "a piece with sign changes"
    x0 = pc.x_lo
    span = pc.x_hi - x0
    t, rows = sign_roots.next_sign_change(pc, x0, 1, span)
    ahead = [v - x0 for v in xs if sign_roots.AT_POINT < v - x0 <= span - sign_roots.AT_END]
    assert ahead and t == pytest.approx(min(ahead), abs=1e-15) and rows
    # from beyond the last root there is nothing ahead
    t, rows = sign_roots.next_sign_change(pc, max(xs) + 1e-6, 1, pc.x_hi - max(xs) - 1e-6)
    assert t == np.inf and rows == ()
