r"""The comparison's interface (method names, JSON keys) and its verdicts."""

import json

import pytest

from studies.compare.methods import METHODS
from studies.compare.run import Comparison, write_outputs
from studies.exam.data import EX3

REQUIRED = ["exam-uniform-scaling", "uniform-scaling-cubic", "uniform-scaling-quintic",
            "uniform-scaling-trapezoidal", "fixed-path-velocity-closed-form",
            "fixed-path-phase-plane", "toppra-velocity", "toppra-vel-acc",
            "casadi-fixed-path-velocity", "casadi-fixed-path-vel-acc", "casadi-free-path",
            "ruckig-path", "ruckig-joint-space", "bang-bang-bound"]


@pytest.fixture(scope="module")
def data(exam_comparison):
    return exam_comparison


def test_rows_and_keys(data, tmp_path):
    assert isinstance(data, Comparison)
    rows = {r["method"]: r for r in data.json["rows"]}
    assert set(REQUIRED) <= set(rows)
    assert set(REQUIRED) <= {n for m in METHODS for n in m.names}
    out = write_outputs(data, tmp_path, figures=False)
    js = json.loads((tmp_path / "compare.json").read_text())
    assert list(js) == ["rows", "velocity", "accel", "jerk", "references", "cone_default"]
    assert js["velocity"] == list(EX3["V"]) and js["accel"] == list(EX3["accel_cases"]["10"])
    for r in js["rows"]:
        assert {"method", "T", "verified", "solve_time_s"} <= set(r)
    assert (tmp_path / "compare.csv").read_text().startswith("method,")
    assert "| method |" in (tmp_path / "compare.md").read_text() == out.markdown


def test_trajectories_beside_not_inside_the_json(data):
    assert not any(k.startswith("_") for k in data.json)
    rows = {r["method"]: r for r in data.json["rows"]}
    for name, (traj, _) in data.trajectories.items():
        assert rows[name]["T"] == traj.duration or name.endswith("-scaled") or \
            abs(rows[name]["T"] - traj.duration) < 1e-9 * traj.duration, name
    assert "bang-bang-bound" not in data.trajectories


def test_verdicts(data):
    rows = {r["method"]: r for r in data.json["rows"]}
    assert rows["fixed-path-phase-plane"]["verified"] is True
    assert rows["casadi-free-path"]["verified"] and rows["casadi-free-path"]["tangents_honoured"]
    assert rows["ruckig-joint-space"]["tangents_honoured"] is False
    assert "STRAIGHT" in rows["ruckig-joint-space"]["path"]
    assert "velocity jumps" in rows["fixed-path-velocity-closed-form"]["note"]
    for m in ("toppra-velocity", "toppra-vel-acc", "casadi-fixed-path-velocity",
              "casadi-fixed-path-vel-acc"):
        assert rows[m]["verified"] is True, m                 # repaired default outputs
        assert 1 <= rows[m]["ratio_to_reference"] < 1 + 1e-3, m
        assert m + "-raw" in rows, m                          # the cost of repair is shown
        assert rows[m]["T"] >= rows[m + "-raw"]["T"] - 1e-12, m
    assert rows["casadi-free-path"]["T"] >= rows["bang-bang-bound"]["T"]


def test_jerk_rows_bracketed(data):
    r"""fixed-path-jerk between the V+A time and ruckig; the piecewise ruckig row verified,
    slower than the jerk optimum and within 25 % of its converged estimate (issue 12)."""
    rows = {r["method"]: r for r in data.json["rows"]}
    jerk, one, pw = rows["fixed-path-jerk"], rows["ruckig-path"], rows["ruckig-path-piecewise"]
    va = rows["fixed-path-phase-plane"]["T"]
    assert jerk["verified"] and one["verified"] and pw["verified"]
    assert va < jerk["T"] < pw["T"] <= one["T"]
    assert jerk["reference"] <= jerk["T"] < 1.002 * jerk["reference"]   # default N: < 0.2 %
    assert pw["T"] <= 1.25 * jerk["reference"], pw["note"]
    assert "certified" in pw["note"]


def test_jerk_converged_estimate(data):
    r"""The fixed-path-jerk row's reference: Richardson on the refined grids N = 100, 200,
    400 (studies.compare.methods.JERK_CONVERGENCE_NS; order 2.02: 1.7405247), within 1e-4
    of 1.74052 s (tests/planning/test_jerk.py T_JERK_EXAM; second route, measured once: the
    uniform grids N = 200, 400, 800 extrapolate to 1.7405222, 1.4e-6 apart)."""
    rows = {r["method"]: r for r in data.json["rows"]}
    jerk = rows["fixed-path-jerk"]
    assert "refined grids N = (100, 200, 400)" in jerk["note"] and "fitted order" in jerk["note"]
    order = float(jerk["note"].split("fitted order ")[1].split(",")[0])
    assert 1.7 < order < 2.3
    assert jerk["reference"] < jerk["T"]
    assert abs(jerk["reference"] / 1.74052 - 1) < 1e-4
