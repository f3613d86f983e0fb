r"""Velocity caps of the velocity-only solvers: node bounds on b that hold between gridpoints
(split from :mod:`planning.solvers._common`)."""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..errors import InvalidInputError
from ..grids import gridpoints
from ._common import (
    SolverPath,
    check_inputs,
    grid_with_breakpoints,
    solver_path,
    time_scale,
)

# ----------------------------------------------------------------- velocity caps
#: Equal parts of each grid interval on which the Bernstein bound of velocity_caps is taken
#: (measured on the 2-DoF test cubic, n = 200: 1 part +1.7e-4 over the closed form, 2 parts
#: +1.45e-4, 64 parts +1.45e-4: two parts already make the bound tight).
CAP_PARTS = 2
#: Relative safety factor of velocity_caps against rounding (far below any tolerance).
CAP_MARGIN = 1e-12


@lru_cache(maxsize=16)
def _bernstein_maps(degree: int, parts: int) -> np.ndarray:
    r"""Matrix taking ascending monomial coefficients on [0, 1] to the Bernstein
    coefficients of the same polynomial on each of ``parts`` equal sub-intervals
    (stacked, shape ``(parts * (degree + 1), degree + 1)``)."""
    from math import comb
    d = degree
    to_b = np.array([[comb(k, j) / comb(d, j) if j <= k else 0.0 for j in range(d + 1)]
                     for k in range(d + 1)])
    out = []
    for j in range(parts):
        a, w = j / parts, 1.0 / parts          # c(a + w t) in powers of t
        sh = np.array([[comb(m, k) * a ** (m - k) * w ** k if k <= m else 0.0
                        for m in range(d + 1)] for k in range(d + 1)])
        out.append(to_b @ sh)
    out = np.vstack(out)
    out.setflags(write=False)                  # cached: shared by every caller
    return out


_SOLVER_PATHS: dict = {}


def cached_solver_path(path) -> SolverPath:
    r""":func:`solver_path` of ``path``, kept for the last few path objects (paths are
    immutable; the stop-point search costs ~2 ms a call): the velocity-only solvers of a
    sweep see the same path at every point."""
    hit = _SOLVER_PATHS.get(id(path))
    if hit is not None and hit[0] is path:
        return hit[1]
    if len(_SOLVER_PATHS) >= 8:
        _SOLVER_PATHS.clear()
    P = solver_path(path)
    _SOLVER_PATHS[id(path)] = (path, P)
    return P


_INTERVALS: dict = {}


def _interval_polynomials(P: SolverPath, u: np.ndarray, parts: int):
    r"""What :func:`velocity_caps` needs of the path and the grid alone, not of the
    bounds: ``pc`` ``(intervals, dof, degree + 1)``, the ascending coefficients of
    :math:`p_i(\theta) = dq_i/du` on each interval, ``pmax``, the Bernstein bounds of
    :math:`|p_i|` (``(intervals, dof)``), and the products :math:`p_a p_b` as
    ``[(a + b, p_a p_b)]`` (a, b = 0 .. degree, in that order).  Kept for the last few
    (path, grid, parts): a sweep over the bounds asks for the same ones at every point
    (paths are immutable)."""
    key = (id(P), u.tobytes(), parts)
    hit = _INTERVALS.get(key)
    if hit is not None and hit[0] is P:
        return hit[1:]
    pieces = P.path.pieces
    s0, L = P.path.s_range[0], P.length                # no stops: s = s0 + L u
    h = np.diff(u)
    n = h.size
    ends = np.array([p.s_b for p in pieces])
    k = np.clip(np.searchsorted(ends, s0 + L * 0.5 * (u[:-1] + u[1:])), 0, len(ends) - 1)
    dp = max(max(p.coef.shape[0] for p in pieces) - 2, 0)      # degree of q'
    pc = np.zeros((n, P.dof, dp + 1))                            # p_i(theta), ascending
    for j, piece in enumerate(pieces):
        sel = np.flatnonzero(k == j)
        if sel.size == 0:
            continue
        xa = s0 + L * u[:-1][sel] - piece.s_a
        hs = L * h[sel]
        fact = 1.0
        for m in range(dp + 1):                 # Taylor: q^(1+m)(x_a) (h_s)^m / m!
            fact *= max(m, 1)
            dm = piece.derivative(1 + m)
            val = np.zeros((sel.size, P.dof))
            for row in dm[::-1]:
                val = val * xa[:, None] + row
            pc[sel, :, m] = val * (L * hs ** m / fact)[:, None]
    pmax = np.max(np.abs(pc @ _bernstein_maps(dp, parts).T), axis=2)
    prods = [(a + b, pc[..., a] * pc[..., b]) for a in range(dp + 1) for b in range(dp + 1)]
    for x in (pc, pmax, *(pp for _, pp in prods)):
        x.setflags(write=False)                # cached: shared by every caller
    if len(_INTERVALS) >= 8:
        _INTERVALS.clear()
    _INTERVALS[key] = (P, pc, pmax, prods)
    return pc, pmax, prods


#: Largest ratio of a chord's end values in :func:`velocity_caps` (the limit at an end
#: clipped to this times the other end's).
CHORD_RATIO = 4.0


def velocity_caps(P: SolverPath, u: np.ndarray, v: np.ndarray,
                  parts: int = CAP_PARTS) -> np.ndarray | None:
    r"""Upper bounds on :math:`b = \dot u^2` at the nodes ``u`` under which the
    constant-:math:`\ddot u` profile provably keeps every :math:`|q_i'|\dot u \le V_i`
    *between* the nodes too; None where this is not available (a path without
    polynomial pieces, or with monotone stop points reparametrised).

    Velocity bounds only.  On interval k, :math:`u = u_k + \theta h_k`, the profile has
    :math:`b(\theta) = (1-\theta)b_k + \theta b_{k+1}` (linear in the path parameter), and
    :math:`p_i(\theta) = dq_i/du` is a polynomial.  With the limits at the interval's
    ends :math:`L^0 = \min_i V_i^2/p_i(0)^2`, :math:`L^1` likewise, the chord
    :math:`c(\theta) = L^0 + (L^1 - L^0)\theta` and
    :math:`\rho_k = \min(1, \min_i V_i^2/\max_\theta p_i(\theta)^2 c(\theta))`,
    the caps :math:`b_k \le \rho_k L^0`, :math:`b_{k+1} \le \rho_k L^1` give
    :math:`b(\theta) \le \rho_k c(\theta)`, so
    :math:`p_i^2 b \le \rho_k p_i^2 c \le V_i^2` everywhere on the interval.  The maximum
    of the polynomial :math:`p_i^2 c` is bounded from above by the largest Bernstein
    coefficient on each of ``parts`` sub-intervals (exact for a linear polynomial, the
    excess is second order); a node's cap is the smaller of its two intervals' caps,
    times ``1 - CAP_MARGIN``.  Where :math:`L^0` or :math:`L^1` is infinite (no joint
    moves at that node) the interval gets the box cap
    :math:`\min_i V_i^2/\max_\theta p_i^2` (Bernstein bound of :math:`|p_i|`).

    The price against the exact velocity limit is the chord's shortfall where the limit
    curve is convex: second order in h (measured on the 2-DoF test cubic: +1.4e-4 to +2.6e-4
    of the closed form at 200 Chebyshev intervals, 4x less at 400).

    Returns
    -------
    numpy.ndarray or None
        ``(u.size,)`` caps in the units of :math:`(du/dt)^2`, ``inf`` where nothing
        binds; the end values are caps like the others (rest-to-rest solvers fix them
        at 0).
    """
    pieces = getattr(P.path, "pieces", None)
    if P.stops or pieces is None:
        return None
    v = np.asarray(v, float)
    fin = np.isfinite(v)
    pc, pmax, prods = _interval_polynomials(P, u, parts)
    n, dp = pc.shape[0], pc.shape[2] - 1
    v2 = np.where(fin, v, 1.0) ** 2

    def lim(p):                                 # min_i V_i^2 / p_i^2 over finite V_i
        with np.errstate(divide="ignore"):
            return np.min(np.where(fin & (p != 0), v2 / np.where(p != 0, p, 1.0) ** 2,
                                   np.inf), axis=1)

    L0, L1 = lim(pc[..., 0]), lim(np.sum(pc, axis=2))
    # the chord's ends at most CHORD_RATIO times the other end's limit: next to a zero of
    # the binding q_i' the limit spikes, and a chord up to the spike makes rho, and the cap
    # of the interval's other end, collapse (random_problems(146, 30) s146_24, a clamped
    # end where q' is 1.8e-15 by rounding: L1 = 1e30, rho = 6e-24, the node before it
    # capped at 6e-18 instead of 1e6, T 1.2e4 times the closed form).  Any lower chord is
    # as safe (rho is computed for it)
    L0, L1 = np.minimum(L0, CHORD_RATIO * L1), np.minimum(L1, CHORD_RATIO * L0)
    ok = np.isfinite(L0) & np.isfinite(L1)
    A, D = np.where(ok, L0, 0.0), np.where(ok, L1 - L0, 0.0)
    G = np.zeros((n, P.dof, 2 * dp + 2))                         # p_i^2 (A + D theta)
    for j, pp in prods:                          # pp = p_a p_b, j = a + b
        G[..., j] += pp * A[:, None]
        G[..., j + 1] += pp * D[:, None]
    gmax = np.max(G @ _bernstein_maps(2 * dp + 1, parts).T, axis=2)
    with np.errstate(divide="ignore"):
        rho = np.min(np.where(fin & (gmax > 0), v2 / np.where(gmax > 0, gmax, 1.0), np.inf),
                     axis=1)
        box = np.min(np.where(fin & (pmax > 0), v2 / np.where(pmax > 0, pmax, 1.0) ** 2,
                              np.inf), axis=1)
    rho = np.minimum(rho, 1.0)
    left = np.where(ok, rho * L0, box)
    right = np.where(ok, rho * L1, box)
    caps = np.minimum(np.concatenate([[np.inf], right]), np.concatenate([left, [np.inf]]))
    return caps * (1.0 - CAP_MARGIN)


def caps_profile(path, P: SolverPath, u: np.ndarray, sdot: np.ndarray):
    r"""The velocity-only solvers' output: the profile ``sdot`` (du/dt at ``u``) as a
    :class:`~planning.trajectory.ProfileTrajectory` on the path itself (no stop points:
    :math:`s = s_0 + Lu`; one evaluation layer less than ``P``)."""
    from ..trajectory import ProfileTrajectory

    return ProfileTrajectory(path, P.s_of_u(u), P.length * sdot)


@dataclass(frozen=True)
class VelocitySetup:
    r"""What both velocity-only solvers start from (:func:`velocity_setup`): the path as a
    Path, its :class:`SolverPath` ``P``, the gridpoints ``u`` (breakpoints included), the
    caps of :func:`velocity_caps` (None where they are not available) and the time scale
    ``lam`` (None without caps)."""

    path: object
    P: SolverPath
    u: np.ndarray
    caps: np.ndarray | None
    lam: float | None


def velocity_setup(path, bounds, n: int, grid: str, method: str,
                   other: str) -> VelocitySetup:
    r"""The common set-up of :func:`~planning.solvers.toppra_adapter.toppra_min_time_velocity`
    and :func:`~planning.solvers.casadi_fixed_path.fixed_path_min_time_velocity`: inputs
    checked (``method`` names the solver in the messages, ``other`` the function that
    takes acceleration bounds), the grid of ``n`` intervals of kind ``grid`` with the
    path's breakpoints, the caps and the time scale.

    Raises
    ------
    InvalidInputError
        ``bounds`` with an acceleration or jerk bound, or of another joint count.
    """
    path = check_inputs(path, bounds, method)
    if bounds.has_acceleration or np.any(np.isfinite(bounds.by_order(3))):
        raise InvalidInputError(f"bounds: velocity bounds only ({other} takes "
                                f"acceleration bounds)")
    P = cached_solver_path(path)
    u = grid_with_breakpoints(gridpoints(int(n), grid), P.breakpoints)
    caps = velocity_caps(P, u, bounds.v)
    lam = None if caps is None else time_scale(P, bounds, u)
    return VelocitySetup(path, P, u, caps, lam)
