r"""Robot kinematics: frames, D-H tables, Jacobians, singularities, IK, cameras."""

from .camera import PlanarCamera, Triangulation, pointing_angle, triangulate
from .dh import DHJoint, DHTable, finite_difference_jacobian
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
from .singularity import is_singular, left_null_space, null_space, rank, sigma_min
from .workspace import SphericalShell, sample_workspace, spatial_3r_workspace

__all__ = [
    "DHJoint", "DHTable", "finite_difference_jacobian", "PlanarCamera", "Triangulation",
    "triangulate", "pointing_angle", "IKSolution", "IKSolutions", "JointLimits",
    "ik_cylindrical", "ik_planar_2r", "ik_ppr", "ik_spatial_3r", "rank", "is_singular",
    "null_space", "left_null_space", "sigma_min", "SphericalShell", "sample_workspace",
    "spatial_3r_workspace", "ToolkitError", "InvalidInputError", "UnreachableError",
    "SingularConfigurationError", "DegenerateGeometryError",
]
