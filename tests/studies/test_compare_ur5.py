r"""The UR5 waypoint problem: the reference against toppra at fine grids and as documented."""

import numpy as np
import pytest

from planning import retime, verify
from planning.solvers.toppra_adapter import toppra_min_time
from studies.compare.ur5 import toppra_direct, ur5_problem

#: first-order convergence of toppra's raw time in n (measured: 4.7e-4 at n = 1000,
#: 1.24e-4 at n = 4000): Richardson with order 1 on (n, 4n)
ORDER = 1.0


@pytest.fixture(scope="module")
def problem():
    return ur5_problem()


@pytest.mark.slow
def test_reference_equals_toppra_extrapolated_and_beats_toppra_direct(problem):
    path, robot, V, VA, VAJ, bc = problem
    ref = retime(path, VA)
    assert ref.ok and verify(ref.trajectory, VA, bc).ok
    T1, T4 = (toppra_min_time(path, VA, n=n, repair=False).T for n in (1000, 4000))
    assert T4 > ref.T and T1 > T4                      # from above, converging
    extrapolated = T4 - (T1 - T4) / (4**ORDER - 1)
    assert abs(extrapolated - ref.T) <= 1e-5 * ref.T
    direct = toppra_direct(VA)
    assert direct.ok and ref.T <= direct.T             # no slower than toppra as documented


@pytest.mark.slow
@pytest.mark.parametrize("method", ["toppra", "casadi", "uniform-cubic", "ruckig"])
def test_every_default_output_is_verified(problem, method):
    path, robot, V, VA, VAJ, bc = problem
    b = VAJ if method == "ruckig" else VA
    r = retime(path, b, method)
    assert r.ok and verify(r.trajectory, b, bc).ok, (method, r.message)
    assert r.T >= retime(path, VA).T * (1 - 1e-9)


def test_cartesian_check_of_the_path(problem):
    path, robot, *_ = problem
    p = robot.position(path(np.array(path.breakpoints)))
    assert p.shape == (len(path.breakpoints), 3) and np.all(np.isfinite(p))
    assert np.all(np.linalg.norm(p, axis=1) < 1.0)      # inside the UR5's 850 mm reach
