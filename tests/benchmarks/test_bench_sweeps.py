r"""Throughput of the velocity-bounds sweep with 1 and 2 local workers, and the cost of one
point in this process.

The grid is ``SWEEP_BENCH_POINTS`` values per axis (default 3, i.e. 9 points, so that
the plain test run stays short; 10 gives the 100-point figure); the issue's target
(2,500 points in < 60 s on 2 workers, >= 1.6x from 1 to 2) is measured with
``SWEEP_BENCH_POINTS=50``:

    SWEEP_BENCH_POINTS=50 python -m pytest tests/benchmarks/test_bench_sweeps.py \
        --benchmark-enable --dist no

``extra_info`` of each sweep: ``points_per_second`` (wall, cluster start included),
``extrapolated_2500_s`` (2,500 points at that rate), ``cpu_s`` (CPU of this process
and of the worker processes, which are reaped when the cluster closes:
``RUSAGE_CHILDREN``) and ``cpu_per_point_s``; a loaded machine inflates the wall figures
far more than the CPU ones.  The point benchmark gives ``cpu_per_point_s`` of the point
function alone (``time.process_time``).

Measured on branch sweep (one-solve velocity caps, workers without dask's
MALLOC_TRIM_THRESHOLD_) on the 2-core machine shared with 4-5 other agents (load
3-5): 2,500 points in 328 s on 2 workers (294 s CPU, 0.118 s a point) and 349 s on 1
(271 s CPU, 0.108 s a point); the other agents left the sweep about one core, so 1 -> 2
workers (1.06x) is not a scaling figure.  The point alone: 0.091-0.095 s CPU (base
10b9934: 0.38 s).  At 0.11 s CPU a point, 2 idle cores need ~140 s for 2,500 points:
the < 60 s target is not met; 70 % of a point is planning.verify of its four trajectories.

Measured on branch verify (vectorised exact peak search, cheaper consistency check; same
machine, load 1.7-1.9): 2,500 points in 78.4 s on 2 workers (141.1 s CPU, 0.056 s a
point) and 144.5 s on 1 (146.8 s CPU, 0.059 s a point): 1.84x from 1 to 2 workers.  The
point alone: 0.046-0.048 s CPU (verify of its four trajectories 17-19 ms, was 67-70 ms).
At 0.056 s CPU a point, 2 idle cores need ~70 s: the < 60 s target is still not met.

Measured on branch s4-sweep (toppra's per-stage steps without their Python overhead,
cached bound-free part of the velocity caps, verify's samples in the consistency check's
calls, the embedded cluster's periodic chores slowed) against its base 0c9a8e3, run back
to back on the same machine under heavy load (load average 4.1-6.6 on 2 cores: the other
agents held 2-4 cores' worth of work, so the wall times and the 1 -> 2 worker ratio say
little): 2,500 points on 2 workers 194.7 s wall, 122.1 s CPU, 0.049 s a point (base:
206.8 s, 155.3 s, 0.062 s) and on 1 worker 232.5 s, 118.0 s, 0.047 s (base: 253.8 s,
174.7 s, 0.070 s); the scheduler's process 6.0-6.2 s CPU (base 13.4-13.6 s).  All 12,500
rows equal the base's but for ``solve_time_s``.  The point alone (``time.process_time``,
same load, 3 x 100 points, best): 0.038-0.040 s CPU (base 0.047-0.052 s).  At ~0.040 s
CPU a point plus ~3 s of start-up per worker, 2 idle cores need ~53 s for 2,500 points;
that is an estimate from CPU time, the < 60 s figure was not observed on this machine.
"""

import os
import resource
import time

import pytest

from studies.sweeps.engine import run_sweep
from studies.sweeps.registry import STUDIES

N = int(os.environ.get("SWEEP_BENCH_POINTS", "3"))
ST = STUDIES["velocity-bounds"]


def _cpu() -> float:
    ch = resource.getrusage(resource.RUSAGE_CHILDREN)
    return time.process_time() + ch.ru_utime + ch.ru_stime


@pytest.mark.parametrize("workers", [1, 2])
def test_bench_velocity_bounds_sweep(benchmark, tmp_path_factory, workers):
    cpu = []

    def run():
        out = tmp_path_factory.mktemp(f"sweep{workers}")
        c0 = _cpu()
        s = run_sweep("velocity-bounds", ST.space(N), out, fn=ST.fn, columns=ST.columns,
                      settings=ST.settings, workers=workers, progress=False)
        cpu.append(_cpu() - c0)
        return s

    s = benchmark.pedantic(run, rounds=1, iterations=1)
    assert s.written == N * N and s.failed == 0
    benchmark.extra_info.update(
        points=s.total, workers=workers, seconds=s.seconds,
        points_per_second=s.written / s.seconds,
        extrapolated_2500_s=2500 * s.seconds / s.written,
        cpu_s=cpu[0], cpu_per_point_s=cpu[0] / s.written)


def test_bench_velocity_bounds_point(benchmark):
    pts = ST.space(N).points()
    ST.fn(pts[0], ST.settings)                    # imports, solver construction
    it = iter(range(10 ** 9))
    cpu = []

    def one():
        p = pts[next(it) % len(pts)]
        c0 = time.process_time()
        rows = ST.fn(p, ST.settings)
        cpu.append(time.process_time() - c0)
        return rows

    rows = benchmark.pedantic(one, rounds=max(10, len(pts)), iterations=1)
    assert len(rows) == 5 and [r["verified"] for r in rows].count(True) == 4
    benchmark.extra_info.update(cpu_per_point_s=sum(cpu) / len(cpu), rounds=len(cpu))
