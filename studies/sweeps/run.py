r"""Run a registered sweep by name, then its figures and summary."""

from __future__ import annotations

from pathlib import Path

from studies.sweeps.engine import SweepSummary, load_csv, run_sweep
from studies.sweeps.studies import STUDIES


def run_named(name: str, out: Path, *, points: int | None = None, workers: int | None = None,
              scheduler: str | None = None, progress: bool = True,
              figures: bool = True) -> SweepSummary:
    study = STUDIES[name]
    space = study.space(points or study.default_points)
    summary = run_sweep(name, space, out, columns=study.columns, workers=workers,
                        scheduler=scheduler, progress=progress)
    if figures and not summary.interrupted:
        write_summary(name, out)
    return summary


def write_summary(name: str, out: Path) -> tuple[list[Path], str]:
    r"""Figures beside the CSV and ``NAME.md`` with the summary table."""
    from studies.sweeps.figures import FIGURES

    rows = load_csv(Path(out) / f"{name}.csv")
    figs, table = FIGURES[name](rows, Path(out) / "figures")
    md = Path(out) / f"{name}.md"
    md.write_text(f"# Sweep `{name}`\n\n{STUDIES[name].description}; {len(rows)} rows.\n\n"
                  + table + "\n\n" + "\n".join(f"![{f.stem}](figures/{f.name})" for f in figs)
                  + "\n")
    return figs, table
