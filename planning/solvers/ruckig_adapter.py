r"""ruckig adapter: jerk-limited profiles (Berscheid & Kroeger 2021).

Two uses:

* :func:`ruckig_path_timing`: a jerk-limited timing law :math:`s(t)` along a fixed
  path, with path-speed, -acceleration and -jerk limits derived from the joint
  bounds so that the joint bounds *provably* hold (triangle inequality on
  :math:`\dot q = q'\dot s`, :math:`\ddot q = q''\dot s^2 + q'\ddot s`,
  :math:`\dddot q = q'''\dot s^3 + 3q''\dot s\ddot s + q'\dddot s` with the
  path's exact maxima of :math:`|q^{(k)}|`).  The split of the budgets is
  optimised by a bounded scalar search over the speed fraction.
* :func:`ruckig_joint_space`: point-to-point in joint space at rest with phase
  synchronisation: a **straight joint path that ignores the Cartesian tangents**.

A dropped constraint is passed to ruckig as ``inf``, never as a huge number;
``RuckigError`` becomes :class:`~planning.errors.SolverFailedError`.
ruckig is imported lazily.
"""

from __future__ import annotations

import time

import numpy as np
from scipy.interpolate import PPoly
from scipy.optimize import minimize_scalar

from kinematics.validation import as_array

from ..bounds import JointBounds
from ..errors import InvalidInputError, SolverFailedError
from ..paths import exact_pieces, real_roots
from ..results import MinTimeResult, Status
from ..trajectory import FunctionTrajectory, ppoly_trajectory
from ._common import check_inputs


def _ruckig():
    try:
        import ruckig
    except ImportError as exc:  # pragma: no cover - ruckig is a dependency
        raise SolverFailedError("ruckig is not installed: pip install ruckig") from exc
    return ruckig


def _solve(start, goal, v, a, j, sync: bool):
    rk = _ruckig()
    n = len(start)
    inp = rk.InputParameter(n)
    inp.current_position, inp.target_position = list(start), list(goal)
    inp.current_velocity = inp.current_acceleration = [0.0] * n
    inp.target_velocity = inp.target_acceleration = [0.0] * n
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = list(v), list(a), list(j)
    if sync:
        inp.synchronization = rk.Synchronization.Phase
    otg, traj = rk.Ruckig(n), rk.Trajectory(n)
    try:
        res = otg.calculate(inp, traj)
    except rk.RuckigError as exc:
        raise SolverFailedError(f"ruckig rejected the input: {exc}") from exc
    if res not in (rk.Result.Working, rk.Result.Finished):
        raise SolverFailedError(f"ruckig failed: {res}")
    return traj


def _to_ppoly(traj) -> PPoly:
    r"""Exact piecewise-cubic representation of a ruckig trajectory (rest start).

    Each degree of freedom's profile has 7 phases of constant jerk ``prof.j[k]``
    starting from the state ``(prof.p[k], prof.v[k], prof.a[k])``; the union of all
    phase boundaries is the breakpoint set (zero-length phases drop out)."""
    knots = {0.0, float(traj.duration)}
    per_dof = []
    for prof in traj.profiles[0]:
        t = np.concatenate([[0.0], np.cumsum(prof.t)])
        knots.update(float(x) for x in t if x < traj.duration)
        per_dof.append((t, prof))
    x = np.array(sorted(knots))
    c = np.zeros((4, x.size - 1, len(per_dof)))
    for d, (t, prof) in enumerate(per_dof):
        for k in range(x.size - 1):
            a0 = x[k]
            ph = int(np.clip(np.searchsorted(t, a0, side="right") - 1, 0, 6))
            dt = a0 - t[ph]
            j, a, v, p = prof.j[ph], prof.a[ph], prof.v[ph], prof.p[ph]
            # state at a0, then the cubic with constant jerk j
            pa = p + v * dt + a * dt**2 / 2 + j * dt**3 / 6
            va = v + a * dt + j * dt**2 / 2
            aa = a + j * dt
            c[:, k, d] = [j / 6, aa / 2, va, pa]
    return PPoly(c, x)


def ruckig_joint_space(q_a, q_b, bounds: JointBounds) -> MinTimeResult:
    r"""Time-optimal jerk-limited rest-to-rest motion in joint space, phase-synchronised.

    The result follows the **straight joint path** from ``q_a`` to ``q_b``: it
    ignores any Cartesian departure/arrival tangent.
    """
    if not isinstance(bounds, JointBounds):
        raise InvalidInputError(f"bounds: expected JointBounds, got {type(bounds).__name__}")
    q_a = as_array("q_a", q_a, shape=(bounds.n,))
    q_b = as_array("q_b", q_b, shape=(bounds.n,))
    t0 = time.perf_counter()
    try:
        traj = _solve(q_a, q_b, bounds.v, bounds.a, bounds.j, sync=True)
    except SolverFailedError as exc:
        return MinTimeResult("ruckig-joint-space", Status.FAILED, None,
                             solve_time_s=time.perf_counter() - t0, message=str(exc))
    dt = time.perf_counter() - t0
    pp = _to_ppoly(traj)
    return MinTimeResult("ruckig-joint-space", Status.SUCCESS, float(traj.duration),
                         ppoly_trajectory(pp), dt, None,
                         "ruckig, phase synchronisation: straight joint path, ignores tangents",
                         {"path": "straight joint path (tangents ignored)"})


#: Sub-intervals per path piece on which the path's derivative maxima are taken.
CELLS_PER_PIECE = 32


def _cell_maxima(path, cells: int = CELLS_PER_PIECE) -> np.ndarray:
    r"""Exact :math:`\max |q_i^{(k)}|` on each of ``cells`` equal sub-intervals of every
    piece: array ``(3, n_cells, dof)`` for k = 1, 2, 3 (ends and interior critical
    points of each sub-interval)."""
    pieces = exact_pieces(path, "ruckig along the path")
    out = []
    for p in pieces:
        h = p.s_b - p.s_a
        edges = np.linspace(0.0, h, cells + 1)
        M = np.zeros((3, cells, p.coef.shape[1]))
        for i in range(p.coef.shape[1]):
            for k in (1, 2, 3):
                f = p.joint(i, k)
                crit = np.array(real_roots(p.joint(i, k + 1), 0.0, h))
                vals_e = np.abs(f(edges))
                m = np.maximum(vals_e[:-1], vals_e[1:])
                if crit.size:
                    cell = np.clip(np.searchsorted(edges, crit) - 1, 0, cells - 1)
                    np.maximum.at(m, cell, np.abs(f(crit)))
                M[k - 1, :, i] = m
        out.append(M)
    return np.concatenate(out, axis=1)


def path_limits(path, bounds: JointBounds, fraction: float, maxima=None):
    r"""Path limits :math:`(\dot s_{max}, \ddot s_{max}, \dddot s_{max})` that imply the joint
    bounds, with :math:`\dot s_{max}` a ``fraction`` of its velocity-only maximum.

    The triangle inequalities :math:`|q_i''|\dot s^2 + |q_i'|\ddot s \le A_i` and
    :math:`|q_i^{(3)}|\dot s^3 + 3|q_i''|\dot s\ddot s + |q_i'|\dddot s \le J_i` are imposed
    on every sub-interval with that sub-interval's exact maxima of :math:`|q_i^{(k)}|`
    (``maxima`` from :func:`_cell_maxima`): provably safe, and less conservative
    than path-wide maxima when :math:`q'` and :math:`q''` peak in different places.
    """
    M1, M2, M3 = _cell_maxima(path) if maxima is None else maxima
    v, a, j = bounds.v, bounds.a, bounds.j
    with np.errstate(divide="ignore", invalid="ignore"):
        vmax = np.where(M1 > 0, v / M1, np.inf)
        sd = fraction * float(np.min(vmax))
        need_a = M2 * sd ** 2
        ra = np.where(M1 > 0, (a - need_a) / M1, np.where(need_a <= a, np.inf, -np.inf))
        sdd = float(np.min(ra))
        need_j = M3 * sd ** 3 + 3 * M2 * sd * sdd
        rj = np.where(M1 > 0, (j - need_j) / M1, np.where(need_j <= j, np.inf, -np.inf))
        sddd = float(np.min(np.nan_to_num(rj, nan=np.inf, posinf=np.inf)))
    return float(sd), sdd, sddd


def ruckig_path_timing(path, bounds: JointBounds) -> MinTimeResult:
    r"""Jerk-limited timing law along ``path`` whose joint bounds hold by construction.

    ``path`` is any exact path (polynomial pieces, any ``s_range``, N joints);
    ``bounds`` must have one entry per joint.  The speed fraction is searched over
    the whole range :math:`(0, 1]` (a log scan, then a bounded refinement around the
    best feasible value), so a feasible problem is never reported infeasible: as
    the fraction tends to 0 the acceleration and jerk budgets tend to
    :math:`\min A_i/|q_i'|` and :math:`\min J_i/|q_i'|`, which are positive.

    ``details``: ``speed_fraction``, ``limits`` (path speed, acceleration, jerk),
    ``cells`` (sub-intervals of the local maxima).
    """
    path = check_inputs(path, bounds, "ruckig along the path")
    exact_pieces(path, "ruckig along the path")
    s0, s1 = path.s_range
    t0 = time.perf_counter()
    maxima = _cell_maxima(path)
    cache = {}

    def duration(frac):
        frac = float(frac)
        if frac not in cache:
            sd, sdd, sddd = path_limits(path, bounds, frac, maxima)
            if not (sd > 0 and sdd > 0 and sddd > 0 and np.isfinite(sd)):
                cache[frac] = (np.inf, None)
            else:
                try:
                    traj = _solve([s0], [s1], [sd], [sdd], [sddd], sync=False)
                    cache[frac] = (float(traj.duration), traj)
                except SolverFailedError:      # ruckig's numerics at extreme limits
                    cache[frac] = (np.inf, None)
        return cache[frac]

    try:
        if bounds.has_acceleration or bounds.has_jerk:
            scan = np.geomspace(1e-4, 1.0, 41)
            Ts = np.array([duration(f)[0] for f in scan])
            if np.all(~np.isfinite(Ts)):
                frac = 1.0
            else:
                k = int(np.argmin(Ts))
                lo, hi = scan[max(k - 1, 0)], scan[min(k + 1, scan.size - 1)]
                big = 10.0 * float(Ts[k])          # finite penalty: no inf in the search

                def obj(f):
                    T = duration(f)[0]
                    return T if np.isfinite(T) else big * (1.0 + f)

                res = minimize_scalar(obj, bounds=(lo, hi), method="bounded",
                                      options={"xatol": 1e-7 * hi})
                frac = float(res.x) if duration(res.x)[0] <= Ts[k] else float(scan[k])
        else:
            frac = 1.0
        T, traj = duration(frac)
    except SolverFailedError as exc:
        return MinTimeResult("ruckig-path", Status.FAILED, None,
                             solve_time_s=time.perf_counter() - t0, message=str(exc))
    dt = time.perf_counter() - t0
    if traj is None:
        return MinTimeResult("ruckig-path", Status.INFEASIBLE, None, solve_time_s=dt,
                             message="no positive path limits satisfy the joint bounds")
    pp = _to_ppoly(traj)
    timing = _PPolyTiming(pp)
    out = _TimedPath(path, timing, T)
    return MinTimeResult("ruckig-path", Status.SUCCESS, T, out, dt, None,
                         "ruckig jerk-limited s(t) with path limits implied by the joint bounds "
                         "(local maxima of the path derivatives on sub-intervals)",
                         {"speed_fraction": frac,
                          "limits": path_limits(path, bounds, frac, maxima),
                          "cells": maxima.shape[1]})


class _PPolyTiming:
    """Adapter: a ruckig s(t) as a function of t (not normalised)."""

    def __init__(self, pp: PPoly):
        self.pp = pp
        self.d = [pp] + [pp.derivative(k) for k in (1, 2, 3)]


class _TimedPath(FunctionTrajectory):
    """Path composed with a ruckig s(t), exact derivatives up to jerk."""

    def __init__(self, path, timing: _PPolyTiming, T: float):
        def f(t, order):
            s = np.clip(timing.d[0](t).reshape(-1), *path.s_range)
            sd, sdd, sddd = (timing.d[k](t).reshape(-1)[:, None] for k in (1, 2, 3))
            if order == 0:
                return path(s)
            if order == 1:
                return path(s, 1) * sd
            if order == 2:
                return path(s, 2) * sd**2 + path(s, 1) * sdd
            return path(s, 3) * sd**3 + 3 * path(s, 2) * sd * sdd + path(s, 1) * sddd

        # the joint acceleration and jerk may jump where ruckig's jerk switches (the knots
        # of s(t)) and where s(t) crosses a breakpoint of the path (the path's q'' or q'''
        # jumps there): both are declared, so that the verifier's peak search and its
        # consistency check work piece by piece
        times = {float(x) for x in timing.pp.x[1:-1]}
        s_t = PPoly(timing.pp.c.reshape(timing.pp.c.shape[:2]), timing.pp.x)
        for bp in path.breakpoints[1:-1]:
            r = np.asarray(s_t.solve(bp, extrapolate=False), float)
            r = r[np.isfinite(r) & (r > 0) & (r < T)]
            if r.size:
                times.add(float(r[0]))
        super().__init__(f, T, path.dof, 3, tuple(sorted(times)))


__all__ = ["ruckig_joint_space", "ruckig_path_timing", "path_limits"]
