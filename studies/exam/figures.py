r"""Figures of the exam report (matplotlib, Agg backend; studies only)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from kinematics import JointLimits
from kinematics.robots import cylindrical
from kinematics.workspace import sample_workspace
from planning.bounds import JointBounds
from planning.cartesian import CartesianImage
from planning.paths import straight_path
from planning.references.phase_plane import phase_plane
from planning.references.velocity import min_time_velocity
from planning.timing import cubic_law
from planning.trajectory import PathTrajectory
from studies.exam.data import EX2, EX3
from studies.exam.tangent import tangent_problem
from studies.plotting import COLORS, plt
from studies.plotting import save as _save


def _joint_plot(traj, V, title, path: Path) -> Path:
    t = np.linspace(0, traj.duration, 801)
    q, qd = traj(t, 0), traj(t, 1)
    fig, ax = plt.subplots(1, 2, figsize=(10, 3.6))
    for i in range(q.shape[1]):
        ax[0].plot(t, q[:, i], color=COLORS[i], label=f"q{i + 1}")
        ax[1].plot(t, qd[:, i], color=COLORS[i], label=f"dq{i + 1}/dt")
        ax[1].axhline(V[i], color=COLORS[i], ls="--", lw=0.8)
        ax[1].axhline(-V[i], color=COLORS[i], ls="--", lw=0.8)
    ax[0].set(xlabel="t [s]", ylabel="q [rad]", title=title)
    ax[1].set(xlabel="t [s]", ylabel="dq/dt [rad/s]", title="velocities and bounds (dashed)")
    for a in ax:
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    return _save(fig, path)


def _cartesian_plot(prob, img, title, path: Path) -> Path:
    s = np.linspace(0, 1, 801)
    p = img(s)
    fig, ax = plt.subplots(figsize=(5, 5))
    th = np.linspace(0, 2 * np.pi, 200)
    for r in (prob.l1 + prob.l2, abs(prob.l1 - prob.l2)):
        ax.plot(r * np.cos(th), r * np.sin(th), color="0.7", lw=0.8)
    ax.plot(p[:, 0], p[:, 1], color="k")
    for pt, d, name in ((prob.A, prob.dp_A, "A"), (prob.B, prob.dp_B, "B")):
        d = np.asarray(d) / np.linalg.norm(d) * 0.4
        ax.annotate("", xy=np.add(pt, d), xytext=pt,
                    arrowprops=dict(arrowstyle="->", color="tab:green"))
        ax.text(pt[0], pt[1], f" {name}")
    ax.set(aspect="equal", xlabel="x [m]", ylabel="y [m]", title=title)
    ax.grid(alpha=0.3)
    return _save(fig, path)


def make_figures(data: dict, out: Path) -> list[Path]:
    r"""Figures 5, 7-14 of the exam (recomputed) and the phase plane; returns the files."""
    figs = []
    # exercise 2c: primary workspace under the joint limits (with D_min, D_max of the report)
    lim = JointLimits(*zip(*EX2["limits"]))
    pts = sample_workspace(cylindrical().position, lim, 4000, seed=1)
    fig, ax = plt.subplots(1, 2, figsize=(9, 4))
    ax[0].scatter(pts[:, 0], pts[:, 1], s=1)
    ax[0].set(aspect="equal", xlabel="x [m]", ylabel="y [m]", title="WS1, top view")
    ax[1].scatter(np.hypot(pts[:, 0], pts[:, 1]), pts[:, 2], s=1)
    ax[1].set(xlabel="radius [m]", ylabel="z [m]", title="WS1, radial section")
    figs.append(_save(fig, out / "ex2_workspace.png"))

    prob = tangent_problem()
    V = np.array(EX3["V"])
    law = cubic_law()
    straight = straight_path(prob.q_A, prob.q_B)
    figs.append(_joint_plot(PathTrajectory(straight, law, EX3["T"]), V,
                            "Fig. 7: straight joint path, T = 2 s", out / "fig07_straight.png"))
    figs.append(_cartesian_plot(prob, CartesianImage(straight, prob.fk, prob.jacobian),
                                "Fig. 8: its Cartesian path (leaves A the wrong way)",
                                out / "fig08_straight_cartesian.png"))
    s = np.linspace(0, 1, 801)
    fig, ax = plt.subplots(1, 2, figsize=(10, 3.6))
    for i in range(2):
        ax[0].plot(s, prob.path(s)[:, i], color=COLORS[i], label=f"q{i + 1}(s)")
        ax[1].plot(s, prob.path(s, 1)[:, i], color=COLORS[i], label=f"q{i + 1}'(s)")
    ax[0].set(xlabel="s", title="Fig. 9: joint path")
    ax[1].set(xlabel="s", title="tangent")
    for a in ax:
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    figs.append(_save(fig, out / "fig09_joint_path.png"))
    figs.append(_cartesian_plot(prob, prob.image, "Fig. 10: Cartesian path of the cubic",
                                out / "fig10_cartesian.png"))
    e3 = data["exercise3"]
    for T, tag, num in ((EX3["T"], "T = 2 s", "11"), (e3["T_star_exam"], "T* (eq. 23)", "13")):
        tau = np.linspace(0, 1, 401)
        fig, ax = plt.subplots(1, 2, figsize=(9, 3.4))
        ax[0].plot(tau * T, law(tau))
        ax[1].plot(tau * T, law(tau, 1) / T)
        ax[0].set(xlabel="t [s]", ylabel="s", title=f"Fig. {num}: timing law, {tag}")
        ax[1].set(xlabel="t [s]", ylabel="ds/dt [1/s]")
        figs.append(_save(fig, out / f"fig{num}_timing.png"))
        figs.append(_joint_plot(PathTrajectory(prob.path, law, T), V,
                                f"Fig. {int(num) + 1}: trajectory, {tag}",
                                out / f"fig{int(num) + 1}_trajectory.png"))
    # phase plane with the velocity limit curve and the reference profiles
    vel = min_time_velocity(prob.path, V)
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(s, vel.sdot(s), color="k", label="velocity limit curve (velocity-only optimum)")
    for key, A in EX3["accel_cases"].items():
        r = phase_plane(prob.path, JointBounds(V, A))
        ax.plot(s, r.profile(s), label=f"optimal ds/dt, A = {key} rad/s^2 (T = {r.T:.4f} s)")
    tau = np.linspace(0, 1, 801)
    ax.plot(law(tau), law(tau, 1) / e3["T_star_exam"], ls="--",
            label="exam's cubic timing at T*")
    ax.set(xlabel="s", ylabel="ds/dt [1/s]", title="Phase plane", ylim=(0, None))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    figs.append(_save(fig, out / "phase_plane.png"))
    figs += tracking_figures(out)
    return figs


def tracking_figures(out: Path) -> list[Path]:
    r"""Exercise 4: Frenet errors (log scale) with the commanded rates, 3D paths, q-dot."""
    from studies.exam.data import EX4
    from studies.exam.exercise4_tracking import exam_simulation

    sim = exam_simulation()
    figs = []
    fig, ax = plt.subplots(figsize=(7, 4))
    for i, (name, k) in enumerate(zip("tnb", EX4["K"])):
        ax.semilogy(sim.t, np.abs(sim.e_F[:, i]), color=COLORS[i], label=f"|e_{name}|")
        ax.semilogy(sim.t, abs(sim.e_F[0, i]) * np.exp(-k * sim.t), color=COLORS[i], ls=":",
                    label=f"|e_{name}(0)| exp(-{k:g} t)")
    ax.set(xlabel="t [s]", ylabel="error [m]", title="Frenet-frame errors vs commanded decay")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    figs.append(_save(fig, out / "ex4_frenet_errors.png"))
    fig = plt.figure(figsize=(6, 5))
    ax = fig.add_subplot(projection="3d")
    ax.plot(*sim.p_d.T, color="k", lw=1, label="desired helix")
    ax.plot(*sim.p.T, color="tab:red", lw=1, label="end effector (simulated)")
    ax.set(xlabel="x [m]", ylabel="y [m]", zlabel="z [m]")
    ax.legend(fontsize=7)
    figs.append(_save(fig, out / "ex4_helix_3d.png"))
    fig, ax = plt.subplots(figsize=(7, 3.5))
    for i in range(3):
        ax.plot(sim.t, sim.qdot[:, i], color=COLORS[i], label=f"dq{i + 1}/dt")
    ax.set(xlabel="t [s]", ylabel="rad/s", title="Joint velocity commands")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    figs.append(_save(fig, out / "ex4_joint_velocities.png"))
    return figs
