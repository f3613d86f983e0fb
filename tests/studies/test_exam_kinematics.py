r"""Exercises 1, 2 and 4(a-b): printed digits reproduced, errata verified independently."""

import numpy as np
import pytest

from kinematics import PlanarCamera
from kinematics.robots import cylindrical, ppr_fk, spatial_3r
from studies.exam import exercises as exam
from studies.exam.data import EX1, EX4, PRINTED


def close_to_printed(value, printed, digits):
    return np.allclose(np.asarray(value, float), np.asarray(printed, float),
                       atol=0.5 * 10.0**-digits + 1e-12, rtol=0)


@pytest.fixture(scope="module")
def ex1():
    return exam.exercise1()


@pytest.mark.parametrize("key,digits", [("A", 6), ("b", 6), ("c2_p", 4), ("c1_p", 4),
                                        ("b_p", 4), ("alpha_d", 4)])
def test_exercise1_printed_digits(ex1, key, digits):
    assert close_to_printed(ex1[key], PRINTED["exercise1"][key], digits)


def test_exercise1_q_erratum_verified_by_fk(ex1):
    q = ex1["q"]
    # printed q2 = 0.0902 is wrong (errata E1); q1 and q3 agree with the print
    assert close_to_printed(q[[0, 2]], np.array(PRINTED["exercise1"]["q"])[[0, 2]], 4)
    assert not close_to_printed(q[1], PRINTED["exercise1"]["q"][1], 4)
    assert round(q[1], 4) == 0.0203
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


def test_exercise1_both_camera_chains_and_projection(ex1):
    assert np.allclose(ex1["b_p"], ex1["b_p_via_c1"], atol=1e-12)
    cam1 = PlanarCamera((EX1["L"], EX1["H"]), EX1["alpha1"], EX1["f1"])
    cam2 = PlanarCamera((EX1["L"], -EX1["H"]), EX1["alpha2"], EX1["f2"])
    assert np.isclose(cam1.project(ex1["b_p"]), EX1["d1"])
    assert np.isclose(cam2.project(ex1["b_p"]), EX1["d2"])


def test_exercise2():
    e = exam.exercise2()
    assert np.allclose(e["dh_table"], [[0, 0, 0, 0], [np.pi / 2, 0, 0, np.pi / 2], [0, 0, 0, 0]])
    assert e["joint_kinds"] == "RPP"
    assert np.allclose(e["null_J"], [[1, 0, 0]])
    s1, c1 = np.sin(np.pi / 6), np.cos(np.pi / 6)
    assert np.allclose(e["null_JT"], [[s1, -c1, 0]])          # (-s1, c1, 0), sign-normalised
    assert len(e["ik_solutions"]) == 2 and len(e["ik_solutions_within_limits"]) == 1
    for q in e["ik_solutions"]:
        assert np.allclose(cylindrical().position(q), e["p_d"], atol=1e-12)


def test_exercise4_items_a_b():
    e = exam.exercise4()
    for key in ("p0", "pd0", "e0", "dist_lowest", "dist_highest", "J0"):
        assert close_to_printed(e[key], PRINTED["exercise4"][key], 4), key
    assert e["workspace_ok"] and not e["on_trajectory_at_t0"]
    # the closest approach to the workspace boundary is the top of the helix
    assert np.isclose(e["min_distance_to_workspace_boundary"]["value"],
                      1 - np.hypot(0.5, 0.7), atol=1e-10)
    assert np.isclose(e["min_distance_to_singularity"]["value"], 1 - np.hypot(0.5, 0.7),
                      atol=1e-10)
    robot = spatial_3r(EX4["d1"], EX4["a2"], EX4["a3"])
    assert np.allclose(e["p0"], robot.position(EX4["q0"]))


def test_exercise4_items_c_d():
    from studies.exam.exercise4_tracking import exercise4_tracking
    e = exercise4_tracking()
    for key in ("RF0", "omega", "gain_base_frame"):
        assert close_to_printed(e[key], PRINTED["exercise4"][key], 4), key
    assert np.allclose(e["omega"], e["omega_check_darboux"])
    # erratum E4: the verified command differs from the printed one
    assert not close_to_printed(e["qdot0"], PRINTED["exercise4"]["qdot0"], 4)
    assert np.allclose(e["qdot0"], [6.4576, -1.1110, -1.6437], atol=5e-5)
    assert close_to_printed(e["qdot0_printed_law"], PRINTED["exercise4"]["qdot0"], 4)
    assert np.allclose(e["qdot0"], e["qdot0_compiled"])
    assert np.allclose(e["decay_rates"], [2, 5, 5], rtol=0.01)
    assert e["max_error_at_T"] < 2e-4


def test_exercise2_item_c_one_solution_in_workspace():
    e = exam.exercise2()
    assert e["workspace_ik_count"] == {"samples": 2000, "min": 1, "max": 1}
