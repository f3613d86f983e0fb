"""The oracle's path constructors, in terms of the toolkit's exact paths.

``P.from_polynomial(c, s_range)``: one polynomial, ``c`` ascending in ``s - s0``;
``P.from_waypoints(w, s, bc)``: a cubic spline through waypoints.
"""

from __future__ import annotations

import numpy as np

from planning.paths import PiecewisePolynomialPath
from planning.waypoints import waypoint_path


class P:
    @staticmethod
    def from_polynomial(coefficients, s_range=(0.0, 1.0)):
        c = np.asarray(coefficients, float)
        return PiecewisePolynomialPath.from_segments([(s_range[0], s_range[1], c)])

    @staticmethod
    def from_waypoints(waypoints, s=None, bc="clamped"):
        return waypoint_path(waypoints, s, bc=bc)
