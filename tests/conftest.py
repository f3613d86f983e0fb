r"""Shared fixtures: the exam's problems, built from the library alone.

The exam's numbers exist once, in ``studies/exam/exam_data.json``; this file reads
that JSON by path (library tests never import ``studies``) and builds the problems
with ``kinematics`` and ``planning``.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

EXAM_DATA = Path(__file__).resolve().parents[1] / "studies" / "exam" / "exam_data.json"
_PI = re.compile(r"^(-?)(\d*)\*?pi(?:/(\d+))?$")


def _value(v):
    r"""Lists stay lists; ``"k*pi/n"`` strings become floats (as studies/exam/data.py)."""
    if isinstance(v, dict):
        return {k: _value(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_value(x) for x in v]
    if isinstance(v, str) and (m := _PI.match(v)):
        x = int(m.group(2) or 1) * (-1 if m.group(1) else 1) * np.pi
        return x / int(m.group(3)) if m.group(3) else x
    return v


def load_exam_data() -> dict:
    r"""The whole data file: ``problem``, ``printed`` and ``verified``, per exercise (a plain
    function for module-level use; the fixture :func:`exam_data` returns the same)."""
    raw = json.loads(EXAM_DATA.read_text())
    return {k: _value(v) for k, v in raw.items() if not k.startswith("_")}


def exam_tangent_problem(**changes):
    r"""Exercise 3's 2R tangent problem, optionally with other ``A``, ``B``, ``dp_A``,
    ``dp_B`` (plain function; see the fixtures below)."""
    d = {**load_exam_data()["problem"]["exercise3"], **changes}
    return tangent_path_problem(d["l1"], d["l2"], d["A"], d["B"], d["dp_A"], d["dp_B"])


@pytest.fixture(scope="session")
def exam_data() -> dict:
    r"""The whole data file: ``problem``, ``printed`` and ``verified``, per exercise."""
    return load_exam_data()


@pytest.fixture(scope="session")
def exam_bounds(exam_data):
    r"""Exercise 3's velocity bounds; ``exam_bounds.with_accel("10")`` adds A."""
    from planning.bounds import JointBounds

    d = exam_data["problem"]["exercise3"]

    class _Bounds(JointBounds):
        def with_accel(self, case: str = "10", jerk=None) -> JointBounds:
            return JointBounds(d["V"], d["accel_cases"][case], jerk)

    return _Bounds(d["V"])


def tangent_path_problem(l1, l2, A, B, dp_A, dp_B, elbow: int = 0):
    r"""A 2R rest-to-rest problem with Cartesian tangents (exercise 3's construction):
    IK solution ``elbow`` at A and B, joint tangents by the Jacobian, cubic Hermite path."""
    from kinematics import ik_planar_2r
    from kinematics.robots import planar_2r_fk, planar_2r_jacobian
    from planning.cartesian import CartesianImage, joint_tangent
    from planning.paths import cubic_hermite_path
    from planning.verify import BoundaryConditions

    sa, sb = ik_planar_2r(A, l1, l2), ik_planar_2r(B, l1, l2)
    q_A = sa[min(elbow, len(sa) - 1)].as_array()
    q_B = sb[min(elbow, len(sb) - 1)].as_array()
    dq_A = joint_tangent(planar_2r_jacobian(q_A, l1, l2), dp_A)
    dq_B = joint_tangent(planar_2r_jacobian(q_B, l1, l2), dp_B)
    path = cubic_hermite_path(q_A, q_B, dq_A, dq_B)

    def fk(q):
        return planar_2r_fk(q, l1, l2)

    def jac(q):
        return planar_2r_jacobian(q, l1, l2)

    return SimpleNamespace(
        l1=l1, l2=l2, A=tuple(A), B=tuple(B), dp_A=tuple(dp_A), dp_B=tuple(dp_B),
        q_A=q_A, q_B=q_B, dq_A=dq_A, dq_B=dq_B, path=path, fk=fk, jacobian=jac,
        image=CartesianImage(path, fk, jac),
        boundary_conditions=lambda **kw: BoundaryConditions(
            tuple(q_A), tuple(q_B), True, tuple(dp_A), tuple(dp_B), fk, **kw))


@pytest.fixture(scope="session")
def exam_path_problem(exam_data):
    r"""Exercise 3: the 2R tangent problem (``path`` a PolynomialPath, ``q_A``, ``q_B``,
    ``dq_A``, ``dq_B``, ``fk``, ``jacobian``, ``image``, ``boundary_conditions()``)."""
    d = exam_data["problem"]["exercise3"]
    return tangent_path_problem(d["l1"], d["l2"], d["A"], d["B"], d["dp_A"], d["dp_B"])


@pytest.fixture(scope="session")
def make_tangent_problem(exam_data):
    r"""Factory: the exam's 2R arm with other end points or tangents (keywords)."""
    d = exam_data["problem"]["exercise3"]

    def make(A=None, B=None, dp_A=None, dp_B=None, elbow=0):
        return tangent_path_problem(d["l1"], d["l2"], d["A"] if A is None else A,
                                    d["B"] if B is None else B,
                                    d["dp_A"] if dp_A is None else dp_A,
                                    d["dp_B"] if dp_B is None else dp_B, elbow)
    return make


@pytest.fixture(scope="session")
def exam_tracker(exam_data):
    r"""Exercise 4: the Frenet tracker of the 3R arm on the helix (``.q0``, ``.t_end``
    attached)."""
    from kinematics.robots import spatial_3r
    from planning.tracking.curves import Helix
    from planning.tracking.frenet import ConstantSpeed, FrenetTracker

    d = exam_data["problem"]["exercise4"]
    helix = Helix(d["r"], d["h0"], d["h"], s_end=d["v"] * d["t_end"])
    tr = FrenetTracker.for_dh(helix, ConstantSpeed(d["v"]),
                              spatial_3r(d["d1"], d["a2"], d["a3"]), tuple(d["K"]))
    return SimpleNamespace(tracker=tr, q0=np.array(d["q0"]), t_end=d["t_end"])


#: Test files that share the session fixture ``exam_comparison`` (tests/studies/conftest.py):
#: with pytest-xdist they run on one worker, so that the comparison is computed once.
_SHARE_THE_COMPARISON = {"tests/studies/test_compare.py", "tests/studies/test_report_html.py"}


def pytest_collection_modifyitems(config, items):
    r"""``python -m pytest -n 2 --dist loadgroup`` (pytest-xdist) sends each test file
    whole to one worker (its module fixtures are computed once) and the files of
    :data:`_SHARE_THE_COMPARISON` to the same worker; without xdist the mark does nothing."""
    for item in items:
        path = item.nodeid.split("::", 1)[0]
        group = "exam-comparison" if path in _SHARE_THE_COMPARISON else path
        item.add_marker(pytest.mark.xdist_group(group))
