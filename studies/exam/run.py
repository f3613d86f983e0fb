r"""``python -m studies exam``: every answer of the exam computed by the library.

Writes ``DIR/exam.json``, ``DIR/exam.md``, ``DIR/errata.md`` (a copy of
``docs/errata.md``, which ``exam.md`` links) and ``DIR/figures/*.png``.
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass, field
from pathlib import Path

from studies.exam.exercise1 import Exercise1, exercise1
from studies.exam.exercise2 import Exercise2, exercise2
from studies.exam.exercise3 import Exercise3, exercise3
from studies.exam.exercise4 import Exercise4, exercise4
from studies.io import write_json

ERRATA = Path(__file__).resolve().parents[2] / "docs" / "errata.md"


@dataclass(frozen=True)
class ExamResults:
    r"""Each exercise's result object (``.json`` plus what its figures draw)."""

    exercise1: Exercise1
    exercise2: Exercise2
    exercise3: Exercise3
    exercise4: Exercise4

    @property
    def json(self) -> dict:
        r"""The content of ``exam.json``."""
        return {"exercise1": self.exercise1.json, "exercise2": self.exercise2.json,
                "exercise3": self.exercise3.json, "exercise4": self.exercise4.json}


@dataclass(frozen=True)
class ExamOutput:
    r"""What ``run`` wrote: the JSON data, the Markdown text, the figures, the errata."""

    json: dict
    markdown: str
    figures: list = field(default_factory=list)
    errata: str = ""
    files: list = field(default_factory=list)


def compute() -> ExamResults:
    return ExamResults(exercise1(), exercise2(), exercise3(), exercise4())


def run(out_dir: Path, *, figures: bool = True) -> ExamOutput:
    r"""Compute the exam, write ``exam.json``, ``exam.md``, ``errata.md`` and the figures."""
    from studies.exam.markdown import exam_markdown

    out_dir = Path(out_dir)
    results = compute()
    data = results.json
    files = [write_json(out_dir / "exam.json", data)]
    figs = []
    if figures:
        from studies.exam.figures import make_figures
        figs = make_figures(results, out_dir / "figures")
    md = exam_markdown(data, figs)
    (out_dir / "exam.md").write_text(md)
    files.append(out_dir / "exam.md")
    errata = ""
    if ERRATA.exists():
        errata = ERRATA.read_text()
        files.append(Path(shutil.copyfile(ERRATA, out_dir / "errata.md")))
    return ExamOutput(data, md, figs, errata, files + figs)
