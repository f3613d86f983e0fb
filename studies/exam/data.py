r"""The exam of February 16, 2024 (Robotics 1) as data.

This module is the only place where the exam's numbers are typed in: they are
the *problem statements* (lengths, angles, bounds), never the answers.
"""

from __future__ import annotations

import numpy as np

# Exercise 1: two planar cameras and a PPR robot (lengths in metres).
EX1 = dict(ell=0.5, L=0.4, H=0.8, alpha1=np.pi / 3, alpha2=2 * np.pi / 3,
           f1=10e-3, f2=12e-3, d1=6e-3, d2=-2e-3)

# Exercise 2: cylindrical robot; items chosen by the report (issue 2).
EX2 = dict(q_s=(np.pi / 6, 0.5, 0.0), p_d=(0.3, -0.4, 0.5),
           limits=((-5 * np.pi / 6, 5 * np.pi / 6), (0.0, 1.0), (0.1, 1.0)))

# Exercise 3: 2R arm, rest-to-rest from A to B with Cartesian tangents.
EX3 = dict(l1=2.0, l2=1.0, A=(0.0, 1.0), B=(3.0, 0.0), dp_A=(5.0, 0.0),
           dp_B=(0.0, -1.0), T=2.0, V=(2.0, 3.0),
           accel_cases={"10": (10.0, 10.0), "50": (50.0, 50.0)})

# Exercise 4: 3R spatial arm on a helix.
EX4 = dict(d1=0.7, a2=0.5, a3=0.5, r=0.5, h0=0.2, h=0.4, v=1.0, t_end=3.0,
           q0=(0.0, np.pi / 6, -np.pi / 2), K=(2.0, 5.0, 5.0))

# Numbers printed in the exam's solution, used only for the side-by-side table
# in exam.md and for the tests' comparison; never fed to the library.
PRINTED = {
    "exercise1": {"A": [[-0.000196, 0.011660], [0.012, -0.002]],
                  "b": [0.009116, -0.000024], "c2_p": [0.1287, 0.7840],
                  "c1_p": [-0.6423, 1.0806], "b_p": [1.0146, -0.2966],
                  "alpha_d": -2.4553, "q": [1.4014, 0.0902, -2.4553]},
    "exercise2": {"det_J": "q3"},
    "exercise3": {"q_A": [1.5708, 3.1416], "q_B": [0.0, 0.0], "dq_A": [-2.5, 2.5],
                  "dq_B": [-0.3, -0.1],
                  "coefficients": [[1.5708, 3.1416], [-2.5, 2.5], [0.5876, -14.3248],
                                   [0.3416, 8.6832]],
                  "max_abs_dq_ds": [2.5, 5.3773], "s_at_max": [0.0, 0.5499],
                  "tau_star": 0.5333, "exam_check_qdot2": 4.0150, "T_star_exam": 2.6886,
                  "sdot_max_T_star": 0.5579, "peak_qdot2_T_star": 2.9903,
                  "s_at_min_abs_dp_ds": 0.2},
    "exercise4": {"p0": [0.6830, 0.0, 0.5170], "pd0": [0.5, 0.0, 0.2],
                  "e0": [-0.1830, 0.0, -0.3170],
                  "dist_lowest": 0.7071, "dist_highest": 0.8602,
                  "J0": [[0, 0.1830, 0.4330], [0.6830, 0, 0], [0, 0.6830, 0.2500]],
                  "omega": [0, 0, 6.2832],
                  "RF0": [[0, -1, 0], [0.9920, 0, -0.1263], [0.1263, 0, 0.9920]],
                  "gain_base_frame": [[5, 0, 0], [0, 2.0479, -0.3759], [0, -0.3759, 4.9521]],
                  "qdot0": [2.7416, 2.4967, 1.0580]},
}


def exam_helix():
    r"""The helix of exercise 4 as a :class:`planning.tracking.curves.Helix`."""
    from planning.tracking.curves import Helix

    d = EX4
    return Helix(d["r"], d["h0"], d["h"], s_end=d["v"] * d["t_end"])
