r"""Minimum-time rest-to-rest motion along a fixed path under joint velocity,
acceleration and jerk bounds: a direct transcription solved by IPOPT.

Formulation
-----------
* **Phases**: one per polynomial piece of the path, so that inside a phase
  :math:`q(s)` is one smooth polynomial; the node between two phases is pinned
  to the breakpoint.  Phase :math:`i` has :math:`N_i` intervals,
  :math:`N_i` proportional to the warm start's time in the piece, and one free
  time scale: the interval durations keep the ratios of the grid.
* **Grid** (optional, ``refine > 0``): refined around the switches of the warm
  start (where its path acceleration jumps), where the optimum changes its active
  bound: the nodes equidistribute :math:`1 + r\,g(t)/\bar g` (:func:`_node_times`).
  On the 2R benchmark path the refined grid at :math:`N` is about as accurate as
  the uniform one at :math:`2N`; the fitted order is 1.5 on N = 50, 100, 200 (both
  grids: not yet asymptotic) and 2.0 on N = 100, 200, 400; its estimate there agrees
  to 1.4e-6 with the uniform grids' on N = 200, 400, 800 (order 1.84); on paths whose
  error comes from the smooth arcs it is worse than the uniform grid, hence off by default.
* **States** :math:`s, \dot s, \ddot s` at the nodes; the path jerk is linear in
  time on each interval (``jerk_order=1``, :math:`s` quartic; ``0``: constant,
  :math:`s` cubic); exact polynomial integration between nodes.
* **Joint constraints on the whole interval, provably**: :math:`\dot q_j, \ddot q_j,
  \dddot q_j` are polynomials in :math:`\sigma = \tau/h \in [0, 1]`; their
  Bernstein coefficients (on ``nsub`` sub-intervals) lie in :math:`[-1, 1]`
  times the bound, so by the convex-hull property the bound holds everywhere
  (Farouki 2012); :math:`\dot s \ge 0` likewise.  The enclosure is conservative
  by :math:`O(h^2)`.
* **Final time** :math:`T = \sum h_k` is the objective, a bounded decision variable
  (between half the V+A time and twice the quintic upper bound).
* **Scaling**: time by the warm start's duration, :math:`s` by the path length,
  joint derivatives by their bounds, :math:`\dot s, \ddot s, \dddot s` by the values
  that saturate the bounds through :math:`q'`: every variable is O(1), so the
  answer is invariant under the scalings of time and of the path parameter.
* **Warm start**: the V+A time-optimal profile (a lower bound, Verscheure et al.
  2009; Pham & Pham 2018) slowed down uniformly by
  :math:`\sqrt{T_{ub}/T_{VA}}` (:math:`T_{ub}` the quintic law's time), or a
  previous result.

Status: OPTIMAL only if IPOPT converged and a dense check of the trajectory
holds every bound within ``1e-6`` (relative); otherwise FAILED or INFEASIBLE
with ``T = None`` and the solver's message.

References
----------
.. [1] D. Verscheure et al., "Time-optimal path tracking for robots: a convex
   optimization approach", IEEE Trans. Automatic Control 54(10), 2009.
.. [2] H. Pham, Q.-C. Pham, "A new approach to time-optimal path parameterization
   based on reachability analysis", IEEE Trans. Robotics 34(3), 2018; toppra
   issue "Jerk Limits" (2020).
.. [3] R. T. Farouki, "The Bernstein polynomial basis: a centennial
   retrospective", Computer Aided Geometric Design 29(6), 2012.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np

from ...bounds import JointBounds
from ...errors import InvalidInputError
from ...knots import split_at, stop_knots
from ...paths import as_path, derivative_coefficients, exact_pieces
from ...results import MinTimeResult, Status
from ...solvers._common import verified_or_failed
from . import nlp
from .trajectory import JerkTrajectory
from .warm import Profile, quintic_profile, upper_time, va_reference

METHOD = "fixed-path-jerk"
#: Default number of intervals: within 0.2 % of the converged optimum on the 2R benchmark path.
DEFAULT_N = 100
#: Largest variable scale of the NLP (dimensionless speed, acceleration, jerk; the optimum's
#: are O(1)): a bound far above what the motion uses does not set the scale.  The 2-DoF test cubic
#: at J = 100: (0.12, 0.95, 22), none clipped.
SCALE_CAP = 1e3
#: Largest relative bound excess of the dense check for an OPTIMAL status.
CHECK_TOL = 1e-6
#: IPOPT options.  The barrier update is adaptive (Nocedal, Waechter & Waltz 2009) and MUMPS
#: runs without its scaling and permutation, with the approximate minimum degree ordering:
#: the KKT matrix is block-banded (one block per interval) and small-fronted, where MUMPS'
#: default analysis costs more than the factorization saves (2R benchmark path, N = 100:
#: 1.74 -> 0.99 s CPU, 31 iterations either way).  Measured once the two rest-node rows
#: that broke LICQ were freed (:func:`.nlp.solver`), adaptive / monotone iterations:
#: 2R path N = 20, 50, 100, 200: 28 / 33, 28 / 41, 31 / 44, 34 / 47; refined N = 50: 31 / 42;
#: UR5 problem: 28 / 40; a six-joint spline (N = 24): 32 / 41; a three-joint waypoint path
#: (N = 40): 26 / 38.  (Before that fix the NLP's multipliers grew to 6e6 and the adaptive
#: update was erratic: 487 iterations on the UR5 problem, monotone 128.)
IPOPT_DEFAULTS = {"ipopt.tol": 1e-9, "ipopt.constr_viol_tol": 1e-10, "ipopt.max_iter": 500,
                  "ipopt.mu_strategy": "adaptive", "ipopt.bound_relax_factor": 1e-10,
                  "ipopt.mumps_permuting_scaling": 0, "ipopt.mumps_scaling": 0,
                  "ipopt.mumps_pivot_order": 0}
#: IPOPT options of the retry from the same warm start, by the first attempt's barrier update.
RETRY_OPTIONS = {"adaptive": {"ipopt.mu_strategy": "monotone"},
                 "monotone": {"ipopt.mu_strategy": "adaptive"}}


@dataclass(frozen=True)
class WarmStart:
    r"""The V+A lower bound and a profile to start from (reusable across jerk bounds)."""

    T_va: float | None
    profile: Profile | None
    note: str = ""


def va_warm_start(path, bounds: JointBounds) -> WarmStart:
    r"""The V+A optimum of ``path`` under ``bounds``' velocity and acceleration bounds."""
    return WarmStart(*va_reference(as_path(path), bounds))


def _allocate(N: int, durations, nmin: int = 2) -> np.ndarray:
    d = np.maximum(np.asarray(durations, float), 1e-12)
    N = max(N, nmin * d.size)
    n = np.maximum(nmin, np.floor(N * d / d.sum()).astype(int))
    while n.sum() < N:
        n[np.argmax(N * d / d.sum() - n)] += 1
    while n.sum() > N:
        c = np.where(n > nmin)[0]
        n[c[np.argmax(n[c] - N * d[c] / d.sum())]] -= 1
    return n


#: Mesh refinement: the share of the node density put on the warm start's switches
#: relative to a uniform grid (0: uniform in time within each phase).  Off by default:
#: it helps where the error comes from the switches (2R benchmark path: N = 50 refined
#: beats N = 100 uniform) and hurts where it comes from the smooth arcs (the one-joint
#: test path, the UR5 problem), see the convergence study.
REFINE = 0.0
#: Width (standard deviation) of the refined zones, relative to the warm start's duration.
REFINE_WIDTH = 0.06


def _node_times(prof, alpha, t_bp, Ni, refine, width=None):
    r"""Node times along the warm start: in each phase, equidistributed in the density

    .. math:: \rho(t) = 1 + r\,g(t)/\bar g, \qquad
              g = G_w * |\mathrm{d}\ddot s_{warm}|,

    the variation of the warm start's path acceleration (its switches: jumps of
    the V+A optimum) smoothed by a Gaussian of width ``width`` (relative to the
    duration), :math:`\bar g` its mean over the phase; ``refine = r = 0`` is the
    uniform grid.  Only the grid depends on this; every interval keeps its
    enclosures, so the answer is verified whatever the density.
    """
    Tw = float(t_bp[-1])
    w = (REFINE_WIDTH if width is None else width) * Tw
    if refine > 0:
        tf = np.linspace(0.0, Tw, 4001)
        var = np.abs(np.diff(prof.at(tf, alpha)[2]))
        tm = 0.5 * (tf[1:] + tf[:-1])
        g = np.exp(-0.5 * ((tm[:, None] - tm[None, :]) / w) ** 2) @ var
    parts = [np.zeros(1)]
    for p in range(len(Ni)):
        a, b = float(t_bp[p]), float(t_bp[p + 1])
        x = np.arange(1, Ni[p] + 1) / Ni[p]
        m = (tm > a) & (tm < b) if refine > 0 else np.zeros(1, bool)
        if m.sum() > 2 and g[m].mean() > 0:
            dens = 1.0 + refine * g[m] / g[m].mean()
            edges = np.concatenate([[a], 0.5 * (tm[m][1:] + tm[m][:-1]), [b]])
            cum = np.concatenate([[0.0], np.cumsum(dens * np.diff(edges))])
            parts.append(np.interp(x * cum[-1], cum, edges))
        else:
            parts.append(a + (b - a) * x)
    tn = np.maximum.accumulate(np.concatenate(parts))
    tn[-1] = Tw
    return tn


def _check(path, bounds):
    if not isinstance(bounds, JointBounds):
        raise InvalidInputError(f"bounds: expected JointBounds, got {type(bounds).__name__}")
    path = as_path(path)
    pieces = exact_pieces(path, METHOD)
    bounds.check_dof(path.dof)
    if bounds.acceleration is None or bounds.jerk is None:
        raise InvalidInputError("bounds: fixed-path-jerk needs acceleration and jerk bounds "
                                f"(acceleration={bounds.acceleration}, jerk={bounds.jerk})")
    return path, pieces


def _warm_profile(path, warm, bounds, T_ub):
    r"""``(profile, stretch, T_va, note)`` of the warm start."""
    if isinstance(warm, MinTimeResult) and isinstance(warm.trajectory, JerkTrajectory):
        tr = warm.trajectory
        t = np.linspace(0.0, tr.duration, 4001)
        _, s, sd, sdd, _ = tr.states(t)
        return Profile(t, s, sd, sdd, "previous result"), 1.0, warm.details.get("T_va"), \
            "warm start: previous result"
    ws = warm if isinstance(warm, WarmStart) else va_warm_start(path, bounds)
    if ws.profile is None or ws.T_va is None:
        return quintic_profile(path, T_ub), 1.0, ws.T_va, ws.note + "; quintic warm start"
    stretch = max(1.1, float(np.sqrt(T_ub / ws.T_va)))
    return ws.profile, stretch, ws.T_va, ws.note


def fixed_path_jerk(path, bounds: JointBounds, *, n: int | None = None, warm=None,
                    ipopt: dict | None = None, nsub: int = 1,
                    jerk_order: int = 1, refine: float | None = None,
                    retry: bool = True) -> MinTimeResult:
    r"""Minimum-time rest-to-rest motion along ``path`` with :math:`|\dot q_j| \le V_j`,
    :math:`|\ddot q_j| \le A_j`, :math:`|\dddot q_j| \le J_j` everywhere.

    Parameters
    ----------
    path : Path
        Polynomial or piecewise-polynomial (``pieces``), any number of joints.
    bounds : JointBounds
        Velocity, acceleration and jerk bounds (``inf`` drops one joint's bound).
    n : int, optional
        Intervals in total (default :data:`DEFAULT_N`), distributed over the pieces.
    warm : WarmStart or MinTimeResult, optional
        The V+A optimum from :func:`va_warm_start` (reuse it across jerk bounds),
        or a previous ``fixed-path-jerk`` result; default: computed here.
    ipopt : dict, optional
        IPOPT options (``"ipopt.max_iter"`` etc.) over :data:`IPOPT_DEFAULTS`.
    nsub : int
        Bernstein sub-intervals per interval (larger: less conservative, more rows).
    jerk_order : {1, 0}
        Path jerk linear (default) or constant on each interval.
    refine : float, optional
        Grid refinement around the warm start's switches (default :data:`REFINE`;
        0: uniform in time within each piece).
    retry : bool
        If IPOPT fails (not infeasible), solve again from the same warm start with
        the other barrier update (:data:`RETRY_OPTIONS`: monotone after adaptive),
        and if that fails too (and the warm start
        was not the quintic law) from the quintic law (feasible, slower); the failed
        attempts are kept in ``details["failed_attempts"]`` (the first also in
        ``details["first_attempt"]``).

    Returns
    -------
    MinTimeResult
        ``method="fixed-path-jerk"``; ``trajectory`` a :class:`JerkTrajectory`;
        ``details``: ``n``, ``n_per_piece``, ``T_va`` (lower bound), ``T_upper``
        (quintic law), ``check`` (dense check: peak/bound - 1 per order),
        ``build_time_s``, ``warm``, ``objective_unverified``, ``first_attempt``,
        ``failed_attempts``
        (only after a retry: its warm start, message and iterations).

    Raises
    ------
    InvalidInputError
        A path without polynomial pieces, bounds of another joint count, or bounds
        without acceleration or jerk (the message names ``bounds``).
    """
    knots = stop_knots(_check(path, bounds)[0], bounds, METHOD)
    if knots:
        return _stopping_at_knots(as_path(path), bounds, knots, n, dict(
            ipopt=ipopt, nsub=nsub, jerk_order=jerk_order, refine=refine, retry=retry))
    res = _solve(path, bounds, n, warm, ipopt, nsub, jerk_order, refine)
    if res.status != Status.FAILED or not retry:
        return res
    failed = [res]
    # the same warm start with IPOPT's other barrier update: the iteration counts are
    # erratic on this degenerate NLP, and one update may fail where the other converges
    first = {**IPOPT_DEFAULTS, **(ipopt or {})}.get("ipopt.mu_strategy")
    other = RETRY_OPTIONS.get(first, RETRY_OPTIONS["adaptive"])
    res = _solve(path, bounds, n, warm, {**(ipopt or {}), **other}, nsub, jerk_order, refine)
    if res.status == Status.FAILED:
        failed.append(res)
    if res.status == Status.FAILED and "quintic" not in failed[0].details.get("warm", ""):
        res = _solve(path, bounds, n, WarmStart(failed[0].details.get("T_va"), None,
                                                f"retry after {failed[0].message}"),
                     ipopt, nsub, jerk_order, refine)
        if res.status == Status.FAILED:
            failed.append(res)
    details = dict(res.details)
    details["first_attempt"] = {"warm": failed[0].details.get("warm"),
                                "message": failed[0].message,
                                "iterations": failed[0].iterations}
    details["failed_attempts"] = [{"warm": f.details.get("warm"), "message": f.message,
                                   "iterations": f.iterations} for f in failed]
    tried = failed + ([] if any(res is f for f in failed) else [res])
    return replace(res, details=details,
                   solve_time_s=sum(f.solve_time_s for f in tried),
                   iterations=sum(f.iterations or 0 for f in tried))


def _stopping_at_knots(path, bounds, knots, n, kw) -> MinTimeResult:
    r"""Rest-to-rest on each part of ``path`` between its stop knots
    (:func:`planning.knots.stop_knots`: q'' jumps there, so the joint acceleration would
    jump unless the motion is at rest), the parts' optimal motions one after the other:
    the optimum of the whole path, since it has to be at rest at every knot.  ``n`` (or
    ``DEFAULT_N``) is shared by the parts in proportion to their pieces."""
    subs, first = split_at(path, knots, METHOD)
    N0, P = DEFAULT_N if n is None else int(n), len(path.pieces)
    parts = [fixed_path_jerk(sub, bounds, n=max(4, round(N0 * len(sub.pieces) / P)), **kw)
             for sub in subs]
    info = [{"s_range": sub.s_range, "status": str(r.status), "T": r.T, "n": r.details.get("n"),
             "message": r.message} for sub, r in zip(subs, parts)]
    details = {"stop_knots": tuple(knots), "parts": info,
               "n": sum(r.details.get("n") or 0 for r in parts),
               "T_va": sum(r.details.get("T_va") or 0.0 for r in parts),
               "T_upper": sum(r.details.get("T_upper") or 0.0 for r in parts),
               "warm": "per part (the path is at rest at its stop knots)"}
    its = sum(r.iterations or 0 for r in parts)
    dt = sum(r.solve_time_s for r in parts)
    bad = next((r for r in parts if r.status != Status.OPTIMAL), None)
    if bad is not None:
        k = parts.index(bad)
        return MinTimeResult(METHOD, bad.status, None, None, dt, its,
                             f"part {k} (s in [{subs[k].s_range[0]:.6g}, "
                             f"{subs[k].s_range[1]:.6g}], between stop knots): {bad.message}",
                             details)
    trs, t0 = [r.trajectory for r in parts], 0.0
    t, cols = [np.zeros(1)], {f: [getattr(trs[0], f)[:1]] for f in ("s", "sd", "sdd")}
    u, u1, piece = [], [], []
    for tr, k0 in zip(trs, first):
        t.append(tr.t[1:] + t0)
        for f in cols:
            cols[f].append(getattr(tr, f)[1:])
        u.append(tr.u)
        u1.append(tr.u1)
        piece.append(tr.piece + k0)
        t0 += tr.duration
    traj = JerkTrajectory(path, np.concatenate(t), *(np.concatenate(cols[f]) for f in cols),
                          np.concatenate(u), np.concatenate(u1), np.concatenate(piece))
    details["check"] = dense_check(traj, bounds)
    res = MinTimeResult(METHOD, Status.OPTIMAL, traj.duration, traj, dt, its,
                        f"{parts[0].message}; at rest at {len(knots)} stop knot(s) where "
                        f"q' or q'' jumps, {len(parts)} parts", details)
    return verified_or_failed(res, bounds)


def _solve(path, bounds, n, warm, ipopt, nsub, jerk_order, refine) -> MinTimeResult:
    r"""One IPOPT solve of :func:`fixed_path_jerk` from one warm start."""
    t_start = time.perf_counter()
    path, pieces = _check(path, bounds)
    dof, N0 = path.dof, DEFAULT_N if n is None else int(n)
    refine = REFINE if refine is None else refine
    if (N0 < 1 or jerk_order not in (0, 1) or nsub < 1
            or not isinstance(refine, (int, float)) or not refine >= 0):
        raise InvalidInputError(f"n, nsub, jerk_order, refine: need n >= 1, nsub >= 1, "
                                f"jerk_order 0 or 1, refine >= 0, got {n!r}, {nsub!r}, "
                                f"{jerk_order!r}, {refine!r}")
    V, A, J = bounds.v, bounds.a, bounds.j
    s0, s1 = path.s_range
    L = s1 - s0
    T_ub = upper_time(path, bounds)
    prof, alpha, T_va, note = _warm_profile(path, warm, bounds, T_ub)
    Tw = prof.duration * alpha
    T0 = Tw
    # time at which the warm start crosses each breakpoint -> intervals per piece
    tq = np.linspace(0.0, Tw, 20001)
    sq = np.maximum.accumulate(prof.at(tq, alpha)[0])
    t_bp = np.maximum.accumulate(np.interp(np.asarray(path.breakpoints), sq, tq))
    t_bp[0], t_bp[-1] = 0.0, Tw
    Ni = _allocate(N0, np.diff(t_bp))
    N, P, nu = int(Ni.sum()), len(pieces), jerk_order + 1
    deg = max(1, max(p.coef.shape[0] - 1 for p in pieces))
    phase = np.repeat(np.arange(P), Ni)
    # ---- dimensionless data: coefficients in w = (s - s_a) / L ----
    coefs = []
    for p in pieces:
        c = np.zeros((deg + 1, dof))
        c[:p.coef.shape[0]] = p.coef
        c = c * (L ** np.arange(deg + 1))[:, None]
        c[0] = 0.0
        coefs.append(c)
    with np.errstate(divide="ignore"):
        sc = np.concatenate([1 / (V * T0), 1 / (A * T0**2), 1 / (J * T0**3)])
    d1 = np.max([np.abs(derivative_coefficients(c, 1)).sum(axis=0) for c in coefs], axis=0)
    # variable scales: the largest dimensionless speed, acceleration, jerk the bounds
    # allow, at most SCALE_CAP; 1 where no joint's bound of that order is finite (the warm
    # start's time T0 makes them O(1)).  Unclipped, 1e300 made IPOPT stop at
    # "Invalid_Number_Detected" on every path with V = inf on all moving joints (blind
    # random_problems(140, 30) s140_15), and V = 1e6 on a 2-DoF cubic took 361 iterations
    mx = [float(np.max(d1 * sc[k * dof:(k + 1) * dof])) for k in range(3)]
    xv, xa, xu = (min(1.0 / m, SCALE_CAP) if m > 0 else 1.0 for m in mx)
    # node times of the warm start: per phase, equidistributed in the mesh density
    tn = _node_times(prof, alpha, t_bp, Ni, refine)
    # duration weights (sum ~ 1); a uniform phase gets exactly equal ones, so that its
    # nodes fall on a uniform time grid without rounding
    hs = (np.maximum(np.diff(t_bp) / Ni / T0, 1e-9)[phase] if refine == 0
          else np.maximum(np.diff(tn) / T0, 1e-9))
    pvec = np.concatenate([np.hstack([coefs[p] for p in phase]).ravel(order="F"),
                           (np.array([pc.s_a for pc in pieces])[phase] - s0) / L,
                           sc, [xv, xa, xu], hs])
    opts = {**IPOPT_DEFAULTS, **(ipopt or {})}
    S = nlp.solver(tuple(Ni), dof, deg, nsub, nu, opts)
    t_built = time.perf_counter()
    # ---- bounds and warm start (block layout S, V, A, U.., H) ----
    n1 = N + 1
    bps = (np.asarray(path.breakpoints) - s0) / L
    ends = np.concatenate([[0], np.cumsum(Ni)])
    lbS, ubS = np.zeros(n1), np.ones(n1)
    lbS[ends] = ubS[ends] = bps
    lbV, ubV = np.zeros(n1), np.full(n1, np.inf)
    lbA, ubA = np.full(n1, -np.inf), np.full(n1, np.inf)
    lbV[[0, -1]] = ubV[[0, -1]] = lbA[[0, -1]] = ubA[[0, -1]] = 0.0
    T_lo = (0.5 * T_va if T_va else 1e-3 * T_ub) / T0
    T_hi = 2.0 * max(T_ub, Tw) / T0
    w_phase = np.bincount(phase, hs, P)[phase]            # a phase's weight sum
    lbx = np.concatenate([lbS, lbV, lbA, np.full(nu * N, -np.inf), 1e-6 * T_lo * N * hs])
    ubx = np.concatenate([ubS, ubV, ubA, np.full(nu * N, np.inf), T_hi * hs / w_phase])
    ws, wsd, wsdd = prof.at(tn, alpha)
    ws = (ws - s0) / L
    ws[ends] = bps
    wsd, wsdd = np.maximum(wsd * T0 / L, 0.0), wsdd * T0**2 / L
    wsd[[0, -1]] = wsdd[[0, -1]] = 0.0
    hk = hs
    xscale = np.concatenate([np.ones(n1), np.full(n1, xv), np.full(n1, xa),
                             np.full(nu * N, xu), hs])
    x0b = np.concatenate([ws, wsd, wsdd, np.diff(wsdd) / hk, np.zeros((nu - 1) * N), hk])
    x0, lo, hi = np.empty_like(x0b), np.empty_like(x0b), np.empty_like(x0b)
    x0[S.pos], lo[S.pos], hi[S.pos] = x0b / xscale, lbx / xscale, ubx / xscale
    lbg = np.concatenate([S.glb, np.zeros(S.n_chain)])
    ubg = np.concatenate([S.gub, np.zeros(S.n_chain)])
    sol = S.solver(x0=x0, p=pvec, lbx=lo, ubx=hi, lbg=lbg, ubg=ubg)
    stats = S.solver.stats()
    msg = str(stats.get("return_status", "unknown"))
    iters = int(stats.get("iter_count", -1))
    details = {"n": N, "n_per_piece": tuple(int(x) for x in Ni), "T_va": T_va,
               "T_upper": T_ub, "warm": note, "build_time_s": t_built - t_start,
               "objective_unverified": float(sol["f"]) * T0, "nsub": nsub,
               "jerk_order": jerk_order, "refine": refine}

    def out(status, T=None, traj=None, message=msg):
        return MinTimeResult(METHOD, status, T, traj, time.perf_counter() - t_start, iters,
                             message, details)

    if msg == "Infeasible_Problem_Detected":
        return out(Status.INFEASIBLE)
    if msg not in ("Solve_Succeeded", "Solved_To_Acceptable_Level"):
        return out(Status.FAILED)
    xs = np.asarray(sol["x"]).ravel()[S.pos] * xscale
    Sx, Vx, Ax = xs[:n1], xs[n1:2 * n1], xs[2 * n1:3 * n1]
    Ux = xs[3 * n1:3 * n1 + nu * N].reshape(nu, N)
    h = xs[3 * n1 + nu * N:] * T0
    u1 = Ux[1] * L / T0**3 / h if nu > 1 else np.zeros(N)
    traj = JerkTrajectory(path, np.concatenate([[0.0], np.cumsum(h)]), s0 + L * Sx,
                          Vx * L / T0, Ax * L / T0**2, Ux[0] * L / T0**3, u1, phase)
    details["check"] = check = dense_check(traj, bounds)
    if max(check.values()) > CHECK_TOL:
        return out(Status.FAILED, message=f"{msg}, but the dense check fails: {check}")
    # verify(): exact peaks and the derivatives' consistency with the positions
    return verified_or_failed(out(Status.OPTIMAL, traj.duration, traj), bounds)


def dense_check(traj: JerkTrajectory, bounds: JointBounds, samples: int = 24) -> dict:
    r"""``max |q^{(k)}| / bound - 1`` per order on ``samples`` points per interval."""
    sig = np.linspace(0.0, 1.0, samples + 1)
    a, b = traj.t[:-1], traj.t[1:]
    t = np.clip((a[:, None] + (b - a)[:, None] * sig).ravel(), 0.0, traj.duration)
    out = {}
    for order, name in ((1, "velocity"), (2, "acceleration"), (3, "jerk")):
        lim = bounds.by_order(order)
        out[name] = float(np.max(np.abs(traj(t, order)) / lim) - 1.0)
    return out
