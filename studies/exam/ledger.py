r"""The exam ledger: every printed formula and claim of the exam, with its verdict.

:func:`run_ledger` runs the ledger tests (``tests/studies/test_exam_ledger.py``,
one test per row, each carrying its row as a ``ledger`` marker) through pytest
in this process, collects each row with its outcome and writes
``out_dir/exam_ledger.md``.  A test passes when the row's verdict is the one it
declares (``holds``, or ``does not hold`` with the verified correct form), so
the verdicts in the ledger are exactly those the tests establish.

Nothing is printed: pytest's own output is captured and returned.
"""

from __future__ import annotations

import contextlib
import importlib.util
import io
import os
from dataclasses import dataclass, field
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
LEDGER_TESTS = REPO / "tests" / "studies" / "test_exam_ledger.py"
ERRATA = REPO / "docs" / "errata.md"
EXERCISE_TITLES = {"1": "Exercise 1: cameras and the PPR robot",
                   "2": "Exercise 2: the cylindrical robot",
                   "3": "Exercise 3: 2R trajectory planning",
                   "4": "Exercise 4: 3R robot tracking a helix"}


@dataclass
class LedgerResult:
    r"""Rows (marker metadata plus ``outcome`` and ``verdict``), counts, the Markdown
    text and the path written (``None`` when the ledger tests are not available)."""

    rows: list[dict]
    counts: dict
    markdown: str
    path: Path | None
    message: str = ""
    pytest_output: str = field(default="", repr=False)

    @property
    def ok(self) -> bool:
        return self.path is not None and self.counts.get("failed", 0) == 0 \
            and self.counts.get("rows", 0) > 0


def _load_collector(test_file: Path):
    plugin = test_file.parent / "ledger_plugin.py"
    spec = importlib.util.spec_from_file_location("_exam_ledger_plugin", plugin)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.LedgerCollector()


def run_ledger(out_dir, test_file: Path | None = None,
               errata_link: str | None = None) -> LedgerResult:
    r"""Run the ledger tests and write ``out_dir/exam_ledger.md``.

    ``errata_link`` is the relative link of the errata from ``out_dir`` (default: the
    repository's ``docs/errata.md`` relative to ``out_dir``; ``python -m studies exam``
    passes ``"errata.md"``, the copy it writes beside the ledger).

    ``test_file`` defaults to the repository's ``tests/studies/test_exam_ledger.py``
    (another file is used by the meta-test).  If it does not exist (an installed
    package without its tests), nothing is written and the result says so.
    """
    test_file = LEDGER_TESTS if test_file is None else Path(test_file).resolve()
    if not test_file.is_file() or not (test_file.parent / "ledger_plugin.py").is_file():
        msg = (f"exam ledger not generated: {test_file} (and its ledger_plugin.py) not found; "
               "the ledger needs the repository's tests")
        return LedgerResult([], {"rows": 0}, "", None, msg)
    import pytest

    collector = _load_collector(test_file)
    buf = io.StringIO()
    args = [str(test_file), "-q", "-p", "no:cacheprovider", f"--rootdir={REPO}"]
    with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(buf):
        try:
            code = pytest.main(args, plugins=[collector])
        except SystemExit as exc:          # pragma: no cover - pytest usage errors
            code = exc.code
    rows = sorted(collector.rows, key=lambda r: _id_key(r["id"]))
    for r in rows:
        r["verdict"] = r["expect"] if r["outcome"] == "passed" else "test failed"
    counts = _counts(rows)
    counts["collection_errors"] = len(collector.errors)
    counts["exit_code"] = int(code)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / "exam_ledger.md"
    md = ledger_markdown(rows, counts, errata_link=errata_link or _relative_link(out_dir),
                         errors=collector.errors)
    path.write_text(md, encoding="utf-8")
    return LedgerResult(rows, counts, md, path, "", buf.getvalue())


def _id_key(text: str):
    return tuple(int(p) if p.isdigit() else p for p in str(text).split("."))


def _counts(rows: list[dict]) -> dict:
    c = {"rows": len(rows), "formulas": 0, "claims": 0, "holds": 0, "does_not_hold": 0,
         "failed": 0, "formulas_hold": 0, "claims_hold": 0}
    for r in rows:
        kind = "formulas" if r["kind"] == "formula" else "claims"
        c[kind] += 1
        if r["verdict"] == "holds":
            c["holds"] += 1
            c[f"{kind}_hold"] += 1
        elif r["verdict"] == "does not hold":
            c["does_not_hold"] += 1
        else:
            c["failed"] += 1
    return c


def _relative_link(out_dir: Path) -> str:
    try:
        return Path(os.path.relpath(ERRATA, out_dir.resolve())).as_posix()
    except ValueError:                     # different drives (Windows)
        return ERRATA.as_posix()


def cell(text) -> str:
    r"""A Markdown table cell: ``|`` escaped, newlines folded."""
    return " ".join(str(text if text is not None else "").split()).replace("|", r"\|")


def _verdict_cell(r: dict, errata_link: str) -> str:
    if r["verdict"] == "holds":
        v = "holds"
    elif r["verdict"] == "does not hold":
        v = f"**does not hold** -> {r['correct']}"
    else:
        v = f"**TEST FAILED** (declared: {r['expect']}): {r.get('message', '')}"
    if r.get("used"):
        v += f" (exam used: {r['used']})"
    if r.get("erratum"):
        v += f" [{r['erratum']}]({errata_link})"
    return cell(v)


def ledger_markdown(rows: list[dict], counts: dict, errata_link: str = "../docs/errata.md",
                    errors=()) -> str:
    r"""The ledger as Markdown: summary, one table per exercise, closing note."""
    c = counts
    out = ["# Exam ledger: every printed formula and claim, checked", "",
           "Robotics 1, February 16, 2024. One row per equation (numbered or not) and per "
           "factual claim of the worked solution. Each row is a test in "
           "`tests/studies/test_exam_ledger.py`; a test passes when the verdict below is "
           "established (for a row that does not hold: the printed form fails and the correct "
           "form is asserted). Formulas are checked for general inputs (casadi SX, numpy "
           "polynomials on random data) as well as on the exam's numbers.", "",
           "## Summary", "",
           "| rows | formulas | claims | hold | do not hold | tests failed |",
           "|---|---|---|---|---|---|",
           f"| {c['rows']} | {c['formulas']} | {c['claims']} | {c['holds']} | "
           f"{c['does_not_hold']} | {c['failed']} |", ""]
    if errors:
        out += ["**Collection errors:**", ""] + [f"- {cell(e)}" for e in errors] + [""]
    groups: dict[str, list[dict]] = {}
    for r in rows:
        groups.setdefault(str(r["id"]).split(".")[0], []).append(r)
    for ex, rs in groups.items():
        out += [f"## {EXERCISE_TITLES.get(ex, 'Exercise ' + ex)}", "",
                "| id | item | kind | printed | how checked | verdict |",
                "|---|---|---|---|---|---|"]
        out += [f"| {cell(r['id'])} | {cell(r['item'])} | {cell(r['kind'])} | "
                f"{cell(r['printed'])} | {cell(r['method'])} | {_verdict_cell(r, errata_link)} |"
                for r in rs]
        out.append("")
    bad = [r for r in rows if r["verdict"] == "does not hold"]
    errata = sorted({r["erratum"] for r in bad if r.get("erratum")},
                    key=lambda e: (int("".join(ch for ch in e if ch.isdigit()) or 0), e))
    out += ["## Closing note", "",
            f"The ledger has {c['rows']} rows: {c['formulas']} formulas and {c['claims']} "
            f"claims. {c['holds']} hold ({c['formulas_hold']} formulas, {c['claims_hold']} "
            f"claims) and {c['does_not_hold']} do not hold"
            + (f" (errata {', '.join(errata)})" if errata else "")
            + f"; {c['failed']} test(s) failed"
            + (" and their verdicts are not established." if c["failed"] else ".")]
    return "\n".join(out) + "\n"
