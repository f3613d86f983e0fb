import numpy as np

from planning.tracking.simulation import simulate
from studies.exam.exercise4_tracking import exam_tracker

Q0 = np.array([0.0, np.pi / 6, -np.pi / 2])


def test_bench_control_law_evaluation(benchmark):
    tr = exam_tracker()
    tr(0.0, Q0)                                   # compile once
    qd = benchmark(tr, 0.3, Q0)
    assert qd.shape == (3,)


def test_bench_closed_loop_simulation(benchmark):
    tr = exam_tracker()
    tr(0.0, Q0)
    sim = benchmark(simulate, tr, Q0, 3.0)
    assert sim.status == "success"
