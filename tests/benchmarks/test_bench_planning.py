from planning.bounds import JointBounds
from planning.feasibility import peak
from planning.references.phase_plane import phase_plane
from planning.references.velocity import min_time_velocity
from planning.timing import cubic_law
from planning.trajectory import PathTrajectory
from studies.exam.tangent import tangent_problem

PROB = tangent_problem()


def test_bench_closed_form_velocity_min_time(benchmark):
    r = benchmark(min_time_velocity, PROB.path, (2.0, 3.0))
    assert r.T > 0


def test_bench_exact_peak_search(benchmark):
    tr = PathTrajectory(PROB.path, cubic_law(), 2.0)
    p = benchmark(peak, tr, 1, 1)
    assert p.value > 3


def test_bench_phase_plane(benchmark):
    b = JointBounds((2.0, 3.0), (10.0, 10.0))
    r = benchmark(phase_plane, PROB.path, b)
    assert r.status == "optimal"
