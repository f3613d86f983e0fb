r"""Exercise 1: printed digits reproduced, erratum E1 verified independently."""

import numpy as np
import pytest

from kinematics.robots import ppr_fk
from studies.exam.checks import close_to_printed
from studies.exam.data import EX1, PRINTED, VERIFIED
from studies.exam.exercise1 import exercise1

P = PRINTED["exercise1"]


@pytest.fixture(scope="module")
def result():
    return exercise1()


@pytest.fixture(scope="module")
def ex1(result):
    return result.json


@pytest.mark.parametrize("key,digits", [("A", 6), ("b", 6), ("c2_p", 4), ("c1_p", 4),
                                        ("b_p", 4), ("alpha_d", 4)])
def test_exercise1_printed_digits(ex1, key, digits):
    assert close_to_printed(ex1[key], P[key], digits)


def test_exercise1_q_erratum_verified_by_fk(ex1):
    q = ex1["q"]
    # printed q2 is wrong (errata E1); q1 and q3 agree with the print
    assert close_to_printed(q[[0, 2]], np.array(P["q"])[[0, 2]], 4)
    assert not close_to_printed(q[1], P["q"][1], 4)
    assert close_to_printed(q[1], VERIFIED["exercise1"]["q2"], 4)
    pose = ppr_fk(q, EX1["ell"])
    assert np.allclose(pose[:2], ex1["b_p"], atol=1e-12)
    # the end effector points at the origin of camera 2's frame
    c2 = np.array([EX1["L"], -EX1["H"]])
    u = np.array([np.cos(pose[2]), np.sin(pose[2])])
    to_c2 = (c2 - ex1["b_p"]) / np.linalg.norm(c2 - ex1["b_p"])
    assert np.isclose(u @ to_c2, 1.0)
    # the exam's own formula for alpha_d gives the same angle
    alt = (EX1["alpha2"] - np.pi / 2) + np.arctan2(*ex1["c2_p"]) - np.pi
    assert np.isclose(alt, ex1["alpha_d"])


def test_exercise1_both_camera_chains_and_projection(result):
    ex1 = result.json
    cam1, cam2 = result.cameras
    assert np.allclose(ex1["b_p"], ex1["b_p_via_c1"], atol=1e-12)
    assert np.isclose(cam1.project(ex1["b_p"]), EX1["d1"])
    assert np.isclose(cam2.project(ex1["b_p"]), EX1["d2"])
