r"""Run a registered sweep by name, then its figures and summary (``NAME.md``)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from studies.markdown import figure_links
from studies.sweeps.engine import SweepSummary, load_csv, run_sweep
from studies.sweeps.registry import STUDIES, Study


@dataclass(frozen=True)
class SweepOutput:
    r"""The engine's summary, the text of ``NAME.md`` and the figures ("" and [] when
    figures were not asked for or the sweep was interrupted)."""

    summary: SweepSummary
    markdown: str = ""
    figures: list = field(default_factory=list)


def run_named(name: str, out: Path, *, points: int | None = None, workers: int | None = None,
              scheduler: str | None = None, progress: bool = True,
              figures: bool = True) -> SweepOutput:
    study = STUDIES[name]
    space = study.space(points or study.default_points)
    summary = run_sweep(name, space, out, fn=study.fn, columns=study.columns,
                        workers=workers, scheduler=scheduler, progress=progress)
    if figures and not summary.interrupted:
        figs, md = write_summary(study, out)
        return SweepOutput(summary, md, figs)
    return SweepOutput(summary)


def write_summary(study: Study, out: Path) -> tuple[list[Path], str]:
    r"""Figures beside the CSV and ``NAME.md`` with the summary table; returns both."""
    out = Path(out)
    rows = load_csv(out / f"{study.name}.csv")
    baseline = None if study.baseline is None else study.fn(dict(study.baseline), {})
    figs, table = study.figures(rows, out / "figures", baseline)
    md = (f"# Sweep `{study.name}`\n\n{study.description}; {len(rows)} rows.\n\n" + table
          + "\n\n" + "\n".join(figure_links(figs)) + "\n")
    (out / f"{study.name}.md").write_text(md)
    return figs, md
