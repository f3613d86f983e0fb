r"""The transcribed NLP of the jerk-limited motion along a path, built once per structure.

Variables (all dimensionless, O(1)): per node the path parameter, speed and
acceleration :math:`(S, V, A)_k`; per interval the path-jerk polynomial
coefficients :math:`U_k` (degree ``jerk_order`` in :math:`\sigma = \tau/h_k`) and
the scaled duration :math:`H_k` (:math:`h_k = w_k H_k`, the weight :math:`w_k` a
parameter: the grid).  Per interval: three defects of the exact polynomial
integration, the interior Bernstein coefficients of :math:`\dot s` (:math:`\ge 0`)
and the Bernstein coefficients of every joint's :math:`\dot q, \ddot q, \dddot q`
divided by its bound (:math:`|\cdot| \le 1`).  Inside a phase (a path piece) the
:math:`H_k` are equal: the durations keep the ratios of the weights (uniform or
refined grid), scaled by one free factor per phase.

The structure depends only on the intervals per phase, the joint count, the path
degree, ``nsub`` and ``jerk_order``; the path coefficients, the bounds, the
variable scales and the grid weights are NLP *parameters*.  :func:`solver` caches the compiled
``nlpsol`` per structure, so repeated solves (grids of bounds, sweeps) skip the
construction.  Derivatives: exact Jacobian and Hessian of the small per-interval
function, mapped over the intervals and scattered into the global pattern.

References
----------
.. [1] D. Verscheure, B. Demeulenaere, J. Swevers, J. De Schutter, M. Diehl,
   "Time-optimal path tracking for robots: a convex optimization approach",
   IEEE Trans. Automatic Control 54(10), 2318-2327, 2009.
.. [2] R. T. Farouki, "The Bernstein polynomial basis: a centennial retrospective",
   Computer Aided Geometric Design 29(6), 379-419, 2012.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._poly import bernstein_matrix, padd, pcompose, pderiv, pint, pmul, pscale

#: Compiled solvers by structure key; bounded so that long sweeps do not grow it.
_CACHE: dict = {}
_CACHE_SIZE = 16


def _interval_function(ca, deg: int, dof: int, nsub: int, nu: int):
    """One interval: next node values, interior sdot coefficients, joint Bernstein rows."""
    w0, v0, a0, h = (ca.SX.sym(n) for n in ("w0", "v0", "a0", "h"))
    u = ca.SX.sym("u", nu)
    C = ca.SX.sym("C", deg + 1, dof)
    sc = ca.SX.sym("sc", 3 * dof)                      # 1/(V T0), 1/(A T0^2), 1/(J T0^3)
    up = [u[i] for i in range(nu)]
    sddp = pint(up, a0, h)
    sdp = pint(sddp, v0, h)
    wpoly = pint(sdp, w0, h)
    nsd = len(sdp) - 1
    sd_mid = ca.mtimes(ca.DM(bernstein_matrix(nsd, 1)[1:nsd]), ca.vertcat(*sdp))
    sd2 = pmul(sdp, sdp)
    sd3 = pmul(sd2, sdp)
    sdsdd = pmul(sdp, sddp)
    outs = ([], [], [])
    for j in range(dof):
        c = [C[i, j] for i in range(deg + 1)]
        d1 = pderiv(c)
        d2 = pderiv(d1)
        d3 = pderiv(d2)
        q1, q2, q3 = (pcompose(d, wpoly) for d in (d1, d2, d3))
        polys = (pmul(q1, sdp), padd(pmul(q2, sd2), pmul(q1, sddp)),
                 padd(padd(pmul(q3, sd3), pscale(pmul(q2, sdsdd), 3)), pmul(q1, up)))
        for o, poly in enumerate(polys):
            n = len(poly) - 1
            B = bernstein_matrix(n, nsub)
            # rows duplicating another exactly are dropped (LICQ): a sub-interval's
            # last coefficient is the next one's first; qdot and qddot are continuous,
            # so an interval's last coefficient is the next interval's first too.
            keep = [r for r in range(B.shape[0])
                    if not (r % (n + 1) == n and (r < B.shape[0] - 1 or o < 2))]
            m = ca.vertcat(*[p if isinstance(p, ca.SX) else ca.SX(p) for p in poly])
            outs[o].append(sc[o * dof + j] * ca.mtimes(ca.DM(B[keep]), m))
    return ca.Function("interval", [w0, v0, a0, u, h, C, sc],
                       [ca.vertcat(sum(wpoly), sum(sdp), sum(sddp)), sd_mid,
                        ca.vertcat(*outs[0], *outs[1], *outs[2])])


def _local(ca, deg, dof, nsub, nu):
    """Per-interval constraints of the scaled local vector and their exact derivatives."""
    st = 4 + nu
    z = ca.SX.sym("z", st + 3)                     # (S, V, A, U.., H)_k, (S, V, A)_k+1
    C = ca.SX.sym("C", deg + 1, dof)
    s_a = ca.SX.sym("sa")
    prm = ca.SX.sym("prm", 3 * dof + 3)           # bound scales, then xv, xa, xu
    xv, xa, xu = prm[3 * dof], prm[3 * dof + 1], prm[3 * dof + 2]
    hs = ca.SX.sym("hs")
    mult = [1.0, xv, xa] + [xu] * nu + [hs, 1.0, xv, xa]
    zz = [z[i] * mult[i] for i in range(st + 3)]
    F = _interval_function(ca, deg, dof, nsub, nu)
    nxt, sdmid, bern = F(zz[0] - s_a, zz[1], zz[2], ca.vertcat(*zz[3:3 + nu]), zz[3 + nu],
                         C, prm[:3 * dof])
    g = ca.vertcat(nxt[0] - (zz[st] - s_a), (nxt[1] - zz[st + 1]) / xv,
                   (nxt[2] - zz[st + 2]) / xa, sdmid / xv, bern)
    lam = ca.SX.sym("lam", g.shape[0])
    args = [z, C, s_a, prm, hs]
    G = ca.Function("G", args, [g])
    J = ca.Function("J", args, [ca.jacobian(g, z)])
    H = ca.Function("H", args + [lam], [ca.triu(ca.hessian(ca.dot(lam, g), z)[0])])
    nsd = sdmid.numel()
    m = g.shape[0]
    lb = np.concatenate([np.zeros(3 + nsd), -np.ones(m - 3 - nsd)])
    ub = np.concatenate([np.zeros(3), np.full(nsd, np.inf), np.ones(m - 3 - nsd)])
    return G, J, H, m, lb, ub


def _scatter(ca, local_sp, n_int, row_step, col_step, shape):
    """Pattern and nonzero order of ``n_int`` shifted copies of a local pattern."""
    r, c = (np.asarray(a) for a in local_sp.get_triplet())
    k = np.repeat(np.arange(n_int), len(r))
    rows = np.tile(r, n_int) + row_step * k
    cols = np.tile(c, n_int) + col_step * k
    order = np.lexsort((rows, cols))
    return ca.Sparsity.triplet(*shape, list(rows[order]), list(cols[order])), list(order)


@dataclass
class Structure:
    r"""A compiled NLP and the layout of its variables and constraints."""

    solver: object
    n_per_phase: tuple
    n: int
    nu: int
    pos: np.ndarray           # block layout (S, V, A, U, H) -> interleaved x
    glb: np.ndarray
    gub: np.ndarray
    n_chain: int


def solver(n_per_phase: tuple, dof: int, deg: int, nsub: int, nu: int, opts: dict):
    r"""The compiled NLP of this structure (cached)."""
    import casadi as ca

    key = (tuple(int(x) for x in n_per_phase), dof, deg, nsub, nu,
           tuple(sorted((k, repr(v)) for k, v in opts.items())))
    if key in _CACHE:
        return _CACHE[key]
    Ni = np.asarray(n_per_phase, int)
    N = int(Ni.sum())
    st = 4 + nu
    G, Jl, Hl, m, glb, gub = _local(ca, deg, dof, nsub, nu)
    phase = np.repeat(np.arange(len(Ni)), Ni)
    same = np.where(phase[1:] == phase[:-1])[0]
    nx = st * N + 3
    npar = (deg + 1) * dof * N + N + 3 * dof + 3 + N
    x = ca.MX.sym("x", nx)
    p = ca.MX.sym("p", npar)
    nC = (deg + 1) * dof * N
    Cst = ca.reshape(p[:nC], deg + 1, dof * N)
    sa_row = ca.reshape(p[nC:nC + N], 1, N)
    prm = p[nC + N:nC + N + 3 * dof + 3]
    hs = ca.reshape(p[nC + N + 3 * dof + 3:], 1, N)      # per-interval duration weights
    zidx = st * np.arange(N)[None, :] + np.arange(st + 3)[:, None]
    Z = ca.reshape(x[list(zidx.ravel(order="F"))], st + 3, N)
    margs = [Z, Cst, sa_row, prm, hs]
    hpos = st * np.arange(N) + 3 + nu
    g = ca.vertcat(ca.vec(G.map(N)(*margs)), x[list(hpos[same])] - x[list(hpos[same + 1])])
    f = ca.dot(ca.vec(hs), x[list(hpos)])
    spJ, oJ = _scatter(ca, Jl.sparsity_out(0), N, m, st, (m * N, nx))
    Jmap = ca.MX(spJ, ca.vec(Jl.map(N)(*margs).nz[:])[oJ])
    ch = np.zeros((len(same), nx))
    ch[np.arange(len(same)), hpos[same]] = 1.0
    ch[np.arange(len(same)), hpos[same + 1]] = -1.0
    Jg = ca.vertcat(Jmap, ca.MX(ca.sparsify(ca.DM(ch))))
    jac_g = ca.Function("nlp_jac_g", [x, p], [g, Jg], ["x", "p"], ["g", "jac_g_x"])
    lam_f = ca.MX.sym("lam_f")
    lam_g = ca.MX.sym("lam_g", m * N + len(same))
    Lam = ca.reshape(lam_g[:m * N], m, N)
    spH, oH = _scatter(ca, Hl.sparsity_out(0), N, st, st, (nx, nx))
    Hnz = ca.vec(Hl.map(N)(*margs, Lam).nz[:])[oH]
    hess = ca.Function("nlp_hess_l", [x, p, lam_f, lam_g], [ca.MX(spH, Hnz)],
                       ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"])
    full = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes", **opts,
            "jac_g": jac_g, "hess_lag": hess}
    S = ca.nlpsol("fixed_path_jerk", "ipopt", {"x": x, "p": p, "f": f, "g": g}, full)
    k5 = st * np.arange(N + 1)
    pos = np.concatenate([k5, k5 + 1, k5 + 2] + [k5[:-1] + 3 + i for i in range(nu)]
                         + [k5[:-1] + 3 + nu])
    glb_all = np.tile(glb, N)
    # At the rest nodes (V = A = 0 fixed) the first interior Bernstein coefficient of
    # sdot on the first interval (V0 + h A0 / 3, or / 2 for constant jerk) and the last
    # one on the last interval are identically 0: as active rows ``>= 0`` they would make
    # the constraint gradients linearly dependent (LICQ fails; IPOPT's multipliers
    # grew to 6e6 on the 2R benchmark path and it took 63 iterations instead of 44), so they
    # are freed; sdot >= 0 still holds there (the other coefficients are >= 0).
    nsd = int(np.sum(np.isinf(gub)))
    glb_all[3] = -np.inf
    glb_all[(N - 1) * m + 3 + nsd - 1] = -np.inf
    out = Structure(S, tuple(int(x) for x in Ni), N, nu, pos, glb_all,
                    np.tile(gub, N), len(same))
    if len(_CACHE) >= _CACHE_SIZE:
        _CACHE.pop(next(iter(_CACHE)))
    _CACHE[key] = out
    return out
