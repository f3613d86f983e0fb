r"""matplotlib set up once for the studies (Agg backend, readable sizes) and one way
to save a figure with its caption.

The caption travels inside the PNG (its ``Description`` text chunk) as well as in
memory, so :func:`caption_of` finds it for any figure written by :func:`save`, also
in another process (the sweeps draw after their workers finish) or a later run.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from studies.palette import JOINT_COLORS  # noqa: E402

COLORS = JOINT_COLORS      # joint i -> colour (kept for older callers)

plt.rcParams.update({
    "font.size": 10, "axes.titlesize": 10.5, "axes.labelsize": 10, "legend.fontsize": 8.5,
    "xtick.labelsize": 9, "ytick.labelsize": 9, "axes.grid": True, "grid.alpha": 0.3,
    "axes.spines.top": False, "axes.spines.right": False, "legend.frameon": False,
    "figure.dpi": 100, "savefig.dpi": 110, "lines.linewidth": 1.5,
})

_CAPTIONS: dict[str, str] = {}


def save(fig, path: Path, dpi: int = 110, caption: str = "", tight: bool = True) -> Path:
    r"""Write ``fig`` to ``path`` (creating the folder) as PNG with ``caption`` (what to
    see in it) stored in the file, and close it; ``tight=False`` keeps a layout the
    caller already made (room for a figure legend)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if tight:
        fig.tight_layout()
    fig.savefig(path, dpi=dpi, metadata={"Description": caption} if caption else None)
    plt.close(fig)
    if caption:
        _CAPTIONS[str(path.resolve())] = caption
    return path


def caption_of(path: Path) -> str:
    r"""The caption :func:`save` stored for ``path`` ("" if none)."""
    path = Path(path)
    key = str(path.resolve())
    if key in _CAPTIONS:
        return _CAPTIONS[key]
    try:
        from PIL import Image

        with Image.open(path) as im:
            return str(im.info.get("Description", ""))
    except (OSError, ImportError):
        return ""


__all__ = ["plt", "save", "caption_of", "COLORS"]


def plot_profiles(result, bounds, *, n: int = 600, title: str | None = None):
    r"""Joint positions, velocities and accelerations of a result's trajectory against time,
    with the bounds drawn: one column per quantity, one line per joint, axes with units.

    Parameters
    ----------
    result : planning.results.MinTimeResult or Trajectory
        A result with a trajectory (``result.trajectory``), or a trajectory itself.
    bounds : planning.bounds.JointBounds
        Drawn as dashed lines at :math:`\pm V_i` and :math:`\pm A_i` (finite ones).
    n : int
        Samples in time.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ValueError
        If the result has no trajectory (a failed solve or an infimum).
    """
    import numpy as np

    from studies.palette import BOUND, JOINT_COLORS, JOINT_STYLES

    traj = getattr(result, "trajectory", result)
    if traj is None:
        raise ValueError(f"result: {getattr(result, 'method', 'result')} has no trajectory "
                         f"(status {getattr(result, 'status', '?')})")
    t = np.linspace(0.0, traj.duration, n)
    data = [traj(t, k) for k in range(min(3, traj.max_order + 1))]
    labels = ("position q [rad]", "velocity dq/dt [rad/s]", "acceleration d2q/dt2 [rad/s^2]")
    lims = (None, bounds.v, bounds.a)
    fig, axes = plt.subplots(1, len(data), figsize=(4.2 * len(data), 3.4), sharex=True)
    for k, ax in enumerate(np.atleast_1d(axes)):
        for j in range(traj.dof):
            c = JOINT_COLORS[j % len(JOINT_COLORS)]
            ax.plot(t, data[k][:, j], color=c, ls=JOINT_STYLES[(j // len(JOINT_COLORS))
                                                               % len(JOINT_STYLES)],
                    label=f"joint {j + 1}")
            if lims[k] is not None and np.isfinite(lims[k][j]):
                for sg in (1, -1):
                    ax.axhline(sg * lims[k][j], **{**BOUND, "color": c}, alpha=0.6)
        ax.set_xlabel("time t [s]")
        ax.set_ylabel(labels[k])
    np.atleast_1d(axes)[0].legend(fontsize=8)
    name = getattr(result, "method", "trajectory")
    fig.suptitle(title or f"{name}: T = {traj.duration:.4g} s (dashed: the bounds)")
    fig.tight_layout()
    return fig
