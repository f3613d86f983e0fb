r"""Markdown helpers shared by the exam, the comparison, the sweeps and the report.

Numbers are written for people: :func:`num` chooses significant digits (never a numpy
repr), :func:`fmt` fixes the decimals (the exam's side-by-side tables compare printed
digits). :func:`md_table` escapes its cells, so a ``|`` inside a cell (``|dp/ds|``) can
not break the table. :func:`figure_links` writes each figure with its caption (read
from the PNG itself, see :func:`studies.plotting.save`).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np


def _is_number(x) -> bool:
    return isinstance(x, (int, float, np.floating, np.integer)) and not isinstance(
        x, (bool, np.bool_))


def num(x, sig: int = 4, unit: str = "", zeros: bool = False) -> str:
    r"""A number (or a vector of them) for people: ``sig`` significant digits, plain
    notation between 1e-3 and 1e6, ``1.2e-6`` outside, ``n/a`` for None/NaN; trailing
    zeros dropped unless ``zeros``; ``unit`` is appended after a space."""
    if x is None:
        return "n/a"
    if isinstance(x, (list, tuple, np.ndarray)):
        body = "(" + ", ".join(num(v, sig, zeros=zeros) for v in x) + ")"
        return f"{body} {unit}".rstrip()
    if isinstance(x, (bool, np.bool_)):
        return "yes" if x else "no"
    if not _is_number(x):
        return str(x)
    v = float(x)
    if not math.isfinite(v):
        return "n/a" if math.isnan(v) else ("inf" if v > 0 else "-inf")
    if v == 0:
        s = "0"
    elif 1e-3 <= abs(v) < 1e6:
        decimals = max(0, sig - 1 - int(math.floor(math.log10(abs(v)))))
        s = f"{v:.{decimals}f}"
        if "." in s and not zeros:
            s = s.rstrip("0").rstrip(".")
    else:
        m, e = f"{v:.{max(0, sig - 1)}e}".split("e")
        if "." in m and not zeros:
            m = m.rstrip("0").rstrip(".")
        s = f"{m}e{int(e)}"
    return f"{s} {unit}".rstrip()


def fmt(x, digits: int = 4) -> str:
    r"""Format a number, vector or matrix with ``digits`` decimals (vectors in
    parentheses, matrices as rows separated by semicolons)."""
    if isinstance(x, np.ndarray):
        x = x.tolist()
    if isinstance(x, (list, tuple)):
        if x and all(isinstance(v, (list, tuple, np.ndarray)) for v in x):
            return "[" + "; ".join(fmt(v, digits)[1:-1] for v in x) + "]"
        return "(" + ", ".join(fmt(v, digits) for v in x) + ")"
    if isinstance(x, (bool, np.bool_)):
        return "yes" if x else "no"
    if _is_number(x):
        s = f"{float(x):.{digits}f}"
        return s[1:] if s.startswith("-") and float(s) == 0 else s
    return str(x)


def escape_cell(c) -> str:
    r"""A table cell: ``|`` escaped, newlines as spaces."""
    return str(c).replace("\n", " ").replace("|", "\\|")


def md_table(header, rows) -> str:
    r"""A Markdown table; every cell (header included) is escaped by :func:`escape_cell`."""
    out = ["| " + " | ".join(escape_cell(h) for h in header) + " |",
           "|" + "---|" * len(header)]
    out += ["| " + " | ".join(escape_cell(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def figure_md(path: Path, caption: str = "", folder: str = "figures") -> str:
    r"""One figure: the image and, on the next paragraph, its caption in italics."""
    path = Path(path)
    img = f"![{path.stem}]({folder}/{path.name})"
    cap = caption.replace("\\", "\\\\").replace("*", "\\*").replace("\n", " ")
    return f"{img}\n\n*{cap}*" if caption else img


def figure_links(figs) -> list[str]:
    r"""The figures written to ``DIR/figures/``, each with its caption, separated by
    blank lines (items of a list to join with newlines)."""
    from studies.plotting import caption_of

    out = []
    for f in figs:
        out += [figure_md(f, caption_of(f)), ""]
    return out


def strip_title(md: str) -> str:
    r"""Drop a document's own title and demote its headings below a report's ``##``."""
    lines = md.splitlines()
    lines = lines[1:] if lines and lines[0].startswith("# ") else lines
    return "\n".join("#" + ln if ln.startswith("#") else ln for ln in lines)
