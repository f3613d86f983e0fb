r"""toppra adapter: time-optimal path parametrization (Pham & Pham 2018).

The exam's polynomial path is handed to toppra exactly (a
:class:`toppra.PolynomialPath` built from its coefficients, never a spline
through samples); the output uses ``ParametrizeConstAccel`` (toppra's default
spline parametrizer overshoots velocity bounds by several percent here).

Grid strategy
-------------
toppra's error on this problem is first order in the grid step and is largest
where the optimal :math:`\ddot s` changes fast, near the rest-to-rest ends.  The
default grid clusters points there with Chebyshev spacing
:math:`s_k = (1 - \cos(\pi k/N))/2`, which for the same N is 4x more accurate
than a uniform grid on the exam's path.

toppra is imported lazily: ``import planning`` never loads it.
"""

from __future__ import annotations

import logging
import time

import numpy as np

from ..bounds import JointBounds
from ..errors import InvalidInputError, SolverFailedError
from ..grids import gridpoints
from ..paths import PolynomialPath
from ..results import MinTimeResult, Status
from ..trajectory import ProfileTrajectory


def _toppra():
    try:
        import toppra
        import toppra.algorithm
        import toppra.constraint
    except ImportError as exc:  # pragma: no cover - toppra is a dependency
        raise SolverFailedError("toppra is not installed: pip install toppra") from exc
    logging.getLogger("toppra").setLevel(logging.ERROR)
    return toppra


def toppra_path(path: PolynomialPath):
    r"""The same polynomial as a :class:`toppra.PolynomialPath` (coefficients per joint)."""
    ta = _toppra()
    if not isinstance(path, PolynomialPath):
        raise InvalidInputError("path: toppra adapter needs a PolynomialPath")
    return ta.PolynomialPath(path.coefficients.T.copy())


def toppra_min_time(path: PolynomialPath, bounds: JointBounds, *, n: int | None = None,
                    grid: str = "chebyshev", method: str | None = None,
                    extrapolate: bool = False) -> MinTimeResult:
    r"""Minimum-time rest-to-rest parametrization of ``path`` by TOPP-RA.

    Parameters
    ----------
    n : int, optional
        Grid intervals; default 400 (velocity only) or 1400 (with acceleration).
    grid : {"chebyshev", "uniform"}
    extrapolate : bool
        Also solve on the nested grid of ``n // 2`` intervals and report the
        Richardson estimate :math:`2T_n - T_{n/2}` of the optimum in
        ``details["T_extrapolated"]`` (toppra's error is first order in the grid
        step).  ``T`` and the trajectory stay those of the ``n``-interval solve.
    """
    _toppra()
    import toppra.algorithm as algo
    import toppra.constraint as tc

    if not isinstance(bounds, JointBounds):
        raise InvalidInputError("bounds: expected JointBounds")
    acc = bounds.has_acceleration
    n = (1400 if acc else 400) if n is None else n
    name = method or ("toppra-vel-acc" if acc else "toppra-velocity")
    cons = [tc.JointVelocityConstraint(np.stack([-bounds.v, bounds.v], axis=1))]
    if acc:
        cons.append(tc.JointAccelerationConstraint(np.stack([-bounds.a, bounds.a], axis=1)))
    g = gridpoints(n, grid)
    t0 = time.perf_counter()
    try:
        inst = algo.TOPPRA(cons, toppra_path(path), gridpoints=g)
        _, sd, _ = inst.compute_parameterization(0.0, 0.0)
    except Exception as exc:  # noqa: BLE001 - toppra raises assorted errors
        return MinTimeResult(name, Status.FAILED, None, solve_time_s=time.perf_counter() - t0,
                             message=f"toppra raised {type(exc).__name__}: {exc}")
    code = str(getattr(inst.problem_data, "return_code", ""))
    if sd is None or not np.all(np.isfinite(sd)) or np.any((sd[1:] + sd[:-1]) <= 0):
        return MinTimeResult(name, Status.INFEASIBLE if "Uncontrollable" in code else
                             Status.FAILED, None, solve_time_s=time.perf_counter() - t0,
                             message=f"toppra returned no parametrization ({code})")
    # toppra's ParametrizeConstAccel output (gridpoints, speeds, constant sddot per
    # interval), evaluated by the toolkit's vectorised equivalent; the tests check that
    # toppra's own ParametrizeConstAccel gives the same q(t), q'(t), q''(t)
    traj = ProfileTrajectory(path, g, np.maximum(np.asarray(sd, float), 0.0))
    T = traj.duration
    dt = time.perf_counter() - t0
    extra = {}
    if extrapolate:
        half = toppra_min_time(path, bounds, n=n // 2, grid=grid)
        if half.ok:
            extra = {"T_extrapolated": 2 * T - half.T, "T_half_grid": half.T}
        dt = time.perf_counter() - t0
    return MinTimeResult(name, Status.SUCCESS, T, traj, dt, None,
                         f"TOPP-RA, {grid} grid of {n} intervals, ParametrizeConstAccel",
                         {"n": n, "grid": grid, "return_code": code, "gridpoints": g,
                          "sdot": traj.sdot, **extra})
