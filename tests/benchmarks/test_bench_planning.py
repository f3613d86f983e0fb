import numpy as np

from planning.bounds import JointBounds
from planning.feasibility import peak
from planning.paths import PolynomialPath, cubic_hermite_path
from planning.references.phase_plane import phase_plane
from planning.references.velocity import min_time_velocity
from planning.timing import cubic_law
from planning.trajectory import PathTrajectory
from planning.waypoints import waypoint_path
from tests.conftest import exam_tangent_problem

PROB = exam_tangent_problem()


def test_bench_closed_form_velocity_min_time(benchmark):
    r = benchmark(min_time_velocity, PROB.path, (2.0, 3.0))
    assert r.T > 0


def test_bench_exact_peak_search(benchmark):
    tr = PathTrajectory(PROB.path, cubic_law(), 2.0)
    p = benchmark(peak, tr, 1, 1)
    assert p.value > 3


def test_bench_phase_plane_exam_cubic(benchmark):
    # the exam's 2-DoF cubic: target < 5 ms
    path = cubic_hermite_path([np.pi / 2, np.pi], [0, 0], [-2.5, 2.5], [-0.3, -0.1])
    b = JointBounds((2.0, 3.0), (10.0, 10.0))
    r = benchmark(phase_plane, path, b)
    assert r.status == "optimal" and abs(r.T - 1.620280260446) < 1e-11


def _bounds7(rng):
    return JointBounds(rng.uniform(0.5, 2, 7), rng.uniform(0.5, 2, 7))


def test_bench_phase_plane_7dof_cubic(benchmark):
    # a random 7-DoF cubic: target < 20 ms
    rng = np.random.default_rng(0)
    path = PolynomialPath(rng.normal(size=(4, 7)))
    r = benchmark(phase_plane, path, _bounds7(rng))
    assert r.status == "optimal"


def test_bench_phase_plane_7dof_spline(benchmark):
    # a 7-DoF cubic spline through 5 waypoints: target < 20 ms
    rng = np.random.default_rng(1)
    path = waypoint_path(rng.normal(size=(5, 7)))
    r = benchmark(phase_plane, path, _bounds7(rng))
    assert r.status == "optimal"


def test_bench_reference_ur5(benchmark):
    # the UR5 problem's reference (6-DoF, 5-waypoint spline, retime): target < 50 ms
    from planning.retime import retime
    from studies.compare.ur5 import ur5_problem

    path, _, _, bva, _, _ = ur5_problem()
    r = benchmark(retime, path, bva, method="reference")
    assert r.status == "optimal" and r.T > 0 and r.trajectory.duration == r.T
