r"""Exact peak search of joint velocities, accelerations and jerks.

The peak of :math:`|q_i^{(k)}(t)|` is searched piece by piece between the
trajectory's breakpoints: the candidates are the piece ends and the roots of
:math:`q_i^{(k+1)}(t)`, bracketed on a dense sample and refined by Brent's
method to machine precision.  Where the next derivative is not available
(``k = max_order``), the sampled maximum is refined by a bounded scalar
maximisation instead.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from kinematics.errors import InvalidInputError

from .bounds import JointBounds

ORDER_NAMES = {1: "velocity", 2: "acceleration", 3: "jerk"}


@dataclass(frozen=True)
class Peak:
    r"""Peak of :math:`|q_i^{(order)}|`: its value, time [s] and signed value."""

    joint: int
    order: int
    value: float
    t: float
    signed: float


def peak(traj, order: int, joint: int, samples_per_piece: int = 1001) -> Peak:
    r"""Exact peak of :math:`|q_{joint}^{(order)}(t)|` over the whole trajectory."""
    if order < 1 or order > traj.max_order:
        raise InvalidInputError(f"order: must be 1..{traj.max_order}, got {order!r}")
    if not 0 <= joint < traj.dof:
        raise InvalidInputError(f"joint: must be 0..{traj.dof - 1}, got {joint!r}")
    polys = traj.joint_polynomials(joint) if hasattr(traj, "joint_polynomials") else None
    if polys is not None:
        return _polynomial_peak(polys, order, joint)
    f = lambda t: traj(t, order)[..., joint]                    # noqa: E731
    have_next = order + 1 <= traj.max_order
    bps = traj.breakpoints
    best = (-1.0, 0.0, 0.0)
    for a, b in zip(bps[:-1], bps[1:]):
        if b - a <= 0:
            continue
        # stay strictly inside the piece so that one-sided values are used
        eps = 1e-12 * max(1.0, b)
        t = np.linspace(a + eps, b - eps, samples_per_piece)
        cand = [t[0], t[-1]]
        if have_next:
            g = traj(t, order + 1)[..., joint]
            gfun = lambda x: float(traj(np.array([x]), order + 1)[0, joint])  # noqa: E731
            for k in np.flatnonzero(np.sign(g[:-1]) * np.sign(g[1:]) < 0):
                cand.append(brentq(gfun, t[k], t[k + 1], xtol=1e-15, rtol=1e-15))
            cand += list(t[np.abs(g) == 0])
        else:
            v = np.abs(f(t))
            k = int(np.argmax(v))
            lo, hi = t[max(k - 1, 0)], t[min(k + 1, t.size - 1)]
            res = minimize_scalar(lambda x: -abs(float(f(np.array([x]))[0])), bounds=(lo, hi),
                                  method="bounded", options={"xatol": 1e-14})
            cand += [t[k], float(res.x)]
        vals = f(np.array(cand))
        k = int(np.argmax(np.abs(vals)))
        if abs(vals[k]) > best[0]:
            best = (float(abs(vals[k])), float(cand[k]), float(vals[k]))
    return Peak(joint, order, best[0], best[1], best[2])


def _polynomial_peak(polys, order: int, joint: int) -> Peak:
    """Exact peak for piecewise-polynomial trajectories: roots of the next derivative."""
    best = (-1.0, 0.0, 0.0)
    for a, b, q in polys:
        f, g = q.deriv(order), q.deriv(order + 1)
        cand = [a, b]
        if g.degree() >= 1 and np.any(g.coef != 0):
            cand += [r.real for r in np.atleast_1d(g.roots())
                     if abs(r.imag) <= 1e-9 * max(1.0, abs(r)) and a < r.real < b]
        vals = f(np.array(cand))
        k = int(np.argmax(np.abs(vals)))
        if abs(vals[k]) > best[0]:
            best = (float(abs(vals[k])), float(cand[k]), float(vals[k]))
    return Peak(joint, order, best[0], best[1], best[2])


@dataclass(frozen=True)
class PeakReport:
    r"""Per joint and per derivative order: the peak, its ratio to the bound, the verdict."""

    peaks: dict[int, tuple[Peak, ...]]
    ratios: dict[int, tuple[float, ...]]
    violated: dict[int, tuple[bool, ...]]

    @property
    def feasible(self) -> bool:
        return not any(any(v) for v in self.violated.values())

    def worst_ratio(self, order: int) -> float:
        return max(self.ratios[order])


def peak_report(traj, bounds: JointBounds, tol: float = 1e-9) -> PeakReport:
    r"""Peaks of every joint for each bounded order; violated if ratio > 1 + ``tol``."""
    if bounds.n != traj.dof:
        raise InvalidInputError(f"bounds: {bounds.n} joints for a {traj.dof}-joint trajectory")
    peaks, ratios, violated = {}, {}, {}
    for order in (1, 2, 3):
        lim = bounds.by_order(order)
        if order > 1 and not np.any(np.isfinite(lim)):
            continue
        if order > traj.max_order:
            continue
        pk = tuple(peak(traj, order, j) for j in range(traj.dof))
        r = tuple(float(p.value / L) for p, L in zip(pk, lim))
        peaks[order], ratios[order] = pk, r
        violated[order] = tuple(x > 1 + tol for x in r)
    return PeakReport(peaks, ratios, violated)
