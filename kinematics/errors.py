r"""One exception hierarchy for the whole toolkit.

Every error says which input was wrong and how.  ``InvalidInputError`` also
derives from :class:`ValueError` so that generic callers can catch it the
usual way.
"""

from __future__ import annotations


class ToolkitError(Exception):
    """Base class of every error raised by ``kinematics`` and ``planning``."""


class InvalidInputError(ToolkitError, ValueError):
    """An argument has the wrong shape, is not finite or is out of its domain."""


class UnreachableError(ToolkitError):
    """A Cartesian target lies outside the robot's workspace."""


class SingularConfigurationError(ToolkitError):
    """A computation needs a full-rank Jacobian but the configuration is singular."""


class DegenerateGeometryError(ToolkitError):
    """A geometric construction is ill-posed (parallel camera rays, a straight curve...)."""


class PlanningError(ToolkitError):
    """Base class of trajectory-planning errors."""


class InfeasibleBoundsError(PlanningError):
    """No trajectory can satisfy the requested bounds or boundary conditions."""


class SolverFailedError(PlanningError):
    """An external solver (toppra, ruckig, IPOPT) failed or is not installed."""


class InvalidTangentError(PlanningError, ValueError):
    """A requested Cartesian tangent is not achievable (outside the range of J)."""
