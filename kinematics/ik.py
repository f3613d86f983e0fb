r"""Closed-form inverse kinematics returning **all** solutions.

Every solver returns an :class:`IKSolutions`: each solution carries its joint
vector, whether it satisfies the given :class:`JointLimits`, and whether it is
singular (with the joints left undetermined there).  Targets outside the
workspace raise :class:`~kinematics.errors.UnreachableError`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .errors import InvalidInputError, UnreachableError
from .validation import as_array, positive, wrap_angle

#: Relative tolerance used to recognise workspace-boundary targets.
BOUNDARY_TOL = 1e-9


@dataclass(frozen=True)
class JointLimits:
    r"""Box limits ``lower <= q <= upper`` (radians or metres per joint)."""

    lower: tuple[float, ...]
    upper: tuple[float, ...]

    def __post_init__(self):
        lo = as_array("lower", self.lower, shape=(None,))
        hi = as_array("upper", self.upper, shape=(lo.size,))
        if np.any(lo > hi):
            raise InvalidInputError(f"JointLimits: lower {lo} exceeds upper {hi}")
        object.__setattr__(self, "lower", tuple(lo))
        object.__setattr__(self, "upper", tuple(hi))

    def contains(self, q, tol: float = 1e-12) -> bool:
        q = as_array("q", q, shape=(len(self.lower),))
        return all(lo - tol <= x <= hi + tol for x, lo, hi in zip(q, self.lower, self.upper))


@dataclass(frozen=True)
class IKSolution:
    r"""One inverse-kinematics solution.

    ``within_limits`` is ``None`` when no limits were given.  A singular
    solution lists in ``free_joints`` the joints whose value is undetermined
    (the returned value there is a representative, 0).
    """

    q: tuple[float, ...]
    within_limits: bool | None = None
    singular: bool = False
    free_joints: tuple[int, ...] = ()

    def as_array(self) -> np.ndarray:
        return np.array(self.q)


@dataclass(frozen=True)
class IKSolutions:
    r"""All solutions of one IK problem, with a status message."""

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
        return any(s.singular for s in self.solutions)

    def within_limits(self) -> list[IKSolution]:
        """The solutions that satisfy the limits (all of them if none were given)."""
        return [s for s in self.solutions if s.within_limits is not False]

    def as_array(self) -> np.ndarray:
        return np.array([s.q for s in self.solutions]).reshape(len(self), -1)


def _collect(qs, target, limits, singular=False, free=(), message="") -> IKSolutions:
    sols, seen = [], []
    for q in qs:
        q = tuple(float(x) for x in q)
        if any(max(abs(a - b) for a, b in zip(q, s)) <= 1e-12 for s in seen):
            continue
        seen.append(q)
        within = None if limits is None else limits.contains(q)
        sols.append(IKSolution(q, within, singular, tuple(free)))
    return IKSolutions(tuple(sols), tuple(float(x) for x in target), message, limits)


def _limits(limits, n):
    if limits is None or isinstance(limits, JointLimits):
        if limits is not None and len(limits.lower) != n:
            raise InvalidInputError(f"limits: expected {n} joints, got {len(limits.lower)}")
        return limits
    lo, hi = zip(*limits)
    return _limits(JointLimits(lo, hi), n)


def ik_ppr(pose, ell: float, limits=None) -> IKSolutions:
    r"""PPR planar robot: pose ``(px, py, alpha)`` -> the unique ``q`` (exercise 1).

    :math:`q_1 = p_x - \ell\cos\alpha,\ q_2 = p_y - \ell\sin\alpha,\ q_3 = \alpha`
    (with :math:`q_3` wrapped to :math:`(-\pi, \pi]`).  The solution is unique
    and never singular: the prismatic joints cover the plane.
    """
    px, py, al = as_array("pose", pose, shape=(3,))
    ell = positive("ell", ell)
    q = [px - ell * np.cos(al), py - ell * np.sin(al), wrap_angle(al)]
    return _collect([q], (px, py, al), _limits(limits, 3), message="unique solution")


def ik_cylindrical(p, limits=None) -> IKSolutions:
    r"""Cylindrical robot of exercise 2b: position -> both solutions.

    :math:`q_2 = p_z`, :math:`q_3 = \pm\sqrt{p_x^2 + p_y^2}`,
    :math:`q_1 = \mathrm{atan2}(p_y/q_3, p_x/q_3)`.  On the axis
    (:math:`q_3 = 0`) the configuration is singular and :math:`q_1` is
    undetermined: one solution is returned with ``free_joints=(0,)``.
    """
    px, py, pz = as_array("p", p, shape=(3,))
    lim = _limits(limits, 3)
    r = float(np.hypot(px, py))
    if r == 0.0:
        return _collect([[0.0, pz, 0.0]], (px, py, pz), lim, singular=True, free=(0,),
                        message="singular: q3 = 0, q1 undetermined (infinite solutions)")
    qs = [[wrap_angle(np.arctan2(py / q3, px / q3)), pz, q3] for q3 in (r, -r)]
    near = r <= BOUNDARY_TOL
    return _collect(qs, (px, py, pz), lim, singular=near,
                    message="two solutions, q1 differing by pi" + (
                        " (within BOUNDARY_TOL of the singular axis)" if near else ""))


def _ik_2r_planar(x: float, y: float, l1: float, l2: float):
    """Return (list of q, on_boundary, q1_free) or raise UnreachableError."""
    r2 = x * x + y * y
    c2 = (r2 - l1 * l1 - l2 * l2) / (2 * l1 * l2)
    rmin, rmax = abs(l1 - l2), l1 + l2
    if abs(c2) > 1 + BOUNDARY_TOL:
        raise UnreachableError(
            f"target ({x:.6g}, {y:.6g}) at distance {np.sqrt(r2):.6g} m is outside the "
            f"2R workspace annulus [{rmin:.6g}, {rmax:.6g}] m")
    if abs(c2) >= 1 - BOUNDARY_TOL:
        q2 = 0.0 if c2 > 0 else np.pi
        if r2 <= (BOUNDARY_TOL * rmax) ** 2:     # l1 == l2, target at the base: q1 free
            return [[0.0, np.pi]], True, True
        q1 = np.arctan2(y, x) if (c2 > 0 or l1 >= l2) else np.arctan2(-y, -x)
        return [[wrap_angle(q1), q2]], True, False
    out = []
    for s2 in (np.sqrt(1 - c2 * c2), -np.sqrt(1 - c2 * c2)):
        q2 = np.arctan2(s2, c2)
        q1 = np.arctan2(y, x) - np.arctan2(l2 * s2, l1 + l2 * c2)
        out.append([wrap_angle(q1), q2])
    return out, False, False


def ik_planar_2r(p, l1: float, l2: float, limits=None) -> IKSolutions:
    r"""2R planar arm: position -> both elbow solutions (exercise 3).

    On the outer (:math:`|p| = l_1 + l_2`) and inner (:math:`|p| = |l_1 - l_2|`)
    workspace boundaries the solution is unique (:math:`q_2 = 0` or
    :math:`\pi`) and singular.  Angles in :math:`(-\pi, \pi]`.
    """
    x, y = as_array("p", p, shape=(2,))
    l1, l2 = positive("l1", l1), positive("l2", l2)
    qs, boundary, free = _ik_2r_planar(x, y, l1, l2)
    if free:
        return _collect(qs, (x, y), _limits(limits, 2), singular=True, free=(0,),
                        message="singular: target at the base with l1 = l2, q1 undetermined")
    msg = "unique singular solution on the workspace boundary" if boundary \
        else "two elbow solutions"
    return _collect(qs, (x, y), _limits(limits, 2), singular=boundary, message=msg)


def ik_spatial_3r(p, d1: float, a2: float, a3: float, limits=None) -> IKSolutions:
    r"""3R spatial arm of exercise 4 (Table 1): position -> up to four solutions.

    :math:`q_1 = \mathrm{atan2}(p_y, p_x)` or that plus :math:`\pi`; for each,
    the planar 2R problem in the arm plane with horizontal coordinate
    :math:`\pm\sqrt{p_x^2+p_y^2}` and vertical :math:`p_z - d_1`.  On the axis
    of joint 1, :math:`q_1` is undetermined (singular, ``free_joints=(0,)``).
    """
    px, py, pz = as_array("p", p, shape=(3,))
    a2, a3 = positive("a2", a2), positive("a3", a3)
    lim = _limits(limits, 3)
    rho = float(np.hypot(px, py))
    z = pz - float(d1)
    if rho == 0.0:
        sols, _, q2_free = _ik_2r_planar(0.0, z, a2, a3)
        free = (0, 1) if q2_free else (0,)
        return _collect([[0.0, *q] for q in sols], (px, py, pz), lim, singular=True,
                        free=free, message=f"singular: on the axis of joint 1, joints "
                        f"{[i + 1 for i in free]} undetermined")
    qs, boundary = [], False
    for q1, h in ((np.arctan2(py, px), rho), (np.arctan2(py, px) + np.pi, -rho)):
        sols, b, _ = _ik_2r_planar(h, z, a2, a3)
        boundary |= b
        qs += [[wrap_angle(q1), *q] for q in sols]
    msg = "two singular solutions on the workspace boundary" if boundary \
        else "four solutions (shoulder left/right x elbow up/down)"
    return _collect(qs, (px, py, pz), lim, singular=boundary, message=msg)
