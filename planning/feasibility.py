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
    return _sampled_peak(traj, order, joint, samples_per_piece)


def _best(mask, score, k):
    """Indices of the (at most k) highest-scoring True entries of a 2-D mask."""
    idx = np.argwhere(mask)
    if len(idx) > k:
        idx = idx[np.argsort(-score[mask])[:k]]
    return [tuple(x) for x in idx]


def _sampled_peak(traj, order: int, joint: int, samples_per_piece: int, **kw) -> Peak:
    return _sampled_peaks(traj, order, samples_per_piece, joints=[joint], **kw)[0]


def _sampled_peaks(traj, order: int, samples_per_piece: int = 1001, joints=None,
                   total: int = 20_000, near: float = 2e-3, refine: int = 3) -> list[Peak]:
    r"""Peaks for general trajectories, vectorised over all pieces and joints.

    Every piece is sampled (``min(samples_per_piece, total / pieces)`` points, at
    least 9, strictly inside the piece so that one-sided limits are used); the
    brackets whose sampled :math:`|f|` is within ``near`` (relative) of the sampled
    maximum (at most ``refine`` of them, the highest first) are refined: by Brent's
    method on the next derivative when the trajectory has it, else by a bounded
    scalar maximisation.
    """
    joints = list(range(traj.dof)) if joints is None else list(joints)
    bps = np.asarray(traj.breakpoints, dtype=float)
    a, b = bps[:-1], bps[1:]
    keep = b - a > 0
    a, b = a[keep], b[keep]
    m = int(max(9, min(samples_per_piece, total // max(1, a.size))))
    eps = 1e-12 * np.maximum(1.0, b)
    u = np.linspace(0.0, 1.0, m)
    t = ((a + eps)[:, None] + (b - a - 2 * eps)[:, None] * u[None, :])      # (pieces, m)
    F = traj(t.ravel(), order).reshape(t.shape + (traj.dof,))
    have_next = order + 1 <= traj.max_order
    G = traj(t.ravel(), order + 1).reshape(t.shape + (traj.dof,)) if have_next else None
    out = []
    for joint in joints:
        af = np.abs(F[..., joint])
        top = af.max()
        cand_t = [t.ravel()[np.argmax(af)]]
        if have_next:
            g = G[..., joint]
            fun = lambda x, j=joint: float(traj(np.array([x]), order + 1)[0, j])  # noqa: E731
            hi = np.maximum(af[:, :-1], af[:, 1:])
            sc = (np.sign(g[:, :-1]) * np.sign(g[:, 1:]) < 0) & (hi >= (1 - near) * top)
            for i, k in _best(sc, hi, refine):
                cand_t.append(brentq(fun, t[i, k], t[i, k + 1], xtol=1e-15, rtol=1e-15))
        else:
            fv = lambda x, j=joint: -abs(float(traj(np.array([x]), order)[0, j]))  # noqa: E731
            for i, k in _best(af >= (1 - near) * top, af, refine):
                lo, hi_ = t[i, max(k - 1, 0)], t[i, min(k + 1, m - 1)]
                if hi_ > lo:
                    res = minimize_scalar(fv, bounds=(lo, hi_), method="bounded",
                                          options={"xatol": 1e-14})
                    cand_t.append(float(res.x))
        vals = traj(np.array(cand_t), order)[..., joint]
        k = int(np.argmax(np.abs(vals)))
        out.append(Peak(joint, order, float(abs(vals[k])), float(cand_t[k]), float(vals[k])))
    return out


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
        polys = [traj.joint_polynomials(j) if hasattr(traj, "joint_polynomials") else None
                 for j in range(traj.dof)]
        if all(p is not None for p in polys):
            pk = tuple(_polynomial_peak(p, order, j) for j, p in enumerate(polys))
        else:
            pk = tuple(_sampled_peaks(traj, order))
        r = tuple(float(p.value / L) for p, L in zip(pk, lim))
        peaks[order], ratios[order] = pk, r
        violated[order] = tuple(x > 1 + tol for x in r)
    return PeakReport(peaks, ratios, violated)
