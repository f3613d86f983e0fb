r"""matplotlib set up once for the studies (Agg backend) and one way to save a figure."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLORS = ("tab:blue", "tab:red", "tab:green")


def save(fig, path: Path, dpi: int = 100) -> Path:
    r"""Write ``fig`` to ``path`` (creating the folder) as PNG and close it."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


__all__ = ["plt", "save", "COLORS"]
