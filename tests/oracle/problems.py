"""Seeded random TOPP problems (shared test fixture). Nothing here is tuned to make a solver pass.

    for pb in random_problems(seed, n): pb.name, pb.path, pb.V, pb.A (None = velocity only),
                                        pb.kinds, pb.exact (closed form or None), pb.seed
    reference_time(pb)   # cached oracle value (keyed by name + seed + tol)

The first ``len(SHAPES)`` problems of every seed cycle through the shapes, then shapes and
all modifiers are drawn at random.  ``KINDS`` documents every tag (a problem carries
exactly one shape tag and any number of modifiers).

Closed forms (``pb.exact``): the straight-in-joint-space shapes ``straight``,
``stop_reversal`` and ``stop_monotone``, with ``line_time`` on effective bounds.  At a
monotone stop point the motion passes through (the joint-space path keeps its direction),
so the exact time is that of the straight line over the total distance; at a reversal it
stops (two rest-to-rest legs).  ``pb.exact`` is None for every other shape.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from planning.waypoints import hermite_path

from .oracle import oracle_time
from .paths import P as PiecewisePolynomialPath

DOFS = (1, 2, 3, 6, 7)
SHAPES = ("cubic", "straight", "stop_reversal", "stop_monotone", "stop_cusp", "spline",
          "hermite")
SPLINE_BCS = ("not-a-knot", "natural", "clamped")
KINDS = {
    # shapes (one per problem)
    "cubic": "one random cubic polynomial per joint (normal coefficients)",
    "straight": "straight segment q0 + d (s - s0)/L (closed form)",
    "stop_reversal": "q0 + d((u-u*)^2 - u*^2): straight, retraces at u* -> must stop (closed form)",
    "stop_monotone": "q0 + d((u-u*)^3 + u*^3): straight, all q' = 0 at u* but keeps its direction "
                     "-> passes through with finite joint velocity (closed form)",
    "stop_cusp": "q0 + d(u-u*)^2 + e(u-u*)^3: curved, all q' = 0 and reverses at u* (stop)",
    "spline": "C^2 cubic spline through 3-6 random waypoints, random knots "
              "(planning.waypoints.waypoint_path, bc in SPLINE_BCS)",
    "hermite": "C^1 cubic Hermite through 3-6 waypoints with random tangents "
               "(planning.waypoints.hermite_path)",
    # modifiers
    "spline_not-a-knot": "spline end condition", "spline_natural": "spline end condition",
    "spline_clamped": "spline end condition (q' = 0 at both ends)",
    "one_dof": "dof == 1", "constant_joint": "one joint constant (q_i' = 0 everywhere)",
    "bound_ratio_1e3": "one joint's V and one joint's A scaled by 1e3 or 1e-3",
    "tight_1e-3": "all bounds scaled by 1e-3", "loose_1e3": "all bounds scaled by 1e3",
    "inf_velocity": "one joint with V = inf", "velocity_only": "A is None",
    "shifted_range": "s_range not [0, 1]",
}


@dataclass
class Problem:
    name: str
    path: object
    V: np.ndarray
    A: np.ndarray | None
    kinds: frozenset = field(default_factory=frozenset)
    exact: float | None = None
    seed: int | None = None


def line_time(L, V, A):
    """Rest-to-rest time over distance L >= 0 on a line, speed <= V, |accel| <= A (V may be inf)."""
    if L <= 0:
        return 0.0
    if A is None:
        return L / V
    if not np.isfinite(V) or V * V / A >= L:
        return 2.0 * math.sqrt(L / A)
    return L / V + V / A


def _eff(d, V, A):
    """Effective bounds on r for q = q0 + d r (straight segment in joint space)."""
    d = np.abs(np.asarray(d, float))
    nz = d > 0
    with np.errstate(divide="ignore"):
        Ve = float(np.min(np.where(nz, V / np.where(nz, d, 1), np.inf)))
        Ae = None if A is None else float(np.min(np.where(nz, A / np.where(nz, d, 1), np.inf)))
    return Ve, Ae


def random_problems(seed, n):
    rng = np.random.default_rng(seed)
    for idx in range(n):
        shape = SHAPES[idx % len(SHAPES)] if idx < len(SHAPES) else str(rng.choice(SHAPES))
        dof = int(rng.choice(DOFS))
        kinds = {shape}
        s0 = 0.0
        s1 = 1.0
        if rng.random() < 0.3:
            s0 = float(rng.uniform(-2, 2))
            s1 = s0 + float(rng.uniform(0.2, 5.0))
            kinds.add("shifted_range")
        Ls = s1 - s0
        q0 = rng.uniform(-1, 1, dof)
        d = rng.uniform(-1, 1, dof) * rng.choice([1.0, 3.0])
        const = np.zeros(dof, bool)
        if dof > 1 and rng.random() < 0.3:
            const[rng.integers(dof)] = True
            kinds.add("constant_joint")
        dd = np.where(const, 0.0, d)
        r_of = None  # r(s) for straight-in-joint-space shapes (r(s0) = 0)
        if shape == "cubic":
            c = rng.normal(size=(4, dof))
            c[0] = q0
            c[1:, const] = 0.0
            c = c / np.array([1, Ls, Ls ** 2, Ls ** 3])[:, None]
            path = PiecewisePolynomialPath.from_polynomial(c, (s0, s1))
        elif shape == "straight":
            path = PiecewisePolynomialPath.from_polynomial(np.array([q0, dd / Ls]), (s0, s1))
            r_of = ("straight", Ls)
        elif shape in ("stop_reversal", "stop_monotone", "stop_cusp"):
            t = float(rng.uniform(0.2, 0.8))  # stop at s* = s0 + t Ls, in local u = s - s0
            us = t * Ls
            if shape == "stop_reversal":  # q = q0 + d((u-u*)^2 - u*^2)
                c = np.array([q0, -2 * us * dd, dd, 0 * dd])
            elif shape == "stop_monotone":  # q = q0 + d((u-u*)^3 + u*^3)
                c = np.array([q0, 3 * us ** 2 * dd, -3 * us * dd, dd])
            else:  # cusp: q = q0 + d (u-u*)^2 + e (u-u*)^3 (curved, all q' = 0 at u*)
                e = np.where(const, 0.0, rng.uniform(-1, 1, dof)) / Ls
                c = np.array([q0 + dd * us ** 2 - e * us ** 3, -2 * us * dd + 3 * e * us ** 2,
                              dd - 3 * e * us, e])
            path = PiecewisePolynomialPath.from_polynomial(c, (s0, s1))
            r_of = (shape, us, Ls)
        else:  # spline / Hermite through 3-6 random waypoints, arbitrary knot positions
            m = int(rng.integers(3, 7))
            w = q0 + np.cumsum(rng.uniform(-1, 1, (m, dof)), axis=0)
            w[:, const] = q0[const]
            knots = s0 + np.concatenate([[0], np.cumsum(rng.uniform(0.3, 1.5, m - 1))])
            knots = s0 + (knots - s0) * (Ls / (knots[-1] - s0))
            knots[-1] = s1
            if shape == "spline":
                bc = SPLINE_BCS[int(rng.integers(len(SPLINE_BCS)))]
                kinds.add(f"spline_{bc}")
                path = PiecewisePolynomialPath.from_waypoints(w, s=knots, bc=bc)
            else:
                tg = rng.uniform(-2, 2, (m, dof)) / Ls
                tg[:, const] = 0.0
                path = hermite_path(w, tg, s=knots)
        if dof == 1:
            kinds.add("one_dof")
        # bounds
        scale = 1.0
        u = rng.random()
        if u < 0.15:
            scale = 1e-3
            kinds.add("tight_1e-3")
        elif u < 0.3:
            scale = 1e3
            kinds.add("loose_1e3")
        V = scale * rng.uniform(0.5, 2.0, dof)
        A = scale * rng.uniform(0.5, 2.0, dof)
        if dof > 1 and rng.random() < 0.3:
            j = rng.integers(dof)
            V[j] *= 1e3 if rng.random() < 0.5 else 1e-3
            A[rng.integers(dof)] *= 1e3 if rng.random() < 0.5 else 1e-3
            kinds.add("bound_ratio_1e3")
        if dof > 1 and rng.random() < 0.2:
            V[rng.integers(dof)] = np.inf
            kinds.add("inf_velocity")
        if rng.random() < 0.15:
            A = None
            kinds.add("velocity_only")
            V = np.where(np.isfinite(V), V, scale)  # velocity-only needs a finite bound somewhere
        exact = None
        if r_of is not None:
            Ve, Ae = _eff(dd, V, A)
            if r_of[0] == "straight":
                exact = line_time(1.0, Ve, Ae)  # r = s - s0 over Ls with d/Ls: q = q0 + d * (u/Ls)
            elif r_of[0] == "stop_reversal":
                _, us, L = r_of
                exact = line_time(us ** 2, Ve, Ae) + line_time((L - us) ** 2, Ve, Ae)
            elif r_of[0] == "stop_monotone":
                _, us, L = r_of
                if A is None:
                    exact = (us ** 3 + (L - us) ** 3) / Ve
                else:  # passes through the stop point: one straight line over the total
                    exact = line_time(us ** 3 + (L - us) ** 3, Ve, Ae)
            if A is None and r_of[0] == "stop_reversal":
                exact = (r_of[1] ** 2 + (r_of[2] - r_of[1]) ** 2) / Ve
            if not np.isfinite(Ve) and A is None:
                exact = 0.0
        name = f"s{seed}_{idx}_{shape}_dof{dof}"
        yield Problem(name, path, np.asarray(V, float), None if A is None else np.asarray(A, float),
                      frozenset(kinds), exact, seed)


_CACHE: dict = {}


def reference_time(problem, tol=1e-7, max_nodes=200_000):
    """Oracle result for ``problem``, cached by (name, seed, tol, max_nodes) for the session.

    Problem names encode seed and index, so two test files asking for the same problem share
    one computation."""
    key = (problem.name, problem.seed, tol, max_nodes)
    if key not in _CACHE:
        _CACHE[key] = oracle_time(problem.path, problem.V, problem.A, tol=tol,
                                  max_nodes=max_nodes)
    return _CACHE[key]
