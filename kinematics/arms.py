r"""Well-known industrial arms with their published D-H parameters (standard D-H).

From a robot to a Cartesian check of a joint path in a few lines::

    import numpy as np
    from kinematics.arms import ur5
    robot = ur5()
    path = np.linspace(np.zeros(6), [0.5, -1.0, 1.2, 0.0, 0.3, 0.0], 100)  # (100, 6)
    points = robot.position(path)          # (100, 3) tool-point positions [m]
    poses = robot.fk(path)                 # (100, 4, 4)

Every factory takes optional ``base`` and ``tool`` transforms (default
identity).  The tests compare all three with roboticstoolbox-python.
"""

from __future__ import annotations

import numpy as np

from .dh import DHJoint, DHTable

_HALF_PI = np.pi / 2

#: UR5, standard D-H as published by Universal Robots ("DH parameters for
#: calculations of kinematics and dynamics").  roboticstoolbox-python 1.x ships
#: d1 = 0.089459 instead (tested in tests/kinematics/test_oracle_rtb.py).
UR5_D = (0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823)
UR5_A = (0.0, -0.425, -0.39225, 0.0, 0.0, 0.0)
UR5_ALPHA = (_HALF_PI, 0.0, 0.0, _HALF_PI, -_HALF_PI, 0.0)

#: Puma 560 as in Corke's Robotics Toolbox (``models.DH.Puma560``): standard
#: D-H, shoulder height 0.67183 m folded into d1.
PUMA560_ROWS = (  # (alpha, a, d, theta)
    (_HALF_PI, 0.0, 0.67183, 0.0),
    (0.0, 0.4318, 0.0, 0.0),
    (-_HALF_PI, 0.0203, 0.15005, 0.0),
    (_HALF_PI, 0.0, 0.4318, 0.0),
    (-_HALF_PI, 0.0, 0.0, 0.0),
    (0.0, 0.0, 0.0, 0.0),
)

#: Stanford arm as in Corke's Robotics Toolbox (``models.DH.Stanford``):
#: joint 3 prismatic with theta = -pi/2, no wrist offset (d6 = 0).
STANFORD_ROWS = (  # (alpha, a, d, theta)
    (-_HALF_PI, 0.0, 0.412, 0.0),
    (_HALF_PI, 0.0, 0.154, 0.0),
    (0.0, 0.0203, 0.0, -_HALF_PI),
    (-_HALF_PI, 0.0, 0.0, 0.0),
    (_HALF_PI, 0.0, 0.0, 0.0),
    (0.0, 0.0, 0.0, 0.0),
)


def ur5(base=None, tool=None) -> DHTable:
    r"""Universal Robots UR5 (6R), standard D-H from the manufacturer.

    Parameters
    ----------
    base, tool : array_like, shape (4, 4), optional
        Base and tool transforms (default identity).

    Returns
    -------
    DHTable
        The arm, ``q = 0`` being UR's zero pose (arm stretched horizontally).

    Raises
    ------
    InvalidInputError
        If ``base`` or ``tool`` is not a rigid transform.
    """
    joints = tuple(DHJoint(alpha=al, a=a, d=d, theta=0.0, kind="R")
                   for al, a, d in zip(UR5_ALPHA, UR5_A, UR5_D))
    return DHTable(joints, "UR5", base=base, tool=tool)


def puma560(base=None, tool=None) -> DHTable:
    r"""Unimation Puma 560 (6R) as modelled in Corke's toolbox, standard D-H.

    Parameters
    ----------
    base, tool : array_like, shape (4, 4), optional
        Base and tool transforms (default identity).

    Returns
    -------
    DHTable
        The arm.

    Raises
    ------
    InvalidInputError
        If ``base`` or ``tool`` is not a rigid transform.
    """
    joints = tuple(DHJoint(alpha=al, a=a, d=d, theta=th, kind="R")
                   for al, a, d, th in PUMA560_ROWS)
    return DHTable(joints, "Puma 560", base=base, tool=tool)


def stanford(base=None, tool=None) -> DHTable:
    r"""Stanford arm (RRPRRR) as modelled in Corke's toolbox, standard D-H.

    Parameters
    ----------
    base, tool : array_like, shape (4, 4), optional
        Base and tool transforms (default identity).

    Returns
    -------
    DHTable
        The arm; joint 3 is prismatic.

    Raises
    ------
    InvalidInputError
        If ``base`` or ``tool`` is not a rigid transform.
    """
    joints = tuple(DHJoint(alpha=al, a=a, d=d, theta=th, kind="P" if i == 2 else "R")
                   for i, (al, a, d, th) in enumerate(STANFORD_ROWS))
    return DHTable(joints, "Stanford arm", base=base, tool=tool)
