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


def _with_cpu(benchmark, f, *args, **kwargs):
    """benchmark(f, ...) with the median CPU time of the measured calls (time.process_time,
    less affected by the load of the shared 2-core machine) in extra_info["cpu_median_s"]."""
    from tests.benchmarks._cpu import cpu_recorded

    call, cpu = cpu_recorded(f, *args, **kwargs)
    r = benchmark(call)
    benchmark.extra_info["cpu_median_s"] = float(np.median(cpu))
    return r


# Phase-plane benchmarks, CPU median on the loaded 2-core machine, before (0c9a8e3) ->
# after the plain-float kernels and the staged root search (s4-phase): exam cubic
# 22.3 -> ~12 ms, 7-DoF cubic 45 -> ~30 ms, 7-DoF spline 120 -> ~81 ms, UR5 reference
# (retime) 93-103 -> ~60 ms (same results to the last bit on 149 seeded problems).
# Round 2 (s4-phase2: slope-tie decisions on the tied arcs only, no event search along
# segments of U in the forward pass, plain-float scale maxima and candidate matrices),
# CPU median of this file, base 830e974 -> after, same machine and load: exam 12.0 -> 11.3
# ms, 7-DoF cubic 30.8 -> 27.2 ms, 7-DoF spline 84.0 -> 71.6 ms, UR5 61.4 -> 57.1 ms
# (alternating runs of 25 calls: UR5 61 -> 52-56 ms); bit-identical on 149 problems.
# Round 3 (s5-phase): no speed gain kept.  Per-path root caches of the backward pass's
# event batches measured slower (32 distinct batches for 34 searches on the 7-DoF spline:
# the eigenvalues of every row cost more than the staged search near the point); caching
# the sign-change roots alone (23 of those 34 events) was within the load noise and moved
# an ill-conditioned event by 1e-11 (a sampled acceleration check failed at 1.8e-9 over
# the bound).  The round's correctness fixes (velocity-curve poles) cost 2-3 %: paired
# alternating calls in one process, CPU medians of 50 on the loaded machine, exam 18.40 ->
# 18.86 ms, 7-DoF cubic 44.75 -> 46.14, 7-DoF spline 117.9 -> 119.9, UR5 phase_plane
# 100.2 -> 103.1 (paired ratios 1.029, 1.022, 1.030, 1.020).
# Round 4 (s7-speed): numpy wrappers bypassed (convolve, einsum, argmax, nonzero, np.roots,
# int exponent casts), series memoised per curve and point, candidate sets built from
# per-piece parts, the ceiling-meet search in plain floats; bit-identical on 186 problems
# (T, switching points, sampled q, q', q'', b, t(s)).  Paired alternating calls in one
# process, CPU medians of 50 (load 7-9 on 2 cores), main 2f73d0b -> s7-speed: exam 14.96 ->
# 13.05 ms, 7-DoF cubic 35.7 -> 31.5, 7-DoF spline 84.3 -> 73.7, UR5 phase_plane 64.2 -> 56.8
# (paired ratios 0.875, 0.896, 0.884, 0.874).  The targets (5 / 20 ms) are not met: the
# time is spread over ~10^4 Python-level operations per solve (no function above 6 % own
# time); LAPACK's eigenvalues are 7-8 % of it, the event root searches 30-40 %.
# Round 5 (s8-speed, algorithmic): half of the backward pass's events are sign changes of
# q_j' or of a pair's cross term (7-DoF cubic 9 of 19, spline 23 of 40); their roots are
# path-only, now found once per pass in one batched call (sign_roots.py) instead of in
# every event search; a member of the maximum velocity curve is carried across a sign
# change it does not depend on without a new decision (backward, and forward on U), and
# only the event rows that changed with the signs are searched again.  Rows searched per
# solve 1187 -> 412 (7-DoF cubic), 2536 -> 1093 (spline); decisions 25 -> 16, 79 -> 36.
# T within 3.8e-16 and switching points within 3.8e-15 (relative) of main on the
# 186-problem baseline.  Paired alternating calls in one process, CPU medians of 50 (load
# 7-8 on 2 cores), main 968a6d5 -> s8-speed: exam 12.43 -> 11.94 ms, 7-DoF cubic 29.76 ->
# 26.14, 7-DoF spline 68.27 -> 60.06, UR5 phase_plane 52.23 -> 50.00 (paired ratios 0.955,
# 0.876, 0.874, 0.960); this file's CPU medians: exam 12.70 -> 11.63, 7-DoF cubic 31.33 ->
# 25.80, 7-DoF spline 74.39 -> 58.01 ms.  The targets (5 / 20 ms) are still not met.
# Round 6 (session 9, s9-speed): event roots without eigenvalues where certain
# (bracket_roots.py): Bernstein subdivision, left to right, proves an interval root-free
# (one sign, 1e-7 of the largest, 1e-12 of the terms) or holding one simple root
# (monotone, sign change), polished by bracketed Newton to rounding from a level->=3
# bracket (all routes of the event search bit-identical); eigenvalues where undecided
# (tangencies, near-real pairs).  Also the sign-row roots per pass, earliest_roots_each,
# rest states without series, signs reused by the forward pass.  T within 4.2e-16,
# switching points 1.4e-15 of main on the 186-problem baseline, structures identical.
# Paired alternating CPU medians of 50 (load 2-3), main d061e26 -> s9-speed: exam 11.52
# -> 10.73 ms, 7-DoF cubic 25.11 -> 22.59, 7-DoF spline 58.53 -> 55.31, UR5 retime
# 52.95 -> 47.37 (paired ratios 0.941, 0.903, 0.947, 0.886).  With it (s9-lead): the
# pre-processing builds a light piece for the stop search and the pair cross terms in one
# batch (bit-identical; 7-DoF cubic preprocess 1.90 -> 1.01 ms CPU).  Merged, this file on
# a quiet machine (wall min / median): exam 10.07 / 10.29 ms, 7-DoF cubic 20.19 / 20.43,
# 7-DoF spline 50.15 / 50.62, UR5 reference 40.95 / 41.40.  Targets (5 / 20 ms) not met.
def test_bench_phase_plane_exam_cubic(benchmark):
    # the exam's 2-DoF cubic: target < 5 ms
    path = cubic_hermite_path([np.pi / 2, np.pi], [0, 0], [-2.5, 2.5], [-0.3, -0.1])
    b = JointBounds((2.0, 3.0), (10.0, 10.0))
    r = _with_cpu(benchmark, phase_plane, path, b)
    assert r.status == "optimal" and abs(r.T - 1.620280260446) < 1e-11


def _bounds7(rng):
    return JointBounds(rng.uniform(0.5, 2, 7), rng.uniform(0.5, 2, 7))


def test_bench_phase_plane_7dof_cubic(benchmark):
    # a random 7-DoF cubic: target < 20 ms
    rng = np.random.default_rng(0)
    path = PolynomialPath(rng.normal(size=(4, 7)))
    r = _with_cpu(benchmark, phase_plane, path, _bounds7(rng))
    assert r.status == "optimal"


def test_bench_phase_plane_7dof_spline(benchmark):
    # a 7-DoF cubic spline through 5 waypoints: target < 20 ms
    rng = np.random.default_rng(1)
    path = waypoint_path(rng.normal(size=(5, 7)))
    r = _with_cpu(benchmark, phase_plane, path, _bounds7(rng))
    assert r.status == "optimal"


def test_bench_reference_ur5(benchmark):
    # the UR5 problem's reference (6-DoF, 5-waypoint spline, retime): target < 50 ms
    from planning.retime import retime
    from studies.compare.ur5 import ur5_problem

    path, _, _, bva, _, _ = ur5_problem()
    r = _with_cpu(benchmark, retime, path, bva, method="reference")
    assert r.status == "optimal" and r.T > 0 and r.trajectory.duration == r.T


def test_bench_verify_velocity_sweep_trajectories(benchmark):
    # planning.verify of the four trajectories of one velocity-bounds sweep point (two
    # uniform scalings, toppra's and casadi's profiles, n = 200), each built afresh so that
    # no cached exact pieces are reused; extra_info: CPU per set (time.process_time).
    # Measured on the loaded 2-core machine: 67-70 ms CPU before (aed08cf), ~17 ms after.
    import time

    from planning.references.uniform_scaling import min_uniform_time
    from planning.solvers.casadi_fixed_path import fixed_path_min_time_velocity
    from planning.solvers.toppra_adapter import toppra_min_time_velocity
    from planning.trajectory import ProfileTrajectory
    from planning.verify import verify

    path, bc = PROB.path, PROB.boundary_conditions()
    V = JointBounds((1.7, 3.2))
    T = min_uniform_time(path, cubic_law(), V).T
    prof = [r.trajectory for r in (toppra_min_time_velocity(path, V, n=200),
                                   fixed_path_min_time_velocity(path, V, n=200))]
    cpu = []

    def four():
        trs = [PathTrajectory(path, cubic_law(), T), PathTrajectory(path, cubic_law(), 1.1 * T)]
        trs += [ProfileTrajectory(p.path, p.s, p.sdot) for p in prof]
        c0 = time.process_time()
        reps = [verify(tr, V, bc, samples=1001) for tr in trs]
        cpu.append(time.process_time() - c0)
        return reps

    reps = benchmark.pedantic(four, rounds=20, iterations=1)
    assert all(r.feasible and r.positions_ok for r in reps)
    benchmark.extra_info["cpu_per_set_s"] = float(np.median(cpu))
