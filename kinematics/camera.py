r"""Planar pinhole cameras and two-view triangulation (exercise 1, eq. (2)-(5)).

A camera lives in the base plane :math:`(x_b, y_b)`.  Its frame sits on the
image plane with :math:`z_c` along the optical axis and :math:`x_c` in the
plane; with the camera angle :math:`\alpha` (that of :math:`x_c`), eq. (2):

.. math:: {}^bT_c = \begin{pmatrix} \cos\alpha & 0 & \sin\alpha & p_x \\
          \sin\alpha & 0 & -\cos\alpha & p_y \\ 0 & 1 & 0 & 0 \\ 0&0&0&1\end{pmatrix}.

The centre of projection is at :math:`(X, Z) = (0, f)`; a point
:math:`(X, Z)` with :math:`Z > f` is seen at signed image coordinate
:math:`d` with :math:`f X + d Z = d f` (eq. (3)).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import DegenerateGeometryError, InvalidInputError
from .validation import as_array, positive

#: Triangulation systems with a condition number above this are rejected.
MAX_CONDITION = 1e10


@dataclass(frozen=True)
class PlanarCamera:
    r"""A planar pinhole camera in the base plane.

    Parameters
    ----------
    position : sequence of 2 float
        Origin of the camera frame [m].
    alpha : float
        Angle of :math:`x_c` [rad].
    focal : float
        Focal length [m], positive.

    Raises
    ------
    InvalidInputError
        If a value is not finite or ``focal`` is not positive.
    """

    position: tuple[float, float]
    alpha: float
    focal: float

    def __post_init__(self):
        p = as_array("position", self.position, shape=(2,))
        object.__setattr__(self, "position", (float(p[0]), float(p[1])))
        object.__setattr__(self, "alpha", float(as_array("alpha", self.alpha, shape=())))
        object.__setattr__(self, "focal", positive("focal", self.focal))

    @property
    def transform(self) -> np.ndarray:
        r""":math:`{}^bT_c`, eq. (2), shape ``(4, 4)`` (a fresh copy)."""
        c, s = math.cos(self.alpha), math.sin(self.alpha)
        px, py = self.position
        return np.array([[c, 0, s, px], [s, 0, -c, py], [0, 1, 0, 0], [0, 0, 0, 1.0]])

    @property
    def center(self) -> np.ndarray:
        r"""Centre of projection in the base plane, ``(2,)``."""
        return (self.transform @ np.array([0, 0, self.focal, 1.0]))[:2]

    def to_camera(self, p_b) -> np.ndarray:
        r"""Base-plane point(s) to camera coordinates ``(X, Z)``.

        Parameters
        ----------
        p_b : array_like, shape (..., 2)
            Points in the base plane [m].

        Returns
        -------
        numpy.ndarray
            ``(X, Z)``, shape ``(..., 2)``.

        Raises
        ------
        InvalidInputError
            If ``p_b`` has the wrong shape or a non-finite entry.
        """
        p = as_array("p_b", p_b, trailing=(2,))
        R = self.transform[:2, [0, 2]]              # columns x_c, z_c in the plane
        return np.einsum("ji,...j->...i", R, p - np.array(self.position))

    def to_base(self, p_c) -> np.ndarray:
        r"""Camera coordinates ``(X, Z)`` to base-plane point(s).

        Parameters
        ----------
        p_c : array_like, shape (..., 2)
            Camera coordinates [m].

        Returns
        -------
        numpy.ndarray
            Base-plane points, shape ``(..., 2)``.

        Raises
        ------
        InvalidInputError
            If ``p_c`` has the wrong shape or a non-finite entry.
        """
        p = as_array("p_c", p_c, trailing=(2,))
        R = self.transform[:2, [0, 2]]
        return np.einsum("ij,...j->...i", R, p) + np.array(self.position)

    def project(self, p_b) -> float:
        r"""Signed image coordinate :math:`d = f X / (f - Z)` of a base point [m].

        Parameters
        ----------
        p_b : array_like, shape (2,)
            A point in the base plane [m].

        Returns
        -------
        float
            The image coordinate [m].

        Raises
        ------
        InvalidInputError
            If ``p_b`` is not a finite 2-vector.
        DegenerateGeometryError
            If the point is behind the camera.
        """
        X, Z = self.to_camera(as_array("p_b", p_b, shape=(2,)))
        if Z <= self.focal:
            raise DegenerateGeometryError(
                f"p_b {tuple(np.round(p_b, 6))}: behind the camera (Z = {Z:.6g} m <= "
                f"focal {self.focal:.6g} m)")
        return float(self.focal * X / (self.focal - Z))


@dataclass(frozen=True)
class Triangulation:
    r"""Result of :func:`triangulate`.

    Parameters
    ----------
    b_p, c1_p, c2_p : numpy.ndarray
        The point in the base frame and in the frames of cameras 1 and 2.
    A, b : numpy.ndarray
        The linear system :math:`A (X_2, Z_2)^T = b` of the two rays.
    condition : float
        Condition number of ``A``.
    """

    b_p: np.ndarray
    c1_p: np.ndarray
    c2_p: np.ndarray
    A: np.ndarray
    b: np.ndarray
    condition: float


def _scalar(name: str, v) -> float:
    try:
        x = float(v)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"{name}: expected a number, got {v!r}") from exc
    if not math.isfinite(x):
        raise InvalidInputError(f"{name}: must be finite, got {v!r}")
    return x


def triangulation_system(cam1: PlanarCamera, d1: float, cam2: PlanarCamera, d2: float):
    r"""Eq. (5): the 2x2 system in :math:`(X_2, Z_2)`, the point in camera 2's frame.

    Row 1 is camera 1's perspective relation (3) with :math:`(X_1, Z_1)` written
    through :math:`{}^{c1}T_{c2} = {}^bT_{c1}^{-1}\,{}^bT_{c2}` (eq. (4)); row 2 is
    camera 2's own relation :math:`f_2 X_2 + d_2 Z_2 = d_2 f_2`.

    Parameters
    ----------
    cam1, cam2 : PlanarCamera
        The cameras.
    d1, d2 : float
        Signed image coordinates [m].

    Returns
    -------
    A : numpy.ndarray
        The 2x2 matrix.
    b : numpy.ndarray
        The right-hand side, ``(2,)``.

    Raises
    ------
    InvalidInputError
        If a camera is not a PlanarCamera or ``d1``/``d2`` is not finite.
    """
    if not isinstance(cam1, PlanarCamera) or not isinstance(cam2, PlanarCamera):
        raise InvalidInputError("cam1, cam2: expected PlanarCamera instances")
    d1, d2 = _scalar("d1", d1), _scalar("d2", d2)
    T1, T2 = cam1.transform, cam2.transform
    R1t = T1[:3, :3].T
    T12 = np.empty((3, 4))                      # c1_T_c2 = bT_c1^-1 bT_c2, eq. (4)
    T12[:, :3] = R1t @ T2[:3, :3]
    T12[:, 3] = R1t @ (T2[:3, 3] - T1[:3, 3])
    (r11, r13, t1), (r31, r33, t3) = T12[0, [0, 2, 3]], T12[2, [0, 2, 3]]
    f1, f2 = cam1.focal, cam2.focal
    A = np.array([[f1 * r11 + d1 * r31, f1 * r13 + d1 * r33], [f2, d2]])
    b = np.array([d1 * f1 - f1 * t1 - d1 * t3, d2 * f2])
    return A, b


def triangulate(cam1: PlanarCamera, d1: float, cam2: PlanarCamera, d2: float) -> Triangulation:
    r"""Locate a point seen at signed image coordinates ``d1``, ``d2`` [m].

    Parameters
    ----------
    cam1, cam2 : PlanarCamera
        The cameras.
    d1, d2 : float
        Signed image coordinates [m].

    Returns
    -------
    Triangulation
        The point in the base and both camera frames, with the system solved.

    Raises
    ------
    InvalidInputError
        If a camera is not a PlanarCamera or ``d1``/``d2`` is not finite.
    ------
    DegenerateGeometryError
        If the two rays are (nearly) parallel (condition number of eq. (5)
        above ``MAX_CONDITION``) or the point lies behind either camera.
    """
    if not isinstance(cam1, PlanarCamera) or not isinstance(cam2, PlanarCamera):
        raise InvalidInputError("cam1, cam2: expected PlanarCamera instances")
    A, b = triangulation_system(cam1, d1, cam2, d2)
    # condition number of a 2x2 matrix in closed form: (s1/s2) from the
    # Frobenius norm and |det|
    fro2, det = float(np.sum(A * A)), abs(float(A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0]))
    disc = math.sqrt(max(fro2 * fro2 - 4 * det * det, 0.0))
    cond = math.inf if det == 0 else (fro2 + disc) / (2 * det)
    if not math.isfinite(cond) or cond > MAX_CONDITION:
        raise DegenerateGeometryError(
            f"d1={d1!r}, d2={d2!r}: the two viewing rays are parallel "
            f"(condition number {cond:.3g} of the triangulation system)")
    c2 = np.linalg.solve(A, b)
    b_p = cam2.to_base(c2)
    c1 = cam1.to_camera(b_p)
    for name, cam, pc in (("cam1", cam1, c1), ("cam2", cam2, c2)):
        if pc[1] <= cam.focal:
            raise DegenerateGeometryError(
                f"{name}: the triangulated point is behind the camera "
                f"(Z = {pc[1]:.6g} m <= focal {cam.focal:.6g} m)")
    return Triangulation(b_p, c1, c2, A, b, cond)


def pointing_angle(from_point, to_point) -> float:
    r"""Angle [rad] of the direction from ``from_point`` to ``to_point`` in the plane.

    Parameters
    ----------
    from_point, to_point : array_like, shape (2,)
        Points [m].

    Returns
    -------
    float
        The angle in :math:`(-\pi, \pi]`.

    Raises
    ------
    InvalidInputError
        If a point is not a finite 2-vector.
    DegenerateGeometryError
        If the points coincide.
    """
    a = as_array("from_point", from_point, shape=(2,))
    b = as_array("to_point", to_point, shape=(2,))
    d = b - a
    if np.hypot(*d) == 0.0:
        raise DegenerateGeometryError("to_point: coincides with from_point, no direction")
    return float(np.arctan2(d[1], d[0]))
