"""Base/tool frames, both D-H conventions and the ready-made arms, checked against an
independent textbook implementation (one 4x4 product per joint, no batching)."""

import casadi as ca
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from kinematics import DHJoint, DHTable, InvalidInputError, puma560, stanford, ur5
from kinematics.transforms import homogeneous, rot_x, rot_y, rot_z


def _tx(a):
    return homogeneous(np.eye(3), [a, 0, 0])


def _tz(d):
    return homogeneous(np.eye(3), [0, 0, d])


def _rx(a):
    return homogeneous(rot_x(a), np.zeros(3))


def _rz(a):
    return homogeneous(rot_z(a), np.zeros(3))


def textbook_fk(table: DHTable, q) -> np.ndarray:
    """Siciliano eq. (2.52) (standard) or Craig eq. (3.6) (modified), one joint at a time."""
    T = table.base.copy()
    for j, qi in zip(table.joints, q):
        th = j.theta + (qi if j.kind == "R" else 0.0)
        d = j.d + (qi if j.kind == "P" else 0.0)
        if table.convention == "standard":
            A = _rz(th) @ _tz(d) @ _tx(j.a) @ _rx(j.alpha)
        else:
            A = _rx(j.alpha) @ _tx(j.a) @ _rz(th) @ _tz(d)
        T = T @ A
    return T @ table.tool


def textbook_jacobian(table: DHTable, q, h=1e-6) -> np.ndarray:
    """Geometric Jacobian by central differences: v = dp/dq, S(w) = dR/dq R^T."""
    J = np.zeros((6, table.n))
    T0 = textbook_fk(table, q)
    for i in range(table.n):
        e = np.zeros(table.n)
        e[i] = h
        Tp, Tm = textbook_fk(table, q + e), textbook_fk(table, q - e)
        J[:3, i] = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
        W = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h) @ T0[:3, :3].T
        J[3:, i] = [W[2, 1], W[0, 2], W[1, 0]]
    return J


def _frame(a, t):
    return homogeneous(rot_z(a[0]) @ rot_y(a[1]) @ rot_x(a[2]), t)


angles = st.floats(-3.1, 3.1)
rows = st.lists(st.tuples(angles, st.floats(-1, 1), st.floats(-1, 1), angles,
                          st.sampled_from("RP")), min_size=1, max_size=6)


@settings(max_examples=40, deadline=None)
@given(rows=rows, conv=st.sampled_from(["standard", "modified"]), frames=st.booleans(),
       seed=st.integers(0, 10**6))
def test_fk_and_jacobian_against_textbook(rows, conv, frames, seed):
    rng = np.random.default_rng(seed)
    kw = {}
    if frames:
        kw = {"base": _frame(rng.uniform(-3, 3, 3), rng.uniform(-1, 1, 3)),
              "tool": _frame(rng.uniform(-3, 3, 3), rng.uniform(-1, 1, 3))}
    table = DHTable(tuple(DHJoint(alpha=a, a=b, d=c, theta=d, kind=k)
                          for a, b, c, d, k in rows), convention=conv, **kw)
    qs = rng.uniform(-2, 2, (3, table.n))
    T, J = table.fk(qs), table.geometric_jacobian(qs)
    T_sym, q_sym = table.fk_symbolic()
    f = ca.Function("T", [q_sym], [T_sym])
    for q, Ti, Ji in zip(qs, T, J):
        ref = textbook_fk(table, q)
        assert np.abs(Ti - ref).max() < 1e-13
        assert np.abs(np.array(f(q)) - ref).max() < 1e-13
        assert np.abs(Ji - textbook_jacobian(table, q)).max() < 1e-7
    assert np.allclose(table.position_jacobian_ad(qs), J[:, :3, :], atol=1e-12)


def test_ur5_zero_pose_from_the_published_table():
    # q = 0: x = a2 + a3, y = -(d4 + d6), z = d1 - d5 (UR's zero pose)
    p = ur5().position(np.zeros(6))
    assert np.allclose(p, [-0.425 - 0.39225, -(0.10915 + 0.0823), 0.089159 - 0.09465],
                       atol=1e-15)


def test_arms_from_robot_to_cartesian_path_in_a_few_lines():
    for robot in (ur5(), puma560(), stanford()):
        path = np.linspace(np.zeros(robot.n), np.full(robot.n, 0.5), 40)
        pts = robot.position(path)
        assert pts.shape == (40, 3)
        assert np.allclose(pts, [textbook_fk(robot, q)[:3, 3] for q in path], atol=1e-14)
    assert stanford().kinds == "RRPRRR" and puma560().kinds == "RRRRRR"


def test_tool_moves_the_point_not_the_joint_frames():
    tool = homogeneous(np.eye(3), [0, 0, 0.2])
    a, b = puma560(), puma560(tool=tool)
    q = np.array([0.1, -0.4, 0.3, 0.2, 0.5, -0.1])
    assert np.allclose(a.frames(q), b.frames(q))
    assert np.allclose(b.position(q), a.fk(q)[:3, 3] + 0.2 * a.fk(q)[:3, 2])
    assert a != b and a == puma560() and hash(a) == hash(puma560())


@pytest.mark.parametrize("kw,name", [
    ({"base": np.zeros((4, 4))}, "base"), ({"tool": np.eye(3)}, "tool"),
    ({"base": np.full((4, 4), np.nan)}, "base"), ({"convention": "craig"}, "convention")])
def test_bad_tables(kw, name):
    with pytest.raises(InvalidInputError, match=name):
        DHTable((DHJoint(alpha=0, a=1, d=0, theta=0),), **kw)
    with pytest.raises(InvalidInputError, match="joints"):
        DHTable(())
