r"""Workspaces: membership, distance to the boundary and sampling under joint limits."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import InvalidInputError
from .ik import JointLimits
from .validation import as_array, finite, nonnegative, positive


@dataclass(frozen=True)
class SphericalShell:
    r"""The set :math:`r_{in} \le |p - C| \le r_{out}` (e.g. the 3R arm's sphere).

    For the 3R arm of exercise 4: :math:`C = (0, 0, d_1)`,
    :math:`r_{out} = a_2 + a_3`, :math:`r_{in} = |a_2 - a_3|`.

    Parameters
    ----------
    center : sequence of 3 float
        :math:`C` [m].
    r_outer : float
        Outer radius [m], positive.
    r_inner : float, optional
        Inner radius [m], ``0 <= r_inner < r_outer``.

    Raises
    ------
    InvalidInputError
        If a value is not finite or the radii are out of order.
    """

    center: tuple[float, float, float]
    r_outer: float
    r_inner: float = 0.0

    def __post_init__(self):
        c = as_array("center", self.center, shape=(3,))
        object.__setattr__(self, "center", tuple(c))
        object.__setattr__(self, "r_outer", positive("r_outer", self.r_outer))
        object.__setattr__(self, "r_inner", finite("r_inner", self.r_inner))
        if not 0 <= self.r_inner < self.r_outer:
            raise InvalidInputError(
                f"r_inner: must be in [0, r_outer), got {self.r_inner!r}")

    def distance_to_boundary(self, p) -> np.ndarray:
        r"""Signed distance [m] to the boundary: positive inside, negative outside.

        Parameters
        ----------
        p : array_like, shape (..., 3)
            Points [m].

        Returns
        -------
        numpy.ndarray
            Distances, shape ``(...)``.

        Raises
        ------
        InvalidInputError
            If ``p`` has the wrong shape or a non-finite entry.
        """
        p = as_array("p", p, trailing=(3,))
        r = np.linalg.norm(p - np.array(self.center), axis=-1)
        return np.minimum(self.r_outer - r, r - self.r_inner)

    def contains(self, p, tol: float = 0.0) -> np.ndarray:
        """Membership of each point (boundary included within ``tol``).

        Parameters
        ----------
        p : array_like, shape (..., 3)
            Points [m].
        tol : float, optional
            Slack [m], >= 0.

        Returns
        -------
        numpy.ndarray of bool
            Shape ``(...)``.

        Raises
        ------
        InvalidInputError
            If ``p`` or ``tol`` is invalid.
        """
        tol = nonnegative("tol", tol)
        return self.distance_to_boundary(p) >= -tol


def spatial_3r_workspace(d1: float, a2: float, a3: float) -> SphericalShell:
    r"""Primary workspace of the 3R arm of exercise 4 (unlimited joints).

    Parameters
    ----------
    d1 : float
        Shoulder height [m], finite.
    a2, a3 : float
        Arm lengths [m], positive.

    Returns
    -------
    SphericalShell
        Centre ``(0, 0, d1)``, radii ``a2 + a3`` and ``|a2 - a3|``.

    Raises
    ------
    InvalidInputError
        If ``d1`` is not finite or a length is not positive and finite.
    """
    d1, a2, a3 = finite("d1", d1), positive("a2", a2), positive("a3", a3)
    return SphericalShell((0.0, 0.0, float(d1)), a2 + a3, abs(a2 - a3))


def sample_joint_space(limits: JointLimits, n: int, seed: int = 0) -> np.ndarray:
    r"""``n`` configurations uniformly distributed in the joint-limit box.

    Parameters
    ----------
    limits : JointLimits
        The box.
    n : int
        Number of samples, positive.
    seed : int, optional
        Seed of numpy's default generator.

    Returns
    -------
    numpy.ndarray
        Shape ``(n, dof)``.

    Raises
    ------
    InvalidInputError
        If ``limits`` is not a JointLimits or ``n`` is not a positive integer.
    """
    if not isinstance(limits, JointLimits):
        raise InvalidInputError("limits: expected a JointLimits")
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n <= 0:
        raise InvalidInputError(f"n: must be a positive integer, got {n!r}")
    rng = np.random.default_rng(seed)
    lo, hi = np.array(limits.lower), np.array(limits.upper)
    return lo + (hi - lo) * rng.random((int(n), lo.size))


def sample_workspace(position, limits: JointLimits, n: int, seed: int = 0) -> np.ndarray:
    r"""Points of the primary workspace under joint limits (exercise 2c).

    ``position`` maps a batch ``(n, dof)`` of configurations to ``(n, 3)`` points,
    e.g. ``DHTable.position``.

    Parameters
    ----------
    position : callable
        Batched forward kinematics.
    limits : JointLimits
        Joint-limit box.
    n : int
        Number of samples, positive.
    seed : int, optional
        Seed of numpy's default generator.

    Returns
    -------
    numpy.ndarray
        Points, shape ``(n, 3)``.

    Raises
    ------
    InvalidInputError
        If ``limits`` or ``n`` is invalid, or ``position`` returns non-finite values.
    """
    return as_array("position(q)", position(sample_joint_space(limits, n, seed)))
