r"""Pytest plugin of the exam ledger: the ``ledger`` marker and an outcome collector.

Each ledger test carries its row as keyword arguments of the ``ledger`` marker
(``id``, ``item``, ``kind``, ``printed``, ``method``, ``expect``, and optionally
``correct``, ``used``, ``erratum``).  :func:`ledger` applies that marker without
a warning even when this plugin is not loaded (plain ``pytest tests/``);
:class:`LedgerCollector` is what :func:`studies.exam.ledger.run_ledger` passes
to ``pytest.main`` to collect every row with its outcome.
"""

from __future__ import annotations

import warnings

import pytest

MARKER = "ledger"
REQUIRED = ("id", "item", "kind", "printed", "method", "expect")
KINDS = ("formula", "claim")
EXPECTS = ("holds", "does not hold")


def ledger(**meta):
    r"""Decorator: mark a test as ledger row ``meta`` (validated here, at import)."""
    missing = [k for k in REQUIRED if not meta.get(k)]
    if missing:
        raise ValueError(f"ledger row {meta.get('id')!r}: missing {missing}")
    if meta["kind"] not in KINDS or meta["expect"] not in EXPECTS:
        raise ValueError(f"ledger row {meta['id']!r}: kind in {KINDS}, expect in {EXPECTS}")
    if meta["expect"] == "does not hold" and not meta.get("correct"):
        raise ValueError(f"ledger row {meta['id']!r}: a row that does not hold needs 'correct'")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", pytest.PytestUnknownMarkWarning)
        return getattr(pytest.mark, MARKER)(**meta)


def pytest_configure(config):
    config.addinivalue_line("markers", f"{MARKER}(id, item, kind, printed, method, expect, "
                            "correct=None, used=None, erratum=None): an exam ledger row")


class LedgerCollector:
    r"""Collects ``(metadata, outcome, message)`` of every ledger-marked test."""

    def __init__(self):
        self.rows: list[dict] = []
        self.errors: list[str] = []

    def pytest_configure(self, config):
        pytest_configure(config)

    def pytest_collection_modifyitems(self, config, items):
        r"""Only ledger rows run (e.g. not the meta-test of ``run_ledger``)."""
        keep = [i for i in items if i.get_closest_marker(MARKER) is not None]
        drop = [i for i in items if i.get_closest_marker(MARKER) is None]
        if drop:
            config.hook.pytest_deselected(items=drop)
            items[:] = keep

    def pytest_collectreport(self, report):
        if report.failed:
            self.errors.append(f"collection of {report.nodeid} failed: {report.longreprtext}")

    @pytest.hookimpl(hookwrapper=True)
    def pytest_runtest_makereport(self, item, call):
        outcome = yield
        rep = outcome.get_result()
        mark = item.get_closest_marker(MARKER)
        if mark is None:
            return
        if rep.when == "call" or (rep.when == "setup" and not rep.passed):
            self.rows.append({**mark.kwargs, "nodeid": item.nodeid,
                              "outcome": "skipped" if rep.skipped else rep.outcome,
                              "message": "" if rep.passed else _short(rep.longreprtext)})


def _short(text: str, n: int = 300) -> str:
    lines = [ln for ln in text.strip().splitlines() if ln.strip()]
    last = lines[-1] if lines else ""
    return last[:n]
