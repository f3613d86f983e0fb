r"""Rank tests, a distance to singularity, and orthonormal bases of :math:`N(J)`, :math:`N(J^T)`.

The one singularity rule of the toolkit
---------------------------------------
A configuration is **singular** when :func:`singularity_measure` -- the
smallest singular value of the Jacobian whose revolute columns are divided by
a characteristic length :math:`L` of the robot (so that every column is
dimensionless) -- is at most :data:`SINGULAR_TOL`.  Every closed-form IK
solver flags its solutions with this rule.
"""

from __future__ import annotations

import numpy as np

from .errors import InvalidInputError
from .validation import as_array, nonnegative, positive

#: Default relative tolerance: singular values below ``RANK_TOL * max(1, sigma_max)``
#: count as zero (about 4.5e6 ulps: well above the rounding of a Jacobian
#: built from O(1) products, well below any physical distance to singularity).
RANK_TOL = 1e-9

#: Threshold of :func:`singularity_measure` below which a configuration is
#: flagged singular: :math:`\sqrt{\varepsilon} \approx 1.49\times10^{-8}`.  Near a
#: fold singularity (the elbow stretched or folded) rounding the target to
#: double precision moves the solution by about :math:`\sqrt{\varepsilon}` in the
#: joint that goes singular, so a smaller measure cannot be told apart from
#: the singular set itself.
SINGULAR_TOL = float(np.sqrt(np.finfo(float).eps))


def _threshold(sigma: np.ndarray, tol: float) -> float:
    return tol * max(1.0, float(sigma.max(initial=0.0)))


def rank(J, tol: float = RANK_TOL) -> int:
    r"""Numerical rank of ``J``: singular values above ``tol * max(1, sigma_max)``.

    Parameters
    ----------
    J : array_like, shape (m, n)
        The matrix.
    tol : float, optional
        Relative tolerance, finite and >= 0 (default :data:`RANK_TOL`).

    Returns
    -------
    int
        The numerical rank.

    Raises
    ------
    InvalidInputError
        If ``J`` is not a finite 2-D array or ``tol`` is NaN, negative or infinite.
    """
    J = as_array("J", J, shape=(None, None))
    tol = nonnegative("tol", tol)
    s = np.linalg.svd(J, compute_uv=False)
    return int(np.sum(s > _threshold(s, tol)))


def is_singular(J, tol: float = RANK_TOL) -> bool:
    r"""True if ``J`` has less than full rank ``min(m, n)`` at tolerance ``tol``.

    Parameters
    ----------
    J : array_like, shape (m, n)
        The matrix.
    tol : float, optional
        Relative tolerance, as in :func:`rank`.

    Returns
    -------
    bool
        Whether ``J`` is rank deficient.

    Raises
    ------
    InvalidInputError
        If ``J`` or ``tol`` is invalid (see :func:`rank`).
    """
    J = as_array("J", J, shape=(None, None))
    return rank(J, tol) < min(J.shape)


def sigma_min(J) -> np.ndarray:
    r"""Smallest singular value of each ``J (..., m, n)`` (a distance to singularity).

    Parameters
    ----------
    J : array_like, shape (..., m, n)
        Matrices, batched over leading axes.

    Returns
    -------
    numpy.ndarray or float
        Smallest singular values, shape ``(...)``.

    Raises
    ------
    InvalidInputError
        If ``J`` has fewer than 2 dimensions, an empty matrix axis or a
        non-finite entry.
    """
    J = as_array("J", J)
    if J.ndim < 2 or 0 in J.shape[-2:]:
        raise InvalidInputError(f"J: expected matrices (..., m, n), got shape {J.shape}")
    return np.linalg.svd(J, compute_uv=False)[..., -1]


def singularity_measure(J, length: float, revolute) -> np.ndarray:
    r"""The toolkit's distance to singularity: :math:`\sigma_{min}(J\,S)`.

    :math:`S` is diagonal, :math:`1/L` for revolute columns and 1 for
    prismatic ones, so the measure is dimensionless and scale invariant.  A
    configuration is singular when the measure is at most :data:`SINGULAR_TOL`.

    Parameters
    ----------
    J : array_like, shape (..., m, n)
        Position Jacobian(s) [m/rad for revolute, m/m for prismatic columns].
    length : float
        Characteristic length :math:`L` [m] of the robot, > 0 (the reach,
        e.g. :math:`l_1 + l_2`).
    revolute : sequence of bool, length n
        Which columns belong to revolute joints.

    Returns
    -------
    numpy.ndarray or float
        The measure, shape ``(...)``.

    Raises
    ------
    InvalidInputError
        If ``J`` is invalid, ``length`` is not positive and finite, or
        ``revolute`` does not have one entry per column.
    """
    J = as_array("J", J)
    L = positive("length", length)
    rev = np.asarray(revolute, dtype=bool)
    if J.ndim < 2 or rev.shape != (J.shape[-1],):
        raise InvalidInputError(
            f"revolute: expected {J.shape[-1] if J.ndim else '?'} flags, got {revolute!r}")
    return sigma_min(J * np.where(rev, 1.0 / L, 1.0))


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

    Parameters
    ----------
    J : array_like, shape (m, n)
        The matrix.
    tol : float, optional
        Relative rank tolerance, as in :func:`rank`.

    Returns
    -------
    numpy.ndarray
        Basis rows, shape ``(n - rank, n)``.

    Raises
    ------
    InvalidInputError
        If ``J`` or ``tol`` is invalid (see :func:`rank`).
    """
    J = as_array("J", J, shape=(None, None))
    tol = nonnegative("tol", tol)
    _, s, Vt = np.linalg.svd(J)
    r = int(np.sum(s > _threshold(s, tol)))
    return _normalise_signs(Vt[r:])


def left_null_space(J, tol: float = RANK_TOL) -> np.ndarray:
    r"""Orthonormal basis of :math:`N(J^T)` as rows ``(k, m)`` (same conventions).

    Parameters
    ----------
    J : array_like, shape (m, n)
        The matrix.
    tol : float, optional
        Relative rank tolerance, as in :func:`rank`.

    Returns
    -------
    numpy.ndarray
        Basis rows, shape ``(m - rank, m)``.

    Raises
    ------
    InvalidInputError
        If ``J`` or ``tol`` is invalid (see :func:`rank`).
    """
    J = as_array("J", J, shape=(None, None))
    return null_space(J.T, tol)


def range_contains(J, v, tol: float = 1e-9) -> bool:
    r"""True if ``v`` lies in the range of ``J`` within ``tol * max(1, |v|)``.

    Parameters
    ----------
    J : array_like, shape (m, n)
        The matrix.
    v : array_like, shape (m,)
        The vector.
    tol : float, optional
        Relative tolerance on the least-squares residual.

    Returns
    -------
    bool
        Whether ``v`` is (numerically) in the range of ``J``.

    Raises
    ------
    InvalidInputError
        If a shape is wrong, an entry is not finite or ``tol`` is negative.
    """
    J = as_array("J", J, shape=(None, None))
    v = as_array("v", v, shape=(J.shape[0],))
    tol = nonnegative("tol", tol)
    x, *_ = np.linalg.lstsq(J, v, rcond=None)
    return float(np.linalg.norm(J @ x - v)) <= tol * max(1.0, float(np.linalg.norm(v)))
