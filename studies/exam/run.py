r"""``python -m studies exam``: every answer of the exam computed by the library.

Writes ``DIR/exam.json``, ``DIR/exam.md`` and ``DIR/figures/*.png``.
"""

from __future__ import annotations

from pathlib import Path

from studies.exam.exercise3 import exercise3
from studies.exam.exercise4_tracking import exercise4_tracking
from studies.exam.exercises import exercise1, exercise2, exercise4
from studies.io import write_json


def compute() -> dict:
    r"""All sections of ``exam.json``."""
    return {"exercise1": exercise1(), "exercise2": exercise2(), "exercise3": exercise3(),
            "exercise4": {**exercise4(), **exercise4_tracking()}}


def run(out_dir: Path, *, figures: bool = True) -> dict:
    r"""Compute the report, write ``exam.json``, ``exam.md`` and the figures."""
    from studies.exam.markdown import write_markdown

    data = compute()
    write_json(out_dir / "exam.json", data)
    figs = []
    if figures:
        from studies.exam.figures import make_figures
        figs = make_figures(data, out_dir / "figures")
    write_markdown(data, out_dir / "exam.md", figs)
    return data
