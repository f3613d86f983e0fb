r"""The velocity-bounds sweep's one-solve toppra and casadi (velocity caps that hold between
gridpoints): soundness on dense samples, second-order shortfall against the closed form,
agreement of the two solvers with the caps' own time, fallbacks, failures, the rows."""

import numpy as np
import pytest

from planning.bounds import JointBounds
from planning.errors import InvalidInputError
from planning.grids import gridpoints
from planning.paths import CallablePath, PolynomialPath
from planning.references.velocity import min_time_velocity
from planning.results import Status
from planning.solvers._caps import (
    velocity_caps,
    velocity_setup,
)
from planning.solvers._common import (
    grid_with_breakpoints,
    solver_path,
)
from planning.solvers.casadi_fixed_path import fixed_path_min_time_velocity
from planning.solvers.toppra_adapter import toppra_min_time_velocity
from planning.verify import verify
from planning.waypoints import hermite_path, waypoint_path
from studies.sweeps import velocity_bounds
from studies.sweeps.common import problem

EXAM = problem().path
RNG = np.random.default_rng(7)
SPLINE = waypoint_path(RNG.uniform(-2, 2, (5, 3)))                  # C^2, s = chord length
HERMITE = hermite_path(RNG.uniform(-1, 1, (4, 2)), RNG.uniform(-3, 3, (4, 2)))  # q'' jumps
QUINTIC = PolynomialPath(RNG.uniform(-1, 1, (6, 2)), s_range=(2.0, 5.0))
PATHS = {"exam": (EXAM, (1.7, 3.2)), "spline": (SPLINE, (1.0, np.inf, 0.4)),
         "hermite": (HERMITE, (2.0, 0.5)), "quintic": (QUINTIC, (0.3, 3.0))}


def _peak_ratio(P, u, b, v, per_interval=301):
    r"""Largest |q_i'| sqrt(b) / V_i of the profile with b linear in u between the nodes,
    on dense samples inside every interval (one-sided at its ends)."""
    th = np.linspace(1e-12, 1 - 1e-12, per_interval)
    uu = u[:-1, None] + np.diff(u)[:, None] * th
    bb = b[:-1, None] * (1 - th) + b[1:, None] * th
    fin = np.isfinite(bb).all(axis=1)
    d1 = np.abs(P(uu[fin].ravel(), 1))
    return float(np.max(d1 * np.sqrt(bb[fin].ravel())[:, None] / v))


@pytest.mark.parametrize("name", sorted(PATHS))
@pytest.mark.parametrize("n,grid", [(17, "uniform"), (120, "chebyshev")])
def test_caps_hold_between_gridpoints_where_node_limits_do_not(name, n, grid):
    path, V = PATHS[name]
    v = np.asarray(V, float)
    P = solver_path(path)
    u = grid_with_breakpoints(gridpoints(n, grid), P.breakpoints)
    caps = velocity_caps(P, u, v)
    assert caps.shape == u.shape and np.all(caps > 0)
    assert _peak_ratio(P, u, caps, v) <= 1 + 1e-12
    # the limits at the nodes alone overshoot between them on the same samples
    d1 = np.abs(np.concatenate([P(u[:1], 1), P(u[1:] - 1e-12 * np.diff(u), 1)]))
    d1 = np.maximum(d1, np.abs(P(u, 1)))
    with np.errstate(divide="ignore"):
        node = np.min(np.where(np.isfinite(v), (v / d1) ** 2, np.inf), axis=1)
    assert _peak_ratio(P, u, node, v) > 1 + 1e-6


def _caps_time(r):
    u, caps = r.details["gridpoints"], r.details["caps"].copy()
    caps[0] = caps[-1] = 0.0
    return float(np.sum(2 * np.diff(u) / (np.sqrt(caps[:-1]) + np.sqrt(caps[1:]))))


@pytest.mark.parametrize("V", [(0.5, 0.5), (5.0, 5.0), (0.5, 5.0), (5.0, 0.5), (2.0, 3.0)])
def test_one_solve_methods_verified_and_close_to_the_closed_form(V):
    b = JointBounds(V)
    ref = min_time_velocity(EXAM, b.v).T
    bc = problem().boundary_conditions()
    rt = toppra_min_time_velocity(EXAM, b, n=200)
    rc = fixed_path_min_time_velocity(EXAM, b, n=200)
    assert rt.status is Status.SUCCESS and rc.status is Status.OPTIMAL
    for r in (rt, rc):
        assert r.details["between"] == "caps"
        rep = verify(r.trajectory, b, bc)
        assert rep.feasible and rep.positions_ok and rep.max_violation == 0.0
        assert ref < r.T <= ref * (1 + 3e-4)           # second-order shortfall, n = 200
        # the optimum of the capped problem is the caps themselves: both solvers reach
        # the time computed from the caps by plain arithmetic
        assert abs(r.T / _caps_time(r) - 1) < 3e-8
    assert abs(rt.T / rc.T - 1) < 3e-8
    assert abs(rc.details["objective"] - rc.T) < 1e-9 * rc.T      # the NLP objective is T


def test_shortfall_is_second_order_in_the_grid_step():
    b = JointBounds((1.7, 3.2))
    ref = min_time_velocity(EXAM, b.v).T
    loss = [fixed_path_min_time_velocity(EXAM, b, n=n).T / ref - 1 for n in (100, 200, 400)]
    assert all(x > 0 for x in loss)
    assert 3.0 < loss[0] / loss[1] < 5.0 and 3.0 < loss[1] / loss[2] < 5.0


def test_paths_without_caps_fall_back_to_the_repair():
    b = JointBounds((1.0, 2.0))
    stop = PolynomialPath([[0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [1.0, 2.0]],
                          s_range=(-1.0, 1.0))                 # q' = 0 to even order at s=0
    assert solver_path(stop).stops
    func = CallablePath(lambda s, k: EXAM(s, k), 2, (0.0, 1.0))
    for path in (stop, func):
        for fn in (toppra_min_time_velocity, fixed_path_min_time_velocity):
            r = fn(path, b, n=60)
            assert r.ok and r.details["between"] == "repair"
            assert verify(r.trajectory, b).feasible


def test_caps_cache_of_the_grid_polynomials_gives_the_fresh_caps():
    # velocity_caps keeps the bound-free part (the interval polynomials) for the last
    # few (path, grid): alternating paths, grids and bounds give the caps of a cold cache
    from planning.solvers import _caps

    cases = [(name, n, grid, scale) for name in sorted(PATHS) for n in (40, 90)
             for grid in ("uniform", "chebyshev") for scale in (0.5, 2.0)]
    warm, hits = [], 0
    for name, n, grid, scale in cases:
        path, v = PATHS[name]
        P = _caps.cached_solver_path(path)            # one P per path: the cache hits
        before = len(_caps._INTERVALS)
        u = grid_with_breakpoints(gridpoints(n, grid), P.breakpoints)
        warm.append(velocity_caps(P, u, scale * np.asarray(v)))
        hits += len(_caps._INTERVALS) == before
    assert hits >= len(cases) // 2               # every second case repeats a grid
    for (name, n, grid, scale), c in zip(cases, warm):
        _caps._INTERVALS.clear()
        path, v = PATHS[name]
        P = solver_path(path)
        u = grid_with_breakpoints(gridpoints(n, grid), P.breakpoints)
        assert np.array_equal(velocity_caps(P, u, scale * np.asarray(v)), c)
    pc, pmax, prods = _caps._interval_polynomials(P, u, _caps.CAP_PARTS)
    assert not (pc.flags.writeable or pmax.flags.writeable or prods[0][1].flags.writeable)


@pytest.mark.parametrize("name", sorted(PATHS))
def test_lean_toppra_steps_give_toppra_s_own_numbers(name):
    r"""The velocity-only solver's leaner per-stage steps: the controllable sets, the
    velocities and accelerations of ``toppra.algorithm.TOPPRA`` bit for bit."""
    import toppra.algorithm as algo

    from planning.solvers import toppra_adapter as ta

    path, v = PATHS[name]
    C, lean = ta._classes(), ta._lean_toppra()
    for scale in (0.3, 1.0, 7.0):
        b = JointBounds(tuple(scale * x for x in v))
        S = velocity_setup(path, b, 150, "chebyshev", "test", "test")
        runs = []
        for cls in (algo.TOPPRA, lean):
            inst = cls([C["cap"](np.minimum(S.caps * S.lam ** 2, ta.X_CAP), S.P.dof)],
                       C["path"](S.P, S.lam), gridpoints=S.lam * S.u)
            runs.append(inst.compute_parameterization(0.0, 0.0, return_data=True))
        (sdd0, sd0, _, K0), (sdd1, sd1, _, K1) = runs
        assert np.all(np.isfinite(sd0)) and np.max(sd0) > 0
        assert np.array_equal(K0, K1) and np.array_equal(sd0, sd1)
        assert np.array_equal(sdd0, sdd1)
        r = toppra_min_time_velocity(path, b, n=150)
        assert np.array_equal(r.details["sdot"], np.minimum(sd0 / S.lam, np.sqrt(S.caps)))


def test_bad_bounds_and_solver_failure():
    for fn in (toppra_min_time_velocity, fixed_path_min_time_velocity):
        with pytest.raises(InvalidInputError, match="bounds"):
            fn(EXAM, JointBounds((1.0, 1.0), (5.0, 5.0)))
        with pytest.raises(InvalidInputError, match="bounds"):
            fn(EXAM, JointBounds((1.0, 1.0, 1.0)))
    r = fixed_path_min_time_velocity(EXAM, JointBounds((1.0, 1.0)), n=50,
                                     ipopt={"ipopt.max_iter": 1})
    assert r.status is Status.FAILED and r.T is None and "IPOPT" in r.message


def test_point_rows_are_verified_and_report_the_error():
    rows = velocity_bounds.point({"point": 0, "V1": 0.5, "V2": 5.0}, {})
    by = {r["method"]: r for r in rows}
    assert set(by) == {"fixed-path-velocity-closed-form", "exam-uniform-scaling",
                       "uniform-scaling-cubic", "toppra-velocity",
                       "casadi-fixed-path-velocity"}
    ref = min_time_velocity(EXAM, (0.5, 5.0)).T
    assert by["fixed-path-velocity-closed-form"]["T"] == ref
    for m, r in by.items():
        if m != "fixed-path-velocity-closed-form":
            assert r["verified"] is True and r["worst_violation"] == 0.0, m
            assert r["ratio"] == pytest.approx(r["T"] / ref, rel=1e-15)
    for m in ("toppra-velocity", "casadi-fixed-path-velocity"):
        assert 1.0 < by[m]["ratio"] < 1 + 3e-4
    assert by["uniform-scaling-cubic"]["ratio"] > 1.2


def test_named_run_puts_the_settings_into_the_identity(monkeypatch, tmp_path):
    import studies.sweeps.run as run

    seen = {}

    def fake(name, space, out, **kw):
        seen.update(kw)
        raise KeyboardInterrupt

    monkeypatch.setattr(run, "run_sweep", fake)
    with pytest.raises(KeyboardInterrupt):
        run.run_named("velocity-bounds", tmp_path, points=2)
    assert seen["settings"] == velocity_bounds.SETTINGS == {
        "n": 200, "between_gridpoints": "velocity caps"}


@pytest.mark.parametrize("name", ["spline", "hermite", "quintic"])
def test_one_solve_methods_on_piecewise_and_shifted_paths(name):
    path, V = PATHS[name]
    b = JointBounds(V)
    ref = min_time_velocity(path, b.v).T
    rt = toppra_min_time_velocity(path, b, n=200)
    rc = fixed_path_min_time_velocity(path, b, n=200)
    for r in (rt, rc):
        assert r.ok and r.details["between"] == "caps"
        assert verify(r.trajectory, b).feasible
        assert ref < r.T < ref * 1.01 and abs(r.T / _caps_time(r) - 1) < 3e-8
    assert abs(rt.T / rc.T - 1) < 3e-8


def test_profile_trajectory_on_a_path_away_from_zero_knows_its_dof():
    from planning.trajectory import ProfileTrajectory

    s = np.linspace(2.0, 5.0, 11)
    tr = ProfileTrajectory(QUINTIC, s, np.full(s.size, 1.0))
    assert tr.dof == 2
    assert tr(np.linspace(0, tr.duration, 5)).shape == (5, 2)
    rep = verify(tr, JointBounds((1e4, 1e4)))               # exact peak route, s far from 0
    assert rep.feasible and set(rep.ratios) == {"velocity"}
    dense = np.max(np.abs(tr(np.linspace(0, tr.duration, 200001), 1)), axis=0)
    assert np.allclose(np.array(rep.ratios["velocity"]) * 1e4, dense, rtol=1e-6)


def _on_a_fresh_embedded_cluster(worker_fn: str) -> str:
    r"""Run ``worker_fn`` (source of ``def probe(): ...``) on a worker of the engine's
    embedded cluster in a fresh interpreter (without MALLOC_TRIM_THRESHOLD_ in its
    environment); the last line it prints: ``probe()``'s result, whether the scheduler
    has work stealing, this interpreter's tick interval (or the error's end)."""
    import os
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    code = (worker_fn +
            "if __name__ == '__main__':\n"
            "    import dask\n"
            "    from studies.sweeps.engine import _client, _close\n"
            "    c, cl = _client(1, None)\n"
            "    print(c.submit(probe, pure=False).result(),\n"
            "          c.run_on_scheduler(lambda dask_scheduler: 'stealing' in\n"
            "                             dask_scheduler.extensions),\n"
            "          dask.config.get('distributed.admin.tick.interval'))\n"
            "    _close(c, cl)\n")
    env = {k: v for k, v in os.environ.items() if k != "MALLOC_TRIM_THRESHOLD_"}
    env["PYTHONPATH"] = str(root)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=env, cwd=root, timeout=120)
    lines = out.stdout.strip().splitlines()
    return lines[-1] if lines else out.stderr[-2000:]


def test_embedded_cluster_workers_keep_the_adaptive_malloc_threshold():
    # dask sets MALLOC_TRIM_THRESHOLD_=65536 in its workers, which costs ~28 % CPU on these
    # numpy-heavy points; the engine's embedded cluster unsets it (a fresh interpreter:
    # a LocalCluster made with dask's defaults leaves it in os.environ for later spawns)
    last = _on_a_fresh_embedded_cluster(
        "def probe():\n"
        "    import os\n"
        "    return [os.environ.get(k) for k in ('MALLOC_TRIM_THRESHOLD_', "
        "'OMP_NUM_THREADS')]\n")
    assert last.startswith("[None, '1'] "), last


def test_embedded_cluster_runs_its_periodic_chores_less_often():
    # the 20 ms event-loop tick, the monitors and work stealing cost ~6 % of 2 cores on
    # an idle 2-worker cluster; the engine's embedded cluster slows or drops them (the
    # workers get the settings too: they are spawned with the config)
    last = _on_a_fresh_embedded_cluster(
        "def probe():\n"
        "    import dask\n"
        "    return [dask.config.get(k) for k in ('distributed.admin.tick.interval', "
        "'distributed.worker.memory.monitor-interval')]\n")
    # the workers' settings, no stealing on the scheduler; this process keeps dask's own
    assert last == "['1s', '1s'] False 20ms", last


@pytest.mark.parametrize("seed,idx,name", [(146, 24, "s146_24_spline_dof1"),
                                           (146, 21, "s146_21_spline_dof2")])
def test_caps_next_to_a_clamped_end(seed, idx, name):
    # blind set random_problems(146, 30): clamped splines (q' = 0 at both ends; at the end
    # 1.8e-15 by rounding).  The chord between the last interval's end limits (1e6 and
    # 1e30) made its rho 6e-24 and capped the node before the end at 6e-18: casadi
    # +1.2e4 (s146_24) and +537 (s146_21) times the closed form, reported optimal; toppra
    # failed on both.  Now the chord's ends are clipped (CHORD_RATIO)
    from tests.oracle.problems import random_problems
    pb = list(random_problems(seed, idx + 1))[idx]
    assert pb.name == name and pb.A is None
    b = JointBounds(tuple(pb.V))
    ref = min_time_velocity(pb.path, b.v).T
    for fn in (toppra_min_time_velocity, fixed_path_min_time_velocity):
        r = fn(pb.path, b, n=400)
        assert r.ok and r.details["between"] == "caps", (fn.__name__, r.message)
        assert verify(r.trajectory, b).feasible
        assert ref < r.T <= ref * (1 + 5e-3), (fn.__name__, r.T / ref - 1)
