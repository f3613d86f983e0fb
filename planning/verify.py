r"""The one verifier that judges every trajectory, whatever method produced it.

It never trusts a method's own claims: the bounds are checked with the exact
peak search of :mod:`planning.feasibility` *and* dense sampling, and the
boundary conditions (positions, rest, Cartesian departure and arrival
directions) are measured on the trajectory itself.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from kinematics.errors import InvalidInputError
from kinematics.validation import as_array
from planning.cartesian import angle_between

from .bounds import JointBounds
from .feasibility import ORDER_NAMES, peak_report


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
    ``boundary[name] = (measured, ok)``.
    """

    feasible: bool
    boundary_ok: bool
    ratios: dict
    peaks: dict
    worst_violation: dict
    boundary: dict
    tolerance: float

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
        return ("feasible" if self.feasible else f"INFEASIBLE (worst violation "
                f"{100 * self.max_violation:.3g} %)") + "; " + "; ".join(parts) + \
            ("" if not bad else "; boundary conditions failed: " + ", ".join(bad))


def verify(traj, bounds: JointBounds, bc: BoundaryConditions | None = None, *,
           tol: float = 1e-6, samples: int = 4001) -> FeasibilityReport:
    r"""Check a trajectory against bounds and boundary conditions.

    A bound holds if peak/bound :math:`\le 1 + tol`.  Peaks are the larger of the
    exact peak search and the dense-sampling maximum on ``samples`` times.
    """
    if not isinstance(bounds, JointBounds):
        raise InvalidInputError("bounds: expected JointBounds")
    rep = peak_report(traj, bounds, tol=tol)
    t = np.linspace(0, traj.duration, samples)
    ratios, peaks, worst = {}, {}, {}
    for order, pk in rep.peaks.items():
        name = ORDER_NAMES[order]
        lim = bounds.by_order(order)
        sampled = np.max(np.abs(traj(t, order)), axis=0)
        vals = np.maximum([p.value for p in pk], sampled)
        r = vals / lim
        ratios[name] = r.tolist()
        peaks[name] = [(float(v), p.t) for v, p in zip(vals, pk)]
        worst[name] = float(max(np.max(r) - 1.0, 0.0))
    feasible = all(w <= tol for w in worst.values())
    boundary = {}
    if bc is not None:
        T = traj.duration
        q0, qT = traj(0.0, 0), traj(T, 0)
        e0 = float(np.max(np.abs(q0 - np.asarray(bc.q_start))))
        eT = float(np.max(np.abs(qT - np.asarray(bc.q_end))))
        boundary["q_start"] = (e0, e0 <= bc.position_tol)
        boundary["q_end"] = (eT, eT <= bc.position_tol)
        if bc.rest:
            v0 = float(np.max(np.abs(traj(0.0, 1))))
            vT = float(np.max(np.abs(traj(T, 1))))
            boundary["rest_start"] = (v0, v0 <= bc.velocity_tol)
            boundary["rest_end"] = (vT, vT <= bc.velocity_tol)
        dt = bc.direction_probe * T
        tol_rad = np.radians(bc.direction_tol_deg)
        if bc.departure is not None:
            d = np.asarray(bc.fk(traj(dt, 0))) - np.asarray(bc.fk(q0))
            ang = angle_between(d, bc.departure) if np.linalg.norm(d) > 0 else np.pi
            boundary["departure_direction_deg"] = (float(np.degrees(ang)), ang <= tol_rad)
        if bc.arrival is not None:
            d = np.asarray(bc.fk(qT)) - np.asarray(bc.fk(traj(T - dt, 0)))
            ang = angle_between(d, bc.arrival) if np.linalg.norm(d) > 0 else np.pi
            boundary["arrival_direction_deg"] = (float(np.degrees(ang)), ang <= tol_rad)
    boundary_ok = all(ok for _, ok in boundary.values())
    return FeasibilityReport(feasible, boundary_ok, ratios, peaks, worst, boundary, tol)
