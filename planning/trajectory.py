r"""Trajectories :math:`q(t)` on :math:`[0, T]` with derivatives up to jerk.

Every trajectory is called as ``traj(t, order)`` (``order`` 0..``max_order``)
and lists the ``breakpoints`` (times) where a derivative may jump, so that
peak searches work piece by piece.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from kinematics.errors import InvalidInputError
from kinematics.validation import as_array

from .bounds import check_positive_time
from .timing import TimingLaw

#: Relative slack on ``t`` in [0, T]: time grids built from a solver's phase durations
#: (ruckig's, toppra's) overshoot their sum T by rounding, up to ~1e-11 relative.
T_SLACK = 1e-9


def compose(c: np.ndarray, w: np.ndarray) -> np.ndarray:
    r"""Coefficients of :math:`q(w(x))`, batched over pieces.

    ``c``: ``(n, m, dof)`` ascending coefficients of :math:`q` in its variable;
    ``w``: ``(n, r)`` ascending coefficients of :math:`w(x)`.  Returns
    ``(n, (m - 1)(r - 1) + 1, dof)`` ascending in :math:`x` (Horner in polynomials).
    """
    n, m, dof = c.shape
    r = w.shape[1]
    out = np.zeros((n, (m - 1) * (r - 1) + 1, dof))
    out[:, 0] = c[:, m - 1]
    deg = 0
    for j in range(m - 2, -1, -1):
        new = np.zeros_like(out)
        for i in range(r):
            new[:, i:i + deg + 1] += out[:, :deg + 1] * w[:, i, None, None]
        new[:, 0] += c[:, j]
        out, deg = new, deg + r - 1
    return out


def _rows(a: np.ndarray, v: np.ndarray) -> np.ndarray:
    r""":math:`a \cdot v` row by row (``a`` ``(..., dof)``, ``v`` ``(...)``): the same
    products as ``a * v[..., None]``, computed with ``dof`` long inner loops instead of
    many of length ``dof``."""
    return (a.T * v.T).T


def _piece_coefficients(pieces, idx: np.ndarray) -> np.ndarray:
    r"""The path pieces ``idx`` as one ``(n, m, dof)`` array (zero-padded)."""
    m = max(p.coef.shape[0] for p in pieces)
    dof = pieces[0].coef.shape[1]
    table = np.zeros((len(pieces), m, dof))
    for k, p in enumerate(pieces):
        table[k, :p.coef.shape[0]] = p.coef
    return table[idx]


class Trajectory:
    r"""Base class: ``duration`` [s], ``breakpoints`` [s], ``max_order``, ``__call__``."""

    duration: float
    max_order: int = 3
    dof: int

    @property
    def breakpoints(self) -> tuple[float, ...]:
        return (0.0, self.duration)

    def _check_t(self, t) -> np.ndarray:
        t = as_array("t", t)                    # finite, or InvalidInputError
        T = self.duration
        slack = T_SLACK * max(1.0, T)
        if t.size and (t.min() < -slack or t.max() > T + slack):
            raise InvalidInputError(f"t: must lie in [0, {T:.6g}] s, got {t}")
        return np.minimum(np.maximum(t, 0.0), T)  # np.clip, less overhead

    def __call__(self, t, order: int = 0) -> np.ndarray:  # pragma: no cover
        raise NotImplementedError


class _FixedDuration(Trajectory):
    """Mixin for dataclass trajectories with a motion time field ``T`` [s]."""

    T: float

    def __post_init__(self):
        object.__setattr__(self, "T", check_positive_time("T", self.T))

    @property
    def duration(self) -> float:
        return self.T

    def sample(self, n: int = 1001):
        r"""``(t, q, qd, qdd)`` on ``n`` uniform times."""
        t = np.linspace(0, self.duration, n)
        return t, self(t, 0), self(t, 1), self(t, 2)


@dataclass(frozen=True)
class PathTrajectory(_FixedDuration):
    r"""Path :math:`q(s)` composed with a timing law :math:`\sigma(\tau)`, :math:`\tau = t/T`.

    The law runs on [0, 1] and is mapped onto the path's ``s_range``:
    :math:`s = s_0 + L\sigma`, :math:`L = s_1 - s_0`.  Then
    :math:`\dot q = q' \dot s`, :math:`\ddot q = q'' \dot s^2 + q' \ddot s`,
    :math:`\dddot q = q^{(3)} \dot s^3 + 3 q'' \dot s \ddot s + q' \dddot s`.
    """

    path: object
    timing: TimingLaw
    T: float
    max_order: int = field(default=3, init=False)

    @property
    def dof(self) -> int:
        return int(self.path.dof)

    @property
    def _range(self) -> tuple[float, float]:
        return tuple(getattr(self.path, "s_range", (0.0, 1.0)))

    def _path_times(self) -> list[float]:
        r"""Normalised times where :math:`s(\tau)` crosses an interior path breakpoint."""
        s0, s1 = self._range
        return [self.timing.invert((b - s0) / (s1 - s0))
                for b in getattr(self.path, "breakpoints", ())[1:-1]]

    @property
    def breakpoints(self) -> tuple[float, ...]:
        taus = sorted({*self.timing.breakpoints, *self._path_times()})
        return tuple(b * self.T for b in taus)

    def joint_polynomials(self, joint: int):
        r"""Exact pieces ``[(t_a, t_b, q_joint(t) as Polynomial in t)]`` when the path
        has polynomial pieces (composition of polynomials), else ``None``."""
        pieces = getattr(self.path, "pieces", None)
        if pieces is None:
            return None
        s0, s1 = self._range
        L = s1 - s0
        scale = np.polynomial.Polynomial([0.0, 1.0 / self.T])      # tau = t / T
        ends = [p.s_b for p in pieces]
        bps = self.breakpoints
        out = []
        for a, b in zip(bps[:-1], bps[1:]):
            m = 0.5 * (a + b) / self.T
            law = self.timing.pieces[int(self.timing._piece_index(np.array(m)))]
            s_mid = s0 + L * float(law(m))
            p = pieces[min(int(np.searchsorted(ends, s_mid)), len(pieces) - 1)]
            u = (law * L + (s0 - p.s_a))(scale)                      # the piece's local variable
            out.append((a, b, p.joint(joint, 0)(u)))
        return out

    def time_pieces(self):
        r"""Exact pieces of :math:`q(t)` when the path has polynomial pieces, else None.

        ``(t_a, t_b, C)``: on :math:`[t_a[k], t_b[k]]`,
        :math:`q(t) = \sum_j C[k, j] (t - t_a[k])^j` (``C`` of shape
        ``(pieces, degree + 1, dof)``): the law's piece, Taylor-shifted to the piece's
        start, composed with the path's piece.  Computed once per trajectory.
        """
        hit = self.__dict__.get("_time_pieces")
        if hit is not None:
            return hit
        pieces = getattr(self.path, "pieces", None)
        if pieces is None or not isinstance(self.timing, TimingLaw):
            return None
        s0, s1 = self._range
        L = s1 - s0
        bps = np.asarray(self.breakpoints)
        ta, tb = bps[:-1], bps[1:]
        keep = tb > ta
        ta, tb = ta[keep], tb[keep]
        mid = 0.5 * (ta + tb) / self.T
        law_idx = np.atleast_1d(self.timing._piece_index(mid))
        ends = np.array([p.s_b for p in pieces])
        s_mid = s0 + L * np.atleast_1d(self.timing(mid))
        idx = np.minimum(np.searchsorted(ends, s_mid), len(pieces) - 1)
        r = max(len(p.coef) for p in self.timing.pieces)
        w = np.zeros((ta.size, r))
        x0 = ta / self.T
        for k in range(ta.size):               # Taylor at x0, in t - t_a: d^j/j! T^-j
            law = self.timing.pieces[int(law_idx[k])]
            c = np.asarray(law.coef, float)
            fact = 1.0
            for j in range(c.size):
                val = 0.0
                for cc in c[::-1]:
                    val = val * x0[k] + cc
                w[k, j] = L * val / (fact * self.T ** j)
                c = c[1:] * np.arange(1, c.size) if c.size > 1 else np.zeros(1)
                fact *= j + 1
            w[k, 0] += s0 - pieces[int(idx[k])].s_a
        out = (ta, tb, compose(_piece_coefficients(pieces, idx), w))
        object.__setattr__(self, "_time_pieces", out)
        return out

    def _law(self, tau: np.ndarray, top: int) -> list[np.ndarray]:
        r""":math:`s^{(k)}(\tau)`, k = 0..``top``, of the timing law: the coefficient
        tables of its pieces' derivatives built once (the same Horner sums as
        ``TimingLaw.__call__``, without re-deriving the polynomials at every call)."""
        law = self.timing
        if type(law) is not TimingLaw:
            return [np.asarray(law(tau, k)) for k in range(top + 1)]
        tab = self.__dict__.get("_law_coef")
        if tab is None:
            tab = [[p.deriv(k).coef if k else p.coef for k in range(4)] for p in law.pieces]
            object.__setattr__(self, "_law_coef", tab)
        tau = np.minimum(np.maximum(tau, 0.0), 1.0)
        idx = law._piece_index(tau) if len(tab) > 1 else None
        out = []
        for k in range(top + 1):
            val = np.zeros_like(tau)
            for j, cs in enumerate(tab):
                v = np.zeros_like(tau)
                for c in cs[k][::-1]:
                    v = v * tau + c
                val = v if idx is None else np.where(idx == j, v, val)
            out.append(val)
        return out

    def __call__(self, t, order: int = 0) -> np.ndarray:
        if order not in (0, 1, 2, 3):
            raise InvalidInputError(f"order: must be 0..3, got {order!r}")
        t = self._check_t(t)
        tau = t / self.T
        s0, s1 = self._range
        L = s1 - s0
        law = self._law(tau, order)
        s = np.minimum(np.maximum(s0 + L * law[0], s0), s1)
        if order == 0:
            return self.path(s, 0)
        sd = L * law[1] / self.T
        d1 = self.path(s, 1)
        if order == 1:
            return _rows(d1, sd)
        sdd = L * law[2] / self.T**2
        d2 = self.path(s, 2)
        if order == 2:
            return _rows(d2, sd**2) + _rows(d1, sdd)
        sddd = L * law[3] / self.T**3
        return _rows(self.path(s, 3), sd**3) + _rows(d2, 3 * sd * sdd) + _rows(d1, sddd)


@dataclass(frozen=True)
class FunctionTrajectory(_FixedDuration):
    r"""A trajectory given by a function ``f(t, order)`` (solver outputs)."""

    function: object
    T: float
    n_dof: int
    max_order: int = 2
    knots: tuple[float, ...] = ()

    @property
    def dof(self) -> int:
        return self.n_dof

    @property
    def breakpoints(self) -> tuple[float, ...]:
        k = sorted({0.0, self.T, *[float(x) for x in self.knots if 0 < x < self.T]})
        return tuple(k)

    def __call__(self, t, order: int = 0) -> np.ndarray:
        if order > self.max_order:
            raise InvalidInputError(f"order: this trajectory has derivatives up to "
                                    f"{self.max_order}, asked for {order}")
        t = self._check_t(t)
        return np.asarray(self.function(t, order), dtype=float).reshape(t.shape + (self.n_dof,))


def ppoly_trajectory(ppoly, max_order: int = 3) -> FunctionTrajectory:
    r"""Wrap a ``scipy.interpolate.PPoly`` of shape ``(dof,)`` as a trajectory on [0, T].

    The PPoly's own interval :math:`[x_0, x_m]` is shifted to :math:`[0, x_m - x_0]`,
    so a PPoly on [1, 3] becomes a 2-second trajectory evaluated inside its range.
    """
    t0 = float(ppoly.x[0])
    T = float(ppoly.x[-1] - t0)
    dof = int(np.prod(ppoly.c.shape[2:])) if ppoly.c.ndim > 2 else 1
    derivs = [ppoly] + [ppoly.derivative(k) for k in range(1, max_order + 1)]
    return FunctionTrajectory(lambda t, order: derivs[order](np.asarray(t) + t0), T, dof,
                              max_order, tuple(float(x) - t0 for x in ppoly.x[1:-1]))


@dataclass(frozen=True)
class ProfileTrajectory(Trajectory):
    r"""A path traversed with a phase-plane profile :math:`\dot s_k` at gridpoints
    :math:`s_k` and constant :math:`\ddot s` on each interval (toppra's
    ``ParametrizeConstAccel`` convention, Verscheure et al.'s discretisation).

    :math:`\Delta t_k = 2\Delta s_k / (\dot s_k + \dot s_{k+1})`,
    :math:`\ddot s_k = (\dot s_{k+1}^2 - \dot s_k^2) / (2\Delta s_k)`.
    :math:`s(t)` is clipped to the path's ``s_range`` (rounding at the ends), or to
    :math:`[s_0, s_N]` for a path without one.
    """

    path: object
    s: np.ndarray
    sdot: np.ndarray
    max_order: int = field(default=2, init=False)

    def __post_init__(self):
        s = as_array("s", self.s, shape=(None,))
        sd = as_array("sdot", self.sdot, shape=(s.size,))
        if np.any(np.diff(s) <= 0) or np.any(sd < 0):
            raise InvalidInputError("s, sdot: need increasing s and non-negative sdot")
        if np.any((sd[1:] + sd[:-1]) <= 0):
            raise InvalidInputError("sdot: two consecutive zero speeds, the motion stops")
        ds = np.diff(s)
        dt = 2 * ds / (sd[1:] + sd[:-1])
        object.__setattr__(self, "s", s)
        object.__setattr__(self, "sdot", sd)
        object.__setattr__(self, "_t", np.concatenate([[0.0], np.cumsum(dt)]))
        object.__setattr__(self, "_u", (sd[1:] ** 2 - sd[:-1] ** 2) / (2 * ds))

    @property
    def duration(self) -> float:
        return float(self._t[-1])

    @property
    def dof(self) -> int:
        d = getattr(self.path, "dof", None)
        if d is None:                            # a bare callable: evaluate inside its range
            d = np.asarray(self.path(self.s[0])).shape[-1]
        return int(d)

    def _intervals(self):
        r"""The profile's intervals split at the path's breakpoints, or None (no pieces).

        ``(t_a, t_b, s_a, s_b, sdot_a, sddot, piece)`` per interval: on
        :math:`[t_a, t_b]`, :math:`s = s_a + \dot s_a \tau + \ddot s \tau^2 / 2`
        (:math:`\tau = t - t_a`) stays on path piece ``piece``.  Computed once.
        """
        hit = self.__dict__.get("_split")
        if hit is not None:
            return hit
        pieces = getattr(self.path, "pieces", None)
        if pieces is None:
            return None
        ends = np.array([p.s_b for p in pieces])
        ta, tb, sa, sb = self._t[:-1], self._t[1:], self.s[:-1], self.s[1:]
        sd, u = self.sdot[:-1], self._u
        tol = 1e-12 * max(1.0, float(np.max(np.abs(self.s))))
        # path breakpoints strictly inside an interval (beyond rounding): split there
        lo = np.searchsorted(ends, sa + tol, side="left")
        hi = np.searchsorted(ends, sb - tol, side="left")
        if np.any(hi > lo):
            one = np.flatnonzero(hi == lo)
            cols = [list(x[one]) for x in (ta, tb, sa, sb, sd, u)]
            for k in np.flatnonzero(hi > lo):
                t0, s0, v = ta[k], sa[k], sd[k]
                for bp in list(ends[lo[k]:hi[k]]) + [None]:
                    if bp is None:
                        t1, s1 = tb[k], sb[k]
                    else:                       # s0 + v dt + u dt^2 / 2 = bp, stable root
                        d = bp - s0
                        dt = 2 * d / (v + np.sqrt(max(v * v + 2 * u[k] * d, 0.0)))
                        t1, s1 = t0 + dt, bp
                    for col, x in zip(cols, (t0, t1, s0, s1, v, u[k])):
                        col.append(x)
                    if bp is not None:
                        t0, s0, v = t1, bp, v + u[k] * dt
            order = np.argsort(cols[0], kind="stable")
            ta, tb, sa, sb, sd, u = (np.asarray(c, float)[order] for c in cols)
        keep = (tb > ta) & (sb > sa)
        ta, tb, sa, sb, sd, u = ta[keep], tb[keep], sa[keep], sb[keep], sd[keep], u[keep]
        idx = np.minimum(np.searchsorted(ends, 0.5 * (sa + sb)), len(pieces) - 1)
        out = (ta, tb, sa, sb, sd, u, idx)
        object.__setattr__(self, "_split", out)
        return out

    def phase_pieces(self):
        r"""The exact pieces in the path parameter, or None (a path without pieces).

        ``(t_a, s_a, s_b, sdot_a, sddot, Q)``: on interval k,
        :math:`q(s) = \sum_j Q[k, j] z^j` with :math:`z = (s - s_a)/(s_b - s_a)`, and
        :math:`\dot s^2 = \dot s_a^2 + 2 \ddot s (s - s_a)` (what
        :func:`planning.feasibility.profile_peaks` needs).
        """
        iv = self._intervals()
        if iv is None:
            return None
        ta, tb, sa, sb, sd, u, _ = iv
        return ta, sa, sb, sd, u, self._composed(iv, sb - sa)

    def time_pieces(self):
        r"""Exact pieces of :math:`q(t)` when the path has polynomial pieces, else None.

        ``(t_a, t_b, C)`` as :meth:`PathTrajectory.time_pieces`: on each interval of
        :meth:`_intervals` the quadratic :math:`s(t)` composed with the path's piece.
        """
        iv = self._intervals()
        if iv is None:
            return None
        ta, tb, sa, sb, sd, u, _ = iv
        return ta, tb, self._composed(iv, sd, 0.5 * u)

    def _composed(self, iv, *coef) -> np.ndarray:
        r"""The path's pieces on the intervals ``iv`` of :meth:`_intervals` composed with
        the polynomial :math:`x_0 + c_1 y + c_2 y^2 + \dots` of the piece's own variable
        (:math:`x_0` = :math:`s_a` minus the piece's start, ``coef`` = :math:`c_1, c_2, \dots`
        per interval): ``(intervals, degree + 1, dof)`` ascending in :math:`y`."""
        sa, idx = iv[2], iv[6]
        pieces = self.path.pieces
        starts = np.array([p.s_a for p in pieces])
        return compose(_piece_coefficients(pieces, idx),
                       np.stack([sa - starts[idx], *coef], axis=1))

    @property
    def breakpoints(self) -> tuple[float, ...]:
        hit = self.__dict__.get("_bps")
        if hit is None:
            hit = tuple(self._t.tolist())
            object.__setattr__(self, "_bps", hit)
        return hit

    def _state(self, t):
        k = np.minimum(np.maximum(np.searchsorted(self._t, t, side="right") - 1, 0),
                       self.s.size - 2)
        tau = t - self._t[k]
        u = self._u[k]
        sdk = self.sdot[k]
        sd = sdk + u * tau
        lo, hi = getattr(self.path, "s_range", (self.s[0], self.s[-1]))
        s = np.minimum(np.maximum(self.s[k] + sdk * tau + 0.5 * u * tau**2, lo), hi)
        return s, sd, u

    def __call__(self, t, order: int = 0) -> np.ndarray:
        t = self._check_t(t)
        s, sd, u = self._state(t)
        if order == 0:
            return self.path(s)
        if order == 1:
            return _rows(self.path(s, 1), sd)
        if order == 2:
            return _rows(self.path(s, 2), sd**2) + _rows(self.path(s, 1), u)
        raise InvalidInputError(f"order: a constant-acceleration profile has derivatives up "
                                f"to 2, asked for {order}")
