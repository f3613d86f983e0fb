r"""The command line: every bad argument and unusable output exits 2 with one line before
any work starts; the report stops on Ctrl-C (130) and says what was cut short."""

import os
import socket
import subprocess
import sys
from pathlib import Path

import pytest

from studies.__main__ import main

ROOT = Path(__file__).resolve().parents[2]
ENV = {**os.environ, "PYTHONPATH": os.pathsep.join(
    [str(ROOT), *filter(None, os.environ.get("PYTHONPATH", "").split(os.pathsep))])}


def _closed_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]                 # closed once the socket is


def _bad_cases(tmp):
    f = tmp / "a-file"
    f.write_text("x")
    return {
        "unknown-study": ["sweep", "no-such-study"],
        "points-0": ["sweep", "velocity-bounds", "--points", "0"],
        "points-too-many": ["sweep", "velocity-bounds", "--points", "100000"],
        "points-above-max": ["sweep", "velocity-bounds", "--points", "101"],
        "workers-and-scheduler": ["sweep", "velocity-bounds", "--workers", "2",
                                  "--scheduler", "tcp://x:1"],
        "not-an-address": ["sweep", "velocity-bounds", "--scheduler", "not-an-address"],
        "closed-port": ["sweep", "velocity-bounds", "--out", str(tmp / "o"),
                        "--scheduler", f"tcp://127.0.0.1:{_closed_port()}"],
        "out-is-a-file": ["sweep", "velocity-bounds", "--out", str(f)],
        "out-under-a-file": ["exam", "--out", str(f / "sub")],
        "out-not-writable": ["compare", "--out", "/proc/no-such/dir"],
        "out-empty": ["exam", "--out", ""],
        "accel-one-value": ["compare", "--accel", "1"],
        "accel-huge": ["compare", "--accel", "1e300", "1e300"],
        "jerk-inf": ["compare", "--jerk", "inf", "inf"],
        "accel-nan": ["compare", "--accel", "nan", "1"],
        "accel-negative": ["compare", "--accel", "-1", "5"],
        "repeats-0": ["compare", "--repeats", "0"],
        "repeats-negative": ["compare", "--repeats", "-5"],
        "workers-0": ["report", "--workers", "0"],
        "lost-after-0": ["sweep", "velocity-bounds", "--lost-after", "0"],
        "lost-after-nan": ["sweep", "velocity-bounds", "--lost-after", "nan"],
        "nonsense": ["nonsense"],
    }


CASES = [
    "unknown-study", "points-0", "points-too-many", "points-above-max",
    "workers-and-scheduler", "not-an-address", "closed-port", "out-is-a-file",
    "out-under-a-file", "out-not-writable", "out-empty", "accel-one-value", "accel-huge",
    "jerk-inf", "accel-nan", "accel-negative", "repeats-0", "repeats-negative", "workers-0",
    "lost-after-0", "lost-after-nan", "nonsense"]


@pytest.mark.parametrize("case", CASES)
def test_bad_argument_exits_2_with_one_line_before_work(case, tmp_path, capsys, monkeypatch):
    import studies.compare.run
    import studies.exam.run
    import studies.sweeps.run

    def no_work(*a, **k):
        raise AssertionError("work started")
    for mod, fn in ((studies.exam.run, "run"), (studies.compare.run, "run_comparison"),
                    (studies.sweeps.run, "run_sweep")):
        monkeypatch.setattr(mod, fn, no_work)
    monkeypatch.chdir(tmp_path)
    args = _bad_cases(tmp_path)[case]
    with pytest.raises(SystemExit) as exc:
        main(args)
    err = capsys.readouterr().err
    assert exc.value.code == 2
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    assert not list(tmp_path.glob("*.json")) and not (tmp_path / "results").exists()


def test_bad_arguments_as_a_user_sees_them(tmp_path):
    f = tmp_path / "f"
    f.write_text("x")
    for args in (["sweep", "velocity-bounds", "--out", str(f)],
                 ["compare", "--accel", "1e300", "1e300"],
                 ["sweep", "velocity-bounds", "--scheduler", f"127.0.0.1:{_closed_port()}"]):
        r = subprocess.run([sys.executable, "-m", "studies", *args], cwd=tmp_path, env=ENV,
                           capture_output=True, text=True, timeout=60)
        assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, r.stderr
        assert "Traceback" not in r.stderr


def test_store_refusal_is_one_line_exit_2(tmp_path, capsys):
    (tmp_path / "velocity-bounds.csv").write_text("point,V1\n0,1\n")    # older code's CSV
    assert main(["sweep", "velocity-bounds", "--points", "2", "--out", str(tmp_path),
                 "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "--fresh" in err


# ---------------------------------------------------------------- report
class _Done:
    markdown = "# x\n\nfine"
    errata = ""


def _fake_stages(monkeypatch, stop_at):
    r"""Exam and compare instant; the sweeps return summaries; ``stop_at`` is cut short."""
    import studies.compare.run
    import studies.exam.run
    import studies.sweeps.run
    from studies.sweeps.engine import SweepSummary
    from studies.sweeps.run import SweepOutput

    monkeypatch.setattr(studies.exam.run, "run", lambda out: _Done())
    monkeypatch.setattr(studies.compare.run, "run_comparison", lambda: None)
    monkeypatch.setattr(studies.compare.run, "write_outputs", lambda d, out: _Done())
    monkeypatch.setattr(studies.compare.run, "run_problem", lambda name, out: _Done())
    calls = []

    def run_named(name, out, **kw):
        calls.append(name)
        cut = name == stop_at
        s = SweepSummary(name, Path(out) / f"{name}.csv", 10, 0, 4 if cut else 10, 0, cut,
                         0.1)
        return SweepOutput(s, "" if cut else "# s\n\ntable")
    monkeypatch.setattr(studies.sweeps.run, "run_named", run_named)
    return calls


def test_report_ctrl_c_stops_everything_and_says_so(tmp_path, capsys, monkeypatch):
    calls = _fake_stages(monkeypatch, "tangent-magnitudes")
    assert main(["report", "--out", str(tmp_path), "--no-progress"]) == 130
    out, err = capsys.readouterr()
    assert calls == ["velocity-bounds", "tangent-magnitudes"]        # the rest never ran
    assert len(err.strip().splitlines()) == 1 and "interrupted" in err
    assert [ln.split(":")[0] for ln in out.splitlines()] == \
        ["exam", "compare", "compare --problem ur5-waypoints", "sweep velocity-bounds",
         "sweep tangent-magnitudes"]
    assert all(" s" in ln for ln in out.splitlines())                  # durations
    md = (tmp_path / "REPORT.md").read_text()
    assert "Cut short (interrupted): 4 of 10 points done" in md
    assert "Not run (the report was cut short): sweep `accel-bounds`" in md


def test_report_ctrl_c_outside_a_sweep(tmp_path, capsys, monkeypatch):
    import studies.compare.run
    _fake_stages(monkeypatch, None)

    def boom():
        raise KeyboardInterrupt
    monkeypatch.setattr(studies.compare.run, "run_comparison", boom)
    import signal
    before = signal.getsignal(signal.SIGINT)
    assert main(["report", "--out", str(tmp_path), "--no-progress"]) == 130
    # the caller's SIGINT handler is left as it was (an ignored SIGINT would be inherited
    # by every process started afterwards: the interrupted-sweep tests once failed so)
    assert signal.getsignal(signal.SIGINT) is before
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    md = (tmp_path / "REPORT.md").read_text()
    assert "Not run (the report was cut short): the method comparison, comparison " \
        "`ur5-waypoints`, sweep" in md


def test_report_complete_exits_0(tmp_path, capsys, monkeypatch):
    _fake_stages(monkeypatch, None)
    assert main(["report", "--out", str(tmp_path), "--no-progress"]) == 0
    md = (tmp_path / "REPORT.md").read_text()
    assert "Cut short" not in md and "Not run" not in md
