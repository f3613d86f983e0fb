r"""Grid convergence of the jerk-limited optimum: fitted order, Richardson estimate."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ...bounds import JointBounds
from .solve import fixed_path_jerk, va_warm_start


@dataclass(frozen=True)
class ConvergenceResult:
    r"""``T[i]`` at ``ns[i]`` intervals (None if that solve failed), the order fitted on
    the last three, the Richardson estimate and its error estimate (the change of
    the estimate between the last two triples, or the last correction if only one).
    """

    ns: tuple
    T: tuple
    order: float | None
    T_extrapolated: float | None
    error_estimate: float | None
    results: tuple = field(default=(), repr=False)


def richardson(ns, Ts):
    r"""``(order, T_inf)`` from the last three grids (any constant refinement ratio)."""
    (n1, n2, n3), (T1, T2, T3) = ns[-3:], Ts[-3:]
    r = n2 / n1
    if abs(n3 / n2 - r) > 1e-9 * r:
        raise ValueError("richardson: needs a constant refinement ratio")
    d1, d2 = T1 - T2, T2 - T3
    if d2 == 0 or d1 / d2 <= 0:
        return None, float(T3)
    p = float(np.log(d1 / d2) / np.log(r))
    return p, float(T3 - d2 / (r**p - 1))


def jerk_convergence(path, bounds: JointBounds, ns=(25, 50, 100, 200),
                     **options) -> ConvergenceResult:
    r"""Solve on each grid of ``ns`` (one V+A warm start shared) and extrapolate.

    Returns
    -------
    ConvergenceResult
        ``error_estimate`` is ``|T_extrapolated(last triple) - T_extrapolated(previous
        triple)|`` with four or more grids, else the last Richardson correction.
    """
    warm = options.pop("warm", None) or va_warm_start(path, bounds)
    res = tuple(fixed_path_jerk(path, bounds, n=n, warm=warm, **options) for n in ns)
    ns_used = tuple(r.details.get("n", n) for r, n in zip(res, ns))
    Ts = tuple(r.T for r in res)
    order = T_inf = err = None
    if len(ns) >= 3 and all(T is not None for T in Ts[-3:]):
        order, T_inf = richardson(ns_used, Ts)
        err = abs(T_inf - Ts[-1])
        if len(ns) >= 4 and all(T is not None for T in Ts[-4:]):
            _, prev = richardson(ns_used[:-1], Ts[:-1])
            err = abs(T_inf - prev)
    return ConvergenceResult(tuple(ns), Ts, order, T_inf, err, res)
