r"""Bang-bang lower bound of any rest-to-rest motion between two configurations."""

from __future__ import annotations

import numpy as np

from ..bounds import JointBounds


def bang_bang_bound(q_a, q_b, bounds: JointBounds) -> float:
    r"""Lower bound :math:`\max_i T_i` of any rest-to-rest motion, ignoring tangents:
    :math:`T_i = D_i/V_i + V_i/A_i` if :math:`D_i \ge V_i^2/A_i`, else
    :math:`2\sqrt{D_i/A_i}` (velocity-only: :math:`D_i/V_i`)."""
    D = np.abs(np.asarray(q_b, float) - np.asarray(q_a, float))
    V, A = bounds.v, bounds.a
    with np.errstate(divide="ignore", invalid="ignore"):
        T = np.where(D >= V**2 / A, D / V + V / A, 2 * np.sqrt(D / A))
    return float(np.max(np.where(np.isfinite(A), T, D / V)))
