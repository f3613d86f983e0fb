r"""The method table of the comparison: each entry names its rows and says how to run them.

A method function takes the :class:`Context` (the problem, its bounds and exact
references) and yields :class:`Entry` objects, one per row of ``compare.json``;
:mod:`studies.compare.run` verifies each entry and turns it into a row.  The
table's order is the row order.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from kinematics.robots import planar_2r
from planning.bounds import JointBounds
from planning.grids import gridpoints
from planning.references.bang_bang import bang_bang_bound
from planning.references.jerk import DEFAULT_N, jerk_convergence, va_warm_start
from planning.references.jerk import fixed_path_jerk as fixed_path_jerk_solve
from planning.references.phase_plane import phase_plane
from planning.references.uniform_scaling import min_uniform_time, scale_to_bounds
from planning.references.velocity import min_time_velocity
from planning.results import MinTimeResult
from planning.solvers.casadi_fixed_path import fixed_path_min_time
from planning.solvers.casadi_free_path import Cone, free_path_min_time
from planning.solvers.ruckig_adapter import ruckig_joint_space, ruckig_path_timing
from planning.solvers.toppra_adapter import toppra_min_time
from planning.timing import LAWS, cubic_law
from planning.trajectory import PathTrajectory
from planning.verify import verify
from studies.exam.scaling import exam_uniform_scaling_time
from studies.exam.tangent import TangentProblem
from studies.io import timed

DEFAULT_CONE = (20.0, 0.10)            # half-angle [deg], fraction of the motion
CONE_SETTINGS = ((30.0, 0.10), (10.0, 0.10), (20.0, 0.05), (20.0, 0.20))
EXAM_PATH = "exam cubic (tangents)"
FREE = "free (joint-space NLP)"
P_V, P_VA = "fixed-path V", "fixed-path V+A"
P_FREE, P_VAJ = "free path V+A (lower bound)", "V+A+J (lower bound: fixed-path V+A)"
P_JERK = "fixed-path V+A+J (converged estimate)"


#: Grids of the converged estimate: Richardson on the grids refined around the V+A
#: switches (``refine`` = :data:`JERK_CONVERGENCE_REFINE`), N = 100, 200, 400 (15 s CPU,
#: 31 + 46 + 43 IPOPT iterations): 1.7405247 s on the exam path, fitted order 2.02; a
#: second route, the uniform grids N = 200, 400, 800 (35 s CPU, order 1.84), gives
#: 1.7405222, 1.4e-6 apart.  The refined triple 50, 100, 200 (9 s CPU, order 1.51, not
#: yet asymptotic) is 6.9e-5 low: 1.7404050.  Before session 8 the refined 100/200/400
#: triple cost 77 s CPU and the 50/100/200 one was used (30 s).
JERK_CONVERGENCE_NS = (100, 200, 400)
#: Mesh refinement of the convergence grids (``refine`` of ``fixed_path_jerk``).
JERK_CONVERGENCE_REFINE = 1.0


@dataclass
class Context:
    r"""The problem every method solves, its bounds, boundary conditions and references."""

    prob: TangentProblem
    V: JointBounds
    VA: JointBounds
    VAJ: JointBounds
    repeats: int = 5
    cones: tuple = CONE_SETTINGS
    refs: dict = field(default_factory=dict)
    T_vel: object = None
    pp: object = None
    t_pp: float = 0.0
    jerk: object = None
    jerk_ns: tuple = JERK_CONVERGENCE_NS

    def __post_init__(self):
        path = self.prob.path
        self.bc = self.prob.boundary_conditions()
        self.bc_cone = self.prob.boundary_conditions(direction_tol_deg=DEFAULT_CONE[0])
        table = planar_2r(self.prob.l1, self.prob.l2)
        self.fk_sym = lambda q: table.fk_symbolic(q)[0][:2, 3]
        self.T_vel = min_time_velocity(path, self.V.v)
        self.pp, self.t_pp = timed(lambda: phase_plane(path, self.VA), max(1, self.repeats // 2))
        self.refs = {P_V: self.T_vel.T, P_VA: self.pp.T,
                     P_FREE: bang_bang_bound(self.prob.q_A, self.prob.q_B, self.VA),
                     P_VAJ: self.pp.T}


@dataclass
class Entry:
    r"""One row to be: a result (a :class:`MinTimeResult` or a bare time) and its problem."""

    method: str
    path_kind: str
    timing_kind: str
    result: object
    problem: str
    bounds: JointBounds
    bcs: object = None          # None: the problem's boundary conditions
    note: str = ""
    solve_time: float | None = None
    traj: object = None         # the trajectory to verify (default: result.trajectory)
    profile: tuple | None = None  # (s, sdot) for the phase-plane figure


@dataclass(frozen=True)
class Method:
    names: tuple                # the rows' method names (patterns in brackets)
    run: object                 # Context -> iterable of Entry


def _law_profile(law, T):
    tau = np.linspace(0, 1, 801)
    return law(tau), law(tau, 1) / T


def _toppra_profile(r):
    return (r.details["gridpoints"], r.details["sdot"]) if "sdot" in r.details else None


def scaled_to_bounds(result: MinTimeResult, bounds: JointBounds, report) -> MinTimeResult:
    r"""The result's trajectory uniformly slowed down until the verifier passes."""
    sc, k = scale_to_bounds(result.trajectory, report)
    return MinTimeResult(result.method + "-scaled", result.status, sc.duration, sc,
                         result.solve_time_s, result.iterations,
                         result.message + f"; uniformly time-scaled by {k:.6f} to pass the "
                         "verifier", {**result.details, "scale": k})


def exam_uniform_scaling(c: Context):
    law, path = cubic_law(), c.prob.path
    Ts, t = timed(lambda: exam_uniform_scaling_time(path, law, c.V.v), c.repeats)
    yield Entry("exam-uniform-scaling", EXAM_PATH, "cubic law, eq. (23) T*", Ts, P_V, c.V,
                solve_time=t, traj=PathTrajectory(path, law, Ts),
                profile=_law_profile(law, Ts))


def uniform_scaling(c: Context):
    path = c.prob.path
    for name in ("cubic", "quintic", "trapezoidal"):
        lw = LAWS[name]()
        r, t = timed(lambda lw=lw: min_uniform_time(path, lw, c.V), c.repeats)
        yield Entry(f"uniform-scaling-{name}", EXAM_PATH,
                    f"{lw.name} law, exact minimum uniform T", r.T, P_V, c.V, solve_time=t,
                    traj=PathTrajectory(path, lw, r.T), profile=_law_profile(lw, r.T))


def velocity_closed_form(c: Context):
    _, t = timed(lambda: min_time_velocity(c.prob.path, c.V.v), c.repeats)
    yield Entry("fixed-path-velocity-closed-form", EXAM_PATH, "sdot = velocity limit curve",
                c.T_vel.T, P_V, c.V, solve_time=t,
                note="infimum: needs velocity jumps at the rest-to-rest ends (no trajectory)")


def phase_plane_reference(c: Context):
    s_fine = gridpoints(2000, "chebyshev")
    yield Entry("fixed-path-phase-plane", EXAM_PATH, "phase-plane optimum", c.pp.T, P_VA,
                c.VA, solve_time=c.t_pp, traj=c.pp.trajectory(),
                note="reference: exact phase plane (closed-form arcs, exact s(t))",
                profile=(s_fine, c.pp.profile(s_fine)))


def _raw_entry(r: MinTimeResult, entry: Entry):
    r"""The unrepaired output of a repaired method as its own ``-raw`` row."""
    raw = (r.details or {}).get("raw")
    if raw is None:
        return None
    return Entry(raw.method if raw.method.endswith("-raw") else r.method + "-raw",
                 entry.path_kind, entry.timing_kind + ", unrepaired", raw, entry.problem,
                 entry.bounds, solve_time=entry.solve_time,
                 note="raw solver output before the repair between grid points",
                 profile=entry.profile)


def toppra(c: Context):
    path = c.prob.path
    for b, key in ((c.V, P_V), (c.VA, P_VA)):
        r, t = timed(lambda b=b: toppra_min_time(path, b), c.repeats)
        note = "rest-to-rest with velocity-only bounds: sdot jumps over the first interval" \
            if b is c.V else "repaired between gridpoints (bounds tightened locally)"
        e = Entry(r.method, EXAM_PATH, "TOPP-RA", r, key, b, solve_time=t, note=note,
                  profile=(r.trajectory and _toppra_profile(r)))
        yield e
        raw = _raw_entry(r, e)
        if raw is not None:
            yield raw
        if r.ok:
            rep = verify(r.trajectory, b, c.bc)
            if not rep.feasible:
                sc = scaled_to_bounds(r, b, rep)
                yield Entry(sc.method, EXAM_PATH, "TOPP-RA, time-scaled", sc, key, b,
                            solve_time=t, note="toppra output slowed down to pass the verifier")


def toppra_richardson(c: Context):
    r, t = timed(lambda: toppra_min_time(c.prob.path, c.VA, n=800, extrapolate=True),
                 c.repeats)
    if r.ok and "T_extrapolated" in r.details:
        yield Entry("toppra-vel-acc-richardson", EXAM_PATH, "TOPP-RA, 800 and 400 "
                    "intervals, Richardson", r.details["T_extrapolated"], P_VA, c.VA,
                    solve_time=t, note="an estimate of the optimum from two toppra solves "
                                       "(2 T_800 - T_400): a number, not a trajectory")


def casadi_fixed_path(c: Context):
    path = c.prob.path
    for b, key in ((c.V, P_V), (c.VA, P_VA)):
        r, t = timed(lambda b=b: fixed_path_min_time(path, b), c.repeats)
        e = Entry(r.method, EXAM_PATH, "Verscheure NLP (IPOPT)", r, key, b, solve_time=t,
                  profile=(r.trajectory.s, r.trajectory.sdot) if r.ok else None,
                  note="acceleration at interval midpoints, repaired between nodes"
                  if b is c.VA else "repaired between nodes")
        yield e
        raw = _raw_entry(r, e)
        if raw is not None:
            yield raw
    # the conservative variant at its former setting (400 Chebyshev intervals)
    r, t = timed(lambda: fixed_path_min_time(path, c.VA, acc_at="ends", n=400,
                                             grid="chebyshev"), c.repeats)
    r = MinTimeResult(r.method + "-ends", r.status, r.T, r.trajectory, r.solve_time_s,
                      r.iterations, r.message, r.details)
    yield Entry(r.method, EXAM_PATH, "Verscheure NLP (IPOPT)", r, P_VA, c.VA, solve_time=t,
                note="acceleration constraints at both interval ends from the start",
                profile=(r.trajectory.s, r.trajectory.sdot) if r.ok else None)


def _free(c: Context, init, ang, frac, bounds=None, warm=None):
    p = c.prob
    return free_path_min_time(p.q_A, p.q_B, c.VA if bounds is None else bounds,
                              fk=c.fk_sym, departure=Cone(p.dp_A, ang, frac),
                              arrival=Cone(p.dp_B, ang, frac), initial=init, warm=warm)


def casadi_free_path(c: Context):
    p = c.prob
    init = PathTrajectory(p.path, cubic_law(), min_uniform_time(p.path, cubic_law(), c.VA).T)
    r0, t = timed(lambda: _free(c, init, *DEFAULT_CONE), max(1, c.repeats // 2))
    yield Entry("casadi-free-path", FREE,
                f"multiple shooting, cone {DEFAULT_CONE[0]:g} deg over "
                f"{100 * DEFAULT_CONE[1]:g} %", r0, P_FREE, c.VA, bcs=c.bc_cone, solve_time=t,
                note="tangents enforced as cones over a finite arc; direction tolerance = "
                     "cone half-angle")
    for ang, frac in c.cones:                      # warm-started from the default cone
        r, t = timed(lambda a=ang, f=frac: _free(c, init, a, f, warm=r0), 1)
        yield Entry(f"casadi-free-path[{ang:g}deg,{100 * frac:g}%]", FREE,
                    "multiple shooting (warm start)", r, P_FREE, c.VA,
                    bcs=c.prob.boundary_conditions(direction_tol_deg=ang), solve_time=t)
    rj, t = timed(lambda: _free(c, init, *DEFAULT_CONE, bounds=c.VAJ), 1)
    yield Entry("casadi-free-path-jerk", FREE, "multiple shooting, jerk bounds", rj, P_VAJ,
                c.VAJ, bcs=c.bc_cone, solve_time=t,
                note="velocity bounded at nodes and interval midpoints")


def jerk_default(c: Context):
    r"""The ``fixed-path-jerk`` solve at the default grid, computed once per context
    (the ``fixed-path-jerk`` row and the piecewise ruckig row's states)."""
    if c.jerk is None:
        warm = va_warm_start(c.prob.path, c.VAJ)
        c.jerk = (warm, fixed_path_jerk_solve(c.prob.path, c.VAJ, warm=warm))
    return c.jerk


def piecewise_note(r, ref) -> str:
    r"""The note of a ``ruckig-path-piecewise`` row: which candidate won, against what."""
    d = r.details or {}
    pw = d.get("piecewise") or {}
    if r.T is None:
        return f"failed: {r.message}"
    if d.get("candidate") != "piecewise" or ref is None or ref.T is None:
        return f"fell back to the one-profile candidate ({pw.get('note', 'not certified')})"
    return (f"piecewise ruckig profiles on {pw.get('segments')} segments between the "
            f"fixed-path-jerk states slowed by {pw.get('slowdown'):.4g}, certified by "
            f"interval enclosures; {r.T / ref.T:.3f}x the fixed-path-jerk T "
            f"{ref.T:.6g} s; solve time excludes the reference's")


def ruckig(c: Context):
    p = c.prob
    r, t = timed(lambda: ruckig_path_timing(p.path, c.VAJ), c.repeats)
    yield Entry("ruckig-path", EXAM_PATH, "ruckig jerk-limited s(t)", r, P_VAJ, c.VAJ,
                solve_time=t,
                note="path limits derived from the joint bounds (provably feasible, "
                     "conservative)")
    ref = jerk_default(c)[1]
    r, t = timed(lambda: ruckig_path_timing(p.path, c.VAJ, reference=ref), 1)
    yield Entry("ruckig-path-piecewise", EXAM_PATH, "ruckig s(t) between states of "
                "fixed-path-jerk", r, P_VAJ, c.VAJ, solve_time=t,
                note=piecewise_note(r, ref))
    r, t = timed(lambda: ruckig_joint_space(p.q_A, p.q_B, c.VAJ), c.repeats)
    yield Entry("ruckig-joint-space", "STRAIGHT joint path (ignores tangents)",
                "ruckig, phase synchronisation", r, P_VAJ, c.VAJ, solve_time=t,
                note="straight joint path: ignores the Cartesian tangents")




def fixed_path_jerk(c: Context):
    r"""The jerk-limited optimum along the exam path at the default grid; its note
    gives the converged estimate (Richardson on the grids
    :data:`JERK_CONVERGENCE_NS`, the row's reference) and the gap to it."""
    p = c.prob
    warm, r = jerk_default(c)
    conv = jerk_convergence(p.path, c.VAJ, ns=c.jerk_ns, warm=warm,
                            refine=JERK_CONVERGENCE_REFINE)
    est = conv.T_extrapolated
    key = P_VAJ
    if est is not None:                      # the row's reference: the converged estimate
        key = P_JERK
        c.refs[P_JERK] = float(est)
    gap = "" if est is None or r.T is None else f", gap {100 * (r.T / est - 1):.3f} %"
    yield Entry("fixed-path-jerk", EXAM_PATH, f"IPOPT direct transcription, N={DEFAULT_N}",
                r, key, c.VAJ, solve_time=r.solve_time_s,
                note=f"converged estimate {est:.6g} s (Richardson on refined grids N = "
                     f"{conv.ns}, fitted order {conv.order:.2f}, error estimate "
                     f"{conv.error_estimate:.1g}){gap}; V+A lower bound {c.pp.T:.6g} s"
                     if est is not None else
                     "no converged estimate (the N-sequence did not converge)")


def bang_bang(c: Context):
    yield Entry("bang-bang-bound", "none (per-joint bound)", "bang-coast-bang per joint",
                c.refs[P_FREE], P_FREE, c.VA, solve_time=None,
                note="lower bound of any rest-to-rest motion; ignores tangents "
                     "(no trajectory)")


METHODS = (
    Method(("exam-uniform-scaling",), exam_uniform_scaling),
    Method(("uniform-scaling-cubic", "uniform-scaling-quintic",
            "uniform-scaling-trapezoidal"), uniform_scaling),
    Method(("fixed-path-velocity-closed-form",), velocity_closed_form),
    Method(("fixed-path-phase-plane",), phase_plane_reference),
    Method(("toppra-velocity", "toppra-vel-acc", "[...-raw]", "[...-scaled]"), toppra),
    Method(("toppra-vel-acc-richardson",), toppra_richardson),
    Method(("casadi-fixed-path-velocity", "casadi-fixed-path-vel-acc", "[...-raw]",
            "casadi-fixed-path-vel-acc-ends"), casadi_fixed_path),
    Method(("casadi-free-path", "casadi-free-path[ANGLEdeg,FRACTION%]",
            "casadi-free-path-jerk"), casadi_free_path),
    Method(("ruckig-path", "ruckig-joint-space"), ruckig),
    Method(("fixed-path-jerk",), fixed_path_jerk),
    Method(("bang-bang-bound",), bang_bang),
)
