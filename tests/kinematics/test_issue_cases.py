"""One test per case of the issue "Kinematics and inputs that never give a silent wrong answer"."""

import casadi as ca
import numpy as np
import pytest

from kinematics import (
    SINGULAR_TOL,
    InvalidInputError,
    JointLimits,
    UnreachableError,
    finite_difference_jacobian,
    ik_cylindrical,
    ik_planar_2r,
    ik_ppr,
    ik_spatial_3r,
    rank,
    wrap_angle,
)
from kinematics.robots import (
    cylindrical,
    planar_2r,
    planar_2r_det,
    planar_2r_fk,
    planar_2r_jacobian,
    ppr_fk,
    spatial_3r,
    spatial_3r_det,
    spatial_3r_jacobian,
    spatial_3r_singular_distance,
)
from kinematics.transforms import rot_x, rot_y, rot_z

ROBOT3R = spatial_3r(0.7, 0.5, 0.5)


# ------------------------------------------------------- branches near a boundary
def test_3r_elbow_3e5_gives_four_exact_nonsingular_solutions():
    p = ROBOT3R.position([0.3, 0.5, 3e-5])
    sols = ik_spatial_3r(p, 0.7, 0.5, 0.5)
    assert len(sols) == 4 and not sols.singular
    for s in sols:
        assert np.abs(ROBOT3R.position(s.as_array()) - p).max() < 1e-15
        assert abs(abs(s.q[2]) - 3e-5) < 1e-10


def test_2r_elbow_3e5_gives_two_solutions():
    p = planar_2r_fk([0.2, 3e-5], 1.0, 1.0)
    sols = ik_planar_2r(p, 1.0, 1.0)
    assert len(sols) == 2 and not sols.singular
    assert sorted(np.sign([s.q[1] for s in sols])) == [-1, 1]
    for s in sols:
        assert np.abs(planar_2r_fk(s.as_array(), 1.0, 1.0) - p).max() < 1e-15


# ------------------------------------------------------------ limits modulo 2 pi
def test_cylindrical_window_0_to_2pi():
    sols = ik_cylindrical([0, -0.5, 0.2], JointLimits((0, 0, 0), (2 * np.pi, 1, 1)))
    assert [s.within_limits for s in sols] == [True, False]     # q3 = -0.5 is out
    assert np.isclose(sols[0].q[0], 1.5 * np.pi)                 # the angle in the window


def test_2r_window_beyond_pi():
    lim = JointLimits((-np.pi, np.radians(-45)), (np.pi, np.radians(225)))
    rng = np.random.default_rng(3)
    for q in rng.uniform([-np.pi, np.radians(-45)], [np.pi, np.radians(225)], (200, 2)):
        sols = ik_planar_2r(planar_2r_fk(q, 1.0, 0.6), 1.0, 0.6, lim)
        ok = [s for s in sols if s.within_limits]
        assert ok, q
        for s in ok:
            assert lim.contains(s.q)
        assert any(np.allclose(s.q, q, atol=1e-7) for s in ok)


# ---------------------------------------------------------------- free joints
def test_free_joint_interval_reported_and_tested():
    sols = ik_cylindrical([0, 0, 0.3], JointLimits((0.5, -1, -1), (1, 1, 1)))
    assert len(sols.within_limits) == 1
    s = sols[0]
    assert s.singular and s.free_joints == (0,) and s.free_intervals == ((0.5, 1.0),)
    assert 0.5 <= s.q[0] <= 1.0
    free = ik_spatial_3r([0, 0, 0.7], 0.7, 0.5, 0.5)          # shoulder, a2 == a3
    assert free[0].free_joints == (0, 1) and free[0].free_intervals == ((-np.pi, np.pi),) * 2


# ------------------------------------------------------------- one singular rule
def test_singular_flags_follow_one_rule():
    sols = ik_spatial_3r([1e-13, 0, 1.2], 0.7, 0.5, 0.5)
    assert len(sols) == 4 and all(s.singular for s in sols)
    assert all(s.measure < 1e-12 for s in sols)
    near = ik_cylindrical([1e-9, 0, 0.3])
    assert all(s.singular for s in near)
    far = ik_cylindrical([1e-7, 0, 0.3])
    assert not far.singular and all(s.measure > SINGULAR_TOL for s in far)


# -------------------------------------------------------- geometry validation
@pytest.mark.parametrize("kw,name", [({"d1": np.nan}, "d1"), ({"a2": -0.5}, "a2"),
                                      ({"a3": np.nan}, "a3"), ({"a2": 0.0}, "a2")])
def test_3r_geometry_validated(kw, name):
    args = {"d1": 0.7, "a2": 0.5, "a3": 0.5} | kw
    with pytest.raises(InvalidInputError, match=name):
        ik_spatial_3r([0.5, 0, 0.7], **args)


@pytest.mark.parametrize("f,args", [
    (planar_2r_fk, ([0.1, 0.2],)), (planar_2r_jacobian, ([0.1, 0.2],)),
    (planar_2r_det, ([0.1, 0.2],))])
@pytest.mark.parametrize("bad", [-1.0, np.nan, 0.0, np.inf])
def test_2r_closed_forms_validate_lengths(f, args, bad):
    with pytest.raises(InvalidInputError, match="l1"):
        f(*args, bad, 1.0)


@pytest.mark.parametrize("f", [spatial_3r_jacobian, spatial_3r_det])
@pytest.mark.parametrize("bad", [-1.0, np.nan])
def test_3r_closed_forms_validate_lengths(f, bad):
    with pytest.raises(InvalidInputError, match="a3"):
        f([0.1, 0.2, 0.3], 0.5, bad)
    with pytest.raises(InvalidInputError, match="d1"):
        spatial_3r_singular_distance([0.1, 0.2, 0.3], np.nan, 0.5, 0.5)


def test_2r_huge_and_tiny_lengths():
    for L in (1e200, 1e-200):
        p = planar_2r_fk([0.4, 1.1], L, L / 2)
        sols = ik_planar_2r(p, L, L / 2)
        assert len(sols) == 2
        for s in sols:
            assert np.allclose(planar_2r_fk(s.as_array(), L, L / 2), p, rtol=1e-13, atol=0)


@pytest.mark.parametrize("bad", ["abc", 5, [[0, 1]], [(0, 1, 2)] * 2, object()])
def test_limits_argument_validated(bad):
    with pytest.raises(InvalidInputError, match="limits"):
        ik_planar_2r([1.0, 0.5], 1.0, 1.0, limits=bad)


def test_ad_jacobian_of_empty_batch_and_symbol_size():
    assert ROBOT3R.position_jacobian_ad(np.zeros((0, 3))).shape == (0, 3, 3)
    assert ROBOT3R.fk(np.zeros((0, 3))).shape == (0, 4, 4)
    with pytest.raises(InvalidInputError, match="q"):
        ROBOT3R.fk_symbolic(ca.SX.sym("q", 2))
    with pytest.raises(InvalidInputError, match="q"):
        ROBOT3R.fk_symbolic(np.zeros(3))
    T, q = ROBOT3R.fk_symbolic(ca.MX.sym("q", 1, 3))     # a row symbol is fine
    assert T.shape == (4, 4)


@pytest.mark.parametrize("alpha", [1e12, -3e15, 1e17, 1e300])
def test_ppr_huge_angles_exact(alpha):
    sol = ik_ppr([0.3, -0.2, alpha], 0.5)[0]
    assert -np.pi < sol.q[2] <= np.pi
    pose = ppr_fk(sol.as_array(), 0.5)
    assert np.abs(pose[:2] - [0.3, -0.2]).max() < 1e-15
    assert abs(np.sin(sol.q[2]) - np.sin(alpha)) < 1e-15


def test_wrap_angle_exact_and_identity_inside():
    assert wrap_angle(3.0) == 3.0 and wrap_angle(-np.pi) == np.pi
    assert wrap_angle(np.pi) == np.pi
    assert np.isclose(wrap_angle(7.0), 7.0 - 2 * np.pi, rtol=0, atol=1e-15)
    with pytest.raises(InvalidInputError, match="angle"):
        wrap_angle(np.nan)


def test_3r_unreachable_message_speaks_of_the_shell():
    with pytest.raises(UnreachableError, match="spherical shell") as e:
        ik_spatial_3r([1.5, 0, 0.7], 0.7, 0.5, 0.5)
    assert "annulus" not in str(e.value)
    with pytest.raises(UnreachableError, match="annulus"):
        ik_planar_2r([3.5, 0.0], 2.0, 1.0)


@pytest.mark.parametrize("f", [rot_x, rot_y, rot_z])
def test_rotations_reject_nan(f):
    with pytest.raises(InvalidInputError, match="angle"):
        f(np.nan)
    with pytest.raises(InvalidInputError, match="angle"):
        f([0.0, np.inf])


@pytest.mark.parametrize("tol", [np.nan, -1.0, np.inf])
def test_rank_rejects_bad_tol(tol):
    with pytest.raises(InvalidInputError, match="tol"):
        rank(np.eye(3), tol=tol)


@pytest.mark.parametrize("h", [0.0, -1e-6, np.nan])
def test_finite_difference_rejects_bad_step(h):
    with pytest.raises(InvalidInputError, match="h"):
        finite_difference_jacobian(ROBOT3R.position, [0.1, 0.2, 0.3], h=h)
    with pytest.raises(InvalidInputError, match="non-finite"):
        finite_difference_jacobian(lambda q: np.full(q.shape, np.nan), [0.0, 1.0])


# ------------------------------------------------------------------- API
def test_within_limits_reads_alike_and_old_call_still_works():
    lim = JointLimits((-5 * np.pi / 6, 0, 0.1), (5 * np.pi / 6, 1, 1))
    sols = ik_cylindrical([0.3, -0.4, 0.5], lim)
    assert [s.within_limits for s in sols] == [True, False]
    assert len(sols.within_limits) == 1                       # property, like IKSolution's
    with pytest.warns(DeprecationWarning):
        assert sols.within_limits() == list(sols.within_limits)


def test_ik_from_robot_matches_lengths():
    p3 = ROBOT3R.position([0.3, 0.9, -1.2])
    a, b = ik_spatial_3r(p3, ROBOT3R), ik_spatial_3r(p3, 0.7, 0.5, 0.5)
    assert np.array_equal(a.as_array(), b.as_array())
    r2 = planar_2r(2.0, 1.0)
    p2 = r2.position([0.4, -1.0])                             # the 3-vector of position()
    a, b = ik_planar_2r(p2, r2), ik_planar_2r(p2[:2], 2.0, 1.0)
    assert np.array_equal(a.as_array(), b.as_array())
    for s in a:
        assert np.allclose(r2.position(s.as_array()), p2, atol=1e-15)
    c = ik_cylindrical([0.3, 0.2, 0.1], robot=cylindrical())
    assert np.array_equal(c.as_array(), ik_cylindrical([0.3, 0.2, 0.1]).as_array())
    with pytest.raises(UnreachableError, match="plane"):
        ik_planar_2r([1.0, 0.5, 0.1], 2.0, 1.0)
    with pytest.raises(InvalidInputError, match="robot"):
        ik_spatial_3r(p3, r2)
    with pytest.raises(InvalidInputError, match="not both"):
        ik_spatial_3r(p3, ROBOT3R, 0.5)
    with pytest.raises(InvalidInputError, match="robot"):
        ik_cylindrical([0.3, 0.2, 0.1], robot=ROBOT3R)
