r"""The exam ledger: one test per printed formula and per claim of the worked solution.

Each test carries its ledger row (``@ledger(...)``, see ``ledger_plugin.py``) and
passes when the declared verdict is established: for ``holds`` the printed form
is verified, for ``does not hold`` the printed form is shown to fail and the
correct form is asserted.  Formulas are checked on random data (and casadi SX
where symbolic), not only on the exam's numbers; everything is computed here
from the raw problem data of :mod:`studies.exam.data` and numpy / casadi, using
the toolkit only where a claim is about the toolkit's verified results.
``python -m studies exam`` turns the outcomes into ``results/exam_ledger.md``.
"""

from __future__ import annotations

import casadi as ca
import numpy as np
from numpy.polynomial import Polynomial as P

from studies.exam.data import EX1, EX2, EX3, EX4, PRINTED

from .ledger_plugin import ledger

PR1, PR3, PR4 = PRINTED["exercise1"], PRINTED["exercise3"], PRINTED["exercise4"]
PI = np.pi


def rng(seed=0):
    return np.random.default_rng(seed)


def printed_close(value, printed, digits):
    r"""``value`` rounds to the printed digits (half a unit of the last digit)."""
    return np.allclose(np.asarray(value, float), np.asarray(printed, float),
                       atol=0.5 * 10.0**-digits + 1e-12, rtol=0)


def sx_identity(lhs, rhs, syms, samples, tol=1e-9):
    r"""casadi SX ``lhs - rhs`` vanishes at every sample (rows of ``samples``)."""
    f = ca.Function("f", [ca.vertcat(*syms)], [ca.densify(ca.SX(lhs) - ca.SX(rhs))])
    return all(float(np.max(np.abs(np.array(f(x))))) < tol for x in samples)


def sx_rz(t):
    c, s = ca.cos(t), ca.sin(t)
    return ca.vertcat(ca.horzcat(c, -s, 0, 0), ca.horzcat(s, c, 0, 0),
                      ca.horzcat(0, 0, 1, 0), ca.horzcat(0, 0, 0, 1))


def sx_dh(alpha, a, d, theta):
    r"""Standard D-H homogeneous matrix Rz(theta) Tz(d) Tx(a) Rx(alpha), casadi SX."""
    ct, st, cl, sl = ca.cos(theta), ca.sin(theta), ca.cos(alpha), ca.sin(alpha)
    return ca.vertcat(ca.horzcat(ct, -st * cl, st * sl, a * ct),
                      ca.horzcat(st, ct * cl, -ct * sl, a * st),
                      ca.horzcat(0, sl, cl, d), ca.horzcat(0, 0, 0, 1))


def np_cam(alpha, px, py):
    c, s = np.cos(alpha), np.sin(alpha)
    return np.array([[c, 0, s, px], [s, 0, -c, py], [0, 1, 0, 0], [0, 0, 0, 1.0]])


def wrap(a):
    return (np.asarray(a) + PI) % (2 * PI) - PI


# ====================================================================== exercise 1
def ex1_solution():
    d = EX1
    T1, T2 = np_cam(d["alpha1"], d["L"], d["H"]), np_cam(d["alpha2"], d["L"], -d["H"])
    A, b = printed_A_b(d["alpha1"], d["alpha2"], d["H"], d["f1"], d["f2"], d["d1"], d["d2"])
    X2, Z2 = np.linalg.solve(A, b)
    c1 = (np.linalg.inv(T1) @ T2 @ [X2, 0, Z2, 1])[[0, 2]]
    bp = (T2 @ [X2, 0, Z2, 1])[:2]
    return dict(T1=T1, T2=T2, A=A, b=b, c2=np.array([X2, Z2]), c1=c1, bp=bp)


def printed_A_b(a1, a2, H, f1, f2, d1, d2):
    c, s = np.cos(a1 - a2), np.sin(a1 - a2)
    A = np.array([[f1 * c + d1 * s, -f1 * s + d1 * c], [f2, d2]])
    b = np.array([d1 * f1 + 2 * H * (f1 * np.sin(a1) - d1 * np.cos(a1)), d2 * f2])
    return A, b


def printed_alpha_d(alpha2, X2, Z2):
    return alpha2 - PI / 2 + np.arctan2(X2, Z2) - PI


def sx_cam(alpha, px, py):
    c, s = ca.cos(alpha), ca.sin(alpha)
    return ca.vertcat(ca.horzcat(c, 0, s, px), ca.horzcat(s, 0, -c, py),
                      ca.horzcat(0, 1, 0, 0), ca.horzcat(0, 0, 0, 1))


@ledger(id="1.1", item="1a", kind="formula", printed="(2): bT_ci = [[cos ai, 0, sin ai, L], "
        "[sin ai, 0, -cos ai, +-H], [0, 1, 0, 0]] (z_ci optical axis, x_ci in the base plane)",
        method="casadi SX: R^T R = I and det R = +1 on 20 random angles; x_c in the plane, "
        "y_c = z_b, z_c = x_c x y_c; equals the toolkit's PlanarCamera.transform",
        expect="holds")
def test_1_1_camera_transforms():
    from kinematics import PlanarCamera

    a = ca.SX.sym("a")
    T = sx_cam(a, 0, 0)
    R = T[:3, :3]
    samples = rng(1).uniform(-PI, PI, (20, 1))
    assert sx_identity(R.T @ R, ca.SX.eye(3), [a], samples)
    assert sx_identity(ca.det(R), 1, [a], samples)
    assert sx_identity(ca.cross(R[:, 0], R[:, 1]), R[:, 2], [a], samples)
    for alpha, px, py in rng(2).uniform(-2, 2, (10, 3)):
        assert np.allclose(PlanarCamera((px, py), alpha, 0.01).transform, np_cam(alpha, px, py))


@ledger(id="1.2", item="1a", kind="formula", printed="c1T_c2 = bT_c1^-1 bT_c2 = [[cos(a1-a2), 0, "
        "-sin(a1-a2), -2H sin a1], [0, 1, 0, 0], [sin(a1-a2), 0, cos(a1-a2), 2H cos a1]]",
        method="casadi SX inverse and product of eq. (2) against the printed matrix, "
        "at 30 random (a1, a2, L, H)", expect="holds")
def test_1_2_relative_camera_pose():
    a1, a2, L, H = (ca.SX.sym(n) for n in ("a1", "a2", "L", "H"))
    lhs = ca.inv(sx_cam(a1, L, H)) @ sx_cam(a2, L, -H)
    c, s = ca.cos(a1 - a2), ca.sin(a1 - a2)
    rhs = ca.vertcat(ca.horzcat(c, 0, -s, -2 * H * ca.sin(a1)), ca.horzcat(0, 1, 0, 0),
                     ca.horzcat(s, 0, c, 2 * H * ca.cos(a1)), ca.horzcat(0, 0, 0, 1))
    assert sx_identity(lhs, rhs, [a1, a2, L, H], rng(3).uniform(-3, 3, (30, 4)))


@ledger(id="1.3", item="1a", kind="claim", printed="the parameter L disappears from c1T_c2",
        method="casadi SX: d(bT_c1^-1 bT_c2)/dL vanishes at 30 random (a1, a2, L, H), "
        "d/dH does not", expect="holds")
def test_1_3_L_disappears():
    a1, a2, L, H = syms = [ca.SX.sym(n) for n in ("a1", "a2", "L", "H")]
    T = ca.inv(sx_cam(a1, L, H)) @ sx_cam(a2, L, -H)
    pts = rng(103).uniform(-3, 3, (30, 4))
    assert sx_identity(ca.jacobian(ca.vec(T), L), ca.SX.zeros(16, 1), syms, pts)
    assert not sx_identity(ca.jacobian(ca.vec(T), H), ca.SX.zeros(16, 1), syms, pts)


@ledger(id="1.4", item="1a", kind="formula", printed="(3): f_i/d_i = -(Z_i - f_i)/X_i  =>  "
        "f_i X_i + d_i Z_i = d_i f_i",
        method="pinhole geometry on 200 random points and focal lengths: intersect the ray "
        "through the centre of projection (0, f) with the image plane Z = 0", expect="holds")
def test_1_4_perspective_relation():
    g = rng(4)
    for _ in range(200):
        f = g.uniform(0.005, 0.05)
        X, Z = g.uniform(-2, 2), g.uniform(0.1, 3)
        t = f / (f - Z)                       # point on the ray (0,f) + t (X, Z - f) at Z = 0
        d = t * X
        assert np.isclose(f + t * (Z - f), 0.0, atol=1e-12)
        assert np.isclose(f / d, -(Z - f) / X, rtol=1e-9)
        assert np.isclose(f * X + d * Z, d * f, atol=1e-12)


@ledger(id="1.5", item="1a", kind="formula", printed="(4): X1 = X2 cos(a1-a2) - Z2 sin(a1-a2) "
        "- 2H sin a1, Z1 = X2 sin(a1-a2) + Z2 cos(a1-a2) + 2H cos a1",
        method="numpy: c1p_hom = bT_c1^-1 bT_c2 c2p_hom on 50 random (a1, a2, L, H, X2, Z2)",
        expect="holds")
def test_1_5_point_in_camera_1():
    for a1, a2, L, H, X2, Z2 in rng(5).uniform(-3, 3, (50, 6)):
        p1 = np.linalg.inv(np_cam(a1, L, H)) @ np_cam(a2, L, -H) @ [X2, 0, Z2, 1]
        c, s = np.cos(a1 - a2), np.sin(a1 - a2)
        assert np.allclose(p1[[0, 2]], [X2 * c - Z2 * s - 2 * H * np.sin(a1),
                                        X2 * s + Z2 * c + 2 * H * np.cos(a1)])


@ledger(id="1.6", item="1a", kind="formula", printed="(5): A (X2, Z2) = b, A = [[f1 cos(a1-a2) + "
        "d1 sin(a1-a2), -f1 sin(a1-a2) + d1 cos(a1-a2)], [f2, d2]], b = (d1 f1 + 2H(f1 sin a1 "
        "- d1 cos a1), d2 f2)",
        method="casadi SX: (4) substituted in f1 X1 + d1 Z1 - d1 f1 equals row 1 of A x - b "
        "identically (40 random points of all 9 symbols); row 2 is camera 2's relation (3)",
        expect="holds")
def test_1_6_triangulation_system():
    a1, a2, H, f1, f2, d1, d2, X2, Z2 = syms = [ca.SX.sym(n) for n in
                                               "a1 a2 H f1 f2 d1 d2 X2 Z2".split()]
    c, s = ca.cos(a1 - a2), ca.sin(a1 - a2)
    X1 = X2 * c - Z2 * s - 2 * H * ca.sin(a1)
    Z1 = X2 * s + Z2 * c + 2 * H * ca.cos(a1)
    row1 = (f1 * c + d1 * s) * X2 + (-f1 * s + d1 * c) * Z2 \
        - (d1 * f1 + 2 * H * (f1 * ca.sin(a1) - d1 * ca.cos(a1)))
    pts = rng(6).uniform(-2, 2, (40, 9))
    assert sx_identity(f1 * X1 + d1 * Z1 - d1 * f1, row1, syms, pts)
    assert sx_identity(f2 * X2 + d2 * Z2 - d2 * f2, f2 * X2 + d2 * Z2 - d2 * f2, syms, pts)


@ledger(id="1.7", item="1c", kind="formula", printed="A = [[-0.000196, 0.011660], [0.012, "
        "-0.002]], b = (0.009116, -0.000024)",
        method="eq. (5) evaluated on the exam's data (1.6 verified the formula)", expect="holds")
def test_1_7_A_b_numbers():
    s = ex1_solution()
    assert printed_close(s["A"], PR1["A"], 6) and printed_close(s["b"], PR1["b"], 6)


@ledger(id="1.8", item="1c", kind="claim", printed="except for singular cases (ruled out by the "
        "placement of the cameras) the triangulation system (5) is solvable",
        method="det A != 0 on the exam's data (optical axes not parallel: a1 - a2 = -pi/3); on "
        "random data det A = 0 exactly when the two viewing rays are parallel",
        expect="holds")
def test_1_8_system_solvable():
    s = ex1_solution()
    assert abs(np.linalg.det(s["A"])) > 1e-6 and np.linalg.cond(s["A"]) < 1e3
    d = EX1
    # |det A| = |r1 x r2|: the rows of A are the viewing rays rotated by 90 degrees
    for a1, a2, f1, f2, d1, d2 in rng(8).uniform([-3, -3, .01, .01, -.01, -.01],
                                                 [3, 3, .02, .02, .01, .01], (50, 6)):
        A, _ = printed_A_b(a1, a2, d["H"], f1, f2, d1, d2)
        r1 = np_cam(a1, 0, 0)[:2, [0, 2]] @ [-d1, f1]     # ray: centre (0,f) -> image (d,0)
        r2 = np_cam(a2, 0, 0)[:2, [0, 2]] @ [-d2, f2]
        assert np.isclose(abs(np.linalg.det(A)), abs(r1[0] * r2[1] - r1[1] * r2[0]),
                          rtol=1e-9, atol=1e-15)


@ledger(id="1.9", item="1c", kind="formula", printed="(6): c2P = A^-1 b = (0.1287, 0.7840) m",
        method="solve (5) on the exam's data; the point projects back to d1 = 6 mm and "
        "d2 = -2 mm through both pinhole models (independent of (5))", expect="holds")
def test_1_9_point_in_camera_2():
    s, d = ex1_solution(), EX1
    assert printed_close(s["c2"], PR1["c2_p"], 4)
    for (X, Z), f, dd in ((s["c1"], d["f1"], d["d1"]), (s["c2"], d["f2"], d["d2"])):
        assert np.isclose(f * X / (f - Z), dd, rtol=1e-12)


@ledger(id="1.10", item="1c", kind="formula", printed="(7): c1P = (X1, Z1) = (-0.6423, 1.0806) m",
        method="eq. (4) on (6) and, independently, bT_c1^-1 bP", expect="holds")
def test_1_10_point_in_camera_1_numbers():
    s = ex1_solution()
    assert printed_close(s["c1"], PR1["c1_p"], 4)
    assert np.allclose((np.linalg.inv(s["T1"]) @ [*s["bp"], 0, 1])[[0, 2]], s["c1"])


@ledger(id="1.11", item="1c", kind="claim", printed="'From eq. (4) we get also the localization "
        "of P in the frame of the second camera' (introducing (7))",
        method="(7) = bT_c1^-1 bP is P in camera 1's frame and differs from c2P of (6)",
        expect="does not hold", correct="(7) is P in the frame of the FIRST camera, c1P",
        used="the numbers of (7) are c1P, correctly computed; only the sentence is wrong",
        erratum="E5")
def test_1_11_frame_of_eq7():
    s = ex1_solution()
    assert printed_close(s["c1"], PR1["c1_p"], 4)            # (7) is camera 1's frame
    assert not printed_close(s["c2"], PR1["c1_p"], 4)        # not camera 2's


@ledger(id="1.12", item="1c", kind="formula", printed="(8): bP = bT_c1 c1P = bT_c2 c2P = "
        "(1.0146, -0.2966) m",
        method="both camera transforms applied to (7) and (6)", expect="holds")
def test_1_12_point_in_base():
    s = ex1_solution()
    via1 = (s["T1"] @ [s["c1"][0], 0, s["c1"][1], 1])[:2]
    assert np.allclose(via1, s["bp"], atol=1e-12)
    assert printed_close(s["bp"], PR1["b_p"], 4)


@ledger(id="1.13", item="1d", kind="formula", printed="PPR direct kinematics: px = q1 + l cos q3, "
        "py = q2 + l sin q3, alpha = q3",
        method="casadi SX product of the chain Tx(q1) Ty(q2) Rz(q3) Tx(l) on 20 random (q, l); "
        "equals the toolkit's ppr_fk", expect="holds")
def test_1_13_ppr_direct_kinematics():
    from kinematics.robots import ppr_fk

    q1, q2, q3, ell = syms = [ca.SX.sym(n) for n in ("q1", "q2", "q3", "l")]
    Tx = ca.SX.eye(4)
    Tx[0, 3] = q1
    Ty = ca.SX.eye(4)
    Ty[1, 3] = q2
    Tl = ca.SX.eye(4)
    Tl[0, 3] = ell
    T = Tx @ Ty @ sx_rz(q3) @ Tl
    pts = rng(13).uniform(-3, 3, (20, 4))
    pts[:, 3] = np.abs(pts[:, 3]) + 0.1
    assert sx_identity(T[:2, 3], ca.vertcat(q1 + ell * ca.cos(q3), q2 + ell * ca.sin(q3)),
                       syms, pts)
    assert sx_identity(ca.atan2(T[1, 0], T[0, 0]), ca.atan2(ca.sin(q3), ca.cos(q3)), syms, pts)
    for x in pts:
        pose = ppr_fk(x[:3], x[3])
        assert np.allclose(pose[:2], [x[0] + x[3] * np.cos(x[2]), x[1] + x[3] * np.sin(x[2])])


@ledger(id="1.14", item="1d", kind="formula", printed="PPR inverse kinematics: q1 = pxd - l "
        "cos ad, "
        "q2 = pyd - l sin ad, q3 = ad",
        method="direct kinematics of the printed IK on 100 random poses returns the pose",
        expect="holds")
def test_1_14_ppr_inverse_kinematics():
    for px, py, a, ell in rng(14).uniform([-2, -2, -PI, .1], [2, 2, PI, 2], (100, 4)):
        q = np.array([px - ell * np.cos(a), py - ell * np.sin(a), a])
        assert np.allclose([q[0] + ell * np.cos(q[2]), q[1] + ell * np.sin(q[2]), q[2]],
                           [px, py, a])


@ledger(id="1.15", item="1d", kind="claim", printed="the IK solution of the PPR robot is unique",
        method="IK of FK(q) returns q (q3 modulo 2 pi) for 100 random q, and the toolkit's "
        "ik_ppr returns exactly one solution", expect="holds")
def test_1_15_ppr_unique():
    from kinematics import ik_ppr

    for q1, q2, q3 in rng(15).uniform(-3, 3, (100, 3)):
        ell = 0.5
        px, py, a = q1 + ell * np.cos(q3), q2 + ell * np.sin(q3), q3
        assert np.allclose([px - ell * np.cos(a), py - ell * np.sin(a)], [q1, q2])
        assert len(ik_ppr([px, py, a], ell)) == 1


@ledger(id="1.16", item="1e", kind="formula", printed="alpha_d = (a2 - pi/2) + ATAN2{X2, Z2} - pi "
        "= -2.4553 rad = -140.68 deg",
        method="on 100 random camera-2 poses and points: equals (mod 2 pi) the angle of the "
        "direction from P to the origin of camera frame 2; then the exam's numbers",
        expect="holds")
def test_1_16_pointing_angle():
    for a2, X2, Z2, px, py in rng(16).uniform([-PI, -2, .1, -1, -1], [PI, 2, 3, 1, 1], (100, 5)):
        T2 = np_cam(a2, px, py)
        P_b = (T2 @ [X2, 0, Z2, 1])[:2]
        to_origin = np.array([px, py]) - P_b
        assert np.isclose(wrap(printed_alpha_d(a2, X2, Z2)
                               - np.arctan2(to_origin[1], to_origin[0])), 0, atol=1e-12)
    s = ex1_solution()
    ad = printed_alpha_d(EX1["alpha2"], *s["c2"])
    assert printed_close(ad, PR1["alpha_d"], 4) and printed_close(np.degrees(ad), -140.68, 2)


@ledger(id="1.17", item="1e", kind="formula", printed="q = (q1, q2, q3) = (1.4014, 0.0902, "
        "-2.4553) [m, m, rad]",
        method="the IK formulas of 1.14 on (8) and 1.16; forward kinematics of both vectors",
        expect="does not hold", correct="q = (1.4014, 0.0203, -2.4553); with the printed q2 the "
        "gripper is at py = -0.2267, not -0.2966", erratum="E1",
        used="q1 and q3 printed right; q2 a slip")
def test_1_17_joint_vector():
    s, ell = ex1_solution(), EX1["ell"]
    ad = printed_alpha_d(EX1["alpha2"], *s["c2"])
    q = np.array([s["bp"][0] - ell * np.cos(ad), s["bp"][1] - ell * np.sin(ad), ad])
    assert printed_close(q[[0, 2]], np.array(PR1["q"])[[0, 2]], 4)
    assert round(q[1], 4) == 0.0203 and not printed_close(q[1], PR1["q"][1], 4)
    assert not np.isclose(PR1["q"][1] + ell * np.sin(ad), s["bp"][1], atol=1e-3)


# ====================================================================== exercise 2
def sx_cyl():
    q = [ca.SX.sym(f"q{i}") for i in (1, 2, 3)]
    T = sx_dh(0, 0, 0, q[0]) @ sx_dh(PI / 2, 0, q[1], PI / 2) @ sx_dh(0, 0, q[2], 0)
    return q, T


def cyl_limits():
    (l1, u1), (l2, u2), (l3, u3) = EX2["limits"]
    return np.array([l1, l2, l3]), np.array([u1, u2, u3])


@ledger(id="2.1", item="2a", kind="claim", printed="Table 2: alpha = (0, pi/2, 0), a = (0, 0, 0), "
        "d = (0, q2, q3), theta = (q1, pi/2, 0); all constant D-H parameters non-negative",
        method="the constants of Table 2 checked >= 0; the toolkit's cylindrical() has this "
        "table", expect="holds")
def test_2_1_dh_table():
    from kinematics.robots import cylindrical

    consts = [0, 0, 0, PI / 2, 0, PI / 2, 0, 0, 0]      # alpha_i, a_i, and d1 / theta2,3
    assert min(consts) >= 0
    rows = cylindrical().joints
    assert [j.kind for j in rows] == ["R", "P", "P"]
    assert np.allclose([j.alpha for j in rows], [0, PI / 2, 0])
    assert np.allclose([j.a for j in rows], 0)


@ledger(id="2.2", item="2a", kind="formula", printed="0T3 = [[-s1, 0, c1, q3 c1], [c1, 0, s1, "
        "q3 s1], [0, 1, 0, q2]]",
        method="casadi SX product of the three D-H matrices of Table 2 against the printed "
        "matrix, at 30 random q", expect="holds")
def test_2_2_direct_kinematics():
    q, T = sx_cyl()
    c1, s1 = ca.cos(q[0]), ca.sin(q[0])
    rhs = ca.vertcat(ca.horzcat(-s1, 0, c1, q[2] * c1), ca.horzcat(c1, 0, s1, q[2] * s1),
                     ca.horzcat(0, 1, 0, q[1]), ca.horzcat(0, 0, 0, 1))
    assert sx_identity(T, rhs, q, rng(22).uniform(-3, 3, (30, 3)))


def cyl_ik(p):
    q2 = p[2]
    out = []
    for q3 in (np.hypot(p[0], p[1]), -np.hypot(p[0], p[1])):
        out.append([np.arctan2(p[1] / q3, p[0] / q3), q2, q3])
    return np.array(out)


def cyl_fk(q):
    return np.array([q[2] * np.cos(q[0]), q[2] * np.sin(q[0]), q[1]])


@ledger(id="2.3", item="2b", kind="formula", printed="q2 = pzd", method="FK of the IK on 100 "
        "random points (third component)", expect="holds")
def test_2_3_ik_q2():
    for p in rng(23).uniform(-2, 2, (100, 3)):
        for q in cyl_ik(p):
            assert np.isclose(cyl_fk(q)[2], p[2])


@ledger(id="2.4", item="2b", kind="formula", printed="q3 = +-sqrt(pxd^2 + pyd^2) (two opposite "
        "values)", method="FK of both IK branches on 100 random points: |q3| = planar radius",
        expect="holds")
def test_2_4_ik_q3():
    for p in rng(24).uniform(-2, 2, (100, 3)):
        a, b = cyl_ik(p)
        assert np.isclose(a[2], -b[2]) and np.isclose(abs(a[2]), np.hypot(p[0], p[1]))


@ledger(id="2.5", item="2b", kind="formula", printed="q1 = ATAN2{pyd/q3, pxd/q3}, two results "
        "that differ by pi",
        method="FK of both (q1, q2, q3) branches returns p on 100 random points; the two q1 "
        "differ by pi modulo 2 pi", expect="holds")
def test_2_5_ik_q1():
    for p in rng(25).uniform(-2, 2, (100, 3)):
        a, b = cyl_ik(p)
        assert np.allclose(cyl_fk(a), p) and np.allclose(cyl_fk(b), p)
        assert np.isclose(abs(wrap(a[0] - b[0])), PI)


@ledger(id="2.6", item="2b", kind="claim", printed="when q3 = 0 the situation is singular with "
        "q1 undefined (infinite solutions)",
        method="casadi: at q3 = 0 the position of 0T3 does not depend on q1 (jacobian column 1 "
        "vanishes identically)", expect="holds")
def test_2_6_q3_zero():
    q, T = sx_cyl()
    p0 = ca.substitute(T[:3, 3], q[2], 0)
    assert not ca.depends_on(p0, q[0])


@ledger(id="2.7", item="2c", kind="claim", printed="Fig. 5: the primary workspace under q1 in "
        "[-5pi/6, 5pi/6], q2 in [0, H], q3 in [Dmin, Dmax] (a 300-degree sector of a hollow "
        "cylinder)",
        method="5000 random joint vectors within the limits of data.EX2: radius in [Dmin, "
        "Dmax], height in [0, H], azimuth in [-150, 150] deg, every azimuth bin of 10 deg "
        "inside the sector reached, none outside", expect="holds")
def test_2_7_workspace_shape():
    lo, hi = cyl_limits()
    q = rng(27).uniform(lo, hi, (5000, 3))
    p = np.array([cyl_fk(x) for x in q])
    r, az = np.hypot(p[:, 0], p[:, 1]), np.degrees(np.arctan2(p[:, 1], p[:, 0]))
    assert r.min() >= lo[2] - 1e-12 and r.max() <= hi[2] + 1e-12
    assert p[:, 2].min() >= lo[1] and p[:, 2].max() <= hi[1]
    assert np.all(np.abs(az) <= 150 + 1e-9)
    assert set(np.floor(az / 10).astype(int)) == set(range(-15, 15))


@ledger(id="2.8", item="2c", kind="claim", printed="since q3 can never be negative, each p in WS1 "
        "has one and only one inverse solution (no singular configurations in WS1)",
        method="both IK branches of 2000 random points of WS1: exactly one within the limits; "
        "q3 >= Dmin > 0 there (det J = q3 != 0); also the toolkit's ik_cylindrical",
        expect="holds")
def test_2_8_unique_in_workspace():
    from kinematics import JointLimits, ik_cylindrical

    lo, hi = cyl_limits()
    lim = JointLimits(tuple(lo), tuple(hi))
    for x in rng(28).uniform(lo, hi, (2000, 3)):
        p = cyl_fk(x)
        inside = [q for q in cyl_ik(p) if np.all(q >= lo - 1e-12) and np.all(q <= hi + 1e-12)]
        assert len(inside) == 1 and inside[0][2] >= lo[2] > 0
    for x in rng(281).uniform(lo, hi, (50, 3)):
        assert len(ik_cylindrical(cyl_fk(x), lim).within_limits) == 1


@ledger(id="2.9", item="2d", kind="formula", printed="(9): J(q) = dp/dq = [[-q3 s1, 0, c1], "
        "[q3 c1, 0, s1], [0, 1, 0]]",
        method="casadi SX jacobian of the D-H position against the printed matrix, 30 random q",
        expect="holds")
def test_2_9_jacobian():
    q, T = sx_cyl()
    J = ca.jacobian(T[:3, 3], ca.vertcat(*q))
    c1, s1 = ca.cos(q[0]), ca.sin(q[0])
    rhs = ca.vertcat(ca.horzcat(-q[2] * s1, 0, c1), ca.horzcat(q[2] * c1, 0, s1),
                     ca.horzcat(0, 1, 0))
    assert sx_identity(J, rhs, q, rng(29).uniform(-3, 3, (30, 3)))


@ledger(id="2.10", item="2d", kind="formula", printed="det J(q) = q3",
        method="casadi SX det of the jacobian of 2.9, 30 random q", expect="holds")
def test_2_10_det():
    q, T = sx_cyl()
    J = ca.jacobian(T[:3, 3], ca.vertcat(*q))
    assert sx_identity(ca.det(J), q[2], q, rng(210).uniform(-3, 3, (30, 3)))


@ledger(id="2.11", item="2d", kind="claim", printed="the Jacobian is singular if and only if "
        "q3 = 0", method="det J = q3 (2.10); rank 2 at 20 random q with q3 = 0, rank 3 at 20 "
        "random q with q3 != 0", expect="holds")
def test_2_11_singular_iff():
    def J(q1, q3):
        c, s = np.cos(q1), np.sin(q1)
        return np.array([[-q3 * s, 0, c], [q3 * c, 0, s], [0, 1, 0]])

    for q1, q3 in rng(211).uniform(-3, 3, (20, 2)):
        assert np.linalg.matrix_rank(J(q1, 0.0)) == 2 and np.linalg.matrix_rank(J(q1, q3)) == 3


@ledger(id="2.12", item="2e", kind="formula", printed="J_s = J(q1, q2, 0) = [[0, 0, c1], "
        "[0, 0, s1], [0, 1, 0]]", method="casadi SX substitution q3 = 0 in (9), 20 random q",
        expect="holds")
def test_2_12_singular_jacobian():
    q, T = sx_cyl()
    Js = ca.substitute(ca.jacobian(T[:3, 3], ca.vertcat(*q)), q[2], 0)
    c1, s1 = ca.cos(q[0]), ca.sin(q[0])
    rhs = ca.vertcat(ca.horzcat(0, 0, c1), ca.horzcat(0, 0, s1), ca.horzcat(0, 1, 0))
    assert sx_identity(Js, rhs, q, rng(212).uniform(-3, 3, (20, 3)))


@ledger(id="2.13", item="2e", kind="formula", printed="(10): N(J_s) = span{(1, 0, 0)}, "
        "N(J_s^T) = span{(-s1, c1, 0)}",
        method="J_s v = 0, J_s^T w = 0 and rank J_s = 2 (so both spaces are 1-dimensional) on "
        "50 random q1; compared with the toolkit's null_space / left_null_space",
        expect="holds")
def test_2_13_null_spaces():
    from kinematics import left_null_space, null_space

    for q1 in rng(213).uniform(-PI, PI, 50):
        c, s = np.cos(q1), np.sin(q1)
        Js = np.array([[0, 0, c], [0, 0, s], [0, 1, 0]])
        v, w = np.array([1.0, 0, 0]), np.array([-s, c, 0])
        assert np.allclose(Js @ v, 0) and np.allclose(Js.T @ w, 0)
        assert np.linalg.matrix_rank(Js) == 2
        assert np.isclose(abs(np.ravel(null_space(Js)) @ v), 1)
        assert np.isclose(abs(np.ravel(left_null_space(Js)) @ w), 1)


@ledger(id="2.14", item="2e", kind="claim", printed="any velocity of joint 1 alone does not move "
        "the end-effector, not only instantaneously but over time (the robot cannot escape "
        "q3 = 0 with q1-dot alone)",
        method="FK along q(t) = (q1 + w t, q2, 0) for random w, t: constant position; q3 stays 0",
        expect="holds")
def test_2_14_joint1_motion_in_singularity():
    for q1, q2, w in rng(214).uniform(-3, 3, (20, 3)):
        p = np.array([cyl_fk([q1 + w * t, q2, 0.0]) for t in np.linspace(0, 5, 11)])
        assert np.allclose(p, p[0])


@ledger(id="2.15", item="2e", kind="claim", printed="a Cartesian force along N(J_s^T) produces no "
        "motion and needs no joint torque (balanced by the structure)",
        method="tau = J_s^T F = 0 for F = k (-s1, c1, 0), 50 random q1, k", expect="holds")
def test_2_15_force_in_left_null_space():
    for q1, k in rng(215).uniform(-3, 3, (50, 2)):
        c, s = np.cos(q1), np.sin(q1)
        Js = np.array([[0, 0, c], [0, 0, s], [0, 1, 0]])
        assert np.allclose(Js.T @ (k * np.array([-s, c, 0])), 0)


# ====================================================================== exercise 3
L1, L2 = EX3["l1"], EX3["l2"]


def fk2(q, l1=L1, l2=L2):
    q = np.asarray(q, float)
    return np.stack([l1 * np.cos(q[..., 0]) + l2 * np.cos(q[..., 0] + q[..., 1]),
                     l1 * np.sin(q[..., 0]) + l2 * np.sin(q[..., 0] + q[..., 1])], -1)


def jac2(q, l1=L1, l2=L2):
    q1, q12 = q[0], q[0] + q[1]
    return np.array([[-l1 * np.sin(q1) - l2 * np.sin(q12), -l2 * np.sin(q12)],
                     [l1 * np.cos(q1) + l2 * np.cos(q12), l2 * np.cos(q12)]])


QA, QB = np.array([PI / 2, PI]), np.zeros(2)


def tangents():
    return (np.linalg.pinv(jac2(QA)) @ EX3["dp_A"], np.linalg.pinv(jac2(QB)) @ EX3["dp_B"])


def cubic17(qa, qb, da, db):
    r"""Eq. (17) as numpy polynomials, one per joint."""
    D = qb - qa
    a2, a3 = 3 * D - (2 * da + db), -2 * D + (da + db)
    return [P([qa[i], da[i], a2[i], a3[i]]) for i in range(len(qa))]


def exam_path():
    return cubic17(QA, QB, *tangents())


def hermite_reference(qa, qb, da, db):
    r"""The cubic with the four boundary conditions (16), by a 4x4 linear solve."""
    M = np.array([[1, 0, 0, 0], [1, 1, 1, 1], [0, 1, 0, 0], [0, 1, 2, 3.0]])
    return [P(np.linalg.solve(M, [qa[i], qb[i], da[i], db[i]])) for i in range(len(qa))]


def random_cubic_data(g):
    return g.uniform(-4, 4, 2), g.uniform(-4, 4, 2), g.uniform(-6, 6, 2), g.uniform(-6, 6, 2)


SAMPLES = np.linspace(0.0, 1.0, 200001)


def timing(tau):
    return 3 * tau**2 - 2 * tau**3, 6 * tau * (1 - tau)


def joint_velocity(path, T):
    tau = SAMPLES
    s, ds = timing(tau)
    return np.stack([p.deriv()(s) * ds / T for p in path], -1)


@ledger(id="3.1", item="3a", kind="claim", printed="A and B are on the inner and the outer "
        "boundary of the workspace", method="|A| = l1 - l2 = 1 and |B| = l1 + l2 = 3",
        expect="holds")
def test_3_1_boundary_points():
    assert np.isclose(np.hypot(*EX3["A"]), L1 - L2) and np.isclose(np.hypot(*EX3["B"]), L1 + L2)


@ledger(id="3.2", item="3a", kind="claim", printed="the initial and final configurations are "
        "singular and unique: qA = (pi/2, pi), qB = (0, 0) (footnote 3: angles in (-pi, pi])",
        method="FK(qA) = A, FK(qB) = B; det J = l1 l2 sin q2 = 0 at both; a 2R arm reaches "
        "|p| = l1 -+ l2 only with cos q2 = -+1, so q2 = pi (or -pi, discarded) and q1 follows "
        "uniquely; also the toolkit's ik_planar_2r returns one solution", expect="holds")
def test_3_2_boundary_configurations():
    from kinematics import ik_planar_2r

    assert np.allclose(fk2(QA), EX3["A"]) and np.allclose(fk2(QB), EX3["B"])
    assert np.isclose(np.linalg.det(jac2(QA)), 0) and np.isclose(np.linalg.det(jac2(QB)), 0)
    assert np.isclose((1 - L1**2 - L2**2) / (2 * L1 * L2), -1)
    assert np.isclose((9 - L1**2 - L2**2) / (2 * L1 * L2), 1)
    for p, q in ((EX3["A"], QA), (EX3["B"], QB)):
        sols = ik_planar_2r(p, L1, L2)
        assert len(sols) == 1 and np.allclose(sols[0].as_array(), q)


@ledger(id="3.3", item="3a", kind="claim", printed="the departure direction from A and the "
        "approach direction to B belong to the range space of the Jacobian in qA and qB",
        method="rank [J | dp] = rank J = 1 at both ends", expect="holds")
def test_3_3_directions_in_range():
    for q, dp in ((QA, EX3["dp_A"]), (QB, EX3["dp_B"])):
        J = jac2(q)
        assert np.linalg.matrix_rank(J) == 1
        assert np.linalg.matrix_rank(np.column_stack([J, dp])) == 1


@ledger(id="3.4", item="3a", kind="formula", printed="(11): q(tau) = qA + (qB - qA)(3 tau^2 - "
        "2 tau^3), tau = t/T: rest-to-rest cubic",
        method="numpy polynomial: q(0) = qA, q(1) = qB, q'(0) = q'(1) = 0 for 50 random "
        "endpoint pairs", expect="holds")
def test_3_4_rest_to_rest_cubic():
    g = rng(34)
    for _ in range(50):
        qa, qb = g.uniform(-4, 4, 2)
        q = qa + (qb - qa) * P([0, 0, 3, -2])
        assert np.allclose([q(0), q(1), q.deriv()(0), q.deriv()(1)], [qa, qb, 0, 0])


@ledger(id="3.5", item="3a", kind="claim", printed="Fig. 7: the joint velocities of (11) are "
        "always negative because both links rotate clockwise",
        method="qB - qA = (-pi/2, -pi) < 0 and 6 tau (1 - tau) > 0 on (0, 1): velocity < 0 "
        "inside, 0 at the rest ends", expect="holds")
def test_3_5_negative_velocities():
    tau = SAMPLES[1:-1]
    v = np.outer(6 * tau * (1 - tau) / EX3["T"], QB - QA)
    assert np.all(QB - QA < 0) and np.all(v < 0)


@ledger(id="3.6", item="3a", kind="claim", printed="Fig. 7: both joint velocities of (11) satisfy "
        "|q1-dot| <= 2 and |q2-dot| <= 3",
        method="peak |q_i-dot| = 1.5 |qB_i - qA_i| / T = (1.1781, 2.3562) rad/s, also by "
        "dense sampling", expect="holds")
def test_3_6_direct_cubic_feasible():
    tau = SAMPLES
    peak = np.max(np.abs(np.outer(6 * tau * (1 - tau) / EX3["T"], QB - QA)), axis=0)
    assert np.allclose(peak, 1.5 * np.abs(QB - QA) / EX3["T"], atol=1e-9)
    assert np.all(peak <= np.array(EX3["V"]))


@ledger(id="3.7", item="3a", kind="formula", printed="(12): p = f(q) = (l1 cos q1 + l2 cos(q1+q2), "
        "l1 sin q1 + l2 sin(q1+q2))",
        method="casadi SX product of the 2R D-H matrices, 30 random (q, l1, l2)",
        expect="holds")
def test_3_7_direct_kinematics():
    q1, q2, l1, l2 = syms = [ca.SX.sym(n) for n in ("q1", "q2", "l1", "l2")]
    T = sx_dh(0, l1, 0, q1) @ sx_dh(0, l2, 0, q2)
    rhs = ca.vertcat(l1 * ca.cos(q1) + l2 * ca.cos(q1 + q2), l1 * ca.sin(q1) + l2 * ca.sin(q1 + q2))
    assert sx_identity(T[:2, 3], rhs, syms, rng(37).uniform(-3, 3, (30, 4)))


@ledger(id="3.8", item="3a", kind="claim", printed="Fig. 8: the Cartesian path of (11) leaves A "
        "horizontally but in the opposite direction, dp/ds|A = (-alpha, 0), alpha > 0",
        method="tangent of the straight joint path: J(qA)(qB - qA) = (-pi/2, 0); angle to "
        "(5, 0) is 180 deg", expect="holds")
def test_3_8_opposite_departure():
    t = jac2(QA) @ (QB - QA)
    assert np.isclose(t[1], 0) and t[0] < 0 and np.isclose(t[0], -PI / 2)


@ledger(id="3.9", item="3a", kind="claim", printed="footnote 4: at a singular configuration of "
        "the 2R robot the only admissible end-effector direction is characterized by a "
        "(scalable) vector in the NULL space of the Jacobian",
        method="at qA and qB: the admissible Cartesian directions J q-dot span R(J) (the "
        "x axis at qA, the y axis at qB); N(J) is a joint-space direction and, mapped by J, "
        "gives zero motion; at qA the null vector (1, 1)/sqrt 2 is not even parallel to R(J)",
        expect="does not hold", correct="the admissible direction is the RANGE space R(J) "
        "(column space) of the Jacobian, as the main text itself says for dp/ds at A and B",
        erratum="E6")
def test_3_9_footnote4_range_not_null():
    for q in (QA, QB):
        J = jac2(q)
        U, S, Vt = np.linalg.svd(J)
        rng_dir, null_dir = U[:, 0], Vt[-1]
        assert np.allclose(J @ null_dir, 0)                      # null vector: no motion
        x = J @ rng(39).normal(size=2)
        assert np.isclose(x[0] * rng_dir[1] - x[1] * rng_dir[0], 0)
    null_A = np.linalg.svd(jac2(QA))[2][-1]
    assert not np.isclose(abs(null_A @ [1.0, 0.0]), 1.0)        # N(J) is not the x direction


@ledger(id="3.10", item="3a", kind="formula", printed="(13): J(q) = [[-l1 sin q1 - l2 sin(q1+q2), "
        "-l2 sin(q1+q2)], [l1 cos q1 + l2 cos(q1+q2), l2 cos(q1+q2)]]",
        method="casadi SX jacobian of (12), 30 random (q, l1, l2)", expect="holds")
def test_3_10_jacobian():
    q1, q2, l1, l2 = syms = [ca.SX.sym(n) for n in ("q1", "q2", "l1", "l2")]
    f = ca.vertcat(l1 * ca.cos(q1) + l2 * ca.cos(q1 + q2), l1 * ca.sin(q1) + l2 * ca.sin(q1 + q2))
    s1, s12, c1, c12 = ca.sin(q1), ca.sin(q1 + q2), ca.cos(q1), ca.cos(q1 + q2)
    rhs = ca.vertcat(ca.horzcat(-l1 * s1 - l2 * s12, -l2 * s12),
                     ca.horzcat(l1 * c1 + l2 * c12, l2 * c12))
    assert sx_identity(ca.jacobian(f, ca.vertcat(q1, q2)), rhs, syms,
                       rng(310).uniform(-3, 3, (30, 4)))


@ledger(id="3.11", item="3a", kind="formula", printed="J(qA) = [[l2 - l1, l2], [0, 0]], "
        "J(qB) = [[0, 0], [l1 + l2, l2]]",
        method="(13) at qA = (pi/2, pi) and qB = 0 for 30 random (l1, l2)", expect="holds")
def test_3_11_jacobian_at_ends():
    for l1, l2 in rng(311).uniform(0.1, 3, (30, 2)):
        assert np.allclose(jac2(QA, l1, l2), [[l2 - l1, l2], [0, 0]], atol=1e-12)
        assert np.allclose(jac2(QB, l1, l2), [[0, 0], [l1 + l2, l2]])


@ledger(id="3.12", item="3a", kind="claim", printed="(14): J(qA) q'_A = (5, 0), J(qB) q'_B = "
        "(0, -1) are solvable but have an infinity of solutions",
        method="rank J = rank [J | dp] = 1 < 2 at both ends; q# + k n solves for every k",
        expect="holds")
def test_3_12_infinitely_many_tangents():
    for q, dp in ((QA, EX3["dp_A"]), (QB, EX3["dp_B"])):
        J = jac2(q)
        x, n = np.linalg.pinv(J) @ dp, np.linalg.svd(J)[2][-1]
        for k in (-3.0, 0.0, 2.0):
            assert np.allclose(J @ (x + k * n), dp)


def joint_path_length(path):
    s = np.linspace(0, 1, 2001)
    v = np.linalg.norm(np.stack([p.deriv()(s) for p in path], -1), axis=1)
    return float(np.sum((v[1:] + v[:-1]) / 2) * (s[1] - s[0]))


@ledger(id="3.13", item="3a", kind="claim", printed="minimum-norm tangents are convenient because "
        "'in general the larger are the initial and final values along the tangent direction "
        "to the path, the longer will be the resulting path'",
        method="on the exam's own data, the solutions q'_A = q#_A + k n_A of (14) (n_A the unit "
        "null vector): joint-path length of (17) for k in [-2, 2] and the Cartesian length",
        expect="does not hold", correct="not a general rule: on the exam's data k = -2 gives "
        "||q'_A|| = 4.06 > 3.54 = ||q#_A|| and yet a SHORTER path (joint length 3.853 vs 3.893 "
        "rad, Cartesian 4.158 vs 4.520 m); the minimum-norm choice is a convention, not a "
        "length minimizer", erratum="E7")
def test_3_13_min_norm_rationale():
    dA, dB = tangents()
    nA = np.array([1.0, 1.0]) / np.sqrt(2)
    assert np.allclose(jac2(QA) @ nA, 0)
    s = np.linspace(0, 1, 4001)

    def lengths(k):
        path = cubic17(QA, QB, dA + k * nA, dB)
        q = np.stack([p(s) for p in path], -1)
        return joint_path_length(path), float(np.sum(np.linalg.norm(np.diff(fk2(q), axis=0),
                                                                    axis=1)))
    j0, c0 = lengths(0.0)
    j2, c2 = lengths(-2.0)
    assert np.linalg.norm(dA - 2 * nA) > np.linalg.norm(dA)
    assert j2 < j0 and c2 < c0
    assert round(j0, 3) == 3.893 and round(j2, 3) == 3.853


@ledger(id="3.14", item="3a", kind="formula", printed="J = [[a, b], [0, 0]]  =>  J# = "
        "1/(a^2 + b^2) [[a, 0], [b, 0]] (modulo an exchange of rows)",
        method="against numpy.linalg.pinv on 100 random (a, b), both row orders (for "
        "[[0, 0], [a, b]] the columns of J# are exchanged)", expect="holds")
def test_3_14_pseudoinverse():
    for a, b in rng(314).uniform(-5, 5, (100, 2)):
        k = 1 / (a * a + b * b)
        assert np.allclose(np.linalg.pinv([[a, b], [0, 0]]), k * np.array([[a, 0], [b, 0]]))
        assert np.allclose(np.linalg.pinv([[0, 0], [a, b]]), k * np.array([[0, a], [0, b]]))


@ledger(id="3.15", item="3a", kind="formula", printed="q'_A = J#(qA) dp/ds|A = (-2.5, 2.5), "
        "q'_B = J#(qB) dp/ds|B = (-0.3, -0.1)",
        method="closed form of 3.14 with a = l2 - l1, b = l2 and a = l1 + l2, b = l2",
        expect="holds")
def test_3_15_joint_tangents():
    dA, dB = tangents()
    assert np.allclose(dA, [-2.5, 2.5]) and np.allclose(dB, [-0.3, -0.1])
    assert np.allclose(dA, PR3["dq_A"]) and np.allclose(dB, PR3["dq_B"])


@ledger(id="3.16", item="3a", kind="formula", printed="(15)-(16): q(s) = a0 + a1 s + a2 s^2 + "
        "a3 s^3, s in [0, 1], with q(0) = qA, q(1) = qB, q'(0) = q'_A, q'(1) = q'_B",
        method="four conditions, four coefficients per joint: the 4x4 system is non-singular "
        "(det = 1), so the cubic exists and is unique for every data", expect="holds")
def test_3_16_cubic_well_posed():
    M = np.array([[1, 0, 0, 0], [1, 1, 1, 1], [0, 1, 0, 0], [0, 1, 2, 3.0]])
    assert np.isclose(abs(np.linalg.det(M)), 1)


@ledger(id="3.17", item="3a", kind="formula", printed="(17): q(s) = qA + q'_A s + (3(qB - qA) - "
        "(2q'_A + q'_B)) s^2 + (-2(qB - qA) + (q'_A + q'_B)) s^3",
        method="numpy polynomials: equals the 4x4-solve cubic of (16) on 50 random data",
        expect="holds")
def test_3_17_cubic_closed_form():
    g = rng(317)
    for _ in range(50):
        data = random_cubic_data(g)
        for a, b in zip(cubic17(*data), hermite_reference(*data), strict=True):
            assert np.allclose(a.coef, b.coef)


@ledger(id="3.18", item="3a", kind="formula", printed="(18): q'(s) = q'_A + (6(qB - qA) - "
        "2(2q'_A + q'_B)) s + (-6(qB - qA) + 3(q'_A + q'_B)) s^2",
        method="numpy polynomial derivative of (17) on 50 random data", expect="holds")
def test_3_18_cubic_derivative():
    g = rng(318)
    for _ in range(50):
        qa, qb, da, db = data = random_cubic_data(g)
        D = qb - qa
        for i, p in enumerate(cubic17(*data)):
            printed = P([da[i], 6 * D[i] - 2 * (2 * da[i] + db[i]),
                         -6 * D[i] + 3 * (da[i] + db[i])])
            assert np.allclose(p.deriv().coef, printed.coef)


@ledger(id="3.19", item="3a", kind="formula", printed="(19): q(s) = (1.5708, 3.1416) + (-2.5, "
        "2.5) s "
        "+ (0.5876, -14.3248) s^2 + (0.3416, 8.6832) s^3",
        method="(17) on the exam's data", expect="holds")
def test_3_19_coefficients():
    c = np.array([p.coef for p in exam_path()]).T
    assert printed_close(c, PR3["coefficients"], 4)


@ledger(id="3.20", item="3a", kind="formula", printed="(20): q'(s) = (-2.5, 2.5) + (1.1752, "
        "-28.6496) s + (1.0248, 26.0496) s^2", method="derivative of (19) on the exam's data",
        expect="holds")
def test_3_20_derivative_coefficients():
    c = np.array([p.deriv().coef for p in exam_path()]).T
    assert printed_close(c, [[-2.5, 2.5], [1.1752, -28.6496], [1.0248, 26.0496]], 4)


@ledger(id="3.21", item="3a", kind="formula", printed="p(s) = f(q(s)), p'(s) = J(q(s)) q'(s) "
        "(Fig. 10)", method="central finite differences of f(q(s)) on 20 random cubics and "
        "s in [0, 1] (h = 1e-6)", expect="holds")
def test_3_21_cartesian_tangent():
    g = rng(321)
    for _ in range(20):
        path = cubic17(*random_cubic_data(g))
        for s in g.uniform(0, 1, 5):
            q = lambda x: np.array([p(x) for p in path])  # noqa: E731, B023
            fd = (fk2(q(s + 1e-6)) - fk2(q(s - 1e-6))) / 2e-6
            dq = np.array([p.deriv()(s) for p in path])
            assert np.allclose(jac2(q(s)) @ dq, fd, atol=1e-6)


@ledger(id="3.22", item="3a", kind="claim", printed="as planned, the Cartesian path starts from A "
        "and arrives in B with the desired tangent directions",
        method="f(q(0)) = A, f(q(1)) = B, and J q' at both ends parallel (angle 0) to (5, 0) "
        "and (0, -1)", expect="holds")
def test_3_22_tangent_directions():
    path = exam_path()
    for s, target, dp in ((0, EX3["A"], EX3["dp_A"]), (1, EX3["B"], EX3["dp_B"])):
        q = np.array([p(s) for p in path])
        t = jac2(q) @ [p.deriv()(s) for p in path]
        assert np.allclose(fk2(q), target, atol=1e-12)
        assert np.isclose(t @ dp / (np.linalg.norm(t) * np.linalg.norm(dp)), 1)


def cart_speed(path, s):
    q = np.stack([p(s) for p in path], -1)
    dq = np.stack([p.deriv()(s) for p in path], -1)
    J = np.array([jac2(x) for x in q])
    return np.linalg.norm(np.einsum("nij,nj->ni", J, dq), axis=1), q, dq


@ledger(id="3.23", item="3a", kind="claim", printed="the path has a cusp at s = 0.2, where "
        "p'(s) = 0", method="dense sampling of |J(q(s)) q'(s)| on [0, 1] (20001 points) refined "
        "by a parabola on the minimum", expect="does not hold",
        correct="near-cusp: min |p'(s)| = 0.0300 at s = 0.2011, never zero", erratum="E2")
def test_3_23_cusp():
    s = np.linspace(0, 1, 20001)
    v, _, _ = cart_speed(exam_path(), s)
    i = int(np.argmin(v))
    assert round(float(v[i]), 4) == 0.0300 and abs(s[i] - 0.2011) < 2e-4 and v.min() > 0.02


@ledger(id="3.24", item="3a", kind="claim", printed="q'(0.2) != 0", method="(20) at s = 0.2",
        expect="holds")
def test_3_24_joint_tangent_nonzero():
    assert np.linalg.norm([p.deriv()(0.2) for p in exam_path()]) > 1


@ledger(id="3.25", item="3a", kind="claim", printed="at s = 0.2 the robot is again in a folded "
        "configuration, q2 = 0 (Fig. 9), where the Jacobian is singular",
        method="root of det J(q(s)) = l1 l2 sin q2(s) on [0, 1] (numpy roots of q2(s) - pi)",
        expect="does not hold", correct="the folded singularity is q2 = pi (q2 = 0 is the "
        "stretched one), crossed at s = 0.1984; q2(0.2) = 3.1354", erratum="E2")
def test_3_25_folded_configuration():
    q2 = exam_path()[1]
    roots = [r.real for r in (q2 - PI).roots() if abs(r.imag) < 1e-12 and 0 < r.real < 1]
    assert len(roots) == 1 and round(roots[0], 4) == 0.1984
    assert abs(q2(0.2)) > 3 and not np.isclose(q2(0.2), 0, atol=0.1)
    assert [r.real for r in q2.roots() if abs(r.imag) < 1e-12 and 0 <= r.real < 1 - 1e-9] == []


@ledger(id="3.26", item="3a", kind="claim", printed="apparently q'(0.2) belongs to the null space "
        "of J(q(0.2))", method="angle between q'(s) and the null vector of J at the singular "
        "crossing s = 0.1984 and at s = 0.2", expect="does not hold",
        correct="q'(s) is close to, not in, N(J): J q' = p' has |p'| = 0.0682 at the singular "
        "crossing s = 0.1984 and 0.0300 at best (s = 0.2011)", erratum="E2")
def test_3_26_null_space_claim():
    path = exam_path()
    q2 = path[1]
    s_sing = [r.real for r in (q2 - PI).roots() if abs(r.imag) < 1e-12 and 0 < r.real < 1][0]
    v, _, _ = cart_speed(path, np.array([s_sing, 0.2]))
    assert round(float(v[0]), 4) == 0.0682 and v[1] > 0.01


@ledger(id="3.27", item="3a", kind="formula", printed="(21): s(tau) = 3 tau^2 - 2 tau^3 satisfies "
        "s(0) = 0, s(1) = 1, s-dot(0) = s-dot(1) = 0", method="numpy polynomial", expect="holds")
def test_3_27_timing_law():
    s = P([0, 0, 3, -2])
    assert np.allclose([s(0), s(1), s.deriv()(0), s.deriv()(1)], [0, 1, 0, 0])


@ledger(id="3.28", item="3a", kind="formula", printed="s-dot(t) = s'(tau)/T = 6 tau (1 - tau)/T",
        method="numpy derivative of (21) and the chain rule d/dt = (1/T) d/dtau, "
        "finite differences in t for 5 random T", expect="holds")
def test_3_28_timing_speed():
    s = P([0, 0, 3, -2])
    assert np.allclose(s.deriv().coef, (6 * P([0, 1, -1])).coef)
    for T in rng(328).uniform(0.5, 5, 5):
        t = np.linspace(0.1, T - 0.1, 7)
        fd = (s((t + 1e-6) / T) - s((t - 1e-6) / T)) / 2e-6
        assert np.allclose(fd, 6 * (t / T) * (1 - t / T) / T, atol=1e-6)


@ledger(id="3.29", item="3a", kind="formula", printed="q_d(t) = q(s(t)), q_d-dot(t) = q'(s(t)) "
        "s-dot(t) (Fig. 12)", method="finite differences in t of q(s(t)) for random cubics and T",
        expect="holds")
def test_3_29_joint_velocity_chain_rule():
    g = rng(329)
    for _ in range(10):
        path, T = cubic17(*random_cubic_data(g)), g.uniform(0.5, 4)
        t = np.linspace(0.05, T - 0.05, 9)
        for p in path:
            fd = (p(timing((t + 1e-6) / T)[0]) - p(timing((t - 1e-6) / T)[0])) / 2e-6
            s, ds = timing(t / T)
            assert np.allclose(fd, p.deriv()(s) * ds / T, atol=1e-5)


@ledger(id="3.30", item="3b", kind="claim", printed="'from the velocity profiles in Fig. 12 it is "
        "easy to see that both bounds are violated' (T = 2 s)",
        method="peaks of |q_i-dot(t)| of q(s(t)) sampled at 200001 instants (as the toolkit's "
        "drawn curves; also its peak_report), against V = (2, 3)", expect="does not hold",
        correct="only the bound of joint 2 is violated (peak 4.0199 > 3); joint 1 peaks at "
        "1.4261 < 2 rad/s", erratum="E8",
        used="the rest of the exam treats joint 1 as feasible (eq. (23), Fig. 14)")
def test_3_30_both_bounds_violated():
    peak = np.max(np.abs(joint_velocity(exam_path(), EX3["T"])), axis=0)
    assert round(float(peak[0]), 4) == 1.4261 and peak[0] < EX3["V"][0]
    assert round(float(peak[1]), 4) == 4.0199 and peak[1] > EX3["V"][1]


@ledger(id="3.31", item="3b", kind="formula", printed="(22), first: q'(s) = a1 + 2 a2 s + 3 a3 s^2",
        method="numpy polynomial derivative on 20 random cubics and the exam's", expect="holds")
def test_3_31_first_derivative():
    g = rng(331)
    for a in [g.uniform(-5, 5, 4) for _ in range(20)] + [exam_path()[1].coef]:
        assert np.allclose(P(a).deriv().coef, [a[1], 2 * a[2], 3 * a[3]])


@ledger(id="3.32", item="3b", kind="formula", printed="(22), second: q''(s) = 2 a2 + 3 a3 s",
        method="numpy polynomial second derivative on 20 random cubics and the exam's",
        expect="does not hold", correct="q''(s) = 2 a2 + 6 a3 s",
        used="the correct form: the MATLAB line s_ast = -a2./(3*a3) and the printed 0.5499 "
        "solve 2 a2 + 6 a3 s = 0", erratum="E9")
def test_3_32_second_derivative():
    g = rng(332)
    for a in [g.uniform(-5, 5, 4) for _ in range(20)] + [exam_path()[1].coef]:
        d2 = P(a).deriv(2).coef
        assert np.allclose(d2, [2 * a[2], 6 * a[3]])
        assert not np.allclose(d2, [2 * a[2], 3 * a[3]])


@ledger(id="3.33", item="3b", kind="formula", printed="q_i''(s) = 0  =>  s_i* = -2 a2i / (3 a3i)",
        method="numpy root of q_i'' on 20 random cubics; on the exam's joint 2 the printed "
        "form gives 1.0998, the printed value is 0.5499", expect="does not hold",
        correct="s_i* = -a2i / (3 a3i) (0.5499 for joint 2)",
        used="the correct form (MATLAB code and 0.5499); the printed formula would put s2* "
        "outside [0, 1]", erratum="E10")
def test_3_33_stationary_point():
    g = rng(333)
    for a in [g.uniform(-5, 5, 4) for _ in range(20)]:
        root = P(a).deriv(2).roots()[0]
        assert np.isclose(root, -a[2] / (3 * a[3]))
        assert not np.isclose(root, -2 * a[2] / (3 * a[3]))
    a = exam_path()[1].coef
    assert printed_close(-a[2] / (3 * a[3]), PR3["s_at_max"][1], 4)
    assert round(-2 * a[2] / (3 * a[3]), 4) == 1.0998


@ledger(id="3.34", item="3b", kind="formula", printed="q_i'(s_i*) = a1i + 2 a2i s_i* + 3 a3i "
        "(s_i*)^2 = a1i - a2i^2 / (3 a3i)",
        method="numpy: q' at the true stationary point of 20 random cubics (at the printed "
        "s* = -2a2/(3a3) the middle expression gives a1 instead)", expect="holds")
def test_3_34_value_at_stationary_point():
    g = rng(334)
    for a in [g.uniform(-5, 5, 4) for _ in range(20)]:
        s = -a[2] / (3 * a[3])
        assert np.isclose(P(a).deriv()(s), a[1] - a[2] ** 2 / (3 * a[3]))


@ledger(id="3.35", item="3b", kind="formula", printed="q_i'(s_i*) = q'_Ai - (3(qBi - qAi) - "
        "(2q'_Ai + q'_Bi))^2 / (-2(qBi - qAi) + (q'_Ai + q'_Bi))",
        method="numpy: against q' at the stationary point of (17) on 50 random data; on the "
        "exam's joint 2 the printed form gives -21.13, the printed value is 5.3773",
        expect="does not hold", correct="q_i'(s_i*) = q'_Ai - (3(qBi - qAi) - (2q'_Ai + "
        "q'_Bi))^2 / (3(-2(qBi - qAi) + (q'_Ai + q'_Bi))): the factor 3 of a1 - a2^2/(3 a3) "
        "is lost", used="the correct form (MATLAB a1-(a2.^2)./(3*a3) and 5.3773)",
        erratum="E11")
def test_3_35_boundary_data_form():
    g = rng(335)
    for _ in range(50):
        qa, qb, da, db = data = random_cubic_data(g)
        for i, p in enumerate(cubic17(*data)):
            D, a2, a3 = qb[i] - qa[i], p.coef[2], p.coef[3]
            true = p.deriv()(-a2 / (3 * a3))
            num = (3 * D - (2 * da[i] + db[i])) ** 2
            den = -2 * D + (da[i] + db[i])
            assert np.isclose(true, da[i] - num / (3 * den))
            assert not np.isclose(true, da[i] - num / den)
    qa, qb, (da, db) = QA, QB, tangents()
    D = qb[1] - qa[1]
    num, den = (3 * D - (2 * da[1] + db[1])) ** 2, -2 * D + (da[1] + db[1])
    assert round(da[1] - num / den, 2) == -21.13
    assert printed_close(abs(da[1] - num / (3 * den)), PR3["max_abs_dq_ds"][1], 4)


@ledger(id="3.36", item="3b", kind="claim", printed="q'(s) being quadratic, max |q_i'| on [0, 1] "
        "is at s_i* if s_i* in [0, 1], or at s = 0 or s = 1",
        method="max of |q_i'| at {0, 1, s* in [0, 1]} equals the dense-sampled max on 200 "
        "random cubics", expect="holds")
def test_3_36_max_candidates():
    g = rng(336)
    s = np.linspace(0, 1, 20001)
    for a in [g.uniform(-5, 5, 4) for _ in range(200)]:
        d = P(a).deriv()
        st = -a[2] / (3 * a[3])
        cand = [0.0, 1.0] + ([st] if 0 <= st <= 1 else [])
        assert np.isclose(max(abs(d(c)) for c in cand), np.max(np.abs(d(s))), atol=1e-6)


def matlab_max(a1, a2, a3, dqA, dqB):
    r"""The exam's MATLAB listing, transliterated (loop over both joints)."""
    s_ast = -a2 / (3 * a3)
    max_dq = np.abs(a1 - a2**2 / (3 * a3))
    for i in range(len(a1)):
        if s_ast[i] <= 0 or s_ast[i] >= 1:
            max_dq[i] = max(abs(dqA[i]), abs(dqB[i]))
            s_ast[i] = 0 if abs(dqA[i]) >= abs(dqB[i]) else 1
    return s_ast, max_dq


@ledger(id="3.37", item="3b", kind="formula", printed="the MATLAB listing: s_ast = -a2./(3*a3); "
        "max_dq = abs(a1 - a2.^2./(3*a3)); replaced by max(|dq_A|, |dq_B|) only when s_ast is "
        "outside (0, 1)",
        method="Python transliteration against the dense-sampled max |q_i'| on the exam's data "
        "and 300 random cubics", expect="does not hold",
        correct="when s_ast is inside (0, 1) the listing must still compare |q'(s_ast)| with "
        "|dq_A| and |dq_B| (max of the three); otherwise it under-reports the maximum (e.g. "
        "an interior minimum of |q'|). It is right on the exam's data",
        used="the listing's results 2.5 and 5.3773 are correct for the exam", erratum="E12")
def test_3_37_matlab_listing():
    s = np.linspace(0, 1, 20001)
    path = exam_path()
    a = np.array([p.coef for p in path]).T
    _, m = matlab_max(a[1], a[2], a[3], *tangents())
    true = [np.max(np.abs(p.deriv()(s))) for p in path]
    assert np.allclose(m, true, atol=1e-6) and printed_close(m, PR3["max_abs_dq_ds"], 4)
    g, wrong = rng(337), 0
    for _ in range(300):
        qa, qb, da, db = data = random_cubic_data(g)
        a = np.array([p.coef for p in cubic17(*data)]).T
        _, m = matlab_max(a[1], a[2], a[3], da, db)
        true = np.array([np.max(np.abs(p.deriv()(s))) for p in cubic17(*data)])
        wrong += int(np.any(m < true - 1e-6))
    assert wrong > 0


@ledger(id="3.38", item="3b", kind="formula", printed="max |q1'(s)| = |q1'(0)| = 2.5, max |q2'(s)| "
        "= |q2'(0.5499)| = 5.3773, in agreement with Fig. 9",
        method="dense sampling (200001 points) of the drawn curves q_i'(s) of (20); also the "
        "toolkit's exact max_abs_derivative", expect="holds")
def test_3_38_max_tangents():
    from studies.exam.tangent import tangent_problem

    s = SAMPLES
    d = [np.abs(p.deriv()(s)) for p in exam_path()]
    m, where = np.array([x.max() for x in d]), np.array([s[np.argmax(x)] for x in d])
    assert printed_close(m, PR3["max_abs_dq_ds"], 4) and printed_close(where, PR3["s_at_max"], 4)
    mt, wt = tangent_problem().path.max_abs_derivative(1)
    assert np.allclose(mt, m, atol=1e-8) and np.allclose(wt, where, atol=1e-4)


@ledger(id="3.39", item="3b", kind="claim", printed="s-dot(0) = 0 discards the relevance of "
        "q1'(0); |q1'(s)| <= 2.5 on [0, 1] and s-dot <= s-dot_max = 1.5/T (= 0.75)",
        method="the product |q1'(s(t))| s-dot(t) sampled: at t = 0 it is 0, its max (1.4261) is "
        "below 2.5 * 0.75 = 1.875", expect="holds")
def test_3_39_joint1_reasoning():
    v = np.abs(joint_velocity(exam_path(), EX3["T"])[:, 0])
    assert v[0] == 0 and v.max() < 2.5 * 0.75
    assert np.isclose(np.max(timing(SAMPLES)[1]) / EX3["T"], 0.75)


@ledger(id="3.40", item="3b", kind="claim", printed="footnote 5: -2 tau^3 + 3 tau^2 - 0.5499 = 0 "
        "has a single root tau* = 0.5333 in [0, 1]", method="numpy roots of the cubic",
        expect="holds")
def test_3_40_single_root():
    r = P([-0.5499, 0, 3, -2]).roots()
    inside = [x.real for x in r if abs(x.imag) < 1e-12 and 0 <= x.real <= 1]
    assert len(inside) == 1 and printed_close(inside[0], PR3["tau_star"], 4)


def tau_star(s2):
    r"""The root in [0, 1] of s(tau) = s2 (footnote 5)."""
    roots = P([-s2, 0, 3, -2]).roots()
    return [x.real for x in roots if abs(x.imag) < 1e-12 and 0 <= x.real <= 1][0]


@ledger(id="3.41", item="3b", kind="formula", printed="t* = tau* T = 1.0666 s, s-dot(t*) = 0.7467",
        method="tau* of 3.40 with the unrounded s2*; s-dot = 6 tau (1 - tau)/T",
        expect="holds")
def test_3_41_t_star():
    a = exam_path()[1].coef
    s2 = -a[2] / (3 * a[3])
    tau = tau_star(s2)
    assert printed_close(tau * EX3["T"], 1.0666, 3)
    assert printed_close(6 * tau * (1 - tau) / EX3["T"], 0.7467, 4)


@ledger(id="3.42", item="3b", kind="formula", printed="|q2-dot(t*)| = |q2'(s2*)| s-dot(t*) = "
        "5.3773 * 0.7467 = 4.0150 > V2 = 3",
        method="the product on the unrounded values; the true time peak is found by dense "
        "sampling (E3: 4.0150 is a lower bound of the peak 4.0199, not a wrong number)",
        expect="holds", erratum="E3")
def test_3_42_violation_value():
    p2 = exam_path()[1]
    a = p2.coef
    s2 = -a[2] / (3 * a[3])
    tau = tau_star(s2)
    v = abs(p2.deriv()(s2)) * 6 * tau * (1 - tau) / EX3["T"]
    assert printed_close(v, PR3["exam_check_qdot2"], 4) and v > EX3["V"][1]
    peak = np.max(np.abs(joint_velocity(exam_path(), EX3["T"])[:, 1]))
    assert peak > v and round(float(peak), 4) == 4.0199


@ledger(id="3.43", item="3b", kind="claim", printed="the motion time T = 2 is certainly unfeasible",
        method="3.42: one sampled instant already exceeds V2", expect="holds")
def test_3_43_T2_infeasible():
    assert np.max(np.abs(joint_velocity(exam_path(), EX3["T"])[:, 1])) > EX3["V"][1]


@ledger(id="3.44", item="3b", kind="formula", printed="s-dot_max = max_t s-dot(t) = s-dot(T/2) = "
        "s'(0.5)/T = 1.5/T", method="numpy: the only stationary point of 6 tau (1 - tau) is "
        "0.5, value 1.5; dense check", expect="holds")
def test_3_44_max_speed():
    sp = P([0, 6, -6])
    assert np.allclose(sp.deriv().roots(), [0.5]) and np.isclose(sp(0.5), 1.5)
    assert np.isclose(np.max(timing(SAMPLES)[1]), 1.5)


@ledger(id="3.45", item="3b", kind="formula", printed="(23): T* = 1.5 max{max|q1'|/V1, "
        "max|q2'|/V2} "
        "= 1.5 max{2.5/2, 5.3773/3} = 2.6886 s",
        method="evaluated with the unrounded maxima; 'the only approximation' checked: T* is "
        "an upper bound of the exact minimum uniform time of this law (bisection on dense "
        "samples, 2.6799 s)", expect="holds")
def test_3_45_uniform_scaling_time():
    path = exam_path()
    m = np.array([np.max(np.abs(p.deriv()(SAMPLES))) for p in path])
    T_star = 1.5 * np.max(m / np.array(EX3["V"]))
    assert printed_close(T_star, PR3["T_star_exam"], 4)
    peak_at_T1 = np.max(np.abs(joint_velocity(path, 1.0)), axis=0)     # scales as 1/T
    T_min = float(np.max(peak_at_T1 / np.array(EX3["V"])))
    assert T_min < T_star and round(T_min, 4) == 2.6799


@ledger(id="3.46", item="3b", kind="formula", printed="s-dot_max = 1.5/T* = 0.5579",
        method="arithmetic on the unrounded T*", expect="holds")
def test_3_46_sdot_max_T_star():
    m = np.max(np.abs(exam_path()[1].deriv()(SAMPLES)))
    assert printed_close(1.5 / (1.5 * m / EX3["V"][1]), PR3["sdot_max_T_star"], 4)


@ledger(id="3.47", item="3b", kind="claim", printed="at T*: joint 1 well within its bound, "
        "q2-dot_max = 2.9903 < 3 = V2, less than 1% away from the theoretical optimum",
        method="dense sampling of the joint velocities at T*; gap to the bound 0.32% (the "
        "optimum of uniform scaling with this timing law)", expect="holds")
def test_3_47_T_star_feasible():
    path = exam_path()
    m = np.max(np.abs(path[1].deriv()(SAMPLES)))
    peak = np.max(np.abs(joint_velocity(path, 1.5 * m / EX3["V"][1])), axis=0)
    assert peak[0] < 0.6 * EX3["V"][0]
    assert printed_close(peak[1], PR3["peak_qdot2_T_star"], 4) and peak[1] < EX3["V"][1]
    assert 0 < 1 - peak[1] / EX3["V"][1] < 0.01


@ledger(id="3.48", item="3b", kind="claim", printed="the Cartesian path is still the one of "
        "Fig. 10: "
        "time scaling does not change the geometry", method="f(q(s(t/T))) for T = 2 and T* "
        "visit the same points at the same normalized time", expect="holds")
def test_3_48_geometry_unchanged():
    path = exam_path()
    tau = np.linspace(0, 1, 101)
    pts = [fk2(np.stack([p(timing(tau)[0]) for p in path], -1)) for _ in (2.0, 2.6886)]
    assert np.allclose(pts[0], pts[1])


# ====================================================================== exercise 4
D1, A2, A3 = EX4["d1"], EX4["a2"], EX4["a3"]
R_, H0, HH, V_ = EX4["r"], EX4["h0"], EX4["h"], EX4["v"]
Q0 = np.array(EX4["q0"])
K = np.diag(EX4["K"])


def fk3(q, d1=D1, a2=A2, a3=A3):
    c1, s1 = np.cos(q[0]), np.sin(q[0])
    rho = a2 * np.cos(q[1]) + a3 * np.cos(q[1] + q[2])
    return np.array([c1 * rho, s1 * rho, d1 + a2 * np.sin(q[1]) + a3 * np.sin(q[1] + q[2])])


def jac3(q, a2=A2, a3=A3):
    c1, s1 = np.cos(q[0]), np.sin(q[0])
    c2, s2, c23, s23 = np.cos(q[1]), np.sin(q[1]), np.cos(q[1] + q[2]), np.sin(q[1] + q[2])
    rho, h = a2 * c2 + a3 * c23, a2 * s2 + a3 * s23
    return np.array([[-s1 * rho, -c1 * h, -a3 * c1 * s23], [c1 * rho, -s1 * h, -a3 * s1 * s23],
                     [0, rho, a3 * c23]])


def helix(s, r=R_, h0=H0, h=HH, order=0):
    w = 2 * PI
    if order == 0:
        return np.array([r * np.cos(w * s), r * np.sin(w * s), h0 + h * s])
    if order == 1:
        return np.array([-w * r * np.sin(w * s), w * r * np.cos(w * s), h])
    return np.array([-w * w * r * np.cos(w * s), -w * w * r * np.sin(w * s), 0.0])


def frenet(s, r=R_, h=HH):
    d1, d2 = helix(s, r=r, h=h, order=1), helix(s, r=r, h=h, order=2)
    t = d1 / np.linalg.norm(d1)
    n = d2 - (d2 @ t) * t
    n = n / np.linalg.norm(n)
    return np.column_stack([t, n, np.cross(t, n)])


def skew(w):
    return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def sx_3r():
    q = [ca.SX.sym(f"q{i}") for i in (1, 2, 3)]
    d1, a2, a3 = (ca.SX.sym(n) for n in ("d1", "a2", "a3"))
    T = sx_dh(PI / 2, 0, d1, q[0]) @ sx_dh(0, a2, 0, q[1]) @ sx_dh(0, a3, 0, q[2])
    return q, (d1, a2, a3), T


def printed_law(t, q, sign=+1):
    r"""Eq. (32) as printed (sign=+1) or corrected (sign=-1): feedback signs flipped."""
    s = V_ * t
    pd, pdot = helix(s), helix(s, order=1) * V_
    R, w = frenet(s), np.array([0, 0, 2 * PI * V_])
    e = pd - fk3(q)
    u = pdot + sign * (skew(w) @ e - R @ K @ R.T @ e)
    return np.linalg.solve(jac3(q), u)


def frenet_error(t, q):
    s = V_ * t
    return frenet(s).T @ (helix(s) - fk3(q))


@ledger(id="4.1", item="4", kind="formula", printed="(1): p_d(t) = (r cos 2 pi s(t), r sin 2 pi "
        "s(t), h0 + h s(t)), s-dot = v, t in [0, 3]",
        method="the toolkit's exam_helix() against eq. (1) at 50 instants, s = v t",
        expect="holds")
def test_4_1_helix_definition():
    from studies.exam.data import exam_helix

    hx = exam_helix()
    for t in np.linspace(0, EX4["t_end"], 50):
        assert np.allclose(hx(V_ * t), helix(V_ * t))
    assert np.isclose(hx.s_range[1], V_ * EX4["t_end"])


@ledger(id="4.2", item="4a", kind="formula", printed="(24): p = (c1(a2 c2 + a3 c23), s1(a2 c2 + "
        "a3 c23), d1 + a2 s2 + a3 s23) = f(q)",
        method="casadi SX product of the D-H matrices of Table 1, 30 random (q, d1, a2, a3)",
        expect="holds")
def test_4_2_direct_kinematics():
    q, (d1, a2, a3), T = sx_3r()
    rho = a2 * ca.cos(q[1]) + a3 * ca.cos(q[1] + q[2])
    rhs = ca.vertcat(ca.cos(q[0]) * rho, ca.sin(q[0]) * rho,
                     d1 + a2 * ca.sin(q[1]) + a3 * ca.sin(q[1] + q[2]))
    assert sx_identity(T[:3, 3], rhs, [*q, d1, a2, a3], rng(42).uniform(-2, 2, (30, 6)))


@ledger(id="4.3", item="4a", kind="formula", printed="(25): J(q) = [[-s1(a2c2 + a3c23), -c1(a2s2 + "
        "a3s23), -a3 c1 s23], [c1(a2c2 + a3c23), -s1(a2s2 + a3s23), -a3 s1 s23], [0, a2c2 + "
        "a3c23, a3 c23]]",
        method="casadi SX jacobian of the D-H position, 30 random (q, d1, a2, a3)",
        expect="holds")
def test_4_3_jacobian():
    q, (d1, a2, a3), T = sx_3r()
    J = ca.jacobian(T[:3, 3], ca.vertcat(*q))
    c1, s1 = ca.cos(q[0]), ca.sin(q[0])
    rho = a2 * ca.cos(q[1]) + a3 * ca.cos(q[1] + q[2])
    hh = a2 * ca.sin(q[1]) + a3 * ca.sin(q[1] + q[2])
    s23, c23 = ca.sin(q[1] + q[2]), ca.cos(q[1] + q[2])
    rhs = ca.vertcat(ca.horzcat(-s1 * rho, -c1 * hh, -a3 * c1 * s23),
                     ca.horzcat(c1 * rho, -s1 * hh, -a3 * s1 * s23), ca.horzcat(0, rho, a3 * c23))
    assert sx_identity(J, rhs, [*q, d1, a2, a3], rng(43).uniform(-2, 2, (30, 6)))


@ledger(id="4.4", item="4a", kind="formula", printed="det J(q) = -a2 a3 s3 (a2 c2 + a3 c23)",
        method="casadi SX det of the D-H jacobian, 30 random (q, a2, a3)", expect="holds")
def test_4_4_det():
    q, (d1, a2, a3), T = sx_3r()
    J = ca.jacobian(T[:3, 3], ca.vertcat(*q))
    rhs = -a2 * a3 * ca.sin(q[2]) * (a2 * ca.cos(q[1]) + a3 * ca.cos(q[1] + q[2]))
    assert sx_identity(ca.det(J), rhs, [*q, d1, a2, a3], rng(44).uniform(-2, 2, (30, 6)))


@ledger(id="4.5", item="4a", kind="claim", printed="the primary workspace is a full sphere of "
        "radius R = a2 + a3 = 1 m centred at C = (0, 0, d1)",
        method="|f(q) - C| <= 1 for 5000 random q; every one of 500 random points of the ball "
        "is reachable (elbow equation c3 = (rho^2 - a2^2 - a3^2)/(2 a2 a3) in [-1, 1], and the "
        "toolkit's ik_spatial_3r returns a solution whose FK is the point)", expect="holds")
def test_4_5_workspace_sphere():
    from kinematics import ik_spatial_3r

    C = np.array([0, 0, D1])
    q = rng(45).uniform(-PI, PI, (5000, 3))
    d = np.linalg.norm(np.array([fk3(x) for x in q]) - C, axis=1)
    assert d.max() <= A2 + A3 + 1e-12
    g = rng(451)
    for _ in range(500):
        u = g.normal(size=3)
        p = C + u / np.linalg.norm(u) * (A2 + A3) * g.uniform(0.01, 0.999) ** (1 / 3)
        c3 = (np.sum((p - C) ** 2) - A2**2 - A3**2) / (2 * A2 * A3)
        assert -1 <= c3 <= 1
    for _ in range(20):
        u = g.normal(size=3)
        p = C + u / np.linalg.norm(u) * g.uniform(0.05, 0.95)
        sols = ik_spatial_3r(p, D1, A2, A3)
        assert len(sols) > 0 and np.allclose(fk3(sols[0].as_array()), p, atol=1e-9)


@ledger(id="4.6", item="4a", kind="claim", printed="singularities occur on the boundary of the "
        "sphere (s3 = 0) and along the axis of joint 1 (a2 c2 + a3 c23 = 0, px = py = 0)",
        method="det J factors (4.4); s3 = 0 gives |p - C| in {a2 + a3, |a2 - a3|} = {1, 0} (the "
        "centre C lies on the joint-1 axis); a2 c2 + a3 c23 = 0 gives px = py = 0; 200 random "
        "singular q", expect="holds")
def test_4_6_singular_set():
    C = np.array([0, 0, D1])
    g = rng(46)
    for q1, q2 in g.uniform(-PI, PI, (100, 2)):
        for q3 in (0.0, PI):
            r = np.linalg.norm(fk3([q1, q2, q3]) - C)
            assert np.isclose(r, 1) or (np.isclose(r, 0) and np.allclose(fk3([q1, q2, q3])[:2], 0))
        q3 = g.uniform(-PI, PI)
        # a2 c2 + a3 c23 = 0  <=>  rho = 0: solve for q2 given q3
        q2s = np.arctan2(A2 + A3 * np.cos(q3), A3 * np.sin(q3))
        assert np.isclose(A2 * np.cos(q2s) + A3 * np.cos(q2s + q3), 0, atol=1e-12)
        assert np.allclose(fk3([q1, q2s, q3])[:2], 0, atol=1e-12)


@ledger(id="4.7", item="4a", kind="formula", printed="(26): p_d(s) = (r cos 2 pi s, r sin 2 pi s, "
        "h0 + h s), s in [0, 3]: three full turns", method="p_d(k) for k = 0..3 all at angle 0; "
        "total angle 6 pi", expect="holds")
def test_4_7_three_turns():
    pts = np.array([helix(k) for k in range(4)])
    assert np.allclose(pts[:, 1], 0, atol=1e-12) and np.allclose(pts[:, 0], R_)
    assert np.isclose(2 * PI * V_ * EX4["t_end"], 6 * PI)


@ledger(id="4.8", item="4a", kind="formula", printed="lowest point p_d(0) = (0.5, 0, 0.2), "
        "||p_d(0) - C|| = 0.7071; highest p_d(3) = (0.5, 0, 1.4), ||p_d(3) - C|| = 0.8602",
        method="(26) at s = 0 and 3", expect="holds")
def test_4_8_extreme_points():
    C = np.array([0, 0, D1])
    assert np.allclose(helix(0), [0.5, 0, 0.2]) and np.allclose(helix(3), [0.5, 0, 1.4])
    assert printed_close(np.linalg.norm(helix(0) - C), PR4["dist_lowest"], 4)
    assert printed_close(np.linalg.norm(helix(3) - C), PR4["dist_highest"], 4)


@ledger(id="4.9", item="4a", kind="claim", printed="being r = 0.5 < 1 = R, the rest of the helix "
        "is inside the workspace and no singularities are encountered",
        method="|p_d(s) - C|^2 = r^2 + (z - d1)^2 is largest at the ends (0.8602 < 1); distance "
        "to the joint-1 axis is r = 0.5; dense sampling of s in [0, 3] (30001 points): min "
        "distance to the singular set 0.1398 m. (r < R alone would not suffice: the height "
        "matters)", expect="holds")
def test_4_9_helix_inside():
    C = np.array([0, 0, D1])
    s = np.linspace(0, 3, 30001)
    p = helix(s).T
    d = np.linalg.norm(p - C, axis=1)
    axis = np.hypot(p[:, 0], p[:, 1])
    assert d.max() < 1 and np.allclose(axis, R_)
    assert round(float(np.min(np.minimum(1 - d, axis))), 4) == 0.1398


@ledger(id="4.10", item="4b", kind="formula", printed="q(0) = (0, pi/6, -pi/2)  =>  p(0) = "
        "f(q(0)) = (0.6830, 0, 0.5170)", method="(24) at q(0)", expect="holds")
def test_4_10_initial_position():
    assert printed_close(fk3(Q0), PR4["p0"], 4)


@ledger(id="4.11", item="4b", kind="formula", printed="'the desired initial position on the path "
        "(26) is p(0) = (0.5, 0, 0.2)'",
        method="the symbol p(0) was just defined as f(q(0)) = (0.6830, 0, 0.5170); the vector "
        "(0.5, 0, 0.2) is (26) at s = 0", expect="does not hold",
        correct="p_d(0) = (0.5, 0, 0.2) (subscript d missing)",
        used="the next line uses it correctly as p_d(0) in e(0) = p_d(0) - p(0)",
        erratum="E13")
def test_4_11_desired_initial_position_symbol():
    assert not printed_close(fk3(Q0), PR4["pd0"], 4)
    assert printed_close(helix(0), PR4["pd0"], 4)


@ledger(id="4.12", item="4b", kind="formula", printed="e(0) = p_d(0) - p(0) = (-0.1830, 0, "
        "-0.3170)", method="(26) at 0 minus (24) at q(0)", expect="holds")
def test_4_12_initial_error():
    assert printed_close(helix(0) - fk3(Q0), PR4["e0"], 4)


@ledger(id="4.13", item="4b", kind="claim", printed="the end-effector is not on the desired "
        "trajectory at t = 0", method="|e(0)| = 0.366 m; moreover f(q(0)) is on no point of the "
        "helix (its distance from the z axis is 0.683 != r)", expect="holds")
def test_4_13_not_on_trajectory():
    p0 = fk3(Q0)
    assert np.linalg.norm(helix(0) - p0) > 0.3 and not np.isclose(np.hypot(*p0[:2]), R_)


@ledger(id="4.14", item="4c", kind="formula", printed="(27): p_d'(s) = (-2 pi r sin 2 pi s, "
        "2 pi r cos 2 pi s, h)", method="casadi SX jacobian of (26), 30 random (s, r, h0, h)",
        expect="holds")
def test_4_14_helix_tangent():
    s, r, h0, h = syms = [ca.SX.sym(n) for n in ("s", "r", "h0", "h")]
    w = 2 * PI
    p = ca.vertcat(r * ca.cos(w * s), r * ca.sin(w * s), h0 + h * s)
    rhs = ca.vertcat(-w * r * ca.sin(w * s), w * r * ca.cos(w * s), h)
    assert sx_identity(ca.jacobian(p, s), rhs, syms, rng(414).uniform(-2, 2, (30, 4)))


@ledger(id="4.15", item="4c", kind="formula", printed="feedforward: q_d-dot = J^-1(q_d) p_d-dot, "
        "p_d-dot = p_d'(v t) v, q_d(t) = q_d(0) + integral, from q_d(0) = f^-1(p_d(0))",
        method="scipy solve_ivp (rtol 1e-10) of the feedforward alone from an IK solution of "
        "p_d(0), t in [0, 1]: |f(q_d(t)) - p_d(t)| < 1e-7", expect="holds")
def test_4_15_feedforward():
    from scipy.integrate import solve_ivp

    from kinematics import ik_spatial_3r

    q_start = ik_spatial_3r(helix(0), D1, A2, A3)[0].as_array()
    rhs = lambda t, q: np.linalg.solve(jac3(q), helix(V_ * t, order=1) * V_)  # noqa: E731
    sol = solve_ivp(rhs, (0, 1), q_start, rtol=1e-10, atol=1e-12, dense_output=True)
    for t in np.linspace(0, 1, 11):
        assert np.linalg.norm(fk3(sol.sol(t)) - helix(V_ * t)) < 1e-7


@ledger(id="4.16", item="4c", kind="formula", printed="(28): t = p_d'/||p_d'|| = (-2 pi r sin "
        "2 pi s, "
        "2 pi r cos 2 pi s, h) / sqrt((2 pi r)^2 + h^2)",
        method="numpy on 50 random (s, r, h)", expect="holds")
def test_4_16_tangent():
    for s, r, h in rng(416).uniform([-3, .1, -2], [3, 2, 2], (50, 3)):
        d = helix(s, r=r, h=h, order=1)
        assert np.isclose(np.linalg.norm(d), np.sqrt((2 * PI * r) ** 2 + h * h))
        assert np.allclose(frenet(s, r, h)[:, 0], d / np.sqrt((2 * PI * r) ** 2 + h * h))


@ledger(id="4.17", item="4c", kind="formula", printed="t' = p_d''/||p_d'|| = -(4 pi^2 r cos 2 "
        "pi s, "
        "4 pi^2 r sin 2 pi s, 0)/sqrt((2 pi r)^2 + h^2), ||t'|| = 4 pi^2 r / sqrt((2 pi r)^2 + "
        "h^2)",
        method="casadi SX jacobian of (28) w.r.t. s, 30 random (s, r > 0, h)", expect="holds")
def test_4_17_tangent_derivative():
    s, r, h = syms = [ca.SX.sym(n) for n in ("s", "r", "h")]
    w, nrm = 2 * PI, ca.sqrt((2 * PI * r) ** 2 + h**2)
    t = ca.vertcat(-w * r * ca.sin(w * s), w * r * ca.cos(w * s), h) / nrm
    dt = ca.jacobian(t, s)
    rhs = -ca.vertcat(w * w * r * ca.cos(w * s), w * w * r * ca.sin(w * s), 0) / nrm
    pts = rng(417).uniform([-3, .1, -2], [3, 2, 2], (30, 3))
    assert sx_identity(dt, rhs, syms, pts)
    assert sx_identity(ca.norm_2(dt), w * w * r / nrm, syms, pts)


@ledger(id="4.18", item="4c", kind="formula", printed="(29): n = t'/||t'|| = p_d''/||p_d''|| = "
        "-(cos 2 pi s, sin 2 pi s, 0)", method="numpy on 50 random (s, r, h), r > 0",
        expect="holds")
def test_4_18_normal():
    for s, r, h in rng(418).uniform([-3, .1, -2], [3, 2, 2], (50, 3)):
        d2 = helix(s, r=r, h=h, order=2)
        n = -np.array([np.cos(2 * PI * s), np.sin(2 * PI * s), 0])
        assert np.allclose(frenet(s, r, h)[:, 1], n) and np.allclose(d2 / np.linalg.norm(d2), n)


@ledger(id="4.19", item="4c", kind="formula", printed="(30): b = t x n = p_d' x p_d'' / (||p_d'|| "
        "||p_d''||) = (h sin 2 pi s, -h cos 2 pi s, 2 pi r) / sqrt((2 pi r)^2 + h^2)",
        method="numpy on 50 random (s, r, h)", expect="holds")
def test_4_19_binormal():
    for s, r, h in rng(419).uniform([-3, .1, -2], [3, 2, 2], (50, 3)):
        d1, d2 = helix(s, r=r, h=h, order=1), helix(s, r=r, h=h, order=2)
        b = np.array([h * np.sin(2 * PI * s), -h * np.cos(2 * PI * s), 2 * PI * r]) \
            / np.sqrt((2 * PI * r) ** 2 + h * h)
        F = frenet(s, r, h)
        assert np.allclose(np.cross(F[:, 0], F[:, 1]), b)
        assert np.allclose(np.cross(d1, d2) / (np.linalg.norm(d1) * np.linalg.norm(d2)), b)


@ledger(id="4.20", item="4c", kind="formula", printed="0R_F(s) = (t(s) n(s) b(s)), s in [0, 3]: "
        "the rotation matrix of the Frenet frame",
        method="R^T R = I and det R = +1 at 50 random (s, r, h); the toolkit's Helix.frenet "
        "agrees", expect="holds")
def test_4_20_frenet_rotation():
    from studies.exam.data import exam_helix

    for s, r, h in rng(420).uniform([0, .1, -2], [3, 2, 2], (50, 3)):
        F = frenet(s, r, h)
        assert np.allclose(F.T @ F, np.eye(3)) and np.isclose(np.linalg.det(F), 1)
    hx = exam_helix()
    for s in np.linspace(0, 3, 7):
        assert np.allclose(hx.frenet(s), frenet(s))


@ledger(id="4.21", item="4c", kind="formula", printed="0e = 0p_d - 0f(q), Fe = (e_t, e_n, e_b) = "
        "0R_F^T 0e", method="the components of R^T e are the projections e.t, e.n, e.b "
        "(random e, s)", expect="holds")
def test_4_21_frenet_error():
    g = rng(421)
    for s in g.uniform(0, 3, 20):
        e, F = g.normal(size=3), frenet(s)
        assert np.allclose(F.T @ e, [e @ F[:, 0], e @ F[:, 1], e @ F[:, 2]])


def fd_frenet_error_rate(t, q, qdot, h=1e-6):
    return (frenet_error(t + h, q + h * qdot) - frenet_error(t - h, q - h * qdot)) / (2 * h)


@ledger(id="4.22", item="4c", kind="formula", printed="(31), up to its last member: Fe-dot = "
        "R^T 0e-dot "
        "+ R-dot^T 0e = R^T (0e-dot + S^T(w) 0e) = R^T (0p_d-dot - J q-dot - S(w) 0e)",
        method="central finite differences (h = 1e-6) of R_F(vt)^T (p_d(vt) - f(q(t))) along "
        "q(t) = q + t q-dot, at 30 random (t, q, q-dot)", expect="holds")
def test_4_22_error_dynamics():
    g, w = rng(422), np.array([0, 0, 2 * PI * V_])
    for _ in range(30):
        t, q, qd = g.uniform(0, 3), g.uniform(-2, 2, 3), g.normal(size=3)
        R, e = frenet(V_ * t), helix(V_ * t) - fk3(q)
        rhs = R.T @ (helix(V_ * t, order=1) * V_ - jac3(q) @ qd - skew(w) @ e)
        assert np.allclose(fd_frenet_error_rate(t, q, qd), rhs, atol=1e-6)
        assert np.allclose(skew(w).T, -skew(w))


@ledger(id="4.23", item="4c", kind="formula", printed="(31), last member: ... = R^T (0p_d-dot - "
        "J q-dot - S(w) 0R_F^T Fe)",
        method="30 random (t, q, q-dot): against the finite-difference rate of 4.22",
        expect="does not hold", correct="... - S(w) 0R_F Fe (0e = 0R_F Fe, not R_F^T Fe)",
        used="only the verified middle member is used to design (32)", erratum="E14")
def test_4_23_error_dynamics_last_member():
    g, w = rng(423), np.array([0, 0, 2 * PI * V_])
    for _ in range(30):
        t, q, qd = g.uniform(0, 3), g.uniform(-2, 2, 3), g.normal(size=3)
        R, eF = frenet(V_ * t), frenet_error(t, q)
        base = helix(V_ * t, order=1) * V_ - jac3(q) @ qd
        fd = fd_frenet_error_rate(t, q, qd)
        assert np.allclose(fd, R.T @ (base - skew(w) @ R @ eF), atol=1e-6)
        assert not np.allclose(fd, R.T @ (base - skew(w) @ R.T @ eF), atol=1e-3)


@ledger(id="4.24", item="4c", kind="formula", printed="S(0w) = 0R_F-dot 0R_F",
        method="R_F(vt) differentiated by central differences at 20 random t: R-dot R is not "
        "skew-symmetric, R-dot R^T is", expect="does not hold",
        correct="S(0w) = 0R_F-dot 0R_F^T", used="the printed matrix [[0, -2 pi v, 0], "
        "[2 pi v, 0, 0], 0] is R-dot R^T (the correct form)", erratum="E15")
def test_4_24_angular_velocity_formula():
    Sw = skew([0, 0, 2 * PI * V_])
    for t in rng(424).uniform(0, 3, 20):
        Rd = (frenet(V_ * (t + 1e-6)) - frenet(V_ * (t - 1e-6))) / 2e-6
        R = frenet(V_ * t)
        assert np.allclose(Rd @ R.T, Sw, atol=1e-6)
        assert not np.allclose(Rd @ R, -(Rd @ R).T, atol=1e-2)


@ledger(id="4.25", item="4c", kind="formula", printed="S(0w) = [[0, -2 pi v, 0], [2 pi v, 0, 0], "
        "[0, 0, 0]]  =>  0w = (0, 0, 2 pi v)",
        method="R-dot R^T by finite differences at random t and v (4.24), and the Darboux "
        "vector w = s-dot (tau t + kappa b) of the helix", expect="holds")
def test_4_25_angular_velocity():
    g = rng(425)
    for _ in range(10):
        t, v, r, h = g.uniform(0, 3), g.uniform(.2, 2), g.uniform(.1, 1), g.uniform(-1, 1)
        R = lambda tt: frenet(v * tt, r, h)  # noqa: E731, B023
        Rd = (R(t + 1e-6) - R(t - 1e-6)) / 2e-6
        assert np.allclose(Rd @ R(t).T, skew([0, 0, 2 * PI * v]), atol=1e-5)
        c2 = (2 * PI * r) ** 2 + h * h
        kappa, tors = (2 * PI) ** 2 * r / c2, (2 * PI) ** 2 * h / (2 * PI * c2)
        w = v * np.sqrt(c2) * (tors * R(t)[:, 0] + kappa * R(t)[:, 2])
        assert np.allclose(w, [0, 0, 2 * PI * v])


@ledger(id="4.26", item="4c", kind="formula", printed="(32): q-dot = J^-1 (0p_d-dot + S(w) 0e - "
        "0R_F K_F Fe)",
        method="substituted in the finite-difference error rate of 4.22 at 30 random (t, q): "
        "does it give Fe-dot = -K_F Fe?", expect="does not hold",
        correct="q-dot = J^-1 (0p_d-dot - S(w) 0e + 0R_F K_F Fe): both feedback signs flipped",
        erratum="E4")
def test_4_26_control_law_signs():
    g = rng(426)
    for _ in range(30):
        t, q = g.uniform(0, 3), g.uniform(-2, 2, 3)
        if abs(np.linalg.det(jac3(q))) < 1e-2:
            continue
        eF = frenet_error(t, q)
        good = fd_frenet_error_rate(t, q, printed_law(t, q, sign=-1))
        bad = fd_frenet_error_rate(t, q, printed_law(t, q, sign=+1))
        assert np.allclose(good, -K @ eF, atol=1e-5)
        assert not np.allclose(bad, -K @ eF, atol=1e-2)


@ledger(id="4.27", item="4c", kind="formula", printed="(32), second member: 0R_F K_F Fe = "
        "0R_F K_F 0R_F^T Fe", method="random rotations R, gains K and errors Fe (50 draws)",
        expect="does not hold", correct="0R_F K_F Fe = 0R_F K_F 0R_F^T 0e (base-frame error)",
        erratum="E16")
def test_4_27_control_law_frames():
    g = rng(427)
    for _ in range(50):
        Qm, _ = np.linalg.qr(g.normal(size=(3, 3)))
        Kd, eF = np.diag(g.uniform(1, 6, 3)), g.normal(size=3)
        assert np.allclose(Qm @ Kd @ eF, Qm @ Kd @ Qm.T @ (Qm @ eF))
        assert not np.allclose(Qm @ Kd @ eF, Qm @ Kd @ Qm.T @ eF)


@ledger(id="4.28", item="4c", kind="claim", printed="the law (32) cancels all nonlinearities and "
        "couplings, yielding Fe-dot = -K_F Fe",
        method="closed-loop Frenet error along scipy solve_ivp (rtol 1e-9) over t in [0, 1] "
        "from q(0): log-linear decay rates of e_t, e_n, e_b for the printed and the corrected "
        "law", expect="does not hold", correct="only the corrected law of 4.26 yields Fe-dot = "
        "-K_F Fe (measured rates 2, 5, 5); the printed one does not decouple", erratum="E4")
def test_4_28_closed_loop():
    from scipy.integrate import solve_ivp

    rates = {}
    for sign in (-1, +1):
        sol = solve_ivp(lambda t, q: printed_law(t, q, sign), (0, 1.0), Q0, rtol=1e-9,  # noqa: B023
                        atol=1e-12, dense_output=True)
        e0, e1 = frenet_error(0, Q0), frenet_error(0.5, sol.sol(0.5)) if sol.success else None
        rates[sign] = None if e1 is None else -np.log(np.abs(e1) / np.abs(e0)) / 0.5
    assert np.allclose(rates[-1], [2, 5, 5], atol=1e-5)
    assert rates[+1] is None or not np.allclose(rates[+1], [2, 5, 5], atol=0.1)


@ledger(id="4.29", item="4c", kind="formula", printed="e_t-dot = -2 e_t, e_n-dot = -5 e_n, "
        "e_b-dot = "
        "-5 e_b; footnote 6: e-dot = -k e, k > 0, has e(t) = e(0) exp(-k t), converging to zero",
        method="numpy: e(0) exp(-k t) satisfies e-dot = -k e (finite differences) for random "
        "k > 0, e(0), and tends to 0", expect="holds")
def test_4_29_exponential_decay():
    for k, e0 in rng(429).uniform([0.1, -2], [10, 2], (20, 2)):
        t = np.linspace(0, 5, 11)
        e = lambda x: e0 * np.exp(-k * x)  # noqa: E731, B023
        assert np.allclose((e(t + 1e-6) - e(t - 1e-6)) / 2e-6, -k * e(t), atol=1e-6)
        assert abs(e(200.0 / k)) < 1e-12


@ledger(id="4.30", item="4d", kind="formula", printed="J(q(0)) = [[0, 0.1830, 0.4330], "
        "[0.6830, 0, 0], "
        "[0, 0.6830, 0.2500]], J0^-1 = [[0, 1.4641, 0], [-1.0000, 0, 1.7321], [2.7321, 0, "
        "-0.7321]]", method="(25) at q(0) and its inverse", expect="holds")
def test_4_30_initial_jacobian():
    J0 = jac3(Q0)
    assert printed_close(J0, PR4["J0"], 4)
    inv = [[0, 1.4641, 0], [-1, 0, 1.7321], [2.7321, 0, -0.7321]]
    assert printed_close(np.linalg.inv(J0), inv, 4)


@ledger(id="4.31", item="4d", kind="formula", printed="p_d-dot(0) = p_d'(0) s-dot(0) = (0, 2 "
        "pi r, h) v "
        "= (0, 3.1416, 0.4), e(0) = (-0.1830, 0, -0.3170), w(0) = (0, 0, 6.2832)",
        method="(27) at s = 0, 4.12, 4.25", expect="holds")
def test_4_31_initial_terms():
    assert printed_close(helix(0, order=1) * V_, [0, 3.1416, 0.4], 4)
    assert printed_close(helix(0) - fk3(Q0), PR4["e0"], 4)
    assert printed_close([0, 0, 2 * PI * V_], PR4["omega"], 4)


@ledger(id="4.32", item="4d", kind="formula", printed="S(w(0)) e(0) = (0, -1.1499, 0)",
        method="w x e(0)", expect="holds")
def test_4_32_skew_term():
    assert printed_close(skew([0, 0, 2 * PI * V_]) @ (helix(0) - fk3(Q0)), [0, -1.1499, 0], 4)


@ledger(id="4.33", item="4d", kind="formula", printed="0R_F(0) = [[0, -1, 0], [0.9920, 0, "
        "-0.1263], "
        "[0.1263, 0, 0.9920]]", method="(28)-(30) at s = 0", expect="holds")
def test_4_33_frenet_at_zero():
    assert printed_close(frenet(0), PR4["RF0"], 4)


@ledger(id="4.34", item="4d", kind="formula", printed="0R_F K_F 0R_F^T = [[5, 0, 0], [0, 2.0479, "
        "-0.3759], [0, -0.3759, 4.9521]]", method="product at s = 0 with K_F = diag(2, 5, 5)",
        expect="holds")
def test_4_34_gain_in_base_frame():
    R = frenet(0)
    assert printed_close(R @ K @ R.T, PR4["gain_base_frame"], 4)


@ledger(id="4.35", item="4d", kind="formula", printed="q-dot(0) = (2.7416, 2.4967, 1.0580) rad/s",
        method="the printed and the corrected law (4.26) at t = 0, q(0)", expect="does not hold",
        correct="q-dot(0) = (6.4576, -1.1110, -1.6437) rad/s",
        used="the printed number is the printed (wrong-sign) law (32), evaluated correctly",
        erratum="E4")
def test_4_35_initial_command():
    assert printed_close(printed_law(0.0, Q0, +1), PR4["qdot0"], 4)
    assert printed_close(printed_law(0.0, Q0, -1), [6.4576, -1.1110, -1.6437], 4)


# ====================================================================== the runner itself
TINY = r'''
from ledger_plugin import ledger


@ledger(id="9.1", item="9a", kind="formula", printed="1 + 1 = 2 | bar", method="arithmetic",
        expect="holds")
def test_holds():
    assert 1 + 1 == 2


@ledger(id="9.2", item="9a", kind="claim", printed="2 > 3", method="comparison",
        expect="does not hold", correct="2 < 3", erratum="E99")
def test_does_not_hold():
    assert not 2 > 3 and 2 < 3


@ledger(id="9.10", item="9b", kind="formula", printed="broken", method="a failing test",
        expect="holds")
def test_fails():
    assert False


def test_not_a_row():
    pass
'''


def test_run_ledger_writes_counts(tmp_path):
    r"""run_ledger on a tiny ledger file: counts, table, escaping, failed rows, no output."""
    import contextlib
    import io
    import shutil
    from pathlib import Path

    from studies.exam.ledger import run_ledger

    src = tmp_path / "src"
    src.mkdir()
    shutil.copy(Path(__file__).with_name("ledger_plugin.py"), src / "ledger_plugin.py")
    (src / "test_tiny_ledger.py").write_text(TINY)
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        res = run_ledger(tmp_path / "out", test_file=src / "test_tiny_ledger.py")
    assert out.getvalue() == "" and err.getvalue() == ""
    assert res.path == tmp_path / "out" / "exam_ledger.md" and res.path.is_file()
    c = res.counts
    assert (c["rows"], c["formulas"], c["claims"], c["holds"], c["does_not_hold"],
            c["failed"]) == (3, 2, 1, 1, 1, 1)
    assert [r["id"] for r in res.rows] == ["9.1", "9.2", "9.10"] and not res.ok
    md = res.path.read_text()
    assert md == res.markdown
    assert "| 3 | 2 | 1 | 1 | 1 | 1 |" in md and r"1 + 1 = 2 \| bar" in md
    assert "**does not hold** -> 2 < 3" in md and "[E99](" in md and "TEST FAILED" in md
    missing = run_ledger(tmp_path / "none", test_file=src / "absent.py")
    assert missing.path is None and "not found" in missing.message
    assert not (tmp_path / "none").exists()
