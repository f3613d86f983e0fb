r"""Denavit-Hartenberg tables: numeric (numpy, batched) and symbolic (casadi) FK.

One :class:`DHTable` gives, from the same rows,

* ``fk(q)``: :math:`{}^0T_n(q)` for a batch of configurations ``q (..., n)``
  with no Python loop over configurations;
* ``fk_symbolic()``: the same matrix as a casadi ``SX`` expression;
* ``position_jacobian_ad(q)``: the position Jacobian by casadi automatic
  differentiation;
* ``geometric_jacobian(q)``: the 6 x n geometric Jacobian from the frame axes.

Convention (standard D-H): :math:`A_i = R_z(\theta_i) T_z(d_i) T_x(a_i) R_x(\alpha_i)`;
a revolute joint adds :math:`q_i` to :math:`\theta_i`, a prismatic one to :math:`d_i`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Literal

import numpy as np

from .errors import InvalidInputError
from .validation import as_array

JointKind = Literal["R", "P"]


@dataclass(frozen=True)
class DHJoint:
    r"""One D-H row: constant parameters and the kind of joint.

    Parameters
    ----------
    alpha, a, d, theta : float
        Twist [rad], length [m], offset [m] and angle [rad]; the joint variable
        is added to ``theta`` (revolute, ``kind="R"``) or to ``d`` (``"P"``).
    kind : {"R", "P"}
    """

    alpha: float
    a: float
    d: float
    theta: float
    kind: JointKind = "R"

    def __post_init__(self):
        if self.kind not in ("R", "P"):
            raise InvalidInputError(f"kind: must be 'R' or 'P', got {self.kind!r}")
        for name in ("alpha", "a", "d", "theta"):
            v = getattr(self, name)
            as_array(name, v, shape=())
            object.__setattr__(self, name, float(v))


def _clean(x: float) -> float:
    """Snap cos/sin of constant angles to exact 0, +1 or -1 (for clean symbolic FK)."""
    for v in (0.0, 1.0, -1.0):
        if abs(x - v) < 1e-15:
            return v
    return x


@dataclass(frozen=True)
class DHTable:
    r"""A serial robot described by D-H rows.

    Parameters
    ----------
    joints : tuple of DHJoint
    name : str, optional
    """

    joints: tuple[DHJoint, ...]
    name: str = field(default="robot")

    def __post_init__(self):
        object.__setattr__(self, "joints", tuple(self.joints))
        if not self.joints or not all(isinstance(j, DHJoint) for j in self.joints):
            raise InvalidInputError("joints: expected a non-empty sequence of DHJoint")

    @classmethod
    def from_rows(cls, rows, kinds: str, name: str = "robot") -> DHTable:
        r"""Build from rows ``[alpha, a, d, theta]`` and a kinds string such as ``"RPP"``."""
        rows = as_array("rows", rows, shape=(None, 4))
        if len(kinds) != len(rows):
            raise InvalidInputError(
                f"kinds: expected {len(rows)} letters, got {kinds!r}")
        return cls(tuple(DHJoint(*r, kind=k) for r, k in zip(rows, kinds)), name)

    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self.joints)

    @property
    def kinds(self) -> str:
        return "".join(j.kind for j in self.joints)

    def rows(self) -> list[list[float]]:
        """The constant table as rows ``[alpha, a, d, theta]``."""
        return [[j.alpha, j.a, j.d, j.theta] for j in self.joints]

    # ------------------------------------------------------------------ numeric
    def _check_q(self, q) -> np.ndarray:
        return as_array("q", q, trailing=(self.n,))

    def _chain(self, q):
        r"""Rotations ``(n+1, 3, 3, N)`` and origins ``(n+1, 3, N)`` of all frames.

        Structure-of-arrays layout (batch on the last, contiguous axis) so that
        composing frames is a handful of vectorised products, with a loop over
        joints only.
        """
        q = self._check_q(q)
        flat = q.reshape(-1, self.n).T                       # (n, N)
        N = flat.shape[1]
        R = np.empty((self.n + 1, 3, 3, N))
        p = np.empty((self.n + 1, 3, N))
        R[0] = np.eye(3)[:, :, None]
        p[0] = 0.0
        for i, j in enumerate(self.joints):
            th = j.theta + (flat[i] if j.kind == "R" else 0.0)
            d = j.d + (flat[i] if j.kind == "P" else 0.0)
            ct, st = np.cos(th) + np.zeros(N), np.sin(th) + np.zeros(N)
            ca, sa = np.cos(j.alpha), np.sin(j.alpha)
            A = np.array([[ct, -st * ca, st * sa], [st, ct * ca, -ct * sa],
                          [np.zeros(N), np.full(N, sa), np.full(N, ca)]])
            t = np.array([j.a * ct, j.a * st, d + np.zeros(N)])
            Rp = R[i]
            R[i + 1] = np.einsum("ikn,kjn->ijn", Rp, A, optimize=False)
            p[i + 1] = np.einsum("ikn,kn->in", Rp, t, optimize=False) + p[i]
        return R, p, q.shape[:-1]

    def frames(self, q) -> np.ndarray:
        r"""Frames :math:`{}^0T_i`, i = 0..n, shape ``(..., n+1, 4, 4)``."""
        R, p, lead = self._chain(q)
        out = np.zeros((R.shape[-1], self.n + 1, 4, 4))
        out[..., :3, :3] = R.transpose(3, 0, 1, 2)
        out[..., :3, 3] = p.transpose(2, 0, 1)
        out[..., 3, 3] = 1.0
        return out.reshape(lead + (self.n + 1, 4, 4))

    def fk(self, q) -> np.ndarray:
        r"""End-effector pose :math:`{}^0T_n(q)`, shape ``(..., 4, 4)``."""
        return self.frames(q)[..., -1, :, :]

    def position(self, q) -> np.ndarray:
        r"""End-effector position :math:`{}^0p_n(q)` [m], shape ``(..., 3)``."""
        _, p, lead = self._chain(q)
        return p[-1].T.reshape(lead + (3,))

    def _jacobian_from_chain(self, R, p):
        z = R[:-1, :, 2, :]                                   # (n, 3, N)
        r = p[-1][None] - p[:-1]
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
        r"""Geometric Jacobian, shape ``(..., 6, n)``: rows (v; omega).

        Column i is :math:`(z_{i-1} \times (p_n - p_{i-1});\ z_{i-1})` for a
        revolute joint and :math:`(z_{i-1};\ 0)` for a prismatic one.
        """
        R, p, lead = self._chain(q)
        return self._jacobian_from_chain(R, p).reshape(lead + (6, self.n))

    def position_jacobian(self, q) -> np.ndarray:
        r"""Position Jacobian :math:`\partial p / \partial q`, shape ``(..., 3, n)``."""
        return self.geometric_jacobian(q)[..., :3, :]

    def position_and_jacobian(self, q):
        r"""``(p, J)``: position ``(..., 3)`` and position Jacobian ``(..., 3, n)``
        from a single pass over the chain (the fast path for large batches)."""
        R, p, lead = self._chain(q)
        J = self._jacobian_from_chain(R, p)[:, :3, :]
        return p[-1].T.reshape(lead + (3,)), J.reshape(lead + (3, self.n))

    # ---------------------------------------------------------------- symbolic
    def fk_symbolic(self, q=None):
        r"""Return ``(T, q)``: :math:`{}^0T_n` as a casadi ``SX`` 4x4 and its symbol.

        Constant angles whose cosine or sine is 0 or +-1 to machine precision
        are snapped so that the printed expression is clean.
        """
        import casadi as ca

        if q is None:
            q = ca.SX.sym("q", self.n)
        T = ca.SX.eye(4)
        for i, j in enumerate(self.joints):
            if j.kind == "R":
                th = q[i] + j.theta if j.theta != 0.0 else q[i]
                ct, st = ca.cos(th), ca.sin(th)
                d = ca.SX(j.d)
            else:
                ct, st = ca.SX(_clean(np.cos(j.theta))), ca.SX(_clean(np.sin(j.theta)))
                d = q[i] + j.d if j.d != 0.0 else q[i]
            ca_, sa_ = _clean(np.cos(j.alpha)), _clean(np.sin(j.alpha))
            A = ca.SX.zeros(4, 4)
            A[0, 0], A[0, 1], A[0, 2], A[0, 3] = ct, -st * ca_, st * sa_, j.a * ct
            A[1, 0], A[1, 1], A[1, 2], A[1, 3] = st, ct * ca_, -ct * sa_, j.a * st
            A[2, 1], A[2, 2], A[2, 3] = sa_, ca_, d
            A[3, 3] = 1.0
            T = ca.mtimes(T, A)
        return T, q

    @cached_property
    def _jac_function(self):
        import casadi as ca

        T, q = self.fk_symbolic()
        p = T[:3, 3]
        return ca.Function("J", [q], [ca.jacobian(p, q)])

    def position_jacobian_ad(self, q) -> np.ndarray:
        r"""Position Jacobian by casadi automatic differentiation, shape ``(..., 3, n)``."""
        q = self._check_q(q)
        flat = q.reshape(-1, self.n)
        f = self._jac_function
        if len(flat) == 1:
            out = np.array(f(flat[0])).reshape(1, 3, self.n)
        else:
            Jm = np.array(f.map(len(flat))(flat.T))          # (3, n*N)
            out = Jm.reshape(3, len(flat), self.n).transpose(1, 0, 2)
        return out.reshape(q.shape[:-1] + (3, self.n))

    def symbolic_strings(self) -> dict[str, str]:
        r"""Printable ``T0n`` and ``det J`` (square position Jacobians only)."""
        import casadi as ca

        T, q = self.fk_symbolic()
        out = {"T0n": str(T)}
        if self.n == 3:
            out["det_J"] = str(ca.det(ca.jacobian(T[:3, 3], q)))
        return out


def finite_difference_jacobian(f, q, h: float = 1e-6) -> np.ndarray:
    r"""Central-difference Jacobian of ``f: R^n -> R^m`` at a single ``q`` (m x n)."""
    q = as_array("q", q, shape=(None,))
    cols = []
    for i in range(q.size):
        e = np.zeros_like(q)
        e[i] = h
        cols.append((np.asarray(f(q + e)) - np.asarray(f(q - e))) / (2 * h))
    return np.stack(cols, axis=-1)
