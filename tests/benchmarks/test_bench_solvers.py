r"""One benchmark per method at the comparison settings."""

import numpy as np
import pytest

from kinematics.robots import planar_2r
from planning.bounds import JointBounds
from planning.solvers.casadi_fixed_path import fixed_path_min_time
from planning.solvers.casadi_free_path import Cone, free_path_min_time
from planning.solvers.ruckig_adapter import ruckig_joint_space, ruckig_path_timing
from planning.solvers.toppra_adapter import toppra_min_time
from planning.waypoints import waypoint_path
from tests.conftest import exam_tangent_problem

PROB = exam_tangent_problem()
V = JointBounds((2.0, 3.0))
VA = JointBounds((2.0, 3.0), (10.0, 10.0))
VAJ = JointBounds((2.0, 3.0), (10.0, 10.0), (100.0, 100.0))
TABLE = planar_2r(2.0, 1.0)


@pytest.mark.parametrize("bounds", [V, VA], ids=["velocity", "vel-acc"])
def test_bench_toppra(benchmark, bounds):
    assert benchmark(toppra_min_time, PROB.path, bounds).ok


@pytest.mark.parametrize("bounds", [V, VA], ids=["velocity", "vel-acc"])
def test_bench_casadi_fixed_path(benchmark, bounds):
    assert benchmark(fixed_path_min_time, PROB.path, bounds, n=200).ok


@pytest.mark.parametrize("bounds", [VA], ids=["vel-acc"])
def test_bench_repair_default(benchmark, bounds):
    r = benchmark(fixed_path_min_time, PROB.path, bounds)        # 2500 adaptive, repaired
    assert r.ok and "raw" in r.details


SPLINE = waypoint_path(np.cumsum(np.random.default_rng(1).uniform(-1, 1, (5, 6)), axis=0))
B6 = JointBounds((1.0,) * 6, (2.0,) * 6)


def test_bench_toppra_spline_6dof(benchmark):
    assert benchmark(toppra_min_time, SPLINE, B6, n=400).ok      # target < 50 ms


def test_bench_casadi_spline_6dof(benchmark):
    fixed_path_min_time(SPLINE, B6, n=200)                       # build the NLP once
    assert benchmark(fixed_path_min_time, SPLINE, B6, n=200).ok  # target < 500 ms


@pytest.mark.parametrize("method", ["toppra", "casadi"])
def test_bench_ur5_comparison_setting(benchmark, method):
    from planning.retime import retime
    from studies.compare.ur5 import SOLVER_OPTIONS, ur5_problem
    path, _, _, va, _, _ = ur5_problem()
    retime(path, va, method, **SOLVER_OPTIONS[method])          # build the NLP once
    assert benchmark(retime, path, va, method, **SOLVER_OPTIONS[method]).ok  # 50 / 500 ms


def test_bench_casadi_free_path(benchmark):
    def run():
        return free_path_min_time(PROB.q_A, PROB.q_B, VA,
                                  fk=lambda q: TABLE.fk_symbolic(q)[0][:2, 3],
                                  departure=Cone(PROB.dp_A, 20, 0.1),
                                  arrival=Cone(PROB.dp_B, 20, 0.1))
    assert benchmark(run).ok


def test_bench_ruckig_path(benchmark):
    assert benchmark(ruckig_path_timing, PROB.path, VAJ).ok


@pytest.fixture(scope="module")
def jerk_reference():
    from planning.references.jerk import fixed_path_jerk

    return fixed_path_jerk(PROB.path, VAJ, n=40)


def test_bench_ruckig_path_piecewise(benchmark, jerk_reference):
    r"""Piecewise ruckig between slowed states of fixed-path-jerk (n = 40, computed once,
    not timed): the time of ruckig-path given the reference."""
    r = benchmark(ruckig_path_timing, PROB.path, VAJ, reference=jerk_reference)
    assert r.ok and r.details["candidate"] == "piecewise"


def test_bench_ruckig_joint_space(benchmark):
    assert benchmark(ruckig_joint_space, PROB.q_A, PROB.q_B, VAJ).ok


def test_bench_toppra_richardson(benchmark):
    r = benchmark(toppra_min_time, PROB.path, VA, n=800, extrapolate=True)
    assert "T_extrapolated" in r.details
