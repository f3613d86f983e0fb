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


def _bracket_cases(rng, count):
    """Random rows (Taylor coefficients in the step t) with chosen real roots, some double
    (tangencies), some without a root on [0, H]: (rows, H, has a double root inside)."""
    out = []
    for _ in range(count):
        H = float(rng.uniform(0.05, 1.0))
        rows, double = [], False
        n = int(rng.integers(3, 10))
        for _ in range(int(rng.integers(1, 9))):
            deg = int(rng.integers(1, n))
            if rng.random() < 0.2:
                c = np.abs(rng.normal(size=deg + 1)) + 0.1
            else:
                r = list(rng.uniform(0.01, 1.5, deg) * H)
                if deg >= 2 and rng.random() < 0.3:
                    r[1] = r[0]
                    double |= r[0] < H
                c = np.polynomial.polynomial.polyfromroots(r) * rng.choice([-1.0, 1.0])
                c *= 10.0 ** rng.uniform(-3, 3)
            rows.append(np.pad(c, (0, n - len(c))))
        out.append((np.array(rows), H, double))
    return out


def _exact_value(row, t):
    """The row's value at the float t in exact rational arithmetic."""
    from fractions import Fraction
    tf = Fraction(t)
    return float(sum(Fraction(float(c)) * tf ** k for k, c in enumerate(row)))


def _eigen_route(C, H):
    from planning.references.phase_plane import roots
    return roots._polish_lists(roots._cands_small(C.tolist(), H), H)


def test_bracket_first_root_matches_the_eigenvalue_route():
    """bracket_roots.first_root, where it decides, gives the root of the eigenvalue route
    (companion matrices, Newton-polished) to 1e-13; it leaves double roots (tangencies,
    which the eigenvalue route counts) to that route; the batch form agrees bit for bit."""
    from planning.references.phase_plane import bracket_roots as br
    from planning.references.phase_plane.roots import _bernstein
    rng = np.random.default_rng(7)
    n_root = n_none = n_inf = n_double_none = n_far = 0
    for C, H, double in _bracket_cases(rng, 300):
        B = _bernstein(C, H)
        got = br.first_root(C.tolist(), B, H)
        assert got == br.first_root_batch(C, np.array(B), H) or \
            (got is None and br.first_root_batch(C, np.array(B), H) is None)
        ref = _eigen_route(C, H)
        if got is None:
            n_none += 1
            n_double_none += double
            continue
        if ref == np.inf:
            assert got == np.inf
            n_inf += 1
        else:
            # the same root; where the two differ by more than 1e-13 (clustered roots,
            # ill-conditioned) the bracket's has the smaller residual (exact arithmetic)
            assert abs(got - ref) <= 1e-11 * ref, (got, ref)
            if abs(got - ref) > 1e-13 * ref:
                res = [min(abs(_exact_value(r, t)) for r in C) for t in (got, ref)]
                assert res[0] <= res[1], (got, ref, res)
                n_far += 1
            n_root += 1
    assert n_far < 20
    assert n_root > 150 and n_inf > 5 and n_double_none > 10 and n_none < 100


@pytest.mark.parametrize("where", [0.5, 0.375, 0.3])
def test_bracket_leaves_a_near_real_pair_undecided(where):
    """A complex pair r +- i eps with eps = 5e-7 (below IMAG_TOL: the eigenvalue route
    reports a root at r) before a simple root, r on a subdivision point (0.5, 0.375 of
    the step) or between: the bracket search must not skip it for the later root (an
    interval excluded at rounding-level coefficients would), but answer None."""
    from planning.references.phase_plane import bracket_roots as br
    from planning.references.phase_plane.roots import _bernstein
    H = 1.0
    eps = 5e-7
    c = np.polynomial.polynomial.polymul([where ** 2 + eps ** 2, -2 * where, 1.0],
                                         [-0.8, 1.0])          # pair at r, root at 0.8
    C = np.array([c])
    ref = _eigen_route(C, H)
    assert abs(ref - where) <= 1e-6                             # the route counts it
    assert br.first_root(C.tolist(), _bernstein(C, H), H) is None
    # the same row without the pair: decided, the simple root
    C1 = np.array([np.polynomial.polynomial.polymul([where ** 2 + 0.01, -2 * where, 1.0],
                                                    [-0.8, 1.0])])
    got = br.first_root(C1.tolist(), _bernstein(C1, H), H)
    assert got is not None and abs(got - 0.8) <= 1e-15
