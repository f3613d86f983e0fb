r"""Polynomial arithmetic on coefficient lists and Bernstein conversion matrices.

Coefficient lists are ascending powers; their entries may be numbers or casadi
``SX`` expressions, so that one routine builds both the numeric and the symbolic
polynomials of an interval.

References
----------
.. [1] R. T. Farouki, "The Bernstein polynomial basis: a centennial retrospective",
   Computer Aided Geometric Design 29(6), 379-419, 2012.
"""

from __future__ import annotations

from math import comb

import numpy as np


def pmul(p, q):
    """Product of two coefficient lists."""
    r = [0] * (len(p) + len(q) - 1)
    for i, a in enumerate(p):
        for j, b in enumerate(q):
            r[i + j] = r[i + j] + a * b
    return r


def padd(p, q):
    """Sum of two coefficient lists."""
    n = max(len(p), len(q))
    return [(p[i] if i < len(p) else 0) + (q[i] if i < len(q) else 0) for i in range(n)]


def pscale(p, c):
    """``c * p``."""
    return [c * a for a in p]


def pcompose(c, w):
    r"""Coefficients of :math:`c(w(\sigma))` by Horner's scheme."""
    r = [c[-1]]
    for a in reversed(c[:-1]):
        r = padd(pmul(r, w), [a])
    return r


def pint(p, c0, h):
    r"""Coefficients of :math:`c_0 + h\int_0^\sigma p` (``sigma = tau / h``)."""
    return [c0] + [h * p[i] / (i + 1) for i in range(len(p))]


def pderiv(p):
    """Derivative of a coefficient list (``[0]`` for a constant)."""
    return [p[i] * i for i in range(1, len(p))] or [0]


def bernstein_matrix(n: int, nsub: int = 1) -> np.ndarray:
    r"""Matrix ``(nsub * (n + 1), n + 1)`` mapping the monomial coefficients of a
    degree-``n`` polynomial on :math:`[0, 1]` to its Bernstein coefficients on
    ``nsub`` equal sub-intervals.

    By the convex-hull property of the Bernstein basis, the polynomial lies
    between the smallest and the largest Bernstein coefficient of each
    sub-interval [1]_; the enclosure converges as :math:`O(1/(n\_sub)^2)`.
    """
    rows = []
    for j in range(nsub):
        a, b = j / nsub, 1.0 / nsub
        shift = np.zeros((n + 1, n + 1))          # p(a + b rho) in powers of rho
        for k in range(n + 1):
            for m in range(k + 1):
                shift[m, k] = comb(k, m) * a ** (k - m) * b ** m
        to_bern = np.zeros((n + 1, n + 1))
        for i in range(n + 1):
            for k in range(i + 1):
                to_bern[i, k] = comb(i, k) / comb(n, k)
        rows.append(to_bern @ shift)
    return np.vstack(rows)
