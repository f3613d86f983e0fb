r"""Rotations and homogeneous transforms, batched over leading axes.

Every function accepts arrays of any leading shape ``(...)`` and returns
``(..., 3, 3)`` or ``(..., 4, 4)`` arrays; angles are in radians, lengths in
metres.
"""

from __future__ import annotations

import numpy as np

from .validation import as_array, nonnegative


def rot_x(angle) -> np.ndarray:
    r"""Elementary rotation about x, shape ``(..., 3, 3)``.

    Parameters
    ----------
    angle : float or array_like
        Rotation angle(s) [rad], any shape ``(...)``, finite.

    Returns
    -------
    numpy.ndarray
        Rotation matrices, shape ``(..., 3, 3)``.

    Raises
    ------
    InvalidInputError
        If an angle is not a finite number.
    """
    a = as_array("angle", angle)
    c, s = np.cos(a), np.sin(a)
    o, z = np.ones_like(a), np.zeros_like(a)
    return np.stack([np.stack([o, z, z], -1),
                     np.stack([z, c, -s], -1),
                     np.stack([z, s, c], -1)], -2)


def rot_y(angle) -> np.ndarray:
    r"""Elementary rotation about y, shape ``(..., 3, 3)``.

    Parameters
    ----------
    angle : float or array_like
        Rotation angle(s) [rad], any shape ``(...)``, finite.

    Returns
    -------
    numpy.ndarray
        Rotation matrices, shape ``(..., 3, 3)``.

    Raises
    ------
    InvalidInputError
        If an angle is not a finite number.
    """
    a = as_array("angle", angle)
    c, s = np.cos(a), np.sin(a)
    o, z = np.ones_like(a), np.zeros_like(a)
    return np.stack([np.stack([c, z, s], -1),
                     np.stack([z, o, z], -1),
                     np.stack([-s, z, c], -1)], -2)


def rot_z(angle) -> np.ndarray:
    r"""Elementary rotation about z, shape ``(..., 3, 3)``.

    Parameters
    ----------
    angle : float or array_like
        Rotation angle(s) [rad], any shape ``(...)``, finite.

    Returns
    -------
    numpy.ndarray
        Rotation matrices, shape ``(..., 3, 3)``.

    Raises
    ------
    InvalidInputError
        If an angle is not a finite number.
    """
    a = as_array("angle", angle)
    c, s = np.cos(a), np.sin(a)
    o, z = np.ones_like(a), np.zeros_like(a)
    return np.stack([np.stack([c, -s, z], -1),
                     np.stack([s, c, z], -1),
                     np.stack([z, z, o], -1)], -2)


def homogeneous(R, p) -> np.ndarray:
    r"""Build ``T = [[R, p], [0, 1]]`` from ``R (..., 3, 3)`` and ``p (..., 3)``.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation part.
    p : array_like, shape (..., 3)
        Translation part [m]; leading axes broadcast against ``R``'s.

    Returns
    -------
    numpy.ndarray
        Homogeneous transforms, shape ``(..., 4, 4)``.

    Raises
    ------
    InvalidInputError
        If a shape is wrong or an entry is not finite.
    """
    R = as_array("R", R, trailing=(3, 3))
    p = as_array("p", p, trailing=(3,))
    lead = np.broadcast_shapes(R.shape[:-2], p.shape[:-1])
    T = np.zeros(lead + (4, 4))
    T[..., :3, :3] = R
    T[..., :3, 3] = p
    T[..., 3, 3] = 1.0
    return T


def invert_transform(T) -> np.ndarray:
    r"""Inverse of a homogeneous transform: ``[[R^T, -R^T p], [0, 1]]``.

    Parameters
    ----------
    T : array_like, shape (..., 4, 4)
        Rigid transforms (the rotation part is assumed orthonormal).

    Returns
    -------
    numpy.ndarray
        The inverses, shape ``(..., 4, 4)``.

    Raises
    ------
    InvalidInputError
        If the shape is wrong or an entry is not finite.
    """
    T = as_array("T", T, trailing=(4, 4))
    Rt = np.swapaxes(T[..., :3, :3], -1, -2)
    p = T[..., :3, 3]
    return homogeneous(Rt, -np.einsum("...ij,...j->...i", Rt, p))


def skew(w) -> np.ndarray:
    r"""Skew-symmetric matrix :math:`S(w)` with :math:`S(w) v = w \times v`.

    Parameters
    ----------
    w : array_like, shape (..., 3)
        Vector(s).

    Returns
    -------
    numpy.ndarray
        Matrices, shape ``(..., 3, 3)``.

    Raises
    ------
    InvalidInputError
        If the shape is wrong or an entry is not finite.
    """
    w = as_array("w", w, trailing=(3,))
    z = np.zeros_like(w[..., 0])
    return np.stack([np.stack([z, -w[..., 2], w[..., 1]], -1),
                     np.stack([w[..., 2], z, -w[..., 0]], -1),
                     np.stack([-w[..., 1], w[..., 0], z], -1)], -2)


def is_rotation(R, tol: float = 1e-9) -> bool:
    r"""True if every ``R`` is orthonormal with determinant +1 within ``tol``.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Candidate rotation matrices.
    tol : float, optional
        Absolute tolerance on :math:`R^T R - I` and :math:`\det R - 1`.

    Returns
    -------
    bool
        Whether all matrices are rotations.

    Raises
    ------
    InvalidInputError
        If the shape is wrong, an entry is not finite or ``tol`` is negative.
    """
    R = as_array("R", R, trailing=(3, 3))
    tol = nonnegative("tol", tol)
    eye = np.eye(3)
    orth = np.abs(np.einsum("...ki,...kj->...ij", R, R) - eye).max() <= tol
    return bool(orth and np.all(np.abs(np.linalg.det(R) - 1.0) <= tol))
