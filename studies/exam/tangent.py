r"""Exercise 3 as a reusable planning problem (exam report, comparison, sweeps)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from kinematics import ik_planar_2r
from kinematics.robots import planar_2r_fk, planar_2r_jacobian
from planning.bounds import JointBounds
from planning.cartesian import CartesianImage, joint_tangent
from planning.paths import PolynomialPath, cubic_hermite_path
from planning.verify import BoundaryConditions
from studies.exam.data import EX3


@dataclass(frozen=True)
class TangentProblem:
    r"""Rest-to-rest 2R motion from A to B with Cartesian departure/arrival tangents."""

    l1: float
    l2: float
    A: tuple
    B: tuple
    dp_A: tuple
    dp_B: tuple
    q_A: np.ndarray = field(repr=False)
    q_B: np.ndarray = field(repr=False)
    dq_A: np.ndarray = field(repr=False)
    dq_B: np.ndarray = field(repr=False)
    path: PolynomialPath = field(repr=False)

    def fk(self, q):
        return planar_2r_fk(q, self.l1, self.l2)

    def jacobian(self, q):
        return planar_2r_jacobian(q, self.l1, self.l2)

    @property
    def image(self) -> CartesianImage:
        return CartesianImage(self.path, self.fk, self.jacobian)

    def boundary_conditions(self, **kw) -> BoundaryConditions:
        return BoundaryConditions(tuple(self.q_A), tuple(self.q_B), True, tuple(self.dp_A),
                                  tuple(self.dp_B), self.fk, **kw)


def tangent_problem(l1=None, l2=None, A=None, B=None, dp_A=None, dp_B=None,
                    elbow: int = 0) -> TangentProblem:
    r"""Build the problem (defaults: the exam's data).  IK picks solution ``elbow``
    (unique on the workspace boundaries), tangents by eq. (14), path by eq. (17)."""
    d = EX3
    l1 = d["l1"] if l1 is None else l1
    l2 = d["l2"] if l2 is None else l2
    A, B = d["A"] if A is None else A, d["B"] if B is None else B
    dp_A, dp_B = d["dp_A"] if dp_A is None else dp_A, d["dp_B"] if dp_B is None else dp_B
    sa, sb = ik_planar_2r(A, l1, l2), ik_planar_2r(B, l1, l2)
    q_A = sa[min(elbow, len(sa) - 1)].as_array()
    q_B = sb[min(elbow, len(sb) - 1)].as_array()
    dq_A = joint_tangent(planar_2r_jacobian(q_A, l1, l2), dp_A)
    dq_B = joint_tangent(planar_2r_jacobian(q_B, l1, l2), dp_B)
    path = cubic_hermite_path(q_A, q_B, dq_A, dq_B)
    return TangentProblem(l1, l2, tuple(A), tuple(B), tuple(dp_A), tuple(dp_B),
                          q_A, q_B, dq_A, dq_B, path)


def exam_bounds(accel=None, jerk=None) -> JointBounds:
    return JointBounds(EX3["V"], accel, jerk)
