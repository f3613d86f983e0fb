r"""Run a registered sweep by name, then its figures and summary (``NAME.md``)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from studies.markdown import figure_links
from studies.sweeps.engine import LOST_AFTER, SweepSummary, load_csv, run_sweep
from studies.sweeps.registry import STUDIES, Study


@dataclass(frozen=True)
class SweepOutput:
    r"""The engine's summary, the text of ``NAME.md`` and the figures ("" and [] when
    figures were not asked for or the sweep was interrupted)."""

    summary: SweepSummary
    markdown: str = ""
    figures: list = field(default_factory=list)


#: the most points one sweep may have (``--points`` is refused above it)
MAX_POINTS = 10_000


def toolkit_version() -> str:
    try:
        from importlib.metadata import version
        return version("robokin")
    except Exception:  # noqa: BLE001 - not installed: run from a checkout
        return "unknown"


def space_of(name: str, points: int | None):
    r"""The study's parameter space for ``--points``; ValueError above :data:`MAX_POINTS`."""
    study = STUDIES[name]
    space = study.space(points or study.default_points)
    if space.size > MAX_POINTS:
        raise ValueError(f"--points {points} gives {space.size} points for {name}; at most "
                         f"{MAX_POINTS} (that is --points {max_points(name)})")
    return space


def max_points(name: str) -> int:
    r"""The largest ``--points`` of a study within :data:`MAX_POINTS` points."""
    study = STUDIES[name]
    lo, hi = 1, MAX_POINTS
    while lo < hi:                    # the size grows with --points
        mid = (lo + hi + 1) // 2
        if study.space(mid).size <= MAX_POINTS:
            lo = mid
        else:
            hi = mid - 1
    return lo


def run_named(name: str, out: Path, *, points: int | None = None, workers: int | None = None,
              scheduler: str | None = None, progress: bool = True,
              figures: bool = True, fresh: bool = False,
              retry_errors: bool = False, lost_after: float | None = None) -> SweepOutput:
    r"""Run the sweep (resuming its store; :class:`~studies.sweeps.store.StoreError` if the
    store holds another sweep or is in use), then its figures and ``NAME.md`` if every
    point is done.  ``lost_after``: seconds without a reachable scheduler or without any
    worker before the sweep gives up (default :data:`~studies.sweeps.engine.LOST_AFTER`)."""
    study = STUDIES[name]
    space = space_of(name, points)
    summary = run_sweep(name, space, out, fn=study.fn, columns=study.columns,
                        settings=study.settings, workers=workers, scheduler=scheduler,
                        progress=progress, identity={"version": toolkit_version()}, fresh=fresh,
                        retry_errors=retry_errors,
                        lost_after=LOST_AFTER if lost_after is None else lost_after)
    if figures and summary.complete and not summary.interrupted:
        figs, md = write_summary(study, out)
        return SweepOutput(summary, md, figs)
    return SweepOutput(summary)


def write_summary(study: Study, out: Path) -> tuple[list[Path], str]:
    r"""Figures beside the CSV and ``NAME.md`` with the summary table; returns both."""
    out = Path(out)
    rows = load_csv(out / f"{study.name}.csv")
    baseline = None if study.baseline is None else study.fn(dict(study.baseline),
                                                             study.settings or {})
    figs, table = study.figures(rows, out / "figures", baseline)
    md = (f"# Sweep `{study.name}`\n\n{study.description}; {len(rows)} rows.\n\n" + table
          + "\n\n" + "\n".join(figure_links(figs)) + "\n")
    (out / f"{study.name}.md").write_text(md)
    return figs, md
