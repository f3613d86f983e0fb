"""Cross-checks of the oracle itself against closed forms, quadrature and toppra."""
import math

import numpy as np
import pytest
from scipy import integrate

from .oracle import oracle_time
from .paths import P
from .problems import KINDS, line_time, random_problems, reference_time


def check(r, exact, rel=1e-6):
    err = abs(r.T - exact)
    assert err <= rel * abs(exact) + 1e-300, (r, exact)
    # the error estimate must be honest (within a factor 3)
    assert err <= 3 * r.error_estimate + 1e-12 * abs(exact), (err, r.error_estimate)


# ---------------------------------------------------------------- (a) closed forms
@pytest.mark.parametrize("L,V,A", [(1.0, 1.0, 1.0), (3.0, 1.0, 1.0), (0.2, 5.0, 0.1),
                                   (10.0, 0.01, 2.0)])
def test_line_1dof(L, V, A):
    exact = 2 * math.sqrt(L / A) if V * V / A >= L else L / V + V / A
    check(oracle_time(P.from_polynomial([[0.0], [L]]), [V], [A]), exact)


def test_line_tiny_accel_phase():
    # V^2/A = 1e-6: acceleration phase far shorter than the uniform mesh spacing
    check(oracle_time(P.from_polynomial([[0.0], [1.0]]), [1e-3], [1.0]), 1e3 + 1e-3)


def test_out_and_back_1dof():
    check(oracle_time(P.from_polynomial([[0.0], [-2.0], [2.0]]), [1.0], [1.0]), 2 * math.sqrt(2))


def test_known_quadratic_2dof():
    p = P.from_polynomial([[0, 0], [-1, -2], [1, 2]])
    check(oracle_time(p, [1, 1], [1, 1]), 2 * math.sqrt(2))


def test_known_cubic_2dof():
    r = oracle_time(P.from_polynomial([[0, 0], [-.5, -.5], [.5, -.25], [0, 1.]]), [1, 1], [1, 1])
    assert abs(r.T - 2.18897) < 1e-5 and r.error_estimate < 1e-6


def test_ndof_straight_slowest_joint():
    d = np.array([1.0, -2.0, 0.5, 0.0])
    V = np.array([1.0, 3.0, 0.1, 1.0])
    A = np.array([2.0, 1.0, 5.0, 1.0])
    exact = max(line_time(abs(di), v, a) for di, v, a in zip(d, V, A) if di != 0)
    # slowest-joint time equals the effective-bound time only if one joint binds both; here
    # joint 2 binds velocity (0.1/0.5) and joint 1 binds acceleration (1/2): use effective bounds
    Ve = min(v / abs(di) for di, v in zip(d, V) if di)
    Ae = min(a / abs(di) for di, a in zip(d, A) if di)
    exact = line_time(1.0, Ve, Ae)
    check(oracle_time(P.from_polynomial([np.zeros(4), d]), V, A), exact)


def test_ndof_straight_single_binding_joint_is_slowest():
    d = np.array([1.0, 0.5, -0.25])
    V = np.array([0.5, 1.0, 1.0])
    A = np.array([0.5, 1.0, 1.0])
    exact = max(line_time(abs(di), v, a) for di, v, a in zip(d, V, A))
    check(oracle_time(P.from_polynomial([np.zeros(3), d]), V, A), exact)


def test_monotone_stop_point_passes_through():
    # q = (s-0.4)^3 + 0.064: straight and monotone in joint space; all q' = 0 at s = 0.4 but
    # the motion passes through (sdot -> inf there): bang-bang over the total distance 0.28
    p = P.from_polynomial([[0.0], [0.48], [-1.2], [1.0]])
    check(oracle_time(p, [1.0], [1.0]), 2 * math.sqrt(0.28))
    check(oracle_time(p, [0.3], [1.0]), line_time(0.28, 0.3, 1.0))  # trapezoid
    # the old (wrong) "must stop" convention is still available, for comparison only
    r = oracle_time(p, [1.0], [1.0], monotone="stop")
    assert abs(r.T - (2 * math.sqrt(0.064) + 2 * math.sqrt(0.216))) < 1e-6


def _cubic_stop_coefficients(d, q0, us):
    """q0 + d ((s - us)^3 + us^3), ascending coefficients."""
    d = np.asarray(d, float)
    return np.array([q0, 3 * us ** 2 * d, -3 * us * d, d])


def test_monotone_stop_ndof_slowest_joint():
    d = np.array([1.0, -2.0, 0.5])
    V = np.array([1.0, 3.0, 0.1])
    A = np.array([2.0, 1.0, 5.0])
    p = P.from_polynomial(_cubic_stop_coefficients(d, np.zeros(3), 0.4))
    Ve, Ae = min(V / abs(d)), min(A / abs(d))
    check(oracle_time(p, V, A), line_time(0.28, Ve, Ae))


def test_monotone_stop_curved_is_a_true_stop():
    # q1 = u^3, q2 = u^3 + u^4 (u = s - 0.5): all q' = 0 at u = 0, direction kept, but the
    # joint-space curve q2 = q1 + q1^(4/3) has infinite curvature there, so |qdot| -> 0.
    # Two discretisations: pinned stop node on [0, 1] vs two separate rest-to-rest halves.
    c3 = np.polynomial.polynomial.polypow([-0.5, 1], 3)
    c4 = np.polynomial.polynomial.polypow([-0.5, 1], 4)
    c = np.stack([np.r_[c3, 0.0], np.r_[c3, 0.0] + c4], 1)
    r = oracle_time(P.from_polynomial(c), [1, 1], [1, 1], tol=1e-6)
    tot, est = 0.0, 0.0
    for a, b in ((0.0, 0.5), (0.5, 1.0)):
        cols = [np.polynomial.Polynomial(c[:, j])(np.polynomial.Polynomial([a, 1.0])).coef
                for j in range(2)]
        n = max(len(x) for x in cols)
        cs = np.stack([np.r_[x, np.zeros(n - len(x))] for x in cols], 1)
        h = oracle_time(P.from_polynomial(cs, (a, b)), [1, 1], [1, 1], tol=1e-6)
        tot, est = tot + h.T, est + h.error_estimate
    assert abs(r.T - tot) <= 3 * (r.error_estimate + est) and abs(r.T - tot) < 1e-6 * tot
    assert r.T > oracle_time(P.from_polynomial(c[:, :1]), [1], [1], tol=1e-6).T  # > 1-DoF q1


def test_velocity_only_quad():
    rng = np.random.default_rng(5)
    for _ in range(3):
        c = rng.normal(size=(4, 3))
        p = P.from_polynomial(c)
        V = rng.uniform(0.5, 2, 3)
        def f(s, p=p, V=V):
            return float(np.max(np.abs(p(np.array([s]), 1)[0]) / V))
        ref, _ = integrate.quad(f, 0, 1, limit=500, epsabs=1e-13, epsrel=1e-13)
        r = oracle_time(p, V)
        assert abs(r.T - ref) < 1e-9 * ref


def test_velocity_only_spline_breakpoints():
    p = P.from_waypoints([[0, 0], [1, 0.5], [0.5, 2.0], [2.0, 2.5]])
    V = np.array([1.0, 0.7])
    def f(s):
        return float(np.max(np.abs(p(np.array([s]), 1)[0]) / V))
    s0, s1 = p.s_range
    ref, _ = integrate.quad(f, s0, s1, points=p.breakpoints[1:-1], limit=500, epsabs=1e-13,
                            epsrel=1e-13)
    assert abs(oracle_time(p, V).T - ref) < 1e-9 * ref


# ---------------------------------------------------------------- invariances
@pytest.mark.slow
def test_scaling_and_shift_invariance():
    c = np.array([[0.1, -0.3, 0.2], [1.0, 0.5, -0.7], [-0.6, 0.8, 0.4], [0.3, -0.2, 0.5]])
    V = np.array([1.0, 0.8, 1.5])
    A = np.array([2.0, 1.0, 0.7])
    T = oracle_time(P.from_polynomial(c), V, A, tol=1e-6)
    # bounds (kV, k^2 A) -> T / k
    T2 = oracle_time(P.from_polynomial(c), 4 * V, 16 * A, tol=1e-6)
    assert abs(T2.T - T.T / 4) < 3e-6 * T.T
    # shifted and stretched parameter: s' = 5 + 2 s
    c2 = c / np.array([1, 2, 4, 8])[:, None]
    T3 = oracle_time(P.from_polynomial(c2, (5.0, 7.0)), V, A, tol=1e-6)
    assert abs(T3.T - T.T) < 3e-6 * T.T


# ---------------------------------------------------------------- random fixture, closed forms
def test_random_problems_with_closed_forms():
    n_checked = 0
    for pb in random_problems(7, 30):
        if pb.exact is None or "loose_1e3" in pb.kinds and pb.A is not None and pb.path.dof > 3:
            continue
        r = reference_time(pb, tol=1e-6, max_nodes=70_000)
        err = abs(r.T - pb.exact)
        assert err <= 3 * r.error_estimate + 1e-10 * pb.exact, (pb.name, pb.kinds, r, pb.exact)
        assert err <= 1e-5 * pb.exact, (pb.name, r, pb.exact)
        n_checked += 1
    assert n_checked >= 8


def test_random_problems_reproducible():
    a = [(pb.name, pb.V.tolist()) for pb in random_problems(3, 12)]
    b = [(pb.name, pb.V.tolist()) for pb in random_problems(3, 12)]
    assert a == b
    kinds = set().union(*(pb.kinds for pb in random_problems(3, 60)))
    assert kinds <= set(KINDS)
    for k in ["cubic", "straight", "stop_reversal", "stop_monotone", "spline", "hermite",
              "spline_natural", "spline_clamped", "spline_not-a-knot", "constant_joint",
              "one_dof", "bound_ratio_1e3", "tight_1e-3", "loose_1e3", "shifted_range"]:
        assert k in kinds
    assert {pb.path.dof for pb in random_problems(3, 60)} == {1, 2, 3, 6, 7}


def test_reference_time_cached():
    pb = next(iter(random_problems(11, 2)))
    r1 = reference_time(pb, tol=1e-6)
    assert reference_time(pb, tol=1e-6) is r1
    pb2 = next(iter(random_problems(11, 2)))  # same name and seed, new object: still cached
    assert reference_time(pb2, tol=1e-6) is r1


@pytest.mark.slow
@pytest.mark.parametrize("seed", [8, 9])
def test_random_problems_with_closed_forms_slow(seed):
    n_checked = 0
    for pb in random_problems(seed, 40):
        if pb.exact is None:
            continue
        r = reference_time(pb, tol=1e-6, max_nodes=140_000)
        err = abs(r.T - pb.exact)
        assert err <= 3 * r.error_estimate + 1e-10 * pb.exact, (pb.name, pb.kinds, r, pb.exact)
        assert err <= 1e-5 * pb.exact, (pb.name, r, pb.exact)
        n_checked += 1
    assert n_checked >= 10


# ---------------------------------------------------------------- (b) toppra
from . import toppra_ref  # noqa: E402


@pytest.mark.parametrize("coef,dofV", [
    ([[0, 0], [-1, -2], [1, 2]], 2),
    ([[0, 0], [-.5, -.5], [.5, -.25], [0, 1.]], 2),
    ([[0.0], [-2.0], [2.0]], 1),  # 1-DoF: toppra needs the duplicated-joint workaround
])
def test_toppra_converges_to_oracle(coef, dofV):
    p = P.from_polynomial(coef)
    V = np.ones(dofV)
    T = oracle_time(p, V, V, tol=1e-6).T
    errs = [abs(toppra_ref.toppra_time(p, V, V, n) - T) for n in (200, 800, 3200)]
    assert errs[0] > errs[1] > errs[2]
    assert errs[2] < 2e-3 * T


# ---------------------------------------------------------------- the s7 survey's three cases
# Cause of all three: the explicit step's constraint at node s_k, |q_i' u + q_i'' b| <= A_i,
# with rho_i = 2 Delta |q_i''| / |q_i'| > 1 bounds b by ~A_i / |q_i''| where the continuous
# problem does not (a bound that vanishes only once Delta < |q_i'| / (2 |q_i''|)).  Next to a
# near-zero of some q_i' (a corner of q_i' at a breakpoint, a zero-inertia point closer to a
# rest end than one interval) the meshes used for the extrapolation were all in that
# pre-asymptotic regime: a clean order-1 sequence towards a wrong limit.  ``resolve_inertia``
# grades the base mesh down to that scale; ``unresolved_near_zeros`` raises where it cannot.
from planning.bounds import JointBounds  # noqa: E402
from planning.references.phase_plane import phase_plane  # noqa: E402

from .oracle import OracleUnreliableError  # noqa: E402


def _survey_problem(seed, idx, name):
    pb = list(random_problems(seed, idx + 1))[idx]
    assert pb.name == name
    return pb


def _closed_form_1dof(path, V, A):
    """Rest-to-rest on a 1-DoF piecewise polynomial: one line_time per monotone leg between
    the sign changes of q' (roots from numpy, per piece)."""
    cuts = [path.s_range[0]]
    for pc in path.pieces:
        c = np.asarray(pc.coef, float)[:, 0]
        dc = np.polynomial.polynomial.polyder(c)
        for x in np.polynomial.polynomial.polyroots(dc):
            if abs(x.imag) < 1e-12 and 0 < x.real < pc.s_b - pc.s_a:
                u = pc.s_a + x.real
                lo, hi = path(np.array([u - 1e-7, u + 1e-7]), 1)[:, 0]
                if lo * hi < 0:
                    cuts.append(float(u))
    cuts.append(path.s_range[1])
    q = path(np.array(cuts), 0)[:, 0]
    return sum(line_time(abs(b - a), V, A) for a, b in zip(q[:-1], q[1:]))


def test_survey_74_18_near_zero_at_a_corner():
    # 1-DoF Hermite path with 6 reversals; at the breakpoint s = -0.42005 q' has a corner
    # with |q'| = 0.0136 (inertia scale 5e-6, uniform spacing 1.6e-3): the oracle was 11.9 %
    # high with an error estimate of 3e-5 relative
    pb = _survey_problem(74, 18, "s74_18_hermite_dof1")
    exact = _closed_form_1dof(pb.path, pb.V[0], pb.A[0])
    pp = phase_plane(pb.path, JointBounds(pb.V, pb.A)).T
    assert abs(pp - exact) <= 1e-10 * exact
    r = oracle_time(pb.path, pb.V, pb.A)
    assert r.reliable
    err = abs(r.T - exact)
    assert err <= 3 * r.error_estimate and err <= 3e-5 * exact, (r.T, exact, r.error_estimate)
    # without the grading the trust check refuses the old value instead of returning it
    with pytest.raises(OracleUnreliableError):
        oracle_time(pb.path, pb.V, pb.A, tol=1e-6, max_nodes=70_000, resolve=False)


def test_survey_47_18_zero_inertia_next_to_the_start():
    # 2-DoF Hermite path, bounds 1e3 apart: q_0' = 0.0023 at s = 0 and a zero of q_0' at
    # s = 1.8e-4 (a tenth of the uniform spacing); the oracle did not converge
    # (5.55581, 5.55660, 5.55594 at tol 1e-6, 1e-7, 1e-8)
    pb = _survey_problem(47, 18, "s47_18_hermite_dof2")
    pp = phase_plane(pb.path, JointBounds(pb.V, pb.A)).T
    r6 = oracle_time(pb.path, pb.V, pb.A, tol=1e-6, max_nodes=70_000)
    r7 = oracle_time(pb.path, pb.V, pb.A, tol=1e-7, max_nodes=200_000)
    for r in (r6, r7):
        assert r.reliable
        err = abs(r.T - pp)
        assert err <= 3 * r.error_estimate and err <= 1e-6 * pp, (r.T, pp, r.error_estimate)
    assert abs(r6.T - r7.T) <= 3 * (r6.error_estimate + r7.error_estimate)
    # independent route: toppra converges from above towards the same value
    t1, t4 = (toppra_ref.toppra_time(pb.path, pb.V, pb.A, n) for n in (1000, 4000))
    assert t1 > t4 > r7.T and (t4 - r7.T) < 0.25 * (t1 - r7.T)


def test_survey_9_5_clamped_spline_tight_bounds():
    # 6-DoF clamped spline (q' = 0 at both ends), bounds 1e-3 with A_2 1e3 smaller: zeros of
    # q_2' next to both ends.  reference_time(tol=1e-5, max_nodes=40_000), as
    # test_solvers_random uses it, was 1.03e-3 above the exact time
    pb = _survey_problem(9, 5, "s9_5_spline_dof6")
    pp = phase_plane(pb.path, JointBounds(pb.V, pb.A)).T
    r = oracle_time(pb.path, pb.V, pb.A, tol=1e-5, max_nodes=40_000)
    assert r.reliable
    err = abs(r.T - pp)
    assert err <= 3 * r.error_estimate and err <= 1e-6 * pp, (r.T, pp, r.error_estimate)
    t1, t4 = (toppra_ref.toppra_time(pb.path, pb.V, pb.A, n) for n in (1000, 4000))
    assert t1 > t4 > r.T and (t4 - r.T) < 0.6 * (t1 - r.T)


@pytest.mark.xfail(strict=True, raises=AssertionError,
                   reason="error_estimate low by 7x / 4.7x (errors 1.7e-7, 2.3e-7 "
                   "relative, below tol 1e-6): the Richardson columns agree by luck where the "
                   "raw error is not smooth in h (a bang-bang switch moving across the mesh on "
                   "a straight line with bounds 1e3 apart; a cusp stop); the same without the "
                   "inertia grading (found by the s7-oracle sample of seeds 30-35, 2 of 111)")
@pytest.mark.parametrize("seed,idx,name", [(31, 1, "s31_1_straight_dof2"),
                                           (34, 4, "s34_4_stop_cusp_dof2")])
def test_error_estimate_honest_on_non_smooth_error(seed, idx, name):
    pb = _survey_problem(seed, idx, name)
    exact = pb.exact if pb.exact is not None else phase_plane(pb.path,
                                                              JointBounds(pb.V, pb.A)).T
    r = oracle_time(pb.path, pb.V, pb.A, tol=1e-6, max_nodes=70_000)
    assert abs(r.T - exact) <= 3 * r.error_estimate
