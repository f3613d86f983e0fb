import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kinematics import DHJoint, DHTable, InvalidInputError, finite_difference_jacobian
from kinematics.robots import (
    cylindrical,
    cylindrical_det,
    cylindrical_jacobian,
    planar_2r,
    planar_2r_fk,
    planar_2r_jacobian,
    spatial_3r,
    spatial_3r_det,
    spatial_3r_jacobian,
)
from kinematics.transforms import invert_transform, is_rotation, rot_x, rot_z, skew

RNG = np.random.default_rng(1)


def test_transforms_batched_and_inverse():
    a = RNG.normal(size=(5, 4))
    R = rot_z(a) @ rot_x(a)
    assert R.shape == (5, 4, 3, 3) and is_rotation(R)
    from kinematics.transforms import homogeneous
    T = homogeneous(R, RNG.normal(size=(5, 4, 3)))
    assert np.allclose(invert_transform(T) @ T, np.eye(4), atol=1e-12)
    w, v = RNG.normal(size=3), RNG.normal(size=3)
    assert np.allclose(skew(w) @ v, np.cross(w, v))


def test_cylindrical_fk_matches_exam_closed_form():
    robot = cylindrical()
    q = RNG.uniform(-2, 2, size=(50, 3))
    T = robot.fk(q)
    c1, s1 = np.cos(q[:, 0]), np.sin(q[:, 0])
    expected = np.zeros((50, 4, 4))
    expected[:, 0, :] = np.stack([-s1, 0 * c1, c1, q[:, 2] * c1], -1)
    expected[:, 1, :] = np.stack([c1, 0 * c1, s1, q[:, 2] * s1], -1)
    expected[:, 2, :] = np.stack([0 * c1, 1 + 0 * c1, 0 * c1, q[:, 1]], -1)
    expected[:, 3, 3] = 1
    assert np.allclose(T, expected, atol=1e-12)


@pytest.mark.parametrize("robot,closed,det", [
    (cylindrical(), cylindrical_jacobian, cylindrical_det),
    (spatial_3r(0.7, 0.5, 0.5), lambda q: spatial_3r_jacobian(q, 0.5, 0.5),
     lambda q: spatial_3r_det(q, 0.5, 0.5)),
])
def test_closed_form_jacobians_against_ad_geometric_and_fd(robot, closed, det):
    q = RNG.uniform(-2, 2, size=(20, 3))
    Jc = closed(q)
    assert np.allclose(Jc, robot.position_jacobian(q), atol=1e-12)
    assert np.allclose(Jc, robot.position_jacobian_ad(q), atol=1e-12)
    for qi, Ji in zip(q[:5], Jc[:5]):
        assert np.allclose(Ji, finite_difference_jacobian(robot.position, qi), atol=1e-8)
    assert np.allclose(np.linalg.det(Jc), det(q), atol=1e-12)


def test_2r_closed_forms():
    robot = planar_2r(2.0, 1.0)
    q = RNG.uniform(-3, 3, size=(20, 2))
    assert np.allclose(robot.position(q)[:, :2], planar_2r_fk(q, 2.0, 1.0))
    assert np.allclose(robot.position_jacobian(q)[:, :2, :], planar_2r_jacobian(q, 2.0, 1.0))


def test_symbolic_fk_equals_numeric():
    import casadi as ca
    robot = spatial_3r(0.7, 0.5, 0.5)
    T, qs = robot.fk_symbolic()
    f = ca.Function("f", [qs], [T])
    q = RNG.normal(size=3)
    assert np.allclose(np.array(f(q)), robot.fk(q), atol=1e-12)
    s = cylindrical().symbolic_strings()
    assert "q_2" in s["T0n"] and "q_1" in s["T0n"]


dh_rows = st.lists(st.tuples(st.floats(-3.1, 3.1), st.floats(0, 2), st.floats(-1, 1),
                             st.floats(-3.1, 3.1), st.sampled_from("RP")),
                   min_size=1, max_size=5)


@settings(max_examples=40, deadline=None)
@given(rows=dh_rows, seed=st.integers(0, 10**6))
def test_random_dh_tables_fk_and_jacobians(rows, seed):
    robot = DHTable(tuple(DHJoint(a, b, c, d, k) for a, b, c, d, k in rows))
    q = np.random.default_rng(seed).uniform(-2, 2, size=(3, robot.n))
    T = robot.fk(q)
    assert is_rotation(T[..., :3, :3], 1e-9)
    Jg = robot.position_jacobian(q)
    assert np.allclose(Jg, robot.position_jacobian_ad(q), atol=1e-9)
    assert np.allclose(Jg[0], finite_difference_jacobian(robot.position, q[0]), atol=1e-6)
    # batched evaluation equals one-by-one evaluation
    assert np.allclose(T, np.stack([robot.fk(qi) for qi in q]))


def test_bad_inputs():
    robot = spatial_3r(0.7, 0.5, 0.5)
    with pytest.raises(InvalidInputError, match="q"):
        robot.fk([0.0, 1.0])
    with pytest.raises(InvalidInputError, match="non-finite"):
        robot.fk([0.0, np.nan, 1.0])
    with pytest.raises(InvalidInputError, match="kind"):
        DHJoint(0, 0, 0, 0, "X")
    with pytest.raises(InvalidInputError, match="a2"):
        spatial_3r(0.7, -0.5, 0.5)
    with pytest.raises(InvalidInputError, match="kinds"):
        DHTable.from_rows([[0, 1, 0, 0]], "RR")
