r"""Solver adapters on seeded random problems: every default output verified, close to the
oracle (or to closed forms), bounds of the wrong joint count refused, 1-DoF paths,
monotone stop points, callable paths, ruckig's feasibility search."""

import math

import numpy as np
import pytest

from planning.bounds import JointBounds
from planning.errors import InvalidInputError
from planning.paths import CallablePath, PolynomialPath, cubic_hermite_path
from planning.results import Status
from planning.solvers.casadi_fixed_path import fixed_path_min_time
from planning.solvers.ruckig_adapter import ruckig_path_timing
from planning.solvers.toppra_adapter import toppra_min_time
from planning.verify import verify
from planning.waypoints import waypoint_path
from tests.oracle.problems import random_problems, reference_time

EXAM = cubic_hermite_path([math.pi / 2, math.pi], [0, 0], [-2.5, 2.5], [-0.3, -0.1])
T_EXAM = 1.620280260446
#: Stated accuracy (relative, from above) of the default settings (toppra n=400, casadi
#: n=200, repaired), per method.  Where it comes from: measured on seeds 3 and 5 the worst
#: errors are the 1-DoF C^1 Hermite s5_15 (+1.3 % toppra, +0.79 % casadi; +30 % both
#: before session 7, KNOWN: now the arc-length map on paths with reversals, chosen by
#: trial, planning.solvers._arc.arc_path) and then under 3.3e-3 (the monotone stops
#: s5_25/s5_26, +2.2 % / +3.4 % before the arc-length map, are now <= 6e-5:
#: test_monotone_stops_in_arc_length); 2 % is the target (first order in h where ``u''``
#: is stiff).
TOL = {"toppra": 2e-2, "casadi": 2e-2}
#: Known misses of TOL (measured, not yet fixed): expected to fail, with the reason.  Empty
#: since session 7 (s5_15, both solvers, +30 %: fixed by the map on reversal paths).
KNOWN: dict = {}


def _bounds(pb):
    return JointBounds(tuple(pb.V), None if pb.A is None else tuple(pb.A))


def _reference(pb):
    r"""Closed form where there is one (the monotone stop: pass-through value), else the
    oracle (skipped for monotone stops until the oracle is fixed)."""
    if "stop_monotone" in pb.kinds:
        if pb.A is None:
            return pb.exact
        # straight line q0 + d((u-u*)^3 + u*^3): one line of length us^3 + (L-us)^3
        c = pb.path.pieces[0].coef
        d = c[3]
        us = -c[2] / (3 * c[3])
        us = float(us[np.argmax(np.abs(d))])
        L = pb.path.s_range[1] - pb.path.s_range[0]
        from tests.oracle.problems import _eff, line_time
        Ve, Ae = _eff(d, pb.V, pb.A)
        return line_time(us ** 3 + (L - us) ** 3, Ve, Ae)
    if pb.exact is not None:
        return pb.exact
    return reference_time(pb, tol=1e-5, max_nodes=40_000).T   # cached: shared by both solvers


def _default_within_1e3(seed, name, solve):
    """``solve``'s default on problem ``name`` of random_problems(seed, 30): verified, and
    within 1e-3 above the exact time (never more than 1e-6 below it)."""
    from planning.references.phase_plane import phase_plane
    pb = next(p for p in random_problems(seed, 30) if p.name == name)
    b = _bounds(pb)
    exact = phase_plane(pb.path, b).T
    r = solve(pb.path, b)
    assert r.ok and verify(r.trajectory, b).feasible
    assert exact * (1 - 1e-6) <= r.T <= exact * (1 + 1e-3), r.T / exact - 1



def _run(pb, solver):
    b = _bounds(pb)
    if solver == "toppra":
        r = toppra_min_time(pb.path, b, n=400)
    else:
        r = fixed_path_min_time(pb.path, b, n=200)
    return b, r


def _check(pb, solver):
    b, r = _run(pb, solver)
    assert r.ok, (pb.name, r.message)
    rep = verify(r.trajectory, b)
    assert rep.feasible, (pb.name, rep.summary())
    ref = _reference(pb)
    if ref is not None and ref > 0:
        assert r.T >= ref * (1 - 1e-6), (pb.name, r.T, ref)
        print(f"{pb.name} {solver}: T={r.T:.10g} oracle={ref:.10g} rel={r.T / ref - 1:+.2e}")
        if (pb.name, solver) in KNOWN and r.T > ref * (1 + TOL[solver]):
            pytest.xfail(KNOWN[pb.name, solver])
        assert r.T <= ref * (1 + TOL[solver]), (pb.name, r.T, ref)


FAST = list(random_problems(3, 8))
SLOW = list(random_problems(5, 30))


@pytest.mark.parametrize("solver", ["toppra", "casadi"])
@pytest.mark.parametrize("pb", FAST, ids=[p.name for p in FAST])
def test_random_problems(pb, solver):
    _check(pb, solver)


@pytest.mark.slow
@pytest.mark.parametrize("solver", ["toppra", "casadi"])
@pytest.mark.parametrize("pb", SLOW, ids=[p.name for p in SLOW])
def test_random_problems_slow(pb, solver):
    _check(pb, solver)


MONO = PolynomialPath(np.array([[0.064], [0.48], [-1.2], [1.0]]))   # (s-.4)^3 + .128


@pytest.mark.parametrize("solver", [toppra_min_time, fixed_path_min_time])
def test_monotone_stop_passes_through(solver):
    b = JointBounds((1e3,), (1.0,))
    r = solver(MONO, b)
    assert r.ok and r.details["stop_points"] == pytest.approx((0.4,))
    assert verify(r.trajectory, b).feasible
    exact = 2 * math.sqrt(0.28)                      # bang-bang in q, sdot -> inf at s*
    assert exact <= r.T <= exact * 1.01


@pytest.mark.parametrize("solver", [toppra_min_time, fixed_path_min_time])
def test_one_dof_and_shifted_range(solver):
    p = PolynomialPath(np.array([[0.0], [0.5]]), s_range=(2.0, 4.0))   # q from 1 to 2
    b = JointBounds((10.0,), (1.0,))
    r = solver(p, b)
    assert r.ok and verify(r.trajectory, b).feasible
    assert 2.0 <= r.T <= 2.0 * 1.01                     # 2 sqrt(L / A), L = 1


@pytest.mark.parametrize("call", [toppra_min_time, fixed_path_min_time, ruckig_path_timing])
def test_wrong_joint_count_refused(call):
    with pytest.raises(InvalidInputError, match="bounds"):
        call(EXAM, JointBounds((2.0, 3.0, 1.0), (10.0, 10.0, 1.0), (1.0, 1.0, 1.0)))
    with pytest.raises(InvalidInputError, match="bounds"):
        call(EXAM, JointBounds((2.0,), (10.0,), (1.0,)))


@pytest.mark.parametrize("solver", [toppra_min_time, fixed_path_min_time])
def test_callable_path_accepted_with_note(solver):
    cp = CallablePath(lambda s, k: EXAM(s, k), 2, (0.0, 1.0))
    b = JointBounds((2.0, 3.0), (10.0, 10.0))
    r = solver(cp, b, n=300)
    assert r.ok and "accuracy is the grid's" in r.details["note"]
    assert abs(r.T / T_EXAM - 1) < 2e-3


def test_piecewise_path_breakpoints_in_grid():
    rng = np.random.default_rng(1)
    p = waypoint_path(np.cumsum(rng.uniform(-1, 1, (5, 6)), axis=0))
    b = JointBounds((1.0,) * 6, (2.0,) * 6)
    # toppra's default grid; casadi's adaptive grid at 300 intervals (its default 2500 on
    # 6 joints costs ~20 s: the same grid construction)
    for r in (toppra_min_time(p, b), fixed_path_min_time(p, b, n=300, grid="adaptive")):
        assert r.ok and verify(r.trajectory, b).feasible
        u_of_s = r.details["s_of_u"](r.details["gridpoints"])
        for bp in p.breakpoints:
            assert np.min(np.abs(u_of_s - bp)) < 1e-9


def test_ruckig_feasible_problems_never_infeasible():
    p = PolynomialPath(np.array([[0.0], [1.0], [2.0]]))
    b = JointBounds((10.0,), (1.0,))
    r = ruckig_path_timing(p, b)
    assert r.status is Status.SUCCESS and verify(r.trajectory, b).feasible
    b2 = JointBounds((2.0, 3.0), (50.0, 50.0), (100.0, 100.0))
    r2 = ruckig_path_timing(EXAM, b2)
    assert r2.status is Status.SUCCESS and verify(r2.trajectory, b2).feasible


def test_ruckig_ratio_to_va_optimum():
    b = JointBounds((2.0, 3.0), (10.0, 10.0), (100.0, 100.0))
    r = ruckig_path_timing(EXAM, b)
    assert verify(r.trajectory, b).feasible
    assert r.T / T_EXAM < 1.56                    # was 1.6 with path-wide maxima


S515 = next(p for p in SLOW if p.name == "s5_15_hermite_dof1")


@pytest.mark.parametrize("solver", ["toppra", "casadi"])
def test_reversal_path_in_arc_length_by_trial(solver):
    # s5_15: 1-DoF C^1 Hermite with 5 reversals, q'' jumps 20x at a knot where |q'| is
    # small: +30 % (both, n=400/200) on the path's own parameter; the trial solves of
    # arc_path choose the arc-length map: toppra +1.3 %, casadi +0.79 % (verified)
    from planning.solvers._arc import ArcPath
    b, r = _run(S515, solver)
    assert r.ok and isinstance(r.details["s_of_u"].__self__, ArcPath)
    assert verify(r.trajectory, b).feasible
    ref = _reference(S515)
    assert ref * (1 - 1e-6) <= r.T <= ref * (1 + TOL[solver]), r.T / ref - 1
    off = (toppra_min_time(S515.path, b, n=400, arc=False) if solver == "toppra"
           else fixed_path_min_time(S515.path, b, n=200, arc=False))
    assert off.ok and off.T > ref * 1.2                         # what the map removes


STOPS = [p for p in SLOW if p.name in ("s5_25_stop_monotone_dof2", "s5_26_stop_monotone_dof1")]


@pytest.mark.parametrize("pb", STOPS, ids=[p.name for p in STOPS])
@pytest.mark.parametrize("solver", ["toppra", "casadi", "toppra-default"])
def test_monotone_stops_in_arc_length(pb, solver):
    # measured before the arc-length map: toppra +1.1 % / +3.4 %, casadi +2.2 % / +1.8 %,
    # toppra's default +10.5 % on s5_25; now <= 6e-5 (n=400/200) and 1e-5 (default)
    b = _bounds(pb)
    r = (toppra_min_time(pb.path, b) if solver == "toppra-default" else _run(pb, solver)[1])
    assert r.ok and verify(r.trajectory, b).feasible
    ref = _reference(pb)
    assert ref * (1 - 1e-6) <= r.T <= ref * (1 + 2e-4), r.T / ref - 1
    # the map is what does it: without it the same solve is far slower
    off = (toppra_min_time(pb.path, b, n=400, arc=False) if solver != "casadi"
           else fixed_path_min_time(pb.path, b, n=200, arc=False))
    assert off.T > ref * (1 + 5e-3)


def test_arc_path_derivatives_and_nodes():
    from planning.solvers._arc import ArcPath, arc_path
    from planning.solvers._common import solver_path
    pb = STOPS[0]
    b = _bounds(pb)
    P = solver_path(pb.path)
    Q = arc_path(P, b)
    assert isinstance(Q, ArcPath) and Q.ok
    # q' = (s - .3)^2 (s - .7): a monotone stop at .3 and a reversal at .7: without a trial
    # solve the map is not used on a path with reversals
    both = solver_path(PolynomialPath(np.array([[0.0], [-0.063], [0.255], [-1.3 / 3], [0.25]])))
    assert both.stops and not isinstance(arc_path(both, JointBounds((1.0,), (1.0,))), ArcPath)
    assert arc_path(P, JointBounds(tuple(pb.V))) is P              # velocity only
    u = np.random.default_rng(0).uniform(0.01, 0.99, 500)
    e = 1e-6
    for k in (1, 2):                                # central differences of the order below
        fd = (Q(u + e, k - 1) - Q(u - e, k - 1)) / (2 * e)
        assert np.max(np.abs(fd - Q(u, k))) < 1e-5 * np.max(np.abs(Q(u, k)))
    ends = Q(np.array([0.0, 1.0]))
    assert np.allclose(ends, pb.path(np.array(pb.path.s_range)), atol=1e-12)
    assert np.allclose(Q.s_of_u(np.array(Q.breakpoints)),               # map nodes in s
                       P.s_of_u(Q.v), atol=1e-12)
    # the weighted tangent has about unit norm (relative): what makes b smooth
    w = np.linalg.norm(Q(u, 1) / b.a, axis=1)
    assert np.ptp(w) < 0.1 * np.mean(w)


#: casadi's default (2500 intervals) costs 4-23 s CPU on 6-7 joints: in the normal run it
#: is checked on <= 3 joints (the 6- and 7-DoF defaults were checked once on seeds 3 and 5)
DEFAULT_CASES = [(pb, s) for pb in FAST for s in (toppra_min_time, fixed_path_min_time)
                 if s is toppra_min_time or pb.path.dof <= 3]


@pytest.mark.slow
@pytest.mark.parametrize("pb,solver", DEFAULT_CASES,
                         ids=[f"{pb.name}-{s.__name__}" for pb, s in DEFAULT_CASES])
def test_default_outputs(pb, solver):
    # the default settings (V+A: adaptive grid of 2500); measured on seeds 3 and 5 (76 runs):
    # all verified; before session 7 the worst misses were s5_15 (+22 % / +30 %)
    b = _bounds(pb)
    r = solver(pb.path, b)
    assert r.ok and verify(r.trajectory, b).feasible, (pb.name, r.message)
    ref = _reference(pb)
    assert ref * (1 - 1e-6) <= r.T <= ref * (1 + 1e-3), (pb.name, r.T / ref - 1)


@pytest.mark.slow
def test_toppra_default_repair_converges_on_a_7dof_hermite():
    # blind set random_problems(8, 30): with 6 re-solves (the old default) toppra's default
    # was FAILED here (still 0.153 % over a bound); MAX_REPAIRS = 16 converged (+1.1e-4,
    # all 16 used, 5.4 s).  With velocity cutting planes for overshoots above CUT_OVER
    # (session 9) it converges in 3 (+1.03e-4, 2.0 s)
    pb = next(p for p in random_problems(8, 30) if p.name == "s8_26_hermite_dof7")
    b = _bounds(pb)
    r = toppra_min_time(pb.path, b)
    assert r.ok and verify(r.trajectory, b).feasible, r.message
    assert r.details["repair_iterations"] <= 6
    ref = _reference(pb)
    assert ref * (1 - 1e-6) <= r.T <= ref * (1 + 1e-3), r.T / ref - 1


@pytest.mark.slow
@pytest.mark.parametrize("seed,name", [(7, "s7_15_straight_dof2"), (7, "s7_29_straight_dof3"),
                                       (8, "s8_1_straight_dof6"), (8, "s8_10_straight_dof3"),
                                       (8, "s8_13_straight_dof3"),
                                       (8, "s8_16_straight_dof1")])
def test_casadi_default_on_a_straight_path_verified(seed, name):
    pb = next(p for p in random_problems(seed, 30) if p.name == name)
    b = _bounds(pb)
    r = fixed_path_min_time(pb.path, b)
    # found blind on random_problems(7, 30) and (8, 30): the accel/decel switch node at T/2
    # lies 1e-11 .. 4e-11 s from a sample of verify's consistency check, where position
    # rounding read as a velocity mismatch of 5.8e-6 .. 0.27 % before verify's rounding
    # allowance (ROUNDING_EPS)
    assert r.ok and abs(r.T / pb.exact - 1) < 1e-6            # the time is right
    assert verify(r.trajectory, b).feasible


@pytest.mark.slow
def test_toppra_default_on_a_hermite_path_with_a_bound_ratio():
    # blind set random_problems(7, 30) s7_28 (bounds 1e3 apart): the default was INFEASIBLE
    # (strict xfail until session 7): toppra's seidel LP walked along a row of norm 5e-4
    # (joint 2's q' ~ 0 near u = 0.967) past its internal bound 1e10 and returned NaN
    # ("not controllable") on the coarse grid of 253 and the Chebyshev grid of 2500;
    # with unit-normal rows (toppra_adapter.unit_rows): +5.7e-5, verified
    pb = next(p for p in random_problems(7, 30) if p.name == "s7_28_hermite_dof2")
    b = _bounds(pb)
    r = toppra_min_time(pb.path, b)
    assert r.ok and r.details["grid"] == "adaptive", r.message
    assert "fallback" not in r.details and verify(r.trajectory, b).feasible
    ref = _reference(pb)
    assert ref * (1 - 1e-6) <= r.T <= ref * (1 + 1e-3), r.T / ref - 1
    c = toppra_min_time(pb.path, b, n=2500, grid="chebyshev")
    assert c.ok and verify(c.trajectory, b).feasible, c.message


def test_toppra_unit_rows_same_feasible_set():
    from planning.solvers.toppra_adapter import unit_rows
    rng = np.random.default_rng(0)
    a = rng.normal(size=(50, 4)) * 10.0 ** rng.uniform(-12, 3, (50, 4))
    b = rng.normal(size=(50, 4)) * 10.0 ** rng.uniform(-12, 3, (50, 4))
    A, B, c, F, h, _, _ = unit_rows(a, b)
    assert np.allclose(F, np.eye(8)) and not np.any(h)
    nrm = np.hypot(A, B)
    assert np.all((np.abs(nrm - 1) < 1e-12) | ((nrm == 0) & (c == -1)))
    u = rng.uniform(-1e3, 1e3, (2000, 1, 1))
    x = rng.uniform(0, 1e3, (2000, 1, 1))
    old = np.abs(a * u + b * x) <= 1.0                          # |a u + b x| <= 1
    R = A * u + B * x + c
    new = (R[..., :4] <= 0) & (R[..., 4:] <= 0)
    assert 0 < np.mean(old) < 1 and np.array_equal(old, new)
    # a dropped row cannot bind within toppra's variable bounds (|u|, x <= 1e8)
    gone = nrm[:, :4] == 0
    assert np.any(gone) and np.all(np.hypot(a, b)[gone] * np.sqrt(2) * 1e8 < 1.0)


def test_toppra_failed_solve_is_failed_never_infeasible(monkeypatch):
    import planning.solvers.toppra_adapter as ta
    b = JointBounds((2.0, 3.0), (10.0, 10.0))
    real, calls = ta._solve_once, []

    def fails_once(*args, **kwargs):              # the adaptive grid's main solve fails
        calls.append(1)
        return (None, "FailUncontrollable") if len(calls) == 2 else real(*args, **kwargs)

    monkeypatch.setattr(ta, "_solve_once", fails_once)
    r = toppra_min_time(EXAM, b)
    assert r.ok and r.details["grid"] == "chebyshev" and "fallback" in r.details
    assert verify(r.trajectory, b).feasible and abs(r.T / T_EXAM - 1) < 1e-3
    monkeypatch.setattr(ta, "_solve_once", lambda *a, **k: (None, "FailUncontrollable"))
    r = toppra_min_time(EXAM, b)
    assert r.status is Status.FAILED and r.T is None and "always feasible" in r.message


#: q' = (s - .3)^2 (s - .7): a monotone stop at .3 (quartic q: degree > m + 1) and a
#: reversal at .7; V = A = 1; exact T = 2 (sqrt(0.007755) + sqrt(0.016422)) = 0.43248
#: (bang-bang in q on the two monotone stretches; phase_plane agrees)
BOTH = PolynomialPath(np.array([[0.0], [-0.063], [0.255], [-1.3 / 3], [0.25]]))


@pytest.mark.parametrize("solver,n", [("casadi", None), ("casadi", 200), ("toppra", None)])
def test_repaired_output_is_verified_or_failed(solver, n):
    # the repaired output passes verify() or is FAILED with T None and verify's reasons:
    # on this path casadi's repair sampled the singular window map and reported OPTIMAL
    # with the acceleration 539 % (n=200: 3.9e3 %) over its bound before session 7 (FAILED
    # in session 7, verified since session 8: the window map along the stop's direction)
    b = JointBounds((1.0,), (1.0,))
    r = (fixed_path_min_time if solver == "casadi" else toppra_min_time)(BOTH, b, n=n)
    if r.ok:
        assert verify(r.trajectory, b).feasible, r.message
    else:
        assert r.status is Status.FAILED and r.T is None
        assert r.message.startswith("output rejected by verify()"), r.message
        assert not verify(r.details["unverified"], b).feasible


@pytest.mark.parametrize("solver", ["casadi", "toppra"])
def test_monotone_stop_and_reversal_verified_and_accurate(solver):
    # strict xfails until session 8: with the plain power map of the stop window
    # (d2q/dsigma2 ~ |tau|^-2 at the stop: degree 4 > m + 1) casadi's default was FAILED
    # (539 % over the acceleration bound between its nodes, rejected by verify()) and
    # toppra's default T = 0.50028, +15.7 %; with the window map along the stop's
    # direction (planning.solvers._common): casadi +3.4e-4, toppra +7.3e-4, both verified
    from planning.references.phase_plane import phase_plane
    b = JointBounds((1.0,), (1.0,))
    exact = 2 * (math.sqrt(float(-BOTH(np.array([0.7]))[0, 0]))
                 + math.sqrt(float(BOTH(np.array([1.0]))[0, 0] - BOTH(np.array([0.7]))[0, 0])))
    assert abs(phase_plane(BOTH, b).T / exact - 1) < 1e-9
    r = (fixed_path_min_time if solver == "casadi" else toppra_min_time)(BOTH, b)
    assert r.ok and verify(r.trajectory, b).feasible, r.message
    assert exact * (1 - 1e-6) <= r.T <= exact * (1 + 2e-3), r.T / exact - 1


def test_stop_window_map_bounded_along_its_direction():
    # the window map of BOTH's monotone stop (quartic q): d2q/dsigma2 bounded (was
    # ~|tau|^-2), derivatives consistent with the positions, the map invertible; on a cubic
    # it is the power map sigma - sigma* = alpha sign(tau) |tau|^3
    from planning.solvers._common import solver_path
    S = solver_path(BOTH)
    (sc, win), = S._win
    assert not win.power and S.stops[0].s == pytest.approx(0.3)
    us = sc / S.length
    u = us + np.concatenate([-np.logspace(-12, -1.5, 200), np.logspace(-12, -1.5, 200)])
    assert np.max(np.abs(S(u, 2))) < 2.0                       # bounded at the stop
    v = np.random.default_rng(0).uniform(0.0, 1.0, 4000)
    bp = np.array(S.breakpoints)
    v = v[np.min(np.abs(v[:, None] - bp[None]), axis=1) > 1e-5]
    e = 1e-7
    for k in (1, 2):
        fd = (S(v + e, k - 1) - S(v - e, k - 1)) / (2 * e)
        assert np.max(np.abs(fd - S(v, k))) < 1e-5 * np.max(np.abs(S(v, k)))
    s = S.s_of_u(v)
    assert np.max(np.abs(np.array([S.u_of_s(x) for x in s]) - v)) < 1e-13
    assert np.max(np.abs(S(v)[:, 0] - BOTH(s)[:, 0])) < 1e-14
    (_, cub), = solver_path(MONO)._win
    assert cub.power


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="blind set random_problems(10, 30) s10_6 (2-DoF C^1 "
                   "Hermite, no stop point, loose bounds ~1e3): the default is +3.06e-3 "
                   "(toppra; +4.55e-3 before the midpoint bulge of the adaptive "
                   "indicator) / +5.13e-3 (casadi) over the exact time, n=400 toppra +3.35 % "
                   "(over TOL): first order in h with a large constant, not a repair "
                   "defect (toppra raw +4.54e-3 before the bulge)")
def test_toppra_default_on_a_stiff_hermite_without_stops():
    # measured in session 8 (before the adaptive indicator counted the bulge, which took the
    # default to +3.06e-3): the time is lost on the decel arc [0.677, 0.7265] before the
    # knot at s = 0.7268 (q'' jumps from -366 to +15 with |q'| ~ 2 on joint 0): the
    # acceleration band there is narrow and forced positive (a in [988, 1652] at s =
    # 0.7264), the exact b = sdot^2 is strongly curved, and the default grid's b is up to
    # 17 % low at s = 0.7197 (loss 2.7e-3 in [0.70, 0.725] alone).  What was tried
    # (toppra default grid, T / exact - 1): 16x the nodes on [0.70, 0.7268] +1.6e-3;
    # bisection to h |q''/q'| <= 0.05 (6007 nodes) +1.6e-3; intervals split by a measured
    # per-interval loss (a coarse solve against its bisection) +1.6e-3, and the optimal
    # allocation of that model +1.36e-3 at 2379 nodes, +6.3e-4 at 4995 (first order); the
    # arc-length map +2.25e-3 (casadi +1.6e-3), but chosen by trial on paths without stops
    # it made the 7-DoF Hermites s5_6 / s5_22 +7.0e-4 -> +4.9e-3 / +1.4e-3 -> +5.5e-3
    _default_within_1e3(10, "s10_6_hermite_dof2", toppra_min_time)


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="blind set random_problems(11, 30) s11_29 (6-DoF C^1 "
                   "Hermite, shifted range, no stop point): toppra's default +1.12e-3 "
                   "(+1.86e-3 before the midpoint bulge of the adaptive indicator; the "
                   "Chebyshev grid of 2500 +9.6e-4), casadi's +1.70e-3 over the exact time "
                   "(the oracle agrees to 2.4e-7): first order in h before the knots where "
                   "q'' jumps, as s10_6; verified")
def test_toppra_default_on_a_6dof_hermite_blind():
    _default_within_1e3(11, "s11_29_hermite_dof6", toppra_min_time)


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="blind set random_problems(11, 30), casadi's default "
                   "(V+A, adaptive grid of 2500): s11_22 (7-DoF C^1 Hermite, one joint "
                   "without a velocity bound, a constant joint) +1.31e-3 (toppra +6.9e-4) and "
                   "s11_29 (6-DoF C^1 Hermite) +1.70e-3 over the exact time (the oracle "
                   "agrees to 2.1e-6 / 2.4e-7), both verified: "
                   "the repaired constant-u'' profile is first order in h where q'' jumps "
                   "at knots (as s10_6); 20 s of CPU each")
@pytest.mark.parametrize("name", ["s11_22_hermite_dof7", "s11_29_hermite_dof6"])
def test_casadi_default_on_hermites_blind(name):
    _default_within_1e3(11, name, fixed_path_min_time)


@pytest.mark.slow
def test_phase_plane_reference_on_a_7dof_hermite_blind():
    from planning.references.phase_plane import phase_plane
    # blind set random_problems(12, 30) s12_23 (7-DoF C^1 Hermite): phase_plane raised
    # SolverFailedError (strict xfail until s8-pp): its self-check rejected arc 30
    # (velocity joint 0), joint 4's acceleration 1.3e-7 over its bound at s = 0.47709: the
    # acceleration event located 6.6e-11 late (in x) and its polish's secant, converged
    # after one step, walked on by ulps to 1.4e-12 (accel_events: the best iterate is kept)
    pb = next(p for p in random_problems(12, 30) if p.name == "s12_23_hermite_dof7")
    b = _bounds(pb)
    T = phase_plane(pb.path, b).T
    assert abs(T / _reference(pb) - 1) < 1e-5


@pytest.mark.parametrize("seed,idx,n,tol", [(144, 24, None, 5e-3), (143, 10, None, 1e-2),
                                            (141, 7, 1000, 1e-3), (146, 14, 1000, 1e-3)])
def test_toppra_velocity_only_repair_cuts_the_spikes(seed, idx, n, tol):
    # blind set random_problems(141..146, 30), velocity bounds only.  Where a joint with a
    # bound 1e3 below the others' has q' ~ 0 at a node, the velocity limit spikes there and
    # the raw profile is up to 24 times over between the nodes (s144_24).  Tightening both
    # nodes by the squared ratio cost 4.1 % (s144_24) and 2.1 % (s143_10) at the default
    # (over TOL), and at n = 1000 the repair did not converge in 16 re-solves (s141_7,
    # s146_14: FAILED).  A cutting plane at the interval's worst point (CUT_OVER): +3.4e-3,
    # +7.1e-3, +6.3e-5, +6.0e-4
    from planning.references.velocity import min_time_velocity
    pb = list(random_problems(seed, idx + 1))[idx]
    assert pb.A is None
    b = _bounds(pb)
    r = toppra_min_time(pb.path, b) if n is None else toppra_min_time(pb.path, b, n=n)
    assert r.ok and verify(r.trajectory, b).feasible, (pb.name, r.message)
    ref = min_time_velocity(pb.path, b.v).T
    assert ref <= r.T <= ref * (1 + tol), (pb.name, r.T / ref - 1)
