r"""Input validation shared by the toolkit: clear messages, never NaN.

Every public function of :mod:`kinematics` (and many of :mod:`planning`) runs
its arguments through these helpers, so that bad input raises
:class:`~kinematics.errors.InvalidInputError` naming the argument instead of
returning NaN or failing deep inside numpy or casadi.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from .errors import InvalidInputError

TWO_PI = 2.0 * math.pi


def as_array(name: str, value, shape: Sequence[int | None] | None = None,
             *, trailing: Sequence[int] | None = None) -> np.ndarray:
    r"""Return ``value`` as a finite float array, or raise :class:`InvalidInputError`.

    Parameters
    ----------
    name : str
        Name of the argument, used in the error message.
    value : array_like
        The input.
    shape : sequence of int or None, optional
        Exact required shape; ``None`` entries match any length.
    trailing : sequence of int, optional
        Required trailing dimensions (any leading batch dimensions allowed).

    Returns
    -------
    numpy.ndarray
        A float array (a copy only when a conversion was needed).

    Raises
    ------
    InvalidInputError
        If ``value`` is not numeric, has the wrong shape or is not finite.
    """
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"{name}: expected numbers, got {value!r}") from exc
    if shape is not None:
        ok = arr.ndim == len(shape) and all(
            s is None or s == n for s, n in zip(shape, arr.shape))
        if not ok:
            want = "(" + ", ".join("any" if s is None else str(s) for s in shape) + ")"
            raise InvalidInputError(f"{name}: expected shape {want}, got {arr.shape}")
    if trailing is not None:
        t = tuple(trailing)
        if arr.ndim < len(t) or arr.shape[arr.ndim - len(t):] != t:
            raise InvalidInputError(
                f"{name}: expected trailing shape {t}, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InvalidInputError(f"{name}: contains non-finite values ({value!r})")
    return arr


def finite(name: str, value) -> float:
    r"""Return ``value`` as a finite float.

    Parameters
    ----------
    name : str
        Name of the argument, used in the error message.
    value : float
        The input (a real scalar).

    Returns
    -------
    float
        ``float(value)``.

    Raises
    ------
    InvalidInputError
        If ``value`` is not a real number or is NaN or infinite.
    """
    return float(as_array(name, value, shape=()))


def positive(name: str, value: float, *, allow_inf: bool = False) -> float:
    r"""Return ``value`` as a float if it is > 0 (and finite unless ``allow_inf``).

    Parameters
    ----------
    name : str
        Name of the argument, used in the error message.
    value : float
        The input.
    allow_inf : bool, optional
        Accept ``+inf`` (default ``False``).

    Returns
    -------
    float
        ``float(value)``.

    Raises
    ------
    InvalidInputError
        If ``value`` is not a number, is NaN, is <= 0 or (unless ``allow_inf``)
        is infinite.
    """
    try:
        v = float(value)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"{name}: expected a number, got {value!r}") from exc
    if np.isnan(v) or v <= 0 or (np.isinf(v) and not allow_inf):
        kind = "positive" if allow_inf else "positive and finite"
        raise InvalidInputError(f"{name}: must be {kind}, got {value!r}")
    return v


def nonnegative(name: str, value: float) -> float:
    r"""Return ``value`` as a float if it is finite and >= 0 (tolerances).

    Parameters
    ----------
    name : str
        Name of the argument, used in the error message.
    value : float
        The input.

    Returns
    -------
    float
        ``float(value)``.

    Raises
    ------
    InvalidInputError
        If ``value`` is not a number, is NaN, negative or infinite.
    """
    v = finite(name, value)
    if v < 0:
        raise InvalidInputError(f"{name}: must be >= 0, got {value!r}")
    return v


def wrap_angle(angle):
    r"""Wrap angles to the interval :math:`(-\pi, \pi]` (footnote 3 of exercise 3).

    Angles already in the interval are returned unchanged.  Others are reduced
    as ``atan2(sin a, cos a)``: numpy's ``sin``/``cos`` reduce their argument
    exactly (Payne-Hanek), so the result is correct to about one ulp of
    :math:`\pi` even for :math:`|a| = 10^{17}`, where subtracting multiples of
    a rounded :math:`2\pi` would be off by metres of arm motion.

    Parameters
    ----------
    angle : float or array_like
        Angle(s) [rad], finite.

    Returns
    -------
    float or numpy.ndarray
        The wrapped angle(s), same shape (a float for scalar input).

    Raises
    ------
    InvalidInputError
        If an angle is not finite.
    """
    a = as_array("angle", angle)
    inside = (a > -math.pi) & (a <= math.pi)
    w = np.where(inside, a, np.arctan2(np.sin(a), np.cos(a)))
    w = np.where(w <= -math.pi, math.pi, w)
    return w if w.ndim else float(w)


def angle_in_window(angle: float, lower: float, upper: float, tol: float = 0.0):
    r"""The representative :math:`a + 2k\pi` of ``angle`` inside ``[lower, upper]``.

    Parameters
    ----------
    angle : float
        Angle [rad].
    lower, upper : float
        The window [rad], ``lower <= upper``; it may be wider than
        :math:`2\pi` and need not contain 0.
    tol : float, optional
        The window is widened by ``tol`` on both sides.

    Returns
    -------
    float or None
        ``wrap_angle(angle)`` if it lies in the window, else the smallest
        representative in the window, or ``None`` if there is none.

    Raises
    ------
    InvalidInputError
        If an argument is not finite or ``lower > upper``.
    """
    w = wrap_angle(finite("angle", angle))
    lo, hi, tol = finite("lower", lower), finite("upper", upper), nonnegative("tol", tol)
    if lo > hi:
        raise InvalidInputError(f"lower: {lower!r} exceeds upper {upper!r}")
    lo, hi = lo - tol, hi + tol
    if lo <= w <= hi:
        return w
    k = math.ceil((lo - w) / TWO_PI)
    for kk in (k - 1, k, k + 1):          # guard the rounding of the division
        c = w + kk * TWO_PI
        if lo <= c <= hi:
            return c
    return None
