r"""The exam's own time-scaling computations (item 3b): eq. (23) and the check of eq. (22).

They reproduce the exam's reasoning step by step; the exact minimum uniform time
is :func:`planning.references.uniform_scaling.min_uniform_time`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planning.bounds import JointBounds
from planning.paths import PolynomialPath
from planning.timing import TimingLaw


def exam_uniform_scaling_time(path: PolynomialPath, timing: TimingLaw, V) -> float:
    r"""Eq. (23): :math:`T^* = \max_\tau s'(\tau) \cdot \max_i \max_s |q_i'(s)| / V_i`.

    An upper bound on the minimum uniform time: it pairs the path's largest
    tangent with the law's largest speed even when they do not coincide.
    """
    V = JointBounds(V).v
    m, _ = path.max_abs_derivative(1)
    return float(timing.max_speed() * np.max(m / V))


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


