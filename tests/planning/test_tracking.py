import casadi as ca
import numpy as np
import pytest

from kinematics import (
    DegenerateGeometryError,
    InvalidInputError,
    SingularConfigurationError,
    ik_spatial_3r,
)
from kinematics.robots import planar_2r, spatial_3r
from planning.timing import quintic_law
from planning.tracking.curves import Helix, SymbolicCurve, frame_angular_velocity
from planning.tracking.frenet import ConstantSpeed, FrenetTracker, LawTiming
from planning.tracking.simulation import decay_rates, simulate

ROBOT = spatial_3r(0.7, 0.5, 0.5)
HELIX = Helix(0.5, 0.2, 0.4, 3.0)
Q0 = np.array([0.0, np.pi / 6, -np.pi / 2])


def tracker(gains=(2, 5, 5), **kw):
    return FrenetTracker.for_dh(HELIX, ConstantSpeed(1.0), ROBOT, gains, **kw)


def test_frenet_frame_orthonormal_right_handed_along_path():
    s = np.linspace(0, 3, 301)
    R = HELIX.frenet(s)
    assert np.allclose(np.einsum("kji,kjl->kil", R, R), np.eye(3), atol=1e-12)
    assert np.allclose(np.linalg.det(R), 1.0)
    # angular velocity: R-dot = S(w) R, checked by finite differences in s
    h = 1e-6
    Rd = (HELIX.frenet(s[1:-1] + h) - HELIX.frenet(s[1:-1] - h)) / (2 * h)
    w = frame_angular_velocity(HELIX, s[1:-1], np.ones(s.size - 2))
    from kinematics.transforms import skew
    assert np.allclose(Rd, skew(w) @ R[1:-1], atol=1e-6)
    assert np.allclose(w, [0, 0, 2 * np.pi])


def test_symbolic_curve_matches_closed_form_helix():
    sym = SymbolicCurve(lambda s: [0.5 * ca.cos(2 * np.pi * s), 0.5 * ca.sin(2 * np.pi * s),
                                   0.2 + 0.4 * s], (0, 3))
    s = np.linspace(0, 3, 7)
    for order in range(4):
        assert np.allclose(sym(s, order), HELIX(s, order), atol=1e-9)
    assert np.allclose(sym.frenet(s), HELIX.frenet(s))


def test_degenerate_curve_and_bad_gains():
    line = SymbolicCurve(lambda s: [s, 2 * s, 0 * s + 1], (0, 1))
    with pytest.raises(DegenerateGeometryError, match="straight"):
        line.frenet(0.5)
    with pytest.raises(InvalidInputError, match="positive definite"):
        tracker(gains=(2, -5, 5))
    with pytest.raises(InvalidInputError, match="diagonal"):
        tracker(gains=(2, 5))
    with pytest.raises(InvalidInputError, match="square"):
        FrenetTracker.for_dh(HELIX, ConstantSpeed(1.0), planar_2r(1, 1), (1, 1, 1))
    bad = FrenetTracker(HELIX, ConstantSpeed(1.0), lambda q: np.zeros(3),
                        lambda q: np.zeros((3, 2)), (1, 1, 1))
    with pytest.raises(InvalidInputError, match="square"):
        bad.command(0.0, np.zeros(2))


def test_singular_configuration_error_or_damped():
    q_sing = np.array([0.0, 0.3, 0.0])           # stretched arm: s3 = 0
    with pytest.raises(SingularConfigurationError, match="singular"):
        tracker().command(0.0, q_sing)
    c = tracker(damping=0.05).command(0.0, q_sing)
    assert c.damped and np.all(np.isfinite(c.qdot))


def test_compiled_law_equals_numpy_law():
    tr = tracker()
    rng = np.random.default_rng(0)
    for t, q in zip(rng.uniform(0, 3, 10), rng.uniform(-1, 1, (10, 3)) + Q0):
        assert np.allclose(tr(t, q), tr.command(t, q).qdot, atol=1e-10)


def test_closed_loop_decay_rates_within_one_percent():
    sim = simulate(tracker(), Q0, 3.0)
    rates = decay_rates(sim.t, sim.e_F)
    assert np.allclose(rates, [2, 5, 5], rtol=0.01)
    # stronger: each component is exactly its own exponential
    for i, k in enumerate((2, 5, 5)):
        pred = sim.e_F[0, i] * np.exp(-k * sim.t)
        assert np.max(np.abs(sim.e_F[:, i] - pred)) < 1e-7
    assert not sim.damped_used and np.min(np.abs(sim.det_J)) > 0.05


def test_decoupled_components():
    # rates do not depend on the other components' initial values
    for dq in ([0.05, 0.0, 0.0], [0.0, -0.1, 0.2], [0.2, 0.1, -0.1]):
        sim = simulate(tracker(gains=(1, 3, 7)), Q0 + np.array(dq), 2.0, n_out=201)
        for i, k in enumerate((1, 3, 7)):
            pred = sim.e_F[0, i] * np.exp(-k * sim.t)
            assert np.max(np.abs(sim.e_F[:, i] - pred)) < 1e-7


def test_feedforward_alone_tracks_from_the_path():
    q_on = ik_spatial_3r(HELIX(0.0), 0.7, 0.5, 0.5)[1].as_array()
    sim = simulate(tracker(gains=(1e-12, 1e-12, 1e-12)), q_on, 3.0, n_out=301)
    assert np.max(sim.error_norm) < 1e-7


def test_general_timing_law():
    tr = FrenetTracker.for_dh(HELIX, LawTiming(quintic_law(), 3.0, 0.0, 3.0), ROBOT, (2, 5, 5))
    sim = simulate(tr, Q0, 3.0, n_out=301)
    for i, k in enumerate((2, 5, 5)):
        pred = sim.e_F[0, i] * np.exp(-k * sim.t)
        assert np.max(np.abs(sim.e_F[:, i] - pred)) < 1e-6
