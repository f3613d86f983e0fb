"""Outside oracle: roboticstoolbox-python's DHRobot (``fkine``, ``jacob0``).

Seeded random D-H tables in both conventions, with revolute and prismatic
joints and random base/tool frames, plus the toolbox's Puma 560, Stanford arm
and UR5 models.  Skipped when roboticstoolbox-python is not installed (it is in
the ``dev`` extra).
"""

import casadi as ca
import numpy as np
import pytest

from kinematics import DHJoint, DHTable, puma560, stanford, ur5
from kinematics.arms import UR5_D
from kinematics.transforms import homogeneous, rot_x, rot_y, rot_z

rtb = pytest.importorskip("roboticstoolbox")
SE3 = pytest.importorskip("spatialmath").SE3

#: Agreement required with the oracle: the two implementations round
#: differently, products of O(1) factors over <= 7 joints stay within 1e-13.
ORACLE_TOL = 1e-13


def _rtb_robot(table: DHTable):
    links = []
    for j in table.joints:
        if table.convention == "standard":
            L = rtb.RevoluteDH(d=j.d, a=j.a, alpha=j.alpha, offset=j.theta) if j.kind == "R" \
                else rtb.PrismaticDH(theta=j.theta, a=j.a, alpha=j.alpha, offset=j.d)
        else:
            L = rtb.RevoluteMDH(d=j.d, a=j.a, alpha=j.alpha, offset=j.theta) if j.kind == "R" \
                else rtb.PrismaticMDH(theta=j.theta, a=j.a, alpha=j.alpha, offset=j.d)
        links.append(L)
    return rtb.DHRobot(links, base=SE3(table.base.copy(), check=False),
                       tool=SE3(table.tool.copy(), check=False))


def _random_frame(rng):
    a = rng.uniform(-np.pi, np.pi, 3)
    return homogeneous(rot_z(a[0]) @ rot_y(a[1]) @ rot_x(a[2]), rng.uniform(-1, 1, 3))


def _random_table(seed: int, convention: str) -> DHTable:
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 8))
    joints = tuple(DHJoint(alpha=rng.uniform(-np.pi, np.pi), a=rng.uniform(-1, 1),
                           d=rng.uniform(-1, 1), theta=rng.uniform(-np.pi, np.pi),
                           kind=str(rng.choice(["R", "P"]))) for _ in range(n))
    base, tool = (_random_frame(rng), _random_frame(rng)) if seed % 2 else (None, None)
    return DHTable(joints, base=base, tool=tool, convention=convention)


def compare_with_oracle(table: DHTable, qs: np.ndarray) -> tuple[float, float, float]:
    """Max |difference| of FK, geometric Jacobian and symbolic FK vs the oracle."""
    robot = _rtb_robot(table)
    T_sym, q_sym = table.fk_symbolic()
    f = ca.Function("T", [q_sym], [T_sym])
    T, J = table.fk(qs), table.geometric_jacobian(qs)
    dT = dJ = dS = 0.0
    for q, Ti, Ji in zip(qs, T, J):
        ref_T = robot.fkine(q).A
        dT = max(dT, np.abs(Ti - ref_T).max())
        dJ = max(dJ, np.abs(Ji - robot.jacob0(q)).max())
        dS = max(dS, np.abs(np.array(f(q)) - ref_T).max())
    return dT, dJ, dS


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_random_tables_against_rtb(convention):
    worst = np.zeros(3)
    for seed in range(60):
        table = _random_table(seed, convention)
        qs = np.random.default_rng(1000 + seed).uniform(-2, 2, (4, table.n))
        worst = np.maximum(worst, compare_with_oracle(table, qs))
    assert worst.max() < ORACLE_TOL, worst


@pytest.mark.parametrize("ours,theirs", [
    (puma560, rtb.models.DH.Puma560), (stanford, rtb.models.DH.Stanford)])
def test_corke_models_against_rtb(ours, theirs):
    table, ref = ours(), theirs()
    qs = np.random.default_rng(7).uniform(-np.pi, np.pi, (30, 6))
    qs[:, 2] = np.where(table.revolute[2], qs[:, 2], np.abs(qs[:, 2]) / 4)
    T = table.fk(qs)
    for q, Ti in zip(qs, T):
        assert np.abs(Ti - ref.fkine(q).A).max() < ORACLE_TOL
    assert max(compare_with_oracle(table, qs[:5])) < ORACLE_TOL


def test_ur5_against_rtb_with_the_published_d1():
    ref = rtb.models.DH.UR5()
    # roboticstoolbox ships d1 = 0.089459; Universal Robots publishes 0.089159
    assert np.isclose(ref.links[0].d - UR5_D[0], 3e-4)
    ref.links[0].d = UR5_D[0]
    table = ur5()
    qs = np.random.default_rng(8).uniform(-np.pi, np.pi, (30, 6))
    for q, Ti, Ji in zip(qs, table.fk(qs), table.geometric_jacobian(qs)):
        assert np.abs(Ti - ref.fkine(q).A).max() < ORACLE_TOL
        assert np.abs(Ji - ref.jacob0(q)).max() < ORACLE_TOL


def test_arm_with_base_and_tool_along_a_path():
    base = homogeneous(rot_z(0.3), [0.1, -0.2, 0.5])
    tool = homogeneous(rot_x(0.2), [0.0, 0.0, 0.15])
    table = puma560(base=base, tool=tool)
    path = np.linspace(np.zeros(6), [0.5, -0.8, 1.0, 0.2, 0.4, -0.3], 25)
    ref = _rtb_robot(table)
    assert np.abs(table.position(path) - ref.fkine(path).t).max() < ORACLE_TOL
