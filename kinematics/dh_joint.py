r"""One row of a Denavit-Hartenberg table, and the checks of base/tool frames."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from .errors import InvalidInputError
from .transforms import is_rotation
from .validation import as_array

JointKind = Literal["R", "P"]

#: Tolerance on :math:`R^TR - I` for base and tool rotations (user-typed
#: matrices with ~10 significant digits pass, a wrong matrix does not).
FRAME_TOL = 1e-9


@dataclass(frozen=True)
class DHJoint:
    r"""One D-H row: constant parameters and the kind of joint.

    Build it by keyword, ``DHJoint(alpha=..., a=..., d=..., theta=...,
    kind="R")``: the positional order differs from Corke's toolboxes.

    Parameters
    ----------
    alpha : float
        Twist [rad] (:math:`\alpha_{i-1}` in the modified convention).
    a : float
        Link length [m] (:math:`a_{i-1}` in the modified convention).
    d : float
        Offset [m]; a prismatic joint variable is added to it.
    theta : float
        Angle [rad]; a revolute joint variable is added to it.
    kind : {"R", "P"}, optional
        Revolute (default) or prismatic.

    Raises
    ------
    InvalidInputError
        If a parameter is not a finite number or ``kind`` is not "R"/"P".
    """

    alpha: float
    a: float
    d: float
    theta: float
    kind: JointKind = "R"

    def __post_init__(self):
        if self.kind not in ("R", "P"):
            raise InvalidInputError(f"kind: must be 'R' or 'P', got {self.kind!r}")
        for name in ("alpha", "a", "d", "theta"):
            v = getattr(self, name)
            as_array(name, v, shape=())
            object.__setattr__(self, name, float(v))


def rigid_frame(name: str, T) -> np.ndarray:
    r"""Validate a base/tool transform (read-only copy; identity for ``None``).

    Parameters
    ----------
    name : str
        Argument name for messages.
    T : array_like, shape (4, 4), or None
        The transform.

    Returns
    -------
    numpy.ndarray
        A read-only 4x4 array.

    Raises
    ------
    InvalidInputError
        If ``T`` is not a finite rigid transform.
    """
    if T is None:
        return np.eye(4)
    T = as_array(name, T, shape=(4, 4)).copy()
    if not is_rotation(T[:3, :3], FRAME_TOL) or not np.array_equal(T[3], [0, 0, 0, 1.0]):
        raise InvalidInputError(
            f"{name}: expected a rigid transform (orthonormal R, last row 0 0 0 1)")
    T.flags.writeable = False
    return T
