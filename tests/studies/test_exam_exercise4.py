r"""Exercise 4: items a-b (workspace, singularities) and c-d (tracking law, erratum E4)."""

import numpy as np
import pytest

from kinematics.robots import spatial_3r, spatial_3r_jacobian
from planning.tracking.frenet import ConstantSpeed, FrenetTracker
from studies.exam.checks import close_to_printed
from studies.exam.data import EX4, PRINTED, VERIFIED, exam_helix
from studies.exam.exercise4 import exam_printed_law, exam_tracker, exercise4

P = PRINTED["exercise4"]


@pytest.fixture(scope="module")
def result():
    return exercise4()


def test_exercise4_items_a_b(result):
    e = result.json
    for key in ("p0", "pd0", "e0", "dist_lowest", "dist_highest", "J0"):
        assert close_to_printed(e[key], P[key], 4), key
    assert e["workspace_ok"] and not e["on_trajectory_at_t0"]
    # the closest approach to the workspace boundary (outer sphere) is the top of the helix
    top = EX4["a2"] + EX4["a3"] - e["dist_highest"]
    assert np.isclose(e["min_distance_to_workspace_boundary"]["value"], top, atol=1e-10)
    assert np.isclose(e["min_distance_to_singularity"]["value"], top, atol=1e-10)
    robot = spatial_3r(EX4["d1"], EX4["a2"], EX4["a3"])
    assert np.allclose(e["p0"], robot.position(EX4["q0"]))


def test_exercise4_items_c_d(result):
    e = result.json
    for key in ("RF0", "omega", "gain_base_frame"):
        assert close_to_printed(e[key], P[key], 4), key
    assert np.allclose(e["omega"], e["omega_check_darboux"])
    # erratum E4: the verified command differs from the printed one
    assert not close_to_printed(e["qdot0"], P["qdot0"], 4)
    assert close_to_printed(e["qdot0"], VERIFIED["exercise4"]["qdot0"], 4)
    assert close_to_printed(e["qdot0_printed_law"], P["qdot0"], 4)
    assert np.allclose(e["qdot0"], e["qdot0_compiled"])
    assert np.allclose(e["decay_rates"], EX4["K"], rtol=0.01)
    assert e["max_error_at_T"] < 2e-4


def test_the_figures_get_the_simulation(result):
    sim = result.simulation
    assert sim.t[-1] == pytest.approx(EX4["t_end"]) and result.gains == tuple(EX4["K"])
    assert np.isclose(sim.error_norm[-1], result.json["max_error_at_T"])


def test_printed_law_is_not_the_verified_one():
    # erratum E4: eq. (32) as printed reproduces the printed q-dot(0) ...
    tr = exam_tracker()
    q0 = np.array(EX4["q0"])
    assert close_to_printed(exam_printed_law(tr, 0.0, q0), P["qdot0"], 4)
    # ... but does not produce the commanded error dynamics
    robot = spatial_3r(EX4["d1"], EX4["a2"], EX4["a3"])
    printed = FrenetTracker(exam_helix(), ConstantSpeed(EX4["v"]), robot.position,
                            lambda q: spatial_3r_jacobian(q, EX4["a2"], EX4["a3"]), EX4["K"])
    e0 = printed.command(0.0, q0).e_F
    q1 = q0 + 1e-4 * exam_printed_law(tr, 0.0, q0)
    de = (printed.command(1e-4, q1).e_F - e0) / 1e-4
    assert not np.allclose(de, -np.array(EX4["K"]) * e0, rtol=0.05)
