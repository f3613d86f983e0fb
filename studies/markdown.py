r"""Markdown helpers shared by the exam, the comparison, the sweeps and the report."""

from __future__ import annotations

import numpy as np


def fmt(x, digits: int = 4) -> str:
    r"""Format a number, vector or matrix compactly for Markdown."""
    if isinstance(x, (list, tuple, np.ndarray)):
        return "[" + ", ".join(fmt(v, digits) for v in x) + "]"
    if isinstance(x, (bool, np.bool_)):
        return "yes" if x else "no"
    if isinstance(x, (int, float, np.floating, np.integer)):
        s = f"{float(x):.{digits}f}"
        return s[1:] if s.startswith("-") and float(s) == 0 else s
    return str(x)


def md_table(header, rows) -> str:
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def figure_links(figs) -> list[str]:
    r"""``![stem](figures/name)`` lines for figures written to ``DIR/figures/``."""
    return [f"![{f.stem}](figures/{f.name})" for f in figs]


def strip_title(md: str) -> str:
    r"""Drop a document's own title and demote its headings below a report's ``##``."""
    lines = md.splitlines()
    lines = lines[1:] if lines and lines[0].startswith("# ") else lines
    return "\n".join("#" + ln if ln.startswith("#") else ln for ln in lines)
