r"""A path composed with a piecewise-cubic s(t) (ruckig's timing laws): exact joint
derivatives up to jerk, with the knots the verifier needs declared."""

from __future__ import annotations

import numpy as np
from scipy.interpolate import PPoly

from ..trajectory import FunctionTrajectory

#: Smallest gap (relative to the duration) between two declared knots of a timed path.
KNOT_GAP = 1e-9


class _PPolyTiming:
    """Adapter: a ruckig s(t) as a function of t (not normalised)."""

    def __init__(self, pp: PPoly):
        self.pp = pp
        self.d = [pp] + [pp.derivative(k) for k in (1, 2, 3)]


class _TimedPath(FunctionTrajectory):
    """Path composed with a ruckig s(t), exact derivatives up to jerk."""

    def __init__(self, path, timing: _PPolyTiming, T: float):
        def f(t, order):
            s = np.clip(timing.d[0](t).reshape(-1), *path.s_range)
            sd, sdd, sddd = (timing.d[k](t).reshape(-1)[:, None] for k in (1, 2, 3))
            if order == 0:
                return path(s)
            if order == 1:
                return path(s, 1) * sd
            if order == 2:
                return path(s, 2) * sd**2 + path(s, 1) * sdd
            return path(s, 3) * sd**3 + 3 * path(s, 2) * sd * sdd + path(s, 1) * sddd

        # the joint acceleration and jerk may jump where ruckig's jerk switches (the knots
        # of s(t)) and where s(t) crosses a breakpoint of the path (the path's q'' or q'''
        # jumps there): both are declared, so that the verifier's peak search and its
        # consistency check work piece by piece
        times = {float(x) for x in timing.pp.x[1:-1]}
        s_t = PPoly(timing.pp.c.reshape(timing.pp.c.shape[:2]), timing.pp.x)
        at = dict(zip(s_t.c[-1, :].tolist(), s_t.x[:-1].tolist()))   # s at each knot
        for bp in path.breakpoints[1:-1]:
            if bp in at:             # s(t) starts a cubic piece at the breakpoint: there
                times.add(at[bp])    # (where it stops at a knot, a triple root that
                continue             # solve() placed 4.7e-6 s off)
            r = np.asarray(s_t.solve(bp, extrapolate=False), float)
            r = r[np.isfinite(r) & (r > 0) & (r < T)]
            if r.size:
                times.add(float(r[0]))
        # knots closer than KNOT_GAP * T to the previous one are not declared: ruckig's
        # zero-order phases of ~1e-11 s would make the verifier's consistency integral
        # divide position rounding (1e-16) by their length
        kept = []
        for x in sorted(times):
            if x - (kept[-1] if kept else 0.0) > KNOT_GAP * T and T - x > KNOT_GAP * T:
                kept.append(x)
        super().__init__(f, T, path.dof, 3, tuple(kept))
        self.timing = timing
