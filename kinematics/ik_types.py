r"""Results of inverse kinematics: joint limits, one solution, all solutions.

Revolute joints and :math:`2\pi`
--------------------------------
A revolute joint's limits ``[lower, upper]`` are a window on the circle: an
angle is within limits if **some** :math:`q + 2k\pi` lies in the window, and
the solution is then returned as that representative (so ``q1 in [0, 2 pi]``
gives :math:`q_1 = 3\pi/2`, not :math:`-\pi/2`).  Without limits, angles are
wrapped to :math:`(-\pi, \pi]`.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from .errors import InvalidInputError
from .validation import angle_in_window, as_array, nonnegative, wrap_angle

#: Slack [rad or m] when testing a joint value against its limits: limits
#: typed as decimals (e.g. 5 pi / 6 rounded) must admit the solution computed
#: at that exact value; 1e-12 is ~4500 ulps of pi.
LIMIT_TOL = 1e-12

#: Two solutions closer than this (max-norm, after wrapping) are one.
DEDUP_TOL = 1e-12


@dataclass(frozen=True)
class JointLimits:
    r"""Box limits ``lower <= q <= upper`` (radians or metres per joint).

    For revolute joints the window is taken modulo :math:`2\pi` by the IK
    solvers (see the module docstring); :meth:`contains` is the plain box test.

    Parameters
    ----------
    lower, upper : sequence of float
        Finite bounds, one per joint, ``lower <= upper``.

    Raises
    ------
    InvalidInputError
        If the bounds are not finite, have different lengths, are empty or
        ``lower > upper`` somewhere.
    """

    lower: tuple[float, ...]
    upper: tuple[float, ...]

    def __post_init__(self):
        lo = as_array("lower", self.lower, shape=(None,))
        hi = as_array("upper", self.upper, shape=(lo.size,))
        if lo.size == 0:
            raise InvalidInputError("lower: expected at least one joint")
        if np.any(lo > hi):
            raise InvalidInputError(f"JointLimits: lower {lo} exceeds upper {hi}")
        object.__setattr__(self, "lower", tuple(float(x) for x in lo))
        object.__setattr__(self, "upper", tuple(float(x) for x in hi))

    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self.lower)

    def contains(self, q, tol: float = LIMIT_TOL) -> bool:
        r"""Plain box test ``lower - tol <= q <= upper + tol`` (no :math:`2\pi` shift).

        Parameters
        ----------
        q : array_like, shape (n,)
            Joint values.
        tol : float, optional
            Slack, >= 0.

        Returns
        -------
        bool
            Whether every joint is inside its bounds.

        Raises
        ------
        InvalidInputError
            If ``q`` has the wrong shape or a non-finite entry, or ``tol`` < 0.
        """
        q = as_array("q", q, shape=(self.n,))
        tol = nonnegative("tol", tol)
        return all(lo - tol <= x <= hi + tol for x, lo, hi in zip(q, self.lower, self.upper))

    def admit(self, q, revolute, tol: float = LIMIT_TOL):
        r"""The representative of ``q`` within the limits, revolute joints mod :math:`2\pi`.

        Parameters
        ----------
        q : array_like, shape (n,)
            Joint values.
        revolute : sequence of bool, length n
            Which joints are revolute.
        tol : float, optional
            Slack, >= 0.

        Returns
        -------
        q : tuple of float
            Revolute joints moved into their window where possible (else
            wrapped to :math:`(-\pi, \pi]`); prismatic ones unchanged.
        ok : bool
            Whether every joint is within its limits.

        Raises
        ------
        InvalidInputError
            If ``q`` or ``revolute`` has the wrong length, or ``tol`` < 0.
        """
        q = as_array("q", q, shape=(self.n,))
        if len(revolute) != self.n:
            raise InvalidInputError(f"revolute: expected {self.n} flags, got {revolute!r}")
        tol = nonnegative("tol", tol)
        out, ok = [], True
        for x, lo, hi, rev in zip(q, self.lower, self.upper, revolute):
            if rev:
                r = angle_in_window(x, lo, hi, tol)
                ok &= r is not None
                out.append(wrap_angle(float(x)) if r is None else r)
            else:
                ok &= lo - tol <= x <= hi + tol
                out.append(float(x))
        return tuple(out), bool(ok)


class SolutionList(tuple):
    r"""A tuple of :class:`IKSolution`; calling it returns a list (old API).

    ``IKSolutions.within_limits`` used to be a method; it is now a property
    like ``IKSolution.within_limits``.  Calling the result still works for
    existing code and emits a :class:`DeprecationWarning`.

    Parameters
    ----------
    iterable : iterable of IKSolution
        The selected solutions.
    """

    def __call__(self):
        """Old spelling ``sols.within_limits()``: the same solutions as a list.

        Returns
        -------
        list of IKSolution
            The selected solutions.
        """
        warnings.warn("IKSolutions.within_limits is a property now; drop the '()'",
                      DeprecationWarning, stacklevel=2)
        return list(self)


@dataclass(frozen=True)
class IKSolution:
    r"""One inverse-kinematics solution.

    Parameters
    ----------
    q : tuple of float
        Joint values; revolute joints inside their limit window if possible,
        else in :math:`(-\pi, \pi]`.  A free joint holds a representative of
        its admissible interval (0 when the interval contains 0).
    within_limits : bool or None, optional
        ``None`` when no limits were given.
    singular : bool, optional
        ``measure <= SINGULAR_TOL`` or some joint is free.
    free_joints : tuple of int, optional
        Joints (0-based) undetermined at this singular configuration.
    free_intervals : tuple of (float, float), optional
        For each free joint, the interval of values that solve the problem
        within limits (the limit window; :math:`(-\pi, \pi]` without limits).
    measure : float, optional
        :func:`~kinematics.singularity.singularity_measure` at ``q``.
    """

    q: tuple[float, ...]
    within_limits: bool | None = None
    singular: bool = False
    free_joints: tuple[int, ...] = ()
    free_intervals: tuple[tuple[float, float], ...] = ()
    measure: float = math.inf

    def as_array(self) -> np.ndarray:
        """The joint vector.

        Returns
        -------
        numpy.ndarray
            ``q`` as a float array, shape ``(n,)``.
        """
        return np.array(self.q)


@dataclass(frozen=True)
class IKSolutions:
    r"""All solutions of one IK problem, with a status message.

    Parameters
    ----------
    solutions : tuple of IKSolution
        Every solution (all branches), limits or not.
    target : tuple of float
        The target as given.
    message : str, optional
        What was found.
    limits : JointLimits or None, optional
        The limits the solutions were tested against.
    """

    solutions: tuple[IKSolution, ...]
    target: tuple[float, ...]
    message: str = ""
    limits: JointLimits | None = field(default=None, repr=False)

    def __len__(self) -> int:
        return len(self.solutions)

    def __iter__(self):
        return iter(self.solutions)

    def __getitem__(self, i) -> IKSolution:
        return self.solutions[i]

    @property
    def singular(self) -> bool:
        """True if any solution is singular."""
        return any(s.singular for s in self.solutions)

    @property
    def within_limits(self) -> SolutionList:
        """The solutions that satisfy the limits (all of them if none were given)."""
        return SolutionList(s for s in self.solutions if s.within_limits is not False)

    def as_array(self) -> np.ndarray:
        """All joint vectors.

        Returns
        -------
        numpy.ndarray
            Shape ``(len(self), n)``.
        """
        return np.array([s.q for s in self.solutions]).reshape(len(self), -1)


def as_limits(limits, n: int) -> JointLimits | None:
    r"""Normalise the ``limits`` argument of the IK solvers.

    Parameters
    ----------
    limits : JointLimits, sequence of (lower, upper) pairs, or None
        The limits.
    n : int
        Number of joints of the robot.

    Returns
    -------
    JointLimits or None
        The limits.

    Raises
    ------
    InvalidInputError
        If ``limits`` is of another type, has the wrong number of joints or
        invalid bounds.
    """
    if limits is None:
        return None
    if not isinstance(limits, JointLimits):
        bad = InvalidInputError(
            f"limits: expected JointLimits or {n} (lower, upper) pairs, got {limits!r}")
        if isinstance(limits, (str, bytes)):
            raise bad
        try:
            pairs = as_array("limits", limits, shape=(None, 2))
        except InvalidInputError as exc:
            raise bad from exc
        limits = JointLimits(tuple(pairs[:, 0]), tuple(pairs[:, 1]))
    if limits.n != n:
        raise InvalidInputError(f"limits: expected {n} joints, got {limits.n}")
    return limits


def collect(candidates, target, limits, revolute, measure, free=(), message="") -> IKSolutions:
    r"""Build an :class:`IKSolutions` from raw candidate joint vectors.

    Parameters
    ----------
    candidates : iterable of sequence of float
        Joint vectors (any angle representative).
    target : sequence of float
        The target, stored in the result.
    limits : JointLimits or None
        Limits to test (revolute joints modulo :math:`2\pi`).
    revolute : sequence of bool
        Which joints are revolute.
    measure : callable
        ``q -> singularity measure`` (see :mod:`kinematics.singularity`).
    free : tuple of int, optional
        Joints left undetermined (same for every candidate).
    message : str, optional
        Status message.

    Returns
    -------
    IKSolutions
        Deduplicated solutions with limits, singular flags and free intervals.

    Raises
    ------
    InvalidInputError
        If a candidate has the wrong length.
    """
    from .singularity import SINGULAR_TOL

    sols, seen = [], []
    for cand in candidates:
        q = [float(x) for x in cand]
        intervals = []
        for i in free:
            if limits is None:
                lo, hi = (-math.pi, math.pi) if revolute[i] else (-math.inf, math.inf)
            else:
                lo, hi = limits.lower[i], limits.upper[i]
            intervals.append((lo, hi))
            q[i] = min(max(0.0, lo), hi)
        if limits is None:
            q = tuple(wrap_angle(x) if r else x for x, r in zip(q, revolute))
            within = None
        else:
            q, within = limits.admit(q, revolute)
        if any(max(abs(a - b) for a, b in zip(q, s)) <= DEDUP_TOL for s in seen):
            continue
        seen.append(q)
        m = float(measure(np.array(q)))
        sols.append(IKSolution(q, within, bool(free) or m <= SINGULAR_TOL, tuple(free),
                               tuple(intervals), m))
    return IKSolutions(tuple(sols), tuple(float(x) for x in target), message, limits)
