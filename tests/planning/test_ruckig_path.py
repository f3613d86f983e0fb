r"""ruckig along the path, piecewise between slowed states of the jerk-limited optimum:
within 25 % of that optimum on the exam path, certified, verified independently, and
the fallbacks (failed reference, no jerk bound, bad reference) behave as documented."""

import math

import numpy as np
import pytest
from scipy.interpolate import PPoly

from planning.bounds import JointBounds
from planning.errors import InvalidInputError
from planning.paths import cubic_hermite_path
from planning.references.jerk import fixed_path_jerk
from planning.references.phase_plane import phase_plane
from planning.results import MinTimeResult, Status
from planning.solvers.ruckig_adapter import (
    _PPolyTiming,
    _TimedPath,
    _to_ppoly,
    certify_timing,
    ruckig_path_timing,
)
from planning.verify import verify
from planning.waypoints import waypoint_path

EXAM = cubic_hermite_path([math.pi / 2, math.pi], [0, 0], [-2.5, 2.5], [-0.3, -0.1])
B = JointBounds((2.0, 3.0), (10.0, 10.0), (100.0, 100.0))


@pytest.fixture(scope="module")
def exam_ref():
    r"""The jerk-limited optimum at n = 40 (1.75 s, 0.6 % above the converged 1.7406 s)."""
    r = fixed_path_jerk(EXAM, B, n=40)
    assert r.status is Status.OPTIMAL
    return r


@pytest.fixture(scope="module")
def exam_pw(exam_ref):
    return ruckig_path_timing(EXAM, B, reference=exam_ref)


def test_piecewise_within_25_percent_of_the_jerk_optimum(exam_ref, exam_pw):
    r = exam_pw
    assert r.status is Status.SUCCESS and r.details["candidate"] == "piecewise"
    rep = verify(r.trajectory, B)
    assert rep.feasible, rep.summary()
    # the converged optimum is at most 0.6 % below the n = 40 one: 1.25 x is on the safe side
    assert r.T <= 1.25 * exam_ref.T * (1 - 6e-3)
    # and no jerk-limited motion beats the V+A optimum, nor (to its accuracy) the jerk one
    assert r.T > phase_plane(EXAM, JointBounds(B.velocity, B.acceleration)).T
    assert r.T >= exam_ref.T * (1 - 1e-2)
    # the piecewise candidate is kept only when faster than the one-profile candidate
    assert r.T < r.details["T_one_profile"]
    assert r.details["piecewise"]["T"] == r.T


def test_trajectory_duration_and_rest_ends(exam_pw):
    tr = exam_pw.trajectory
    assert tr.duration == pytest.approx(exam_pw.T, rel=1e-12)
    q = tr(np.array([0.0, exam_pw.T]))
    assert np.allclose(q, EXAM(np.array(EXAM.s_range)), atol=1e-9)
    assert np.allclose(tr(np.array([0.0, exam_pw.T]), 1), 0.0, atol=1e-9)


def test_certificate_bounds_the_verified_peaks(exam_pw):
    r"""The certificate's ratios are enclosures: never below the exact peaks of verify()."""
    rep = verify(exam_pw.trajectory, B)
    cert = exam_pw.details["piecewise"]["certified_ratios"]
    for k, kind in enumerate(("velocity", "acceleration", "jerk")):
        assert cert[k] <= 1 + 1e-9
        assert max(rep.ratios[kind]) <= cert[k] + 1e-9


def test_certificate_rejects_a_too_fast_timing():
    r"""The one-profile s(t) compressed in time by 0.6: its jerk is 1/0.6^3 = 4.6 times
    higher, its bounds are violated (verify agrees), and the certificate must say so."""
    r = ruckig_path_timing(EXAM, B)
    pp = r.trajectory
    s_t = _time_scaled(_one_profile_ppoly(r), 0.6)
    ok, _ = certify_timing(EXAM, B, s_t)
    assert not ok.all()
    fast = _TimedPath(EXAM, _PPolyTiming(s_t), float(s_t.x[-1]))
    assert not verify(fast, B).feasible
    # the unscaled one proves every piece
    ok1, ratios = certify_timing(EXAM, B, _one_profile_ppoly(r))
    assert ok1.all() and np.all(ratios <= 1 + 1e-9)
    assert pp.duration == pytest.approx(r.T)


def _one_profile_ppoly(r):
    from planning.solvers.ruckig_adapter import _solve

    sd, sdd, sddd = r.details["limits"]
    return _to_ppoly(_solve([0.0], [1.0], [sd], [sdd], [sddd], sync=False))


def _time_scaled(pp, f):
    r"""s(t / f) for f < 1: faster; coefficients of the local cubic scaled exactly."""
    c = pp.c.copy()
    for k in range(4):                       # c[k] multiplies tau^(3-k)
        c[k] = c[k] / f ** (3 - k)
    return PPoly(c, pp.x * f)


def test_failed_reference_falls_back_to_one_profile():
    failed = MinTimeResult("fixed-path-jerk", Status.FAILED, None, message="max iterations")
    r = ruckig_path_timing(EXAM, B, reference=failed)
    r0 = ruckig_path_timing(EXAM, B)
    assert r.status is Status.SUCCESS and r.details["candidate"] == "one profile"
    assert r.T == r0.T
    assert "not usable" in r.details["piecewise"]["note"]


def test_no_jerk_bound_ignores_the_reference(exam_ref):
    b = JointBounds(B.velocity, B.acceleration)
    r = ruckig_path_timing(EXAM, b, reference=exam_ref)
    assert r.details["candidate"] == "one profile"
    assert "jerk" in r.details["piecewise"]["note"]
    assert verify(r.trajectory, b).feasible


@pytest.mark.parametrize("bad", [3.0, "fixed-path-jerk", np.zeros(3)])
def test_bad_reference_names_the_argument(bad):
    with pytest.raises(InvalidInputError, match="reference"):
        ruckig_path_timing(EXAM, B, reference=bad)


def test_bad_segments_names_the_argument(exam_ref):
    with pytest.raises(InvalidInputError, match="segments"):
        ruckig_path_timing(EXAM, B, reference=exam_ref, segments=0)


def test_piecewise_on_a_waypoint_path_three_joints():
    r"""A C^2 spline through 4 waypoints (3 pieces, 3 joints): certified, verified, faster
    than the one-profile candidate, slower than the jerk-limited optimum."""
    rng = np.random.default_rng(7)
    path = waypoint_path(np.cumsum(rng.uniform(-1, 1, (4, 3)), axis=0))
    b = JointBounds((1.0, 1.5, 2.0), (4.0, 5.0, 6.0), (40.0, 50.0, 60.0))
    ref = fixed_path_jerk(path, b, n=40)
    assert ref.ok
    r = ruckig_path_timing(path, b, reference=ref, segments=120)
    assert r.status is Status.SUCCESS and r.details["candidate"] == "piecewise"
    rep = verify(r.trajectory, b)
    assert rep.feasible, rep.summary()
    assert ref.T * (1 - 1e-2) <= r.T < r.details["T_one_profile"]


@pytest.mark.slow
def test_piecewise_with_the_default_reference_within_25_percent():
    r"""With fixed-path-jerk at its default N (within 0.2 % of the converged optimum,
    see planning.references.jerk): the figure of the issue, verified."""
    ref = fixed_path_jerk(EXAM, B)
    assert ref.status is Status.OPTIMAL
    r = ruckig_path_timing(EXAM, B, reference=ref)
    assert r.details["candidate"] == "piecewise"
    assert verify(r.trajectory, B).feasible
    assert r.T <= 1.25 * ref.T * (1 - 2e-3)
