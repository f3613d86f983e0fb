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
