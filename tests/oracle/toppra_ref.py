"""toppra reference values (cross-check of the oracle, not used by it)."""
from __future__ import annotations

import numpy as np
import toppra
import toppra.algorithm as algo
import toppra.constraint as constraint
from toppra.interpolator import AbstractGeometricPath

toppra.setup_logging("WARNING") if hasattr(toppra, "setup_logging") else None


class WrappedPath(AbstractGeometricPath):
    """toppra view of our path. toppra fails on 1-DoF paths ("Buffer has wrong number of
    dimensions"), so a 1-DoF path is presented as 2-DoF with a duplicated joint; the caller gives
    that copy a bound 1e6 times looser (it never binds)."""

    def __init__(self, path):
        self.p = path
        self.dup = path.dof == 1

    def __call__(self, s, order=0):
        s = np.asarray(s, float)
        out = np.asarray(self.p(s, order), float).reshape(s.shape + (self.p.dof,))
        return np.concatenate([out, out], axis=-1) if self.dup else out

    @property
    def dof(self):
        return 2 if self.dup else self.p.dof

    @property
    def path_interval(self):
        return np.array(self.p.s_range, float)

    @property
    def waypoints(self):
        return None


def toppra_time(path, V, A, n_grid):
    V = np.asarray(V, float)
    A = np.asarray(A, float)
    wp = WrappedPath(path)
    if wp.dup:
        V = np.concatenate([V, V * 1e6])
        A = np.concatenate([A, A * 1e6])
    V = np.where(np.isfinite(V), V, 1e12)
    pc_vel = constraint.JointVelocityConstraint(np.stack([-V, V], axis=1))
    pc_acc = constraint.JointAccelerationConstraint(np.stack([-A, A], axis=1))
    s0, s1 = path.s_range
    bps = np.asarray(path.breakpoints, float)
    grid = np.unique(np.concatenate([np.linspace(s0, s1, n_grid + 1), bps]))
    inst = algo.TOPPRA([pc_vel, pc_acc], wp, gridpoints=grid, parametrizer="ParametrizeConstAccel")
    traj = inst.compute_trajectory(0, 0)
    if traj is None:
        return float("nan")
    return float(traj.duration)
