r"""Trajectory planning: paths, bounds, timing laws, trajectories, verification and
minimum-time methods for N joints.

The public names are re-exported here, as toppra's package does.  The solver
adapters (toppra, ruckig, casadi) are imported lazily: ``import planning`` loads
none of them, and a solver function is imported on first attribute access.
"""

from __future__ import annotations

import importlib

from .bounds import JointBounds
from .errors import InfeasibleBoundsError, InvalidInputError, PlanningError, SolverFailedError
from .feasibility import Peak, PeakReport
from .paths import (
    CallablePath,
    Path,
    PiecewisePolynomialPath,
    PolynomialPath,
    as_path,
    cubic_hermite_path,
    straight_path,
)
from .references.phase_plane import PhasePlaneResult, phase_plane
from .references.uniform_scaling import UniformScalingResult, min_uniform_time
from .references.velocity import VelocityMinTime, min_time_velocity
from .results import MinTimeResult, Status
from .retime import METHODS, retime
from .timing import TimingLaw, cubic_law, quintic_law, trapezoidal_law
from .trajectory import FunctionTrajectory, PathTrajectory, ProfileTrajectory, Trajectory
from .verify import BoundaryConditions, FeasibilityReport, verify
from .waypoints import hermite_path, waypoint_path

_LAZY = {
    "toppra_min_time": "planning.solvers.toppra_adapter",
    "fixed_path_min_time": "planning.solvers.casadi_fixed_path",
    "free_path_min_time": "planning.solvers.casadi_free_path",
    "Cone": "planning.solvers.casadi_free_path",
    "ruckig_path_timing": "planning.solvers.ruckig_adapter",
    "ruckig_joint_space": "planning.solvers.ruckig_adapter",
}

__all__ = [
    "JointBounds", "InfeasibleBoundsError", "InvalidInputError", "PlanningError",
    "SolverFailedError", "Peak", "PeakReport", "Path", "PolynomialPath",
    "PiecewisePolynomialPath", "CallablePath", "as_path", "waypoint_path", "hermite_path",
    "retime", "METHODS", "cubic_hermite_path",
    "straight_path", "PhasePlaneResult", "phase_plane", "UniformScalingResult",
    "min_uniform_time", "VelocityMinTime", "min_time_velocity", "MinTimeResult", "Status",
    "TimingLaw", "cubic_law", "quintic_law", "trapezoidal_law", "FunctionTrajectory",
    "PathTrajectory", "ProfileTrajectory", "Trajectory", "BoundaryConditions",
    "FeasibilityReport", "verify", *_LAZY,
]


def __getattr__(name: str):
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'planning' has no attribute {name!r}")
