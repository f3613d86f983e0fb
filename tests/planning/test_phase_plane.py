"""The exact phase-plane reference against independent routes.

Routes: closed forms (1-DoF paths, straight lines, reversals, monotone stops; 1e-10
relative), the toolkit's TOPP oracle (tests/oracle, fine meshes + Richardson;
within max(1e-6 T, 3 x its error estimate)), and toppra on fine grids.  Every
trajectory is checked by ``planning.verify.verify`` with its default tolerances.
"""

import math
import os

import numpy as np
import pytest
from scipy.interpolate import CubicSpline, PPoly

from planning.bounds import JointBounds
from planning.errors import InfeasibleBoundsError, InvalidInputError, SolverFailedError
from planning.paths import CallablePath, PiecewisePolynomialPath, PolynomialPath, cubic_hermite_path
from planning.references.phase_plane import PhasePlaneResult, phase_plane
from planning.results import Status
from planning.verify import verify
from planning.waypoints import hermite_path, waypoint_path
from tests.oracle.oracle import oracle_time
from tests.oracle.problems import line_time, random_problems

REL = 1e-10


def trap(d, V, A):
    """Rest-to-rest time over distance |d| with speed <= V, acceleration <= A."""
    d = abs(d)
    if d >= V * V / A:
        return d / V + V / A
    return 2.0 * math.sqrt(d / A)


def closed_form_1d(f: PPoly, V, A):
    """Time-optimal rest-to-rest along f: trapezoids between reversals of f (monotone
    stationary points are passed through)."""
    x0, x1 = f.x[0], f.x[-1]
    r = f.derivative().roots(discontinuity=False, extrapolate=False)
    r = np.unique(np.concatenate([[x0, x1], r[np.isfinite(r)]]))
    vals = f(r)
    T, start = 0.0, vals[0]
    for k in range(1, len(r)):
        if k < len(r) - 1 and (vals[k] - vals[k - 1]) * (vals[k + 1] - vals[k]) > 0:
            continue
        T += trap(vals[k] - start, V, A)
        start = vals[k]
    return T


def line(d, fcoef, q0, s_range=(0.0, 1.0)):
    """q = q0 + d f(s - s0): a straight joint-space path."""
    c = np.outer(fcoef, np.asarray(d, float))
    c[0] += q0
    return PiecewisePolynomialPath.from_segments([(s_range[0], s_range[1], c)])


def check(r, b, tol_ratio=1e-9):
    """verify() with default tolerances, plus a tighter sampled bound check."""
    assert r.status == Status.OPTIMAL
    tr = r.trajectory()
    assert abs(tr.duration - r.T) <= 1e-12 * r.T
    rep = verify(tr, b)
    assert rep.feasible, rep.summary()
    t = np.unique(np.concatenate([np.linspace(0, tr.duration, 3001), tr.breakpoints]))
    for order, lim in ((1, b.v), (2, b.a)):
        ratio = np.max(np.abs(tr(t, order)) / lim)
        assert ratio <= 1 + tol_ratio, (order, ratio - 1)
    return rep


# ------------------------------------------------------------------ closed forms
def test_reversal_quadratic():
    p = PolynomialPath(np.array([[0., 0], [-1, -2], [1, 2]]))
    b = JointBounds((1, 1), (1, 1))
    r = phase_plane(p, b)
    assert abs(r.T - 2 * math.sqrt(2)) <= REL * r.T
    assert abs(r.b(np.array([0.5]))[0] - 0.25) < 1e-12      # rest at the cusp, b = A/|q''|
    check(r, b)


def test_reference_cubic():
    p = PolynomialPath(np.array([[0, 0], [-.5, -.5], [.5, -.25], [0, 1.]]))
    b = JointBounds((1, 1), (1, 1))
    r = phase_plane(p, b)
    assert abs(r.T - 2.18897) < 1e-5            # toppra and casadi agree on 2.18897
    o = oracle_time(p, b.v, b.a, tol=1e-7)
    assert abs(r.T - o.T) <= max(1e-6 * r.T, 3 * o.error_estimate)
    check(r, b)


def test_exam_cubic():
    p = cubic_hermite_path([np.pi / 2, np.pi], [0, 0], [-2.5, 2.5], [-0.3, -0.1])
    b = JointBounds((2, 3), (10, 10))
    r = phase_plane(p, b)
    assert abs(r.T - 1.620280260446) < 1e-11
    check(r, b)


def test_monotone_stop_passes_through():
    # q = (s - .4)^3 + .064: q' = q'' = 0 at s = .4, the direction continues: no stop
    p = PolynomialPath(np.array([[0.0], [0.48], [-1.2], [1.0]]))
    b = JointBounds((1e3,), (1.0,))
    r = phase_plane(p, b)
    assert abs(r.T - 2 * math.sqrt(0.28)) <= REL * r.T
    check(r, b)


@pytest.mark.parametrize("seed", range(8))
def test_1dof_closed_form(seed):
    rng = np.random.default_rng(100 + seed)
    kind = seed % 4
    s_range = (0.0, 1.0)
    if kind == 0:
        c = rng.normal(size=(4, 1))
    elif kind == 1:                       # monotone stop at a random interior z
        z = rng.uniform(0.2, 0.8)
        c = np.array([[-z ** 3], [3 * z * z], [-3 * z], [1.0]]) * rng.choice([-1, 1]) \
            * rng.uniform(0.5, 3)
    elif kind == 2:                       # spline, every boundary condition
        w = rng.normal(size=(int(rng.integers(3, 7)), 1))
        x = np.sort(rng.uniform(0, 3, len(w))) + np.arange(len(w))
        cs = CubicSpline(x, w, bc_type=["not-a-knot", "natural", "clamped"][seed % 3])
        p = PiecewisePolynomialPath(cs)
        f = PPoly(cs.c[:, :, 0], cs.x)
    else:                                 # reversal on a shifted range
        c = np.array([[0.3], [-1.0], [1.2]])
        s_range = (2.0, 3.5)
    if kind != 2:
        p = PiecewisePolynomialPath.from_segments([(s_range[0], s_range[1], c)])
        f = PPoly(c[::-1, :1], list(s_range))
    V, A = rng.uniform(0.2, 3, 1), rng.uniform(0.2, 3, 1)
    b = JointBounds(V, A)
    r = phase_plane(p, b)
    T = closed_form_1d(f, V[0], A[0])
    assert abs(r.T - T) <= REL * T, (r.T, T)
    check(r, b)


@pytest.mark.parametrize("seed", range(8))
def test_straight_line_closed_form(seed):
    rng = np.random.default_rng(200 + seed)
    dof = [2, 3, 6, 7][seed % 4]
    d = rng.normal(size=dof)
    if seed % 2:
        z = rng.uniform(0.2, 0.8)
        fc = np.array([-z ** 3, 3 * z * z, -3 * z, 1.0])       # monotone stop
    else:
        fc = np.array([0.0, 1.0, rng.uniform(-0.4, 0.4), rng.uniform(-0.3, 0.3)])
    scale = [1e-3, 1.0, 1e3][seed % 3]
    V = rng.uniform(0.3, 2, dof) * scale
    A = rng.uniform(0.3, 2, dof) * scale
    if seed % 4 == 3:
        V[0] = np.inf
    if seed % 4 == 2:                      # bounds 1e3 apart
        V[1] *= 1e3
        A[0] *= 1e-3
    b = JointBounds(V, A)
    s_range = (0.0, 1.0) if seed < 4 else (-1.5, 0.5)
    fcu = fc / (s_range[1] - s_range[0]) ** np.arange(4)      # f(u / L), u = s - s0
    p = line(d, fcu, rng.normal(size=dof), s_range)
    r = phase_plane(p, b)
    f = PPoly(fcu[::-1, None], list(s_range))
    T = closed_form_1d(f, np.min(V / np.abs(d)), np.min(A / np.abs(d)))
    assert abs(r.T - T) <= REL * T, (r.T, T)
    check(r, b)


def test_straight_reversal_cusp():
    d = np.array([1.0, -2.0, 0.5])
    p = line(d, [0.0, 1.0, -1.0], np.zeros(3))
    V, A = np.array([0.3, 1.0, 1.0]), np.array([1.0, 1.0, 0.2])
    b = JointBounds(V, A)
    r = phase_plane(p, b)
    T = 2 * trap(0.25, np.min(V / np.abs(d)), np.min(A / np.abs(d)))
    assert abs(r.T - T) <= REL * T
    check(r, b)


@pytest.mark.parametrize("scale", [1e-3, 1e3])
def test_scaled_bounds(scale):
    p = PolynomialPath(np.array([[0, 0], [-.5, -.5], [.5, -.25], [0, 1.]]))
    r1 = phase_plane(p, JointBounds((1, 1), (1, 1)))
    b = JointBounds((scale, scale), (scale ** 2, scale ** 2))
    r = phase_plane(p, b)
    assert abs(r.T - r1.T / scale) <= REL * r.T        # T scales as 1/scale
    check(r, b)


@pytest.mark.parametrize("scale", [1e-3, 1e3])
def test_equal_scaled_bounds_vs_oracle(scale):
    # V and A scaled alike: everything happens within ~1e-4 of the stop at s = 1/2 for
    # 1e-3 (root clusters there once broke the event search)
    p = PolynomialPath(np.array([[0, 0], [-.5, -.5], [.5, -.25], [0, 1.]]))
    _oracle_check(p, JointBounds((scale, scale), (scale, scale)))


# ------------------------------------------------------------------ the oracle
def _oracle_check(p, b, tol=1e-6):
    r = phase_plane(p, b)
    o = oracle_time(p, b.v, b.a, tol=tol, max_nodes=100_000)
    assert abs(r.T - o.T) <= max(1e-6 * r.T, 3 * o.error_estimate), (r.T, o.T, o.error_estimate)
    check(r, b)
    return abs(r.T - o.T) / r.T


@pytest.mark.parametrize("bc", ["not-a-knot", "natural", "clamped"])
def test_splines_vs_oracle(bc):
    rng = np.random.default_rng({"not-a-knot": 1, "natural": 2, "clamped": 3}[bc])
    w = rng.normal(size=(4, 3))
    p = waypoint_path(w, bc=bc)
    _oracle_check(p, JointBounds(rng.uniform(0.5, 2, 3), rng.uniform(0.5, 2, 3)))


def test_hermite_vs_oracle():
    rng = np.random.default_rng(5)
    p = hermite_path(rng.normal(size=(3, 2)), rng.normal(size=(3, 2)))
    _oracle_check(p, JointBounds(rng.uniform(0.5, 2, 2), rng.uniform(0.5, 2, 2)))


def _monotone_pass_time(pb):
    """Closed form of a stop_monotone problem when the stop is passed (b -> inf)."""
    path = pb.path
    c = path.pieces[0].coef
    d = c[3]
    us = -c[2][np.argmax(np.abs(d))] / (3 * d[np.argmax(np.abs(d))])
    L = path.s_range[1] - path.s_range[0]
    nz = d != 0
    Ve = np.min(pb.V[nz] / np.abs(d[nz]))
    Ae = np.min(pb.A[nz] / np.abs(d[nz]))
    return line_time(us ** 3 + (L - us) ** 3, Ve, Ae)


def _random_set(seed, n, max_cost=None):
    out = []
    for pb in random_problems(seed, n):
        if pb.A is None:                   # velocity only: min_time_velocity's business
            continue
        out.append(pb)
    return out


def _check_problem(pb):
    b = JointBounds(pb.V, pb.A)
    r = phase_plane(pb.path, b)
    check(r, b)
    if "stop_monotone" in pb.kinds:
        # the oracle (on this branch) forces a stop at monotone stops: closed form instead
        T = _monotone_pass_time(pb)
        assert abs(r.T - T) <= REL * T, (pb.name, r.T, T)
        return 0.0
    if pb.exact is not None:
        assert abs(r.T - pb.exact) <= REL * pb.exact, (pb.name, r.T, pb.exact)
    o = oracle_time(pb.path, pb.V, pb.A, tol=1e-6, max_nodes=70_000)
    assert abs(r.T - o.T) <= max(1e-6 * r.T, 3 * o.error_estimate), \
        (pb.name, r.T, o.T, o.error_estimate)
    return abs(r.T - o.T) / r.T


@pytest.mark.parametrize("pb", _random_set(11, 8), ids=lambda pb: pb.name)
def test_random_problems_vs_oracle(pb):
    _check_problem(pb)


@pytest.mark.slow
@pytest.mark.parametrize("pb", _random_set(23, 24), ids=lambda pb: pb.name)
def test_random_problems_vs_oracle_slow(pb):
    _check_problem(pb)


def _scale_disparity_problem():
    """random_problems(13)[7]: 3-DoF Hermite path, bounds scaled by 1e-3 with V_1 = 1.1e-6
    (1e3 below the others), q_1' vanishing inside several pieces: joint 1's velocity curve
    V_1^2/q_1'^2 has poles next to which its slope and curvature are huge."""
    pb = list(random_problems(13, 8))[7]
    assert pb.name == "s13_7_hermite_dof3" and "bound_ratio_1e3" in pb.kinds
    return pb


def test_scale_disparity_next_to_velocity_poles():
    # Three defects of the passes, all next to the poles of joint 1's velocity curve (on
    # main before s5-phase: T 0.22 % below the oracle, joint 1's velocity 946 times its
    # bound, acceleration 8 times): (1) the meet of two velocity curves located by the
    # expanded meet polynomial, values there 1e-7 apart, read as no meet; (2) a velocity
    # limit reached 5e-8 after a rest point, its row's constant term 9e-14 of the row's
    # largest coefficient, divided out as a zero at the point; (3) slopes of a free arc
    # and a velocity curve 3.6e-7 and 2.9e-5 apart at a tangency event, decided by the
    # slopes alone, where the second-order terms overturn them within 1e-8 in x.
    # The acceleration excess left until s7-survey (1.5e-6, test_scale_disparity_verified)
    # was an acceleration event along a velocity curve located late (the accel polish's
    # late case, accel_events.py): the checked call returns now.
    pb = _scale_disparity_problem()
    b = JointBounds(pb.V, pb.A)
    r = phase_plane(pb.path, b)
    tr = r.trajectory()
    t = np.unique(np.concatenate([np.linspace(0, tr.duration, 20001), tr.breakpoints]))
    assert np.max(np.abs(tr(t, 1)) / b.v) <= 1 + 1e-9
    assert np.max(np.abs(tr(t, 2)) / b.a) <= 1 + 1e-9
    o = oracle_time(pb.path, pb.V, pb.A, tol=1e-6, max_nodes=70_000)
    assert abs(r.T - o.T) <= max(1e-6 * r.T, 3 * o.error_estimate), (r.T, o.T)


def test_scale_disparity_verified():
    # fixed by s7-survey (was a strict xfail: joint 0's acceleration 1.5e-6 over its bound
    # where a deceleration arc ends on joint 1's velocity curve next to its pole)
    pb = _scale_disparity_problem()
    b = JointBounds(pb.V, pb.A)
    check(phase_plane(pb.path, b), b)


@pytest.mark.parametrize("seed,idx", [(13, 7), (12, 23), (12, 0)])
def test_accel_events_at_their_crossing(seed, idx):
    # where U leaves a velocity curve of joint j onto a decel arc of joint m (read forward:
    # decel m, then velocity j), joint m's acceleration along the velocity curve,
    # V_j^2 (q_m'' q_j' - q_j'' q_m') / q_j'^3 from the path's own derivatives, is at its
    # bound.  On main before s8-pp: (13, 7) 1.45e-5 and 2.3e-6 below it (events located
    # 1.0e-9 and 7.5e-10 early in x, left there), (12, 23) a self-check failure (1.3e-7
    # over: an event 6.6e-11 late whose polish was dropped); now <= 3e-12
    pb = list(random_problems(seed, idx + 1))[idx]
    r = phase_plane(pb.path, JointBounds(pb.V, pb.A))
    g = []
    for a, c in zip(r.arcs[:-1], r.arcs[1:]):
        if a.kind == "decel" and c.kind == "velocity" and a.pc is c.pc:
            s = np.array([c.s_a])
            d1, d2 = pb.path(s, 1)[0], pb.path(s, 2)[0]
            j, m = c.joint, a.joint
            acc = pb.V[j] ** 2 * (d2[m] * d1[j] - d2[j] * d1[m]) / d1[j] ** 3
            g.append(abs(acc) / pb.A[m] - 1.0)
    assert g and max(abs(v) for v in g) <= 1e-9, g


#: Problems of random_problems(seed) (seeds 30-69, 837 with acceleration bounds, surveyed
#: by s5-phase with check()'s criterion) on which phase_plane fails, by category (s5-survey;
#: (60, 14) and (61, 23), the sqrt(2) velocity excess at the end of straight paths, are
#: fixed: see test_survey_fixed).
#: A. a rest end far from its piece's coordinate origin next to a pass-through stop:
#:    (49, 3), fixed by s6-causes with category C (see SURVEY_C_FIXED).
SURVEY_A = ()
#: B. an acceleration bound exceeded: (37, 18) by 1.35e-5 (relative) at the end of a
#:    segment of U along a velocity curve of joint 0 (V_0 1e-3 below the other bounds),
#:    joint 1's acceleration event located late by its expanded event row; the polish on the
#:    accurate form (passes._polish_accel_event) is limited to 1e-10 in x and does not
#:    reach it.  Blind seeds 90-109 (s6-causes): (105, 20) (velocity 621 % and acceleration
#:    0.0107 % over), (107, 13) (acceleration 5.5 % over): fixed by s7-survey (see
#:    SURVEY_B_FIXED).  Fixed by
#:    s6-causes (see SURVEY_B_FIXED): (32, 6), (69, 6); the bounds of (30, 12), (81, 13)
#:    hold to 2e-13 now (they are in D).  (37, 18): fixed by s7-survey (SURVEY_B_FIXED).
SURVEY_B = ()
#: C. "no admissible continuation" (at clamped spline ends and interior stops): fixed by
#:    s6-causes, see test_survey_fixed.
SURVEY_C = ()
#: D. verify() reports positions and derivatives inconsistent (mismatch 9e-6 to 6e-3 of a
#:    bound) where they are consistent: its 5-node Gauss-Legendre integral over a sample
#:    interval is exact for polynomials, and q_m_dot = q_m' V_j/|q_j'| on a velocity arc of
#:    a joint with V_j 1e3 below the others is rational with a pole 1e-3 (in x) beyond the
#:    interval, whose length is 10 times that.  scipy's adaptive quadrature on the same
#:    intervals (split at the trajectory's breakpoints) leaves at most 3.6e-13 of the bound
#:    on every problem here (s6-causes, on the flagged intervals; a refined sample of 32001
#:    points shrinks the GL error only 4x: the pole is not resolved).  A defect of the
#:    verifier's quadrature on non-polynomial trajectories, not of the phase plane
#:    ((100, 22), (102, 12), (107, 8), (109, 17): blind seeds 90-109, adaptive quadrature
#:    on their flagged intervals <= 1.9e-11 of the bound).
#:    Fixed in verify (session 6): the failing intervals are refined by composite rules
#:    (verify._refined_mismatch), and every D problem passes check() (SURVEY_D_FIXED).
SURVEY_D = ()
SURVEY_D_FIXED = ((48, 19), (57, 5), (59, 12), (59, 13), (73, 19), (79, 22), (80, 21),
                  (85, 8), (86, 12), (87, 0), (30, 12), (81, 13), (100, 22), (102, 12),
                  (107, 8), (109, 17))
#: E. a velocity bound exceeded by 1.2e-9 and 4.7e-9 (relative) next to a stop: fixed by
#:    s6-causes ((73, 12) with C; (89, 23): the forward pass ended a segment of U at
#:    x + (x_b - x), x_b only to ulp(x), 3e-8 off the braking arc's start 3.7e-9 from the
#:    path end; now at x_b exactly).  Blind seeds 90-109: (98, 18) (monotone stop, 1.85e-9
#:    over; main the same): fixed by s7-survey (SURVEY_E_FIXED).
SURVEY_E = ()
#: (98, 18) (s7-survey): the last piece has a pass-through stop at its left end and the
#: final rest at its right end; it kept its origin at the stop, so that the braking arc
#: over dx = 1.3e-8 next to x = 1 met joint 0's velocity curve at a point placed only to
#: ulp(1) (b 3.7e-9 relative above that curve there).  A first or last piece with a stop
#: at its other end (not only a rest stop) is halved now (stops.preprocess): 2.2e-16.
SURVEY_E_FIXED = ((98, 18),)
#: F. positions and derivatives inconsistent (adaptive quadrature: acceleration mismatch
#:    0.0755 of the bound), T 6.3e-7 below main's: (37, 6), a regression of s6-causes's
#:    local meet series (meet_series_nz): the forward arc now meets U at the end of a
#:    segment that ends at a zero of q_4' (its 0/0 point) and follows a 1e-7-long piece of
#:    that segment of zero duration (b = 0 at its start by the arc's evaluation); cause of
#:    the zero value not located.  Fixed by s7-survey (see SURVEY_F_FIXED).
SURVEY_F = ()
#: Seeds 70-89 (393 problems, surveyed blind after the s5-survey fixes) added to B-E:
#: 15 failures (main: 17; (70, 10) and (77, 23), velocity 821 and acceleration 174 times
#: over next to a reversal and a cusp, are fixed).  Seeds 90-109 (405 problems, blind,
#: s6-causes): 8 failures at commit 1d5da1e (main: 17); (93, 18) fixed since, the others
#: added to B, D and E.
SURVEY_FAILURES = SURVEY_A + SURVEY_B + SURVEY_C + SURVEY_D + SURVEY_E + SURVEY_F
#: s7-survey's survey (with the oracle for every problem without a closed form; seeds
#: 30-129): check() passes everywhere; the oracle disagrees on two problems, both the
#: oracle's error, not the phase plane's (same T on main): (74, 18) (1-DoF Hermite path
#: with 6 reversals) phase_plane 0.178309313597 = closed_form_1d to 6e-13, the oracle
#: 0.19948 (11.9 % above); (47, 18) (2-DoF, bounds 1e3 apart) phase_plane 5.5561274,
#: the oracle 5.55581 +- 2.9e-5, 5.55660 +- 7.9e-4, 5.55594 +- 6.7e-4 at tol 1e-6, 1e-7,
#: 1e-8 (not converging); raw toppra on 4000 / 16000 / 64000 Chebyshev intervals
#: 5.558008 / 5.556617 / 5.556274, its excess over phase_plane shrinking 3.8 and 3.3
#: times per 4x refinement (toward phase_plane, not the oracle).  Fixed in the oracle
#: (s7-oracle): its meshes now resolve each joint's inertia scale |q'|/(2|q''|) (8.8e-6
#: and 6.3e-8 from phase_plane), tests/oracle/test_oracle.py.
#: Category F (s7-survey): the segment of U is a decel arc of joint 4 started at a zero
#: z of q_4' (a zero-inertia point, N(z) = N'(z) = 0); the meet polynomial
#: N_c D_u - N_u D_c of the forward arc with it has a double zero at z, split by rounding
#: into a root 1.04e-7 before z: a spurious meet, where U's b read as 0 (its Laurent
#: series at a point 1e-7 from z).  N_u and D_u are divided by (x - z)^2 for the meet
#: (meets.deflated_zi); on 10 of the 186 comparison problems this removes a spurious
#: event that split a forward arc into two (T and samples unchanged to 4e-14).
SURVEY_F_FIXED = ((37, 6),)


#: Category C of the survey (s6-causes): "no admissible continuation".  Monotone stops
#: (43, 3), (73, 3), (85, 3), (86, 20), (89, 3): the zero of D = q_j'^2 decided on D's own
#: coefficients read a point 3e-4 before the stop (|q_j'| 1e-7 of its maximum) as the stop
#: (b = inf); with that fixed, the meet polynomial's 4-fold zero at the stop split into a
#: spurious event 4.8e-4 before it (a 5e-10 s arc, positions and velocities inconsistent
#: over it).  Clamped spline ends (42, 9), (54, 12), (63, 12), (79, 17): a pair's cross
#: term, cancelling 1e4 times, kept a rounding residue of q' at the rest end at 2e-13 of
#: its largest coefficient, read as no zero: b = 0 there (a pole).  Cusp (40, 15).  The
#: same fixes: (49, 3) (category A), (61, 5), (80, 22) (B), (38, 11) (D).  (46, 11) (D,
#: 1-DoF Hermite path): q' at a reversal 3.3e-13 against q'' L = 0.01 (the rounding of
#: the stop's location), taken for the side sign there: b < 0 at the rest point and a
#: zero-duration arc over ds = 1.2e-5 (fixed by exact zeros of q' at stops, Piece(stop=));
#: with it (73, 12) (E: velocity 1.2e-9 over its bound next to a monotone stop, now 2e-10).
SURVEY_C_FIXED = ((42, 9), (54, 12), (63, 12), (40, 15), (43, 3), (73, 3), (79, 17),
                  (85, 3), (86, 20), (89, 3), (49, 3), (61, 5), (80, 22), (38, 11), (46, 11),
                  (73, 12))


#: Category B (s6-causes): (32, 6), (69, 6) and the bounds of (30, 12), (81, 13) (now D):
#: (1) the Laurent comparison's absolute tolerance set by the largest coefficient of all
#: orders (4.5e19 next to a zero of q_0') tied a slope gap of 2e4 (acceleration 4.5e4 times
#: a bound); (2) a gap that the next order overturns within CMP_XRES = 1e-8 in x decides
#: nothing (a tangency next to a pole of a velocity curve); (3) acceleration events on a
#: member of the maximum velocity curve polished on the accurate form (located 1.3e-11
#: off by the expanded event row: 1.34 A_4 along a velocity curve); (4) the forward pass's
#: meets with U from the curves' local forms (the expanded meet polynomial cancelled next
#: to a zero of q_1': U crossed without an event, b clipped, a jump).  (89, 23): category E.
#: (93, 18) (blind seed, 2-DoF cusp stop): ValueError('max() arg is an empty sequence')
#: from a part of the path on which no joint moves (polynomials.stack of no rows).
#: (105, 20) (s7-survey): a ceiling tie read from the expanded candidate rows (4.6e-8
#: off next to a pole of joint 2's velocity curve, V_2 = 7.6e-7) was no tie: the
#: backward pass followed a decel arc above that curve (velocity 621 % over); then the
#: acceleration event at the end of the velocity curve located 7e-9 late (1.2e-4 over),
#: beyond the polish's reach.  (107, 13) (s7-survey): an acceleration event row of a
#: decel arc anchored where q_2' = -0.004 had its genuine value 2.9e-9 below 1e-13 of
#: its largest Taylor coefficient (3e4), read as a zero at the anchor: the limit of
#: joint 4, reached 1.8e-5 later, was missed (5.5 % over); then that event located
#: 3e-7 late (4.8e-4 over): free arcs get the acceleration polish (accel_events.py).
#: (37, 18) (s7-survey): the crossing lay 1.8e-9 beyond the located event (in the
#: backward pass's direction; the side already passed is the one over the bound): the
#: polish may now move up to 1e-6 either way where the bound is exceeded at the event,
#: beyond it only if no other event row of the curve vanishes in between
#: (Solver._no_event).  The same fixed random_problems(13)[7] (test_scale_disparity_*).
#: (12, 23) (blind random_problems(12, 30), s8-pp; 7-DoF Hermite, V_0 = 6.3e-4, bounds
#: 1e3+ apart): self-check rejection, joint 4's acceleration 1.3e-7 over its bound at the
#: start of a velocity arc of joint 0 (s = 0.47709): the event located 6.6e-11 late (in x,
#: slope of a_4/A_4 2e3), within the late polish's reach; its secant reached -3.2e-13 in
#: one step, then five noise-driven steps of ulps of x ended at 1.4e-12, beyond the 1e-12
#: acceptance, and the polish was dropped.  The best iterate is kept (accel_events).
SURVEY_B_FIXED = ((32, 6), (69, 6), (89, 23), (93, 18), (105, 20), (107, 13), (37, 18),
                  (12, 23))


#: Problems outside SURVEY_FAILURES that failed check() on main before session 6's fixes
#: (found by s6-check's survey): (37, 8), (39, 19), (44, 12) acceleration up to 1.6e11 %
#: over next to cusp stops, (40, 0) 6.4e-9 over; (41, 16), (43, 8), (67, 4) no admissible
#: continuation.  All pass check() with s6-causes's fixes.
SURVEY_NEW_FIXED = ((37, 8), (39, 19), (44, 12), (40, 0), (41, 16), (43, 8), (67, 4))


@pytest.mark.parametrize("seed,idx", [(42, 11), (34, 6), (60, 14), (61, 23), (33, 2),
                                      (54, 20), (56, 4), (64, 12), (102, 2)]
                         + list(SURVEY_C_FIXED) + list(SURVEY_B_FIXED)
                         + list(SURVEY_D_FIXED) + list(SURVEY_NEW_FIXED)
                         + list(SURVEY_F_FIXED) + list(SURVEY_E_FIXED),
                         ids=lambda v: str(v))
def test_survey_fixed(seed, idx):
    # (42, 11): 6-DoF cusp stop, velocity 219 times its bound on main before s5-phase;
    # (34, 6): 1-DoF Hermite path, inconsistent trajectory with the series decision
    # against a free-arc segment of U (an intermediate state of s5-phase);
    # (60, 14), (61, 23): straight paths, braking over dx ~ 2e-9 next to x = 1: the meet
    # with U placed to ulp(1) only read as no tie, velocity sqrt(2) times its bound at the
    # end (s5-survey: X_RES ties, origin at the final rest); (33, 2), (54, 20), (56, 4),
    # (64, 12): a rest end of a piece with a rest stop at its other end, far from the
    # origin (velocity up to 766 times its bound, "no admissible continuation"), and
    # (102, 2) (T 7.3e-6 low, velocity 124 times its bound on main): both ends at an origin
    pb = list(random_problems(seed, idx + 1))[idx]
    b = JointBounds(pb.V, pb.A)
    r = phase_plane(pb.path, b)
    check(r, b)
    if pb.exact is not None:                 # straight paths, monotone stops: closed form
        assert abs(r.T - pb.exact) <= REL * pb.exact, (r.T, pb.exact)


if SURVEY_FAILURES:       # empty since session 7: defined again when a survey finds one
    @pytest.mark.slow
    @pytest.mark.xfail(strict=True, raises=(AssertionError, SolverFailedError),
                       reason="known defects by category: see SURVEY_FAILURES")
    @pytest.mark.parametrize("seed,idx", SURVEY_FAILURES, ids=lambda v: str(v))
    def test_survey_failures(seed, idx):
        pb = list(random_problems(seed, idx + 1))[idx]
        assert pb.A is not None
        b = JointBounds(pb.V, pb.A)
        check(phase_plane(pb.path, b), b)


@pytest.mark.slow
def test_survey_d_consistent_by_adaptive_quadrature():
    # category D's verdict is the verifier's quadrature: on (80, 21) the intervals where
    # the 5-node Gauss-Legendre mismatch exceeds 1e-6 of a bound (0.004 there) agree with
    # the positions to 1e-9 under scipy's adaptive quadrature (split at the breakpoints)
    from scipy.integrate import quad
    pb = list(random_problems(80, 22))[21]
    b = JointBounds(pb.V, pb.A)
    tr = phase_plane(pb.path, b).trajectory()
    bps = np.asarray(tr.breakpoints)
    t = np.unique(np.concatenate([np.linspace(0, tr.duration, 2001), bps]))
    a, c = t[:-1], t[1:]
    g, w = np.polynomial.legendre.leggauss(5)
    tq = (0.5 * (a + c))[:, None] + (0.5 * (c - a))[:, None] * g[None]
    flagged = 0
    for order, lim in ((1, b.v), (2, b.a)):
        d = tr(tq.ravel(), order).reshape(a.size, 5, -1)
        p = tr(t, order - 1)
        change = p[1:] - p[:-1]
        gl = np.einsum("ink,n->ik", d, w) * (0.5 * (c - a))[:, None]
        err = np.abs(change - gl) / ((c - a)[:, None] * lim)
        for i, j in zip(*np.nonzero(err > 1e-6)):
            flagged += 1
            inside = [x for x in bps if a[i] < x < c[i]] or None
            val = quad(lambda x, o=order, jj=j: tr(np.array([x]), o)[0, jj], a[i], c[i],
                       points=inside, limit=200, epsabs=0.0, epsrel=1e-13)[0]
            assert abs(change[i, j] - val) <= 1e-9 * (c[i] - a[i]) * lim[j], (order, j, i)
    assert flagged >= 2                      # the verdict this test explains is still there


# ------------------------------------------------------------------ toppra
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_toppra_fine_grid(seed):
    from tests.oracle.toppra_ref import toppra_time
    rng = np.random.default_rng(300 + seed)
    dof = [1, 2, 3][seed]
    p = PiecewisePolynomialPath.from_segments([(0.0, 1.0, rng.normal(size=(4, dof)))])
    V, A = rng.uniform(0.5, 2, dof), rng.uniform(0.5, 2, dof)
    r = phase_plane(p, JointBounds(V, A))
    Ts = [toppra_time(p, V, A, n) for n in (1000, 4000)]
    # toppra converges from above at order ~2: the gap shrinks and is small at 4000
    assert Ts[1] >= r.T * (1 - 1e-6)
    assert abs(Ts[1] - r.T) <= abs(Ts[0] - r.T) + 1e-9 * r.T
    assert abs(Ts[1] - r.T) <= 2e-4 * r.T


# ------------------------------------------------------------------ API
def test_api():
    p = waypoint_path(np.random.default_rng(7).normal(size=(4, 2)))
    b = JointBounds((1.0, 2.0), (1.5, 1.0))
    r = phase_plane(p, b)
    assert isinstance(r, PhasePlaneResult) and r.status == "optimal"
    s = np.linspace(*p.s_range, 101)
    for f in (r.profile, r.sdot, r.sddot, r.b, r.t_of_s, r.mvc):
        assert f(s).shape == s.shape
    assert np.allclose(r.profile(s), r.sdot(s))
    assert np.all(r.sdot(s) <= r.mvc(s) * (1 + 1e-9))
    t = r.t_of_s(s)
    assert np.all(np.diff(t) >= -1e-12) and abs(t[-1] - r.T) < 1e-12 * r.T
    tr = r.trajectory()
    assert np.max(np.abs(tr.s_of_t(t) - s)) < 1e-9
    assert tr.breakpoints[0] == 0.0 and abs(tr.breakpoints[-1] - r.T) < 1e-12
    tt, q, qd, qdd = tr.sample(11)
    assert q.shape == (11, 2) and qdd.shape == (11, 2)
    assert all(a.kind in ("accel", "decel", "velocity", "mvc") for a in r.arcs)
    assert all(p.s_range[0] < x < p.s_range[1] for x in r.switching_points)
    with pytest.raises(Exception):  # noqa: B017 - frozen dataclass
        r.T = 1.0


def test_errors():
    p = PolynomialPath(np.array([[0.0, 0], [1, 1]]))
    with pytest.raises(InvalidInputError, match="^bounds:"):
        phase_plane(p, JointBounds((1.0,), (1.0,)))
    with pytest.raises(InfeasibleBoundsError, match="finite acceleration"):
        phase_plane(p, JointBounds((1.0, 1.0), (1.0, np.inf)))
    with pytest.raises(InfeasibleBoundsError, match="finite acceleration"):
        phase_plane(p, JointBounds((1.0, 1.0)))
    cp = CallablePath(lambda s, order=0: np.zeros(np.shape(s) + (2,)), 2, (0.0, 1.0))
    with pytest.raises(InvalidInputError, match="piecewise-polynomial"):
        phase_plane(cp, JointBounds((1.0, 1.0), (1.0, 1.0)))
    with pytest.raises(InvalidInputError, match="corner"):
        phase_plane(p, JointBounds((1.0, 1.0), (1.0, 1.0)), corner="round")


def test_velocity_inf_per_joint():
    p = PolynomialPath(np.array([[0, 0], [-.5, -.5], [.5, -.25], [0, 1.]]))
    b = JointBounds((np.inf, 1.0), (1.0, 1.0))
    _oracle_check(p, b)


# --- stress test: seeded random problems of several kinds ------------------------------

def _stress_problem(seed: int):
    """Seeded random problem ``seed``: (kind, path, bounds).  Kinds cycle through 2R-like
    Hermite cubics (Cartesian tangents 0.5-5), random 3-7 DoF cubics and splines through
    random waypoints; bounds ratios up to 1e3 (some infinite velocity bounds)."""
    import math

    from tests.conftest import tangent_path_problem
    rng = np.random.default_rng(10_000 + seed)
    kind = ("2r", "cubic", "spline")[seed % 3]
    if kind == "2r":
        rA, rB = rng.uniform(1.05, 2.95, 2)
        thA, thB, dA, dB = rng.uniform(-math.pi, math.pi, 4)
        mA, mB = np.exp(rng.uniform(math.log(0.5), math.log(5.0), 2))
        path = tangent_path_problem(
            2.0, 1.0, (rA * math.cos(thA), rA * math.sin(thA)),
            (rB * math.cos(thB), rB * math.sin(thB)),
            (mA * math.cos(dA), mA * math.sin(dA)), (mB * math.cos(dB), mB * math.sin(dB))).path
    elif kind == "cubic":
        dof = int(rng.integers(3, 8))
        path = cubic_hermite_path(*rng.uniform(-3, 3, size=(4, dof)))
    else:
        dof = int(rng.integers(2, 7))
        m = int(rng.integers(3, 7))
        bc = ("not-a-knot", "natural", "clamped")[int(rng.integers(0, 3))]
        path = waypoint_path(rng.uniform(-2, 2, size=(m, dof)), bc=bc)
    dof = int(path.dof)
    v = 2.0 * 10 ** rng.uniform(-1.5, 1.5, dof)
    a = 10.0 * 10 ** rng.uniform(-1.5, 1.5, dof)
    if rng.uniform() < 0.15:
        v[int(rng.integers(0, dof))] = np.inf
    return kind, path, JointBounds(tuple(v), tuple(a))


def _stress_check(seed: int, with_oracle: bool):
    kind, path, b = _stress_problem(seed)
    r = phase_plane(path, b)
    tr = r.trajectory()
    rep = verify(tr, b)
    assert rep.feasible, f"seed {seed} ({kind}): {rep.summary()}"
    assert abs(tr.duration - r.T) <= 1e-9 * r.T, f"seed {seed} ({kind})"
    if with_oracle:
        o = oracle_time(path, b.v, b.a, tol=1e-6)
        assert abs(r.T - o.T) <= max(1e-6 * r.T, 3 * o.error_estimate), \
            f"seed {seed} ({kind}): T={r.T!r} oracle={o.T!r} +- {o.error_estimate:.2g}"


@pytest.mark.parametrize("block", range(3))
def test_stress_random_problems(block):
    """30 seeded random problems (10 per block), all verified, oracle on every 5th."""
    for seed in range(10 * block, 10 * block + 10):
        _stress_check(seed, with_oracle=seed % 5 == 0)


#: Seeds of the slow stress set that once failed, kept as regression cases (each with the
#: oracle): 1110 (2r: the event where a forward arc meets the ceiling, from the expanded
#: meet polynomial, was 2e-10 off next to a zero of q_0', leaving a jump of b), 1184
#: (spline clamped at both ends: arcs next to the rest point at the end lost 7 digits to
#: cancellation, a joint's acceleration event was missed: 220 % over the bound), 1196
#: (clamped spline: a cross term 1e-6 from its double zero at the stop read as zero, the
#: wrong side sign made a ceiling negative: "no admissible continuation").
STRESS_REGRESSIONS = (1110, 1184, 1196, 1022)


#: blocks of 20 seeded problems in the slow stress set (CI time); the session that wrote it
#: ran 10 blocks (200 problems): the seeds of STRESS_REGRESSIONS were the failures
STRESS_BLOCKS = int(os.environ.get("STRESS_BLOCKS", "2"))


#: Seeds of the slow stress set with a known defect: none (1022, joint 1's velocity 5.8e-7
#: over its bound at s = 5.07628, found by s6-check's self-check, is fixed by s6-causes and
#: is a regression test: STRESS_REGRESSIONS).
STRESS_KNOWN = ()


@pytest.mark.slow
@pytest.mark.parametrize("block", range(STRESS_BLOCKS))
def test_stress_random_problems_slow(block):
    """20 seeded random problems per block, all verified, oracle on every 4th."""
    for seed in range(1000 + 20 * block, 1000 + 20 * block + 20):
        if seed not in STRESS_KNOWN:
            _stress_check(seed, with_oracle=seed % 4 == 0)


@pytest.mark.parametrize("seed", STRESS_REGRESSIONS)
def test_stress_regressions(seed):
    _stress_check(seed, with_oracle=True)


# ------------------------------------------------------------------ event search paths
def _root_batch(rng):
    """A random event batch: rows from chosen real roots (some double, some at the current
    point, some at the far end), lower-degree rows, and rows with no root on the search."""
    m = int(rng.integers(1, 60))
    n = int(rng.integers(2, 10))
    rows = []
    for _ in range(m):
        deg = int(rng.integers(1, n))
        kind = rng.random()
        if kind < 0.2:                      # no real root: positive definite-ish
            c = np.abs(rng.normal(size=deg + 1)) + 0.1
        else:
            r = list(rng.uniform(-0.5, 1.5, deg))
            if deg >= 2 and rng.random() < 0.3:
                r[1] = r[0]                 # a double root (tangency)
            if rng.random() < 0.2:
                r[-1] = 0.0                 # a root at the current point
            c = np.polynomial.polynomial.polyfromroots(r) * rng.choice([-1.0, 1.0])
            c *= 10.0 ** rng.uniform(-3, 3)
        rows.append(np.pad(c, (0, n - len(c))))
    return np.array(rows)


def test_event_search_paths_identical(monkeypatch):
    """The plain-float path for small batches and the staged search for large ones give
    exactly (bit for bit) the earliest root of the one-call numpy route."""
    from planning.references.phase_plane import roots as PL

    rng = np.random.default_rng(2024)
    cases = []
    for _ in range(400):
        C = _root_batch(rng)
        d = 1 if rng.random() < 0.6 else -1
        local = bool(rng.random() < 0.5)
        x0 = 0.0 if local else float(rng.uniform(0.0, 1.0))
        span = float(rng.uniform(0.05, 1.0))
        cases.append((C, x0, d, span, local))
    got = [PL.earliest_root(C, x0, d, sp, True, local) for C, x0, d, sp, local in cases]
    monkeypatch.setattr(PL, "SMALL_BATCH", 0)
    monkeypatch.setattr(PL, "STAGE_ROWS", 10 ** 9)
    ref = [PL.earliest_root(C, x0, d, sp, True, local) for C, x0, d, sp, local in cases]
    assert sum(np.isfinite(ref)) > 200 and sum(not np.isfinite(v) for v in ref) > 10
    assert sum(C.shape[0] * C.shape[1] <= 160 for C, *_ in cases) > 50
    assert sum(C.shape[0] > 8 for C, *_ in cases) > 200
    assert got == ref


def _shortcut_problems():
    """Problems where the passes take the decision and segment shortcuts (6- and 7-DoF
    splines and Hermite paths, the exam path)."""
    out = [(cubic_hermite_path([np.pi / 2, np.pi], [0, 0], [-2.5, 2.5], [-0.3, -0.1]),
            JointBounds((2.0, 3.0), (10.0, 10.0)))]
    rng = np.random.default_rng(1)
    out.append((waypoint_path(rng.normal(size=(5, 7))),
                JointBounds(rng.uniform(0.5, 2, 7), rng.uniform(0.5, 2, 7))))
    for pb in random_problems(11, 24):
        if pb.A is not None and pb.path.dof >= 6 and "hermite" in pb.kinds:
            out.append((pb.path, JointBounds(pb.V, pb.A)))
    return out


def test_slope_cluster_decides_as_full_comparison(monkeypatch):
    """Where the smallest free-arc slopes tie, the Laurent comparison of the tied arcs only
    (passes._slope_cluster) picks the curve the comparison of all arcs picks: the same
    profile, bit for bit, with the shortcut disabled."""
    from planning.references.phase_plane import passes

    calls = []
    orig = passes._slope_cluster

    def counted(*a):
        got = orig(*a)
        calls.append(got is not None)
        return got

    probs = _shortcut_problems()
    monkeypatch.setattr(passes, "_slope_cluster", counted)
    fast = [phase_plane(p, b) for p, b in probs]
    assert sum(calls) >= 5                     # the shortcut is taken
    monkeypatch.setattr(passes, "_slope_cluster", lambda *a: None)
    full = [phase_plane(p, b) for p, b in probs]
    for r, f in zip(fast, full):
        assert r.T == f.T and r.switching_points == f.switching_points
        assert [(a.kind, a.joint, a.sign) for a in r.arcs] == \
            [(a.kind, a.joint, a.sign) for a in f.arcs]


def test_forward_pass_ceiling_segments_have_no_acceleration_event():
    """The forward pass follows a segment of the ceiling U to its end without an event
    search: the backward pass ended that segment at its curve's first acceleration event.
    Checked here: along every forward segment on a maximum-velocity-curve member of U,
    the curve's acceleration-event polynomials have no root strictly inside."""
    from planning.references.phase_plane.arcs import Curve, curve_events
    from planning.references.phase_plane.roots import earliest_root

    n = 0
    for p, b in _shortcut_problems():
        r = phase_plane(p, b)
        for a in r.arcs:
            if a.kind not in ("velocity", "mvc"):
                continue
            c = Curve(a.N, a.D, a.kind, -1 if a.joint is None else a.joint, 0.0, a.pair,
                      dp=a.dp)
            span = a.xb - a.xa
            t = earliest_root(curve_events(a.pc, b.a, b.v, c), a.xa, +1, span, True)
            assert not t < span * (1 - 1e-9), (a, t, span)
            n += 1
    assert n >= 5


def test_retime_reports_a_failure_of_the_passes_as_failed(monkeypatch):
    # the passes' own failure (survey category C) is not an infeasibility: every
    # rest-to-rest problem with positive bounds is feasible
    import planning.references.phase_plane as pp
    from planning.results import Status
    from planning.retime import retime

    def fails(*args, **kw):
        raise SolverFailedError("phase plane: no admissible continuation at s=0.5")

    monkeypatch.setattr(pp, "phase_plane", fails)
    p = waypoint_path(np.random.default_rng(7).normal(size=(4, 2)))
    r = retime(p, JointBounds((1.0, 2.0), (1.5, 1.0)))
    assert r.status == Status.FAILED and r.T is None and r.trajectory is None
    assert "no admissible continuation" in r.message
    with pytest.raises(InvalidInputError, match="acceleration"):      # a bad request stays one
        retime(p, JointBounds((1.0, 2.0), (1.5, np.inf)))


# ------------------------------------------------------------------ the self-check
def _exam_problem():
    return (cubic_hermite_path([np.pi / 2, np.pi], [0, 0], [-2.5, 2.5], [-0.3, -0.1]),
            JointBounds((2.0, 3.0), (10.0, 10.0)))


def _with_arc(r, k, **changes):
    """r with arc k replaced by a copy carrying ``changes`` (b scaled by ``scale``)."""
    import copy
    import dataclasses

    a = copy.copy(r.arcs[k])
    f = changes.pop("scale", None)
    if f is not None:
        a.N, a.nl, a.nlx = a.N * f, a.nl * f, a.nlx * f
    for name, v in changes.items():
        setattr(a, name, v)
    return dataclasses.replace(r, arcs=r.arcs[:k] + (a,) + r.arcs[k + 1:])


def test_self_check_rejects_a_corrupted_profile():
    from planning.references.phase_plane.selfcheck import find_defects

    p, b = _exam_problem()
    r = phase_plane(p, b)
    assert find_defects(r) == []
    kinds = [a.kind for a in r.arcs]
    # b scaled by 1.01 on a velocity arc: its joint at sqrt(1.01) = 1.00499 of its bound
    kv = kinds.index("velocity")
    j = r.arcs[kv].joint
    d = find_defects(_with_arc(r, kv, scale=1.01))
    assert any(m.startswith(f"arc {kv} (velocity joint {j}): joint {j} velocity 1.00499 times")
               for m in d), d
    # ... on the first acceleration arc (from rest): b jumps by 1 - 1/1.01 at its end
    d = find_defects(_with_arc(r, 0, scale=1.01))
    assert any(m.startswith("b jumps by 0.0099 (relative)") and
               f"between arc 0 ({r.arcs[0].kind})" in m for m in d), d
    # ... by 0.99 on a braking arc: the jumps at both ends
    kd = kinds.index("decel")
    d = find_defects(_with_arc(r, kd, scale=0.99))
    assert any(m.startswith("b jumps by 0.01 (relative)") for m in d), d
    # a zero or non-finite duration, a gap between arcs
    assert "zero duration" in find_defects(_with_arc(r, 1, duration=0.0))[0]
    assert "duration nan" in find_defects(_with_arc(r, 1, duration=math.nan))[0]
    assert "gap between arcs" in find_defects(_with_arc(r, 1, s_a=r.arcs[1].s_a + 1e-9))[0]


def _self_check_cases():
    """Correct profiles of hard kinds (stops, reversals, cusps, 1-DoF, bounds 1e-3 and
    1e3 apart) with their exact times (closed forms; None: checked elsewhere), and survey
    problems whose arcs end at events next to velocity-curve poles (bounds exceeded there
    by up to 3e-9 relative: the events' accuracy, accepted at arc ends)."""
    out = [(PolynomialPath(np.array([[0., 0], [-1, -2], [1, 2]])), JointBounds((1, 1), (1, 1)),
            2 * math.sqrt(2)),
           (PolynomialPath(np.array([[0.0], [0.48], [-1.2], [1.0]])),
            JointBounds((1e3,), (1.0,)), 2 * math.sqrt(0.28)),
           (PolynomialPath(np.array([[0.3], [-1.0], [1.2]])), JointBounds((0.5,), (2.0,)),
            closed_form_1d(PPoly(np.array([[1.2], [-1.0], [0.3]]), [0.0, 1.0]), 0.5, 2.0)),
           (line([1.0, -2.0, 0.5], [0.0, 1.0, -1.0], np.zeros(3)),
            JointBounds((0.3, 1.0, 1.0), (1.0, 1.0, 0.2)), 2 * trap(0.25, 0.3, 0.2 / 0.5)),
           (PolynomialPath(np.array([[0, 0], [-.5, -.5], [.5, -.25], [0, 1.]])),
            JointBounds((1e-3, 1e-3), (1e-3, 1e-3)), None),
           (PolynomialPath(np.array([[0, 0], [-.5, -.5], [.5, -.25], [0, 1.]])),
            JointBounds((1e3, 1.0), (1.0, 1e3)), None)]
    for seed, idx in ((64, 6), (86, 22), (72, 9), (42, 11), (102, 2)):
        pb = list(random_problems(seed, idx + 1))[idx]
        out.append((pb.path, JointBounds(pb.V, pb.A), None))
    return out


@pytest.mark.parametrize("case", range(11))
def test_self_check_silent_on_correct_hard_cases(case):
    from planning.references.phase_plane.selfcheck import find_defects

    p, b, T = _self_check_cases()[case]
    r = phase_plane(p, b, check=False)
    assert find_defects(r) == []
    if T is not None:
        assert abs(r.T - T) <= REL * T, (r.T, T)
    check(r, b)                            # and correct by verify and the sampled bounds
    assert phase_plane(p, b).T == r.T      # the checked call returns the same profile


def test_self_check_failure_raises_with_the_result(monkeypatch):
    import planning.references.phase_plane as pp
    from planning.results import Status
    from planning.retime import retime

    p, b = _exam_problem()
    monkeypatch.setattr(pp, "find_defects", lambda r: ["arc 3 (velocity joint 1): joint 1 "
                                                       "velocity 1.5 times its bound at s = 0.5"])
    with pytest.raises(SolverFailedError, match="self-check rejects.*joint 1 velocity 1.5") as ei:
        phase_plane(p, b)
    assert isinstance(ei.value.result, PhasePlaneResult)
    assert abs(ei.value.result.T - 1.620280260446) < 1e-11
    r = retime(p, b)
    assert r.status == Status.FAILED and r.T is None and "self-check" in r.message
    assert phase_plane(p, b, check=False).status == Status.OPTIMAL




@pytest.mark.slow
@pytest.mark.parametrize("seed,idx", SURVEY_FAILURES + SURVEY_NEW_FIXED,
                         ids=lambda v: str(v))
def test_survey_failures_never_optimal_with_a_bound_exceeded(seed, idx):
    # the self-check's guarantee on the known failures: a profile that exceeds a bound is
    # not returned as optimal (a failure raises, the rejected result attached); profiles
    # that verify() calls inconsistent but that keep every bound (category D: verify's
    # 5-node quadrature across sharp acceleration peaks) are returned
    from planning.references.phase_plane.selfcheck import find_defects

    pb = list(random_problems(seed, idx + 1))[idx]
    b = JointBounds(pb.V, pb.A)
    try:
        r = phase_plane(pb.path, b)
    except SolverFailedError as exc:
        if "self-check" in str(exc):
            assert find_defects(exc.result) and exc.result.T == phase_plane(
                pb.path, b, check=False).T
        return
    tr = r.trajectory()
    assert verify(tr, b).bounds_ok
    t = np.unique(np.concatenate([np.linspace(0, tr.duration, 3001), tr.breakpoints]))
    for order, lim in ((1, b.v), (2, b.a)):
        assert np.max(np.abs(tr(t, order)) / lim) <= 1 + 1e-8


def _sharp_peak_problem():
    """random_problems(57)[5] (survey category D): joint 0's acceleration rises from 0.03
    to 264 within the last 0.3 s of a 353 s velocity arc of joint 1 (V_1 = 1.9e-3)."""
    pb = list(random_problems(57, 6))[5]
    b = JointBounds(pb.V, pb.A)
    tr = phase_plane(pb.path, b).trajectory()
    return tr, b, (764.5572383529495, 764.8641965661088)


def test_sharp_acceleration_peak_is_consistent():
    # the independent route: adaptive quadrature of the acceleration over verify's worst
    # sample interval reproduces the velocity change to 1e-10 of A*dt (measured 1.6e-13;
    # verify's 5-node
    # Gauss-Legendre there is off by 1e-3 of A*dt)
    from scipy.integrate import quad

    tr, b, (ta, tb) = _sharp_peak_problem()
    bps = [t for t in tr.breakpoints if ta < t < tb]
    integral = quad(lambda t: tr(np.array([t]), 2)[0, 0], ta, tb, points=bps or None,
                    limit=400, epsabs=0.0, epsrel=1e-11)[0]
    dv = tr(np.array([tb]), 1)[0, 0] - tr(np.array([ta]), 1)[0, 0]
    assert abs(dv - integral) <= 1e-10 * b.a[0] * (tb - ta)
    g, w = np.polynomial.legendre.leggauss(5)
    gl = tr(0.5 * (ta + tb) + 0.5 * (tb - ta) * g, 2)[:, 0] @ w * 0.5 * (tb - ta)
    assert abs(dv - gl) >= 1e-4 * b.a[0] * (tb - ta)        # what verify's quadrature sees


def test_verify_accepts_a_sharp_acceleration_peak():
    # survey D: verify's 5-node rule misses the peak by 1e-3 of A*dt; its refinement of
    # the failing intervals (composite rules) finds the trajectory consistent
    tr, b, _ = _sharp_peak_problem()
    assert verify(tr, b).feasible
