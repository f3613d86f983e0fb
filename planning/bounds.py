r"""Joint bounds: velocity (required), acceleration and jerk (optional)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kinematics.errors import InvalidInputError
from kinematics.validation import as_array


def _vector(name: str, value, n: int | None, allow_inf: bool) -> tuple[float, ...]:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"{name}: expected numbers, got {value!r}") from exc
    if arr.ndim > 1:
        raise InvalidInputError(f"{name}: expected one bound per joint (a vector), got shape "
                                f"{arr.shape}")
    arr = arr.reshape(-1)
    if arr.size == 0:
        raise InvalidInputError(f"{name}: no bounds given (need one per joint)")
    if n is not None and arr.size != n:
        raise InvalidInputError(f"{name}: expected {n} values (one per joint), got {arr.size}")
    if np.any(np.isnan(arr)) or np.any(arr <= 0):
        raise InvalidInputError(f"{name}: every bound must be positive, got {value!r}")
    if not allow_inf and not np.all(np.isfinite(arr)):
        raise InvalidInputError(f"{name}: must be finite, got {value!r}")
    return tuple(float(x) for x in arr)


@dataclass(frozen=True)
class JointBounds:
    r"""Symmetric joint bounds :math:`|\dot q_i| \le V_i`, :math:`|\ddot q_i| \le A_i`,
    :math:`|\dddot q_i| \le J_i` [rad/s, rad/s^2, rad/s^3].

    ``acceleration`` and ``jerk`` may be ``None`` (no bound) or contain
    ``inf`` for a joint without that bound.  Validated once, on construction.
    """

    velocity: tuple[float, ...]
    acceleration: tuple[float, ...] | None = None
    jerk: tuple[float, ...] | None = None

    def __post_init__(self):
        v = _vector("velocity", self.velocity, None, allow_inf=True)
        object.__setattr__(self, "velocity", v)
        for name in ("acceleration", "jerk"):
            val = getattr(self, name)
            if val is not None:
                object.__setattr__(self, name, _vector(name, val, len(v), allow_inf=True))
        if not (np.any(np.isfinite(self.v)) or np.any(np.isfinite(self.a))):
            raise InvalidInputError("velocity: every velocity and acceleration bound is "
                                    "infinite, so nothing limits the motion (its minimum time "
                                    "would be 0)")

    def check_dof(self, dof: int, what: str = "path") -> JointBounds:
        r"""Return ``self`` if it has ``dof`` joints, else raise naming ``bounds``."""
        if self.n != dof:
            raise InvalidInputError(f"bounds: {self.n} joints for a {dof}-joint {what}")
        return self

    @property
    def n(self) -> int:
        return len(self.velocity)

    @property
    def v(self) -> np.ndarray:
        return np.array(self.velocity)

    @property
    def a(self) -> np.ndarray:
        """Acceleration bounds, ``inf`` where absent."""
        return np.full(self.n, np.inf) if self.acceleration is None else np.array(self.acceleration)

    @property
    def j(self) -> np.ndarray:
        """Jerk bounds, ``inf`` where absent."""
        return np.full(self.n, np.inf) if self.jerk is None else np.array(self.jerk)

    @property
    def has_acceleration(self) -> bool:
        return bool(np.any(np.isfinite(self.a)))

    @property
    def has_jerk(self) -> bool:
        return bool(np.any(np.isfinite(self.j)))

    def by_order(self, order: int) -> np.ndarray:
        """Bounds on the derivative of the given order (1, 2 or 3)."""
        return {1: self.v, 2: self.a, 3: self.j}[order]


def check_positive_time(name: str, T) -> float:
    r"""Validate a motion time [s]: finite and > 0."""
    T = float(as_array(name, T, shape=()))
    if T <= 0:
        raise InvalidInputError(f"{name}: motion time must be positive, got {T!r} s")
    return T
