r"""Paths through waypoints: C^2 cubic splines and C^1 cubic Hermite segments.

Both return an exact :class:`~planning.paths.PiecewisePolynomialPath`, so every
method of the toolkit handles them piece by piece, with the knots as
breakpoints.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicHermiteSpline, CubicSpline

from kinematics.validation import as_array

from .errors import InvalidInputError
from .paths import PiecewisePolynomialPath

#: Boundary conditions of :func:`waypoint_path` (scipy's ``CubicSpline`` names).
SPLINE_BC = ("not-a-knot", "clamped", "natural")
#: Knots closer than this (relative to the knot span) count as repeated.
KNOT_TOL = 1e-12


def _waypoints(waypoints) -> np.ndarray:
    try:
        rows = [np.asarray(w, dtype=float).reshape(-1) for w in waypoints]
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"waypoints: expected a sequence of joint vectors, got "
                                f"{waypoints!r}") from exc
    if len(rows) < 2:
        raise InvalidInputError(f"waypoints: need at least 2 waypoints, got {len(rows)}")
    sizes = {r.size for r in rows}
    if len(sizes) != 1:
        raise InvalidInputError(f"waypoints: every waypoint needs the same number of joints, "
                                f"got lengths {sorted(sizes)}")
    w = as_array("waypoints", np.stack(rows))
    if w.shape[1] < 1:
        raise InvalidInputError("waypoints: waypoints have no joints")
    return w


def _knots(s, w: np.ndarray) -> np.ndarray:
    if s is None:
        seg = np.linalg.norm(np.diff(w, axis=0), axis=1)
        if np.any(seg == 0):
            k = int(np.flatnonzero(seg == 0)[0])
            raise InvalidInputError(f"waypoints: waypoints {k} and {k + 1} are equal, so the "
                                    "chord-length knots repeat; pass knots s explicitly")
        return np.concatenate([[0.0], np.cumsum(seg)])
    s = as_array("s", s, shape=(w.shape[0],))
    d = np.diff(s)
    if np.any(d <= KNOT_TOL * max(1.0, float(np.ptp(s)))):
        k = int(np.flatnonzero(d <= KNOT_TOL * max(1.0, float(np.ptp(s))))[0])
        raise InvalidInputError(f"s: knots must be strictly increasing, got s[{k}] = {s[k]!r} "
                                f"and s[{k + 1}] = {s[k + 1]!r}")
    return s


def waypoint_path(waypoints, s=None, *, bc: str = "not-a-knot",
                  tangents=None) -> PiecewisePolynomialPath:
    r"""C^2 cubic spline :math:`q(s)` through the waypoints.

    Parameters
    ----------
    waypoints : array_like, shape ``(m, dof)``
        Joint positions [rad or m], ``m >= 2``.
    s : array_like, shape ``(m,)``, optional
        Strictly increasing knots; default the cumulative chord length in joint space.
    bc : {"not-a-knot", "clamped", "natural"}
        End conditions: not-a-knot, zero or given end tangents (``"clamped"``),
        zero curvature (``"natural"``).  With two or three waypoints scipy
        reduces not-a-knot to a single polynomial.
    tangents : array_like, shape ``(2, dof)``, optional
        End tangents :math:`q'(s_0), q'(s_1)`; only with ``bc="clamped"``.

    Returns
    -------
    PiecewisePolynomialPath

    Raises
    ------
    InvalidInputError
        Fewer than 2 waypoints, waypoints of mixed lengths, non-finite values,
        repeated or non-increasing knots, an unknown ``bc``, tangents of the
        wrong shape.
    """
    w = _waypoints(waypoints)
    knots = _knots(s, w)
    if bc not in SPLINE_BC:
        raise InvalidInputError(f"bc: one of {SPLINE_BC}, got {bc!r}")
    if tangents is not None:
        if bc != "clamped":
            raise InvalidInputError(f"tangents: end tangents need bc='clamped', got bc={bc!r}")
        t = as_array("tangents", tangents, shape=(2, w.shape[1]))
        bc_type = ((1, t[0]), (1, t[1]))
    else:
        bc_type = bc
    if w.shape[0] == 2 and bc == "natural":
        bc_type = ((2, np.zeros(w.shape[1])), (2, np.zeros(w.shape[1])))
    return PiecewisePolynomialPath(CubicSpline(knots, w, bc_type=bc_type, axis=0))


def hermite_path(waypoints, tangents, s=None) -> PiecewisePolynomialPath:
    r"""C^1 cubic Hermite segments with the given tangent at every waypoint.

    On each segment :math:`[s_k, s_{k+1}]` the cubic matches
    :math:`q_k, q_{k+1}` and :math:`q'_k, q'_{k+1}`; :math:`q''` jumps at the
    interior knots.  With two waypoints on [0, 1] this is
    :func:`planning.paths.cubic_hermite_path`.

    Parameters
    ----------
    waypoints : array_like, shape ``(m, dof)``
    tangents : array_like, shape ``(m, dof)``
        :math:`dq/ds` at each waypoint.
    s : array_like, shape ``(m,)``, optional
        Strictly increasing knots; default ``0, 1, ..., m - 1``.

    Returns
    -------
    PiecewisePolynomialPath

    Raises
    ------
    InvalidInputError
        As :func:`waypoint_path`, and tangents of the wrong shape.
    """
    w = _waypoints(waypoints)
    t = as_array("tangents", tangents, shape=w.shape)
    knots = np.arange(w.shape[0], dtype=float) if s is None else _knots(s, w)
    return PiecewisePolynomialPath(CubicHermiteSpline(knots, w, t, axis=0))
