r"""fixed-path-jerk at the default grid: the exam path and the UR5 waypoint problem.

The V+A warm start is computed once outside the timed call (it does not depend on
the jerk bounds and is reused across them); the compiled NLP is cached per
structure, so the timed rounds measure the solve itself.  The CPU time of the
measured calls (``time.process_time``, less affected by a loaded machine than the
wall time) is kept in ``extra_info``.
"""


import numpy as np
import pytest

from planning.bounds import JointBounds
from planning.paths import cubic_hermite_path
from planning.references.jerk import fixed_path_jerk, va_warm_start
from studies.compare.ur5 import ur5_problem
from tests.benchmarks._cpu import cpu_recorded

EXAM = cubic_hermite_path([np.pi / 2, np.pi], [0, 0], [-2.5, 2.5], [-0.3, -0.1])
B_EXAM = JointBounds((2.0, 3.0), (10.0, 10.0), (100.0, 100.0))


def _cpu_timed(benchmark, fn, args, kwargs, rounds):
    call, cpu = cpu_recorded(fn, *args, **kwargs)
    r = benchmark.pedantic(call, rounds=rounds, iterations=1)
    benchmark.extra_info["cpu_s"] = cpu
    benchmark.extra_info["iterations"] = r.iterations
    benchmark.extra_info["T"] = r.T
    return r


@pytest.mark.slow
def test_bench_fixed_path_jerk_exam(benchmark):
    warm = va_warm_start(EXAM, B_EXAM)
    fixed_path_jerk(EXAM, B_EXAM, warm=warm)          # compile outside the timing
    r = _cpu_timed(benchmark, fixed_path_jerk, (EXAM, B_EXAM), {"warm": warm}, 2)
    assert r.ok


@pytest.mark.slow
def test_bench_fixed_path_jerk_exam_refined_n50(benchmark):
    warm = va_warm_start(EXAM, B_EXAM)
    kw = {"warm": warm, "n": 50, "refine": 1.0}
    fixed_path_jerk(EXAM, B_EXAM, **kw)
    r = _cpu_timed(benchmark, fixed_path_jerk, (EXAM, B_EXAM), kw, 2)
    assert r.ok


@pytest.mark.slow
def test_bench_fixed_path_jerk_ur5(benchmark):
    if benchmark.disabled:                  # 20 s: a timing, run with --benchmark-enable
        pytest.skip("timing only: python -m pytest tests/benchmarks --benchmark-enable "
                    "--dist no")
    path, _, _, _, VAJ, _ = ur5_problem()
    warm = va_warm_start(path, VAJ)
    r = _cpu_timed(benchmark, fixed_path_jerk, (path, VAJ), {"warm": warm}, 1)
    assert r.ok
