r"""Result objects of the minimum-time methods: a status, never a silent failure."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum


class Status(str, Enum):
    r"""Outcome of a solve."""

    OPTIMAL = "optimal"            # the method reports an optimum (IPOPT, exact references)
    SUCCESS = "success"            # the method produced a trajectory (toppra, ruckig)
    INFEASIBLE = "infeasible"      # the problem has no solution under the bounds
    FAILED = "failed"              # the solver did not converge or errored


@dataclass(frozen=True)
class MinTimeResult:
    r"""One method's answer.

    ``T`` [s] and ``trajectory`` are ``None`` unless ``status`` is OPTIMAL or
    SUCCESS.  ``solve_time_s`` is the wall time of the solve itself;
    ``iterations`` the solver's iteration count where it has one.
    """

    method: str
    status: Status
    T: float | None
    trajectory: object = field(default=None, repr=False)
    solve_time_s: float = 0.0
    iterations: int | None = None
    message: str = ""
    details: dict = field(default_factory=dict, repr=False)

    @property
    def ok(self) -> bool:
        return self.status in (Status.OPTIMAL, Status.SUCCESS)
