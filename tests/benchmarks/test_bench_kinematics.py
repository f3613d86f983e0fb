import numpy as np

from kinematics import PlanarCamera, ik_spatial_3r, triangulate
from kinematics.robots import spatial_3r

ROBOT = spatial_3r(0.7, 0.5, 0.5)


def test_bench_batched_fk_jacobian_1e5(benchmark):
    q = np.random.default_rng(0).uniform(-np.pi, np.pi, size=(100_000, 3))

    def run():
        return ROBOT.position_and_jacobian(q)

    p, J = benchmark(run)
    assert p.shape == (100_000, 3) and J.shape == (100_000, 3, 3)


def test_bench_triangulation(benchmark):
    c1 = PlanarCamera((0.4, 0.8), np.pi / 3, 0.010)
    c2 = PlanarCamera((0.4, -0.8), 2 * np.pi / 3, 0.012)
    r = benchmark(triangulate, c1, 0.006, c2, -0.002)
    assert r.condition < 1e3


def test_bench_ik_all_solutions(benchmark):
    sols = benchmark(ik_spatial_3r, [0.5, 0.2, 0.9], 0.7, 0.5, 0.5)
    assert len(sols) == 4
