r"""toppra adapter: time-optimal path parametrization (Pham & Pham 2018).

Any :class:`~planning.paths.Path` is handed to toppra exactly: a subclass of
toppra's ``AbstractGeometricPath`` evaluates the toolkit's own path (piece by
piece, never a spline through samples), with every breakpoint in the
gridpoints.  A :class:`~planning.paths.CallablePath` works too; the accuracy is
then the grid's (said in ``details["note"]``).  The output is toppra's
``ParametrizeConstAccel`` convention (:class:`~planning.trajectory.ProfileTrajectory`).

What the adapter adds to toppra
-------------------------------
* **Monotone stop points** (all :math:`q_i'` vanish to even order, the path keeps
  its direction) are reparametrised before toppra sees the path, see
  :mod:`planning.solvers._common`; reversals are left alone (the motion stops).
* **Scaling**: toppra works on :math:`w = \lambda u`, :math:`u \in [0, 1]`,
  :math:`\lambda` a rough motion time, and the acceleration rows are divided by
  their bounds, so that tiny and huge bounds give the same relative accuracy.
* **Repair** (default): toppra's constraints hold at the gridpoints only; between
  them the constant-:math:`\ddot s` profile may exceed a bound (by O(h^2), much
  more where the velocity limit curve has a kink).  The overshoot is measured
  in every interval (sampled just inside both ends) and toppra is re-run with
  the bounds of the offending intervals' nodes tightened by the measured ratio,
  until every interval holds; a velocity overshoot above ``CUT_OVER`` (1 %: a spike
  of the limit curve between two nodes) gets a cutting plane instead, the exact
  velocity bound at the interval's worst point as a row of toppra's stage
  (``CutConstraint``, up to ``CUTS`` per interval), as casadi's repair does.  Only
  where it overshoots is the motion slowed; ``details["T_raw"]``,
  ``details["raw"]`` (the unrepaired result) and ``details["repair_cost"]`` show the
  price.  ``repair=False`` returns the raw output.
* Infinite bounds are dropped from toppra's constraints (never a huge number).

Grid strategy: Chebyshev spacing :math:`s_k = (1 - \cos(\pi k/N))/2` clusters
points near the rest-to-rest ends where the optimal :math:`\ddot s` changes fast;
for the same N it is 4x more accurate than a uniform grid on a 2R cubic benchmark path.
The default output with acceleration bounds uses an adaptive grid instead
(``grid="adaptive"``, :func:`~planning.solvers._grids.mixed_grid`): a feasible
constant-:math:`\ddot s` profile is first order in the step wherever an acceleration
bound is active (the active row varies linearly across an interval), so the nodes go
where that loss is large, estimated from a coarse solve.

toppra is imported lazily: ``import planning`` never loads it.
"""

from __future__ import annotations

import logging
import time

import numpy as np

from ..bounds import JointBounds
from ..errors import InvalidInputError, SolverFailedError
from ..grids import gridpoints
from ..paths import as_path
from ..results import MinTimeResult, Status
from ..trajectory import ProfileTrajectory
from ._arc import ARC_TRIAL_N, arc_path
from ._caps import (
    caps_profile,
    velocity_setup,
)
from ._common import (
    CALLABLE_NOTE,
    REPAIR_MARGIN,
    RESIDUAL_TOL,
    check_inputs,
    grid_with_breakpoints,
    interval_ratios,
    node_factors,
    solver_path,
    spread_to_neighbours,
    tighten,
    time_scale,
    verified_or_failed,
    worst_rows,
)
from ._grids import (
    coarse_grid,
    graded_grid,
    mixed_grid,
    refine_grid,
    reversal_points_u,
)

#: Cap of toppra's x = wdot^2 where no velocity bound applies (w scaled: x = O(1)).
X_CAP = 1e8
#: acc_at="midpoint": an interval whose peak/bound exceeds 1 + this gets the rows at both
#: ends; below it its bounds are tightened.  Measured on a 2R cubic benchmark path (n=400): the raw
#: midpoint optimum is +1.7e-6 (second order; "ends": +3.6e-4), but repaired it is +3.9e-4
#: with 1e-7 (every acceleration-active interval switches: the "ends" result), +4.9e-4 with
#: 1e-3 and FAILED with 1e-2 (tightening by the squared ratio is too crude for that).
SWITCH_TO_ENDS = 1e-7


#: An acceleration row whose bound, after the row is scaled to a unit normal, exceeds this
#: can never bind (toppra's seidel LP keeps :math:`|u|, x \le 10^8`): it is dropped.
ROW_DROP = 1.5e8


def unit_rows(a: np.ndarray, b: np.ndarray):
    r"""toppra's canonical form of the rows :math:`|a u + b x| \le 1` (per stage and
    column), each scaled to a unit normal :math:`\|(a, b)\| = 1` with bound
    :math:`1/\|(a, b)\|` (carried in ``c``; ``F`` the identity, ``h`` 0).

    toppra's seidel LP (``cy_seidel_solverwrapper``) is not scale-invariant: it walks along
    the first violated row with the unnormalised tangent :math:`(-b, a)` and fails (NaN:
    "not controllable") when the walk reaches its internal bound ``INF`` = 1e10 before
    the variable bounds (1e8); parallel rows are told apart by an absolute 1e-10.  With
    bounds 1e3 apart a row's norm was ~5e-4 (random_problems(7, 30) s7_28, a joint with
    :math:`q' \approx 0` there): 1e8 / 5e-4 > 1e10.  With unit normals that walk is a
    distance (<= 3e8); a row too far away to bind (``ROW_DROP``) is replaced by
    :math:`0 \le 1`.  The feasible set is unchanged."""
    A = np.concatenate([a, -a], axis=1)
    B = np.concatenate([b, -b], axis=1)
    nrm = np.hypot(A, B)
    keep = nrm * ROW_DROP > 1.0
    s = np.where(keep, 1.0 / np.where(keep, nrm, 1.0), 0.0)
    A, B = A * s, B * s
    c = np.where(keep, -s, -1.0)
    return A, B, c, np.eye(A.shape[1]), np.zeros(A.shape[1]), None, None


def _toppra():
    try:
        import toppra
        import toppra.algorithm
        import toppra.constraint
    except ImportError as exc:  # pragma: no cover - toppra is a dependency
        raise SolverFailedError("toppra is not installed: pip install toppra") from exc
    logging.getLogger("toppra").setLevel(logging.ERROR)
    return toppra


def _classes():
    r"""toppra subclasses, built on first use (toppra imported lazily)."""
    if "path" in _CLASSES:
        return _CLASSES
    ta = _toppra()
    from toppra.constraint import DiscretizationType, LinearConstraint

    class ToolkitPath(ta.interpolator.AbstractGeometricPath):
        r"""A toolkit path as a toppra geometric path on :math:`[0, \lambda]`."""

        def __init__(self, P, lam: float = 1.0):
            self.P, self.lam = P, float(lam)

        def __call__(self, path_positions, order=0):
            w = np.asarray(path_positions, float)
            out = self.P(w / self.lam, order) / self.lam ** order
            return out

        @property
        def dof(self):
            return self.P.dof

        @property
        def path_interval(self):
            return np.array([0.0, self.lam])

    class VelocityConstraint(LinearConstraint):
        r""":math:`x_k \le f_k^2 \min_i V_i^2 / q_i'(s_k)^2` (finite V only)."""

        def __init__(self, v, f):
            super().__init__()
            self.v, self.f, self.dof = np.asarray(v, float), np.asarray(f, float), len(v)

        def get_dof(self):
            return self.dof

        def compute_constraint_params(self, path, gridpoints, *args, **kwargs):
            d1 = np.abs(path(gridpoints, 1)).reshape(-1, self.dof)
            with np.errstate(divide="ignore", invalid="ignore"):
                r = np.where(d1 > 0, (self.v / d1) ** 2, np.inf)
            xmax = np.minimum(np.min(r, axis=1) * self.f ** 2, X_CAP)
            xb = np.stack([np.zeros_like(xmax), xmax], axis=1)
            return None, None, None, None, None, None, xb

    class AccelerationConstraint(LinearConstraint):
        r""":math:`|q_i' u + q_i'' x| / A_i \le f_k` for the joints with a finite A, at
        both ends of each interval (toppra's interpolation scheme, but with the
        path's one-sided derivatives: the right end of an interval that ends at a
        breakpoint uses the left limit, where :math:`q''` may jump)."""

        def __init__(self, a, f, mid=None):
            super().__init__()
            a = np.asarray(a, float)
            self.mid = mid
            self.mask = np.isfinite(a)
            self.a, self.f, self.dof = a, np.asarray(f, float), len(a)
            self.identical = True
            self.set_discretization_type(DiscretizationType.Interpolation)

        def get_dof(self):
            return self.dof

        def compute_constraint_params(self, path, gridpoints, *args, **kwargs):
            g = np.asarray(gridpoints, float)
            scale = 1.0 / (self.a[self.mask][None, :] * self.f[:, None])

            def rows(x, order):
                return path(x, order).reshape(-1, self.dof)[:, self.mask]

            p1, p2 = rows(g, 1) * scale, rows(g, 2) * scale
            gl = g[1:] - 1e-9 * np.diff(g)                    # left limits at nodes 1..N
            l1, l2 = rows(gl, 1) * scale[1:], rows(gl, 2) * scale[1:]
            d = int(np.sum(self.mask))
            dl = np.diff(g)[:, None]
            a = np.zeros((g.size, 2 * d))
            b = np.zeros((g.size, 2 * d))
            a[:, :d], b[:, :d] = p1, p2
            a[:-1, d:] = l1 + 2 * dl * l2
            b[:-1, d:] = l2
            a[-1, d:], b[-1, d:] = a[-1, :d], b[-1, :d]
            if self.mid is not None and np.any(self.mid):
                # intervals in self.mid: the row at the interval midpoint instead (second
                # order: the secant slope a_k is the derivative of b there)
                k = np.flatnonzero(self.mid)
                gm = 0.5 * (g[k] + g[k + 1])
                m1, m2 = rows(gm, 1) * scale[k], rows(gm, 2) * scale[k]
                a[k, :d] = m1 + dl[k] * m2
                b[k, :d] = m2
                a[k, d:], b[k, d:] = a[k, :d], b[k, :d]
            return unit_rows(a, b)

    class CapConstraint(LinearConstraint):
        r""":math:`0 \le x_k \le` ``caps[k]`` at the gridpoints (given numbers)."""

        def __init__(self, caps, dof):
            super().__init__()
            self.caps, self.dof = np.asarray(caps, float), dof

        def get_dof(self):
            return self.dof

        def compute_constraint_params(self, path, gridpoints, *args, **kwargs):
            xb = np.stack([np.zeros_like(self.caps), self.caps], axis=1)
            return None, None, None, None, None, None, xb

    class CutConstraint(LinearConstraint):
        r"""Repair's velocity cuts: :math:`|a_{kr} u + b_{kr} x| \le 1` at stage k (rows r),
        each the exact velocity bound of interval k at its worst point (linear in the
        stage's variables, :math:`x_{k+1} = x_k + 2 \Delta_k u`; the row is never
        negative there, so only its upper side can bind); unused slots are zero rows
        (dropped by unit_rows)."""

        def __init__(self, a, b, dof):
            super().__init__()
            self.a, self.b, self.dof = np.asarray(a, float), np.asarray(b, float), dof
            self.identical = True
            self.set_discretization_type(DiscretizationType.Collocation)

        def get_dof(self):
            return self.dof

        def compute_constraint_params(self, path, gridpoints, *args, **kwargs):
            return unit_rows(self.a, self.b)

    _CLASSES.update(path=ToolkitPath, vel=VelocityConstraint, acc=AccelerationConstraint,
                    cap=CapConstraint, cut=CutConstraint)
    return _CLASSES


_CLASSES: dict = {}
#: Most repair re-solves by default.  Measured on the blind set random_problems(8, 30):
#: the 7-DoF Hermite s8_26 at the default (adaptive, 2375 intervals) is still 0.153 % over
#: after 6 re-solves, 0.006 % after 10, and converges in 16 (+1.1e-4, verified); the
#: re-solves stop as soon as the profile holds, so only such slow cases pay.
MAX_REPAIRS = 16
#: Default grid intervals with acceleration bounds (adaptive grid).
N_ACC = 2500
#: Velocity cutting planes per interval that repair may add (then it tightens the
#: interval's velocity bounds).
CUTS = 3
#: A velocity overshoot (peak/bound - 1) above this gets a cutting plane, a smaller one
#: a tightened bound.  Tightening by the squared ratio (``tighten``) costs about the
#: overshoot and converges in one re-solve where it is small (the 2-DoF test cubic, V+A: 405
#: intervals up to 1.6e-5 over); where the limit curve spikes between two nodes (a joint
#: with q' ~ 0 and a bound 1e3 smaller than the others': 24x over on random_problems(144,
#: 30) s144_24, velocity only) it slowed the motion by 4 %, a cut there by 0.3 %.
CUT_OVER = 1e-2


#: Why a failed toppra solve is FAILED, never INFEASIBLE: its "not controllable" is a
#: numerical failure of its LPs on these problems.
NOT_INFEASIBLE = ("a rest-to-rest problem with positive bounds is always feasible (slowly "
                  "enough), so this is a numerical failure, not infeasibility")


def toppra_path(path, lam: float = 1.0):
    r"""``path`` as a toppra ``AbstractGeometricPath`` on :math:`[0, \lambda]` (exact: it
    evaluates the toolkit's path; monotone stop points reparametrised)."""
    P = solver_path(as_path(path))
    return _classes()["path"](P, lam)


def _solve_once(tp, g_w, bounds: JointBounds, fv_nodes, fa_nodes, mid=None, cuts=None):
    import toppra.algorithm as algo

    C = _classes()
    cons = [C["vel"](bounds.v, fv_nodes)]
    if bounds.has_acceleration:
        cons.append(C["acc"](bounds.a, fa_nodes, mid))
    if cuts is not None:
        cons.append(C["cut"](*cuts, bounds.n))
    inst = algo.TOPPRA(cons, tp, gridpoints=g_w)
    _, sd, _ = inst.compute_parameterization(0.0, 0.0)
    return sd, str(getattr(inst.problem_data, "return_code", ""))


def _adaptive_grid(P, bounds: JointBounds, n: int) -> np.ndarray | None:
    r"""The adaptive grid of about ``n`` intervals from a raw solve on
    :func:`~planning.solvers._grids.coarse_grid` (see
    :func:`~planning.solvers._grids.mixed_grid`).  None if the coarse solve fails."""
    g0 = coarse_grid(P, n)
    lam = time_scale(P, bounds, g0)
    ones = np.ones(g0.size)
    try:
        sd, _ = _solve_once(_classes()["path"](P, lam), lam * g0, bounds, ones, ones)
    except Exception:  # noqa: BLE001 - toppra raises assorted errors; the caller falls back
        return None
    if sd is None or not np.all(np.isfinite(sd)) or np.any((sd[1:] + sd[:-1]) <= 0):
        return None
    return mixed_grid(P, g0, np.maximum(np.asarray(sd, float), 0.0) / lam, bounds, n)


def toppra_min_time(path, bounds: JointBounds, *, n: int | None = None,
                    grid: str | None = None, method: str | None = None,
                    extrapolate: bool = False, repair: bool = True,
                    max_repairs: int = MAX_REPAIRS,
                    refine: bool = False, arc: bool | str = True,
                    acc_at: str = "ends") -> MinTimeResult:
    r"""Minimum-time rest-to-rest parametrization of ``path`` by TOPP-RA.

    Parameters
    ----------
    path : Path
        Exact (polynomial pieces) or a :class:`~planning.paths.CallablePath`.
    bounds : JointBounds
        One bound per joint (``InvalidInputError`` otherwise); ``inf`` drops a bound.
    n : int, optional
        Grid intervals before the breakpoints are added; default 400 (velocity
        only) or ``N_ACC`` = 2500 (with acceleration).
    grid : {"adaptive", "chebyshev", "uniform"}, optional
        Default: "adaptive" when ``n`` is not given, with acceleration bounds and no
        monotone stop (the default output); "chebyshev" otherwise.  "adaptive":
        a raw solve on a Chebyshev grid of ``max(100, n / 10)`` intervals, then a grid
        of ``n / 4`` Chebyshev nodes merged with that coarse grid's intervals split in
        proportion to their estimated loss (:func:`~planning.solvers._grids.mixed_grid`):
        the nodes go where an acceleration bound is active and the exact
        :math:`\dot u^2` is curved, at switches, and on velocity-limited arcs.  The
        feasible constant-:math:`\ddot u` profile is first order in h; on the 2-DoF test cubic
        a Chebyshev grid of 1400 intervals lost 8e-5 of its total 1.0e-4 on the last
        braking arc.  Measured there (raw): 1425 adaptive intervals +5.6e-5, 1425
        Chebyshev +1.0e-4; default (2375 adaptive, repaired) +3.9e-5.
    extrapolate : bool
        Also solve on ``n // 2`` intervals and report the Richardson estimate
        :math:`2T_n - T_{n/2}` of the raw optimum in ``details["T_extrapolated"]``
        (both raw solves on Chebyshev grids when ``grid`` is "adaptive").
    repair : bool
        Re-solve with locally tightened bounds until the profile holds between
        gridpoints (default).  ``False``: toppra's raw output.
    max_repairs : int
        Most re-solves (default ``MAX_REPAIRS`` = 16); if the profile still overshoots
        the status is FAILED.
    acc_at : {"ends", "midpoint"}
        Where the acceleration rows are imposed: at both ends of every interval
        (default, toppra's interpolation scheme, first order) or at the interval
        midpoints (second order raw, but it overshoots between gridpoints; repair
        switches the overshooting intervals to "ends", see SWITCH_TO_ENDS).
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
        ``details``: ``n`` (intervals actually used), ``grid``, ``gridpoints`` (in
        :math:`u`), ``sdot`` (:math:`du/dt`), ``return_code``, ``T_raw``,
        ``raw`` (unrepaired MinTimeResult, with ``repair``), ``repair_iterations``,
        ``repair_cost`` (T / T_raw - 1), ``overshoot_raw`` (largest peak/bound - 1
        between gridpoints before repair), ``stop_points`` (monotone stops
        reparametrised, in s), ``s_of_u`` (map back to the path parameter),
        ``time_scale``, ``note`` (callable paths), ``fallback`` (why the adaptive grid
        was replaced by the Chebyshev grid of ``n``, if it was).  FAILED (T None) when
        toppra returns no parametrization on either grid or the repair does not
        converge; never INFEASIBLE (``NOT_INFEASIBLE``).
    """
    path = check_inputs(path, bounds, "toppra")
    _classes()
    acc = bounds.has_acceleration
    default_n = n is None         # the default output: adaptive grid (V+A)
    n = (N_ACC if acc else 400) if n is None else int(n)
    name = method or ("toppra-vel-acc" if acc else "toppra-velocity")
    t0 = time.perf_counter()
    P = solver_path(path)
    if acc and arc:        # b smooth next to monotone stop windows (_arc)
        P = arc_path(P, bounds, arc, trial=lambda a, p=P.path: toppra_min_time(
            p, bounds, n=ARC_TRIAL_N, grid="chebyshev", arc=a))
    # the adaptive indicator assumes a smooth optimum; in a monotone stop's window q'' is
    # singular and refining there makes the profile slower (s5_25: +1.1 % on the Chebyshev
    # grid of 400, +10.9 % adaptive), so paths with such stops keep the Chebyshev grid
    grid = (("adaptive" if acc and not P.stops and default_n else "chebyshev")
            if grid is None else grid)
    g = None
    if grid == "adaptive":
        if not acc:
            raise InvalidInputError("grid: 'adaptive' needs acceleration bounds (its "
                                    "indicator is the acceleration rows' variation)")
        g = _adaptive_grid(P, bounds, n)
        if g is None:                  # the coarse solve failed: the Chebyshev grid
            grid = "chebyshev"
    if g is None and refine:   # stop points as nodes, the breakpoints, local bisection
        g = grid_with_breakpoints(graded_grid(gridpoints(n, grid), reversal_points_u(P),
                                            levels=0), P.breakpoints)
        g = refine_grid(P, g, bounds)
    elif g is None:
        g = grid_with_breakpoints(gridpoints(n, grid), P.breakpoints)
    lam = time_scale(P, bounds, g)
    tp = _classes()["path"](P, lam)
    ni = g.size - 1
    fv, fa = np.ones(ni), np.ones(ni)
    mid = np.full(ni, acc_at == "midpoint")
    used = np.zeros(ni, int)                    # repair's velocity cuts per interval
    cut_a, cut_b = np.zeros((ni, CUTS)), np.zeros((ni, CUTS))
    base = {"n": ni, "grid": grid, "gridpoints": g, "time_scale": lam,
            "stop_points": tuple(st.s for st in P.stops), "s_of_u": P.s_of_u}
    if not P.exact:
        base["note"] = CALLABLE_NOTE

    def fail(status, msg, extra=None):
        return MinTimeResult(name, status, None, solve_time_s=time.perf_counter() - t0,
                             message=msg, details={**base, **(extra or {})})

    raw = None
    code = ""
    for it in range(max_repairs + 1):  # noqa: B007 - it is reported after the loop
        # the cuts in use, at 1 - REPAIR_MARGIN of their bound, tightened with their
        # interval's velocity bounds
        m = int(used.max())
        fk = (fv[:, None] ** 2) * (1.0 - REPAIR_MARGIN)
        cuts = (np.vstack([cut_a[:, :m] / fk, np.zeros((1, m))]),
                np.vstack([cut_b[:, :m] / fk, np.zeros((1, m))])) if m else None
        try:
            sd, code = _solve_once(tp, lam * g, bounds, node_factors(fv), node_factors(fa),
                                   mid, cuts)
        except Exception as exc:  # noqa: BLE001 - toppra raises assorted errors
            return fail(Status.FAILED, f"toppra raised {type(exc).__name__}: {exc}")
        if sd is None or not np.all(np.isfinite(sd)) or np.any((sd[1:] + sd[:-1]) <= 0):
            if raw is None and grid == "adaptive":    # another grid, before giving up
                r = toppra_min_time(path, bounds, n=n, grid="chebyshev", method=method,
                                    extrapolate=extrapolate, repair=repair,
                                    max_repairs=max_repairs, arc=arc, acc_at=acc_at)
                r.details["fallback"] = f"the adaptive grid's solve failed ({code})"
                return r
            return fail(Status.FAILED, f"toppra returned no parametrization ({code}); "
                        + NOT_INFEASIBLE)
        sdot = np.maximum(np.asarray(sd, float), 0.0) / lam
        traj = ProfileTrajectory(P, g, sdot)
        rv, ra = interval_ratios(P, g, sdot, bounds)
        over = float(max(np.max(rv), np.max(ra)) - 1.0)
        if raw is None:
            raw = MinTimeResult(name + "-raw", Status.SUCCESS, traj.duration, traj,
                                time.perf_counter() - t0, None,
                                f"TOPP-RA raw output, {grid} grid of {ni} intervals",
                                {**base, "sdot": sdot, "return_code": code,
                                 "overshoot": max(over, 0.0)})
            if not repair:
                break
        # an interval with midpoint rows that overshoots gets the rows at both ends (as do
        # its neighbours); one that already has them gets its acceleration bounds
        # tightened.  A velocity overshoot above CUT_OVER gets a cutting plane: the exact
        # bound at the interval's worst point (as casadi's repair); a smaller one, or one
        # on an interval whose CUTS slots are used, gets its velocity bounds tightened
        switch = (ra > 1.0 + SWITCH_TO_ENDS) & mid
        if np.any(switch):
            mid[switch] = False
            mid[1:] &= ~switch[:-1]
            mid[:-1] &= ~switch[1:]
        cut = (rv > 1.0 + CUT_OVER) & (used < CUTS)
        idx = np.flatnonzero(cut)
        if idx.size:
            _, be, ga = worst_rows(P, g, sdot, bounds, idx, "v")
            # in toppra's stage variables (w = lam u): u_k = d(b_w)/(2 dw), x_k = b_w at
            # node k, b_w at node k + 1 = x_k + 2 dw_k u_k
            dw = lam * (g[idx + 1] - g[idx])
            cut_a[idx, used[idx]] = 2.0 * dw * ga / lam ** 2
            cut_b[idx, used[idx]] = (be + ga) / lam ** 2
            used[idx] += 1
        if not (tighten(fv, fa, np.where(cut, 0.0, rv), np.where(switch, 0.0, ra))
                or np.any(switch) or idx.size):
            break
        spread_to_neighbours(fv)
        spread_to_neighbours(fa)
    if repair and over > RESIDUAL_TOL:
        return fail(Status.FAILED, f"repair did not converge in {max_repairs} re-solves "
                    f"(still {100 * over:.3g} % over a bound between gridpoints)",
                    {"raw": raw, "T_raw": raw.T})
    if not repair:
        res = raw
        out = MinTimeResult(name, Status.SUCCESS, res.T, res.trajectory,
                            time.perf_counter() - t0, None,
                            res.message + " (not repaired: bounds hold at gridpoints only)",
                            {**res.details, "T_raw": res.T})
    else:
        T = traj.duration
        out = MinTimeResult(name, Status.SUCCESS, T, traj, time.perf_counter() - t0, None,
                            f"TOPP-RA, {grid} grid of {ni} intervals, ParametrizeConstAccel, "
                            f"repaired between gridpoints in {it} re-solves",
                            {**base, "sdot": sdot, "return_code": code, "T_raw": raw.T,
                             "raw": raw, "repair_iterations": it,
                             "repair_cost": T / raw.T - 1.0,
                             "overshoot_raw": raw.details["overshoot"]})
    if extrapolate:
        # Richardson needs grids of one family: the adaptive grid's two solves are not
        # (each is refined by its own coarse solve), so both are Chebyshev there
        fixed = "chebyshev" if grid == "adaptive" else grid
        half = toppra_min_time(path, bounds, n=n // 2, grid=fixed, repair=False)
        T_raw = out.details["T_raw"] if fixed == grid else toppra_min_time(
            path, bounds, n=n, grid=fixed, repair=False).T
        if half.ok and T_raw is not None:
            out.details.update(T_extrapolated=2 * T_raw - half.T, T_half_grid=half.T)
        out = MinTimeResult(out.method, out.status, out.T, out.trajectory,
                            time.perf_counter() - t0, None, out.message, out.details)
    return verified_or_failed(out, bounds) if repair else out


def _lean_toppra():
    r"""``toppra.algorithm.TOPPRA`` with its two per-stage steps without their Python
    overhead (built on first use).

    ``_one_step`` (backward pass) and ``_forward_step`` make the same calls of the
    solver wrapper's ``solve_stagewise_optim``, in the same order and with the same
    arguments (the objective vectors are built once per instance instead of once per
    stage), and return the same values: the parametrisation is bit-identical (tested
    against ``TOPPRA``); toppra's own passes (``compute_controllable_sets``,
    ``compute_parameterization``) run unchanged.  Measured on the 2-DoF test path, 200
    intervals (loaded machine): 15.0 -> 8.2 ms CPU per ``compute_parameterization``.
    """
    hit = _CLASSES.get("lean")
    if hit is not None:
        return hit
    _toppra()
    import toppra.algorithm as algo

    nan2 = (np.nan, np.nan)

    class LeanTOPPRA(algo.TOPPRA):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            sw = self.solver_wrapper
            nv = sw.get_no_vars()
            up = np.zeros(nv)
            up[0], up[1] = 1e-9, -1
            self._g_up, self._g_down = up, -up
            d = np.asarray(sw.get_deltas())
            fw = np.zeros((d.size, nv))
            fw[:, 1] = -1
            fw[:, 0] = -2 * d
            self._g_fw = fw
            self._solve = sw.solve_stagewise_optim

        def _one_step(self, i, K_next):
            lo, hi = K_next[0], K_next[1]
            if lo != lo or hi != hi or i < 0 or i > self._N:
                return nan2
            x_upper = self._solve(i, None, self._g_up, np.nan, np.nan, lo, hi)[1]
            x_lower = self._solve(i, None, self._g_down, np.nan, np.nan, lo, hi)[1]
            return x_lower, x_upper             # toppra assigns it to a row of K

        def _forward_step(self, i, x, K_next):
            if x is None or i < 0 or i > self._N or x != x:
                return np.array(nan2)
            return self._solve(i, None, self._g_fw[i], x, x, K_next[0], K_next[1])

    _CLASSES["lean"] = LeanTOPPRA
    return LeanTOPPRA


def toppra_min_time_velocity(path, bounds: JointBounds, *, n: int = 400,
                             grid: str = "chebyshev") -> MinTimeResult:
    r"""Velocity bounds only: TOPP-RA once, with bounds on :math:`x = \dot w^2` at the
    gridpoints that hold between them by construction.

    The bound at each gridpoint is the cap of
    :func:`~planning.solvers._caps.velocity_caps` (toppra's constant-:math:`\ddot s`
    profile then keeps every joint velocity within its bound on the whole interval;
    proof there), so no repair re-solve is needed; the cost is a second-order shortfall
    against the exact limit (+1.4e-4 to +2.6e-4 of the closed form on the 2-DoF test cubic at
    ``n=200``).  Where the caps are not available (a path without polynomial pieces or
    with monotone stop points) this is :func:`toppra_min_time` with its repair
    (``details["between"]`` says which).

    Returns
    -------
    MinTimeResult
        SUCCESS; ``details``: ``between`` ("caps"), ``n``, ``grid``, ``gridpoints``
        (u), ``sdot`` (du/dt), ``caps`` (the caps of :math:`(du/dt)^2` at the nodes),
        ``return_code``, ``time_scale``, ``stop_points``, ``s_of_u``.

    Raises
    ------
    InvalidInputError
        ``bounds`` with an acceleration or jerk bound, or of another joint count.
    """
    t0 = time.perf_counter()                # the set-up counts, as before
    S = velocity_setup(path, bounds, n, grid, "toppra, velocity only", "toppra_min_time")
    C = _classes()
    name = "toppra-velocity"
    path, P, g, caps, lam = S.path, S.P, S.u, S.caps, S.lam
    if caps is None:
        r = toppra_min_time(path, bounds, n=n, grid=grid)
        r.details["between"] = "repair"
        return r
    base = {"between": "caps", "n": g.size - 1, "grid": grid, "gridpoints": g,
            "time_scale": lam, "caps": caps, "stop_points": (), "s_of_u": P.s_of_u}

    def fail(status, msg):
        return MinTimeResult(name, status, None, solve_time_s=time.perf_counter() - t0,
                             message=msg, details=base)

    try:
        inst = _lean_toppra()([C["cap"](np.minimum(caps * lam ** 2, X_CAP), P.dof)],
                              C["path"](P, lam), gridpoints=lam * g)
        _, sd, _ = inst.compute_parameterization(0.0, 0.0)
    except Exception as exc:  # noqa: BLE001 - toppra raises assorted errors
        return fail(Status.FAILED, f"toppra raised {type(exc).__name__}: {exc}")
    code = str(getattr(inst.problem_data, "return_code", ""))
    if sd is None or not np.all(np.isfinite(sd)) or np.any((sd[1:] + sd[:-1]) <= 0):
        return fail(Status.FAILED, f"toppra returned no parametrization ({code}); "
                    + NOT_INFEASIBLE)
    # toppra's x = sd^2 may exceed a cap by its LP's rounding: clip to the caps
    sdot = np.minimum(np.maximum(np.asarray(sd, float), 0.0) / lam, np.sqrt(caps))
    traj = caps_profile(path, P, g, sdot)
    return MinTimeResult(name, Status.SUCCESS, traj.duration, traj, time.perf_counter() - t0,
                         None, f"TOPP-RA, {grid} grid of {g.size - 1} intervals, "
                         f"ParametrizeConstAccel, velocity caps that hold between gridpoints "
                         f"(one solve)", {**base, "sdot": sdot, "return_code": code})
