r"""Closed-form inverse kinematics returning **all** solutions.

Every solver returns an :class:`IKSolutions`: each solution carries its joint
vector, whether it satisfies the given :class:`JointLimits` (revolute joints
modulo :math:`2\pi`), and whether it is singular by the toolkit's one rule
(:func:`~kinematics.singularity.singularity_measure` at most
:data:`~kinematics.singularity.SINGULAR_TOL`), with the joints left
undetermined there and their admissible intervals.  Targets outside the
workspace raise :class:`~kinematics.errors.UnreachableError`.

The solvers accept either bare lengths or the robot's :class:`DHTable`
(``ik_spatial_3r(p, spatial_3r(0.7, 0.5, 0.5))``).
"""

from __future__ import annotations

import math

import numpy as np

from .dh import DHTable
from .errors import InvalidInputError, UnreachableError
from .ik_types import IKSolution, IKSolutions, JointLimits, as_limits, collect
from .robots import cylindrical_jacobian, planar_2r_jacobian, spatial_3r_jacobian
from .singularity import singularity_measure
from .validation import as_array, finite, positive, wrap_angle

__all__ = ["IKSolution", "IKSolutions", "JointLimits", "REACH_TOL", "BOUNDARY_TOL",
           "CYLINDRICAL_LENGTH", "ik_ppr", "ik_cylindrical", "ik_planar_2r", "ik_spatial_3r"]

#: Targets outside the workspace by at most ``REACH_TOL`` times the reach are
#: taken as on the boundary (the forward kinematics that produced them rounds
#: to a few ulps; 1e-12 is ~4500 ulps); farther ones are unreachable.
REACH_TOL = 1e-12

#: Former name of the boundary tolerance (it was applied to the cosine and
#: lost branches near the boundary); kept for existing imports.
BOUNDARY_TOL = REACH_TOL

#: Length scale [m] of the cylindrical robot's singularity measure: it has no
#: link length, so its measure is :math:`|q_3|` / 1 m.
CYLINDRICAL_LENGTH = 1.0


class _Unreachable(Exception):
    """Internal: the planar 2R sub-problem has no solution."""


def _solve_2r(x: float, y: float, l1: float, l2: float):
    r"""All ``(q1, q2)`` of a planar 2R arm reaching ``(x, y)``, or ``None`` for q1 free.

    Scale-free and cancellation-free: with :math:`r = |p|`,
    :math:`u = (l_1+l_2)^2 - r^2 = 2 l_1 l_2 (1 - c_2)` and
    :math:`v = r^2 - (l_1-l_2)^2 = 2 l_1 l_2 (1 + c_2)` written as products,
    :math:`q_2 = \pm 2\,\mathrm{atan2}(\sqrt u, \sqrt v)` keeps full relative
    accuracy near both boundaries (no test on the cosine).
    """
    s = max(l1, l2)
    a, b = l1 / s, l2 / s
    r = math.hypot(x / s, y / s)
    rmax, rmin = a + b, abs(a - b)
    if r > rmax * (1 + REACH_TOL) or r < rmin - REACH_TOL * rmax:
        raise _Unreachable(r * s, rmin * s, rmax * s)
    if x == 0.0 and y == 0.0:                 # l1 == l2 (within REACH_TOL): q1 free
        return None
    r = min(max(r, rmin), rmax)
    u = (rmax - r) * (rmax + r)
    v = (r - rmin) * (r + rmin)
    wt = math.sqrt(u) * math.sqrt(v)          # = 2ab sin q2 (>= 0)
    q2 = 2.0 * math.atan2(math.sqrt(u), math.sqrt(v))
    base = math.atan2(y, x)
    den = 2.0 * a * (a - b) + v               # = 2a (a + b cos q2)
    out = []
    for sgn in ((1.0, -1.0) if wt > 0 else (1.0,)):
        out.append((base - math.atan2(sgn * wt, den), sgn * q2))
    return out


def _table_matches(robot: DHTable, rows, kinds: str) -> bool:
    if robot.kinds != kinds or robot.convention != "standard" or robot.has_base_or_tool:
        return False
    return all(want is None or abs(have - want) <= 1e-15
               for row, ref in zip(robot.rows(), rows) for have, want in zip(row, ref))


def _robot_or_lengths(fname, robot, others, rows, kinds, pick):
    if not isinstance(robot, DHTable):
        return None
    if any(o is not None for o in others):
        raise InvalidInputError(
            f"{fname}: give either a DHTable or the lengths, not both "
            "(pass limits=... by keyword)")
    if not _table_matches(robot, rows, kinds):
        raise InvalidInputError(
            f"robot: {robot.name!r} is not a {fname} table without base/tool "
            f"(expected rows {rows}, kinds {kinds!r}; None = any value)")
    return pick(robot.rows())


def ik_ppr(pose, ell: float, limits=None) -> IKSolutions:
    r"""PPR planar robot: pose ``(px, py, alpha)`` -> the unique ``q`` (exercise 1).

    :math:`q_1 = p_x - \ell\cos\alpha,\ q_2 = p_y - \ell\sin\alpha,\ q_3 = \alpha`,
    with :math:`q_3` reduced exactly (see :func:`~kinematics.validation.wrap_angle`),
    so even :math:`|\alpha| = 10^{17}` gives the pose to rounding.  The
    solution is unique and never singular (:math:`\det J = 1`).

    Parameters
    ----------
    pose : array_like, shape (3,)
        Target ``(px [m], py [m], alpha [rad])``.
    ell : float
        Length of the last link [m], positive.
    limits : JointLimits or sequence of 3 (lower, upper) pairs, optional
        Joint limits (joint 3 modulo :math:`2\pi`).

    Returns
    -------
    IKSolutions
        One solution.

    Raises
    ------
    InvalidInputError
        If ``pose``, ``ell`` or ``limits`` is invalid.
    """
    px, py, al = as_array("pose", pose, shape=(3,))
    ell = positive("ell", ell)
    lim = as_limits(limits, 3)
    q = [px - ell * math.cos(al), py - ell * math.sin(al), wrap_angle(float(al))]

    def measure(qq):   # pose Jacobian, the angle row times ell (a length): sigma_min 0.618
        J = np.array([[1, 0, -ell * math.sin(qq[2])], [0, 1, ell * math.cos(qq[2])],
                      [0, 0, ell]])
        return singularity_measure(J, ell, (False, False, True))
    return collect([q], (px, py, al), lim, (False, False, True), measure,
                   message="unique solution")


def ik_cylindrical(p, limits=None, robot: DHTable | None = None) -> IKSolutions:
    r"""Cylindrical robot of exercise 2b: position -> both solutions.

    :math:`q_2 = p_z`, :math:`q_3 = \pm\sqrt{p_x^2 + p_y^2}`,
    :math:`q_1 = \mathrm{atan2}(\pm p_y, \pm p_x)`.  On the axis
    (:math:`q_3 = 0`) :math:`q_1` is undetermined: one solution with
    ``free_joints=(0,)`` and its admissible interval (the limit window).
    Singular flags follow the toolkit rule with length :data:`CYLINDRICAL_LENGTH`.

    Parameters
    ----------
    p : array_like, shape (3,)
        Target point [m].
    limits : JointLimits or sequence of 3 (lower, upper) pairs, optional
        Joint limits (joint 1 modulo :math:`2\pi`).
    robot : DHTable, optional
        If given, must be :func:`~kinematics.robots.cylindrical` (checked).

    Returns
    -------
    IKSolutions
        Two solutions, or one on the axis.

    Raises
    ------
    InvalidInputError
        If ``p``, ``limits`` or ``robot`` is invalid.
    """
    px, py, pz = as_array("p", p, shape=(3,))
    if robot is not None:
        if not isinstance(robot, DHTable):
            raise InvalidInputError(f"robot: expected a DHTable, got {robot!r}")
        _robot_or_lengths("cylindrical", robot, (), [[0, 0, 0, 0], [np.pi / 2, 0, 0, np.pi / 2],
                          [0, 0, 0, 0]], "RPP", lambda rows: None)
    lim = as_limits(limits, 3)
    rev = (True, False, False)

    def measure(q):
        return singularity_measure(cylindrical_jacobian(q), CYLINDRICAL_LENGTH, rev)
    target = (px, py, pz)
    if px == 0.0 and py == 0.0:
        return collect([[0.0, pz, 0.0]], target, lim, rev, measure, free=(0,),
                       message="singular: q3 = 0, q1 undetermined (infinite solutions)")
    r = math.hypot(px, py)
    qs = [[math.atan2(py, px), pz, r], [math.atan2(-py, -px), pz, -r]]
    return collect(qs, target, lim, rev, measure, message="two solutions, q1 differing by pi")


def ik_planar_2r(p, l1, l2: float | None = None, limits=None) -> IKSolutions:
    r"""2R planar arm: position -> both elbow solutions (exercise 3).

    On the outer (:math:`|p| = l_1 + l_2`) and inner (:math:`|p| = |l_1 - l_2|`)
    workspace boundaries the two elbow branches coincide (:math:`q_2 = 0` or
    :math:`\pi`) and one singular solution is returned; elsewhere two, however
    close to the boundary (:math:`q_2 = 3\cdot10^{-5}` gives two exact ones).

    Parameters
    ----------
    p : array_like, shape (2,) or (3,)
        Target [m]; a 3-vector (as returned by ``DHTable.position``) must have
        :math:`z = 0` within ``REACH_TOL`` times the reach.
    l1 : float or DHTable
        First link length [m], positive; or the robot's table
        (:func:`~kinematics.robots.planar_2r`), then omit ``l2``.
    l2 : float, optional
        Second link length [m], positive.
    limits : JointLimits or sequence of 2 (lower, upper) pairs, optional
        Joint limits (modulo :math:`2\pi`).

    Returns
    -------
    IKSolutions
        One or two solutions.

    Raises
    ------
    InvalidInputError
        If ``p``, a length, the robot or ``limits`` is invalid.
    UnreachableError
        If the target is outside the annulus :math:`[|l_1-l_2|, l_1+l_2]` or
        off the arm's plane.
    """
    got = _robot_or_lengths("planar_2r", l1, (l2,), [[0, None, 0, 0]] * 2, "RR",
                            lambda rows: (rows[0][1], rows[1][1]))
    l1, l2 = got if got else (l1, l2)
    l1, l2 = positive("l1", l1), positive("l2", l2)
    p = as_array("p", p)
    if p.shape not in ((2,), (3,)):
        raise InvalidInputError(f"p: expected shape (2,) or (3,), got {p.shape}")
    if p.size == 3 and abs(p[2]) > REACH_TOL * (l1 + l2):
        raise UnreachableError(f"p: z = {p[2]:.6g} m, off the plane of the 2R arm (z = 0)")
    x, y = float(p[0]), float(p[1])
    lim = as_limits(limits, 2)

    def measure(q):
        return singularity_measure(planar_2r_jacobian(q, l1, l2), l1 + l2, (True, True))
    try:
        qs = _solve_2r(x, y, l1, l2)
    except _Unreachable as e:
        r, rmin, rmax = e.args
        raise UnreachableError(
            f"p: target ({x:.6g}, {y:.6g}) at distance {r:.6g} m is outside the "
            f"2R workspace annulus [{rmin:.6g}, {rmax:.6g}] m") from None
    if qs is None:
        return collect([[0.0, math.pi]], (x, y), lim, (True, True), measure, free=(0,),
                       message="singular: target at the base with l1 = l2, q1 undetermined")
    msg = "two elbow solutions" if len(qs) == 2 else \
        "unique singular solution on the workspace boundary"
    return collect(qs, (x, y), lim, (True, True), measure, message=msg)


def ik_spatial_3r(p, d1, a2: float | None = None, a3: float | None = None,
                  limits=None) -> IKSolutions:
    r"""3R spatial arm of exercise 4 (Table 1): position -> up to four solutions.

    :math:`q_1 = \mathrm{atan2}(p_y, p_x)` or :math:`\mathrm{atan2}(-p_y, -p_x)`;
    for each, the planar 2R problem in the arm plane with horizontal coordinate
    :math:`\pm\sqrt{p_x^2+p_y^2}` and vertical :math:`p_z - d_1`.  On the axis
    of joint 1, :math:`q_1` is undetermined (``free_joints=(0,)``, and also
    joint 2 at the shoulder when :math:`a_2 = a_3`).

    Parameters
    ----------
    p : array_like, shape (3,)
        Target [m].
    d1 : float or DHTable
        Shoulder height [m], finite; or the robot's table
        (:func:`~kinematics.robots.spatial_3r`), then omit ``a2`` and ``a3``.
    a2, a3 : float, optional
        Arm lengths [m], positive.
    limits : JointLimits or sequence of 3 (lower, upper) pairs, optional
        Joint limits (modulo :math:`2\pi`).

    Returns
    -------
    IKSolutions
        Four solutions, two on the shell's boundary spheres, or the singular
        family on the axis.

    Raises
    ------
    InvalidInputError
        If ``p``, a length, the robot or ``limits`` is invalid.
    UnreachableError
        If the target is outside the spherical shell
        :math:`|a_2 - a_3| \le |p - (0, 0, d_1)| \le a_2 + a_3`.
    """
    got = _robot_or_lengths("spatial_3r", d1, (a2, a3),
                            [[np.pi / 2, 0, None, 0], [0, None, 0, 0], [0, None, 0, 0]],
                            "RRR", lambda rows: (rows[0][2], rows[1][1], rows[2][1]))
    d1, a2, a3 = got if got else (d1, a2, a3)
    px, py, pz = as_array("p", p, shape=(3,))
    d1 = finite("d1", d1)
    a2, a3 = positive("a2", a2), positive("a3", a3)
    lim = as_limits(limits, 3)
    rev = (True, True, True)

    def measure(q):
        return singularity_measure(spatial_3r_jacobian(q, a2, a3), a2 + a3, rev)
    z = float(pz - d1)
    target = (px, py, pz)
    axis = px == 0.0 and py == 0.0
    rho = math.hypot(px, py)
    shoulders = [(0.0, 0.0)] if axis else \
        [(math.atan2(py, px), rho), (math.atan2(-py, -px), -rho)]
    qs = []
    try:
        for q1, h in shoulders:
            sols = _solve_2r(h, z, a2, a3)
            if sols is None:                              # at the shoulder, a2 == a3
                return collect([[0.0, 0.0, math.pi]], target, lim, rev, measure,
                               free=(0, 1), message="singular: at the shoulder with "
                               "a2 = a3, joints 1 and 2 undetermined")
            qs += [[q1, *q] for q in sols]
    except _Unreachable:
        r = math.hypot(rho, z)
        raise UnreachableError(
            f"p: target ({px:.6g}, {py:.6g}, {pz:.6g}) at distance {r:.6g} m from the "
            f"shoulder (0, 0, {d1:.6g}) is outside the 3R workspace, the spherical shell "
            f"{abs(a2 - a3):.6g} <= |p - shoulder| <= {a2 + a3:.6g} m") from None
    if axis:
        return collect(qs, target, lim, rev, measure, free=(0,),
                       message="singular: on the axis of joint 1, q1 undetermined")
    msg = "four solutions (shoulder left/right x elbow up/down)" if len(qs) == 4 else \
        "two solutions: elbow stretched or folded (workspace boundary)"
    return collect(qs, target, lim, rev, measure, message=msg)
