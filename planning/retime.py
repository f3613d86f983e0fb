r"""One call for every fixed-path method: ``retime(path, bounds, method=...)``.

Each method is one adapter function in :data:`METHODS` returning a
:class:`~planning.results.MinTimeResult`; adding a method means adding its
adapter module and one line here.  Solvers are imported when their method is
called, never before.
"""

from __future__ import annotations

import importlib
import math
import time

from .bounds import JointBounds
from .errors import InvalidInputError, PlanningError, SolverFailedError
from .paths import as_path
from .results import MinTimeResult, Status

#: method name -> (module, function) of its adapter.
METHODS = {
    "reference": ("planning.retime", "reference_min_time"),
    "toppra": ("planning.solvers.toppra_adapter", "toppra_min_time"),
    "casadi": ("planning.solvers.casadi_fixed_path", "fixed_path_min_time"),
    "ruckig": ("planning.solvers.ruckig_adapter", "ruckig_path_timing"),
    "uniform-cubic": ("planning.retime", "uniform_cubic"),
    "uniform-quintic": ("planning.retime", "uniform_quintic"),
    "uniform-trapezoidal": ("planning.retime", "uniform_trapezoidal"),
}


def retime(path, bounds: JointBounds, method: str = "reference", **options) -> MinTimeResult:
    r"""Minimum-time rest-to-rest motion along a fixed path by the chosen method.

    Parameters
    ----------
    path : Path
        A :class:`~planning.paths.PolynomialPath`, :class:`~planning.paths.PiecewisePolynomialPath`
        or any toppra-style path (``path(s, order)``, ``dof``, an interval), for
        the methods that work from samples.
    bounds : JointBounds
        Joint velocity bounds, optional acceleration and jerk bounds, one per joint.
    method : str
        ``"reference"`` (the toolkit's exact or most accurate method for the
        bounds given: velocity closed form, phase plane, jerk-limited optimum),
        ``"toppra"``, ``"casadi"``, ``"ruckig"``, ``"uniform-cubic"``,
        ``"uniform-quintic"`` or ``"uniform-trapezoidal"``.
    **options
        Passed to the method's adapter (e.g. ``n=`` grid size).

    Returns
    -------
    MinTimeResult
        Its ``trajectory`` has ``sample(n)``; judge it with :func:`planning.verify`.

    Raises
    ------
    InvalidInputError
        An unknown method (the message lists the valid ones), bounds that are not
        a :class:`JointBounds` or have another joint count than the path.
    """
    if method not in METHODS:
        raise InvalidInputError(f"method: unknown method {method!r}; valid methods: "
                                + ", ".join(METHODS))
    if not isinstance(bounds, JointBounds):
        raise InvalidInputError(f"bounds: expected JointBounds, got {type(bounds).__name__}")
    path = as_path(path)
    bounds.check_dof(path.dof)
    module, name = METHODS[method]
    return getattr(importlib.import_module(module), name)(path, bounds, **options)


def reference_min_time(path, bounds: JointBounds, **options) -> MinTimeResult:
    r"""The toolkit's reference for the bounds given.

    Velocity bounds only: the closed-form infimum (no trajectory: it needs
    velocity jumps at the rest-to-rest ends).  Velocity and acceleration: the
    exact phase-plane optimum.  With jerk bounds: the jerk-limited optimum
    along the path.
    """
    t0 = time.perf_counter()
    if bounds.has_jerk:
        from .references.jerk import fixed_path_jerk  # noqa: PLC0415 - heavy, optional

        return fixed_path_jerk(path, bounds, **options)
    if not bounds.has_acceleration:
        from .references.velocity import min_time_velocity

        r = min_time_velocity(path, bounds)
        return MinTimeResult("reference-velocity-closed-form", Status.OPTIMAL, r.T, None,
                             time.perf_counter() - t0, None, r.message,
                             {"breakpoints": r.breakpoints, "infimum": True})
    from .references.phase_plane import phase_plane

    if not all(math.isfinite(a) for a in bounds.a):
        # some joints without an acceleration bound: a bad request here, as it always was
        # (phase_plane itself reports it as InfeasibleBoundsError)
        raise InvalidInputError("bounds: the phase-plane reference needs finite acceleration "
                                "bounds for every joint; use min_time_velocity otherwise")
    try:
        r = phase_plane(path, bounds, **options)
    except SolverFailedError as exc:      # the passes' own failure: not an infeasibility
        return MinTimeResult("reference-phase-plane", Status.FAILED, None, None,
                             time.perf_counter() - t0, None, str(exc))
    except PlanningError as exc:
        return MinTimeResult("reference-phase-plane", Status.INFEASIBLE, None, None,
                             time.perf_counter() - t0, None, str(exc))
    return MinTimeResult("reference-phase-plane", Status.OPTIMAL, r.T, r.trajectory(),
                         time.perf_counter() - t0, None, r.message,
                         {"switching_points": r.switching_points})


def _uniform(law_name: str, path, bounds: JointBounds, **law_options) -> MinTimeResult:
    from .references.uniform_scaling import min_uniform_time
    from .timing import LAWS
    from .trajectory import PathTrajectory

    t0 = time.perf_counter()
    law = LAWS[law_name](**law_options)
    r = min_uniform_time(path, law, bounds)
    traj = PathTrajectory(path, law, r.T)
    return MinTimeResult(f"uniform-{law_name}", Status.OPTIMAL, float(r.T), traj,
                         time.perf_counter() - t0, None,
                         f"{law.name} law; binding: joint {r.binding_joint} "
                         f"{r.binding_kind}", {"per_order": r.per_order})


def uniform_cubic(path, bounds: JointBounds) -> MinTimeResult:
    r"""Exact minimum time of the path with the cubic timing law."""
    return _uniform("cubic", path, bounds)


def uniform_quintic(path, bounds: JointBounds) -> MinTimeResult:
    r"""Exact minimum time of the path with the quintic timing law."""
    return _uniform("quintic", path, bounds)


def uniform_trapezoidal(path, bounds: JointBounds, accel_fraction: float = 1 / 3):
    r"""Exact minimum time of the path with the trapezoidal-speed timing law."""
    return _uniform("trapezoidal", path, bounds, accel_fraction=accel_fraction)
