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
