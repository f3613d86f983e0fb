r"""Fixtures shared by the studies tests."""

import pytest


@pytest.fixture(scope="session")
def exam_comparison():
    r"""One comparison run (1 repeat, one extra cone) shared by the studies tests."""
    from studies.compare.run import run_comparison

    return run_comparison(repeats=1, cones=((30.0, 0.10),))
