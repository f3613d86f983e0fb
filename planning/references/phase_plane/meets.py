r"""Where a curve of the phase plane meets a segment of the upper limit U: the meet
polynomial N_c D_u - N_u D_c of two curves b = N/D (moved out of :mod:`.arcs`, whose
:class:`~.arcs.Curve` it takes), its Taylor series at a point from the curves' local forms,
and the deflation of a zero-inertia point at which a segment of U starts."""

from __future__ import annotations

import numpy as np

from .arcs import Curve
from .polynomials import ROOT_NEAR, amax, conv, padd, pval


def meet_polynomial(c: Curve, cu: Curve) -> np.ndarray:
    """N_c D_u - N_u D_c (or N_c - N_u for a shared D): zero where the curves meet."""
    if cu.D is c.D:
        return padd(c.N, -cu.N)
    return padd(conv(c.N, cu.D), -conv(cu.N, c.D))


def meet_series(c: Curve, cu: Curve, x: float) -> np.ndarray:
    r""":func:`meet_polynomial` as Taylor coefficients about x, multiplied from the curves'
    local forms (anchored N, D as the square of the shifted :math:`q_j'`).  Expanded about
    the piece origin, the products cancel next to a zero of :math:`q_j'` (values ~1e-9
    against coefficients ~1e4, near a zero of :math:`q_1'` on a Hermite path): the constant
    term at the current point read as a rounding zero and the forward pass crossed the
    ceiling without an event (b then clipped: a jump down, acceleration 1.3 times a bound
    inconsistent with the velocities)."""
    return meet_series_nz(c, cu, x)[0]


#: The constant term of a meet series is a rounding zero (the curves meet at the point)
#: below this fraction of its terms' size |N_c D_u| + |N_u D_c| there.
MEET_ZERO = 1e-13


#: A free arc of U anchored where |q_j'| is below this fraction of its largest
#: coefficient passes through a zero-inertia point there (b = N/D a 0/0 limit).
ZI_ANCHOR = 1e-9


def deflated_zi(cu: Curve):
    """A free arc anchored at a zero z of its q_j' with N(z) = N'(z) = 0 to rounding (a
    segment of U started at a zero-inertia point), as the same b with N and D divided by
    (x - z)^2 (for :func:`meet_series_nz` only: no global N, D), or None.  The meet
    polynomial with it, N_c D_u - N_u D_c, has a double zero at z that is no meet:
    rounding splits it into roots 1e-7 away, a spurious meet inside the segment (the
    forward pass then followed U from b read as 0 there)."""
    dp = cu.dp
    if dp is None or cu.kind not in ("accel", "decel") or len(cu.nloc) < 3 or len(dp) < 2:
        return None
    z = cu.x0
    nl = np.abs(cu.nloc)
    if abs(pval(dp, z)) > ZI_ANCHOR * amax(dp) or max(nl[0], nl[1]) > ZI_ANCHOR * nl.max():
        return None
    g = np.zeros(len(dp) - 1)                 # dp / (x - z), the remainder dropped
    acc = 0.0
    for k in range(len(dp) - 1, 0, -1):
        acc = dp[k] + z * acc
        g[k - 1] = acc
    return Curve(None, None, cu.kind, cu.joint, cu.sigma, x0=z, nloc=cu.nloc[2:], dp=g)


def meet_series_nz(c: Curve, cu: Curve, x: float):
    """:func:`meet_series` and whether it is known not to vanish at x: its constant term
    above MEET_ZERO times its terms' size there and no simple or double zero within
    ROOT_NEAR (as :func:`.polynomials.lead_zeros`).  Relative to the row's largest
    coefficient (that of v^5, ~4e4, irrelevant 1e-4 from the point), a genuine value
    1.7e-9 read as a rounding zero there (and was divided out)."""
    n_c, n_u = c.n_series(x), cu.n_series(x)
    if cu.D is c.D:
        mp = padd(n_c, -n_u)
        sc = abs(n_c[0]) + abs(n_u[0])
    else:
        d_c, d_u = c.d_series(x), cu.d_series(x)
        mp = padd(conv(n_c, d_u), -conv(n_u, d_c))
        sc = abs(n_c[0] * d_u[0]) + abs(n_u[0] * d_c[0])
    a = [abs(v) for v in mp[:3].tolist()] + [0.0, 0.0]
    nz = a[0] > MEET_ZERO * sc and a[0] > ROOT_NEAR * a[1] and a[0] > ROOT_NEAR ** 2 * a[2]
    return mp, nz


__all__ = ["meet_polynomial", "meet_series", "meet_series_nz", "deflated_zi", "MEET_ZERO",
           "ZI_ANCHOR"]
