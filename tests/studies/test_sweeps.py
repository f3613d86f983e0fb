r"""The sweep engine on a real dask.distributed LocalCluster: streaming, resume, failures,
and the command line's argument errors."""

import csv
import os
import signal
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

import pytest

from kinematics import InvalidInputError
from studies.sweeps.engine import ParameterSpace, load_csv, read_done, run_sweep
from studies.sweeps.registry import STUDIES

ROOT = Path(__file__).resolve().parents[2]
VB = STUDIES["velocity-bounds"]


@pytest.fixture(scope="module")
def cluster():
    from dask.distributed import LocalCluster
    c = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                     dashboard_address=":0", silence_logs=40)
    yield c
    c.close()


def _counts(path):
    rows = list(csv.DictReader(open(path)))
    return Counter(r["point"] for r in rows), rows


def test_space_grid_and_random():
    g = ParameterSpace(grid={"a": [1, 2], "b": [3, 4, 5]})
    assert len(g.points()) == 6 and g.points()[0] == {"point": 0, "a": 1.0, "b": 3.0}
    r = ParameterSpace(random={"x": (1.0, 10.0, "log")}, samples=5, seed=3)
    assert r.points() == ParameterSpace(random={"x": (1.0, 10.0, "log")}, samples=5,
                                        seed=3).points()
    assert all(1 <= p["x"] <= 10 for p in r.points())
    with pytest.raises(InvalidInputError):
        ParameterSpace(grid={"a": [1]}, random={"b": (0, 1, "lin")}, samples=2)
    with pytest.raises(InvalidInputError):
        ParameterSpace(random={"b": (0, 1, "log")}, samples=2)


def test_sweep_on_local_cluster_and_resume(cluster, tmp_path):
    space = VB.space(3)
    s = run_sweep("velocity-bounds", space, tmp_path, fn=VB.fn, columns=VB.columns,
                  scheduler=cluster.scheduler_address, progress=False)
    assert (s.total, s.written, s.failed) == (9, 9, 0)
    counts, rows = _counts(tmp_path / "velocity-bounds.csv")
    assert set(counts) == {str(i) for i in range(9)} and set(counts.values()) == {5}
    assert {"V1", "V2", "method", "T", "verified", "status", "solve_time_s", "error"} <= \
        set(rows[0])
    again = run_sweep("velocity-bounds", space, tmp_path, fn=VB.fn, columns=VB.columns,
                      scheduler=cluster.scheduler_address, progress=False)
    assert again.written == 0 and again.skipped == 9
    assert _counts(tmp_path / "velocity-bounds.csv")[0] == counts


def test_failing_point_is_recorded_and_the_sweep_goes_on(cluster, tmp_path):
    space = ParameterSpace(grid={"V1": [2.0, -1.0], "V2": [3.0]})
    s = run_sweep("velocity-bounds", space, tmp_path, fn=VB.fn, columns=VB.columns,
                  scheduler=cluster.scheduler_address, progress=False)
    assert s.written == 2 and s.failed == 1
    rows = load_csv(tmp_path / "velocity-bounds.csv")
    bad = [r for r in rows if r["V1"] == -1.0]
    assert len(bad) == 1 and bad[0]["status"] == "error" and "velocity" in bad[0]["error"]
    assert len([r for r in rows if r["V1"] == 2.0]) == 5


def test_registry_entries_are_complete_and_picklable():
    import pickle

    assert set(STUDIES) == {"velocity-bounds", "tangent-magnitudes", "accel-bounds",
                            "grid-resolution", "random-tasks"}
    for name, st in STUDIES.items():
        assert st.name == name and st.space(2).points() and st.description
        assert callable(st.figures) and st.default_points > 0
        assert pickle.loads(pickle.dumps(st.fn)) is st.fn        # by reference


def test_engine_does_not_know_the_registry():
    import ast

    import studies.sweeps.engine as engine
    tree = ast.parse(open(engine.__file__).read())
    names = {a.name if isinstance(n, ast.Import) else n.module or ""
             for n in ast.walk(tree) if isinstance(n, (ast.Import, ast.ImportFrom))
             for a in n.names}
    assert not any(n.startswith("studies") for n in names)


def test_summary_from_rows_without_rerunning_points(tmp_path, monkeypatch):
    from studies.sweeps import accel_bounds
    from studies.sweeps.run import write_summary
    st = STUDIES["accel-bounds"]
    rows = [accel_bounds.point(p, {}) for p in st.space(2).points()]
    import csv

    from studies.sweeps.engine import COMMON
    header = ["point", "A", *COMMON, *st.columns]
    with open(tmp_path / "accel-bounds.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        for p, rs in zip(st.space(2).points(), rows):
            for r in rs:
                w.writerow([{**p, **r}.get(c, "") for c in header])

    def boom(*a, **k):
        raise AssertionError("a figure reran a sweep point")
    monkeypatch.setattr(accel_bounds, "point", boom)
    figs, md = write_summary(st, tmp_path)
    assert figs and all(f.exists() for f in figs)
    assert md == (tmp_path / "accel-bounds.md").read_text() and "| method |" in md


def test_torn_last_line_is_dropped(tmp_path):
    p = tmp_path / "x.csv"
    p.write_text("point,a\n0,1\n1,2\n2,")
    assert read_done(p) == {0, 1}
    assert p.read_text().endswith("1,2\n")


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGKILL], ids=["ctrl-c", "kill"])
def test_interrupted_sweep_resumes_every_point_exactly_once(tmp_path, sig):
    cmd = [sys.executable, "-m", "studies", "sweep", "velocity-bounds", "--points", "7",
           "--workers", "1", "--out", str(tmp_path), "--no-progress", "--no-figures"]
    csvp = tmp_path / "velocity-bounds.csv"
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            start_new_session=True)
    deadline = time.time() + 120
    while time.time() < deadline:
        if csvp.exists() and len(read_done(csvp)) >= 5:
            break
        time.sleep(0.1)
    if sig == signal.SIGKILL:
        os.killpg(proc.pid, sig)               # the whole group: main and workers
    else:
        proc.send_signal(sig)
    proc.wait(timeout=60)
    first = read_done(csvp)
    assert 5 <= len(first) < 49
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    counts, _ = _counts(csvp)
    assert set(counts) == {str(i) for i in range(49)}
    assert set(counts.values()) == {5}        # every point once, all its methods


@pytest.mark.parametrize("args", [["sweep", "no-such-study"], ["sweep", "velocity-bounds",
                                  "--points", "0"], ["sweep", "velocity-bounds", "--workers",
                                  "2", "--scheduler", "tcp://x:1"], ["compare", "--accel", "1"],
                                  ["nonsense"]])
def test_bad_arguments_exit_2_with_one_line(args):
    r = subprocess.run([sys.executable, "-m", "studies", *args], cwd=ROOT, capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 2
    assert len(r.stderr.strip().splitlines()) == 1 and "Traceback" not in r.stderr


def test_bad_bounds_in_compare_exit_2():
    r = subprocess.run([sys.executable, "-m", "studies", "compare", "--accel", "-1", "5",
                        "--out", "/tmp/unused-compare"], cwd=ROOT, capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 2 and "acceleration" in r.stderr and "Traceback" not in r.stderr


def test_killed_worker_loses_no_point(tmp_path):
    import threading

    from dask.distributed import Client, LocalCluster
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                           dashboard_address=":0", silence_logs=50)
    try:
        client = Client(cluster)
        pids = list(client.run(os.getpid).values())
        client.close()
        csvp = tmp_path / "velocity-bounds.csv"

        def killer():
            deadline = time.time() + 60
            while time.time() < deadline:
                if csvp.exists() and len(read_done(csvp)) >= 3:
                    os.kill(pids[0], signal.SIGKILL)      # one worker dies mid-sweep
                    return
                time.sleep(0.05)

        th = threading.Thread(target=killer)
        th.start()
        s = run_sweep("velocity-bounds", VB.space(6), tmp_path, fn=VB.fn, columns=VB.columns,
                      scheduler=cluster.scheduler_address, progress=False)
        th.join()
        # the nanny restarts the worker and dask reruns the tasks it held; anything it
        # could not rerun is simply missing and a rerun fills it in
        rerun = run_sweep("velocity-bounds", VB.space(6), tmp_path, fn=VB.fn, columns=VB.columns,
                          scheduler=cluster.scheduler_address, progress=False)
        counts, _ = _counts(csvp)
        assert set(counts) == {str(i) for i in range(36)}
        assert set(counts.values()) == {5}
        assert s.written + rerun.written == 36
    finally:
        cluster.close()
