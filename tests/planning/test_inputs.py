"""Bad input to planning: a named error, never NaN, never a hang."""

import numpy as np
import pytest
from scipy.interpolate import PPoly

from planning import JointBounds, PolynomialPath, min_time_velocity, retime, waypoint_path
from planning.cartesian import angle_between
from planning.errors import InvalidInputError
from planning.timing import law_from_speed_samples
from planning.tracking.frenet import ConstantSpeed
from planning.trajectory import ppoly_trajectory
from planning.waypoints import hermite_path


@pytest.mark.parametrize("v, word", [((), "no bounds"), ([[2, 3], [4, 5]], "vector"),
                                     ((np.inf, np.inf), "infinite"), ((1, np.nan), "positive"),
                                     ((1, -1), "positive"), ("ab", "numbers")])
def test_joint_bounds_rejects(v, word):
    with pytest.raises(InvalidInputError, match=word):
        JointBounds(v)


def test_bounds_of_another_joint_count_are_named():
    path = PolynomialPath(np.array([[0.0, 0], [1, 2]]))
    with pytest.raises(InvalidInputError, match="^V: 3 values for a 2-joint path"):
        min_time_velocity(path, (1, 1, 1))
    for method in ("reference", "uniform-cubic"):
        with pytest.raises(InvalidInputError, match="^bounds: 3 joints for a 2-joint path"):
            retime(path, JointBounds((1, 1, 1), (1, 1, 1)), method)


def test_unknown_method_lists_the_valid_ones():
    path = PolynomialPath(np.array([[0.0], [1]]))
    with pytest.raises(InvalidInputError, match="valid methods: reference, toppra"):
        retime(path, JointBounds((1,)), "bobrow")


@pytest.mark.parametrize("make, word", [
    (lambda: waypoint_path([[0, 0]]), "at least 2 waypoints"),
    (lambda: waypoint_path([[0, 0], [1, 1, 1]]), "same number of joints"),
    (lambda: waypoint_path([[0, 0], [1, np.nan]]), "non-finite"),
    (lambda: waypoint_path([[0, 0], [1, 1], [2, 2]], s=[0, 1, 1]), "strictly increasing"),
    (lambda: waypoint_path([[0, 0], [1, 1], [2, 2]], s=[0, 2, 1]), "strictly increasing"),
    (lambda: waypoint_path([[0, 0], [0, 0], [1, 1]]), "are equal"),
    (lambda: waypoint_path([[0, 0], [1, 1]], bc="periodic"), "bc: one of"),
    (lambda: waypoint_path([[0, 0], [1, 1]], bc="clamped", tangents=[[1, 1]]), "tangents"),
    (lambda: waypoint_path([[0, 0], [1, 1]], tangents=[[1, 1], [1, 1]]), "bc='clamped'"),
    (lambda: hermite_path([[0, 0], [1, 1]], [[1, 1]]), "tangents"),
])
def test_waypoint_input_errors(make, word):
    with pytest.raises(InvalidInputError, match=word):
        make()


def test_path_rejects_s_outside_its_range():
    path = PolynomialPath(np.array([[0.0], [1]]), s_range=(1.0, 3.0))
    with pytest.raises(InvalidInputError, match=r"\[1, 3\]"):
        path(0.5)


def test_angle_between_zero_vector():
    with pytest.raises(InvalidInputError, match="zero vector"):
        angle_between([0, 0, 0], [1, 0, 0])


def test_speed_samples_do_not_overflow():
    law = law_from_speed_samples([0, 0.5, 1], [1e308] * 3)
    assert law(1.0) == pytest.approx(1.0, abs=1e-15) and law(0.5) == pytest.approx(0.5)


def test_ppoly_trajectory_on_a_shifted_interval():
    pp = PPoly(np.array([[1.0, 1.0], [0.0, 1.0]]), [1.0, 2.0, 3.0])   # q = t - 1 on [1, 3]
    traj = ppoly_trajectory(pp)
    assert traj.duration == 2.0
    assert np.allclose(traj(np.array([0.0, 1.0, 2.0]), 0).ravel(), [0.0, 1.0, 2.0])


def test_constant_speed_must_be_finite():
    with pytest.raises(InvalidInputError, match="^v: must be a finite number"):
        ConstantSpeed(np.nan)
