r"""Uniform time scaling: the exam's :math:`T^*` (eq. (23)) and the exact minimum.

Uniform scaling of a path-timing pair by :math:`T` divides velocities by
:math:`T`, accelerations by :math:`T^2` and jerks by :math:`T^3`, so the
smallest feasible :math:`T` follows from the peaks at :math:`T = 1`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .bounds import JointBounds
from .feasibility import ORDER_NAMES, peak
from .paths import PolynomialPath
from .timing import TimingLaw
from .trajectory import PathTrajectory


@dataclass(frozen=True)
class UniformScalingResult:
    r"""Minimum uniform-scaling time and what binds there."""

    T: float
    binding_joint: int
    binding_kind: str
    t_binding: float
    per_order: dict


def exam_uniform_scaling_time(path: PolynomialPath, timing: TimingLaw, V) -> float:
    r"""Eq. (23): :math:`T^* = \max_\tau s'(\tau) \cdot \max_i \max_s |q_i'(s)| / V_i`.

    An upper bound on the minimum uniform time: it pairs the path's largest
    tangent with the law's largest speed even when they do not coincide.
    """
    V = JointBounds(V).v
    m, _ = path.max_abs_derivative(1)
    return float(timing.max_speed() * np.max(m / V))


def min_uniform_time(path, timing: TimingLaw, bounds: JointBounds) -> UniformScalingResult:
    r"""Exact smallest :math:`T` at which every bound of ``bounds`` holds.

    :math:`T = \max_i \max(P^v_i/V_i, \sqrt{P^a_i/A_i}, \sqrt[3]{P^j_i/J_i})` with
    :math:`P^{(k)}_i` the exact peaks of the trajectory with :math:`T = 1`.
    """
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
    return UniformScalingResult(T, best[1], best[2], best[3] * T, per_order)


@dataclass(frozen=True)
class ExamCheck:
    r"""The exam's analytic verification of item 3b, reproduced step by step."""

    s_star: np.ndarray          # eq. (22): -a2 / (3 a3), per joint
    max_abs_dq_ds: np.ndarray   # max_s |q_i'(s)|
    s_at_max: np.ndarray
    tau_star: float             # footnote 5: s(tau*) = s_2*
    t_star: float
    qdot_at_t_star: float       # |q_i'(s_i*)| * sdot(t*) for the limiting joint
    joint: int


def exam_velocity_check(path: PolynomialPath, timing: TimingLaw, T: float,
                        joint: int) -> ExamCheck:
    r"""Eq. (22) and footnote 5: :math:`s_i^* = -a_{2i}/(3 a_{3i})`, then
    :math:`\tau^*` with :math:`s(\tau^*) = s_i^*` and the product
    :math:`|q_i'(s_i^*)|\,\dot s(t^*)`."""
    a = path.coefficients
    with np.errstate(divide="ignore", invalid="ignore"):
        s_star = -a[2] / (3 * a[3])
    m, where = path.max_abs_derivative(1)
    tau = timing.invert(float(np.clip(s_star[joint], 0, 1)))
    qd = abs(float(path(np.clip(s_star[joint], 0, 1), 1)[joint])) * float(timing(tau, 1)) / T
    return ExamCheck(s_star, m, where, tau, tau * T, qd, joint)


def scale_to_bounds(traj, report):
    r"""Uniformly slow ``traj`` down so that every bound of a verifier ``report`` holds.

    With peak ratios :math:`r_v, r_a, r_j` (peak/bound) the factor is
    :math:`k = \max(1, r_v, \sqrt{r_a}, \sqrt[3]{r_j})`; the returned trajectory is
    :math:`q(t/k)` on :math:`[0, kT]`.  Returns ``(trajectory, k)``.
    """
    from .trajectory import FunctionTrajectory

    k = 1.0
    for kind, p in (("velocity", 1), ("acceleration", 2), ("jerk", 3)):
        if kind in report.ratios:
            k = max(k, max(report.ratios[kind]) ** (1.0 / p))
    sc = FunctionTrajectory(lambda t, o: traj(np.asarray(t) / k, o) / k**o,
                            traj.duration * k, traj.dof, traj.max_order,
                            tuple(b * k for b in traj.breakpoints[1:-1]))
    return sc, k
