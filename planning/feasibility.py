r"""Exact peak search of joint velocities, accelerations and jerks.

The peak of :math:`|q_i^{(k)}(t)|` is searched piece by piece between the
trajectory's breakpoints: the candidates are the piece ends and the roots of
:math:`q_i^{(k+1)}(t)`.

* Trajectories that give their exact polynomial pieces in time (``time_pieces()``:
  :class:`~planning.trajectory.PathTrajectory` and
  :class:`~planning.trajectory.ProfileTrajectory` on polynomial paths) are searched
  for all pieces and joints at once: the roots of every piece's
  :math:`q_i^{(k+1)}` are the eigenvalues of its companion matrix (one batched
  ``numpy.linalg.eigvals`` per degree), on the piece rescaled to [0, 1].
* ``joint_polynomials(joint)`` (other exact trajectories): the same, one piece at a time.
* Otherwise the local maxima of :math:`|q_i^{(k)}|` are bracketed on a dense sample and
  refined, all brackets of all joints at once, by scipy's elementwise
  ``find_minimum`` (one trajectory evaluation per iteration).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kinematics.errors import InvalidInputError

from .bounds import JointBounds

ORDER_NAMES = {1: "velocity", 2: "acceleration", 3: "jerk"}


@dataclass(frozen=True)
class Peak:
    r"""Peak of :math:`|q_i^{(order)}|`: its value, time [s] and signed value."""

    joint: int
    order: int
    value: float
    t: float
    signed: float


def peak(traj, order: int, joint: int, samples_per_piece: int = 1001) -> Peak:
    r"""Exact peak of :math:`|q_{joint}^{(order)}(t)|` over the whole trajectory."""
    if order < 1 or order > traj.max_order:
        raise InvalidInputError(f"order: must be 1..{traj.max_order}, got {order!r}")
    if not 0 <= joint < traj.dof:
        raise InvalidInputError(f"joint: must be 0..{traj.dof - 1}, got {joint!r}")
    pk = profile_peaks(traj, order, joints=[joint])
    if pk is not None:
        return pk[0]
    tp = _time_pieces(traj)
    if tp is not None:
        return piece_peaks(*tp, order, joints=[joint])[0]
    polys = traj.joint_polynomials(joint) if hasattr(traj, "joint_polynomials") else None
    if polys is not None:
        return _polynomial_peak(polys, order, joint)
    return _sampled_peak(traj, order, joint, samples_per_piece)


def _time_pieces(traj):
    fn = getattr(traj, "time_pieces", None)
    return fn() if fn is not None else None


#: Real roots: imaginary part up to this (on the piece rescaled to [0, 1]).  Generous on
#: purpose: a spurious candidate is a point of the piece like any other (its value cannot
#: exceed the true peak), a discarded near-double root could be the peak.
IMAG_TOL = 1e-6
#: Leading coefficients below this fraction of a row's largest are dropped before the
#: companion matrix is formed (their contribution on [0, 1] is below rounding).
LEAD_TOL = 1e-14


def _deriv(c: np.ndarray, order: int) -> np.ndarray:
    r"""Ascending coefficients along axis 1 of the ``order``-th derivative."""
    for _ in range(order):
        if c.shape[1] == 1:
            return np.zeros_like(c)
        c = c[:, 1:] * np.arange(1, c.shape[1]).reshape((1, -1) + (1,) * (c.ndim - 2))
    return c


def _horner(c: np.ndarray, x: np.ndarray) -> np.ndarray:
    r"""Rows ``c`` ``(r, m)`` ascending, evaluated at ``x`` ``(r, k)``."""
    out = np.zeros(x.shape)
    for j in range(c.shape[1] - 1, -1, -1):
        out = out * x + c[:, j, None]
    return out


def unit_roots(c: np.ndarray) -> np.ndarray:
    r"""Real roots in [0, 1] of every row of ``c`` ``(r, m)`` (ascending coefficients).

    Returns ``(r, m - 1)`` with NaN where there is no root; the roots are the
    eigenvalues of the companion matrices, batched by degree.
    """
    r, m = c.shape
    out = np.full((r, max(m - 1, 1)), np.nan)
    if m < 2:
        return out
    big = np.max(np.abs(c), axis=1)
    live = np.abs(c) > LEAD_TOL * big[:, None]
    deg = np.where(live.any(axis=1), m - 1 - np.argmax(live[:, ::-1], axis=1), 0)
    for d in np.unique(deg):
        if d < 1:
            continue
        rows = np.flatnonzero(deg == d)
        lead = c[rows, d]
        if d == 1:
            z = (-c[rows, 0] / lead)[:, None].astype(complex)
        elif d == 2:                             # stable quadratic formula
            b, c0 = c[rows, 1], c[rows, 0]
            disc = b * b - 4 * lead * c0
            sq = np.sqrt(np.abs(disc))
            re = np.where(disc >= 0, 1.0, 0.0)
            q = -0.5 * (b + np.copysign(sq * re, b))
            with np.errstate(divide="ignore", invalid="ignore"):
                r1 = np.where(disc >= 0, q / lead, -b / (2 * lead))
                r2 = np.where(disc >= 0, np.where(q != 0, c0 / q, 0.0), -b / (2 * lead))
            im = np.where(disc >= 0, 0.0, sq / (2 * np.abs(lead)))
            z = np.stack([r1 + 1j * im, r2 - 1j * im], axis=1)
        else:
            comp = np.zeros((rows.size, d, d))
            comp[:, np.arange(1, d), np.arange(d - 1)] = 1.0
            comp[:, :, -1] = -c[rows, :d] / lead[:, None]
            z = np.linalg.eigvals(comp)
        x = z.real
        ok = (np.abs(z.imag) <= IMAG_TOL) & (x >= -IMAG_TOL) & (x <= 1 + IMAG_TOL)
        out[rows[:, None], np.arange(d)[None, :]] = np.where(ok, np.clip(x, 0.0, 1.0), np.nan)
    return out


def _pmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    r"""Product of batched polynomials ``a`` ``(n, p, dof)`` and ``b`` ``(n, r)``."""
    out = np.zeros((a.shape[0], a.shape[1] + b.shape[1] - 1, a.shape[2]))
    for i in range(b.shape[1]):
        out[:, i:i + a.shape[1]] += a * b[:, i, None, None]
    return out


def profile_peaks(traj, order: int, joints=None) -> list[Peak] | None:
    r"""Exact peaks of a :class:`~planning.trajectory.ProfileTrajectory` on a polynomial path.

    On each interval (split at the path's breakpoints) :math:`t \mapsto s` is monotone
    and :math:`b = \dot s^2` is linear in :math:`s`, so the peaks are searched in
    :math:`s`, rescaled to :math:`z \in [0, 1]`, where the degrees are lower than in
    :math:`t`: :math:`\dot q_i^2 = q_i'^2 b` is extreme where
    :math:`2 q_i'' b + q_i' b' = 0` (or :math:`q_i' = 0`, a zero of :math:`|\dot q_i|`),
    :math:`\ddot q_i = q_i'' b + q_i' \ddot s` where its :math:`z`-derivative vanishes
    (degree :math:`d - 1` and :math:`d - 2` for a path of degree :math:`d`: closed-form
    roots for the cubic paths).  The candidates are the interval ends (one-sided) and
    those roots; the values are computed from the path's polynomials.  None if the
    trajectory has no such pieces.
    """
    fn = getattr(traj, "phase_pieces", None)
    ph = fn() if fn is not None else None
    if ph is None or order not in (1, 2):
        return None
    ta, sa, sb, sd, u, Q = ph                   # Q: q(z) coefficients (n, m, dof)
    n, m, dof = Q.shape
    joints = list(range(dof)) if joints is None else list(joints)
    Q = Q[:, :, joints]
    ds = sb - sa
    b = np.stack([sd * sd, 2 * u * ds], axis=1)                   # b(z), (n, 2)
    q1 = _deriv(Q, 1) / ds[:, None, None]                          # dq/ds in z
    q2 = _deriv(Q, 2) / (ds * ds)[:, None, None]
    if order == 1:
        crit = _pmul(q2, 2 * b) + q1 * (2 * u)[:, None, None]      # (q'^2 b)' / q'
        val = q1
    else:
        val = _pmul(q2, b)
        val[:, :q1.shape[1]] += q1 * u[:, None, None]
        crit = _deriv(val, 1)
    nj = len(joints)
    rows_v = np.moveaxis(val, 2, 1).reshape(n * nj, -1)
    roots = unit_roots(np.moveaxis(crit, 2, 1).reshape(n * nj, -1))
    z = np.concatenate([np.zeros((n * nj, 1)), np.ones((n * nj, 1)),
                        np.nan_to_num(roots, nan=0.0)], axis=1)
    vals = _horner(rows_v, z).reshape(n, nj, -1)
    zz = z.reshape(n, nj, -1)
    if order == 1:
        bz = np.maximum(b[:, None, None, 0] + b[:, None, None, 1] * zz, 0.0)
        vals = vals * np.sqrt(bz)
    flat = np.abs(vals).transpose(1, 0, 2).reshape(nj, -1)
    k = np.argmax(flat, axis=1)
    piece, cand = np.divmod(k, zz.shape[2])
    out = []
    for i, j in enumerate(joints):
        p, c = int(piece[i]), int(cand[i])
        d = zz[p, i, c] * ds[p]                 # s - s_a, then the time it is reached
        tau = 2 * d / (sd[p] + np.sqrt(max(sd[p] ** 2 + 2 * u[p] * d, 0.0))) if d > 0 else 0.0
        v = float(vals[p, i, c])
        out.append(Peak(j, order, abs(v), float(ta[p] + tau), v))
    return out


def piece_peaks(ta, tb, C, order: int, joints=None) -> list[Peak]:
    r"""Exact peaks of :math:`|q_i^{(order)}|` of a piecewise-polynomial trajectory.

    ``ta, tb`` ``(n,)`` the pieces' ends, ``C`` ``(n, m, dof)`` the ascending
    coefficients of :math:`q` in :math:`t - t_a` (``time_pieces()``).  Each piece is
    rescaled to :math:`x = (t - t_a)/(t_b - t_a) \in [0, 1]`; the candidates are
    :math:`x = 0, 1` (one-sided values at the piece's ends) and the real roots in
    [0, 1] of the next derivative, all pieces and joints at once.
    """
    ta, tb = np.asarray(ta, float), np.asarray(tb, float)
    n, m, dof = C.shape
    joints = list(range(dof)) if joints is None else list(joints)
    h = tb - ta
    scale = h[:, None] ** np.arange(m)[None, :]                  # x = (t - t_a) / h
    Cx = C[:, :, joints] * scale[:, :, None]
    F = _deriv(Cx, order) / (h ** order)[:, None, None]           # d/dt = (1/h) d/dx
    G = _deriv(Cx, order + 1)
    nj = len(joints)
    rows_f = np.moveaxis(F, 2, 1).reshape(n * nj, -1)             # row = (piece, joint)
    rows_g = np.moveaxis(G, 2, 1).reshape(n * nj, -1)
    roots = unit_roots(rows_g)
    x = np.concatenate([np.zeros((n * nj, 1)), np.ones((n * nj, 1)),
                        np.nan_to_num(roots, nan=0.0)], axis=1)
    vals = _horner(rows_f, x).reshape(n, nj, -1)
    best = np.abs(vals)
    flat = best.transpose(1, 0, 2).reshape(nj, -1)                # (joint, piece * cand)
    k = np.argmax(flat, axis=1)
    piece, cand = np.divmod(k, x.shape[1])
    out = []
    for i, j in enumerate(joints):
        p, c = int(piece[i]), int(cand[i])
        xc = x.reshape(n, nj, -1)[p, i, c]
        t = float(tb[p]) if c == 1 else float(ta[p] + xc * h[p])
        v = float(vals[p, i, c])
        out.append(Peak(j, order, abs(v), t, v))
    return out


def _best(mask, score, k):
    """Indices of the (at most k) highest-scoring True entries of a 2-D mask."""
    idx = np.argwhere(mask)
    if len(idx) > k:
        idx = idx[np.argsort(-score[mask])[:k]]
    return [tuple(x) for x in idx]


def _sampled_peak(traj, order: int, joint: int, samples_per_piece: int, **kw) -> Peak:
    return _sampled_peaks(traj, order, samples_per_piece, joints=[joint], **kw)[0]


def _sampled_peaks(traj, order: int, samples_per_piece: int = 1001, joints=None,
                   total: int = 20_000, near: float = 2e-3, refine: int = 3) -> list[Peak]:
    r"""Peaks for general trajectories, vectorised over all pieces and joints.

    Every piece is sampled (``min(samples_per_piece, total / pieces)`` points, at
    least 9, strictly inside the piece so that one-sided limits are used).  The sampled
    local maxima of :math:`|f|` within ``near`` (relative) of the sampled maximum (at
    most ``refine`` per joint, the highest first) are refined together, all joints at
    once, by ``scipy.optimize.elementwise.find_minimum`` on :math:`-|f|` (one trajectory
    evaluation per iteration for every bracket); a local maximum at a piece's first or
    last sample is bracketed by that sample, the midpoint to its neighbour and the
    neighbour, or kept as it is when the midpoint is lower (the peak is the piece end).
    """
    joints = list(range(traj.dof)) if joints is None else list(joints)
    bps = np.asarray(traj.breakpoints, dtype=float)
    a, b = bps[:-1], bps[1:]
    keep = b - a > 0
    a, b = a[keep], b[keep]
    m = int(max(9, min(samples_per_piece, total // max(1, a.size))))
    eps = 1e-12 * np.maximum(1.0, b)
    u = np.linspace(0.0, 1.0, m)
    t = ((a + eps)[:, None] + (b - a - 2 * eps)[:, None] * u[None, :])      # (pieces, m)
    F = np.abs(traj(t.ravel(), order).reshape(t.shape + (traj.dof,)))
    cand_t, cand_j = [], []                        # candidate times and their joints
    lo, mid, hi, bj = [], [], [], []               # brackets for the batched refinement
    ends = []                                      # (t_end, t_mid, t_neighbour, joint)
    pad = np.full((t.shape[0], 1), -np.inf)
    for joint in joints:
        af = F[..., joint]
        top = af.max()
        cand_t.append(t.ravel()[np.argmax(af)])
        cand_j.append(joint)
        left = np.concatenate([pad, af[:, :-1]], axis=1)
        right = np.concatenate([af[:, 1:], pad], axis=1)
        loc = (af >= left) & (af >= right) & (af >= (1 - near) * top) & (af > 0)
        for i, k in _best(loc, af, refine):
            if 0 < k < m - 1:
                lo.append(t[i, k - 1]), mid.append(t[i, k]), hi.append(t[i, k + 1])
                bj.append(joint)
            elif m > 1:
                kn = 1 if k == 0 else m - 2
                ends.append((t[i, k], 0.5 * (t[i, k] + t[i, kn]), t[i, kn], joint))
    if ends:
        e = np.array(ends)
        ej = e[:, 3].astype(int)
        fm = np.abs(traj(e[:, 1], order)[np.arange(len(e)), ej])
        fe = np.abs(traj(e[:, 0], order)[np.arange(len(e)), ej])
        for (te, tm, tn, j), vm, ve in zip(ends, fm, fe):
            if vm > ve:                            # the peak is inside: bracket it
                lo.append(min(te, tn)), mid.append(tm), hi.append(max(te, tn)), bj.append(j)
    if lo:
        from scipy.optimize.elementwise import find_minimum

        jj = np.array(bj, dtype=int)

        def neg_abs(x, j):
            x = np.asarray(x, float)
            v = traj(x.ravel(), order)[np.arange(x.size), np.ravel(j)]
            return -np.abs(v).reshape(x.shape)

        res = find_minimum(neg_abs, (np.array(lo), np.array(mid), np.array(hi)),
                           args=(jj,), tolerances={"xrtol": 1e-12, "xatol": 1e-15})
        cand_t.extend(np.where(np.isfinite(res.x), res.x, np.array(mid)).tolist())
        cand_j.extend(bj)
    ct, cj = np.array(cand_t), np.array(cand_j, dtype=int)
    vals = traj(ct, order)[np.arange(ct.size), cj]
    out = []
    for joint in joints:
        sel = np.flatnonzero(cj == joint)
        k = sel[int(np.argmax(np.abs(vals[sel])))]
        out.append(Peak(joint, order, float(abs(vals[k])), float(ct[k]), float(vals[k])))
    return out


def _polynomial_peak(polys, order: int, joint: int) -> Peak:
    """Exact peak for piecewise-polynomial trajectories: roots of the next derivative."""
    best = (-1.0, 0.0, 0.0)
    for a, b, q in polys:
        f, g = q.deriv(order), q.deriv(order + 1)
        cand = [a, b]
        if g.degree() >= 1 and np.any(g.coef != 0):
            cand += [r.real for r in np.atleast_1d(g.roots())
                     if abs(r.imag) <= 1e-9 * max(1.0, abs(r)) and a < r.real < b]
        vals = f(np.array(cand))
        k = int(np.argmax(np.abs(vals)))
        if abs(vals[k]) > best[0]:
            best = (float(abs(vals[k])), float(cand[k]), float(vals[k]))
    return Peak(joint, order, best[0], best[1], best[2])


@dataclass(frozen=True)
class PeakReport:
    r"""Per joint and per derivative order: the peak, its ratio to the bound, the verdict."""

    peaks: dict[int, tuple[Peak, ...]]
    ratios: dict[int, tuple[float, ...]]
    violated: dict[int, tuple[bool, ...]]

    @property
    def feasible(self) -> bool:
        return not any(any(v) for v in self.violated.values())

    def worst_ratio(self, order: int) -> float:
        return max(self.ratios[order])


def peak_report(traj, bounds: JointBounds, tol: float = 1e-9) -> PeakReport:
    r"""Peaks of every joint for each bounded order; violated if ratio > 1 + ``tol``."""
    if bounds.n != traj.dof:
        raise InvalidInputError(f"bounds: {bounds.n} joints for a {traj.dof}-joint trajectory")
    peaks, ratios, violated = {}, {}, {}
    for order in (1, 2, 3):
        lim = bounds.by_order(order)
        if order > 1 and not np.any(np.isfinite(lim)):
            continue
        if order > traj.max_order:
            continue
        prof = profile_peaks(traj, order)
        tp = _time_pieces(traj) if prof is None else None
        polys = [traj.joint_polynomials(j) if hasattr(traj, "joint_polynomials") else None
                 for j in range(traj.dof)] if prof is None and tp is None else None
        if prof is not None:
            pk = tuple(prof)
        elif tp is not None:
            pk = tuple(piece_peaks(*tp, order))
        elif all(p is not None for p in polys):
            pk = tuple(_polynomial_peak(p, order, j) for j, p in enumerate(polys))
        else:
            pk = tuple(_sampled_peaks(traj, order))
        r = tuple(float(p.value / L) for p, L in zip(pk, lim))
        peaks[order], ratios[order] = pk, r
        violated[order] = tuple(x > 1 + tol for x in r)
    return PeakReport(peaks, ratios, violated)
