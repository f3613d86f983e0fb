r"""Rank tests and orthonormal bases of :math:`N(J)` and :math:`N(J^T)` by SVD."""

from __future__ import annotations

import numpy as np

from .validation import as_array

#: Default relative tolerance: singular values below ``RANK_TOL * max(1, sigma_max)``
#: count as zero.
RANK_TOL = 1e-9


def _threshold(sigma: np.ndarray, tol: float) -> float:
    return tol * max(1.0, float(sigma.max(initial=0.0)))


def rank(J, tol: float = RANK_TOL) -> int:
    r"""Numerical rank of ``J``: singular values above ``tol * max(1, sigma_max)``."""
    J = as_array("J", J, shape=(None, None))
    s = np.linalg.svd(J, compute_uv=False)
    return int(np.sum(s > _threshold(s, tol)))


def is_singular(J, tol: float = RANK_TOL) -> bool:
    r"""True if ``J`` has less than full rank ``min(m, n)`` at tolerance ``tol``."""
    J = as_array("J", J, shape=(None, None))
    return rank(J, tol) < min(J.shape)


def sigma_min(J) -> np.ndarray:
    r"""Smallest singular value of each ``J (..., m, n)`` (a distance to singularity)."""
    J = as_array("J", J)
    return np.linalg.svd(J, compute_uv=False)[..., -1]


def _normalise_signs(B: np.ndarray, tol: float = 1e-12) -> np.ndarray:
    out = []
    for v in B:
        v = np.where(np.abs(v) < tol, 0.0, v)
        nz = np.flatnonzero(v)
        if nz.size and v[nz[0]] < 0:
            v = -v
        out.append(v + 0.0)
    return np.array(out).reshape(B.shape)


def null_space(J, tol: float = RANK_TOL) -> np.ndarray:
    r"""Orthonormal basis of :math:`N(J)` as rows ``(k, n)``.

    Each basis vector has unit norm and its first non-zero entry positive.
    When the null space has dimension > 1 the basis is not unique; it is the
    one returned by the SVD, sign-normalised.
    """
    J = as_array("J", J, shape=(None, None))
    _, s, Vt = np.linalg.svd(J)
    r = int(np.sum(s > _threshold(s, tol)))
    return _normalise_signs(Vt[r:])


def left_null_space(J, tol: float = RANK_TOL) -> np.ndarray:
    r"""Orthonormal basis of :math:`N(J^T)` as rows ``(k, m)`` (same conventions)."""
    J = as_array("J", J, shape=(None, None))
    return null_space(J.T, tol)


def range_contains(J, v, tol: float = 1e-9) -> bool:
    r"""True if ``v`` lies in the range of ``J`` within ``tol * max(1, |v|)``."""
    J = as_array("J", J, shape=(None, None))
    v = as_array("v", v, shape=(J.shape[0],))
    x, *_ = np.linalg.lstsq(J, v, rcond=None)
    return float(np.linalg.norm(J @ x - v)) <= tol * max(1.0, float(np.linalg.norm(v)))
