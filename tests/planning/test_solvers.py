r"""toppra, casadi and ruckig adapters: accuracy against the exact references,
verification of every output, failure paths."""

import numpy as np
import pytest

from kinematics.robots import planar_2r
from planning.bounds import JointBounds
from planning.errors import InvalidInputError, SolverFailedError
from planning.grids import gridpoints
from planning.references.bang_bang import bang_bang_bound
from planning.references.phase_plane import phase_plane
from planning.references.velocity import min_time_velocity
from planning.results import Status
from planning.solvers.casadi_fixed_path import fixed_path_min_time
from planning.solvers.casadi_free_path import Cone, free_path_min_time
from planning.solvers.ruckig_adapter import _solve, ruckig_joint_space, ruckig_path_timing
from planning.solvers.toppra_adapter import toppra_min_time
from planning.verify import verify
from tests.conftest import exam_tangent_problem

PROB = exam_tangent_problem()
V = JointBounds((2.0, 3.0))
VA = JointBounds((2.0, 3.0), (10.0, 10.0))
VAJ = JointBounds((2.0, 3.0), (10.0, 10.0), (100.0, 100.0))
T_V = min_time_velocity(PROB.path, V.v).T
T_VA = phase_plane(PROB.path, VA).T
TABLE = planar_2r(2.0, 1.0)


def fk(q):
    return TABLE.fk_symbolic(q)[0][:2, 3]


@pytest.mark.parametrize("bounds,ref,tol", [(V, T_V, 1e-4), (VA, T_VA, 5e-5)])
def test_toppra_accuracy_and_verification(bounds, ref, tol):
    r = toppra_min_time(PROB.path, bounds)
    assert r.status is Status.SUCCESS
    assert ref <= r.T <= ref * (1 + tol)
    rep = verify(r.trajectory, bounds, PROB.boundary_conditions())
    assert rep.ok and rep.directions_ok              # repaired: feasible between gridpoints
    raw = r.details["raw"]
    assert raw.T <= r.T and r.details["repair_cost"] >= 0


def test_toppra_chebyshev_grid_beats_uniform():
    e = [abs(toppra_min_time(PROB.path, VA, n=400, grid=g, repair=False).T - T_VA) for g in
         ("uniform", "chebyshev")]
    assert e[1] < e[0] / 2
    g = gridpoints(10)
    assert g[0] == 0 and g[-1] == 1 and np.all(np.diff(g) > 0)


@pytest.mark.parametrize("bounds,ref,tol", [(V, T_V, 5e-5), (VA, T_VA, 5e-5)])
def test_casadi_fixed_path_accuracy(bounds, ref, tol):
    r = fixed_path_min_time(PROB.path, bounds)     # V: 400 Chebyshev, V+A: 2500 adaptive
    assert r.status is Status.OPTIMAL and r.iterations > 0
    assert ref <= r.T <= ref * (1 + tol)                  # repaired: feasible, so above
    assert verify(r.trajectory, bounds).feasible
    raw = r.details["raw"]                                # the raw midpoint optimum
    assert abs(raw.T - ref) <= 5e-5 * ref and raw.T <= r.T
    assert abs(raw.T - raw.details["objective"]) <= 1e-9 * ref


def test_casadi_fixed_path_conservative_variant():
    r = fixed_path_min_time(PROB.path, VA, n=200, acc_at="ends")
    assert r.T > T_VA
    assert verify(r.trajectory, VA).feasible


@pytest.mark.parametrize("scale", [1e-4, 1e-3, 1e3])
def test_casadi_fixed_path_scaling(scale):
    # V -> cV, A -> c^2 A is a pure time scaling: T -> T / c, same relative accuracy
    b = JointBounds(tuple(scale * VA.v), tuple(scale ** 2 * VA.a))
    r = fixed_path_min_time(PROB.path, b, n=200)
    ref = fixed_path_min_time(PROB.path, VA, n=200)
    assert r.status is Status.OPTIMAL and verify(r.trajectory, b).feasible
    assert abs(r.T * scale / ref.T - 1) < 1e-5 and r.T * scale >= T_VA


def test_free_path_cones_lower_bound_and_warm_start():
    bb = bang_bang_bound(PROB.q_A, PROB.q_B, VA)
    r1 = free_path_min_time(PROB.q_A, PROB.q_B, VA, fk=fk, departure=Cone(PROB.dp_A, 20, 0.1),
                            arrival=Cone(PROB.dp_B, 20, 0.1))
    assert r1.status is Status.OPTIMAL and r1.T >= bb * (1 - 1e-6)
    rep = verify(r1.trajectory, VA, PROB.boundary_conditions(direction_tol_deg=20))
    assert rep.ok
    assert abs(r1.T - r1.trajectory.duration) < 1e-12
    # no cones: the optimum approaches the bang-bang bound
    r0 = free_path_min_time(PROB.q_A, PROB.q_B, VA)
    assert r0.T >= bb * (1 - 1e-6) and r0.T < r1.T
    # a narrower cone costs time; a warm start from r1 needs fewer iterations
    r2 = free_path_min_time(PROB.q_A, PROB.q_B, VA, fk=fk, departure=Cone(PROB.dp_A, 20, 0.1),
                            arrival=Cone(PROB.dp_B, 20, 0.1), warm=r1)
    assert r2.details["warm_started"] and r2.iterations < r1.iterations
    assert abs(r2.T - r1.T) < 1e-6


def test_free_path_with_jerk_is_verified_feasible():
    r = free_path_min_time(PROB.q_A, PROB.q_B, VAJ, fk=fk, departure=Cone(PROB.dp_A, 20, 0.1),
                           arrival=Cone(PROB.dp_B, 20, 0.1))
    assert r.ok
    assert verify(r.trajectory, VAJ, PROB.boundary_conditions(direction_tol_deg=20)).ok


def test_free_path_failures_are_reported():
    r = free_path_min_time(PROB.q_A, PROB.q_B, VA, T_max=0.5)    # below the bang-bang bound
    assert r.status is Status.FAILED and r.T is None and "IPOPT" in r.message
    r = free_path_min_time(PROB.q_A, PROB.q_B, VA, ipopt={"ipopt.max_iter": 2})
    assert r.status is Status.FAILED and "Maximum_Iterations" in r.message
    with pytest.raises(InvalidInputError, match="acceleration"):
        free_path_min_time(PROB.q_A, PROB.q_B, V)
    with pytest.raises(InvalidInputError, match="fk"):
        free_path_min_time(PROB.q_A, PROB.q_B, VA, departure=Cone(PROB.dp_A, 20, 0.1))
    with pytest.raises(InvalidInputError, match="half_angle"):
        Cone((1, 0), 95, 0.1)


def test_ruckig_path_timing_feasible_by_construction():
    r = ruckig_path_timing(PROB.path, VAJ)
    assert r.status is Status.SUCCESS
    rep = verify(r.trajectory, VAJ, PROB.boundary_conditions())
    assert rep.ok and r.T > T_VA                # conservative against the V+A reference


def test_ruckig_joint_space_matches_bang_bang_bound():
    # without a jerk bound, ruckig's straight joint path is the per-joint bang-coast-bang
    r = ruckig_joint_space(PROB.q_A, PROB.q_B, VA)
    assert abs(r.T - bang_bang_bound(PROB.q_A, PROB.q_B, VA)) < 1e-9
    rep = verify(r.trajectory, VA, PROB.boundary_conditions())
    assert rep.feasible and rep.positions_ok and rep.directions_ok is False  # ignores tangents
    rj = ruckig_joint_space(PROB.q_A, PROB.q_B, VAJ)
    assert rj.T > r.T and verify(rj.trajectory, VAJ).feasible


def test_ruckig_errors_become_toolkit_errors():
    with pytest.raises(SolverFailedError, match="ruckig"):
        _solve([0.0], [1.0], [-1.0], [1.0], [1.0], sync=False)
    with pytest.raises(InvalidInputError, match="q_a"):
        ruckig_joint_space([0.0, np.nan], [1.0, 1.0], VA)


def test_infeasible_bounds_refused():
    with pytest.raises(InvalidInputError):
        JointBounds((2.0, 3.0), (0.0, 10.0))


def test_toppra_output_equals_its_constaccel_evaluation():
    from toppra.parametrizer import ParametrizeConstAccel

    from planning.solvers.toppra_adapter import toppra_path
    r = toppra_min_time(PROB.path, VA, n=300)
    assert np.all(np.isin(PROB.path.breakpoints, r.details["gridpoints"]))
    out = ParametrizeConstAccel(toppra_path(PROB.path), r.details["gridpoints"],
                                r.details["sdot"])
    t = np.linspace(0, r.T, 777)
    assert abs(out.duration - r.T) < 1e-12
    for order in (0, 1, 2):
        assert np.allclose(out(t, order), r.trajectory(t, order), atol=1e-9)


def test_toppra_richardson_estimate():
    r = toppra_min_time(PROB.path, VA, n=800, extrapolate=True)
    assert abs(r.details["T_extrapolated"] - T_VA) < 2e-5 * T_VA
    assert abs(r.details["T_raw"] - T_VA) > abs(r.details["T_extrapolated"] - T_VA)


def test_ruckig_ppoly_matches_ruckig_at_time():
    from planning.solvers.ruckig_adapter import _solve, _to_ppoly
    tr = _solve(PROB.q_A, PROB.q_B, VAJ.v, VAJ.a, VAJ.j, sync=True)
    pp = _to_ppoly(tr)
    for t in np.linspace(0, tr.duration, 37):
        p, v, a = tr.at_time(float(t))
        assert np.allclose(pp(t), p, atol=1e-9)
        assert np.allclose(pp.derivative(1)(t), v, atol=1e-9)
        assert np.allclose(pp.derivative(2)(t), a, atol=1e-9)


def test_ruckig_path_declares_path_breakpoint_crossings():
    # q''' of the path jumps where s(t) crosses a spline knot: declared, so it verifies
    from studies.compare.ur5 import ur5_problem
    path, _, _, _, vaj, _ = ur5_problem()
    r = ruckig_path_timing(path, vaj)
    assert r.ok and verify(r.trajectory, vaj).ok


def test_adaptive_grid_splits_by_loss_and_keeps_nodes():
    from planning.solvers._grids import (
    adaptive_grid,
)
    u = np.linspace(0.0, 1.0, 11)
    e_acc = np.zeros(10)
    e_acc[3] = 4e-4                     # one first-order interval, 4x the next
    e_acc[7] = 1e-4
    g = adaptive_grid(u, (e_acc, np.zeros(10)), 40)
    assert np.all(np.isin(u, g)) and g.size - 1 <= 40
    per = np.histogram(g[:-1], bins=u)[0]
    assert per[3] == pytest.approx(2 * per[7], abs=1)       # m ~ sqrt(e)
    assert np.all(per[[0, 1, 2, 4, 5, 6, 8, 9]] == 1)
    assert np.array_equal(adaptive_grid(u, (np.zeros(10), np.zeros(10)), 40), u)


def test_adaptive_grid_beats_chebyshev_on_the_exam_path():
    # the same number of intervals: adaptive (coarse solve + split) against Chebyshev
    ra = toppra_min_time(PROB.path, VA, n=1500, grid="adaptive", repair=False)
    rc = toppra_min_time(PROB.path, VA, n=ra.details["n"], grid="chebyshev", repair=False)
    assert ra.details["grid"] == "adaptive" and abs(rc.details["n"] - ra.details["n"]) <= 2
    assert abs(ra.T - T_VA) < 0.7 * abs(rc.T - T_VA)       # measured: 0.56
    assert toppra_min_time(PROB.path, VA).details["grid"] == "adaptive"     # the default
    with pytest.raises(InvalidInputError, match="grid"):
        toppra_min_time(PROB.path, V, grid="adaptive")


def test_casadi_unrepaired_output_is_its_raw_optimum():
    r = fixed_path_min_time(PROB.path, VA, n=200, repair=False)
    assert r.status is Status.OPTIMAL and r.details["overshoot"] > 1e-3   # not FAILED
    assert abs(r.T - T_VA) < 1e-4 * T_VA


@pytest.mark.parametrize("method", ["toppra", "casadi"])
def test_ur5_comparison_setting_is_verified(method):
    from planning.retime import retime
    from studies.compare.ur5 import SOLVER_OPTIONS, ur5_problem
    path, _, _, va, _, bc = ur5_problem()
    r = retime(path, va, method, **SOLVER_OPTIONS[method])
    ref = retime(path, va).T
    assert r.ok and verify(r.trajectory, va, bc).ok
    assert ref <= r.T <= ref * (1 + 3e-3)                   # measured +2.3e-3 at n = 200
