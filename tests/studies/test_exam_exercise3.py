r"""Exercise 3: the printed numbers to their digits; discrepancies verified."""

import numpy as np
import pytest

from studies.exam.checks import close_to_printed
from studies.exam.data import EX3, PRINTED, VERIFIED
from studies.exam.exercise3 import exercise3

E = VERIFIED["exercise3"]


@pytest.fixture(scope="module")
def result():
    return exercise3()


@pytest.fixture(scope="module")
def e3(result):
    return result.json


@pytest.mark.parametrize("key", ["q_A", "q_B", "dq_A", "dq_B", "coefficients",
                                 "max_abs_dq_ds", "s_at_max", "tau_star", "exam_check_qdot2",
                                 "T_star_exam", "sdot_max_T_star"])
def test_printed_digits(e3, key):
    assert close_to_printed(e3[key], PRINTED["exercise3"][key], 4)


def test_feasibility_verdicts(e3):
    assert e3["violated_T2"] == [False, True]
    # true peak above the exam's product at t* (which is a lower bound)
    assert e3["peak_qdot_T2"][1] > e3["exam_check_qdot2"]
    assert close_to_printed(e3["peak_qdot_T2"][1], E["peak_qdot2_T2"], 4)
    assert close_to_printed(e3["peak_qdot_T_star"][1], PRINTED["exercise3"]["peak_qdot2_T_star"], 4)
    assert np.all(np.array(e3["peak_qdot_T_star"]) < EX3["V"])


def test_minimum_times_ordering(e3):
    u = e3["T_min_uniform"]
    assert u["cubic"] < e3["T_star_exam"]                 # eq. (23) is conservative
    assert e3["T_min_fixed_path_velocity"] < e3["T_min_fixed_path_vel_acc"]["50"]["T"] \
        < e3["T_min_fixed_path_vel_acc"]["10"]["T"] < u["cubic"]


def test_near_cusp_erratum(e3):
    # errata E2: the minimum of |p'(s)| is not zero, and the configuration there is
    # folded with q2 close to pi (not q2 = 0)
    assert close_to_printed(e3["s_at_min_abs_dp_ds"],
                            PRINTED["exercise3"]["s_at_min_abs_dp_ds"], 1)
    assert close_to_printed(e3["s_at_min_abs_dp_ds"], E["s_at_min_abs_dp_ds"], 4)
    assert close_to_printed(e3["min_abs_dp_ds"], E["min_abs_dp_ds"], 4)
    assert abs(e3["q_at_min_abs_dp_ds"][1] - np.pi) < 0.01


def test_tangents(e3):
    assert e3["departure_angle_deg"] < 0.01 and e3["arrival_angle_deg"] < 0.01
    assert e3["straight_path_departure_angle_deg"] > 179.9


def test_singular_points_of_the_path(e3):
    s = e3["singular_points_s"]
    assert s[0] == 0.0 and s[-1] == 1.0 and len(s) == 3
    assert close_to_printed(s[1], E["s_folded_singularity"], 4)   # q2 = pi (errata E2)
    assert e3["abs_dp_ds_at_singular_points"][1] > 0.05


def test_the_figures_get_the_computed_objects(result):
    assert set(result.phase_plane) == set(EX3["accel_cases"])
    for key, r in result.phase_plane.items():
        assert r.T == result.json["T_min_fixed_path_vel_acc"][key]["T"]
    assert result.trajectories["T* (eq. 23)"].duration == result.json["T_star_exam"]
    assert result.straight.duration == EX3["T"]
