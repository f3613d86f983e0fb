import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from kinematics import DegenerateGeometryError, InvalidInputError, PlanarCamera, triangulate


@settings(max_examples=80, deadline=None)
@given(st.floats(-1, 1), st.floats(-1, 1), st.floats(0, 2 * np.pi), st.floats(0.3, 2.0),
       st.floats(0.005, 0.05), st.floats(0.005, 0.05))
def test_triangulation_recovers_random_points(x, y, ang, dist, f1, f2):
    target = np.array([x, y])
    # two cameras looking at the target from directions ang and ang + 1 rad
    cams = []
    for k, f in ((0.0, f1), (1.0, f2)):
        look = np.array([np.cos(ang + k), np.sin(ang + k)])       # optical axis z_c
        pos = target - dist * look
        alpha = np.arctan2(look[1], look[0]) + np.pi / 2          # z_c = (s, -c)
        cams.append(PlanarCamera(tuple(pos), alpha, f))
    d = [c.project(target) for c in cams]
    tri = triangulate(cams[0], d[0], cams[1], d[1])
    assume(tri.condition < 1e8)
    assert np.allclose(tri.b_p, target, atol=1e-7)
    # both camera chains give the same base point
    assert np.allclose(cams[0].to_base(tri.c1_p), cams[1].to_base(tri.c2_p), atol=1e-9)


def test_degenerate_cameras():
    c1 = PlanarCamera((0, 0), 0.0, 0.01)
    c2 = PlanarCamera((1, 0), 0.0, 0.01)       # same orientation: rays parallel for d = 0
    with pytest.raises(DegenerateGeometryError, match="parallel"):
        triangulate(c1, 0.0, c2, 0.0)
    with pytest.raises(DegenerateGeometryError, match="behind"):
        c1.project([0.0, 0.5])                  # z_c = (0, -1): this point is behind
    with pytest.raises(InvalidInputError, match="focal"):
        PlanarCamera((0, 0), 0.0, 0.0)
    with pytest.raises(InvalidInputError, match="position"):
        PlanarCamera((0, 0, 0), 0.0, 0.01)


def test_relative_camera_pose_matches_the_exam_formula():
    H, a1, a2 = 0.8, np.pi / 3, 2 * np.pi / 3
    c1, c2 = PlanarCamera((0.4, H), a1, 0.01), PlanarCamera((0.4, -H), a2, 0.012)
    T12 = np.linalg.inv(c1.transform) @ c2.transform
    d = a1 - a2
    expected = np.array([[np.cos(d), 0, -np.sin(d), -2 * H * np.sin(a1)],
                         [0, 1, 0, 0],
                         [np.sin(d), 0, np.cos(d), 2 * H * np.cos(a1)], [0, 0, 0, 1]])
    assert np.allclose(T12, expected)
