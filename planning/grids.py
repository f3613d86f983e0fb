r"""Gridpoints on the path parameter: uniform or Chebyshev (clustered at the ends)."""

from __future__ import annotations

import numpy as np

from .errors import InvalidInputError


def gridpoints(n: int, kind: str = "chebyshev") -> np.ndarray:
    r"""``n + 1`` gridpoints on [0, 1]: ``"uniform"`` or ``"chebyshev"`` (clustered at the ends)."""
    n = int(n)
    if n < 2:
        raise InvalidInputError(f"n: need at least 2 intervals, got {n}")
    u = np.linspace(0.0, 1.0, n + 1)
    if kind == "uniform":
        return u
    if kind == "chebyshev":
        g = 0.5 * (1.0 - np.cos(np.pi * u))
        g[0], g[-1] = 0.0, 1.0
        return g
    raise InvalidInputError(f"kind: 'uniform' or 'chebyshev', got {kind!r}")
