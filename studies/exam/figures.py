r"""Figures of the exam report (matplotlib, Agg backend; studies only).

They draw the results the exercise modules return; nothing is recomputed here.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from studies.plotting import COLORS, plt
from studies.plotting import save as _save


def _joint_plot(traj, V, title, path: Path, caption: str = "") -> Path:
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
        a.legend(fontsize=8)
    return _save(fig, path, caption=caption)


def _cartesian_plot(prob, img, title, path: Path, caption: str = "") -> Path:
    s = np.linspace(0, 1, 801)
    p = img(s)
    fig, ax = plt.subplots(figsize=(5, 5))
    th = np.linspace(0, 2 * np.pi, 200)
    for r in (prob.l1 + prob.l2, abs(prob.l1 - prob.l2)):
        ax.plot(r * np.cos(th), r * np.sin(th), color="0.7", lw=0.8)
    ax.plot(p[:, 0], p[:, 1], color="k", label="end-effector path")
    for pt, d, name in ((prob.A, prob.dp_A, "A"), (prob.B, prob.dp_B, "B")):
        d = np.asarray(d) / np.linalg.norm(d) * 0.4
        ax.annotate("", xy=np.add(pt, d), xytext=pt,
                    arrowprops=dict(arrowstyle="->", color="#009E73", lw=1.5))
        ax.text(pt[0], pt[1], f" {name}")
    ax.plot([], [], color="0.7", lw=0.8, label="workspace boundaries")
    ax.plot([], [], color="#009E73", lw=1.5, label="required directions at A, B")
    ax.set(aspect="equal", xlabel="x [m]", ylabel="y [m]", title=title)
    ax.legend(loc="lower left", fontsize=7.5)
    return _save(fig, path, caption=caption)


def exercise2_figures(e2, out: Path) -> list[Path]:
    r"""Item c: the primary workspace under the joint limits."""
    pts = e2.workspace
    fig, ax = plt.subplots(1, 2, figsize=(9, 4))
    ax[0].scatter(pts[:, 0], pts[:, 1], s=1, color=COLORS[0])
    ax[0].set(aspect="equal", xlabel="x [m]", ylabel="y [m]", title="WS1, top view")
    ax[1].scatter(np.hypot(pts[:, 0], pts[:, 1]), pts[:, 2], s=1, color=COLORS[0])
    ax[1].set(xlabel="radius sqrt(x^2 + y^2) [m]", ylabel="z [m]", title="WS1, radial section")
    return [_save(fig, out / "ex2_workspace.png", caption=(
        "Exercise 2, item c: points sampled in the primary workspace of the cylindrical "
        "robot under its joint limits, seen from above (left: the limits of joint 1 cut a "
        "sector) and in a radial section (right: the limits of joints 2 and 3 bound "
        "height and reach)."))]


def exercise3_figures(e3, out: Path) -> list[Path]:
    r"""Figures 7-14 of the exam (recomputed by :func:`exercise3`) and the phase plane."""
    prob, V = e3.problem, e3.V
    figs = [_joint_plot(e3.straight, V, "Fig. 7: straight joint path, T = 2 s",
                        out / "fig07_straight.png", caption=(
                            "Exam Fig. 7: the straight joint path with the cubic law, T = 2 s; "
                            "joint positions (left) and velocities against their bounds "
                            "(right, dashed).")),
            _cartesian_plot(prob, e3.straight_image,
                            "Fig. 8: its Cartesian path (leaves A the wrong way)",
                            out / "fig08_straight_cartesian.png", caption=(
                                "Exam Fig. 8: the Cartesian path of the straight joint path; "
                                "it leaves A opposite to the required direction (green "
                                "arrow), the trap that motivates the cubic path with "
                                "tangents."))]
    s = np.linspace(0, 1, 801)
    fig, ax = plt.subplots(1, 2, figsize=(10, 3.6))
    for i in range(2):
        ax[0].plot(s, prob.path(s)[:, i], color=COLORS[i], label=f"q{i + 1}(s)")
        ax[1].plot(s, prob.path(s, 1)[:, i], color=COLORS[i], label=f"dq{i + 1}/ds")
    ax[0].set(xlabel="path parameter s [-]", ylabel="joint position q(s) [rad]",
              title="Fig. 9: joint path")
    ax[1].set(xlabel="path parameter s [-]", ylabel="tangent dq/ds [rad]",
              title="its tangent (eq. (19) differentiated)")
    for a in ax:
        a.legend(fontsize=8)
    figs.append(_save(fig, out / "fig09_joint_path.png", caption=(
        "Exam Fig. 9: the cubic joint path q(s) through A and B with the required tangents "
        "(left) and its derivative dq/ds (right); the peak of |dq2/ds| at s = 0.55 is what "
        "limits the uniform scaling.")))
    figs.append(_cartesian_plot(prob, prob.image, "Fig. 10: Cartesian path of the cubic",
                                out / "fig10_cartesian.png", caption=(
                                    "Exam Fig. 10: the Cartesian path of the cubic: it "
                                    "leaves A and reaches B along the required directions; "
                                    "near s = 0.2 it nearly stops (|dp/ds| = 0.03 m, a "
                                    "near-cusp, not the cusp the exam prints: erratum E2).")))
    for (tag, traj), num in zip(e3.trajectories.items(), ("11", "13")):
        T, law = traj.duration, traj.timing
        tau = np.linspace(0, 1, 401)
        fig, ax = plt.subplots(1, 2, figsize=(9, 3.4))
        ax[0].plot(tau * T, law(tau), color=COLORS[0])
        ax[1].plot(tau * T, law(tau, 1) / T, color=COLORS[0])
        ax[0].set(xlabel="t [s]", ylabel="path parameter s [-]",
                  title=f"Fig. {num}: timing law, {tag}")
        ax[1].set(xlabel="t [s]", ylabel="path speed ds/dt [1/s]", title="its speed")
        figs.append(_save(fig, out / f"fig{num}_timing.png", caption=(
            f"Exam Fig. {num}: the cubic timing law s(t) for {tag} (T = {T:.4f} s) and its "
            "speed, largest at mid-motion.")))
        figs.append(_joint_plot(traj, V, f"Fig. {int(num) + 1}: trajectory, {tag}",
                                out / f"fig{int(num) + 1}_trajectory.png", caption=(
                                    f"Exam Fig. {int(num) + 1}: the joint trajectory for "
                                    f"{tag}; "
                                    + ("joint 2 exceeds its bound (dashed): T = 2 s is too "
                                       "short." if num == "11" else
                                       "joint 2 just touches its bound: the minimum "
                                       "uniform time."))))
    # phase plane with the velocity limit curve and the reference profiles
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(s, e3.velocity_reference.sdot(s), color="k",
            label="velocity limit curve (velocity-only optimum)")
    for key, r in e3.phase_plane.items():
        ax.plot(s, r.profile(s), label=f"optimal ds/dt, A = {key} rad/s^2 (T = {r.T:.4f} s)")
    star = e3.trajectories["T* (eq. 23)"]
    tau = np.linspace(0, 1, 801)
    ax.plot(star.timing(tau), star.timing(tau, 1) / star.duration, ls="--",
            label="exam's cubic timing at T*")
    ax.set(xlabel="path parameter s [-]", ylabel="path speed ds/dt [1/s]",
           title="Phase plane", ylim=(0, 1.6))
    ax.legend(fontsize=7.5)
    figs.append(_save(fig, out / "phase_plane.png", caption=(
        "Phase plane of exercise 3: the velocity limit curve (black; no velocity-feasible "
        "motion lies above it), the time-optimal profiles with acceleration bounds, and the "
        "exam's cubic timing at T*, far below: the area between them is the time the "
        "uniform scaling wastes.")))
    return figs


def exercise4_figures(e4, out: Path) -> list[Path]:
    r"""Frenet errors (log scale) with the commanded rates, 3D paths, joint velocities."""
    sim = e4.simulation
    figs = []
    fig, ax = plt.subplots(figsize=(7, 4))
    for i, (name, k) in enumerate(zip("tnb", e4.gains)):
        ax.semilogy(sim.t, np.abs(sim.e_F[:, i]), color=COLORS[i], label=f"|e_{name}|")
        ax.semilogy(sim.t, abs(sim.e_F[0, i]) * np.exp(-k * sim.t), color=COLORS[i], ls=":",
                    label=f"|e_{name}(0)| exp(-{k:g} t)")
    ax.set(xlabel="t [s]", ylabel="|error component| [m]",
           title="Frenet-frame errors vs commanded decay")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7.5, ncol=2)
    figs.append(_save(fig, out / "ex4_frenet_errors.png", caption=(
        "Exercise 4: each Frenet component of the tracking error of the corrected law "
        "(solid, log scale) lies on its commanded exponential (dotted): the decay rates "
        "are the gains (erratum E4 for the printed signs).")))
    fig = plt.figure(figsize=(6, 5))
    ax = fig.add_subplot(projection="3d")
    ax.plot(*sim.p_d.T, color="k", lw=1, label="desired helix")
    ax.plot(*sim.p.T, color="tab:red", lw=1, label="end effector (simulated)")
    ax.set(xlabel="x [m]", ylabel="y [m]", zlabel="z [m]")
    ax.legend(fontsize=7.5)
    figs.append(_save(fig, out / "ex4_helix_3d.png", caption=(
        "Exercise 4: the desired helix and the simulated end effector, which starts off "
        "the helix at p0 and converges onto it.")))
    fig, ax = plt.subplots(figsize=(7, 3.5))
    for i in range(3):
        ax.plot(sim.t, sim.qdot[:, i], color=COLORS[i], label=f"dq{i + 1}/dt")
    ax.set(xlabel="t [s]", ylabel="joint velocity dq/dt [rad/s]",
           title="Joint velocity commands")
    ax.legend(fontsize=7.5)
    figs.append(_save(fig, out / "ex4_joint_velocities.png", caption=(
        "Exercise 4: the joint velocities the corrected law commands; the transient of the "
        "first second is the error being corrected, then the motion settles to the "
        "helix's periodic pattern.")))
    return figs


def make_figures(results, out: Path) -> list[Path]:
    r"""Every figure of ``exam.md`` from :func:`studies.exam.run.compute`'s results."""
    return (exercise2_figures(results.exercise2, out)
            + exercise3_figures(results.exercise3, out)
            + exercise4_figures(results.exercise4, out))
