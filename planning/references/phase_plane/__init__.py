r"""Exact time-optimal path parametrisation (TOPP) for piecewise-polynomial joint paths.

Problem
-------
Path :math:`q(s)`, :math:`s \in [s_0, s_1]`, given exactly by its polynomial pieces;
bounds :math:`|q_i' \dot s| \le V_i` and :math:`|q_i' \ddot s + q_i'' \dot s^2| \le A_i`;
rest to rest.  With :math:`b = \dot s^2` the solver computes the pointwise maximal
admissible :math:`b(s)` and :math:`T = \int ds/\sqrt{b}`.

Method (closed form, event driven, no ODE integration)
------------------------------------------------------
Every curve followed is a rational function :math:`b = N/D` per piece
(:mod:`.arcs`): acceleration arcs of one saturated joint, velocity arcs, and the
acceleration limit curves of joint pairs.  A backward pass from the final rest state
under the maximum velocity curve gives the controllable upper bound :math:`U`; a
forward pass from the initial rest state under :math:`U` gives the optimum
(:mod:`.passes`).  Events (a limit becomes binding, curves meet, a sign changes) are
polynomial roots, found in batches by companion-matrix eigenvalues with Newton
polish (:mod:`.roots`); the curve taken after an event is decided by comparing
Taylor/Laurent series, so tangencies and zero-inertia points are exact.

Stop points and reversals
-------------------------
A stop point is a parameter where every moving joint has :math:`q_i' = 0`
(:mod:`.stops`).  The path is split there.  With :math:`m` the multiplicity:

* **reversals and curved stops** (:math:`m` odd -- the joints turn back --, a change of
  the joint-space direction across a breakpoint, or a curved path at the stop: some
  pair has :math:`\mathrm{ord}(q_i'' q_j' - q_j'' q_i') \le 3m`): the joint velocity is
  zero there and the problem splits into independent rest-to-rest sub-problems whose
  times add up.  :math:`b` itself need not vanish: at rest the admissible :math:`b` is
  the limit of the zero-velocity arcs, :math:`\min_i A_i/|q_i''|` at a simple cusp (for
  :math:`q = -2s + 2s^2`, :math:`b(1/2) = 1/4`), and :math:`b` may jump there
  (:math:`\dot s` carries no physical speed where :math:`q' = 0`);
* **straight stops where the direction continues** (:math:`m` even and the path
  straight to the relevant order, e.g. :math:`q = (s - 0.4)^3`): the joints do not
  need to stop; :math:`b \to \infty` there and the state is carried across as the
  squared joint velocities :math:`w_i = \lim q_i'^2 b`; the arcs continue with the same
  closed forms.  (This is the physical optimum: :math:`q(t)` does not see the
  parametrisation's stationary point.)

Accuracy next to stops and zero-inertia points: every polynomial near which the passes
work is kept in a form that does not cancel there.  A piece with a stop at its right end
gets its local coordinate origin there (:math:`x \in [-1, 0]`; a piece with stops at both
ends is halved), so that :math:`q'` and its products keep their relative accuracy next to
the stop; the numerator of an acceleration arc is stored about the point it starts from
(:math:`N = w_j + 2\sigma A_j (q_j - q_j(x_0))`, exact at the state), and
:math:`D = q_j'^2` is evaluated as a square.  The point where a forward arc meets the
ceiling is polished by Newton steps on the accurate :math:`b_c - b_u`.

The path's rest ends are put at a coordinate origin as well (the last piece gets origin 1;
a piece with rests or stops at both ends -- the path's start or end, a reversal, a
cusp, a pass-through stop -- is halved): a braking arc over dx ~ 1e-9 next to x = 1 is
placed only to ulp(1)/dx relative in b, and a meet with U far from the origin was located
3e-8 off.
Ties with the ceiling are accepted within the value's x-resolution (|b'| times a few
ulp(x)) as well as within 1e-8 relative.  The order of a zero of D = q_j'^2 (and of a
pair's cross term) is decided on its factors, not on D's expanded coefficients, and q' is
exactly zero at stops and rest points, so that halving a piece next to a pass-through
stop cannot turn a Taylor residue into a leading term (the former category A).

Breakpoints where :math:`q'` jumps: ``corner="continuous"`` keeps :math:`\dot s`
continuous and feasible on both sides (the impulsive acceleration at the jump is
ignored); ``corner="stop"`` forces rest at every such corner.  Pieces on which no joint
moves take no time and are dropped.

Limitations: stops with :math:`\mathrm{ord}(q_i'' q_j' - q_j'' q_i') = 3m` exactly (finite
joint speed limit at the stop) are treated as rest points (slightly conservative);
joints that move on one side of a stop breakpoint only force rest.  Next to a pole of a
velocity curve (a zero of q_j' with V_j 1e3 below the other bounds) an acceleration
event is located by the expanded event rows to ~1e-8 only; it is polished on the
accurate form (``accel_events``), also where the bound is already exceeded there, and
moved ahead onto the crossing where it was located early (if following the curve there is
admissible).

Self-check
----------
No profile is reported ``OPTIMAL`` unchecked: before returning, :func:`phase_plane`
checks the arcs it built (:mod:`.selfcheck`: the bounds at 9 nodes per arc in
division-free closed forms, :math:`b \ge 0`, the continuity of :math:`b` at the
junctions, monotone time maps, the tiling of the path, finite positive durations),
each comparison against a rounding-error bound propagated from its inputs, so that
cancellation next to stops widens the tolerance instead of rejecting a correct profile.
A rejected profile raises ``SolverFailedError`` (``retime`` reports status failed).
It does not prove optimality, nor see a violation confined between two nodes of an arc
or an excess below 1e-8 (relative) at the events where arcs end.

References
----------
.. [1] J. E. Bobrow, S. Dubowsky and J. S. Gibson, "Time-optimal control of robotic
   manipulators along specified paths", Int. J. Robotics Research 4(3):3-17, 1985.
.. [2] K. G. Shin and N. D. McKay, "Minimum-time control of robotic manipulators with
   geometric path constraints", IEEE Trans. Automatic Control 30(6):531-541, 1985.
.. [3] F. Pfeiffer and R. Johanni, "A concept for manipulator trajectory planning",
   IEEE J. Robotics and Automation 3(2):115-123, 1987.
.. [4] Z. Shiller and H.-H. Lu, "Computation of path constrained time optimal motions
   with dynamic singularities", J. Dyn. Sys., Meas., Control 114(1):34-40, 1992.
.. [5] Q.-C. Pham, "A general, fast, and robust implementation of the time-optimal path
   parameterization algorithm", IEEE Trans. Robotics 30(6):1533-1540, 2014.
"""

from __future__ import annotations

import numpy as np

from ...bounds import JointBounds
from ...errors import InfeasibleBoundsError, InvalidInputError, SolverFailedError
from ...paths import exact_pieces
from ...results import Status
from .passes import solve_segments
from .result import Arc, PhasePlaneResult
from .selfcheck import find_defects
from .stops import preprocess
from .trajectory import PhasePlaneTrajectory

__all__ = ["phase_plane", "PhasePlaneResult", "PhasePlaneTrajectory", "Arc"]


def _check_bounds(path, bounds):
    if not isinstance(bounds, JointBounds):
        raise InvalidInputError(f"bounds: expected JointBounds, got {type(bounds).__name__}")
    bounds.check_dof(int(path.dof))
    A, V = bounds.a, bounds.v
    if not np.all(np.isfinite(A)):
        raise InfeasibleBoundsError("bounds: the phase-plane reference needs finite "
                                    "acceleration bounds for every joint (velocity bounds may "
                                    "be inf); use min_time_velocity for velocity-only bounds")
    return A, V


def _same_curve(a, p):
    return (a.kind, a.joint, a.sign, a.pair) == (p.kind, p.joint, p.sign, p.pair)


def phase_plane(path, bounds: JointBounds, *, corner: str = "continuous",
                check: bool = True) -> PhasePlaneResult:
    r"""Exact time-optimal rest-to-rest parametrisation of ``path`` under ``bounds``.

    Parameters
    ----------
    path : PolynomialPath or PiecewisePolynomialPath
        Any path with exact polynomial ``pieces``.
    bounds : JointBounds
        Velocity (``inf`` allowed per joint) and finite acceleration bounds.
    corner : {"continuous", "stop"}
        Treatment of breakpoints where :math:`q'` jumps (see the module notes).
    check : bool
        Run the self-check (:mod:`.selfcheck`) before returning (default).  ``False``
        returns the passes' profile unchecked (for debugging and for measuring the
        check's cost); its status is then ``OPTIMAL`` without that guarantee.

    Returns
    -------
    PhasePlaneResult
        ``T``, ``status`` (``Status.OPTIMAL``), the arcs and switching points, the profile
        and the trajectory.

    Raises
    ------
    InvalidInputError
        A path without exact pieces (e.g. a CallablePath), bounds of another joint count,
        an unknown ``corner``.
    InfeasibleBoundsError
        Non-finite acceleration bounds.
    SolverFailedError
        An internal failure (every rest-to-rest problem with positive bounds is
        feasible; known cases: ``SURVEY_FAILURES`` in tests/planning/test_phase_plane.py):
        the event-driven passes found no admissible continuation (or too many events),
        or the self-check rejects the profile they built (a bound exceeded at a node of
        an arc beyond its rounding bound, :math:`b < 0`, a jump of :math:`b` at a
        junction, a time map that runs backwards, arcs that do not tile the path); the
        message names the check, the joint, where in s and by how much, and the
        exception's ``result`` attribute holds the rejected, unverified
        :class:`PhasePlaneResult`.

    References
    ----------
    Bobrow, Dubowsky & Gibson 1985; Shin & McKay 1985; Pfeiffer & Johanni 1987;
    Shiller & Lu 1992; Pham 2014 (see the module docstring).
    """
    pieces = exact_pieces(path, "the phase-plane reference")
    A, V = _check_bounds(path, bounds)
    if corner not in ("continuous", "stop"):
        raise InvalidInputError(f"corner: must be 'continuous' or 'stop', got {corner!r}")
    pcs, bt = preprocess(pieces, A, V, corner)
    bps = tuple(float(b) for b in path.breakpoints)
    if not pcs:
        return PhasePlaneResult(0.0, Status.OPTIMAL, "path does not move", (), (), bps, path,
                                (), (A, V))
    segs, nev, nsub = solve_segments(pcs, bt, A, V)
    arcs = tuple(Arc(pcs[sg.k], sg, A, V) for sg in segs)
    T = float(sum(a.duration for a in arcs))
    # a piece halved for accuracy (see stops.preprocess) does not switch the curve
    sw = tuple(float(a.s_a) for a, p in zip(arcs[1:], arcs[:-1])
               if not (a.pc.halved and a.xa == a.pc.x_lo and _same_curve(a, p)))
    msg = f"ok: {len(arcs)} arcs, {nev} events, {nsub} rest-to-rest sub-problem(s)"
    res = PhasePlaneResult(T, Status.OPTIMAL, msg, sw, arcs, bps, path, tuple(pcs), (A, V))
    if check:
        defects = find_defects(res)
        if defects:
            exc = SolverFailedError("phase plane: the self-check rejects the profile: "
                                    + "; ".join(defects))
            exc.result = res            # the unverified result, for debugging
            raise exc
    return res
