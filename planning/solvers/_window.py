r"""The monotone stop's window map of the grid solvers' path (see :mod:`._common`): its
width (:func:`window_width`) and the map itself (:class:`StopWindow`).  A module of its
own so that :mod:`._common` needs nothing from :mod:`._arc` (which uses :mod:`._grids`,
which uses :mod:`._common`)."""

from __future__ import annotations

import numpy as np


def window_width(m: int, w: float, el: np.ndarray, er: np.ndarray) -> float:
    r"""``w`` halved until the path's speed along the stop's direction, relative to its
    leading term (:math:`f` of :class:`StopWindow`), is within [1/2, 2] on both sides of the
    window (the map is monotone and :math:`\varphi` stays within [1/2, 2])."""
    eh = er[m + 1] / np.linalg.norm(er[m + 1])
    x = np.linspace(0.0, 1.0, 33)[1:]
    for _ in range(30):
        f = [np.polynomial.polynomial.polyval(sgn * w * x, (np.arange(m + 1, e.shape[0])
                                                            * (e[m + 1:] @ eh)))
             / (np.polynomial.polynomial.polyval(0.0, (m + 1) * (e[m + 1:m + 2] @ eh)))
             for sgn, e in ((-1, el), (1, er))]
        if all(np.all((v >= 0.5) & (v <= 2.0)) for v in f):
            return w
        w *= 0.5
    return w


class StopWindow:
    r"""The map of one monotone stop's window (:mod:`planning.solvers._common`, where
    the choice of map is argued): per side
    (:math:`\pm`), :math:`\sigma - \sigma^* = G(\tau)`, :math:`dG/d\tau =
    \alpha(m+1)\tau^m f(\tau)\varphi(\tau)` with :math:`f = \hat e\cdot q'/(|e_{m+1}|(m+1)
    \tau^m)` the path's speed along the stop's direction :math:`\hat e = e_{m+1}/|e_{m+1}|`
    and :math:`\varphi = 1 + c(|\tau|/w)^{m+1}`, :math:`c = 1/f(\pm w) - 1` (so that
    :math:`d\sigma/ds = 1` at the edges).  ``power``: every side of degree
    :math:`\le m + 1` (f = 1, c = 0), the closed forms of the plain power map."""

    def __init__(self, sc: float, st):
        self.sc, self.st, m, w = sc, st, st.m, st.w
        P = np.polynomial.polynomial
        e1 = st.right[m + 1]
        self.E = float(np.linalg.norm(e1))
        self.eh = e1 / self.E
        self.power = all(not np.any(e[m + 2:]) for e in (st.left, st.right))
        self.side = {}
        am = st.alpha * (m + 1)
        for sgn, e in ((-1, st.left), (1, st.right)):
            Q1 = np.arange(m + 1, e.shape[0])[:, None] * e[m + 1:]    # q' / tau^m
            f = Q1 @ self.eh / (self.E * (m + 1))
            f[0] = 1.0
            c = 0.0 if self.power else 1.0 / P.polyval(sgn * w, f) - 1.0
            phi = np.zeros(m + 2)
            phi[0], phi[-1] = 1.0, sgn * c / w ** (m + 1)
            G = P.polyint(am * np.concatenate([np.zeros(m), P.polymul(f, phi)]))
            dQ = P.polyder(Q1) if Q1.shape[0] > 1 else np.zeros((1, Q1.shape[1]))
            df = P.polyder(f) if f.size > 1 else np.zeros(1)
            N = np.array([P.polysub(P.polymul(dQ[:, i], f), P.polymul(Q1[:, i], df))
                          for i in range(Q1.shape[1])]).T.reshape(-1, Q1.shape[1])
            N = N - np.outer(N @ self.eh, self.eh)        # its e-hat part is exactly 0
            scale = np.max(np.abs(Q1)) * np.max(np.abs(f)) / w
            N[np.abs(N) <= 1e-12 * scale] = 0.0           # rounding of that cancellation
            self.side[sgn] = (Q1, f, phi, G, N, sgn * c * (m + 1) / w ** (m + 1))
        self.hl = w / (m + 1) if self.power else -float(P.polyval(-w, self.side[-1][3]))
        self.hr = w / (m + 1) if self.power else float(P.polyval(w, self.side[1][3]))

    def u_sigma(self, t: float) -> float:
        r""":math:`\sigma - \sigma^*` at :math:`\tau` = ``t``."""
        st = self.st
        if self.power:
            return st.alpha * np.sign(t) * abs(t) ** (st.m + 1)
        return float(np.polynomial.polynomial.polyval(t, self.side[1 if t >= 0 else -1][3]))

    def tau(self, d: np.ndarray) -> np.ndarray:
        r""":math:`\tau` at :math:`\sigma - \sigma^*` = ``d``: :math:`y = \tau K^{1/(m+1)}`,
        :math:`K = G/(\alpha\tau^{m+1})` (:math:`K(0) = 1`), by Newton from the power map's
        inverse, kept inside the side."""
        st = self.st
        m, al = st.m, st.alpha
        y = np.sign(d) * (np.abs(d) / al) ** (1.0 / (m + 1))
        if self.power:
            return y
        P = np.polynomial.polynomial
        out = y.copy()
        for sgn in (-1, 1):
            sel = (d < 0) if sgn < 0 else (d >= 0)
            if not np.any(sel):
                continue
            K = self.side[sgn][3][m + 1:] / al
            dK = P.polyder(K) if K.size > 1 else np.zeros(1)
            t = np.clip(y[sel], -st.w, 0.0) if sgn < 0 else np.clip(y[sel], 0.0, st.w)
            for _ in range(30):
                k = np.maximum(P.polyval(t, K), 1e-300)
                r = t * k ** (1 / (m + 1)) - y[sel]
                dr = k ** (1 / (m + 1)) + t * P.polyval(t, dK) / ((m + 1) * k ** (m / (m + 1)))
                t = np.clip(t - r / dr, *((-st.w, 0.0) if sgn < 0 else (0.0, st.w)))
                if np.max(np.abs(r)) <= 1e-15 * st.w:
                    break
            out[sel] = t
        return out

    def derivs(self, tau: np.ndarray, order: int) -> np.ndarray:
        r""":math:`d^kq/d\sigma^k` (k = ``order`` 1, 2) at :math:`\tau` (no cancellation: the
        factors :math:`\tau^m` of q' and :math:`dG/d\tau` are divided out analytically)."""
        st = self.st
        m, al, P = st.m, st.alpha, np.polynomial.polynomial
        out = np.zeros((tau.size, self.eh.size))
        for sgn in (-1, 1):
            sel = (tau < 0) if sgn < 0 else (tau >= 0)
            if not np.any(sel):
                continue
            t = tau[sel]
            Q1, f, phi, _, N, dphi = self.side[sgn]
            q1 = P.polyval(t, Q1).T
            fv, pv = P.polyval(t, f), P.polyval(t, phi)
            den = al * (m + 1) * fv * pv
            if order == 1:
                out[sel] = q1 / den[:, None]
                continue
            tt = np.where(np.abs(t) > 0, t, 0.0)
            tg = np.where(np.abs(tt) > 1e-9 * st.w, tt, 1e-9 * st.w)
            nt = sum(N[j] * (tt[:, None] ** (j - m) if j >= m else tg[:, None] ** (j - m))
                     for j in range(N.shape[0]))          # N / tau^m (singular: curved)
            out[sel] = ((nt * pv[:, None] - q1 * (fv * dphi)[:, None])
                        / (den ** 2 * fv * pv)[:, None])
        return out
