"""Property tests of every closed-form IK: the returned set is complete and exact.

Completeness is checked against a numeric multi-start solve (damped Gauss-Newton
from 32 seeds on the D-H table's FK); configurations are drawn uniformly and
within 1e-8 of every singular and boundary set (elbow stretched/folded, wrist
on the axis of joint 1, cylindrical axis).
"""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from kinematics import (
    SINGULAR_TOL,
    JointLimits,
    ik_cylindrical,
    ik_planar_2r,
    ik_ppr,
    ik_spatial_3r,
    singularity_measure,
)
from kinematics.ik import CYLINDRICAL_LENGTH
from kinematics.robots import cylindrical, planar_2r, ppr_fk, spatial_3r

#: FK of a returned solution must reproduce the target to this, relative to
#: the reach (a few hundred ulps; the solvers reach ~1e-16 in practice).
EXACT_TOL = 1e-13
#: A converged numeric solution must lie this close [rad or m] to a returned one.
#: Near a fold rounding the target moves the solution by ~sqrt(eps) = 1.5e-8,
#: far below; a lost branch at 3e-5 rad (the issue's case) is far above.
MATCH_TOL = 1e-6
SEEDS = 32

near = st.floats(-1e-8, 1e-8)
angle = st.floats(-np.pi, np.pi)


def near_set(*points):
    """Angles uniformly, or within 1e-8 of one of ``points``."""
    return st.one_of(angle, st.builds(lambda c, e: c + e, st.sampled_from(points), near))


def multistart(robot, target, rng, dims=3):
    """Certified solutions of p(q) = target from SEEDS random starts.

    Levenberg-Marquardt on the D-H table's FK.  A converged point is kept only
    if it is certified, residual <= 1e-8 sigma_min(J): then (Newton-Kantorovich)
    an exact solution lies within ~2e-8 of it.  Right at a singularity points
    are not certified (a whole family reproduces the target to rounding) and
    are left out.
    """
    q = rng.uniform(-np.pi, np.pi, (SEEDS, robot.n))
    lam = np.full(SEEDS, 1e-3)
    p, J = robot.position_and_jacobian(q)
    err = np.linalg.norm((target - p)[:, :dims], axis=1)
    for _ in range(200):
        e, Jd = (target - p)[:, :dims], J[:, :dims, :]
        JtJ = np.einsum("sji,sjk->sik", Jd, Jd)
        g = np.einsum("sji,sj->si", Jd, e)
        dq = np.linalg.solve(JtJ + lam[:, None, None] * np.eye(robot.n), g[..., None])[..., 0]
        new = q + dq
        p_new, J_new = robot.position_and_jacobian(new)
        err_new = np.linalg.norm((target - p_new)[:, :dims], axis=1)
        better = err_new < err
        q = np.where(better[:, None], new, q)
        p = np.where(better[:, None], p_new, p)
        J = np.where(better[:, None, None], J_new, J)
        err = np.where(better, err_new, err)
        lam = np.where(better, np.maximum(lam / 10, 1e-12), lam * 10)
        if np.all((err <= 1e-16 * (1 + np.abs(target).max())) | (lam > 1e8)):
            break
    smin = np.linalg.svd(J[:, :dims, :], compute_uv=False)[:, -1]
    return q[(err <= 1e-8 * smin) & (smin > 1e-10)]


def joint_distance(a, b, revolute, skip=()):
    d = np.asarray(a, float) - np.asarray(b, float)
    d = np.where(revolute, np.angle(np.exp(1j * d)), d)
    return max((abs(x) for i, x in enumerate(d) if i not in skip), default=0.0)


def check(sols, robot, target, reach, revolute, length, dims=3, seed=0, jac_rows=3):
    assert len(sols) >= 1
    for s in sols:
        err = np.abs(robot.position(s.as_array())[:dims] - target[:dims]).max()
        assert err <= EXACT_TOL * reach, (s, err)
        J = robot.position_jacobian(s.as_array())[:jac_rows]
        m = float(singularity_measure(J, length, revolute))
        assert np.isclose(m, s.measure, rtol=1e-6, atol=1e-15)
        assert s.singular == (bool(s.free_joints) or s.measure <= SINGULAR_TOL)
    for qn in multistart(robot, target, np.random.default_rng(seed), dims):
        d = min(joint_distance(qn, s.q, revolute, s.free_joints) for s in sols)
        assert d <= MATCH_TOL, (qn, sols)


@settings(max_examples=40, deadline=None)
@given(q1=angle, q2=near_set(0.0, np.pi, -np.pi), l1=st.floats(0.2, 2.0),
       ratio=st.sampled_from([1.0, 0.5, 1.7, 0.1]), seed=st.integers(0, 999))
def test_planar_2r_complete_and_exact(q1, q2, l1, ratio, seed):
    l2 = l1 * ratio
    robot = planar_2r(l1, l2)
    target = robot.position([q1, q2])
    sols = ik_planar_2r(target, l1, l2)
    check(sols, robot, target, l1 + l2, (True, True), l1 + l2, dims=2, seed=seed, jac_rows=2)
    if abs(np.sin(q2)) > 1e-4:
        assert len(sols) == 2 and not sols.singular


@settings(max_examples=40, deadline=None)
@given(q1=angle, q2=angle, q3=near_set(0.0, np.pi, -np.pi), a3=st.sampled_from([0.5, 0.3, 0.8]),
       axis=st.sampled_from([None, 0.0, 1e-9, -1e-8]), seed=st.integers(0, 999))
def test_spatial_3r_complete_and_exact(q1, q2, q3, a3, axis, seed):
    d1, a2 = 0.7, 0.5
    robot = spatial_3r(d1, a2, a3)
    if axis is not None:         # put the wrist on / near the axis of joint 1
        q2 = np.pi / 2 - np.arctan2(a3 * np.sin(q3), a2 + a3 * np.cos(q3))   # rho = 0
    target = robot.position([q1, q2, q3])
    if axis is not None:
        target = target * [0, 0, 1] + [axis * np.cos(q1), axis * np.sin(q1), 0]
    sols = ik_spatial_3r(target, d1, a2, a3)
    check(sols, robot, target, a2 + a3 + d1, (True,) * 3, a2 + a3, seed=seed)
    rho = np.hypot(*target[:2])
    if rho > 1e-4 and abs(np.sin(q3)) > 1e-4:
        assert len(sols) == 4 and not sols.singular


@settings(max_examples=40, deadline=None)
@given(q1=angle, q2=st.floats(-1, 1), q3=st.one_of(st.floats(-1, 1), near),
       seed=st.integers(0, 999))
def test_cylindrical_complete_and_exact(q1, q2, q3, seed):
    robot = cylindrical()
    target = robot.position([q1, q2, q3])
    sols = ik_cylindrical(target)
    check(sols, robot, target, 1.0, (True, False, False), CYLINDRICAL_LENGTH, seed=seed)
    assert len(sols) == (1 if target[0] == target[1] == 0 else 2)


@settings(max_examples=40, deadline=None)
@given(x=st.floats(-3, 3), y=st.floats(-3, 3),
       a=st.one_of(angle, st.floats(-1e17, 1e17)), ell=st.floats(0.01, 5))
def test_ppr_unique_and_exact(x, y, a, ell):
    sols = ik_ppr([x, y, a], ell)
    assert len(sols) == 1 and not sols.singular
    pose = ppr_fk(sols[0].as_array(), ell)
    assert np.abs(pose[:2] - [x, y]).max() <= 1e-15 * max(1, abs(x), abs(y), ell) * 8
    assert abs(np.sin(pose[2]) - np.sin(a)) < 1e-15 and abs(np.cos(pose[2]) - np.cos(a)) < 1e-15


@settings(max_examples=40, deadline=None)
@given(q=st.tuples(angle, angle), lo=st.tuples(st.floats(-7, 7), st.floats(-7, 7)),
       width=st.tuples(st.floats(0, 7), st.floats(0, 7)))
def test_limits_are_windows_modulo_2pi(q, lo, width):
    lim = JointLimits(lo, tuple(a + w for a, w in zip(lo, width)))
    sols = ik_planar_2r(planar_2r(1.0, 0.7).position(q), 1.0, 0.7, lim)
    for s in sols:
        admissible = all(
            any(lo_i - 1e-12 <= x + 2 * np.pi * k <= hi_i + 1e-12 for k in range(-3, 4))
            for x, lo_i, hi_i in zip(s.q, lim.lower, lim.upper))
        assert s.within_limits == admissible
        if s.within_limits:
            assert lim.contains(s.q)
