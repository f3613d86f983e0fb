r"""Robot kinematics: frames, D-H tables, Jacobians, singularities, IK, cameras."""

from .arms import puma560, stanford, ur5
from .camera import PlanarCamera, Triangulation, pointing_angle, triangulate
from .dh import DHJoint, DHTable
from .errors import (
                     DegenerateGeometryError,
                     InvalidInputError,
                     SingularConfigurationError,
                     ToolkitError,
                     UnreachableError,
)
from .ik import (
                     IKSolution,
                     IKSolutions,
                     JointLimits,
                     ik_cylindrical,
                     ik_planar_2r,
                     ik_ppr,
                     ik_spatial_3r,
)
from .numeric import finite_difference_jacobian
from .singularity import (
                     SINGULAR_TOL,
                     is_singular,
                     left_null_space,
                     null_space,
                     rank,
                     sigma_min,
                     singularity_measure,
)
from .validation import wrap_angle
from .workspace import SphericalShell, sample_workspace, spatial_3r_workspace

__all__ = [
    "DHJoint", "DHTable", "finite_difference_jacobian", "PlanarCamera", "Triangulation",
    "triangulate", "pointing_angle", "IKSolution", "IKSolutions", "JointLimits",
    "ik_cylindrical", "ik_planar_2r", "ik_ppr", "ik_spatial_3r", "rank", "is_singular",
    "null_space", "left_null_space", "sigma_min", "singularity_measure", "SINGULAR_TOL",
    "SphericalShell", "sample_workspace", "spatial_3r_workspace", "wrap_angle",
    "ur5", "puma560", "stanford", "ToolkitError", "InvalidInputError", "UnreachableError",
    "SingularConfigurationError", "DegenerateGeometryError",
]
