r"""Input validation shared by the toolkit: clear messages, never NaN."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from .errors import InvalidInputError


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


def positive(name: str, value: float, *, allow_inf: bool = False) -> float:
    r"""Return ``value`` as a float if it is > 0 (and finite unless ``allow_inf``)."""
    try:
        v = float(value)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"{name}: expected a number, got {value!r}") from exc
    if np.isnan(v) or v <= 0 or (np.isinf(v) and not allow_inf):
        kind = "positive" if allow_inf else "positive and finite"
        raise InvalidInputError(f"{name}: must be {kind}, got {value!r}")
    return v


def wrap_angle(angle):
    r"""Wrap angles to the interval :math:`(-\pi, \pi]` (footnote 3 of exercise 3)."""
    if isinstance(angle, float):
        return math.pi - math.fmod(math.pi - angle, 2 * math.pi) if angle <= math.pi \
            else angle - 2 * math.pi * math.ceil((angle - math.pi) / (2 * math.pi))
    a = np.asarray(angle, dtype=float)
    w = np.pi - np.mod(np.pi - a, 2.0 * np.pi)
    return w if w.ndim else float(w)
