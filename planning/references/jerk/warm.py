r"""Warm start and brackets of the jerk-limited NLP.

* the V+A time-optimal motion (a lower bound of the jerk-limited time) from the
  exact phase plane (:mod:`planning.references.phase_plane`);
* the uniformly scaled quintic law (an upper bound, exact);
* the path speed profile :math:`s(t)` of any trajectory along the path, by
  matching the joint-space arc length and projecting :math:`\dot q` on :math:`q'`.

References
----------
.. [1] H. Pham, Q.-C. Pham, "A new approach to time-optimal path parameterization
   based on reachability analysis", IEEE Trans. Robotics 34(3), 645-659, 2018;
   toppra issue "Jerk Limits" (hungpham2511/toppra, 2020).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...bounds import JointBounds
from ...errors import InvalidInputError, PlanningError


@dataclass(frozen=True)
class Profile:
    r"""A path speed profile sampled in time: :math:`t, s, \dot s, \ddot s`."""

    t: np.ndarray
    s: np.ndarray
    sdot: np.ndarray
    sddot: np.ndarray
    source: str = ""

    @property
    def duration(self) -> float:
        return float(self.t[-1])

    def at(self, tq, stretch: float = 1.0):
        r"""States at times ``tq`` of the profile slowed down by ``stretch``."""
        x = np.clip(np.asarray(tq, float) / stretch, 0.0, self.t[-1])
        return (np.interp(x, self.t, self.s), np.interp(x, self.t, self.sdot) / stretch,
                np.interp(x, self.t, self.sddot) / stretch**2)


def profile_of(path, traj, n: int = 2001, source: str = "") -> Profile:
    r"""The path speed profile of a trajectory along ``path`` (arc-length matching)."""
    s0, s1 = path.s_range
    sg = np.linspace(s0, s1, 4 * n)
    qs = path(sg)
    ls = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(qs, axis=0), axis=1))])
    t = np.linspace(0.0, traj.duration, n)
    qt, vt = traj(t, 0), traj(t, 1)
    lt = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(qt, axis=0), axis=1))])
    s = np.interp(lt / lt[-1], ls / ls[-1], sg)
    d1 = path(s, 1)
    nn = np.einsum("ij,ij->i", d1, d1)
    sd_fd = np.gradient(s, t)
    sd = np.where(nn > 1e-12 * nn.max(), np.einsum("ij,ij->i", vt, d1) / np.maximum(nn, 1e-300),
                  sd_fd)
    sd = np.maximum(sd, 0.0)
    # resample sdot(s) on an s grid and rebuild a self-consistent constant-sddot time law
    # (differentiating the interpolated speed in time is too noisy for a warm start)
    sk = np.unique(np.concatenate([np.linspace(s0, s1, 601), path.breakpoints]))
    order = np.argsort(s)
    sdk = np.interp(sk, np.maximum.accumulate(s[order]), sd[order])
    sdk[[0, -1]] = 0.0
    dt = 2 * np.diff(sk) / np.maximum(sdk[1:] + sdk[:-1], 1e-300)
    acc = np.diff(sdk) / np.maximum(dt, 1e-300)
    return Profile(np.concatenate([[0.0], np.cumsum(dt)]), sk, sdk,
                   np.concatenate([acc, acc[-1:]]), source)


def va_reference(path, bounds: JointBounds):
    r"""``(T_VA, Profile, note)`` of the V+A time-optimal motion (the exact phase plane),
    ``T_VA`` None if there is none."""
    from ..phase_plane import phase_plane

    va = JointBounds(bounds.velocity, bounds.acceleration)
    note = "V+A reference (exact phase plane)"
    try:
        r = phase_plane(path, va)
    except (PlanningError, InvalidInputError) as exc:
        return None, None, f"no V+A reference ({type(exc).__name__}: {exc})"
    return r.T, profile_of(path, r.trajectory(), source=note), note


def upper_time(path, bounds: JointBounds) -> float:
    r"""Exact minimum time of the uniformly scaled quintic law: an upper bound."""
    from ...references.uniform_scaling import min_uniform_time
    from ...timing import quintic_law

    return float(min_uniform_time(path, quintic_law(), bounds).T)


def quintic_profile(path, T: float, n: int = 2001) -> Profile:
    r"""The quintic rest-to-rest law of duration ``T`` as a profile."""
    s0, s1 = path.s_range
    L = s1 - s0
    x = np.linspace(0.0, 1.0, n)
    return Profile(x * T, s0 + L * (10 * x**3 - 15 * x**4 + 6 * x**5),
                   L / T * (30 * x**2 - 60 * x**3 + 30 * x**4),
                   L / T**2 * (60 * x - 180 * x**2 + 120 * x**3), "quintic law")
