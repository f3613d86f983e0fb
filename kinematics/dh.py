r"""Denavit-Hartenberg tables: numeric (numpy, batched) and symbolic (casadi) FK.

One :class:`DHTable` gives, from the same rows,

* ``fk(q)``: the end-effector pose for a batch of configurations ``q (..., n)``
  with no Python loop over configurations;
* ``fk_symbolic()``: the same matrix as a casadi ``SX`` expression;
* ``position_jacobian_ad(q)``: the position Jacobian by casadi automatic
  differentiation;
* ``geometric_jacobian(q)``: the 6 x n geometric Jacobian from the frame axes.

Conventions (``convention=``):

* ``"standard"`` (Denavit-Hartenberg, as in Siciliano et al. and Corke's
  ``RevoluteDH``): :math:`A_i = R_z(\theta_i) T_z(d_i) T_x(a_i) R_x(\alpha_i)`;
  joint *i* moves along/about :math:`z_{i-1}`.
* ``"modified"`` (Craig, Corke's ``RevoluteMDH``): row *i* holds
  :math:`(\alpha_{i-1}, a_{i-1}, d_i, \theta_i)` and
  :math:`A_i = R_x(\alpha_{i-1}) T_x(a_{i-1}) R_z(\theta_i) T_z(d_i)`;
  joint *i* moves along/about :math:`z_i`.

A revolute joint adds :math:`q_i` to :math:`\theta_i`, a prismatic one to
:math:`d_i`.  The pose is :math:`T = T_{base}\,A_1 \cdots A_n\,T_{tool}`.

Example (build rows by keyword: the positional order ``alpha, a, d, theta``
differs from other toolboxes)::

    arm = DHTable((DHJoint(alpha=np.pi / 2, a=0.0, d=0.7, theta=0.0, kind="R"),
                   DHJoint(alpha=0.0, a=0.5, d=0.0, theta=0.0, kind="R")),
                  tool=homogeneous(np.eye(3), [0.1, 0, 0]))
    path = np.linspace([0, 0], [1, 2], 50)          # a joint path, (50, 2)
    points = arm.position(path)                     # Cartesian check, (50, 3)
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Literal

import numpy as np

from . import dh_symbolic
from .dh_joint import FRAME_TOL, DHJoint, JointKind, rigid_frame  # noqa: F401
from .errors import InvalidInputError
from .numeric import finite_difference_jacobian  # noqa: F401  (historical location)
from .validation import as_array

Convention = Literal["standard", "modified"]


@dataclass(frozen=True, eq=False)
class DHTable:
    r"""A serial robot described by D-H rows, with base and tool transforms.

    Parameters
    ----------
    joints : sequence of DHJoint
        The rows, base to tip.
    name : str, optional
        A label.
    base : array_like, shape (4, 4), optional
        :math:`T_{base}`, world to frame 0 (default identity).
    tool : array_like, shape (4, 4), optional
        :math:`T_{tool}`, frame n to the end effector (default identity).
    convention : {"standard", "modified"}, optional
        Standard D-H (default) or modified (Craig) D-H.

    Raises
    ------
    InvalidInputError
        If ``joints`` is empty or holds something else than :class:`DHJoint`,
        ``base``/``tool`` is not a finite rigid transform, or ``convention``
        is unknown.
    """

    joints: tuple[DHJoint, ...]
    name: str = field(default="robot")
    base: np.ndarray | None = None
    tool: np.ndarray | None = None
    convention: Convention = "standard"

    def __post_init__(self):
        try:
            joints = tuple(self.joints)
        except TypeError as exc:
            raise InvalidInputError("joints: expected a sequence of DHJoint") from exc
        if not joints or not all(isinstance(j, DHJoint) for j in joints):
            raise InvalidInputError("joints: expected a non-empty sequence of DHJoint")
        if self.convention not in ("standard", "modified"):
            raise InvalidInputError(
                f"convention: must be 'standard' or 'modified', got {self.convention!r}")
        object.__setattr__(self, "joints", joints)
        object.__setattr__(self, "base", rigid_frame("base", self.base))
        object.__setattr__(self, "tool", rigid_frame("tool", self.tool))

    def _key(self):
        return (self.joints, self.name, self.convention, self.base.tobytes(),
                self.tool.tobytes())

    def __eq__(self, other):
        return isinstance(other, DHTable) and self._key() == other._key()

    def __hash__(self):
        return hash(self._key())

    @classmethod
    def from_rows(cls, rows, kinds: str, name: str = "robot", *, base=None, tool=None,
                  convention: Convention = "standard") -> DHTable:
        r"""Build from rows ``[alpha, a, d, theta]`` and a kinds string such as ``"RPP"``.

        Parameters
        ----------
        rows : array_like, shape (n, 4)
            Rows ``[alpha, a, d, theta]``.
        kinds : str
            One letter "R" or "P" per row.
        name : str, optional
            A label.
        base, tool : array_like, shape (4, 4), optional
            Base and tool transforms (default identity).
        convention : {"standard", "modified"}, optional
            The D-H convention of the rows.

        Returns
        -------
        DHTable
            The table.

        Raises
        ------
        InvalidInputError
            If ``rows`` is not a finite (n, 4) array or ``kinds`` does not
            have n letters R/P.
        """
        rows = as_array("rows", rows, shape=(None, 4))
        if not isinstance(kinds, str) or len(kinds) != len(rows):
            raise InvalidInputError(
                f"kinds: expected {len(rows)} letters, got {kinds!r}")
        return cls(tuple(DHJoint(*r, kind=k) for r, k in zip(rows, kinds)), name,
                   base=base, tool=tool, convention=convention)

    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self.joints)

    @property
    def kinds(self) -> str:
        """Joint kinds as a string such as ``"RRP"``."""
        return "".join(j.kind for j in self.joints)

    @property
    def revolute(self) -> tuple[bool, ...]:
        """For each joint, whether it is revolute."""
        return tuple(j.kind == "R" for j in self.joints)

    @property
    def has_base_or_tool(self) -> bool:
        """True if the base or the tool transform is not the identity."""
        return not (np.array_equal(self.base, np.eye(4)) and
                    np.array_equal(self.tool, np.eye(4)))

    def rows(self) -> list[list[float]]:
        """The constant table as rows ``[alpha, a, d, theta]``.

        Returns
        -------
        list of list of float
            One row per joint.
        """
        return [[j.alpha, j.a, j.d, j.theta] for j in self.joints]

    # ------------------------------------------------------------------ numeric
    def _check_q(self, q) -> np.ndarray:
        return as_array("q", q, trailing=(self.n,))

    def _chain(self, q):
        r"""Joint frames ``R (n+1, 3, 3, N)``, ``p (n+1, 3, N)`` (frame 0 = base),
        the end-effector ``(Re, pe)`` and the batch shape.

        Structure-of-arrays layout (batch on the last, contiguous axis) so that
        composing frames is a handful of vectorised products, with a loop over
        joints only.
        """
        q = self._check_q(q)
        flat = q.reshape(-1, self.n).T                       # (n, N)
        N = flat.shape[1]
        R = np.empty((self.n + 1, 3, 3, N))
        p = np.empty((self.n + 1, 3, N))
        R[0] = self.base[:3, :3, None]
        p[0] = self.base[:3, 3, None]
        zero, one = np.zeros(N), np.ones(N)
        modified = self.convention == "modified"
        for i, j in enumerate(self.joints):
            th = j.theta + (flat[i] if j.kind == "R" else zero)
            d = j.d + (flat[i] if j.kind == "P" else zero)
            ct, st = np.cos(th), np.sin(th)
            ca, sa = np.cos(j.alpha), np.sin(j.alpha)
            if modified:
                A = np.array([[ct, -st, zero], [ca * st, ca * ct, -sa * one],
                              [sa * st, sa * ct, ca * one]])
                t = np.array([j.a * one, -sa * d, ca * d])
            else:
                A = np.array([[ct, -st * ca, st * sa], [st, ct * ca, -ct * sa],
                              [zero, sa * one, ca * one]])
                t = np.array([j.a * ct, j.a * st, d])
            Rp = R[i]
            R[i + 1] = np.einsum("ikn,kjn->ijn", Rp, A, optimize=False)
            p[i + 1] = np.einsum("ikn,kn->in", Rp, t, optimize=False) + p[i]
        Re = np.einsum("ikn,kj->ijn", R[-1], self.tool[:3, :3], optimize=False)
        pe = np.einsum("ikn,k->in", R[-1], self.tool[:3, 3], optimize=False) + p[-1]
        return R, p, Re, pe, q.shape[:-1]

    def frames(self, q) -> np.ndarray:
        r"""Joint frames :math:`T_{base}\,{}^0T_i`, i = 0..n (no tool).

        Parameters
        ----------
        q : array_like, shape (..., n)
            Joint values [rad or m].

        Returns
        -------
        numpy.ndarray
            Frames, shape ``(..., n+1, 4, 4)``.

        Raises
        ------
        InvalidInputError
            If ``q`` has the wrong trailing size or a non-finite entry.
        """
        R, p, _, _, lead = self._chain(q)
        out = np.zeros((R.shape[-1], self.n + 1, 4, 4))
        out[..., :3, :3] = R.transpose(3, 0, 1, 2)
        out[..., :3, 3] = p.transpose(2, 0, 1)
        out[..., 3, 3] = 1.0
        return out.reshape(lead + (self.n + 1, 4, 4))

    def fk(self, q) -> np.ndarray:
        r"""End-effector pose :math:`T_{base}\,{}^0T_n(q)\,T_{tool}`.

        Parameters
        ----------
        q : array_like, shape (..., n)
            Joint values [rad or m].

        Returns
        -------
        numpy.ndarray
            Poses, shape ``(..., 4, 4)``.

        Raises
        ------
        InvalidInputError
            If ``q`` has the wrong trailing size or a non-finite entry.
        """
        _, _, Re, pe, lead = self._chain(q)
        out = np.zeros((pe.shape[-1], 4, 4))
        out[:, :3, :3] = Re.transpose(2, 0, 1)
        out[:, :3, 3] = pe.T
        out[:, 3, 3] = 1.0
        return out.reshape(lead + (4, 4))

    def position(self, q) -> np.ndarray:
        r"""End-effector position [m], batched: the Cartesian check of a joint path.

        Parameters
        ----------
        q : array_like, shape (..., n)
            Joint values, e.g. a path ``(N, n)``.

        Returns
        -------
        numpy.ndarray
            Positions, shape ``(..., 3)``.

        Raises
        ------
        InvalidInputError
            If ``q`` has the wrong trailing size or a non-finite entry.
        """
        *_, pe, lead = self._chain(q)
        return pe.T.reshape(lead + (3,))

    def _jacobian_from_chain(self, R, p, pe):
        k = 1 if self.convention == "modified" else 0       # joint i's frame
        z = R[k:self.n + k, :, 2, :]                          # (n, 3, N)
        r = pe[None] - p[k:self.n + k]
        lin = np.empty_like(z)
        ang = np.zeros_like(z)
        for i, j in enumerate(self.joints):
            if j.kind == "R":
                a, b = z[i], r[i]
                lin[i] = (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                          a[0] * b[1] - a[1] * b[0])
                ang[i] = a
            else:
                lin[i] = z[i]
        return np.concatenate([lin, ang], axis=1).transpose(2, 1, 0)   # (N, 6, n)

    def geometric_jacobian(self, q) -> np.ndarray:
        r"""Geometric Jacobian in the world frame, rows (v; omega).

        Column i is :math:`(z \times (p_e - o);\ z)` for a revolute joint and
        :math:`(z;\ 0)` for a prismatic one, with :math:`z, o` the axis and
        origin of the joint's frame (:math:`i-1` standard, :math:`i` modified)
        and :math:`p_e` the end-effector (tool) point.

        Parameters
        ----------
        q : array_like, shape (..., n)
            Joint values.

        Returns
        -------
        numpy.ndarray
            Jacobians, shape ``(..., 6, n)``.

        Raises
        ------
        InvalidInputError
            If ``q`` has the wrong trailing size or a non-finite entry.
        """
        R, p, _, pe, lead = self._chain(q)
        return self._jacobian_from_chain(R, p, pe).reshape(lead + (6, self.n))

    def position_jacobian(self, q) -> np.ndarray:
        r"""Position Jacobian :math:`\partial p / \partial q`.

        Parameters
        ----------
        q : array_like, shape (..., n)
            Joint values.

        Returns
        -------
        numpy.ndarray
            Jacobians, shape ``(..., 3, n)``.

        Raises
        ------
        InvalidInputError
            If ``q`` has the wrong trailing size or a non-finite entry.
        """
        return self.geometric_jacobian(q)[..., :3, :]

    def position_and_jacobian(self, q):
        r"""Position and position Jacobian from a single pass over the chain.

        Parameters
        ----------
        q : array_like, shape (..., n)
            Joint values.

        Returns
        -------
        p : numpy.ndarray
            Positions, shape ``(..., 3)``.
        J : numpy.ndarray
            Position Jacobians, shape ``(..., 3, n)``.

        Raises
        ------
        InvalidInputError
            If ``q`` has the wrong trailing size or a non-finite entry.
        """
        R, p, _, pe, lead = self._chain(q)
        J = self._jacobian_from_chain(R, p, pe)[:, :3, :]
        return pe.T.reshape(lead + (3,)), J.reshape(lead + (3, self.n))

    # ---------------------------------------------------------------- symbolic
    def fk_symbolic(self, q=None):
        r"""The pose as a casadi ``SX`` 4x4 expression and its symbol.

        Constant angles whose cosine or sine is 0 or +-1 to machine precision
        are snapped so that the printed expression is clean.

        Parameters
        ----------
        q : casadi.SX or casadi.MX, optional
            A column (or row) symbol with n entries; default a new ``SX``
            symbol ``q``.

        Returns
        -------
        T : casadi.SX or casadi.MX
            The 4x4 pose.
        q : casadi.SX or casadi.MX
            The symbol used.

        Raises
        ------
        InvalidInputError
            If ``q`` is not a casadi symbol/expression with n entries.
        """
        return dh_symbolic.fk_symbolic(self, q)

    @cached_property
    def _jac_function(self):
        return dh_symbolic.position_jacobian_function(self)

    def position_jacobian_ad(self, q) -> np.ndarray:
        r"""Position Jacobian by casadi automatic differentiation.

        Parameters
        ----------
        q : array_like, shape (..., n)
            Joint values; an empty batch gives an empty result.

        Returns
        -------
        numpy.ndarray
            Jacobians, shape ``(..., 3, n)``.

        Raises
        ------
        InvalidInputError
            If ``q`` has the wrong trailing size or a non-finite entry.
        """
        q = self._check_q(q)
        return dh_symbolic.evaluate_position_jacobian(self._jac_function, q, self.n)

    def symbolic_strings(self) -> dict[str, str]:
        r"""Printable ``T0n`` and (square position Jacobians only) ``det J``.

        Returns
        -------
        dict of str to str
            ``{"T0n": ..., "det_J": ...}``.
        """
        return dh_symbolic.symbolic_strings(self)
