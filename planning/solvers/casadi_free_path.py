r"""casadi adapter: free-path minimum time by multiple shooting (IPOPT).

:func:`free_path_min_time` finds a minimum-time joint trajectory from
:math:`q_A` to :math:`q_B` at rest by multiple shooting with exact integration
of piecewise-constant acceleration (or jerk): velocities are piecewise linear,
so the node constraints bound them everywhere.  The final time is a bounded
decision variable.  The Cartesian departure and arrival directions are
enforced over a finite arc as cones.

Every solve returns a :class:`~planning.results.MinTimeResult`; casadi is
imported lazily.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import PPoly

from kinematics.validation import as_array

from ..bounds import JointBounds
from ..errors import InvalidInputError
from ..results import MinTimeResult, Status
from ..trajectory import ppoly_trajectory
from ._casadi_common import IPOPT_DEFAULTS, _casadi, _stats


# ------------------------------------------------------------------- free path
@dataclass(frozen=True)
class Cone:
    r"""Direction cone: motion within ``half_angle_deg`` of ``direction`` over the first
    (departure) or last (arrival) ``fraction`` of the motion."""

    direction: tuple
    half_angle_deg: float
    fraction: float

    def __post_init__(self):
        d = np.asarray(self.direction, dtype=float)
        if d.ndim != 1 or not np.all(np.isfinite(d)) or np.linalg.norm(d) == 0:
            raise InvalidInputError(f"direction: need a non-zero finite vector, got "
                                    f"{self.direction!r}")
        if not 0 < self.half_angle_deg < 90:
            raise InvalidInputError(f"half_angle_deg: must be in (0, 90), got "
                                    f"{self.half_angle_deg!r}")
        if not 0 < self.fraction < 1:
            raise InvalidInputError(f"fraction: must be in (0, 1), got {self.fraction!r}")


def free_path_min_time(q_a, q_b, bounds: JointBounds, *, fk=None, departure: Cone | None = None,
                       arrival: Cone | None = None, n: int = 60, T_max: float = 100.0,
                       T_min: float = 1e-3, initial=None, warm: MinTimeResult | None = None,
                       ipopt: dict | None = None) -> MinTimeResult:
    r"""Minimum-time rest-to-rest joint trajectory (free path) by multiple shooting.

    Parameters
    ----------
    fk : callable
        Forward kinematics written with casadi operations (``q -> p``), needed
        for the cones, e.g. ``lambda q: table.fk_symbolic(q)[0][:2, 3]``.
    departure, arrival : Cone, optional
    n : int
        Shooting intervals (uniform in time, ``h = T / n``).
    T_max, T_min : float
        Bounds of the final time [s] (an unbounded T lets IPOPT "succeed" at T < 0).
    initial : Trajectory, optional
        Initial guess sampled at the nodes (e.g. a fixed path, time-scaled).
    warm : MinTimeResult, optional
        A previous result of the same size: its primal and dual values start IPOPT.
    """
    ca = _casadi()
    if not isinstance(bounds, JointBounds):
        raise InvalidInputError("bounds: expected JointBounds")
    nq = bounds.n
    q_a = as_array("q_a", q_a, shape=(nq,))
    q_b = as_array("q_b", q_b, shape=(nq,))
    if not bounds.has_acceleration or not np.all(np.isfinite(bounds.a)):
        raise InvalidInputError("bounds: the free-path problem needs finite acceleration "
                                "bounds (without them the infimum is not attained)")
    if (departure or arrival) and fk is None:
        raise InvalidInputError("fk: needed for the departure/arrival cones")
    if not 0 < T_min < T_max:
        raise InvalidInputError(f"T_min, T_max: need 0 < T_min < T_max, got {T_min}, {T_max}")
    jerk = bounds.has_jerk
    T = ca.SX.sym("T")
    h = T / n
    Q, Vv = ca.SX.sym("q", nq, n + 1), ca.SX.sym("v", nq, n + 1)
    if jerk:
        Acc, U = ca.SX.sym("a", nq, n + 1), ca.SX.sym("j", nq, n)
    else:
        Acc, U = None, ca.SX.sym("u", nq, n)
    g, lbg, ubg = [], [], []

    def eq(expr):
        g.append(ca.vec(expr))
        lbg.extend([0.0] * expr.numel())
        ubg.extend([0.0] * expr.numel())

    def ineq(expr, lo, hi):
        g.append(ca.vec(expr))
        lbg.extend([lo] * expr.numel())
        ubg.extend([hi] * expr.numel())

    if jerk:
        eq(Q[:, 1:] - (Q[:, :-1] + h * Vv[:, :-1] + h**2 / 2 * Acc[:, :-1] + h**3 / 6 * U))
        eq(Vv[:, 1:] - (Vv[:, :-1] + h * Acc[:, :-1] + h**2 / 2 * U))
        eq(Acc[:, 1:] - (Acc[:, :-1] + h * U))
        # velocity is quadratic on each interval: bound its middle Bernstein control
        # point too, so that (convex hull property) |v| <= V holds everywhere
        vb = Vv[:, :-1] + h / 2 * Acc[:, :-1]
        for i in range(nq):
            ineq(vb[i, :], -bounds.v[i], bounds.v[i])
    else:
        eq(Q[:, 1:] - (Q[:, :-1] + h * Vv[:, :-1] + h**2 / 2 * U))
        eq(Vv[:, 1:] - (Vv[:, :-1] + h * U))
    for expr, sign in ((departure, +1), (arrival, -1)):
        if expr is None:
            continue
        d = np.asarray(expr.direction, float)
        d = d / np.linalg.norm(d)
        k_max = max(1, int(math.ceil(expr.fraction * n)))
        p_ref = fk(ca.DM(q_a)) if sign > 0 else fk(ca.DM(q_b))
        tan2 = math.tan(math.radians(expr.half_angle_deg)) ** 2
        ks = range(1, k_max + 1) if sign > 0 else range(n - k_max, n)
        for k in ks:
            dp = (fk(Q[:, k]) - p_ref) * sign
            along = ca.dot(dp, ca.DM(d))
            perp = dp - along * ca.DM(d)
            ineq(along, 0.0, np.inf)
            ineq(tan2 * along**2 - ca.dot(perp, perp), 0.0, np.inf)
    parts = [T, ca.vec(Q), ca.vec(Vv)] + ([ca.vec(Acc)] if jerk else []) + [ca.vec(U)]
    x = ca.vertcat(*parts)

    # variable bounds in the order of x (column-major vec: node after node)
    lbx, ubx = [T_min], [T_max]
    for name_, nodes in (("q", n + 1), ("v", n + 1)) + ((("a", n + 1),) if jerk else ()):
        lim = {"q": np.full(nq, np.inf), "v": bounds.v, "a": bounds.a}[name_]
        lo, hi = np.tile(-lim, nodes), np.tile(lim, nodes)
        first = q_a if name_ == "q" else np.zeros(nq)      # rest at both ends, at q_A, q_B
        last = q_b if name_ == "q" else np.zeros(nq)
        lo[:nq], hi[:nq], lo[-nq:], hi[-nq:] = first, first, last, last
        lbx += list(lo)
        ubx += list(hi)
    ctrl = bounds.j if jerk else bounds.a
    lbx += list(np.tile(-ctrl, n))
    ubx += list(np.tile(ctrl, n))
    nlp = {"x": x, "f": T, "g": ca.vertcat(*g)}
    opts = {**IPOPT_DEFAULTS, **(ipopt or {})}
    x0 = _initial_guess(q_a, q_b, n, jerk, initial, T_max)
    args = dict(x0=x0, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
    warm_ok = (warm is not None and warm.details.get("x") is not None
               and np.size(warm.details["x"]) == x.numel()
               and np.size(warm.details["lam_g"]) == len(lbg))
    if warm_ok:
        args.update(x0=warm.details["x"], lam_x0=warm.details["lam_x"],
                    lam_g0=warm.details["lam_g"])
        opts.update({"ipopt.warm_start_init_point": "yes", "ipopt.warm_start_bound_push": 1e-9,
                     "ipopt.warm_start_mult_bound_push": 1e-9, "ipopt.mu_init": 1e-6})
    t0 = time.perf_counter()
    solver = ca.nlpsol("free_path", "ipopt", nlp, opts)
    t1 = time.perf_counter()
    sol = solver(**args)
    dt = time.perf_counter() - t1
    ok, status, iters = _stats(solver)
    xs = np.array(sol["x"]).ravel()
    det = {"x": xs, "lam_x": np.array(sol["lam_x"]).ravel(),
           "lam_g": np.array(sol["lam_g"]).ravel(), "build_time_s": t1 - t0, "n": n,
           "warm_started": warm_ok}
    name = "casadi-free-path"
    if not ok:
        return MinTimeResult(name, Status.FAILED, None, solve_time_s=dt, iterations=iters,
                             message=f"IPOPT: {status}", details=det)
    Tn = float(xs[0])
    if Tn >= T_max * (1 - 1e-9):
        return MinTimeResult(name, Status.FAILED, None, solve_time_s=dt, iterations=iters,
                             message=f"IPOPT: {status}, but T hit its upper bound {T_max} s",
                             details=det)
    traj = _shooting_trajectory(xs, nq, n, jerk)
    return MinTimeResult(name, Status.OPTIMAL, Tn, traj, dt, iters,
                         f"IPOPT: {status}; multiple shooting, {n} intervals, piecewise-"
                         f"constant {'jerk' if jerk else 'acceleration'}", det)


def _initial_guess(q_a, q_b, n, jerk, initial, T_max):
    if initial is None:
        T0 = min(2.0, T_max / 2)
        tau = np.linspace(0, 1, n + 1)
        sfun = 3 * tau**2 - 2 * tau**3
        q = q_a[None] + (q_b - q_a)[None] * sfun[:, None]
        v = (q_b - q_a)[None] * (6 * tau * (1 - tau) / T0)[:, None]
        a = (q_b - q_a)[None] * ((6 - 12 * tau) / T0**2)[:, None]
    else:
        T0 = initial.duration
        t = np.linspace(0, T0, n + 1)
        q, v, a = initial(t, 0), initial(t, 1), initial(t, 2)
    h = T0 / n
    if jerk:
        u = np.diff(a, axis=0) / h
        parts = [q.ravel(), v.ravel(), a.ravel(), u.ravel()]
    else:
        u = np.diff(v, axis=0) / h
        parts = [q.ravel(), v.ravel(), u.ravel()]
    return np.concatenate([[T0], *parts])


def _shooting_trajectory(xs, nq, n, jerk):
    T = xs[0]
    o = 1
    q = xs[o:o + nq * (n + 1)].reshape(n + 1, nq)
    o += nq * (n + 1)
    v = xs[o:o + nq * (n + 1)].reshape(n + 1, nq)
    o += nq * (n + 1)
    if jerk:
        a = xs[o:o + nq * (n + 1)].reshape(n + 1, nq)
        o += nq * (n + 1)
        j = xs[o:o + nq * n].reshape(n, nq)
        c = np.stack([j / 6, a[:-1] / 2, v[:-1], q[:-1]])
        order = 3
    else:
        u = xs[o:o + nq * n].reshape(n, nq)
        c = np.stack([u / 2, v[:-1], q[:-1]])
        order = 2
    return ppoly_trajectory(PPoly(c, np.linspace(0, T, n + 1)), max_order=order)
