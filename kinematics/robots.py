r"""Classic small robots (planar 2R, PPR, cylindrical, spatial 3R) as parametrised models,
with their closed forms.

No problem data lives here: every factory takes the geometric data as
arguments.  The closed-form Jacobians are checked in the tests against casadi
AD, the geometric Jacobian and finite differences.  Well-known industrial arms
(UR5, Puma 560, Stanford) are in :mod:`kinematics.arms`.
"""

from __future__ import annotations

import numpy as np

from .dh import DHJoint, DHTable
from .validation import as_array, finite, positive

_Q = """    q : array_like, shape (..., {n})
        Joint values, batched over leading axes."""


def _doc(f):
    f.__doc__ = f.__doc__.replace("{Q2}", _Q.format(n=2)).replace("{Q3}", _Q.format(n=3))
    return f


def planar_2r(l1: float, l2: float) -> DHTable:
    r"""2R planar arm, links ``l1``, ``l2`` [m] (exercise 3).

    Parameters
    ----------
    l1, l2 : float
        Link lengths [m], positive.

    Returns
    -------
    DHTable
        Rows ``(alpha=0, a=l_i, d=0, theta=0)``, both revolute.

    Raises
    ------
    InvalidInputError
        If a length is not positive and finite.
    """
    l1, l2 = positive("l1", l1), positive("l2", l2)
    return DHTable((DHJoint(alpha=0, a=l1, d=0, theta=0, kind="R"),
                    DHJoint(alpha=0, a=l2, d=0, theta=0, kind="R")), "2R planar")


def cylindrical() -> DHTable:
    r"""3-dof cylindrical robot R-P-P of exercise 2, D-H Table 2.

    Returns
    -------
    DHTable
        Joint 1 revolute about the vertical axis, joint 2 vertical prismatic,
        joint 3 radial prismatic.
    """
    return DHTable((DHJoint(alpha=0, a=0, d=0, theta=0, kind="R"),
                    DHJoint(alpha=np.pi / 2, a=0, d=0, theta=np.pi / 2, kind="P"),
                    DHJoint(alpha=0, a=0, d=0, theta=0, kind="P")), "cylindrical RPP")


def spatial_3r(d1: float, a2: float, a3: float) -> DHTable:
    r"""3R spatial (elbow) arm of exercise 4, Table 1 with lengths as arguments.

    Parameters
    ----------
    d1 : float
        Shoulder height [m], any finite value.
    a2, a3 : float
        Upper and lower arm lengths [m], positive.

    Returns
    -------
    DHTable
        Rows ``(pi/2, 0, d1, 0)``, ``(0, a2, 0, 0)``, ``(0, a3, 0, 0)``.

    Raises
    ------
    InvalidInputError
        If ``d1`` is not finite or a length is not positive and finite.
    """
    d1 = finite("d1", d1)
    a2, a3 = positive("a2", a2), positive("a3", a3)
    return DHTable((DHJoint(alpha=np.pi / 2, a=0, d=d1, theta=0, kind="R"),
                    DHJoint(alpha=0, a=a2, d=0, theta=0, kind="R"),
                    DHJoint(alpha=0, a=a3, d=0, theta=0, kind="R")), "3R spatial")


# --------------------------------------------------------------------- PPR
@_doc
def ppr_fk(q, ell: float) -> np.ndarray:
    r"""PPR planar robot: pose ``(px, py, alpha)`` from ``q (..., 3)`` (exercise 1).

    :math:`p_x = q_1 + \ell\cos q_3,\ p_y = q_2 + \ell \sin q_3,\ \alpha = q_3`.

    Parameters
    ----------
{Q3}
    ell : float
        Length of the last link [m], positive.

    Returns
    -------
    numpy.ndarray
        Poses, shape ``(..., 3)``.

    Raises
    ------
    InvalidInputError
        If ``q`` is invalid or ``ell`` is not positive and finite.
    """
    q = as_array("q", q, trailing=(3,))
    ell = positive("ell", ell)
    return np.stack([q[..., 0] + ell * np.cos(q[..., 2]),
                     q[..., 1] + ell * np.sin(q[..., 2]), q[..., 2]], -1)


# ---------------------------------------------------------------------- 2R
@_doc
def planar_2r_fk(q, l1: float, l2: float) -> np.ndarray:
    r"""2R planar position, eq. (12) of exercise 3.

    Parameters
    ----------
{Q2}
    l1, l2 : float
        Link lengths [m], positive.

    Returns
    -------
    numpy.ndarray
        Positions, shape ``(..., 2)``.

    Raises
    ------
    InvalidInputError
        If ``q`` is invalid or a length is not positive and finite.
    """
    q = as_array("q", q, trailing=(2,))
    l1, l2 = positive("l1", l1), positive("l2", l2)
    q1, q12 = q[..., 0], q[..., 0] + q[..., 1]
    return np.stack([l1 * np.cos(q1) + l2 * np.cos(q12),
                     l1 * np.sin(q1) + l2 * np.sin(q12)], -1)


@_doc
def planar_2r_jacobian(q, l1: float, l2: float) -> np.ndarray:
    r"""2R planar Jacobian, eq. (13) of exercise 3.

    Parameters
    ----------
{Q2}
    l1, l2 : float
        Link lengths [m], positive.

    Returns
    -------
    numpy.ndarray
        Jacobians, shape ``(..., 2, 2)``.

    Raises
    ------
    InvalidInputError
        If ``q`` is invalid or a length is not positive and finite.
    """
    q = as_array("q", q, trailing=(2,))
    l1, l2 = positive("l1", l1), positive("l2", l2)
    q1, q12 = q[..., 0], q[..., 0] + q[..., 1]
    s1, c1, s12, c12 = np.sin(q1), np.cos(q1), np.sin(q12), np.cos(q12)
    return np.stack([np.stack([-l1 * s1 - l2 * s12, -l2 * s12], -1),
                     np.stack([l1 * c1 + l2 * c12, l2 * c12], -1)], -2)


@_doc
def planar_2r_det(q, l1: float, l2: float) -> np.ndarray:
    r""":math:`\det J = l_1 l_2 \sin q_2`: singular iff :math:`q_2 \in \{0, \pi\}`.

    Parameters
    ----------
{Q2}
    l1, l2 : float
        Link lengths [m], positive.

    Returns
    -------
    numpy.ndarray
        Determinants [m^2], shape ``(...)``.

    Raises
    ------
    InvalidInputError
        If ``q`` is invalid or a length is not positive and finite.
    """
    q = as_array("q", q, trailing=(2,))
    l1, l2 = positive("l1", l1), positive("l2", l2)
    return l1 * l2 * np.sin(q[..., 1])


# ------------------------------------------------------------- cylindrical
@_doc
def cylindrical_jacobian(q) -> np.ndarray:
    r"""Eq. (9) of exercise 2: Jacobian of the point P.

    Parameters
    ----------
{Q3}

    Returns
    -------
    numpy.ndarray
        Jacobians, shape ``(..., 3, 3)``.

    Raises
    ------
    InvalidInputError
        If ``q`` is invalid.
    """
    q = as_array("q", q, trailing=(3,))
    c1, s1, q3 = np.cos(q[..., 0]), np.sin(q[..., 0]), q[..., 2]
    z, o = np.zeros_like(c1), np.ones_like(c1)
    return np.stack([np.stack([-q3 * s1, z, c1], -1),
                     np.stack([q3 * c1, z, s1], -1),
                     np.stack([z, o, z], -1)], -2)


@_doc
def cylindrical_det(q) -> np.ndarray:
    r""":math:`\det J = q_3`: singular iff :math:`q_3 = 0` (exercise 2d).

    Parameters
    ----------
{Q3}

    Returns
    -------
    numpy.ndarray
        Determinants [m], shape ``(...)``.

    Raises
    ------
    InvalidInputError
        If ``q`` is invalid.
    """
    q = as_array("q", q, trailing=(3,))
    return q[..., 2].copy()


# ---------------------------------------------------------------------- 3R
@_doc
def spatial_3r_jacobian(q, a2: float, a3: float) -> np.ndarray:
    r"""Eq. (25) of exercise 4: position Jacobian of the 3R arm.

    Parameters
    ----------
{Q3}
    a2, a3 : float
        Arm lengths [m], positive.

    Returns
    -------
    numpy.ndarray
        Jacobians, shape ``(..., 3, 3)``.

    Raises
    ------
    InvalidInputError
        If ``q`` is invalid or a length is not positive and finite.
    """
    q = as_array("q", q, trailing=(3,))
    a2, a3 = positive("a2", a2), positive("a3", a3)
    q1, q2, q23 = q[..., 0], q[..., 1], q[..., 1] + q[..., 2]
    c1, s1 = np.cos(q1), np.sin(q1)
    rho = a2 * np.cos(q2) + a3 * np.cos(q23)
    h = a2 * np.sin(q2) + a3 * np.sin(q23)
    z = np.zeros_like(c1)
    return np.stack([np.stack([-s1 * rho, -c1 * h, -a3 * c1 * np.sin(q23)], -1),
                     np.stack([c1 * rho, -s1 * h, -a3 * s1 * np.sin(q23)], -1),
                     np.stack([z, rho, a3 * np.cos(q23)], -1)], -2)


@_doc
def spatial_3r_det(q, a2: float, a3: float) -> np.ndarray:
    r""":math:`\det J = -a_2 a_3 s_3 (a_2 c_2 + a_3 c_{23})` (exercise 4).

    Parameters
    ----------
{Q3}
    a2, a3 : float
        Arm lengths [m], positive.

    Returns
    -------
    numpy.ndarray
        Determinants [m^3], shape ``(...)``.

    Raises
    ------
    InvalidInputError
        If ``q`` is invalid or a length is not positive and finite.
    """
    q = as_array("q", q, trailing=(3,))
    a2, a3 = positive("a2", a2), positive("a3", a3)
    return -a2 * a3 * np.sin(q[..., 2]) * (a2 * np.cos(q[..., 1])
                                           + a3 * np.cos(q[..., 1] + q[..., 2]))


def spatial_3r_singular_distance(p, d1: float, a2: float, a3: float) -> np.ndarray:
    r"""Cartesian distance [m] from ``p (..., 3)`` to the 3R arm's singular set.

    The singular set is the outer sphere :math:`|p - C| = a_2 + a_3`, the inner
    sphere :math:`|p - C| = |a_2 - a_3|` (both :math:`s_3 = 0`) and the axis of
    joint 1 (:math:`p_x = p_y = 0`), with :math:`C = (0, 0, d_1)`.  The value
    is the minimum of the three distances; it does not depend on the IK branch.

    Parameters
    ----------
    p : array_like, shape (..., 3)
        Points [m].
    d1 : float
        Shoulder height [m], finite.
    a2, a3 : float
        Arm lengths [m], positive.

    Returns
    -------
    numpy.ndarray
        Distances [m], shape ``(...)``.

    Raises
    ------
    InvalidInputError
        If ``p`` or ``d1`` is invalid or a length is not positive and finite.
    """
    p = as_array("p", p, trailing=(3,))
    d1 = finite("d1", d1)
    a2, a3 = positive("a2", a2), positive("a3", a3)
    r = np.linalg.norm(p - np.array([0.0, 0.0, d1]), axis=-1)
    return np.minimum.reduce([np.abs(a2 + a3 - r), np.abs(r - abs(a2 - a3)),
                              np.hypot(p[..., 0], p[..., 1])])
