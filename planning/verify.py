r"""The one verifier that judges every trajectory, whatever method produced it.

It never trusts a method's own claims and trusts nothing but the positions:

* **consistency**: the trajectory's velocity, acceleration and jerk functions
  must agree with its positions.  Over every sample interval (split at the
  trajectory's breakpoints) the change of :math:`q^{(k-1)}` must equal the
  integral of :math:`q^{(k)}` (Gauss-Legendre, exact for polynomial pieces up
  to degree 9).  The mismatch is expressed as a mean derivative error relative
  to the bound (or to the peak where there is no bound), less a rounding
  allowance of :data:`ROUNDING_EPS` ulps of the integrated values (it matters on
  intervals far shorter than the sampling step, e.g. between close breakpoints);
  above ``consistency_tol`` the trajectory is inconsistent and not feasible.  An
  interval that fails is integrated again with composite rules on 2, 4, 8, ...
  sub-intervals (:func:`_refined_mismatch`): quadrature error (a sharp peak, an
  undeclared kink) shrinks with the sub-intervals, a derivative that disagrees
  with the positions keeps its mismatch, and the rules stop where it has
  converged.
* **bounds**: checked with the exact peak search of :mod:`planning.feasibility`
  *and* dense sampling;
* **boundary conditions** (positions, rest, Cartesian departure and arrival
  directions) measured on the trajectory itself.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from kinematics.errors import InvalidInputError
from kinematics.validation import as_array

from .bounds import JointBounds
from .cartesian import angle_between
from .feasibility import ORDER_NAMES, peak_report

#: Gauss-Legendre nodes per interval of the consistency check: exact for
#: polynomial pieces of degree <= 2 * GL_NODES - 1.
GL_NODES = 5
#: Largest admissible derivative/position mismatch, relative to the bound: far
#: above rounding (1e-12 for exact trajectories, 1e-9 for interpolated s(t)),
#: far below a wrong derivative (the phase-plane defect showed 1e4).
CONSISTENCY_TOL = 1e-6
#: Rounding allowance of the consistency check, in ulps of the largest value of the
#: integrated order (positions for the velocity): a position evaluated through s(t) and
#: a polynomial is accurate to a few hundred ulps of its magnitude.
ROUNDING_EPS = 1e3
#: Bisection levels of the refined consistency pass (:func:`_refined_mismatch`), run on
#: the failing intervals only: up to 2**REFINE_LEVELS sub-intervals each.
REFINE_LEVELS = 12
#: A failing interval's mismatch counts as converged (a true inconsistency) when one more
#: bisection level changes it by less than this fraction.
REFINE_CONVERGED = 1e-3
#: Largest number of times per trajectory call of the refined pass (bounds its memory).
REFINE_CHUNK = 200_000


@dataclass(frozen=True)
class BoundaryConditions:
    r"""What a trajectory must satisfy at its ends.

    Parameters
    ----------
    q_start, q_end : array_like
        Joint positions at :math:`t = 0` and :math:`t = T`.
    rest : bool
        Zero joint velocity at both ends.
    departure, arrival : array_like or None
        Required Cartesian directions of motion leaving the start and reaching
        the end (needs ``fk``).  Measured on the displacement over the first
        (last) ``direction_probe`` fraction of the motion.
    fk : callable or None
        Forward kinematics ``q -> p``.
    """

    q_start: tuple
    q_end: tuple
    rest: bool = True
    departure: tuple | None = None
    arrival: tuple | None = None
    fk: object = field(default=None, repr=False)
    position_tol: float = 1e-6
    velocity_tol: float = 1e-6
    direction_tol_deg: float = 1.0
    direction_probe: float = 1e-3

    def __post_init__(self):
        qs = as_array("q_start", self.q_start, shape=(None,))
        as_array("q_end", self.q_end, shape=(qs.size,))
        if (self.departure is not None or self.arrival is not None) and self.fk is None:
            raise InvalidInputError("fk: needed to check departure/arrival directions")


@dataclass(frozen=True)
class FeasibilityReport:
    r"""Verdict of :func:`verify`.

    ``ratios[kind][i]`` is the peak of joint i divided by its bound;
    ``worst_violation[kind]`` is ``max(ratio) - 1`` clipped at 0 (relative);
    ``boundary[name] = (measured, ok)``; ``consistency[kind]`` the largest
    mismatch between that derivative and the integral-free change of the one
    below it (relative, see the module notes).  ``feasible`` needs the bounds
    *and* the consistency to hold; ``reasons`` says in words what failed.
    """

    feasible: bool
    boundary_ok: bool
    ratios: dict
    peaks: dict
    worst_violation: dict
    boundary: dict
    tolerance: float
    consistency: dict = field(default_factory=dict)
    consistency_tol: float = 1e-6
    reasons: tuple = ()

    @property
    def consistent(self) -> bool:
        """The derivatives agree with the positions."""
        return all(v <= self.consistency_tol for v in self.consistency.values())

    @property
    def bounds_ok(self) -> bool:
        """Every bound holds within the tolerance (consistency not considered)."""
        return all(w <= self.tolerance for w in self.worst_violation.values())

    @property
    def ok(self) -> bool:
        return self.feasible and self.boundary_ok

    @property
    def positions_ok(self) -> bool:
        """Positions and rest conditions hold (directions not considered)."""
        return all(ok for k, (_, ok) in self.boundary.items() if "direction" not in k)

    @property
    def directions_ok(self) -> bool | None:
        """Departure and arrival directions hold (None if none were required)."""
        d = [ok for k, (_, ok) in self.boundary.items() if "direction" in k]
        return all(d) if d else None

    @property
    def max_violation(self) -> float:
        return max(self.worst_violation.values(), default=0.0)

    def summary(self) -> str:
        parts = [f"{k}: peak/bound {np.round(v, 4).tolist()}" for k, v in self.ratios.items()]
        bad = [k for k, (_, ok) in self.boundary.items() if not ok]
        head = "feasible" if self.feasible else "INFEASIBLE (" + "; ".join(self.reasons) + ")"
        return head + "; " + "; ".join(parts) + \
            ("" if not bad else "; boundary conditions failed: " + ", ".join(bad))


@lru_cache(maxsize=8)
def _leggauss(nodes: int):
    return np.polynomial.legendre.leggauss(nodes)


def consistency_errors(traj, bounds: JointBounds, samples: int = 2001,
                       nodes: int = GL_NODES) -> dict:
    r"""Mismatch between each derivative of ``traj`` and the positions.

    For each bounded order ``k`` (velocity always) up to ``max_order``, over every
    interval :math:`[t_a, t_b]` of ``samples`` uniform times merged with the
    trajectory's breakpoints,
    :math:`e = |q^{(k-1)}(t_b) - q^{(k-1)}(t_a) - \int_{t_a}^{t_b} q^{(k)} dt|`, and the
    returned value is :math:`\max e / (S_k (t_b - t_a))` with :math:`S_k` the bound of
    order ``k`` (where it is infinite: the sampled peak of :math:`|q^{(k)}|` or the
    mean rate of change of :math:`q^{(k-1)}`).  A derivative that lies by a fraction
    ``x`` of its bound over an interval shows up as ``x``.

    Returns
    -------
    dict
        ``{"velocity": e1, "acceleration": e2, "jerk": e3}`` for the orders the
        trajectory has.
    """
    return _consistency(traj, bounds, samples, nodes)[0]


def _refined_mismatch(traj, order, a, b, joint, change, scale, tol, nodes, floor):
    r"""Mismatch of the intervals :math:`[a_i, b_i]` (joint ``joint[i]``) with the integral
    of :math:`q^{(k)}` by composite Gauss-Legendre rules on :math:`2^l` sub-intervals,
    :math:`l = 1, 2, \dots` up to :data:`REFINE_LEVELS`.  An interval leaves the
    refinement when its mismatch is within ``tol`` (the first rule's excess was
    quadrature error) or has converged (changed by less than :data:`REFINE_CONVERGED`
    of itself over one level: the derivative disagrees with the positions); the value
    returned is that of the finest rule used."""
    g, w = _leggauss(nodes)
    h = b - a
    m = np.full(a.size, np.inf)
    live = np.arange(a.size)
    for level in range(1, REFINE_LEVELS + 1):
        k = 2 ** level
        n = live.size
        half = 0.5 * h[live] / k
        mid = a[live, None] + h[live, None] * ((np.arange(k) + 0.5) / k)[None]    # (n, k)
        tq = mid[..., None] + half[:, None, None] * g                            # (n, k, nodes)
        tq = np.minimum(np.maximum(tq, a[live, None, None]), b[live, None, None])
        tq, jq = tq.ravel(), np.repeat(joint[live], k * nodes)
        d = np.concatenate([traj(tq[c:c + REFINE_CHUNK], order)[np.arange(min(
            REFINE_CHUNK, tq.size - c)), jq[c:c + REFINE_CHUNK]]
            for c in range(0, tq.size, REFINE_CHUNK)])
        integral = (d.reshape(n, k, nodes) @ w).sum(axis=1) * half
        new = np.maximum(np.abs(change[live] - integral) - floor[live], 0.0) / (
            h[live] * scale[live])
        done = (new <= tol) | (np.abs(new - m[live]) <= REFINE_CONVERGED * new)
        m[live] = new
        live = live[~done]
        if not live.size:
            break
    return m


def _consistency(traj, bounds, samples, nodes, extra=None, refine=0.0):
    r""":func:`consistency_errors`, the times and positions it evaluated (``t[0] = 0``,
    ``t[-1] = T``), which :func:`verify` reuses for the boundary conditions, and
    ``traj(extra[k], k)`` for each order ``k`` in ``extra``: evaluated in the same call
    as the check's own times of that order where it has one (fewer calls; the values
    are computed point by point, the same numbers either way).  Intervals whose
    mismatch exceeds ``refine`` (> 0) are refined (:func:`_refined_mismatch`)."""
    extra = dict(extra or {})
    got = {}

    def call(times, order):
        x = extra.pop(order, None)
        if x is None:
            return traj(times, order)
        x = np.asarray(x, dtype=float)
        both = traj(np.concatenate([times, x]), order)
        got[order] = both[times.size:]
        return both[:times.size]

    T = traj.duration
    bps = np.asarray(traj.breakpoints, dtype=float)
    t = np.unique(np.concatenate([np.linspace(0.0, T, samples),
                                  bps[(bps >= 0) & (bps <= T)]]))
    ia = np.flatnonzero(np.diff(t) > 1e-14 * max(T, 1.0))     # intervals [t[ia], t[ia + 1]]
    a, b = t[ia], t[ia + 1]
    g, w = _leggauss(nodes)
    tq = (0.5 * (a + b))[:, None] + (0.5 * (b - a))[:, None] * g[None]
    tq = np.minimum(np.maximum(tq, 0.0), T)
    out = {}
    prev = q = call(t, 0)                      # each node once: the ends are shared
    top = max([1] + [k for k in (2, 3) if np.any(np.isfinite(bounds.by_order(k)))])
    last = min(top, traj.max_order)
    half = 0.5 * (b - a)
    for order in range(1, last + 1):
        # joint-major layout (dof, intervals): long inner loops for the few joints
        d = call(tq.ravel(), order).T.reshape(traj.dof, a.size, nodes)
        integral = (d @ w) * half
        pT = prev.T
        change = pT[:, ia + 1] - pT[:, ia]
        lim = bounds.by_order(order) if order <= 3 else np.full(traj.dof, np.inf)
        # unbounded order: the sampled peak, or the mean rate of change of the order
        # below where the derivative vanishes (bang-bang jerk is zero between jumps)
        if np.all(np.isfinite(lim)):
            scale = lim
        else:
            typical = np.maximum(np.max(np.abs(d), axis=(1, 2)), np.ptp(pT, axis=1) / T)
            scale = np.where(np.isfinite(lim), lim, np.maximum(typical, 1e-300))
        # the rounding of the values of order - 1 (ROUNDING_EPS ulps of their magnitude)
        # is no mismatch: it dominates on intervals far shorter than T / samples
        floor = ROUNDING_EPS * np.finfo(float).eps * np.max(np.abs(pT), axis=1)
        err = np.maximum(np.abs(change - integral) - floor[:, None], 0.0) / (
            (b - a) * scale[:, None])
        if refine and err.size and np.max(err) > refine:
            j, i = np.nonzero(err > refine)
            err[j, i] = _refined_mismatch(traj, order, a[i], b[i], j, change[j, i],
                                          scale[j], refine, nodes, floor[j])
        out[ORDER_NAMES[order]] = float(np.max(err)) if err.size else 0.0
        if order < last:
            prev = traj(t, order)
    for order, x in extra.items():             # orders the check does not evaluate
        got[order] = traj(np.asarray(x, dtype=float), order)
    return out, t, q, got


def verify(traj, bounds: JointBounds, bc: BoundaryConditions | None = None, *,
           tol: float = 1e-6, samples: int = 4001,
           consistency_tol: float = CONSISTENCY_TOL) -> FeasibilityReport:
    r"""Check a trajectory against bounds and boundary conditions, trusting only positions.

    Parameters
    ----------
    traj : Trajectory
        ``traj(t, order)``, ``duration``, ``dof``, ``max_order``, ``breakpoints``.
    bounds : JointBounds
        One bound per joint of ``traj``.
    bc : BoundaryConditions, optional
    tol : float
        A bound holds if peak/bound :math:`\le 1 + tol`.  Peaks are the larger of
        the exact peak search and the dense-sampling maximum on ``samples`` times.
    consistency_tol : float
        Largest admissible mismatch of :func:`consistency_errors`.

    Returns
    -------
    FeasibilityReport

    Raises
    ------
    InvalidInputError
        ``bounds`` not a :class:`JointBounds` or of another joint count.
    """
    if not isinstance(bounds, JointBounds):
        raise InvalidInputError("bounds: expected JointBounds")
    if bounds.n != traj.dof:
        raise InvalidInputError(f"bounds: {bounds.n} joints for a {traj.dof}-joint trajectory")
    rep = peak_report(traj, bounds, tol=tol)
    T = traj.duration
    t = np.linspace(0, T, samples)
    # the dense samples of each bounded order and the direction probes' positions are
    # evaluated with the consistency check's own calls
    extra = {order: t for order in rep.peaks}
    probes = bc is not None and (bc.departure is not None or bc.arrival is not None)
    if probes:
        dt = bc.direction_probe * T
        extra[0] = np.array([dt, T - dt])
    consistency, _, qc, sampled_at = _consistency(traj, bounds, 2001, GL_NODES, extra,
                                                  refine=consistency_tol)
    ratios, peaks, worst = {}, {}, {}
    for order, pk in rep.peaks.items():
        name = ORDER_NAMES[order]
        lim = bounds.by_order(order)
        sampled = np.max(np.abs(sampled_at[order]), axis=0)
        vals = np.maximum([p.value for p in pk], sampled)
        r = vals / lim
        ratios[name] = r.tolist()
        peaks[name] = [(float(v), p.t) for v, p in zip(vals, pk)]
        worst[name] = float(max(np.max(r) - 1.0, 0.0))
    reasons = [f"{k} over its bound by {100 * w:.3g} %" for k, w in worst.items() if w > tol]
    reasons += [f"{k} disagrees with the positions (mismatch {e:.2g} of the bound)"
                for k, e in consistency.items() if e > consistency_tol]
    feasible = not reasons
    boundary = {}
    if bc is not None:
        q0, qT = qc[0], qc[-1]                  # the consistency check's t = 0 and t = T
        e0 = float(np.max(np.abs(q0 - np.asarray(bc.q_start))))
        eT = float(np.max(np.abs(qT - np.asarray(bc.q_end))))
        boundary["q_start"] = (e0, e0 <= bc.position_tol)
        boundary["q_end"] = (eT, eT <= bc.position_tol)
        if bc.rest:
            v = sampled_at[1][[0, -1]] if t.size > 1 else traj(np.array([0.0, T]), 1)
            v0, vT = (float(x) for x in np.max(np.abs(v), axis=1))
            boundary["rest_start"] = (v0, v0 <= bc.velocity_tol)
            boundary["rest_end"] = (vT, vT <= bc.velocity_tol)
        tol_rad = np.radians(bc.direction_tol_deg)
        if probes:
            q_dt, q_Tdt = sampled_at[0]
        if bc.departure is not None:
            d = np.asarray(bc.fk(q_dt)) - np.asarray(bc.fk(q0))
            ang = angle_between(d, bc.departure) if np.linalg.norm(d) > 0 else np.pi
            boundary["departure_direction_deg"] = (float(np.degrees(ang)), ang <= tol_rad)
        if bc.arrival is not None:
            d = np.asarray(bc.fk(qT)) - np.asarray(bc.fk(q_Tdt))
            ang = angle_between(d, bc.arrival) if np.linalg.norm(d) > 0 else np.pi
            boundary["arrival_direction_deg"] = (float(np.degrees(ang)), ang <= tol_rad)
    boundary_ok = all(ok for _, ok in boundary.values())
    return FeasibilityReport(feasible, boundary_ok, ratios, peaks, worst, boundary, tol,
                             consistency, consistency_tol, tuple(reasons))
