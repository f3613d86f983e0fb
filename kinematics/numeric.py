r"""Small numerical helpers built on scipy (dense search plus bounded refinement)."""

from __future__ import annotations

import numpy as np
from scipy.optimize import minimize_scalar


def minimize_along(f, a: float, b: float, n: int = 2001, xtol: float = 1e-12):
    r"""Global minimum of a scalar function on ``[a, b]``: ``(value, x)``.

    ``f`` is evaluated (vectorised) on ``n`` uniform points; the best sample's
    neighbourhood is refined with scipy's bounded Brent method.  Suitable for
    smooth functions whose minima are separated by more than ``(b - a)/n``.
    """
    x = np.linspace(a, b, n)
    y = np.asarray(f(x), dtype=float)
    k = int(np.argmin(y))
    lo, hi = x[max(k - 1, 0)], x[min(k + 1, n - 1)]
    best_x, best_y = float(x[k]), float(y[k])
    if hi > lo:
        res = minimize_scalar(lambda t: float(np.asarray(f(np.array([t])))[0]),
                              bounds=(lo, hi), method="bounded",
                              options={"xatol": xtol})
        if res.fun < best_y:
            best_x, best_y = float(res.x), float(res.fun)
    return best_y, best_x
