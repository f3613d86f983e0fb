r"""Fixtures shared by the studies tests."""

import pytest


@pytest.fixture(scope="session")
def exam_comparison():
    r"""One comparison run (1 repeat, one extra cone, the fixed-path-jerk convergence on
    N = 50, 100, 200) shared by the studies tests."""
    from studies.compare.run import run_comparison

    return run_comparison(repeats=1, cones=((30.0, 0.10),), jerk_ns=(50, 100, 200))
