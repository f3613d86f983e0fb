r"""Exercise 2: cylindrical robot."""

import numpy as np
import pytest

from kinematics import JointLimits
from kinematics.robots import cylindrical
from studies.exam.data import EX2
from studies.exam.exercise2 import exercise2


@pytest.fixture(scope="module")
def result():
    return exercise2(workspace_samples=500)


def test_exercise2(result):
    e = result.json
    assert np.allclose(e["dh_table"], [[0, 0, 0, 0], [np.pi / 2, 0, 0, np.pi / 2], [0, 0, 0, 0]])
    assert e["joint_kinds"] == "RPP"
    assert np.allclose(e["null_J"], [[1, 0, 0]])
    q1 = EX2["q_s"][0]
    s1, c1 = np.sin(q1), np.cos(q1)
    assert np.allclose(e["null_JT"], [[s1, -c1, 0]])          # (-s1, c1, 0), sign-normalised
    assert len(e["ik_solutions"]) == 2 and len(e["ik_solutions_within_limits"]) == 1
    for q in e["ik_solutions"]:
        assert np.allclose(cylindrical().position(q), e["p_d"], atol=1e-12)


def test_exercise2_item_c_one_solution_in_workspace(result):
    assert result.json["workspace_ik_count"] == {"samples": 2000, "min": 1, "max": 1}


def test_workspace_points_for_the_figure_respect_the_limits(result):
    lim = JointLimits(*zip(*EX2["limits"]))
    assert result.workspace.shape == (500, 3)
    r = np.hypot(result.workspace[:, 0], result.workspace[:, 1])
    assert np.all(r >= lim.lower[2] - 1e-12) and np.all(r <= lim.upper[2] + 1e-12)
