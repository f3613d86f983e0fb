r"""fixed-path-jerk: verified feasibility (exact jerk peak search), brackets, scale
invariance, failures without a number, the convergence helper.  Kept small: the
machine is shared (grids of 20-40 intervals; the default grid is benchmarked)."""

import numpy as np
import pytest

from planning.bounds import JointBounds
from planning.errors import InvalidInputError
from planning.paths import PolynomialPath, cubic_hermite_path
from planning.references.jerk import (
    DEFAULT_N,
    JerkTrajectory,
    WarmStart,
    fixed_path_jerk,
    jerk_convergence,
    richardson,
    va_warm_start,
)
from planning.references.jerk.solve import _node_times
from planning.results import Status
from planning.retime import retime
from planning.solvers.ruckig_adapter import ruckig_path_timing
from planning.verify import BoundaryConditions, verify
from planning.waypoints import waypoint_path

EXAM = cubic_hermite_path([np.pi / 2, np.pi], [0, 0], [-2.5, 2.5], [-0.3, -0.1])
B_EXAM = JointBounds((2.0, 3.0), (10.0, 10.0), (100.0, 100.0))
T_VA_EXAM = 1.620280          # exact V+A optimum (phase plane)
# converged estimate (session 8, after the LICQ fix of the rest-node rows): Richardson on the
# refined grids N = 100, 200, 400 (T = 1.7412664, 1.7407081, 1.7405701; order 2.02) gives
# 1.7405247; second route, the uniform grids N = 200, 400, 800 (1.7411588, 1.7406997,
# 1.7405717; order 1.84) give 1.7405222 (1.4e-6 apart); the pre-asymptotic refined triple
# 50, 100, 200 (order 1.51) gives 1.7404050.  (Before the fix: 1.7405231 / 1.7405225.)
T_JERK_EXAM = 1.74052
PATH1 = PolynomialPath(np.array([[0.0], [1.0], [0.5], [-0.7]]), (0.0, 2.0))
B1 = JointBounds((1.0,), (2.0,), (5.0,))


def _verified(res, path, bounds):
    assert res.status == Status.OPTIMAL, res.message
    tr = res.trajectory
    assert isinstance(tr, JerkTrajectory) and tr.max_order == 3
    assert abs(tr.duration - res.T) < 1e-12
    q = path(np.array(path.s_range))
    bc = BoundaryConditions(tuple(q[0]), tuple(q[1]), rest=True)
    rep = verify(tr, bounds, bc)
    assert rep.ok, rep.summary()
    assert "jerk" in rep.ratios
    # every path breakpoint is a node of the time grid
    for b in path.breakpoints:
        assert np.min(np.abs(tr.s - b)) < 1e-12 * max(1.0, abs(b))
    return rep


@pytest.fixture(scope="module")
def exam_warm():
    return va_warm_start(EXAM, B_EXAM)


@pytest.fixture(scope="module")
def exam40(exam_warm):
    return fixed_path_jerk(EXAM, B_EXAM, n=40, warm=exam_warm)


def test_exam_verified_and_bracketed(exam40):
    _verified(exam40, EXAM, B_EXAM)
    T_ruckig = ruckig_path_timing(EXAM, B_EXAM).T
    assert T_VA_EXAM <= exam40.T <= T_ruckig
    assert abs(exam40.T / T_JERK_EXAM - 1) < 0.012      # N = 40: within 1.2 %
    assert exam40.method == "fixed-path-jerk" and exam40.iterations > 0


def test_refined_grid_beats_uniform_on_exam(exam40, exam_warm):
    ref = fixed_path_jerk(EXAM, B_EXAM, n=40, warm=exam_warm, refine=1.0)
    _verified(ref, EXAM, B_EXAM)
    h_uni, h_ref = np.diff(exam40.trajectory.t), np.diff(ref.trajectory.t)
    assert np.ptp(h_uni) < 1e-9 * h_uni.max()          # default, one piece: uniform in time
    assert h_ref.max() > 2 * h_ref.min()               # refined: not uniform
    assert T_JERK_EXAM < ref.T < exam40.T              # and closer to the optimum
    assert ref.details["refine"] == 1.0 and exam40.details["refine"] == 0


def test_node_times_equidistribute(exam_warm):
    prof = exam_warm.profile
    t_bp = np.array([0.0, 0.4, prof.duration])
    Ni = np.array([7, 13])
    for r in (0.0, 1.0, 3.0):
        tn = _node_times(prof, 1.0, t_bp, Ni, r)
        assert tn.size == Ni.sum() + 1 and np.all(np.diff(tn) > 0)
        assert tn[0] == 0.0 and tn[-1] == prof.duration and abs(tn[7] - 0.4) < 1e-12
    uni = _node_times(prof, 1.0, t_bp, Ni, 0.0)
    np.testing.assert_allclose(np.diff(uni[:8]), 0.4 / 7)
    # the refined grid is densest where the V+A acceleration jumps
    ref = _node_times(prof, 1.0, t_bp[[0, 2]], np.array([40]), 1.0)
    tm, h = 0.5 * (ref[1:] + ref[:-1]), np.diff(ref)
    jumps = prof.t[1:][np.abs(np.diff(prof.sddot)) > 0.5 * np.abs(np.diff(prof.sddot)).max()]
    near = np.min(np.abs(tm[:, None] - jumps[None, :]), axis=1) < 0.03 * prof.duration
    assert near.any() and h[near].mean() < h[~near].mean()


def test_chain_rule_consistency(exam40):
    tr = exam40.trajectory
    tb = np.asarray(tr.breakpoints)
    t, eps = 0.5 * (tb[1:] + tb[:-1]), 1e-6
    for k in range(3):
        fd = (tr(t + eps, k) - tr(t - eps, k)) / (2 * eps)
        assert np.abs(fd - tr(t, k + 1)).max() / (1 + np.abs(tr(t, k + 1)).max()) < 1e-4


def test_joint_polynomials_match_evaluation(exam40):
    tr = exam40.trajectory
    for a, b, q in tr.joint_polynomials(1)[::7]:
        t = np.linspace(a, b, 6)[:-1]          # the jerk jumps at the nodes
        np.testing.assert_allclose(q.deriv(3)(t), tr(t, 3)[:, 1], rtol=1e-7, atol=1e-6)


def test_failed_solve_returns_no_number(exam_warm):
    r = fixed_path_jerk(EXAM, B_EXAM, n=20, warm=exam_warm, ipopt={"ipopt.max_iter": 3})
    assert r.status == Status.FAILED and r.T is None and r.trajectory is None
    assert r.message == "Maximum_Iterations_Exceeded"


def test_failed_attempts_retried_other_barrier_then_from_quintic(monkeypatch, exam_warm):
    import dataclasses

    import planning.references.jerk.solve as sv

    calls, solve = [], sv._solve

    def failing(k):
        def run(*args):
            r = solve(*args)
            calls.append((r.details["warm"], (args[4] or {}).get("ipopt.mu_strategy")))
            if len(calls) <= k:
                return dataclasses.replace(r, status=Status.FAILED, T=None, trajectory=None,
                                           message=f"forced {len(calls)}")
            return r
        return run

    # the first attempt fails: the same warm start with the other barrier update
    # (the default is adaptive: the retry is monotone, and adaptive after monotone)
    assert sv.IPOPT_DEFAULTS["ipopt.mu_strategy"] == "adaptive"
    monkeypatch.setattr(sv, "_solve", failing(1))
    r = fixed_path_jerk(EXAM, B_EXAM, n=20, warm=exam_warm)
    assert [c[1] for c in calls] == [None, "monotone"]
    assert "quintic" not in calls[1][0]
    assert r.details["first_attempt"]["message"] == "forced 1"
    assert [f["message"] for f in r.details["failed_attempts"]] == ["forced 1"]
    _verified(r, EXAM, B_EXAM)
    calls.clear()
    r = fixed_path_jerk(EXAM, B_EXAM, n=20, warm=exam_warm,
                        ipopt={"ipopt.mu_strategy": "monotone"})
    assert [c[1] for c in calls] == ["monotone", "adaptive"]
    _verified(r, EXAM, B_EXAM)
    # both fail: the quintic law, with the caller's options
    calls.clear()
    monkeypatch.setattr(sv, "_solve", failing(2))
    r = fixed_path_jerk(EXAM, B_EXAM, n=20, warm=exam_warm)
    assert len(calls) == 3 and "quintic" in calls[2][0] and calls[2][1] is None
    assert [f["message"] for f in r.details["failed_attempts"]] == ["forced 1", "forced 2"]
    _verified(r, EXAM, B_EXAM)
    assert r.details["T_va"] == exam_warm.T_va
    # all three fail: status failed, no number
    calls.clear()
    monkeypatch.setattr(sv, "_solve", failing(3))
    r = fixed_path_jerk(EXAM, B_EXAM, n=20, warm=exam_warm)
    assert len(calls) == 3 and r.status == Status.FAILED and r.T is None
    assert len(r.details["failed_attempts"]) == 3
    calls.clear()
    r = fixed_path_jerk(EXAM, B_EXAM, n=20, warm=exam_warm, retry=False)
    assert len(calls) == 1 and r.status == Status.FAILED and r.T is None


def test_bounds_without_jerk_or_acceleration_rejected():
    for b in (JointBounds((2.0, 3.0), (10.0, 10.0)), JointBounds((2.0, 3.0), None, (1.0, 1.0))):
        with pytest.raises(InvalidInputError, match="bounds"):
            fixed_path_jerk(EXAM, b)
    with pytest.raises(InvalidInputError, match="bounds"):
        fixed_path_jerk(EXAM, JointBounds((1.0,), (1.0,), (1.0,)))
    for bad in (-1.0, "x", float("nan")):
        with pytest.raises(InvalidInputError, match="refine"):
            fixed_path_jerk(EXAM, B_EXAM, refine=bad)


@pytest.mark.slow   # the V+A warm start (old reference + verify) is slow here
def test_retime_reference_chooses_jerk():
    r = retime(PATH1, B1, "reference", n=20)
    assert r.method == "fixed-path-jerk" and r.ok


@pytest.mark.slow   # the V+A warm start (old reference + verify) is slow here
def test_one_joint_and_scale_invariance():
    base = fixed_path_jerk(PATH1, B1, n=20)
    _verified(base, PATH1, B1)
    assert base.details["T_va"] < base.T
    c = 1e3                                          # time scaled by c
    slow = JointBounds((1.0 / c,), (2.0 / c**2,), (5.0 / c**3,))
    r = fixed_path_jerk(PATH1, slow, n=20)
    assert r.ok and abs(r.T / c / base.T - 1) < 1e-6
    lam = 1e-3                                       # path parameter scaled by lam
    coef = np.array([[0.0], [1.0], [0.5], [-0.7]]) / lam ** np.arange(4)[:, None]
    r = fixed_path_jerk(PolynomialPath(coef, (0.0, 2.0 * lam)), B1, n=20)
    assert r.ok and abs(r.T / base.T - 1) < 1e-6


def test_three_joints():
    c = np.random.default_rng(1).normal(size=(4, 3))
    p = PolynomialPath(c)
    B = JointBounds((1.0, 1.5, 2.0), (3.0, 4.0, 5.0), (20.0, 30.0, 40.0))
    r = fixed_path_jerk(p, B, n=20)
    _verified(r, p, B)
    assert r.T <= ruckig_path_timing(p, B).T


@pytest.mark.slow   # the V+A warm start (old reference + verify) is slow here
def test_richardson_and_convergence_helper():
    ns = [10, 20, 40]
    p, Tinf = richardson(ns, [1 + 1 / n**2 for n in ns])
    assert abs(p - 2) < 1e-9 and abs(Tinf - 1) < 1e-12
    conv = jerk_convergence(PATH1, B1, ns=(10, 20, 40))
    assert len(conv.T) == 3 and all(T is not None for T in conv.T)
    assert conv.T[0] >= conv.T[1] >= conv.T[2] >= conv.T_extrapolated * (1 - 1e-9)
    assert conv.order is not None and conv.order > 0.5


@pytest.mark.slow
def test_six_joint_spline():
    w = np.random.default_rng(0).uniform(-1.5, 1.5, size=(5, 6))
    p = waypoint_path(w)
    B = JointBounds((3.14,) * 3 + (6.28,) * 3, (10, 10, 15, 15, 20, 20),
                    (100, 150, 200, 300, 400, 500))
    r = fixed_path_jerk(p, B, n=24)
    _verified(r, p, B)
    assert r.details["T_va"] < r.T <= ruckig_path_timing(p, B).T
    assert len(r.details["n_per_piece"]) == 4


@pytest.mark.slow
def test_exam_default_grid_within_gap(exam_warm):
    r = fixed_path_jerk(EXAM, B_EXAM, warm=exam_warm)
    _verified(r, EXAM, B_EXAM)
    assert r.details["n"] == DEFAULT_N
    assert 0 < r.T / T_JERK_EXAM - 1 < 0.002


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="the NLP is not convex: on the UR5 problem at J = 215 "
                   "(joint 1; N = 50) the V+A warm start ends at T = 1.564283 s and the quintic "
                   "start at 1.563909 s, two verified local optima 2.4e-4 apart; the answer "
                   "depends on the initial point beyond the 1e-4 target")
def test_ur5_answer_independent_of_warm_start():
    from studies.compare.ur5 import ur5_problem

    path, _, _, VA, VAJ, _ = ur5_problem()
    B = JointBounds(VA.velocity, VA.acceleration, tuple(215.443469 * VAJ.j / VAJ.j[0]))
    va = fixed_path_jerk(path, B, n=50)
    quintic = fixed_path_jerk(path, B, n=50, warm=WarmStart(va.details["T_va"], None))
    assert va.ok and quintic.ok
    assert abs(va.T / quintic.T - 1) < 1e-6


@pytest.mark.slow
def test_refined_grid_iterations_like_uniform(exam_warm):
    """The refined grid costs at most 1.25 times the uniform grid's IPOPT iterations, from both
    starts.  A strict xfail until session 8: with two rows at the rest nodes breaking LICQ
    (multipliers 6e6) IPOPT's path was erratic (63 / 116 iterations from the V+A start,
    104 / 145 from the quintic law, monotone update; 59 / 357 adaptive)."""
    for warm in (exam_warm, WarmStart(exam_warm.T_va, None)):     # V+A, quintic law
        uni = fixed_path_jerk(EXAM, B_EXAM, warm=warm)
        ref = fixed_path_jerk(EXAM, B_EXAM, warm=warm, refine=1.0)
        assert uni.ok and ref.ok and uni.details["n"] == ref.details["n"] == DEFAULT_N
        assert ref.iterations <= 1.25 * uni.iterations


def _blind(seed, name):
    from tests.oracle.problems import random_problems
    return next(p for p in random_problems(seed, 30) if p.name == name)


@pytest.mark.parametrize("seed,name", [(140, "s140_22_hermite_dof1"),
                                       (140, "s140_9_hermite_dof2")])
def test_jerk_methods_stop_where_q2_jumps(seed, name):
    # blind set random_problems(140, 30), C^1 Hermite paths (q'' jumps at the knots):
    # fixed-path-jerk returned OPTIMAL with the joint acceleration jumping at a knot
    # (verify: jerk disagrees with the positions, 680 / 73 times the bound) and ruckig-path
    # SUCCESS likewise.  A finite jerk needs qdot = 0 there (planning.knots): both solve
    # the parts between the knots rest to rest now
    from planning.knots import stop_knots
    from planning.references.phase_plane import phase_plane
    pb = _blind(seed, name)
    b = JointBounds(tuple(pb.V), tuple(pb.A), tuple(10 * np.asarray(pb.A)))
    knots = stop_knots(pb.path, b)
    assert knots and set(knots) <= set(pb.path.breakpoints[1:-1])
    r = fixed_path_jerk(pb.path, b)
    assert r.status == Status.OPTIMAL and verify(r.trajectory, b).feasible, r.message
    assert r.details["stop_knots"] == tuple(knots)
    k, s, sd, sdd, _ = r.trajectory.states(r.trajectory.t)
    at = np.isin(s, knots)
    assert at.sum() == len(knots) and np.all(sd[at] == 0) and np.all(sdd[at] == 0)
    assert r.T > phase_plane(pb.path, JointBounds(tuple(pb.V), tuple(pb.A))).T
    # ruckig with that reference: piecewise between its states (at rest at the knots),
    # 1.43x (s140_22) and 1.30x (s140_9) its time; one profile per part was 12x and 1.5x
    rk = ruckig_path_timing(pb.path, b, reference=r)
    assert rk.ok and verify(rk.trajectory, b).feasible and rk.T >= r.T * (1 - 1e-6)
    assert rk.details["candidate"] == "piecewise" and rk.T <= 1.5 * r.T


def test_jerk_methods_without_velocity_bounds():
    # blind set random_problems(140, 30) s140_15 (monotone stop, V = inf on its only
    # moving joint): fixed-path-jerk FAILED (IPOPT "Invalid_Number_Detected": a variable
    # scale of 1e300) and ruckig-path INFEASIBLE ("no positive path limits": inf * the
    # speed fraction); the same on any path with V = inf on every moving joint
    pb = _blind(140, "s140_15_stop_monotone_dof2")
    for path, A in ((pb.path, tuple(pb.A)), (PolynomialPath([[0., 0], [1, 2], [.5, -.3],
                                                             [.2, .1]]), (2.0, 2.0))):
        b = JointBounds((np.inf,) * path.dof, A, tuple(10 * np.asarray(A)))
        for r in (fixed_path_jerk(path, b), ruckig_path_timing(path, b)):
            assert r.ok and verify(r.trajectory, b).feasible, (r.method, r.message)
