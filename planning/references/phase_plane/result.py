r"""Closed-form arcs of the optimal profile and the result object."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ...results import Status
from .polynomials import (
    amax,
    first_significant,
    laurent_shifted,
    laurent_value,
    pder,
    pval,
    pvals,
    shift,
    square_series,
)

#: |D| below this fraction of max|D| at an evaluation point: b and b' are replaced by
#: their exact Laurent limits (zero-inertia and rest points, 0/0).
EVAL_D_ZERO = 1e-12
#: Convergence of the inversion s(t): steps below a few ulps of the arc's x range, or a
#: time residual at rounding level (relative to the times involved).
X_TOL = 1e-15
T_TOL = 1e-15
#: Gauss-Legendre nodes for the time along a maximum-velocity-curve arc (b smooth and
#: bounded away from 0 there: 60 nodes integrate it to rounding).
GL_NODES = 60
# Arc ends where D or N vanish (zero-inertia, rest and pass-through points) are
# recognised as the solver recognises them: the leading Taylor coefficient about the end
# is below polynomials.TAYLOR_ZERO of the largest.  There b, b' and N are evaluated from
# the series about that end with the vanishing terms removed (:func:`_deflated`): a
# ~1e-17 round-off in N would otherwise be amplified to 1e-9 by the square root, and
# divided by q_j'^3 in the accelerations.


class Arc:
    r"""One closed-form piece of the optimal profile on :math:`[s_a, s_b]`.

    ``kind`` is ``"accel"`` (maximum acceleration: joint ``joint`` saturates with
    :math:`\ddot q = \text{sign}\, A`), ``"decel"`` (braking arc), ``"velocity"`` (joint
    ``joint`` at :math:`\pm V`) or ``"mvc"`` (sliding along the acceleration limit curve
    of the joint pair ``pair``).  ``b(s)`` and ``db(s)`` evaluate :math:`b = \dot s^2` and
    :math:`b'` exactly (rational function, Laurent limits at 0/0 points).
    """

    def __init__(self, pc, seg, A, V):
        c = seg.curve
        self.pc = pc
        self.s_a = pc.s_at(seg.xa)
        self.s_b = pc.s_at(seg.xb)
        self.xa, self.xb = seg.xa, seg.xb
        self.kind = c.kind
        self.joint = c.joint if c.kind in ("accel", "decel", "velocity") else None
        self.sign = int(c.sigma) if c.kind in ("accel", "decel") else 0
        self.pair = c.pair
        self.N, self.D = c.N, c.D
        # N is evaluated about its anchor (see arcs.Curve): accurate next to rest points
        self.x_anc, self.nl = c.x0, c.nloc
        self.nlx, self.Dx = pder(c.nloc), pder(c.D)
        self.dp = c.dp                       # D = dp^2 (evaluated as a square), or None
        self.dpx = pder(c.dp) if c.dp is not None else None
        self.A, self.V = A, V
        self.cross = None
        self.ends = [_deflated(*c.n_lead(x0), d, x0, i_d) for x0 in (self.xa, self.xb)
                     for d, i_d in (c.d_lead(x0),)
                     if (first_significant(d) if i_d is None else i_d) > 0]
        self.n_ends = []
        for x0 in (self.xa, self.xb):
            n, i0 = c.n_lead(x0)
            if i0 is None:
                i0 = first_significant(n)
            if 0 < i0 < len(n):              # a rest or zero-inertia end: N vanishes there
                n[:i0] = 0.0
                self.n_ends.append((x0, n))
        # v0 and the duration: t_local / joint_speed at one point, in plain floats
        if self.kind in ("accel", "decel"):
            self.v0 = self._speed1(self.xa, +1)
            self.duration = abs(self._speed1(self.xb, -1) - self.v0) / self.A[self.joint]
        elif self.kind == "velocity":
            self.v0 = 0.0
            Qj = pc.Q[self.joint]
            self.duration = abs(pval(Qj, self.xb) - pval(Qj, self.xa)) / self.V[self.joint]
        else:
            self.v0 = 0.0
            self.duration = float(self.t_local(np.array([self.xb]))[0])

    def _speed1(self, x: float, side: int) -> float:
        """:meth:`joint_speed` at one point (the same operations on floats)."""
        pc, j = self.pc, self.joint
        N = pval(self.nl, x - self.x_anc)
        half = 0.5 * (self.xb - self.xa)
        for x0, n in self.n_ends:
            if abs(x - x0) <= half:
                N = pval(n, x - x0)
        N = max(N, 0.0)
        p = pval(pc.P[j], x)
        if abs(p) <= EVAL_D_ZERO * amax(pc.P[j]):
            p = pval(pc.P[j], min(max(x + side * 1e-7, self.xa), self.xb))
        sg = 1.0 if p > 0 else (-1.0 if p < 0 else (0.0 if p == 0 else p))
        return sg * math.sqrt(N)

    def __repr__(self):
        j = "" if self.joint is None else f" joint={self.joint}"
        sg = "" if not self.sign else f" sign={self.sign:+d}"
        return (f"Arc({self.kind}{j}{sg}, s=[{self.s_a:.6g}, {self.s_b:.6g}], "
                f"dt={self.duration:.6g})")

    def n_vals(self, x):
        """N at local coordinates x (from the anchored coefficients)."""
        return pvals(self.nl, np.asarray(x, float) - self.x_anc)

    def d_vals(self, x):
        """D at local coordinates x (a square where D = q_j'^2)."""
        if self.dp is not None:
            return pvals(self.dp, x) ** 2
        return pvals(self.D, x)

    def d_der_vals(self, x):
        """dD/dx at local coordinates x."""
        if self.dp is not None:
            return 2.0 * pvals(self.dp, x) * pvals(self.dpx, x)
        return pvals(self.Dx, x)

    def x_of(self, s):
        """Piece-local coordinate of s."""
        return (np.asarray(s, float) - self.pc.s_o) / self.pc.L

    def _limits(self, x, out, order, which):
        """Replace 0/0 values (zero-inertia / rest points) by the exact Laurent limit
        (points next to a deflated end are accurate already)."""
        bad = ~np.isfinite(out) | (np.abs(self.d_vals(x)) <= EVAL_D_ZERO * np.abs(self.D).max())
        bad &= which < 0
        if not np.any(bad):
            return out
        out = np.array(out, float, copy=True)
        for n in np.nonzero(bad)[0]:
            xn = float(x[n])
            d, i_d = square_series(shift(self.dp, xn)) if self.dp is not None else \
                (shift(self.D, xn), None)
            L = laurent_shifted(shift(self.nl, xn - self.x_anc), d, i_d=i_d)
            if L is None:
                continue
            p, c = L
            if order == 0:
                out[n] = laurent_value(L)
            else:
                out[n] = (c[1] if p == 0 else (c[0] if p == 1 else (0.0 if p > 1 else math.inf))
                          ) / self.pc.L
        return out

    def _near_end(self, x):
        """Index of the deflated end form to use at each x (-1: the direct N/D)."""
        which = np.full(x.shape, -1)
        half = 0.5 * (self.xb - self.xa)
        for k, e in enumerate(self.ends):
            which[np.abs(x - e[0]) <= half] = k
        return which

    def b(self, s):
        """b = sdot^2 at s (vectorised)."""
        x = np.atleast_1d(self.x_of(s))
        with np.errstate(all="ignore"):
            out = self.n_vals(x) / self.d_vals(x)
        which = self._near_end(x)
        for k, (x0, p, nn, dd, _, _) in enumerate(self.ends):
            m = which == k
            v = x[m] - x0
            with np.errstate(all="ignore"):
                out[m] = np.abs(v) ** p * pvals(nn, v) / pvals(dd, v) if p >= 0 else \
                    pvals(nn, v) / (pvals(dd, v) * v ** (-p))
        return self._limits(x, out, 0, which).reshape(np.shape(s))

    def db(self, s):
        """db/ds at s (vectorised)."""
        x = np.atleast_1d(self.x_of(s))
        with np.errstate(all="ignore"):
            D = self.d_vals(x)
            out = (pvals(self.nlx, x - self.x_anc) * D - self.n_vals(x) * self.d_der_vals(x)) \
                / (D * D)
        which = self._near_end(x)
        for k, (x0, p, nn, dd, nnx, ddx) in enumerate(self.ends):
            m = which == k
            v = x[m] - x0
            n_, d_ = pvals(nn, v), pvals(dd, v)
            with np.errstate(all="ignore"):
                r = (pvals(nnx, v) * d_ - n_ * pvals(ddx, v)) / (d_ * d_)
                if p == 0:
                    out[m] = r
                else:
                    vp = v ** p if p > 0 else 1.0 / v ** (-p)
                    out[m] = p * vp / v * n_ / d_ + vp * r
        return self._limits(x, out / self.pc.L, 1, which).reshape(np.shape(s))

    def n_of(self, x):
        """N at x, with the exact zero of N at a rest end (no sqrt-amplified round-off)."""
        N = self.n_vals(x)
        half = 0.5 * (self.xb - self.xa)
        for x0, n in self.n_ends:
            m = np.abs(x - x0) <= half
            N = np.where(m, pvals(n, x - x0), N)
        return np.maximum(N, 0.0)

    def joint_speed(self, x, side):
        """Signed speed of the saturating joint on an acceleration arc: sign(q') sqrt(N)."""
        pc, j = self.pc, self.joint
        N = self.n_of(x)
        p = pvals(pc.P[j], x)
        sg = np.sign(p)
        bad = np.abs(p) <= EVAL_D_ZERO * np.abs(pc.P[j]).max()
        if np.any(bad):
            xm = np.minimum(np.maximum(x + side * 1e-7, self.xa), self.xb)   # np.clip
            sg = np.where(bad, np.sign(pvals(pc.P[j], xm)), sg)
        return sg * np.sqrt(N)

    def t_local(self, x):
        """Time from the start of the arc to local coordinate x (vectorised)."""
        x = np.asarray(x, float)
        pc = self.pc
        if self.kind in ("accel", "decel"):
            return np.abs(self.joint_speed(x, -1) - self.v0) / self.A[self.joint]
        if self.kind == "velocity":
            j = self.joint
            return np.abs(pvals(pc.Q[j], x) - pval(pc.Q[j], self.xa)) / self.V[j]
        gx, gw = _gauss_legendre()
        h = (x.reshape(-1, 1) - self.xa) / 2
        xs = self.xa + h * (gx + 1)
        bb = self.n_vals(xs) / self.d_vals(xs)
        return (np.sum(gw * pc.L / np.sqrt(bb), axis=1) * h[:, 0]).reshape(x.shape)


    def x_of_t(self, tl, steps: int = 60, table=None):
        r"""Local coordinate reached at time tl after the start of the arc (vectorised).

        Safeguarded Newton on :math:`t(x) - t_l` (slope :math:`L/\dot s`), bisection when a
        step leaves the bracket; on a velocity arc on the saturating joint's position
        (:math:`|\Delta q_j| = V_j t`).  On acceleration arcs :math:`t(x) = |v_j(x) - v_0|/A_j`
        with the joint speed from the deflated N (:meth:`n_of`): accurate at rest ends and
        linear at zero-inertia ends.  ``table`` (from :meth:`time_table`) starts every point
        in its bracket of the table, at the linear interpolation: the same root, in fewer
        steps."""
        tl = np.clip(np.asarray(tl, float), 0.0, self.duration)
        if table is None:
            lo = np.full(tl.shape, self.xa)
            hi = np.full(tl.shape, self.xb)
            x = self.xa + (self.xb - self.xa) * tl / max(self.duration, 1e-300)
        else:
            xs, ts = table
            k = np.clip(np.searchsorted(ts, tl, side="right") - 1, 0, len(ts) - 2)
            lo, hi = xs[k].copy(), xs[k + 1].copy()
            w = np.where(ts[k + 1] > ts[k], (tl - ts[k]) / (ts[k + 1] - ts[k]), 0.5)
            x = lo + (hi - lo) * np.clip(w, 0.0, 1.0)
        xtol = X_TOL * max(1.0, abs(self.xb))
        prev = np.full(tl.size, np.inf)             # the last Newton step's size
        act = np.arange(tl.size)                    # points not converged yet
        x = x.ravel().copy()
        xa, lo_a, hi_a, tla = x, lo.ravel(), hi.ravel(), tl.ravel()
        for _ in range(steps):
            gx, slope = self._residual(xa, tla)
            lo_a = np.where(gx < 0, xa, lo_a)
            hi_a = np.where(gx >= 0, xa, hi_a)
            with np.errstate(all="ignore"):
                xn = xa - gx / slope
            newton = np.isfinite(xn) & (xn >= lo_a) & (xn <= hi_a)
            xn = np.where(newton, xn, 0.5 * (lo_a + hi_a))
            small = np.abs(gx) <= T_TOL * (self.duration + tla)
            step = np.abs(xn - xa)
            # converged: a step or a residual at the tolerance, or Newton steps that no
            # longer shrink once they are tiny (the residual's rounding level, which can
            # exceed T_TOL when it is the difference of two large positions or speeds)
            done = small | (step <= xtol) | (hi_a - lo_a <= xtol) | \
                (newton & (prev[act] <= 1e-11 * max(1.0, abs(self.xb)))
                 & (step >= 0.25 * prev[act]))
            xa = np.where(small, xa, xn)
            prev[act] = np.where(newton, step, np.inf)
            x[act] = xa
            keep = ~done
            if not keep.any():
                break
            act, xa, lo_a, hi_a, tla = act[keep], xa[keep], lo_a[keep], hi_a[keep], tla[keep]
        x = x.reshape(tl.shape)
        return np.where(tl >= self.duration, self.xb, np.where(tl <= 0, self.xa, x))

    def time_table(self, n: int = 17):
        r"""``(x, t)`` at ``n`` equally spaced local coordinates of the arc (t from
        :meth:`t_local`, made non-decreasing): brackets for :meth:`x_of_t`."""
        xs = np.linspace(self.xa, self.xb, n)
        ts = np.empty(n)
        ts[0], ts[-1] = 0.0, self.duration      # the ends exactly (t_local is 0/0 at a stop)
        ts[1:-1] = np.clip(self.t_local(xs[1:-1]), 0.0, self.duration)
        return xs, np.maximum.accumulate(ts)

    def _residual(self, x, tl):
        """t(x) - tl and its x-derivative (on velocity arcs from the saturating joint's
        position, |q_j(x) - q_j(x_a)|/V_j - tl: a time, like the tolerance it is tested
        against; the position difference itself would be accepted at 1/V_j times the time
        tolerance, which lost digits at small V_j)."""
        pc = self.pc
        if self.kind == "velocity":
            Qj, j = pc.Q[self.joint], self.joint
            q0 = pval(Qj, self.xa)
            orient = 1.0 if pval(Qj, self.xb) >= q0 else -1.0
            Vj = self.V[j]
            return (orient * (pvals(Qj, x) - q0) / Vj - tl,
                    orient * pvals(pc.P[j], x) * pc.L / Vj)
        with np.errstate(all="ignore"):
            slope = pc.L / np.sqrt(np.maximum(self.b(pc.s_o + x * pc.L), 0.0))
        return self.t_local(x) - tl, slope


_GL: list = []


def _gauss_legendre():
    """Gauss-Legendre nodes and weights (GL_NODES), computed once (~3 ms each time)."""
    if not _GL:
        gx, gw = np.polynomial.legendre.leggauss(GL_NODES)
        gx.flags.writeable = False
        gw.flags.writeable = False
        _GL.append((gx, gw))
    return _GL[0]


def _deflated(n, i_n, d, x0, i_d=None):
    """N/D about a zero x0 of D as v^p nn(v)/dd(v), v = x - x0, with the common (and the
    rounding-level) leading zeros divided out: b stays accurate next to x0.  ``n``, ``d``
    are N's and D's Taylor series about x0, ``i_n``, ``i_d`` the orders of their zeros
    there where known (None: :func:`first_significant`)."""
    n, d = np.asarray(n, float), np.asarray(d, float)
    i_n = first_significant(n) if i_n is None else min(i_n, len(n))
    i_d = first_significant(d) if i_d is None else i_d
    nn = n[i_n:] if i_n < len(n) else np.zeros(1)
    dd = d[i_d:]
    return (x0, i_n - i_d, nn, dd, pder(nn), pder(dd))


def _mvc_piece(pc, A, V, x):
    """Maximum velocity curve (b) on one piece at local coordinates x."""
    P = np.array([pvals(pc.P[j], x) for j in range(pc.dof)])
    R = np.array([pvals(pc.R[j], x) for j in range(pc.dof)])
    out = np.full(x.shape, np.inf)
    with np.errstate(all="ignore"):
        for j in pc.vfin:
            out = np.minimum(out, np.where(P[j] != 0, V[j] ** 2 / P[j] ** 2, np.inf))
        for j in pc.act:
            zero = np.abs(P[j]) <= 1e-12 * np.abs(pc.P[j]).max()
            out = np.minimum(out, np.where(zero & (R[j] != 0), A[j] / np.abs(R[j]), np.inf))
        for (i, j, _) in pc.pairs:
            den = np.abs(R[i] * P[j] - R[j] * P[i])
            lim = (A[i] * np.abs(P[j]) + A[j] * np.abs(P[i])) / den
            out = np.minimum(out, np.where(den > 0, lim, np.inf))
    return out


@dataclass(frozen=True)
class PhasePlaneResult:
    r"""Exact time-optimal :math:`\dot s(s)` along a fixed path.

    ``T`` [s], ``status`` (``Status.OPTIMAL``), ``message``, ``switching_points`` (the
    parameters s where the profile changes arc), ``arcs`` (:class:`Arc`),
    ``breakpoints`` (the path's) and ``path``.  ``profile(s)`` = ``sdot(s)``,
    ``sddot(s)``, ``b(s)``, ``t_of_s(s)`` and ``mvc(s)`` (sdot on the maximum velocity
    curve) are vectorised; ``trajectory()`` is the motion :math:`q(t)`.
    """

    T: float
    status: Status
    message: str
    switching_points: tuple
    arcs: tuple = field(repr=False)
    breakpoints: tuple = field(repr=False)
    path: object = field(repr=False)
    pieces: tuple = field(repr=False, default=())
    bounds_va: tuple = field(repr=False, default=())

    @property
    def _t0(self) -> np.ndarray:
        durs = np.array([a.duration for a in self.arcs])
        return np.concatenate([[0.0], np.cumsum(durs)[:-1]]) if self.arcs else np.zeros(0)

    def _arc_index(self, s):
        sa = np.array([a.s_a for a in self.arcs])
        return np.clip(np.searchsorted(sa, s, side="right") - 1, 0, len(self.arcs) - 1)

    def _per_arc(self, s, what):
        s = np.asarray(s, float)
        flat = s.ravel()
        out = np.zeros(flat.shape)
        if not self.arcs:
            return out.reshape(s.shape)
        idx = self._arc_index(flat)
        t0 = self._t0
        for i in np.unique(idx):
            m = idx == i
            a = self.arcs[i]
            if what == "b":
                out[m] = a.b(flat[m])
            elif what == "db":
                out[m] = a.db(flat[m])
            else:
                out[m] = t0[i] + a.t_local(a.x_of(np.clip(flat[m], a.s_a, a.s_b)))
        return out.reshape(s.shape)

    def b(self, s):
        r""":math:`b = \dot s^2` at s."""
        return self._per_arc(s, "b")

    def sdot(self, s):
        r""":math:`\dot s` at s."""
        return np.sqrt(np.maximum(self.b(s), 0.0))

    def profile(self, s):
        r"""The optimal profile :math:`\dot s(s)` (same as :meth:`sdot`)."""
        return self.sdot(s)

    def sddot(self, s):
        r""":math:`\ddot s = b'/2` at s."""
        return 0.5 * self._per_arc(s, "db")

    def t_of_s(self, s):
        """Time at which the motion passes s."""
        return self._per_arc(s, "t")

    def mvc(self, s):
        r""":math:`\dot s` on the maximum velocity curve at s (inf where unbounded)."""
        s = np.asarray(s, float)
        flat = s.ravel()
        out = np.full(flat.shape, np.inf)
        A, V = self.bounds_va
        for pc in self.pieces:
            m = (flat >= pc.s_a) & (flat <= pc.s_b)
            if np.any(m):
                out[m] = np.minimum(out[m], _mvc_piece(pc, A, V, (flat[m] - pc.s_o) / pc.L))
        return np.sqrt(out).reshape(s.shape)

    def trajectory(self):
        """The optimal motion q(t) (:class:`PhasePlaneTrajectory`)."""
        from .trajectory import PhasePlaneTrajectory

        return PhasePlaneTrajectory(self)
