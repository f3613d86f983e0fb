r"""Deprecated alias of :mod:`studies.exam.exercise4` (the tracking items moved there).

Kept only until ``tests/planning`` and ``tests/benchmarks`` take the exam from the
``tests/conftest.py`` fixtures; delete it then.
"""

from studies.exam.exercise4 import exam_printed_law, exam_tracker

__all__ = ["exam_printed_law", "exam_tracker"]
