r"""Joint-space paths :math:`q(s)`, :math:`s \in [s_0, s_1]`.

The :class:`Path` protocol is toppra's call convention plus what exact methods
need: ``path(s, order)`` returns :math:`q^{(order)}(s)` (``order`` 0..3, shape
``s.shape + (dof,)``), ``dof``, ``s_range`` and ``breakpoints`` (parameters
where some derivative may jump, both ends included).  Two implementations are
exact:

* :class:`PolynomialPath`: one polynomial in :math:`s`;
* :class:`PiecewisePolynomialPath`: polynomial pieces (a ``scipy.interpolate.PPoly``,
  a list of segments, or the waypoint constructors of :mod:`planning.waypoints`).

Both expose ``pieces``: the exact polynomial of every piece in its local variable
:math:`u = s - s_a`, which the references, solvers and peak searches use piece
by piece.  Any other object with ``__call__(s, order)``, ``dof`` and an interval
(``s_range`` or toppra's ``path_interval``) is accepted by :func:`as_path` as a
:class:`CallablePath`, usable by the methods that work from samples.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import factorial
from typing import Protocol, runtime_checkable

import numpy as np
from scipy.interpolate import PPoly

from kinematics.validation import as_array

from .errors import InvalidInputError

#: Relative slack when checking that ``s`` lies in ``s_range`` (rounding of callers'
#: grids: a few ulps of the interval length).
S_TOL = 1e-12
#: Largest derivative order a path evaluates (jerk needs 3; the tests use 4).
MAX_ORDER = 4


@runtime_checkable
class Path(Protocol):
    r"""What every planning method accepts: :math:`q(s)` and its derivatives."""

    @property
    def dof(self) -> int: ...

    @property
    def s_range(self) -> tuple[float, float]: ...

    @property
    def breakpoints(self) -> tuple[float, ...]: ...

    def __call__(self, s, order: int = 0) -> np.ndarray: ...


@dataclass(frozen=True)
class Piece:
    r"""One polynomial piece: :math:`q(s) = \sum_k c_k (s - s_a)^k` on :math:`[s_a, s_b]`.

    ``coef`` has shape ``(degree + 1, dof)``, ascending powers.
    """

    s_a: float
    s_b: float
    coef: np.ndarray

    def derivative(self, order: int) -> np.ndarray:
        r"""Local coefficients of :math:`q^{(order)}`, shape ``(max(deg+1-order, 1), dof)``."""
        return derivative_coefficients(self.coef, order)

    def joint(self, i: int, order: int = 0) -> np.polynomial.Polynomial:
        r"""Joint ``i``'s derivative as a ``Polynomial`` in the local variable :math:`u`."""
        return np.polynomial.Polynomial(self.derivative(order)[:, i])


def derivative_coefficients(c: np.ndarray, order: int) -> np.ndarray:
    r"""Ascending coefficients ``(deg+1, dof)`` of the ``order``-th derivative."""
    for _ in range(order):
        if len(c) == 1:
            return np.zeros((1, c.shape[1]))
        c = c[1:] * np.arange(1, len(c))[:, None]
    return c


def _check_order(order) -> int:
    if order not in range(MAX_ORDER + 1):
        raise InvalidInputError(f"order: must be 0..{MAX_ORDER}, got {order!r}")
    return int(order)


def _check_range(s_range) -> tuple[float, float]:
    r = as_array("s_range", s_range, shape=(2,))
    if not r[1] > r[0]:
        raise InvalidInputError(f"s_range: need s0 < s1, got {tuple(r)}")
    return float(r[0]), float(r[1])


class _Exact:
    """Shared behaviour of the exact (piecewise-polynomial) paths."""

    pieces: tuple[Piece, ...]

    @property
    def s_range(self) -> tuple[float, float]:
        return self.pieces[0].s_a, self.pieces[-1].s_b

    @property
    def breakpoints(self) -> tuple[float, ...]:
        return (self.pieces[0].s_a, *[p.s_b for p in self.pieces])

    @property
    def length(self) -> float:
        """Length of the parameter interval :math:`s_1 - s_0`."""
        s0, s1 = self.s_range
        return s1 - s0

    def check_s(self, s) -> np.ndarray:
        r"""Validate path parameters: finite and inside ``s_range`` (clipped)."""
        s = as_array("s", s)
        s0, s1 = self.s_range
        slack = S_TOL * max(1.0, abs(s0), abs(s1))
        if np.any(s < s0 - slack) or np.any(s > s1 + slack):
            raise InvalidInputError(f"s: the path parameter must lie in [{s0:g}, {s1:g}], "
                                    f"got values from {np.min(s):g} to {np.max(s):g}")
        return np.clip(s, s0, s1)

    def max_abs_derivative(self, order: int = 1):
        r"""Exact :math:`\max_s |q_i^{(order)}(s)|` per joint: ``(values, s_at)``.

        Candidates are the piece ends and the real roots of the next derivative
        inside each piece.
        """
        vals = np.full(self.dof, -1.0)
        where = np.zeros(self.dof)
        for p in self.pieces:
            h = p.s_b - p.s_a
            for i in range(self.dof):
                f, df = p.joint(i, order), p.joint(i, order + 1)
                cand = [0.0, h] + real_roots(df, 0.0, h)
                v = np.abs(f(np.array(cand)))
                k = int(np.argmax(v))
                if v[k] > vals[i]:
                    vals[i], where[i] = v[k], p.s_a + cand[k]
        return vals, where

    def to_ppoly(self) -> PPoly:
        r"""The path as a ``scipy.interpolate.PPoly`` (coefficients ``(k, m, dof)``)."""
        deg = max(p.coef.shape[0] for p in self.pieces)
        c = np.zeros((deg, len(self.pieces), self.dof))
        for m, p in enumerate(self.pieces):
            c[deg - p.coef.shape[0]:, m, :] = p.coef[::-1]
        return PPoly(c, np.array(self.breakpoints))


def real_roots(poly: np.polynomial.Polynomial, lo: float, hi: float,
               imag_tol: float = 1e-10) -> list[float]:
    r"""Real roots of ``poly`` strictly inside ``(lo, hi)``; none for a constant."""
    c = np.trim_zeros(poly.coef, "b")
    if c.size < 2:
        return []
    r = np.atleast_1d(np.polynomial.Polynomial(c).roots())
    return sorted(float(x.real) for x in r if abs(x.imag) <= imag_tol and lo < x.real < hi)


@dataclass(frozen=True)
class PolynomialPath(_Exact):
    r"""Polynomial joint path :math:`q(s) = \sum_k c_k s^k` on ``s_range`` (default [0, 1]).

    Parameters
    ----------
    coefficients : array_like, shape ``(degree + 1, dof)``
        Ascending powers of :math:`s`: row ``k`` is :math:`c_k`.
    s_range : tuple of float, optional
        The parameter interval :math:`[s_0, s_1]`.

    Raises
    ------
    InvalidInputError
        Non-finite coefficients, a wrong shape or an empty interval.
    """

    coefficients: np.ndarray
    s_range: tuple = (0.0, 1.0)

    def __post_init__(self):
        c = as_array("coefficients", self.coefficients, shape=(None, None))
        if c.shape[0] < 1 or c.shape[1] < 1:
            raise InvalidInputError(f"coefficients: need shape (degree + 1, dof), got {c.shape}")
        object.__setattr__(self, "coefficients", c)
        object.__setattr__(self, "s_range", _check_range(self.s_range))
        s0, s1 = self.s_range
        # Taylor coefficients at s0: the local polynomial of the single piece
        local = np.array([np.polynomial.polynomial.polyval(s0, derivative_coefficients(c, k))
                          / factorial(k) for k in range(c.shape[0])])
        object.__setattr__(self, "pieces", (Piece(s0, s1, local.reshape(c.shape)),))

    @property
    def dof(self) -> int:
        return self.coefficients.shape[1]

    @property
    def degree(self) -> int:
        return self.coefficients.shape[0] - 1

    def derivative_coefficients(self, order: int) -> np.ndarray:
        r"""Coefficients (ascending in :math:`s`) of :math:`q^{(order)}(s)`."""
        return derivative_coefficients(self.coefficients, order)

    def __call__(self, s, order: int = 0) -> np.ndarray:
        order = _check_order(order)
        s = self.check_s(s)
        c = self.derivative_coefficients(order)
        flat = s.reshape(-1)
        out = np.zeros((self.dof, flat.size))     # joint-major: long inner loops
        for row in c[::-1]:                       # Horner (same operations, same bits)
            out *= flat
            out += row[:, None]
        return np.ascontiguousarray(out.T).reshape(s.shape + (self.dof,))

    def joint_polynomial(self, i: int, order: int = 0) -> np.polynomial.Polynomial:
        """``numpy.polynomial.Polynomial`` in :math:`s` of joint ``i``'s derivative."""
        return np.polynomial.Polynomial(self.derivative_coefficients(order)[:, i])


class PiecewisePolynomialPath(_Exact):
    r"""A joint path made of polynomial pieces, exact (no resampling).

    Parameters
    ----------
    ppoly : scipy.interpolate.PPoly
        Pieces on the increasing breakpoints ``ppoly.x``; values of shape ``(dof,)``
        (a scalar PPoly is a 1-joint path).

    Raises
    ------
    InvalidInputError
        Non-increasing breakpoints, non-finite coefficients.

    See Also
    --------
    from_segments, planning.waypoints.waypoint_path, planning.waypoints.hermite_path
    """

    def __init__(self, ppoly: PPoly):
        if not isinstance(ppoly, PPoly):
            raise InvalidInputError(f"ppoly: expected a scipy.interpolate.PPoly, got "
                                    f"{type(ppoly).__name__}")
        x = as_array("ppoly.x", ppoly.x, shape=(None,))
        c = as_array("ppoly.c", ppoly.c)
        if c.ndim == 2:
            c = c[:, :, None]
        if c.ndim != 3:
            raise InvalidInputError(f"ppoly: values must be vectors (dof,), got c of shape "
                                    f"{ppoly.c.shape}")
        if x.size < 2 or np.any(np.diff(x) <= 0):
            raise InvalidInputError("ppoly.x: breakpoints must be strictly increasing")
        self._pp = PPoly(c, x, extrapolate=False)
        self._d = [self._pp] + [self._pp.derivative(k) for k in range(1, MAX_ORDER + 1)]
        self.pieces = tuple(Piece(float(x[m]), float(x[m + 1]), c[::-1, m, :].copy())
                            for m in range(x.size - 1))

    @classmethod
    def from_segments(cls, segments) -> PiecewisePolynomialPath:
        r"""Build from ``[(s_a, s_b, coef), ...]``: contiguous pieces, ``coef`` of shape
        ``(degree + 1, dof)`` in ascending powers of :math:`s - s_a`."""
        segments = list(segments)
        if not segments:
            raise InvalidInputError("segments: need at least one segment")
        x = [float(segments[0][0])]
        coefs = []
        for k, (a, b, coef) in enumerate(segments):
            coef = as_array(f"segments[{k}].coef", coef)
            coef = coef[:, None] if coef.ndim == 1 else coef
            if abs(float(a) - x[-1]) > S_TOL * max(1.0, abs(x[-1])):
                raise InvalidInputError(f"segments[{k}]: starts at {a!r}, the previous "
                                        f"segment ends at {x[-1]!r}")
            x.append(float(b))
            coefs.append(coef)
        dof = coefs[0].shape[1]
        if any(c.shape[1] != dof for c in coefs):
            raise InvalidInputError("segments: every segment needs the same number of joints")
        deg = max(c.shape[0] for c in coefs)
        c = np.zeros((deg, len(coefs), dof))
        for m, cf in enumerate(coefs):
            c[deg - cf.shape[0]:, m, :] = cf[::-1]
        return cls(PPoly(c, np.array(x)))

    @property
    def dof(self) -> int:
        return self._pp.c.shape[2]

    def __call__(self, s, order: int = 0) -> np.ndarray:
        order = _check_order(order)
        s = self.check_s(s)
        out = self._d[order](s)
        # PPoly is right-continuous; at the last breakpoint use the last piece
        return out.reshape(s.shape + (self.dof,))

    def __repr__(self) -> str:
        return (f"PiecewisePolynomialPath(dof={self.dof}, pieces={len(self.pieces)}, "
                f"s_range={self.s_range})")


@dataclass(frozen=True)
class CallablePath:
    r"""Any ``f(s, order)`` path (toppra style): usable by methods that work from samples.

    Exact methods (closed forms, the phase-plane reference, exact peak search)
    need :attr:`pieces` and reject it with a clear error.
    """

    function: object
    dof: int
    s_range: tuple
    breakpoints: tuple = ()

    def __post_init__(self):
        object.__setattr__(self, "s_range", _check_range(self.s_range))
        bps = sorted({*self.s_range, *[float(b) for b in self.breakpoints]})
        object.__setattr__(self, "breakpoints", tuple(bps))

    def __call__(self, s, order: int = 0) -> np.ndarray:
        order = _check_order(order)
        s = as_array("s", s)
        out = np.asarray(self.function(s, order), dtype=float)
        return out.reshape(s.shape + (self.dof,))


def as_path(path) -> Path:
    r"""Return ``path`` as an object of the :class:`Path` protocol.

    Exact paths pass through; a toppra-style object (``__call__(s, order)``,
    ``dof`` and ``path_interval`` or ``s_range``) becomes a :class:`CallablePath`.

    Raises
    ------
    InvalidInputError
        If ``path`` is none of these.
    """
    if isinstance(path, _Exact):
        return path
    if isinstance(path, CallablePath):
        return path
    if callable(path) and hasattr(path, "dof"):
        rng = getattr(path, "s_range", None)
        if rng is None:
            rng = getattr(path, "path_interval", None)
        if rng is not None:
            return CallablePath(path, int(path.dof), tuple(np.asarray(rng, float)),
                                tuple(getattr(path, "breakpoints", ())))
    raise InvalidInputError(f"path: expected a Path (path(s, order), dof, s_range), got "
                            f"{type(path).__name__}")


def exact_pieces(path, method: str) -> tuple[Piece, ...]:
    r"""The polynomial pieces of ``path``, or a clear error naming ``method``."""
    pieces = getattr(path, "pieces", None)
    if pieces is None:
        raise InvalidInputError(f"path: {method} needs a piecewise-polynomial path "
                                f"(PolynomialPath or PiecewisePolynomialPath), got "
                                f"{type(path).__name__}")
    return pieces


def check_dof(name: str, values, dof: int) -> np.ndarray:
    r"""``values`` as a vector of ``dof`` numbers, or an error naming ``name``."""
    v = np.asarray(values, dtype=float).reshape(-1)
    if v.size != dof:
        raise InvalidInputError(f"{name}: {v.size} values for a {dof}-joint path")
    return v


def cubic_hermite_path(q_a, q_b, dq_a, dq_b) -> PolynomialPath:
    r"""Cubic joint path on [0, 1] with :math:`q(0), q(1), q'(0), q'(1)` given.

    :math:`q(s) = q_A + q'_A s + (3\Delta - 2q'_A - q'_B) s^2 + (-2\Delta + q'_A + q'_B) s^3`,
    :math:`\Delta = q_B - q_A`.
    """
    q_a = as_array("q_a", q_a, shape=(None,))
    n = q_a.size
    q_b = as_array("q_b", q_b, shape=(n,))
    dq_a = as_array("dq_a", dq_a, shape=(n,))
    dq_b = as_array("dq_b", dq_b, shape=(n,))
    D = q_b - q_a
    return PolynomialPath(np.stack([q_a, dq_a, 3 * D - (2 * dq_a + dq_b),
                                    -2 * D + (dq_a + dq_b)]))


def straight_path(q_a, q_b) -> PolynomialPath:
    r"""Straight joint segment :math:`q_A + (q_B - q_A) s`, :math:`s \in [0, 1]`."""
    q_a = as_array("q_a", q_a, shape=(None,))
    q_b = as_array("q_b", q_b, shape=(q_a.size,))
    return PolynomialPath(np.stack([q_a, q_b - q_a]))
