r"""The comparison's interface (method names, JSON keys) and its verdicts."""

import json

import pytest

from studies.compare.run import run_comparison, write_outputs

REQUIRED = ["exam-uniform-scaling", "uniform-scaling-cubic", "uniform-scaling-quintic",
            "uniform-scaling-trapezoidal", "fixed-path-velocity-closed-form",
            "fixed-path-phase-plane", "toppra-velocity", "toppra-vel-acc",
            "casadi-fixed-path-velocity", "casadi-fixed-path-vel-acc", "casadi-free-path",
            "ruckig-path", "ruckig-joint-space", "bang-bang-bound"]


@pytest.fixture(scope="module")
def data():
    return run_comparison(repeats=1, cones=((30.0, 0.10),))


def test_rows_and_keys(data, tmp_path):
    rows = {r["method"]: r for r in data["rows"]}
    assert set(REQUIRED) <= set(rows)
    write_outputs(data, tmp_path, figures=False)
    js = json.loads((tmp_path / "compare.json").read_text())
    assert set(js) >= {"rows", "velocity", "accel", "jerk"}
    assert js["velocity"] == [2.0, 3.0] and js["accel"] == [10.0, 10.0]
    for r in js["rows"]:
        assert {"method", "T", "verified", "solve_time_s"} <= set(r)
    assert (tmp_path / "compare.csv").read_text().startswith("method,")
    assert "| method |" in (tmp_path / "compare.md").read_text()


def test_verdicts(data):
    rows = {r["method"]: r for r in data["rows"]}
    assert rows["fixed-path-phase-plane"]["verified"] is True
    assert rows["casadi-free-path"]["verified"] and rows["casadi-free-path"]["tangents_honoured"]
    assert rows["ruckig-joint-space"]["tangents_honoured"] is False
    assert "STRAIGHT" in rows["ruckig-joint-space"]["path"]
    assert "velocity jumps" in rows["fixed-path-velocity-closed-form"]["note"]
    assert rows["toppra-velocity-scaled"]["verified"] is True
    for m in ("toppra-velocity", "toppra-vel-acc", "casadi-fixed-path-vel-acc"):
        assert abs(rows[m]["ratio_to_reference"] - 1) < 2e-4, m
    assert rows["casadi-free-path"]["T"] >= rows["bang-bang-bound"]["T"]
