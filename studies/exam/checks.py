r"""The printed-value checks: does a computed value agree with the exam's print?

Used by ``exam.md``'s side-by-side tables and by the tests; the printed values
themselves are :data:`studies.exam.data.PRINTED`.
"""

from __future__ import annotations

import numpy as np

from studies.exam.data import PRINTED
from studies.markdown import fmt


def close_to_printed(value, printed, digits: int) -> bool:
    r"""``value`` rounds to ``printed`` at ``digits`` decimals (elementwise)."""
    a, b = np.asarray(value, float), np.asarray(printed, float)
    return a.shape == b.shape and bool(np.all(np.abs(a - b) <= 0.5 * 10.0**-digits + 1e-12))


def agree(ours, printed, digits: int) -> str:
    r"""The table cell: ``yes``, ``**no** (see errata)`` or ``-`` (not comparable)."""
    try:
        a, b = np.asarray(ours, float), np.asarray(printed, float)
        if a.shape != b.shape:
            return "-"
        return "yes" if close_to_printed(a, b, digits) else "**no** (see errata)"
    except (TypeError, ValueError):
        return "-"


def rows(section: str, data: dict, keys: dict[str, int]) -> list[list[str]]:
    r"""Table rows ``[key, computed, printed, agrees]`` for ``keys`` (name -> digits)."""
    printed = PRINTED.get(section, {})
    out = []
    for key, digits in keys.items():
        if key not in data:
            continue
        p = printed.get(key)
        out.append([f"`{key}`", fmt(data[key], digits),
                    "-" if p is None else fmt(p, digits),
                    "-" if p is None else agree(data[key], p, digits)])
    return out
