from planning.tracking.simulation import simulate


def test_bench_control_law_evaluation(benchmark, exam_tracker):
    tr, q0 = exam_tracker.tracker, exam_tracker.q0
    tr(0.0, q0)                                   # compile once
    qd = benchmark(tr, 0.3, q0)
    assert qd.shape == (3,)


def test_bench_closed_loop_simulation(benchmark, exam_tracker):
    tr, q0 = exam_tracker.tracker, exam_tracker.q0
    tr(0.0, q0)
    sim = benchmark(simulate, tr, q0, exam_tracker.t_end)
    assert sim.status == "success"
