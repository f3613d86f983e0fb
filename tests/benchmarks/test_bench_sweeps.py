r"""Throughput of the velocity-bounds sweep with 1 and 2 local workers.

The grid is ``SWEEP_BENCH_POINTS`` values per axis (default 3, i.e. 9 points, so that
the plain test run stays short; 10 gives the 100-point figure); the issue's target is
measured with
``SWEEP_BENCH_POINTS=50`` (2,500 points):

    SWEEP_BENCH_POINTS=50 python -m pytest tests/benchmarks/test_bench_sweeps.py \
        --benchmark-enable

Measured on branch sweeps-robust (store: SQLite record + fsynced CSV per chunk) on a
machine shared with other agents (2 cores, load average 5-6.5): 400 points in 140 s on 2
workers and 110 s on 1, i.e. contention-bound, not a valid scaling figure; an A/B of 100
points on 2 workers, same load, alternated: main 139.5 s and 93.2 s, this branch 34.7 s
and 14.8 s (no slowdown from the store).  The 2,500-point target (< 60 s on 2 workers,
>= 1.6x from 1 to 2) needs an idle machine to check.
"""

import os

import pytest

from studies.sweeps.engine import run_sweep
from studies.sweeps.registry import STUDIES

N = int(os.environ.get("SWEEP_BENCH_POINTS", "3"))


@pytest.mark.parametrize("workers", [1, 2])
def test_bench_velocity_bounds_sweep(benchmark, tmp_path_factory, workers):
    st = STUDIES["velocity-bounds"]

    def run():
        out = tmp_path_factory.mktemp(f"sweep{workers}")
        return run_sweep("velocity-bounds", st.space(N), out, fn=st.fn, columns=st.columns,
                         workers=workers, progress=False)

    s = benchmark.pedantic(run, rounds=1, iterations=1)
    benchmark.extra_info["points"] = s.total
    benchmark.extra_info["points_per_second"] = s.written / s.seconds
    assert s.written == N * N and s.failed == 0
