r"""Errors of trajectory planning, rooted in the toolkit's common base.

``InvalidInputError`` (bad arguments) is shared with :mod:`kinematics` and
re-exported here so that planning code needs one import.
"""

from __future__ import annotations

from kinematics.errors import InvalidInputError, ToolkitError

__all__ = ["PlanningError", "InfeasibleBoundsError", "SolverFailedError",
           "InvalidTangentError", "InvalidInputError", "ToolkitError"]


class PlanningError(ToolkitError):
    """Base class of trajectory-planning errors."""


class InfeasibleBoundsError(PlanningError):
    """No trajectory can satisfy the requested bounds or boundary conditions."""


class SolverFailedError(PlanningError):
    """A solver failed (toppra, ruckig, IPOPT, or the phase plane's own passes) or an
    external one is not installed."""


class InvalidTangentError(PlanningError, ValueError):
    """A requested Cartesian tangent is not achievable (outside the range of J)."""
