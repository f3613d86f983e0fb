r"""Exercise 1 of the exam: stereo triangulation (eq. (2)-(8)) and PPR inverse kinematics."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from kinematics import PlanarCamera, ik_ppr, pointing_angle, triangulate
from studies.exam.data import EX1


@dataclass(frozen=True)
class Exercise1:
    r"""``json``: the ``exercise1`` section of ``exam.json``; the two cameras."""

    json: dict
    cameras: tuple


def exercise1() -> Exercise1:
    d = EX1
    cam1 = PlanarCamera((d["L"], d["H"]), d["alpha1"], d["f1"])
    cam2 = PlanarCamera((d["L"], -d["H"]), d["alpha2"], d["f2"])
    tri = triangulate(cam1, d["d1"], cam2, d["d2"])
    # "points toward the origin of the camera frame in C2": the direction
    # from P to that origin, computed in the base frame.
    alpha_d = pointing_angle(tri.b_p, cam2.position)
    sol = ik_ppr([*tri.b_p, alpha_d], d["ell"])
    return Exercise1({"A": tri.A, "b": tri.b, "c2_p": tri.c2_p, "c1_p": tri.c1_p,
                      "b_p": tri.b_p, "b_p_via_c1": cam1.to_base(tri.c1_p),
                      "alpha_d": alpha_d, "alpha_d_deg": np.degrees(alpha_d),
                      "q": sol[0].as_array(), "ik_unique": len(sol) == 1}, (cam1, cam2))
