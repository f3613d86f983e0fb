r"""casadi adapter: fixed-path minimum time, the convex program of Verscheure et al.

:func:`fixed_path_min_time` solves the formulation of Verscheure et al.
(IEEE TAC 2009) in :math:`b = \dot w^2` and :math:`a = \ddot w` on a grid;
:math:`b_0 = b_N = 0` are constants, not variables, so no :math:`\sqrt{0}`
appears in the gradient.  Velocity bounds are variable bounds on :math:`b_k` and
constraints on :math:`(b_k + b_{k+1})/2` at the interval midpoints; acceleration
bounds are imposed at the interval midpoints (``acc_at="midpoint"``, second
order), at both interval ends (``"ends"``, one-sided path derivatives, so that
:math:`q''` may jump at a breakpoint) or at all three (``"ends+midpoint"``, the
:math:`b` is linear in :math:`w` on an interval, so the constraint at any point is
linear in :math:`(b_k, a_k)`).

The path is any :class:`~planning.paths.Path`: the grid contains its breakpoints;
monotone stop points are reparametrised (:mod:`planning.solvers._common`); a
:class:`~planning.paths.CallablePath` is used from samples (``details["note"]``).

Scaling: the NLP works on :math:`w = \lambda u`, :math:`\lambda` a rough motion
time, so :math:`b = O(1)` and the objective is :math:`O(\lambda)`; each
acceleration row is divided by its bound.  The path samples and the row scales
are NLP *parameters*: one solver per (grid size, joints, scheme) serves every
path and every bound, and tiny and huge bounds give the same relative accuracy.

Repair (default): between grid points the profile may exceed a bound; the
overshoot is measured in every interval and the NLP re-solved (warm) with the
bounds of the offending intervals tightened by the measured ratio, until every
interval holds.  ``details["raw"]`` keeps the unrepaired result.

Default grid with acceleration bounds: adaptive (as toppra's, from a coarse solve with
the rows at the interval ends, see :func:`~planning.solvers._grids.mixed_grid`), 2500
intervals; the NLP holds only the row sets imposed, and the repair re-solves start
from the previous primal-dual point.

casadi is imported lazily.
"""

from __future__ import annotations

import time

import numpy as np

from ..bounds import JointBounds
from ..errors import InvalidInputError
from ..grids import gridpoints
from ..results import MinTimeResult, Status
from ..trajectory import ProfileTrajectory
from ._arc import ARC_TRIAL_N, arc_path
from ._caps import (
    caps_profile,
    velocity_setup,
)
from ._casadi_common import IPOPT_DEFAULTS, _casadi, _stats
from ._common import (
    CALLABLE_NOTE,
    REPAIR_MARGIN,
    REPAIR_TRIGGER,
    RESIDUAL_TOL,
    check_inputs,
    grid_with_breakpoints,
    interval_ratios,
    solver_path,
    tighten,
    time_scale,
    verified_or_failed,
    worst_rows,
)
from ._grids import (
    ADAPT_COARSE,
    ADAPT_MIN,
    graded_grid,
    mixed_grid,
    refine_grid,
    reversal_points_u,
)
from .toppra_adapter import toppra_min_time

_SOLVER_CACHE: dict = {}
#: Where the acceleration constraints are imposed in each interval.
ACC_AT = ("midpoint", "ends", "ends+midpoint")
#: Default grid intervals with acceleration bounds.
N_ACC = 2500
#: Repair re-solves start IPOPT from the previous primal-dual solution (the bounds
#: change only on a few intervals): on the UR5 spline 2 re-solves took 20 + 20 IPOPT
#: iterations cold.
WARM_MULTIPLIERS = True
#: The adaptive grid's final solve starts from its coarse solution.
WARM_FROM_COARSE = True
WARM_OPTIONS = {"ipopt.warm_start_init_point": "yes", "ipopt.warm_start_bound_push": 1e-9,
                "ipopt.warm_start_mult_bound_push": 1e-9, "ipopt.mu_init": 1e-6}
#: Cutting-plane rows per interval that repair may add (then it tightens the bounds).
#: Unused rows still cost IPOPT time, but 1 slot is too few: repair then fails on the
#: 7-DoF reversal s3_2 and on the 2-DoF test cubic with bounds scaled by 1e3 (n = 200).
CUTS = 3


def _fixed_path_solver(n: int, d: int, acc: bool, ipopt: dict, cuts: int = 0,
                       sets: tuple = (0, 1, 2)):
    r"""The NLP for ``n`` intervals and ``d`` acceleration-bounded joints; the grid
    steps and the scaled path derivatives are parameters.  ``sets``: which acceleration
    rows exist (0 midpoint, 1 left end, 2 right end; rows of an absent set cost IPOPT
    time even when unbounded).  ``cuts`` rows per interval
    :math:`\alpha a_k + \beta b_k + \gamma b_{k+1}` with parameter coefficients (the
    repair's cutting planes; unused ones have infinite bounds)."""
    ca = _casadi()
    key = (n, d, acc, cuts, tuple(sets), tuple(sorted(ipopt.items())))
    if key in _SOLVER_CACHE:
        return _SOLVER_CACHE[key]
    ds = ca.SX.sym("ds", n)
    bi = ca.SX.sym("b", n - 1)                            # b_1 .. b_{N-1}; b_0 = b_N = 0
    b = ca.vertcat(0, bi, 0)
    sq = ca.vertcat(0, ca.sqrt(bi), 0)
    J = ca.sum1(2 * ds / (sq[:-1] + sq[1:]))
    x, g, p = bi, [], [ds]
    if acc:
        a = ca.SX.sym("a", n)
        x = ca.vertcat(bi, a)
        g.append(b[1:] - b[:-1] - 2 * ds * a)
        rowb = [0.5 * (b[:-1] + b[1:]), b[:-1], b[1:]]     # midpoint, left, right end
        for k in sets:
            bb = rowb[k]
            p1, p2 = ca.SX.sym(f"p1_{k}", n, d), ca.SX.sym(f"p2_{k}", n, d)
            p += [ca.vec(p1), ca.vec(p2)]
            for i in range(d):
                g.append(p1[:, i] * a + p2[:, i] * bb)
    g.append(0.5 * (b[:-1] + b[1:]))       # velocity bounds at the interval midpoints too
    for k in range(cuts):
        al, be, ga = (ca.SX.sym(f"c{k}_{x}", n) for x in "abc")
        p += [al, be, ga] if acc else [be, ga]
        g.append((al * a if acc else 0) + be * b[:-1] + ga * b[1:])
    nlp = {"x": x, "p": ca.vertcat(*p), "f": J, "g": ca.vertcat(*g)}
    # mu_strategy adaptive: 68 instead of 113 IPOPT iterations on the 2-DoF test cubic at n = 2500
    # (V+A only: the velocity-only NLP is left as it was)
    opts = {**IPOPT_DEFAULTS, "ipopt.bound_relax_factor": 0.0,
            **({"ipopt.mu_strategy": "adaptive"} if acc else {}), **ipopt}
    solver = ca.nlpsol("verscheure", "ipopt", nlp, opts)
    if len(_SOLVER_CACHE) > 16:
        _SOLVER_CACHE.clear()
    _SOLVER_CACHE[key] = solver
    return solver


def _xmax(d1: np.ndarray, v: np.ndarray) -> np.ndarray:
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.where(np.abs(d1) > 0, (v / np.abs(d1)) ** 2, np.inf)
    return np.min(r, axis=1)


def fixed_path_min_time(path, bounds: JointBounds, *, n: int | None = None,
                        grid: str | None = None,
                        acc_at: str = "midpoint", ipopt: dict | None = None,
                        repair: bool = True, max_repairs: int = 6,
                        refine: bool = False, arc: bool | str = True) -> MinTimeResult:
    r"""Verscheure et al.'s fixed-path minimum-time problem, solved by IPOPT.

    Minimise :math:`\sum_k 2\Delta w_k / (\sqrt{b_k} + \sqrt{b_{k+1}})` subject to
    :math:`b_{k+1} - b_k = 2 a_k \Delta w_k`, :math:`0 \le b_k \le f_k^2\min_i V_i^2/q_i'(w_k)^2`
    at the gridpoints and for :math:`(b_k + b_{k+1})/2` at the interval midpoints, and
    :math:`|q_i' a_k + q_i'' b| \le f_k A_i` (at the midpoints, and at the ends of the
    intervals where repair needs them: :math:`b` is linear in :math:`w` on an interval,
    so these are linear constraints on :math:`(b_k, a_k)` wherever imposed);
    :math:`f_k = 1` unless repair tightened interval k.

    Parameters
    ----------
    path : Path
    bounds : JointBounds
        One bound per joint (``InvalidInputError`` otherwise); ``inf`` drops a bound.
    n : int, optional
        Grid intervals before the breakpoints are added; default 400 (velocity only)
        or ``N_ACC`` (with acceleration).
    grid : {"adaptive", "chebyshev", "uniform"}, optional
        Default: "adaptive" when ``n`` is not given, with acceleration bounds and no
        monotone stop (the default output); "chebyshev" otherwise (a given ``n``
        keeps the Chebyshev grid: a coarse solve of ``ADAPT_MIN`` = 100 intervals does
        not pay below n ~ 1000, e.g. casadi on the 7-DoF Hermite s3_6 at n = 200:
        150 adaptive intervals, +0.68 %, against 203 Chebyshev ones, +0.65 %).
        "adaptive": a raw solve with the rows at the interval ends on a coarse
        Chebyshev grid, then a grid of a quarter Chebyshev nodes and
        three quarters where that solution loses time
        (:func:`~planning.solvers._grids.mixed_grid`).  The repaired (feasible)
        constant-:math:`\ddot u` profile is first order in h whatever the rows (the
        active row varies linearly across an interval), so accuracy needs nodes where
        that loss is large: on the 2-DoF test cubic (V+A) +3.3e-5 with 2500 adaptive
        intervals, against +3.76e-4 with 400 and +1.44e-4 with 1000 Chebyshev ones.
    acc_at : {"midpoint", "ends", "ends+midpoint"}
        Where the acceleration rows are imposed.  "midpoint" (default) is second
        order; repair then adds the rows at the ends of every interval that
        overshoots (near the rest ends the overshoot is first order), and only
        if that is not enough tightens that interval's bounds.
    ipopt : dict, optional
        casadi/IPOPT options added to :data:`IPOPT_DEFAULTS`.
    repair : bool
        Re-solve with locally tightened bounds until the profile holds between
        gridpoints (default); ``False``: the raw optimum of the discretised NLP.
    max_repairs : int
    refine : bool
        Experimental (default off): nodes at the stop points and bisection of the
        intervals longer than a quarter of the local length scale |q'|/|q''|
        (:func:`~planning.solvers._grids.refine_grid`).  Measured on the 1-DoF
        Hermite problem s5_15 (C^1, q'' jumps 20x at a breakpoint): the raw casadi
        optimum goes from +24 % to +1e-4, but neither the repaired output nor toppra
        improves yet (+27 to +33 %), and on a 2R cubic benchmark path it only adds nodes.
    arc : bool or "always"
        With acceleration bounds, on a path with monotone stop points and no reversal:
        solve on the path in its weighted joint-space arc length
        (:func:`~planning.solvers._arc.arc_path`; default).  Next to a stop window
        :math:`b \sim \dot q^2/q'^2` is stiff and a feasible linear b loses first order
        there (s5_26: +3.4 % without, +6e-5 with, toppra n=400).  On a path with
        reversals the map is used if a trial solve shows that it pays (the 1-DoF C^1
        Hermite s5_15: +30 % without, +1.3 % with, toppra n=400).  ``"always"``: the map
        on every path with stop points; ``False``: the path's own parameter.

    Returns
    -------
    MinTimeResult
        OPTIMAL with IPOPT's status and iterations (summed over the re-solves);
        ``details``: ``objective`` (T of the last NLP), ``n``, ``gridpoints`` (u),
        ``sdot`` (du/dt), ``build_time_s``, ``time_scale``, ``T_raw``, ``raw``,
        ``repair_iterations``, ``repair_cost``, ``overshoot_raw``, ``stop_points``,
        ``s_of_u``, ``note`` (callable paths).
    """
    path = check_inputs(path, bounds, "casadi fixed path")
    if acc_at not in ACC_AT:
        raise InvalidInputError(f"acc_at: one of {ACC_AT}, got {acc_at!r}")
    acc = bounds.has_acceleration
    name = "casadi-fixed-path-vel-acc" if acc else "casadi-fixed-path-velocity"
    t0 = time.perf_counter()
    P = P0 = solver_path(path)
    if acc and arc:        # b smooth next to monotone stop windows (_arc)
        P = arc_path(P, bounds, arc, trial=lambda a, p=P.path: toppra_min_time(
            p, bounds, n=ARC_TRIAL_N, grid="chebyshev", arc=a))
    default_n = n is None         # the default output: adaptive grid (V+A)
    n = (N_ACC if acc else 400) if n is None else int(n)
    # as in toppra: monotone stops keep the Chebyshev grid (q'' singular in their window)
    grid = (("adaptive" if acc and not P.stops and default_n else "chebyshev")
            if grid is None else grid)
    u, warm_b = None, None
    if grid == "adaptive":
        if not acc:
            raise InvalidInputError("grid: 'adaptive' needs acceleration bounds (its "
                                    "indicator is the acceleration rows' variation)")
        coarse = fixed_path_min_time(path, bounds, n=max(ADAPT_MIN, int(ADAPT_COARSE * n)),
                                     grid="chebyshev", acc_at="ends", ipopt=ipopt,
                                     repair=False, arc="always" if P is not P0 else False)
        if coarse.ok:
            u = mixed_grid(P, coarse.details["gridpoints"], coarse.details["sdot"], bounds, n)
            if WARM_FROM_COARSE:
                warm_b = (coarse.details["gridpoints"], coarse.details["sdot"] ** 2)
        else:                          # the coarse solve failed: the Chebyshev grid
            grid = "chebyshev"
    if u is None and refine:   # stop points as nodes, the breakpoints, local bisection
        u = grid_with_breakpoints(graded_grid(gridpoints(n, grid), reversal_points_u(P),
                                            levels=0), P.breakpoints)
        u = refine_grid(P, u, bounds)
    elif u is None:
        u = grid_with_breakpoints(gridpoints(n, grid), P.breakpoints)
    ni = u.size - 1
    lam = time_scale(P, bounds, u)
    dw = lam * np.diff(u)
    h = np.diff(u)
    um = 0.5 * (u[:-1] + u[1:])
    mask = np.isfinite(bounds.a)
    d = int(np.sum(mask)) if acc else 0
    # path derivatives with respect to w = lam u, at nodes (one-sided) and midpoints
    d1n = np.maximum(np.abs(P(u, 1)), np.abs(P(np.concatenate([[0.0], u[1:] - 1e-9 * h]), 1)))
    d1n = d1n / lam                                        # both one-sided values at nodes
    d1m = P(um, 1) / lam
    xv_node, xv_mid = _xmax(d1n, bounds.v), _xmax(d1m, bounds.v)
    params = [dw]
    sets = {"midpoint": (0,), "ends": (1, 2), "ends+midpoint": (0, 1, 2)}[acc_at]
    if acc:
        inv = 1.0 / bounds.a[mask]
        pts = [um, u[:-1] + 1e-9 * h, u[1:] - 1e-9 * h]
        for x in (pts[k] for k in sets):
            params += [(P(x, 1)[:, mask] / lam * inv).ravel(order="F"),
                       (P(x, 2)[:, mask] / lam ** 2 * inv).ravel(order="F")]
    pvec = np.concatenate(params)
    base = {"n": ni, "grid": grid, "gridpoints": u, "time_scale": lam,
            "stop_points": tuple(st.s for st in P.stops), "s_of_u": P.s_of_u}
    if not P.exact:
        base["note"] = CALLABLE_NOTE
    solver = _fixed_path_solver(ni, d, acc, dict(ipopt or {}), CUTS if repair else 0, sets)
    ncut = (3 if acc else 2) * ni * (CUTS if repair else 0)
    cut_p = np.zeros(ncut)                       # the cut rows' coefficients, slot by slot
    cut_ub = np.full((CUTS if repair else 0, ni), np.inf)
    used = np.zeros(ni, int)                     # cut slots filled per interval
    cut_kind = np.zeros_like(cut_ub, bool)       # True: a velocity cut
    # which rows are imposed: midpoint, interval ends (repair switches the ends on where
    # the profile overshoots)
    on_mid = np.full(ni, acc_at != "ends")
    on_end = np.full(ni, acc_at != "midpoint")
    t1 = time.perf_counter()
    # start: half the velocity limit and the acceleration-only limit A/|q''| at the nodes
    x_start = np.minimum(xv_node, 1e3)
    if acc:
        d2n = np.abs(P(u, 2)[:, mask]) / lam ** 2 * inv
        with np.errstate(divide="ignore"):
            x_start = np.minimum(x_start, np.min(np.where(d2n > 0, 1 / d2n, np.inf), axis=1))
    x_start = 0.5 * np.minimum(x_start, np.concatenate([[np.inf], np.minimum(
        xv_mid[:-1], xv_mid[1:]), [np.inf]]))[1:-1]
    if warm_b is not None:             # the coarse solution, in the units of w: 0.95 of it
        x_start = np.minimum(0.95 * np.interp(u, *warm_b) * lam ** 2, xv_node)[1:-1]
    bk = np.concatenate([[0.0], x_start, [0.0]])
    x0 = np.concatenate([x_start, np.diff(bk) / (2 * dw)]) if acc else x_start
    fv, fa = np.ones(ni), np.ones(ni)
    raw, iters_total, over, sol = None, 0, 0.0, None
    for it in range(max_repairs + 1):
        fvn = np.ones(ni + 1)
        fvn[:-1], fvn[1:] = fv, np.minimum(fvn[1:], fv)
        lbx = [0.0] * (ni - 1) + ([-np.inf] * ni if acc else [])
        ubx = list(np.minimum(xv_node * fvn ** 2, 1e20)[1:-1]) + ([np.inf] * ni if acc else [])
        lbg, ubg = [], []
        if acc:
            lbg, ubg = [0.0] * ni, [0.0] * ni
            for on in [(on_mid, on_end, on_end)[k] for k in sets]:
                lim = np.where(on, fa, np.inf)
                lbg += list(np.tile(-lim, d))
                ubg += list(np.tile(lim, d))
        lbg += [0.0] * ni
        ubg += list(np.minimum(xv_mid * fv ** 2, 1e20))
        cu = np.where(np.isfinite(cut_ub), cut_ub * np.where(cut_kind, fv ** 2, fa), np.inf)
        lbg += list(np.where(cut_kind, -np.inf, -cu).ravel())
        ubg += list(cu.ravel())
        args = dict(x0=x0, p=np.concatenate([pvec, cut_p]), lbx=lbx, ubx=ubx, lbg=lbg,
                    ubg=ubg)
        if sol is not None and acc and WARM_MULTIPLIERS:   # from the last primal-dual point
            slv = _fixed_path_solver(ni, d, acc, {**dict(ipopt or {}), **WARM_OPTIONS},
                                     CUTS if repair else 0, sets)
            sol = slv(**args, lam_x0=sol["lam_x"], lam_g0=sol["lam_g"])
        else:
            slv = solver
            sol = solver(**args)
        ok, status, iters = _stats(slv)
        iters_total += max(iters, 0)
        if not ok:
            return MinTimeResult(name, Status.FAILED, None,
                                 solve_time_s=time.perf_counter() - t1, iterations=iters_total,
                                 message=f"IPOPT: {status}" + (f" (repair re-solve {it})"
                                                               if it else ""),
                                 details={**base, "raw": raw})
        xs = np.array(sol["x"]).ravel()
        x0 = xs
        bk = np.concatenate([[0.0], np.maximum(xs[: ni - 1], 0.0), [0.0]])
        sdot = np.sqrt(bk) / lam
        traj = ProfileTrajectory(P, u, sdot)
        rv, ra = interval_ratios(P, u, sdot, bounds)
        over = float(max(np.max(rv), np.max(ra)) - 1.0)
        if raw is None:
            raw = MinTimeResult(name + "-raw", Status.OPTIMAL, traj.duration, traj,
                                time.perf_counter() - t1, iters,
                                f"IPOPT: {status}; raw optimum of the discretised NLP",
                                {**base, "sdot": sdot, "objective": float(sol["f"]),
                                 "overshoot": max(over, 0.0)})
            if not repair:
                break
        # cutting planes: the exact constraint at the worst point of every interval that
        # overshoots; intervals without a free slot get their bounds tightened instead
        bad_v, bad_a = rv > 1.0 + REPAIR_TRIGGER, ra > 1.0 + REPAIR_TRIGGER
        if not np.any(bad_v | bad_a):
            break
        full = used >= CUTS
        again = used > 0                   # overshoots despite a cut: tighten it too
        for kind, bad in (("v", bad_v & ~full), ("a", bad_a & ~full & ~bad_v)):
            idx = np.flatnonzero(bad)
            if idx.size == 0:
                continue
            al, be, ga = worst_rows(P, u, sdot, bounds, idx, kind)
            sc = (1 / lam, 1 / lam ** 2, 1 / lam ** 2)      # to the units of w
            slot = used[idx]
            stride = (3 if acc else 2) * ni
            for j, (c, f) in enumerate(zip((al, be, ga) if acc else (be, ga),
                                           sc if acc else sc[1:])):
                cut_p[slot * stride + j * ni + idx] = c * f
            cut_ub[slot, idx] = 1.0 - REPAIR_MARGIN
            cut_kind[slot, idx] = kind == "v"
            used[idx] += 1
        tighten(fv, fa, np.where(again, rv, 0.0), np.where(again, ra, 0.0))
    if repair and over > RESIDUAL_TOL:
        return MinTimeResult(name, Status.FAILED, None, solve_time_s=time.perf_counter() - t1,
                             iterations=iters_total,
                             message=f"repair did not converge in {max_repairs} re-solves "
                                     f"(still {100 * over:.3g} % over a bound)",
                             details={**base, "raw": raw, "T_raw": raw.T})
    dt = time.perf_counter() - t1
    T = traj.duration
    det = {**base, "sdot": sdot, "objective": float(sol["f"]), "build_time_s": t1 - t0,
           "T_raw": raw.T}
    msg = (f"IPOPT: {status}; {grid} grid of {ni} intervals, acceleration constraints at "
           f"{acc_at}")
    if repair:
        det.update(raw=raw, repair_iterations=it, repair_cost=T / raw.T - 1.0,
                   overshoot_raw=raw.details["overshoot"])
        msg += f", repaired between gridpoints in {it} re-solves"
    else:
        det["overshoot"] = raw.details["overshoot"]
        msg += " (not repaired: bounds hold at the constraint points only)"
    out = MinTimeResult(name, Status.OPTIMAL, T, traj, dt, iters_total, msg, det)
    return verified_or_failed(out, bounds) if repair else out


# ------------------------------------------------------------ velocity only, one solve
#: Upper bound of b = wdot^2 where no velocity bound binds (w scaled: b = O(1)).
B_CAP = 1e20


def _velocity_solver(n: int, ipopt: dict):
    r"""The NLP of :func:`fixed_path_min_time_velocity` for ``n`` intervals: variables
    :math:`b_1 .. b_{N-1}`, the grid steps a parameter, no constraint rows (the caps are
    variable bounds)."""
    ca = _casadi()
    key = ("velocity-caps", n, tuple(sorted(ipopt.items())))
    if key in _SOLVER_CACHE:
        return _SOLVER_CACHE[key]
    ds = ca.SX.sym("ds", n)
    bi = ca.SX.sym("b", n - 1)
    sq = ca.vertcat(0, ca.sqrt(bi), 0)
    nlp = {"x": bi, "p": ds, "f": ca.sum1(2 * ds / (sq[:-1] + sq[1:]))}
    opts = {**IPOPT_DEFAULTS, "ipopt.bound_relax_factor": 0.0, **ipopt}
    solver = ca.nlpsol("verscheure_velocity", "ipopt", nlp, opts)
    if len(_SOLVER_CACHE) > 16:
        _SOLVER_CACHE.clear()
    _SOLVER_CACHE[key] = solver
    return solver


def fixed_path_min_time_velocity(path, bounds: JointBounds, *, n: int = 400,
                                 grid: str = "chebyshev",
                                 ipopt: dict | None = None) -> MinTimeResult:
    r"""Velocity bounds only: Verscheure et al.'s NLP with bounds that hold between the
    gridpoints by construction, solved once by IPOPT.

    The constraint on :math:`b_k` is the cap of
    :func:`~planning.solvers._caps.velocity_caps`: with it the constant-:math:`\ddot u`
    profile keeps every joint velocity within its bound on the whole interval (proof
    there), so no repair re-solve is needed; the cost is a second-order shortfall against
    the exact limit (+1.4e-4 to +2.6e-4 of the closed form on the 2-DoF test cubic at
    ``n=200``).  Every constraint is a variable bound, which IPOPT never violates
    (``bound_relax_factor`` 0).  Where the caps are not available (a path without
    polynomial pieces or with monotone stop points) this is :func:`fixed_path_min_time`
    with its repair (``details["between"]`` says which).

    Returns
    -------
    MinTimeResult
        OPTIMAL with IPOPT's status and iterations; ``details``: ``between``
        ("caps"), ``objective``, ``n``, ``gridpoints`` (u), ``sdot`` (du/dt), ``caps``
        (the caps of :math:`(du/dt)^2` at the nodes), ``time_scale``, ``build_time_s``,
        ``stop_points``, ``s_of_u``.

    Raises
    ------
    InvalidInputError
        ``bounds`` with an acceleration or jerk bound, or of another joint count.
    """
    t0 = time.perf_counter()                # the set-up counts, as before
    S = velocity_setup(path, bounds, n, grid, "casadi fixed path, velocity only",
                       "fixed_path_min_time")
    name = "casadi-fixed-path-velocity"
    path, P, u, caps, lam = S.path, S.P, S.u, S.caps, S.lam
    if caps is None:
        r = fixed_path_min_time(path, bounds, n=n, grid=grid, ipopt=ipopt)
        r.details["between"] = "repair"
        return r
    ni = u.size - 1
    ub = np.minimum(caps[1:-1] * lam ** 2, B_CAP)                # in the units of w
    solver = _velocity_solver(ni, dict(ipopt or {}))
    t1 = time.perf_counter()
    sol = solver(x0=0.5 * ub, p=lam * np.diff(u), lbx=np.zeros(ni - 1), ubx=ub)
    ok, status, iters = _stats(solver)
    base = {"between": "caps", "n": ni, "gridpoints": u, "time_scale": lam, "caps": caps,
            "stop_points": (), "s_of_u": P.s_of_u, "build_time_s": t1 - t0}
    if not ok:
        return MinTimeResult(name, Status.FAILED, None, solve_time_s=time.perf_counter() - t1,
                             iterations=iters, message=f"IPOPT: {status}", details=base)
    b = np.concatenate([[0.0], np.clip(np.array(sol["x"]).ravel(), 0.0, ub), [0.0]])
    sdot = np.sqrt(b) / lam
    traj = caps_profile(path, P, u, sdot)
    return MinTimeResult(name, Status.OPTIMAL, traj.duration, traj,
                         time.perf_counter() - t1, iters,
                         f"IPOPT: {status}; {grid} grid of {ni} intervals, velocity caps that "
                         f"hold between gridpoints (one solve)",
                         {**base, "sdot": sdot, "objective": float(sol["f"])})
