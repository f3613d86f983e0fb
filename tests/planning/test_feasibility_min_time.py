import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from planning.bounds import JointBounds
from planning.errors import InfeasibleBoundsError
from planning.feasibility import peak, peak_report
from planning.paths import cubic_hermite_path
from planning.references.phase_plane import phase_plane
from planning.references.uniform_scaling import min_uniform_time
from planning.references.velocity import min_time_velocity
from planning.timing import cubic_law, quintic_law, trapezoidal_law
from planning.trajectory import PathTrajectory
from planning.verify import BoundaryConditions, verify
from tests.conftest import exam_tangent_problem, tangent_path_problem
from tests.oracle.oracle import oracle_time

PROB = exam_tangent_problem()
V = JointBounds((2.0, 3.0))


@pytest.mark.parametrize("law", [cubic_law(), quintic_law(), trapezoidal_law(0.3)],
                         ids=lambda law: law.name)
def test_exact_peaks_against_dense_sampling(law):
    tr = PathTrajectory(PROB.path, law, 2.0)
    t = np.linspace(0, 2, 400_001)
    # one-sided limits at the law's breakpoints (accelerations may jump there)
    bp = np.array(tr.breakpoints)
    t = np.sort(np.concatenate([t, np.clip(np.concatenate([bp - 1e-12, bp + 1e-12]), 0, 2)]))
    for order in (1, 2):
        dense = np.max(np.abs(tr(t, order)), axis=0)
        for j in range(2):
            p = peak(tr, order, j)
            assert p.value >= dense[j] * (1 - 1e-10)
            assert p.value <= dense[j] * (1 + 1e-7) + 1e-12
            near = [abs(tr(np.clip(p.t + d, 0, 2), order)[j]) for d in (-1e-12, 0, 1e-12)]
            assert np.any(np.isclose(near, p.value))      # one-sided at a breakpoint


def random_path(draw_seed):
    rng = np.random.default_rng(draw_seed)
    return cubic_hermite_path(*rng.uniform(-3, 3, size=(4, 2)))


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10**6), v1=st.floats(0.5, 5), v2=st.floats(0.5, 5),
       law=st.sampled_from(["cubic", "quintic", "trapezoidal"]))
def test_exact_uniform_time_binding_joint_touches(seed, v1, v2, law):
    path = random_path(seed)
    timing = {"cubic": cubic_law(), "quintic": quintic_law(),
              "trapezoidal": trapezoidal_law(0.3)}[law]
    b = JointBounds((v1, v2))
    res = min_uniform_time(path, timing, b)
    rep = peak_report(PathTrajectory(path, timing, res.T), b)
    r = rep.ratios[1]
    assert abs(r[res.binding_joint] - 1.0) <= 1e-9
    assert max(r) <= 1 + 1e-9
    # pairing the path's largest tangent with the law's largest speed (the exam's
    # eq. (23)) gives an upper bound of the exact uniform time
    m, _ = path.max_abs_derivative(1)
    assert timing.max_speed() * np.max(m / b.v) >= res.T * (1 - 1e-12)


def test_uniform_time_with_acceleration_and_jerk():
    b = JointBounds((2.0, 3.0), (10.0, 10.0), (100.0, 100.0))
    res = min_uniform_time(PROB.path, quintic_law(), b)
    rep = peak_report(PathTrajectory(PROB.path, quintic_law(), res.T), b)
    worst = max(max(v) for v in rep.ratios.values())
    assert abs(worst - 1) < 1e-9


def test_closed_form_velocity_time_against_quadrature():
    res = min_time_velocity(PROB.path, V.v)
    f = lambda s: np.max(np.abs(PROB.path(s, 1)) / V.v)  # noqa: E731
    ref, err = quad(f, 0, 1, limit=500, epsabs=1e-14, epsrel=1e-13)
    assert abs(res.T - ref) <= 1e-10 * ref
    rng = np.random.default_rng(3)
    for _ in range(5):
        p = cubic_hermite_path(*rng.uniform(-3, 3, size=(4, 3)))
        vb = rng.uniform(0.5, 4, size=3)
        r = min_time_velocity(p, vb)
        ref, _ = quad(lambda s, p=p, vb=vb: np.max(np.abs(p(s, 1)) / vb), 0, 1, limit=1000,
                      points=r.breakpoints[1:-1], epsabs=1e-14, epsrel=1e-13)
        assert abs(r.T - ref) <= 1e-10 * ref


@pytest.mark.parametrize("A", [10.0, 50.0])
def test_phase_plane_against_oracle(A):
    b = JointBounds((2.0, 3.0), (A, A))
    ref = phase_plane(PROB.path, b)
    o = oracle_time(PROB.path, b.v, b.a, tol=1e-7)   # independent: meshes + Richardson
    assert abs(ref.T - o.T) <= max(1e-6 * ref.T, 3 * o.error_estimate)
    # more acceleration: faster, and never below the velocity-only infimum
    assert ref.T > min_time_velocity(PROB.path, b.v).T


def test_phase_plane_converges_to_velocity_infimum():
    Tv = min_time_velocity(PROB.path, V.v).T
    Ts = [phase_plane(PROB.path, JointBounds(V.v, (A, A))).T for A in (10, 100, 1000)]
    assert Ts[0] > Ts[1] > Ts[2] > Tv
    assert Ts[2] - Tv < 0.05 * Tv


def test_phase_plane_needs_acceleration_bounds():
    with pytest.raises(InfeasibleBoundsError, match="acceleration"):
        phase_plane(PROB.path, V)


def test_verifier_flags_violations_and_boundary_conditions():
    bc = PROB.boundary_conditions()
    bad = verify(PathTrajectory(PROB.path, cubic_law(), 2.0), V, bc)
    assert not bad.feasible and bad.boundary_ok
    assert np.isclose(bad.worst_violation["velocity"], 4.019879772200449 / 3 - 1, rtol=1e-6)
    good = verify(PathTrajectory(PROB.path, cubic_law(), 2.6886326631326103), V, bc)
    assert good.ok
    from planning.paths import straight_path
    wrong = verify(PathTrajectory(straight_path(PROB.q_A, PROB.q_B), cubic_law(), 3.0), V, bc)
    assert wrong.feasible and not wrong.boundary_ok
    assert wrong.boundary["departure_direction_deg"][0] > 179
    other = BoundaryConditions((0.0, 0.0), (1.0, 1.0))
    assert not verify(PathTrajectory(PROB.path, cubic_law(), 3.0), V, other).boundary_ok


def test_verify_batched_evaluations_equal_separate_calls():
    # verify evaluates its dense samples and direction probes in the consistency check's
    # own traj() calls; that relies on every trajectory kind computing point by point
    from scipy.interpolate import CubicSpline

    from planning.solvers.toppra_adapter import toppra_min_time, toppra_min_time_velocity
    from planning.trajectory import ppoly_trajectory

    rng = np.random.default_rng(5)
    trajs = [PathTrajectory(PROB.path, law, 3.0) for law in (cubic_law(), trapezoidal_law())]
    trajs += [toppra_min_time_velocity(PROB.path, V, n=80).trajectory,
              toppra_min_time(PROB.path, JointBounds((2.0, 3.0), (9.0, 7.0)), n=80).trajectory,
              ppoly_trajectory(CubicSpline(np.linspace(0, 2, 6), rng.uniform(-1, 1, (6, 2))))]
    for tr in trajs:
        a = np.sort(rng.uniform(0, tr.duration, 317))
        b = rng.uniform(0, tr.duration, 5)
        for order in range(tr.max_order + 1):
            both = tr(np.concatenate([a, b]), order)
            assert np.array_equal(both[:a.size], tr(a, order))
            assert np.array_equal(both[a.size:], tr(b, order))


def _random_problem(pt):
    import math
    A = (pt["rA"] * math.cos(pt["thA"]), pt["rA"] * math.sin(pt["thA"]))
    B = (pt["rB"] * math.cos(pt["thB"]), pt["rB"] * math.sin(pt["thB"]))
    dA = (pt["magA"] * math.cos(pt["dirA"]), pt["magA"] * math.sin(pt["dirA"]))
    dB = (pt["magB"] * math.cos(pt["dirB"]), pt["magB"] * math.sin(pt["dirB"]))
    return tangent_path_problem(2.0, 1.0, A, B, dA, dB)


def _random_task(k: int) -> dict:
    r"""Seeded random start/goal/tangent task ``k`` in the 2R workspace (radii 1.05-2.95,
    any angles, tangent magnitudes 0.5-5 on a log scale), drawn here, not tuned."""
    import math
    rng = np.random.default_rng(2024 + k)
    rA, thA, rB, thB, dirA, dirB = rng.uniform([1.05, -math.pi] * 2 + [-math.pi] * 2,
                                               [2.95, math.pi] * 2 + [math.pi] * 2)
    magA, magB = np.exp(rng.uniform(math.log(0.5), math.log(5.0), 2))
    return {"rA": rA, "thA": thA, "rB": rB, "thB": thB, "dirA": dirA, "dirB": dirB,
            "magA": magA, "magB": magB}


@pytest.mark.parametrize("k", range(8))
def test_phase_plane_on_random_tasks(k):
    prob = _random_problem(_random_task(k))
    b = JointBounds((2.0, 3.0), (10.0, 10.0))
    r = phase_plane(prob.path, b)
    rep = verify(r.trajectory(), b)           # its own trajectory meets every bound
    assert rep.feasible, rep.summary()
    assert abs(r.trajectory().duration - r.T) < 1e-9 * r.T
    o = oracle_time(prob.path, b.v, b.a, tol=1e-6)
    assert abs(r.T - o.T) <= max(1e-6 * r.T, 3 * o.error_estimate)


def test_phase_plane_small_tangents():
    prob = exam_tangent_problem(dp_A=(0.5, 0.0), dp_B=(0.0, -0.2))
    b = JointBounds((2.0, 3.0), (10.0, 10.0))
    r = phase_plane(prob.path, b)
    assert verify(r.trajectory(), b).feasible
    o = oracle_time(prob.path, b.v, b.a, tol=1e-6)
    assert abs(r.T - o.T) <= max(1e-6 * r.T, 3 * o.error_estimate)


def test_scale_to_bounds_repairs_a_violating_trajectory():
    from planning.references.uniform_scaling import scale_to_bounds
    b = JointBounds((2.0, 3.0), (10.0, 10.0))
    tr = PathTrajectory(PROB.path, cubic_law(), 2.0)
    rep = verify(tr, b)
    assert not rep.feasible
    sc, k = scale_to_bounds(tr, rep)
    rep2 = verify(sc, b)
    assert rep2.feasible and max(max(v) for v in rep2.ratios.values()) > 1 - 1e-9
    assert abs(sc.duration - 2.0 * k) < 1e-12


# ------------------------------------------------- vectorised exact peak search
def _random_paths(rng):
    from planning.paths import PolynomialPath
    from planning.waypoints import hermite_path, waypoint_path

    return [PolynomialPath(rng.uniform(-1, 1, (6, 2)), s_range=(2.0, 5.0)),      # quintic
            waypoint_path(rng.uniform(-2, 2, (5, 3))),                           # C^2 spline
            hermite_path(rng.uniform(-1, 1, (4, 2)), rng.uniform(-3, 3, (4, 2))),  # q'' jumps
            PROB.path]


def _random_profile(path, rng, n):
    from planning.trajectory import ProfileTrajectory

    s0, s1 = path.s_range
    # a grid that does not contain the path's breakpoints: the pieces must be split
    s = np.sort(np.concatenate([[s0, s1], rng.uniform(s0, s1, n - 2)]))
    sd = rng.uniform(0.2, 2.0, n)
    sd[0] = 0.0
    return ProfileTrajectory(path, s, sd)


def _one_sided_dense(tr, order, per_piece=2001):
    r"""Dense maximum of |q^(order)| inside every piece of ``time_pieces`` (both ends
    approached from inside, where accelerations jump)."""
    ta, tb, _ = tr.time_pieces()
    x = np.linspace(0.0, 1.0, per_piece)
    x[0], x[-1] = 1e-13, 1 - 1e-13
    t = (ta[:, None] + (tb - ta)[:, None] * x[None]).ravel()
    return np.max(np.abs(tr(np.clip(t, 0, tr.duration), order)), axis=0)


@pytest.mark.parametrize("seed", range(6))
def test_profile_peaks_three_routes_agree(seed):
    # the peak in s (closed-form roots), the peak in t (companion matrices of the composed
    # time polynomials) and the sampled + Brent route of general trajectories, and dense
    # sampling of the trajectory's own evaluation
    from planning.feasibility import _sampled_peaks, piece_peaks, profile_peaks

    rng = np.random.default_rng(seed)
    for path in _random_paths(rng):
        tr = _random_profile(path, rng, int(rng.integers(5, 40)))
        tp = tr.time_pieces()
        for order in (1, 2):
            fast = profile_peaks(tr, order)
            inT = piece_peaks(*tp, order)
            old = _sampled_peaks(tr, order)
            dense = _one_sided_dense(tr, order)
            for j in range(tr.dof):
                v = fast[j].value
                assert v == pytest.approx(inT[j].value, rel=1e-11, abs=1e-12)
                assert v >= old[j].value * (1 - 1e-12) - 1e-12     # never below the old route
                assert v == pytest.approx(old[j].value, rel=1e-6, abs=1e-12)
                assert v >= dense[j] * (1 - 1e-9) - 1e-12
                assert v <= dense[j] * (1 + 1e-5) + 1e-12
                # the reported time and signed value belong to the trajectory
                ev = tr(np.array([fast[j].t]), order)[0, j]
                assert abs(fast[j].signed) == v
                if order == 1:                       # continuous: the value at that time
                    assert ev == pytest.approx(fast[j].signed, rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("law", [cubic_law(), quintic_law(), trapezoidal_law(0.3)],
                         ids=lambda law: law.name)
def test_path_trajectory_batched_peaks_equal_the_per_piece_route(seed, law):
    from planning.feasibility import _polynomial_peak, piece_peaks

    rng = np.random.default_rng(100 + seed)
    for path in _random_paths(rng):
        tr = PathTrajectory(path, law, float(rng.uniform(0.5, 3.0)))
        tp = tr.time_pieces()
        for order in (1, 2, 3):
            new = piece_peaks(*tp, order)
            dense = _one_sided_dense(tr, order, per_piece=20001)
            for j in range(tr.dof):
                old = _polynomial_peak(tr.joint_polynomials(j), order, j)
                # both evaluate composed polynomials (degree 25 for quintic on quintic) in
                # power form: the jerk's rounding reaches ~1e-8 relative on either route
                assert new[j].value == pytest.approx(old.value, rel=1e-7, abs=1e-12)
                assert new[j].value >= dense[j] * (1 - 1e-7) - 1e-12
                assert new[j].value <= dense[j] * (1 + 1e-6) + 1e-12


@pytest.mark.parametrize("seed", range(3))
def test_time_pieces_reproduce_the_evaluation(seed):
    rng = np.random.default_rng(200 + seed)
    for path in _random_paths(rng):
        for tr in (_random_profile(path, rng, 17), PathTrajectory(path, trapezoidal_law(), 1.7)):
            ta, tb, C = tr.time_pieces()
            assert np.all(tb > ta) and ta[0] == 0.0 and tb[-1] == pytest.approx(tr.duration)
            assert np.allclose(ta[1:], tb[:-1], rtol=0, atol=1e-12)       # contiguous
            x = rng.uniform(0.01, 0.99, (ta.size, 5)) * (tb - ta)[:, None]
            for order in range(tr.max_order + 1):
                c = C
                for _ in range(order):
                    c = c[:, 1:] * np.arange(1, c.shape[1])[None, :, None]
                val = sum(c[:, j, None, :] * x[..., None] ** j for j in range(c.shape[1]))
                ev = tr(np.clip((ta[:, None] + x).ravel(), 0, tr.duration), order)
                scale = np.max(np.abs(ev)) + 1.0
                assert np.max(np.abs(val.reshape(ev.shape) - ev)) <= 1e-9 * scale


def test_unit_roots_against_numpy_roots():
    from planning.feasibility import unit_roots

    rng = np.random.default_rng(5)
    rows = [rng.normal(size=m) for m in (2, 3, 3, 4, 5, 6) for _ in range(30)]
    rows += [np.array([0.25, -1.0, 1.0]),            # double root at 0.5
             np.array([0.3, 0.0, 0.0]),               # constant: no root
             np.array([0.0, 1.0, 0.0, 0.0]),          # leading zeros: the root 0
             np.array([-0.5, 1.0, 0.0, 1e-300])]      # negligible leading coefficient
    for c in rows:
        got = unit_roots(c[None, :])[0]
        got = np.sort(got[np.isfinite(got)])
        ref = np.roots(np.trim_zeros(c[::-1], "f")) if np.any(c[1:]) else np.array([])
        ref = np.sort([r.real for r in np.atleast_1d(ref)
                       if abs(r.imag) <= 1e-6 and -1e-6 <= r.real <= 1 + 1e-6])
        if c[-1] == 1e-300:
            ref = np.array([0.5])
        assert got.size >= ref.size
        for r in ref:                                  # every true root is a candidate
            assert np.min(np.abs(got - min(max(r, 0), 1))) < 1e-6


def test_profile_on_a_callable_path_keeps_the_sampled_route():
    from planning.feasibility import profile_peaks
    from planning.paths import CallablePath
    from planning.trajectory import ProfileTrajectory

    path = CallablePath(lambda s, k: PROB.path(s, k), 2, (0.0, 1.0))
    s = np.linspace(0, 1, 30)
    tr = ProfileTrajectory(path, s, np.r_[0.0, np.full(29, 1.0)])
    assert tr.time_pieces() is None and profile_peaks(tr, 1) is None
    exact = ProfileTrajectory(PROB.path, s, np.r_[0.0, np.full(29, 1.0)])
    a, b = peak_report(tr, V), peak_report(exact, V)
    assert np.allclose(a.ratios[1], b.ratios[1], rtol=1e-9)


class _LogCosh:
    r"""q(t) = eps log cosh((t - t0)/eps) (+ c t), 1 joint: q' = tanh(.) (+ c),
    q'' = sech^2(.)/eps, an acceleration peak of width ~eps; ``lie`` scales one order's
    function (a derivative that disagrees with the positions)."""

    dof, max_order, breakpoints = 1, 2, (0.0, 1.0)
    duration = 1.0

    def __init__(self, eps, t0=0.4003, lie=None):
        self.eps, self.t0, self.lie = eps, t0, lie or {}

    def __call__(self, t, order=0):
        x = (np.asarray(t, float) - self.t0) / self.eps
        f = {0: lambda: self.eps * (np.logaddexp(x, -x) - np.log(2.0)),
             1: lambda: np.tanh(x),
             2: lambda: 1.0 / np.cosh(np.minimum(np.abs(x), 300.0)) ** 2 / self.eps}[order]()
        return (f * self.lie.get(order, 1.0))[:, None]


def test_verify_refines_the_quadrature_across_a_sharp_peak():
    # the peak (width 1e-5) sits inside one of the 2000 sample intervals: 5-node
    # Gauss-Legendre misses its integral (raw mismatch ~4e-2 of the bound); the composite
    # rules of the failing interval resolve it, and the trajectory is consistent
    from planning.verify import consistency_errors

    eps = 1e-5
    tr = _LogCosh(eps)
    b = JointBounds((1.0 + 1e-9,), (1.0 / eps * (1 + 1e-9),))
    assert consistency_errors(tr, b)["acceleration"] > 1e-3
    rep = verify(tr, b)
    assert rep.consistency["acceleration"] <= 1e-6 and rep.consistency["velocity"] <= 1e-6
    assert rep.feasible, rep.reasons


@pytest.mark.parametrize("order,factor", [(1, 1 + 1e-4), (2, 1.01), (2, 1 - 1e-3)])
def test_verify_flags_a_derivative_that_disagrees_with_the_positions(order, factor):
    # the same trajectory with one derivative function scaled: the refinement must not
    # explain the mismatch away (on the peak's interval the acceleration's lie is 1e-3 to
    # 1e-2 of its integral; elsewhere the velocity's is 1e-4 of the bound)
    eps = 1e-5
    tr = _LogCosh(eps, lie={order: factor})
    b = JointBounds((2.0,), (2.0 / eps,))
    rep = verify(tr, b)
    name = {1: "velocity", 2: "acceleration"}[order]
    assert not rep.feasible and rep.consistency[name] > 1e-6, rep.consistency
    assert any(name in r and "disagrees" in r for r in rep.reasons), rep.reasons


class _Line:
    r"""q(t) = c + v t on [0, T] with two breakpoints 4e-11 apart (a consistency interval
    where the rounding of q ~ c is far above v times its length)."""

    dof, max_order = 1, 1

    def __init__(self, c=1e3, v=1e-3, T=1679.0, lie=1.0):
        self.c, self.v, self.duration, self.lie = c, v, T, lie
        self.breakpoints = (0.0, 800.0, 800.0 + 4e-11, T)

    def __call__(self, t, order=0):
        t = np.asarray(t, float)
        return ((self.c + self.v * t) if order == 0
                else np.full(t.shape, self.v * self.lie))[:, None]


def test_verify_allows_position_rounding_on_a_tiny_interval():
    b = JointBounds((1e-3 * (1 + 1e-9),))
    rep = verify(_Line(), b)
    assert rep.feasible and rep.consistency["velocity"] <= 1e-6, rep.reasons
    lying = verify(_Line(lie=1 + 1e-5), JointBounds((2e-3,)))
    assert not lying.feasible and abs(lying.consistency["velocity"] - 0.5e-5) < 3e-7
