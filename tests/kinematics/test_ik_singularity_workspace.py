import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kinematics import (
    InvalidInputError,
    JointLimits,
    UnreachableError,
    ik_cylindrical,
    ik_planar_2r,
    ik_ppr,
    ik_spatial_3r,
    is_singular,
    left_null_space,
    null_space,
    rank,
)
from kinematics.robots import (
    cylindrical,
    planar_2r_fk,
    planar_2r_jacobian,
    ppr_fk,
    spatial_3r,
    spatial_3r_singular_distance,
)
from kinematics.workspace import sample_workspace, spatial_3r_workspace

ROBOT3R = spatial_3r(0.7, 0.5, 0.5)


@settings(max_examples=60, deadline=None)
@given(st.floats(-3, 3), st.floats(-3, 3), st.floats(-3.1, 3.1))
def test_ppr_ik_fk_roundtrip(x, y, a):
    sols = ik_ppr([x, y, a], 0.5)
    assert len(sols) == 1
    pose = ppr_fk(sols[0].as_array(), 0.5)
    assert np.allclose(pose[:2], [x, y], atol=1e-12)
    assert np.isclose(np.cos(pose[2] - a), 1.0)


@settings(max_examples=60, deadline=None)
@given(st.floats(-1, 1), st.floats(-1, 1), st.floats(-1, 1))
def test_cylindrical_ik_every_branch(x, y, z):
    sols = ik_cylindrical([x, y, z])
    for s in sols:
        assert np.allclose(cylindrical().position(s.as_array()), [x, y, z], atol=1e-12)
    if np.hypot(x, y) > 1e-6:
        assert len(sols) == 2 and not sols.singular


def test_cylindrical_singular_axis_and_limits():
    sols = ik_cylindrical([0.0, 0.0, 0.3])
    assert sols.singular and sols[0].free_joints == (0,)
    lim = JointLimits((-5 * np.pi / 6, 0, 0.1), (5 * np.pi / 6, 1, 1))
    sols = ik_cylindrical([0.3, -0.4, 0.5], lim)
    assert [s.within_limits for s in sols] == [True, False]
    assert np.allclose(sols.within_limits[0].q, [np.arctan2(-0.4, 0.3), 0.5, 0.5])


@settings(max_examples=80, deadline=None)
@given(st.floats(-np.pi, np.pi), st.floats(-np.pi, np.pi))
def test_2r_ik_every_branch(q1, q2):
    p = planar_2r_fk([q1, q2], 2.0, 1.0)
    sols = ik_planar_2r(p, 2.0, 1.0)
    assert 1 <= len(sols) <= 2
    for s in sols:
        assert np.allclose(planar_2r_fk(s.as_array(), 2.0, 1.0), p, atol=1e-8)


def test_2r_boundaries_unique_and_singular():
    a = ik_planar_2r([0.0, 1.0], 2.0, 1.0)
    b = ik_planar_2r([3.0, 0.0], 2.0, 1.0)
    assert len(a) == 1 and a.singular and np.allclose(a[0].q, [np.pi / 2, np.pi])
    assert len(b) == 1 and b.singular and np.allclose(b[0].q, [0.0, 0.0])
    for s in (a[0], b[0]):
        assert is_singular(planar_2r_jacobian(s.as_array(), 2.0, 1.0))
    with pytest.raises(UnreachableError, match="annulus"):
        ik_planar_2r([3.5, 0.0], 2.0, 1.0)
    with pytest.raises(UnreachableError):
        ik_planar_2r([0.2, 0.2], 2.0, 1.0)


@settings(max_examples=80, deadline=None)
@given(st.floats(-np.pi, np.pi), st.floats(-np.pi, np.pi), st.floats(-np.pi, np.pi))
def test_3r_ik_every_branch(q1, q2, q3):
    p = ROBOT3R.position([q1, q2, q3])
    sols = ik_spatial_3r(p, 0.7, 0.5, 0.5)
    assert 1 <= len(sols) <= 4
    for s in sols:
        assert np.allclose(ROBOT3R.position(s.as_array()), p, atol=1e-8)
    if np.hypot(*p[:2]) > 1e-3 and abs(np.sin(q3)) > 1e-3:
        assert len(sols) == 4


def test_3r_unreachable_and_axis():
    with pytest.raises(UnreachableError):
        ik_spatial_3r([1.5, 0, 0.7], 0.7, 0.5, 0.5)
    sols = ik_spatial_3r([0, 0, 1.2], 0.7, 0.5, 0.5)
    assert sols.singular and all(s.free_joints == (0,) for s in sols)
    for s in sols:
        assert np.allclose(ROBOT3R.position(s.as_array()), [0, 0, 1.2], atol=1e-9)


def test_bad_ik_inputs():
    with pytest.raises(InvalidInputError, match="p"):
        ik_cylindrical([0.1, 0.2])
    with pytest.raises(InvalidInputError, match="non-finite"):
        ik_spatial_3r([np.inf, 0, 0], 0.7, 0.5, 0.5)
    with pytest.raises(InvalidInputError, match="ell"):
        ik_ppr([0, 0, 0], 0.0)
    with pytest.raises(InvalidInputError, match="lower"):
        JointLimits((1.0,), (0.0,))


def test_null_spaces_of_singular_cylindrical_jacobian():
    q1 = 0.7
    Js = cylindrical().position_jacobian([q1, 0.3, 0.0])
    assert rank(Js) == 2
    N, NT = null_space(Js), left_null_space(Js)
    assert N.shape == (1, 3) and NT.shape == (1, 3)
    assert np.allclose(Js @ N[0], 0, atol=1e-12) and np.allclose(Js.T @ NT[0], 0, atol=1e-12)
    assert np.allclose(N[0], [1, 0, 0])
    assert np.allclose(NT[0], -np.array([-np.sin(q1), np.cos(q1), 0]))  # sign normalised
    assert rank(cylindrical().position_jacobian([q1, 0.3, 0.2])) == 3


def test_workspace_shell_and_sampler():
    ws = spatial_3r_workspace(0.7, 0.5, 0.5)
    q = np.random.default_rng(0).uniform(-np.pi, np.pi, size=(1000, 3))
    assert np.all(ws.contains(ROBOT3R.position(q), tol=1e-12))
    assert not ws.contains([0, 0, 1.8])
    assert np.isclose(ws.distance_to_boundary([0.5, 0, 1.4]), 1 - np.hypot(0.5, 0.7))
    lim = JointLimits((-5 * np.pi / 6, 0, 0.2), (5 * np.pi / 6, 1, 0.8))
    pts = sample_workspace(cylindrical().position, lim, 500)
    r = np.hypot(pts[:, 0], pts[:, 1])
    assert pts.shape == (500, 3) and r.min() >= 0.2 - 1e-12 and r.max() <= 0.8 + 1e-12
    # each workspace point has exactly one IK solution within these limits
    for p in pts[:50]:
        assert len(ik_cylindrical(p, lim).within_limits) == 1
    d = spatial_3r_singular_distance(ROBOT3R.position(q[:10]), 0.7, 0.5, 0.5)
    assert np.all(d >= 0)
