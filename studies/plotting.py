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
