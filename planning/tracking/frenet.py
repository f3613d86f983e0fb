r"""Kinematic trajectory tracking with decoupled error dynamics in the Frenet frame.

Exercise 4 (c-d).  With :math:`e = p_d - p`, :math:`e_F = R_F^T e` and the frame
moving with angular velocity :math:`\omega` (:math:`\dot R_F = S(\omega) R_F`),

.. math:: \dot e_F = R_F^T(\dot p_d - J\dot q - S(\omega)\,e).

The law

.. math:: \dot q = J^{-1}(q)\,\big(\dot p_d - S(\omega)\,e + R_F K_F R_F^T e\big)

gives :math:`\dot e_F = -K_F e_F`: three decoupled exponentials.  (With the two
feedback signs flipped the error dynamics are not these; see ``docs/errata.md``, E4.)
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from kinematics.errors import InvalidInputError, SingularConfigurationError
from kinematics.transforms import skew
from kinematics.validation import as_array, positive

from .curves import Curve, frame_angular_velocity


@dataclass(frozen=True)
class ConstantSpeed:
    r""":math:`s(t) = s_0 + v t` (exercise 4: :math:`v = 1\ s^{-1}`)."""

    v: float
    s0: float = 0.0

    def __post_init__(self):
        for name in ("v", "s0"):
            val = getattr(self, name)
            try:
                ok = np.isfinite(float(val))
            except (TypeError, ValueError):
                ok = False
            if not ok:
                raise InvalidInputError(f"{name}: must be a finite number, got {val!r}")

    def __call__(self, t):
        return self.s0 + self.v * t, self.v

    def symbolic(self, t):
        return self.s0 + self.v * t, self.v + 0 * t


@dataclass(frozen=True)
class LawTiming:
    r"""A planning timing law stretched over ``[s0, s1]`` in ``T`` seconds."""

    law: object
    T: float
    s0: float
    s1: float

    def __call__(self, t):
        tau = min(max(t / self.T, 0.0), 1.0)
        return (self.s0 + (self.s1 - self.s0) * float(self.law(tau)),
                (self.s1 - self.s0) * float(self.law(tau, 1)) / self.T)


@dataclass(frozen=True)
class Command:
    r"""One evaluation of the control law."""

    qdot: np.ndarray
    e: np.ndarray          # base-frame error p_d - p
    e_F: np.ndarray        # Frenet-frame error (e_t, e_n, e_b)
    sigma_min: float       # smallest singular value of J
    damped: bool           # True if damped least squares replaced J^-1


@dataclass(frozen=True)
class FrenetTracker:
    r"""The tracking law of exercise 4 for any robot with a square position Jacobian.

    Parameters
    ----------
    curve : Curve
        Desired path :math:`p_d(s)`.
    timing : callable
        ``t -> (s, sdot)``, e.g. :class:`ConstantSpeed`.
    position, jacobian : callable
        ``q -> p (3,)`` and ``q -> J (3, 3)``.
    gains : sequence of 3 floats
        Diagonal of :math:`K_F` (``t``, ``n``, ``b``), all > 0.
    singular_tol : float
        Smallest singular value of J accepted by the exact inverse.
    damping : float or None
        If set, damped least squares :math:`J^T(JJ^T + \lambda^2 I)^{-1}` is used
        below ``singular_tol`` (and reported in :class:`Command`); otherwise a
        :class:`SingularConfigurationError` is raised.
    """

    curve: Curve
    timing: object
    position: object = field(repr=False)
    jacobian: object = field(repr=False)
    gains: tuple = (1.0, 1.0, 1.0)
    singular_tol: float = 1e-6
    damping: float | None = None
    symbolic_position: object = field(default=None, repr=False)

    @classmethod
    def for_dh(cls, curve, timing, table, gains, **kw) -> FrenetTracker:
        r"""Tracker for a :class:`~kinematics.DHTable` robot (position of its last frame)."""
        if table.n != 3:
            raise InvalidInputError(
                f"table: the law needs a square 3x3 position Jacobian, the robot has "
                f"{table.n} joints")
        return cls(curve, timing, table.position, table.position_jacobian, gains,
                   symbolic_position=lambda q: table.fk_symbolic(q)[0][:3, 3], **kw)

    def __post_init__(self):
        g = as_array("gains", self.gains)
        if g.shape != (3,):
            raise InvalidInputError(f"gains: K_F must be diagonal with 3 entries, got {g.shape}")
        if np.any(g <= 0):
            raise InvalidInputError(f"gains: K_F must be positive definite, got {g.tolist()}")
        object.__setattr__(self, "gains", tuple(float(x) for x in g))
        if not isinstance(self.curve, Curve):
            raise InvalidInputError("curve: expected a planning.tracking.curves.Curve")
        if self.damping is not None:
            positive("damping", self.damping)

    def reference(self, t: float):
        r"""``(p_d, pdot_d, R_F, omega)`` at time ``t``."""
        s, sd = self.timing(t)
        p_d = self.curve(s)
        pdot = self.curve(s, 1) * sd
        R = self.curve.frenet(s)
        w = frame_angular_velocity(self.curve, s, sd, R)
        return p_d, pdot, R, w

    def gain_base_frame(self, t: float) -> np.ndarray:
        r""":math:`R_F K_F R_F^T` at time ``t``."""
        R = self.reference(t)[2]
        return R @ np.diag(self.gains) @ R.T

    def command(self, t: float, q) -> Command:
        r"""The commanded joint velocity at ``(t, q)`` with its diagnostics."""
        q = np.asarray(q, dtype=float)
        J = np.asarray(self.jacobian(q), dtype=float)
        if J.shape != (3, 3):
            raise InvalidInputError(
                f"jacobian: the law needs a square 3x3 position Jacobian, got {J.shape}")
        p_d, pdot, R, w = self.reference(t)
        e = p_d - np.asarray(self.position(q), dtype=float)
        e_F = R.T @ e
        u = pdot - skew(w) @ e + R @ (np.array(self.gains) * e_F)
        sv = np.linalg.svd(J, compute_uv=False)
        damped = False
        if sv[-1] < self.singular_tol:
            if self.damping is None:
                raise SingularConfigurationError(
                    f"q {np.round(q, 6).tolist()}: Jacobian singular (sigma_min = "
                    f"{sv[-1]:.3g} < {self.singular_tol:g}) at t = {t:.6g} s; pass damping= "
                    "to use damped least squares")
            lam2 = self.damping**2
            qdot = J.T @ np.linalg.solve(J @ J.T + lam2 * np.eye(3), u)
            damped = True
        else:
            qdot = np.linalg.solve(J, u)
        return Command(qdot, e, e_F, float(sv[-1]), damped)

    def _compiled(self):
        r"""casadi Function ``(t, q) -> (qdot, det J)`` of the same law (fast path), or
        ``None`` when the curve, timing or robot has no symbolic form."""
        cache = self.__dict__.get("_fn_cache")
        if cache is not None:
            return cache[0]
        fn = None
        if (self.symbolic_position is not None and hasattr(self.curve, "symbolic")
                and hasattr(self.timing, "symbolic")):
            import casadi as ca

            t, q, s = ca.SX.sym("t"), ca.SX.sym("q", 3), ca.SX.sym("s")
            c = self.curve.symbolic(s)
            d1 = ca.jacobian(c, s)
            d2 = ca.jacobian(d1, s)
            d3 = ca.jacobian(d2, s)
            s_t, sd_t = self.timing.symbolic(t)
            sub = lambda e: ca.substitute(e, s, s_t)  # noqa: E731
            c, d1, d2, d3 = sub(c), sub(d1), sub(d2), sub(d3)
            speed = ca.norm_2(d1)
            cr = ca.cross(d1, d2)
            crn = ca.norm_2(cr)
            tt, bb = d1 / speed, cr / crn
            nn = ca.cross(bb, tt)
            R = ca.horzcat(tt, nn, bb)
            w = sd_t * speed * (ca.dot(cr, d3) / crn**2 * tt + crn / speed**3 * bb)
            p = self.symbolic_position(q)
            J = ca.jacobian(p, q)
            e = c - p
            u = d1 * sd_t - ca.cross(w, e) + ca.mtimes(R, ca.mtimes(
                ca.diag(ca.DM(self.gains)), ca.mtimes(R.T, e)))
            fn = ca.Function("frenet_law", [t, q], [ca.solve(J, u), ca.det(J)])
        object.__setattr__(self, "_fn_cache", (fn,))
        return fn

    def __call__(self, t: float, q) -> np.ndarray:
        r"""Commanded :math:`\dot q` (compiled casadi law when available).

        Raises
        ------
        InvalidInputError
            Non-finite ``t`` or ``q``, or ``q`` of the wrong size.
        """
        q = np.asarray(q, dtype=float).reshape(-1)
        if not (np.isfinite(t) and np.all(np.isfinite(q))):
            raise InvalidInputError(f"t, q: need finite numbers, got t={t!r}, q={q.tolist()}")
        fn = self._compiled()
        if fn is None:
            return self.command(t, q).qdot
        qdot, det = fn(t, q)
        det = float(det)
        # |det J| <= sigma_min * sigma_max^2: a cheap screen before the exact test
        if abs(det) < self.singular_tol * 10.0:
            return self.command(t, q).qdot
        return np.asarray(qdot).ravel()
