r"""Symbolic (casadi) forward kinematics of a :class:`~kinematics.dh.DHTable`.

Used through the table's methods ``fk_symbolic``, ``position_jacobian_ad`` and
``symbolic_strings``; the functions here take the table as first argument.
"""

from __future__ import annotations

import numpy as np

from .errors import InvalidInputError

#: Constant cosines/sines within this of 0, +1 or -1 are snapped (cos(pi/2) is
#: 6.1e-17 in floating point; the snap only cleans the printed expression).
SNAP_TOL = 1e-15


def _clean(x: float) -> float:
    """Snap cos/sin of constant angles to exact 0, +1 or -1 (for clean symbolic FK)."""
    for v in (0.0, 1.0, -1.0):
        if abs(x - v) < SNAP_TOL:
            return v
    return x


def _const(ca, T: np.ndarray):
    return ca.DM([[_clean(float(x)) for x in row] for row in T])


def fk_symbolic(table, q=None):
    r"""The pose of ``table`` as a casadi 4x4 expression, and its symbol.

    Parameters
    ----------
    table : DHTable
        The robot.
    q : casadi.SX or casadi.MX, optional
        A vector symbol/expression (or a numeric DM) with ``table.n`` entries (default: a new
        ``SX`` symbol named ``q``).

    Returns
    -------
    T : casadi.SX or casadi.MX
        The 4x4 pose :math:`T_{base} A_1 \cdots A_n T_{tool}`.
    q : casadi.SX or casadi.MX
        The symbol.

    Raises
    ------
    InvalidInputError
        If ``q`` is not a casadi vector with ``table.n`` entries.
    """
    import casadi as ca

    if q is None:
        q = ca.SX.sym("q", table.n)
    elif not isinstance(q, (ca.SX, ca.MX, ca.DM)):
        raise InvalidInputError(f"q: expected a casadi SX, MX or DM vector, got "
                                f"{type(q).__name__}")
    elif min(q.shape) != 1 or q.numel() != table.n:
        raise InvalidInputError(
            f"q: expected a casadi vector with {table.n} entries, got shape {q.shape}")
    T = _const(ca, table.base) if table.has_base_or_tool else None
    modified = table.convention == "modified"
    for i, j in enumerate(table.joints):
        if j.kind == "R":
            th = q[i] + j.theta if j.theta != 0.0 else q[i]
            ct, st = ca.cos(th), ca.sin(th)
            d = j.d
        else:
            ct, st = _clean(np.cos(j.theta)), _clean(np.sin(j.theta))
            d = q[i] + j.d if j.d != 0.0 else q[i]
        ca_, sa_ = _clean(np.cos(j.alpha)), _clean(np.sin(j.alpha))
        if modified:
            rows = [[ct, -st, 0, j.a], [ca_ * st, ca_ * ct, -sa_, -sa_ * d],
                    [sa_ * st, sa_ * ct, ca_, ca_ * d], [0, 0, 0, 1]]
        else:
            rows = [[ct, -st * ca_, st * sa_, j.a * ct], [st, ct * ca_, -ct * sa_, j.a * st],
                    [0, sa_, ca_, d], [0, 0, 0, 1]]
        A = ca.vertcat(*[ca.horzcat(*r) for r in rows])
        T = A if T is None else ca.mtimes(T, A)
    if table.has_base_or_tool:
        T = ca.mtimes(T, _const(ca, table.tool))
    return T, q


def position_jacobian_function(table):
    r"""A casadi ``Function`` mapping ``q (n,)`` to the 3 x n position Jacobian.

    Parameters
    ----------
    table : DHTable
        The robot.

    Returns
    -------
    casadi.Function
        ``J(q)`` by automatic differentiation of :func:`fk_symbolic`.

    Raises
    ------
    InvalidInputError
        Not for a valid table (its symbol is made here).
    """
    import casadi as ca

    T, q = fk_symbolic(table)
    return ca.Function("J", [q], [ca.jacobian(T[:3, 3], q)])


def evaluate_position_jacobian(f, q: np.ndarray, n: int) -> np.ndarray:
    r"""Evaluate a Jacobian ``Function`` on a batch (casadi ``map``; empty batches allowed).

    Parameters
    ----------
    f : casadi.Function
        From :func:`position_jacobian_function`.
    q : numpy.ndarray, shape (..., n)
        Validated joint values.
    n : int
        Number of joints.

    Returns
    -------
    numpy.ndarray
        Shape ``(..., 3, n)``.

    Raises
    ------
    InvalidInputError
        If ``q`` does not have trailing size ``n``.
    """
    if q.shape[-1:] != (n,):
        raise InvalidInputError(f"q: expected trailing shape ({n},), got {q.shape}")
    flat = q.reshape(-1, n)
    if len(flat) == 0:
        return np.zeros(q.shape[:-1] + (3, n))
    if len(flat) == 1:
        out = np.array(f(flat[0])).reshape(1, 3, n)
    else:
        Jm = np.array(f.map(len(flat))(flat.T))          # (3, n*N)
        out = Jm.reshape(3, len(flat), n).transpose(1, 0, 2)
    return out.reshape(q.shape[:-1] + (3, n))


def symbolic_strings(table) -> dict[str, str]:
    r"""Printable ``T0n`` and, for 3 joints, ``det J`` of the position Jacobian.

    Parameters
    ----------
    table : DHTable
        The robot.

    Returns
    -------
    dict of str to str
        ``{"T0n": ...}`` plus ``"det_J"`` when ``table.n == 3``.

    Raises
    ------
    InvalidInputError
        Not for a valid table.
    """
    import casadi as ca

    T, q = fk_symbolic(table)
    out = {"T0n": str(T)}
    if table.n == 3:
        out["det_J"] = str(ca.det(ca.jacobian(T[:3, 3], q)))
    return out
