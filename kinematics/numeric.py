r"""Small numerical helpers: a 1-D global minimiser and a finite-difference Jacobian."""

from __future__ import annotations

import numpy as np
from scipy.optimize import minimize_scalar

from .errors import InvalidInputError
from .validation import as_array, finite, positive


def minimize_along(f, a: float, b: float, n: int = 2001, xtol: float = 1e-12):
    r"""Global minimum of a scalar function on ``[a, b]``: ``(value, x)``.

    ``f`` is evaluated (vectorised) on ``n`` uniform points; the best sample's
    neighbourhood is refined with scipy's bounded Brent method.  Suitable for
    smooth functions whose minima are separated by more than ``(b - a)/n``.

    Parameters
    ----------
    f : callable
        Vectorised function: an array of abscissae to an array of values.
    a, b : float
        The interval, finite, ``a <= b``.
    n : int, optional
        Number of samples, >= 2.
    xtol : float, optional
        Absolute tolerance of the refinement, > 0.

    Returns
    -------
    value : float
        The smallest value found.
    x : float
        Where it is attained.

    Raises
    ------
    InvalidInputError
        If the interval or the options are invalid, or ``f`` returns NaN
        or the wrong number of values (``inf`` is allowed).
    """
    a, b = finite("a", a), finite("b", b)
    if a > b:
        raise InvalidInputError(f"a: {a!r} exceeds b {b!r}")
    if int(n) != n or n < 2:
        raise InvalidInputError(f"n: must be an integer >= 2, got {n!r}")
    xtol = positive("xtol", xtol)
    x = np.linspace(a, b, int(n))
    try:
        y = np.asarray(f(x), dtype=float).reshape(-1)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"f: expected numbers, got {exc}") from exc
    if y.size != int(n) or np.isnan(y).any():
        raise InvalidInputError(f"f: must return {int(n)} values, none NaN (got shape "
                                f"{y.shape}, {int(np.isnan(y).sum())} NaN)")
    k = int(np.argmin(y))
    lo, hi = x[max(k - 1, 0)], x[min(k + 1, int(n) - 1)]
    best_x, best_y = float(x[k]), float(y[k])
    if hi > lo:
        res = minimize_scalar(lambda t: float(np.asarray(f(np.array([t])))[0]),
                              bounds=(lo, hi), method="bounded",
                              options={"xatol": xtol})
        if np.isfinite(res.fun) and res.fun < best_y:
            best_x, best_y = float(res.x), float(res.fun)
    return best_y, best_x


def finite_difference_jacobian(f, q, h: float = 1e-6) -> np.ndarray:
    r"""Central-difference Jacobian of ``f: R^n -> R^m`` at a single ``q`` (m x n).

    Parameters
    ----------
    f : callable
        Maps a vector ``(n,)`` to a vector ``(m,)`` (or a scalar).
    q : array_like, shape (n,)
        The point.
    h : float, optional
        Step, positive and finite (default 1e-6, about :math:`\varepsilon^{1/3}`
        for O(1) inputs, the optimum of a central difference).

    Returns
    -------
    numpy.ndarray
        The Jacobian, shape ``(m, n)`` (``(n,)`` for scalar ``f``).

    Raises
    ------
    InvalidInputError
        If ``q`` or ``h`` is invalid or ``f`` returns non-finite values.
    """
    q = as_array("q", q, shape=(None,))
    h = positive("h", h)
    cols = []
    for i in range(q.size):
        e = np.zeros_like(q)
        e[i] = h
        fp = as_array("f(q + h e_i)", f(q + e))
        fm = as_array("f(q - h e_i)", f(q - e))
        cols.append((fp - fm) / (2 * h))
    return np.stack(cols, axis=-1)
