r"""Exercise 2 of the exam: cylindrical robot: D-H table, symbolic FK, IK, null spaces."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kinematics import JointLimits, ik_cylindrical, left_null_space, null_space
from kinematics.robots import cylindrical
from kinematics.workspace import sample_workspace
from studies.exam.data import EX2


@dataclass(frozen=True)
class Exercise2:
    r"""``json``: the ``exercise2`` section; ``workspace``: points of the primary
    workspace under the limits (the figure of item c)."""

    json: dict
    workspace: np.ndarray


def exercise2(workspace_samples: int = 4000) -> Exercise2:
    robot = cylindrical()
    sym = robot.symbolic_strings()
    q_s = np.array(EX2["q_s"])
    Js = robot.position_jacobian(q_s)
    lim = JointLimits(*zip(*EX2["limits"]))
    sols = ik_cylindrical(EX2["p_d"], lim)
    # item c: how many IK solutions comply with the limits, over the primary workspace
    pts = sample_workspace(robot.position, lim, 2000, seed=7)
    counts = [len(ik_cylindrical(p, lim).within_limits) for p in pts]
    return Exercise2({
        "dh_table": robot.rows(), "joint_kinds": robot.kinds,
        "T03_symbolic": sym["T0n"], "det_J": sym["det_J"],
        "q_s": q_s, "J_s": Js, "null_J": null_space(Js), "null_JT": left_null_space(Js),
        "p_d": EX2["p_d"], "ik_solutions": sols.as_array(),
        "ik_solutions_within_limits": [s.q for s in sols.within_limits],
        "ik_limits": EX2["limits"],
        "workspace_ik_count": {"samples": len(counts), "min": min(counts),
                               "max": max(counts)}},
        sample_workspace(robot.position, lim, workspace_samples, seed=1))
