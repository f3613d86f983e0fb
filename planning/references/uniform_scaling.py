r"""Uniform time scaling: the exact minimum time of a path with a given timing law.

Uniform scaling of a path-timing pair by :math:`T` divides velocities by
:math:`T`, accelerations by :math:`T^2` and jerks by :math:`T^3`, so the
smallest feasible :math:`T` follows from the peaks at :math:`T = 1`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..bounds import JointBounds
from ..errors import InvalidInputError
from ..feasibility import ORDER_NAMES, peak
from ..results import Status
from ..timing import TimingLaw
from ..trajectory import PathTrajectory


@dataclass(frozen=True)
class UniformScalingResult:
    r"""Minimum uniform-scaling time and what binds there."""

    T: float
    binding_joint: int
    binding_kind: str
    t_binding: float
    per_order: dict
    status: Status = Status.OPTIMAL
    message: str = ""


def min_uniform_time(path, timing: TimingLaw, bounds: JointBounds) -> UniformScalingResult:
    r"""Exact smallest :math:`T` at which every bound of ``bounds`` holds.

    :math:`T = \max_i \max(P^v_i/V_i, \sqrt{P^a_i/A_i}, \sqrt[3]{P^j_i/J_i})` with
    :math:`P^{(k)}_i` the exact peaks of the trajectory with :math:`T = 1`.

    Raises
    ------
    InvalidInputError
        Bounds of another joint count, or a path that does not move.
    """
    if not isinstance(bounds, JointBounds):
        raise InvalidInputError("bounds: expected JointBounds")
    bounds.check_dof(path.dof)
    unit = PathTrajectory(path, timing, 1.0)
    best = (0.0, 0, "velocity", 0.0)
    per_order = {}
    for order in (1, 2, 3):
        lim = bounds.by_order(order)
        if not np.any(np.isfinite(lim)):
            continue
        times = []
        for j in range(unit.dof):
            if not np.isfinite(lim[j]):
                continue
            p = peak(unit, order, j)
            T = (p.value / lim[j]) ** (1.0 / order)
            times.append(T)
            if T > best[0]:
                best = (T, j, ORDER_NAMES[order], p.t)
        per_order[ORDER_NAMES[order]] = max(times)
    T = best[0]
    if not T > 0:
        raise InvalidInputError("path: the path does not move (every joint derivative is 0)")
    return UniformScalingResult(float(T), best[1], best[2], float(best[3] * T), per_order,
                                Status.OPTIMAL, f"binding: joint {best[1]} {best[2]}")


def scale_to_bounds(traj, report):
    r"""Uniformly slow ``traj`` down so that every bound of a verifier ``report`` holds.

    With peak ratios :math:`r_v, r_a, r_j` (peak/bound) the factor is
    :math:`k = \max(1, r_v, \sqrt{r_a}, \sqrt[3]{r_j})`; the returned trajectory is
    :math:`q(t/k)` on :math:`[0, kT]`.  Returns ``(trajectory, k)``.
    """
    from ..trajectory import FunctionTrajectory

    k = 1.0
    for kind, p in (("velocity", 1), ("acceleration", 2), ("jerk", 3)):
        if kind in report.ratios:
            k = max(k, max(report.ratios[kind]) ** (1.0 / p))
    sc = FunctionTrajectory(lambda t, o: traj(np.asarray(t) / k, o) / k**o,
                            traj.duration * k, traj.dof, traj.max_order,
                            tuple(b * k for b in traj.breakpoints[1:-1]))
    return sc, k
