r"""casadi adapter: fixed-path minimum time, the convex program of Verscheure et al.

:func:`fixed_path_min_time` solves the formulation of Verscheure et al.
(IEEE TAC 2009) in :math:`b = \dot s^2` and :math:`a = \ddot s` on a grid;
:math:`b_0 = b_N = 0` are constants, not variables, so no :math:`\sqrt{0}`
appears in the gradient.  Velocity bounds are variable bounds on :math:`b_k`;
acceleration bounds are imposed at the interval midpoints (``acc_at="midpoint"``,
second order, may exceed the bounds by O(h^2) between nodes) or at both interval
ends (``"ends"``, conservative, first order).

Every solve returns a :class:`~planning.results.MinTimeResult` with IPOPT's
status, iteration count and wall time; a failed solve says so.  casadi is
imported lazily.
"""

from __future__ import annotations

import time

import numpy as np

from ..bounds import JointBounds
from ..errors import InvalidInputError
from ..grids import gridpoints
from ..paths import PolynomialPath
from ..results import MinTimeResult, Status
from ..trajectory import ProfileTrajectory
from ._casadi_common import IPOPT_DEFAULTS, _casadi, _stats

# ------------------------------------------------------------------ fixed path
_SOLVER_CACHE: dict = {}


def _fixed_path_solver(path, s, acc: bool, acc_at: str, mask: tuple, ipopt: dict):
    r"""Build (or reuse) the NLP of a path and grid; bounds enter as numbers at solve time,
    so sweeps over V and A reuse one solver per worker."""
    ca = _casadi()
    key = (path.coefficients.tobytes(), path.coefficients.shape, s.tobytes(), acc, acc_at,
           mask, tuple(sorted(ipopt.items())))
    if key in _SOLVER_CACHE:
        return _SOLVER_CACHE[key]
    n = s.size - 1
    ds = np.diff(s)
    bi = ca.SX.sym("b", n - 1)                            # b_1 .. b_{N-1}; b_0 = b_N = 0
    b = ca.vertcat(0, bi, 0)
    sq = ca.vertcat(0, ca.sqrt(bi), 0)
    J = ca.sum1(2 * ca.DM(ds) / (sq[:-1] + sq[1:]))
    x, g, rows = bi, [], []
    if acc:
        a = ca.SX.sym("a", n)
        x = ca.vertcat(bi, a)
        g.append(b[1:] - b[:-1] - 2 * ca.DM(ds) * a)
        if acc_at == "midpoint":
            sm = 0.5 * (s[:-1] + s[1:])
            pts = [(path(sm, 1), path(sm, 2), 0.5 * (b[:-1] + b[1:]))]
        else:
            pts = [(path(s[:-1], 1), path(s[:-1], 2), b[:-1]),
                   (path(s[1:], 1), path(s[1:], 2), b[1:])]
        for p1, p2, bb in pts:
            for i in range(path.dof):
                if mask[i]:
                    g.append(ca.DM(p1[:, i]) * a + ca.DM(p2[:, i]) * bb)
                    rows.append(i)
    g.append(0.5 * (b[:-1] + b[1:]))       # velocity bounds at the interval midpoints too
    nlp = {"x": x, "f": J, "g": ca.vertcat(*g)}
    solver = ca.nlpsol("verscheure", "ipopt", nlp, {**IPOPT_DEFAULTS, **ipopt})
    if len(_SOLVER_CACHE) > 32:
        _SOLVER_CACHE.clear()
    _SOLVER_CACHE[key] = (solver, rows)
    return solver, rows


def fixed_path_min_time(path: PolynomialPath, bounds: JointBounds, *, n: int = 400,
                        grid: str = "chebyshev", acc_at: str = "midpoint",
                        ipopt: dict | None = None) -> MinTimeResult:
    r"""Verscheure et al.'s fixed-path minimum-time problem, solved by IPOPT.

    Minimise :math:`\sum_k 2\Delta s_k / (\sqrt{b_k} + \sqrt{b_{k+1}})` subject to
    :math:`b_{k+1} - b_k = 2 a_k \Delta s_k`, :math:`0 \le b_k \le \min_i V_i^2/q_i'(s_k)^2`
    at the gridpoints and for :math:`(b_k + b_{k+1})/2` at the interval midpoints (which
    removes most of the overshoot of the linear-in-b interpolation between nodes), and
    :math:`|q_i' a_k + q_i'' b| \le A_i` (at midpoints or interval ends).
    The solver is cached per path and grid: only the bounds change between calls.
    """
    if not isinstance(bounds, JointBounds):
        raise InvalidInputError("bounds: expected JointBounds")
    if not isinstance(path, PolynomialPath):
        raise InvalidInputError("path: the NLP adapter needs a PolynomialPath")
    if acc_at not in ("midpoint", "ends"):
        raise InvalidInputError(f"acc_at: 'midpoint' or 'ends', got {acc_at!r}")
    acc = bounds.has_acceleration
    name = "casadi-fixed-path-vel-acc" if acc else "casadi-fixed-path-velocity"
    s = gridpoints(n, grid)
    d1 = path(s, 1)
    with np.errstate(divide="ignore"):
        bmax = np.min(np.where(d1 != 0, (bounds.v / d1) ** 2, np.inf), axis=1)
    bmax = np.where(np.isfinite(bmax), bmax, 1e20)      # IPOPT's "no bound" convention
    mask = tuple(bool(np.isfinite(a)) for a in bounds.a)
    t0 = time.perf_counter()
    solver, rows = _fixed_path_solver(path, s, acc, acc_at, mask, dict(ipopt or {}))
    t1 = time.perf_counter()
    lbx = [0.0] * (n - 1) + ([-np.inf] * n if acc else [])
    ubx = list(bmax[1:-1]) + ([np.inf] * n if acc else [])
    lbg = [0.0] * n if acc else []
    ubg = [0.0] * n if acc else []
    for i in rows:
        lbg += [-bounds.a[i]] * n
        ubg += [bounds.a[i]] * n
    dm = path(0.5 * (s[:-1] + s[1:]), 1)
    with np.errstate(divide="ignore"):
        bmid = np.min(np.where(dm != 0, (bounds.v / dm) ** 2, np.inf), axis=1)
    lbg += [0.0] * n
    ubg += list(np.where(np.isfinite(bmid), bmid, 1e20))
    # start from a feasible profile close to the velocity limit (nodes and midpoints)
    bm = np.where(np.isfinite(bmid), bmid, 1e3)
    b_start = 0.95 * np.minimum.reduce([np.minimum(bmax[1:-1], 1e3), bm[:-1], bm[1:]])
    x0 = np.concatenate([b_start, np.diff(np.concatenate([[0], b_start, [0]])) / (2 * np.diff(s))
                         if acc else []])
    sol = solver(x0=x0, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
    dt = time.perf_counter() - t1
    ok, status, iters = _stats(solver)
    if not ok:
        return MinTimeResult(name, Status.FAILED, None, solve_time_s=dt, iterations=iters,
                             message=f"IPOPT: {status}")
    bk = np.concatenate([[0.0], np.maximum(np.array(sol["x"]).ravel()[: n - 1], 0.0), [0.0]])
    traj = ProfileTrajectory(path, s, np.sqrt(bk))
    return MinTimeResult(name, Status.OPTIMAL, traj.duration, traj, dt, iters,
                         f"IPOPT: {status}; {grid} grid of {n} intervals, acceleration "
                         f"constraints at {acc_at}",
                         {"objective": float(sol["f"]), "build_time_s": t1 - t0, "n": n})


