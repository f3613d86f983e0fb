import numpy as np
import pytest

from kinematics.robots import planar_2r_jacobian
from planning.bounds import JointBounds
from planning.cartesian import angle_between, joint_tangent
from planning.errors import InvalidInputError, InvalidTangentError
from planning.paths import PolynomialPath, cubic_hermite_path
from planning.timing import cubic_law, law_from_speed_samples, quintic_law, trapezoidal_law
from planning.trajectory import PathTrajectory

LAWS = [cubic_law(), quintic_law(), trapezoidal_law(0.25), trapezoidal_law(0.5),
        law_from_speed_samples(np.linspace(0, 1, 11), np.sin(np.linspace(0, np.pi, 11)))]


def test_cubic_hermite_boundary_conditions():
    rng = np.random.default_rng(0)
    qa, qb, da, db = rng.normal(size=(4, 3))
    p = cubic_hermite_path(qa, qb, da, db)
    assert np.allclose(p(0.0), qa) and np.allclose(p(1.0), qb)
    assert np.allclose(p(0.0, 1), da) and np.allclose(p(1.0, 1), db)
    h = 1e-6
    for order in (1, 2, 3):
        fd = (p(0.4 + h, order - 1) - p(0.4 - h, order - 1)) / (2 * h)
        assert np.allclose(fd, p(0.4, order), atol=1e-6)


def test_tangent_outside_range_is_refused():
    qA = np.array([np.pi / 2, np.pi])
    J = planar_2r_jacobian(qA, 2.0, 1.0)
    assert np.allclose(joint_tangent(J, [5.0, 0.0]), [-2.5, 2.5])
    with pytest.raises(InvalidTangentError, match="range"):
        joint_tangent(J, [0.0, 1.0])            # leaving A upwards is impossible


def test_departure_direction_not_the_opposite_one(exam_path_problem):
    prob = exam_path_problem
    img = prob.image
    assert angle_between(img.direction("start"), prob.dp_A) < 1e-3
    assert angle_between(img.direction("end"), prob.dp_B) < 1e-3


@pytest.mark.parametrize("law", LAWS, ids=lambda law: law.name)
def test_timing_laws_rest_to_rest_and_exact_derivatives(law):
    assert np.isclose(law(0.0), 0) and np.isclose(law(1.0), 1)
    assert np.isclose(law(0.0, 1), 0, atol=1e-12) and np.isclose(law(1.0, 1), 0, atol=1e-12)
    tau = np.linspace(0.05, 0.95, 19)
    h = 1e-6
    for order in (1, 2):
        fd = (law(tau + h, order - 1) - law(tau - h, order - 1)) / (2 * h)
        # skip points too close to a breakpoint (piecewise laws)
        far = np.min(np.abs(tau[:, None] - np.array(law.breakpoints)[None]), axis=1) > 2 * h
        assert np.allclose(fd[far], law(tau, order)[far], atol=1e-5)
    assert np.all(np.diff(law(np.linspace(0, 1, 201))) >= -1e-15)


def test_time_scaling_invariance(exam_path_problem):
    prob = exam_path_problem
    a = PathTrajectory(prob.path, cubic_law(), 2.0)
    b = PathTrajectory(prob.path, cubic_law(), 2.0 * 1.7)
    t = np.linspace(0, 2, 17)
    assert np.allclose(b(t * 1.7, 1), a(t, 1) / 1.7)
    assert np.allclose(b(t * 1.7, 2), a(t, 2) / 1.7**2)
    assert np.allclose(b(t * 1.7, 3), a(t, 3) / 1.7**3)


def test_trajectory_derivatives_by_finite_differences(exam_path_problem):
    prob = exam_path_problem
    tr = PathTrajectory(prob.path, quintic_law(), 2.5)
    t = np.linspace(0.1, 2.4, 9)
    h = 1e-6
    for order in (1, 2, 3):
        fd = (tr(t + h, order - 1) - tr(t - h, order - 1)) / (2 * h)
        assert np.allclose(fd, tr(t, order), atol=1e-5)


def test_bad_inputs():
    p = PolynomialPath(np.eye(2))
    with pytest.raises(InvalidInputError, match="s"):
        p(1.5)
    with pytest.raises(InvalidInputError, match="T"):
        PathTrajectory(p, cubic_law(), 0.0)
    with pytest.raises(InvalidInputError, match="T"):
        PathTrajectory(p, cubic_law(), -1.0)
    with pytest.raises(InvalidInputError, match="velocity"):
        JointBounds((2.0, 0.0))
    with pytest.raises(InvalidInputError, match="acceleration"):
        JointBounds((2.0, 3.0), (-1.0, 1.0))
    with pytest.raises(InvalidInputError, match="acceleration"):
        JointBounds((2.0, 3.0), (1.0,))
    with pytest.raises(InvalidInputError, match="accel_fraction"):
        trapezoidal_law(0.7)
    with pytest.raises(InvalidInputError, match="tau"):
        cubic_law()(1.2)
    with pytest.raises(InvalidInputError, match="t"):
        PathTrajectory(p, cubic_law(), 1.0)(2.0)
    assert JointBounds((2.0, 3.0), (np.inf, 5.0)).has_acceleration


def test_near_cusps_and_min_speed_agree(exam_path_problem):
    img = exam_path_problem.image
    v, s = img.min_speed()
    cusps = img.near_cusps(threshold=0.1)
    assert len(cusps) == 1
    assert abs(cusps[0][0] - s) < 1e-6 and abs(cusps[0][1] - v) < 1e-9
