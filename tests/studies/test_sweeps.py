r"""The sweep engine and its result store on a real dask.distributed LocalCluster and on a
real ``dask scheduler`` + ``dask worker``: streaming, resume by identity, damaged files,
the lock, failures, lost workers and clusters.  (The command line's argument checks are
in test_cli.py.)"""

import csv
import os
import signal
import socket
import sqlite3
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

import pytest

from kinematics import InvalidInputError
from studies.sweeps.engine import ParameterSpace, load_csv, run_sweep
from studies.sweeps.registry import STUDIES
from studies.sweeps.store import ResultStore, StoreError

ROOT = Path(__file__).resolve().parents[2]
VB = STUDIES["velocity-bounds"]
# the worker processes (LocalCluster, dask worker) import this checkout
os.environ["PYTHONPATH"] = os.pathsep.join(
    [str(ROOT), *filter(None, os.environ.get("PYTHONPATH", "").split(os.pathsep))])
ENV = {**os.environ}


def done_points(csv_path) -> set[int]:
    r"""Points recorded in the sweep's database (what a rerun skips)."""
    db = Path(csv_path).with_suffix(".sqlite")
    if not db.exists():
        return set()
    try:
        con = sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=5)
        try:
            return {r[0] for r in con.execute("SELECT point FROM points")}
        finally:
            con.close()
    except sqlite3.Error:
        return set()


def sweep_cmd(out, points, *extra):
    return [sys.executable, "-m", "studies", "sweep", "velocity-bounds", "--points",
            str(points), "--out", str(out), "--no-progress", "--no-figures", *extra]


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
    again = run_sweep("velocity-bounds", space, tmp_path, fn=VB.fn, columns=VB.columns,
                      scheduler=cluster.scheduler_address, progress=False)
    assert again.written == 0 and again.skipped == 2          # errors are kept by default
    retry = run_sweep("velocity-bounds", space, tmp_path, fn=VB.fn, columns=VB.columns,
                      scheduler=cluster.scheduler_address, progress=False, retry_errors=True)
    assert (retry.retried, retry.written, retry.skipped, retry.failed) == (1, 1, 1, 1)
    counts, _ = _counts(tmp_path / "velocity-bounds.csv")
    assert counts == Counter({"0": 5, "1": 1})                 # no duplicate rows


def test_registry_entries_are_complete_and_picklable():
    import pickle

    assert set(STUDIES) == {"velocity-bounds", "tangent-magnitudes", "accel-bounds",
                            "grid-resolution", "random-tasks", "random-waypoints",
                            "jerk-bounds"}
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
    # the store is the engine's own; the registry and the studies are not
    assert not any(n.startswith("studies") and n != "studies.sweeps.store" for n in names)
    assert "store" in names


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


def _sigint_as_in_a_terminal():
    r"""The child's Ctrl-C handling as in an interactive shell.  A process started in the
    background by a non-interactive shell (e.g. ``./.ci/run &``) inherits SIGINT
    *ignored*, and Python then never raises KeyboardInterrupt: the sweep would rightly
    run to its end (return code 0, every point done).  The test is about a user's Ctrl-C."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


@pytest.mark.slow
@pytest.mark.parametrize("sig,twice", [(signal.SIGINT, False), (signal.SIGINT, True),
                                       (signal.SIGKILL, False)],
                         ids=["ctrl-c", "ctrl-c-twice", "kill"])
def test_interrupted_sweep_resumes_every_point_exactly_once(tmp_path, sig, twice):
    # 100 points: the signal must arrive while points are left (about 45 ms each)
    cmd = [sys.executable, "-m", "studies", "sweep", "velocity-bounds", "--points", "10",
           "--workers", "1", "--out", str(tmp_path), "--no-progress", "--no-figures"]
    csvp = tmp_path / "velocity-bounds.csv"
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            start_new_session=True, env=ENV, preexec_fn=_sigint_as_in_a_terminal)
    deadline = time.time() + 120
    while time.time() < deadline:
        if len(done_points(csvp)) >= 5:
            break
        time.sleep(0.1)
    if sig == signal.SIGKILL:
        os.killpg(proc.pid, sig)               # the whole group: main and workers
    else:
        proc.send_signal(sig)
        if twice:
            time.sleep(0.3)
            proc.send_signal(sig)              # a second Ctrl-C during the shutdown
    _, err = proc.communicate(timeout=60)
    if sig == signal.SIGINT:
        assert proc.returncode == 130 and "Traceback" not in err.decode(), \
            (proc.returncode, len(done_points(csvp)), err.decode())
    first = done_points(csvp)
    assert 5 <= len(first) < 100
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=300,
                          env=ENV)
    assert done.returncode == 0, done.stderr
    counts, _ = _counts(csvp)
    assert set(counts) == {str(i) for i in range(100)}
    assert set(counts.values()) == {5}        # every point once, all its methods


@pytest.mark.slow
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
                if len(done_points(csvp)) >= 3:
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


# ---------------------------------------------------------------- the store, no cluster
HEADER = ["point", "a", "method", "T"]


def _fake_points(idx, methods=3):
    return [(i, "ok", "".join(f"{i},{i / 10!r},m{k},{k}.5\n" for k in range(methods)))
            for i in idx]


def _store(d, ident=None, **kw):
    return ResultStore(d, "toy", ident or {"study": "toy", "space": {"grid": {"a": [1.0]}}},
                       HEADER, **kw)


def test_store_resumes_same_identity_and_refuses_another(tmp_path):
    with _store(tmp_path) as st:
        st.append(_fake_points(range(3)))
    with _store(tmp_path) as st:
        assert set(st.done) == {0, 1, 2} and not st.repaired
    other = {"study": "toy", "space": {"grid": {"a": [1.0, 2.0]}}}
    with pytest.raises(StoreError, match=r"space\.grid\.a: 1 values 1\.\.1 there, 2 values "
                       r"1\.\.2 here.*--fresh"):
        _store(tmp_path, other)
    with _store(tmp_path, other, fresh=True) as st:         # moved aside, not deleted
        assert st.done == {} and len(st.moved) == 2
    old = sorted(p.name for p in tmp_path.glob("toy.old-*"))
    assert [n.rsplit(".", 1)[1] for n in old] == ["csv", "sqlite"]
    assert (tmp_path / "toy.csv").read_text() == "point,a,method,T\n"


@pytest.mark.parametrize("damage", ["torn", "garbage", "nul", "header", "short", "other",
                                    "missing-rows", "no-csv"])
def test_damaged_csv_is_rebuilt_from_the_record_by_rename(tmp_path, damage):
    with _store(tmp_path) as st:
        st.append(_fake_points(range(4)))
        good = st.expected_csv()
    p = tmp_path / "toy.csv"
    text = p.read_bytes()
    p.write_bytes({"torn": text + b"4,0.4,m0",
                   "garbage": text + b"garbage\n",
                   "nul": text[:40] + b"\0\0\0" + text[40:],
                   "header": text + b"point,a,method,T\n",
                   "short": text + b"35,0.5\n",
                   "other": b"point,A,method,T,x\n" + text.split(b"\n", 1)[1],
                   "missing-rows": text[: text.rfind(b"\n", 0, -1) + 1],  # killed after commit
                   "no-csv": b""}[damage])
    if damage == "no-csv":
        p.unlink()
    inode = p.stat().st_ino if p.exists() else None
    with _store(tmp_path) as st:
        assert set(st.done) == {0, 1, 2, 3} and st.repaired == (damage != "no-csv")
    assert p.read_bytes() == good
    assert p.stat().st_ino != inode                          # a new file, renamed over
    assert not list(tmp_path.glob(".toy.csv.tmp-*"))
    assert Counter(r["point"] for r in csv.DictReader(open(p))) == \
        Counter({str(i): 3 for i in range(4)})


def test_csv_without_record_and_damaged_record_are_refused(tmp_path):
    (tmp_path / "toy.csv").write_text("point,a,method,T\n0,1,m,2\n")   # older code
    with pytest.raises(StoreError, match="no record of its sweep.*--fresh"):
        _store(tmp_path)
    with _store(tmp_path, fresh=True) as st:
        assert st.done == {}
    (tmp_path / "toy.sqlite").write_bytes(b"garbage" * 100)
    with pytest.raises(StoreError, match="cannot read .*toy.sqlite.*--fresh"):
        _store(tmp_path)


def test_lock_refuses_a_second_sweep_naming_the_pid(tmp_path):
    st = _store(tmp_path)
    try:
        with pytest.raises(StoreError, match=rf"in use by another sweep \(PID {os.getpid()}\)"):
            _store(tmp_path)
    finally:
        st.close()
    assert not (tmp_path / "toy.lock").exists()
    (tmp_path / "toy.lock").write_text("999999\n")         # a holder killed by -9: stale
    _store(tmp_path).close()


def test_warnings_go_to_the_rows_not_the_console(capsys):
    import warnings

    from studies.sweeps.engine import evaluate_point

    def fn(point, settings):
        import numpy as np
        np.log(np.zeros(1))                                  # RuntimeWarning
        warnings.warn("solver note", UserWarning, stacklevel=1)
        return [{"method": "m", "T": 1.0}, {"method": "n", "T": 2.0}]

    with warnings.catch_warnings():
        warnings.simplefilter("error")                       # any leak would raise here
        rows = evaluate_point(fn, {"point": 0, "a": 1.0}, {})
    assert len(rows) == 2 and all("RuntimeWarning: divide by zero" in r["warnings"]
                                  and "UserWarning: solver note" in r["warnings"] for r in rows)
    assert capsys.readouterr().err == ""


# ---------------------------------------------------------------- the command line
@pytest.mark.slow
def test_changed_grid_is_refused_both_ways_and_fresh_starts_over(tmp_path):
    first = subprocess.run(sweep_cmd(tmp_path, 2, "--workers", "1"), cwd=ROOT, env=ENV,
                           capture_output=True, text=True, timeout=180)
    assert first.returncode == 0, first.stderr
    for n in (3, 1):
        r = subprocess.run(sweep_cmd(tmp_path, n, "--workers", "1"), cwd=ROOT, env=ENV,
                           capture_output=True, text=True, timeout=120)
        assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, r.stderr
        assert f"V1: 2 values 0.5..5 there, {n} values" in r.stderr and "--fresh" in r.stderr
    fresh = subprocess.run(sweep_cmd(tmp_path, 3, "--workers", "1", "--fresh"), cwd=ROOT,
                           env=ENV, capture_output=True, text=True, timeout=180)
    assert fresh.returncode == 0, fresh.stderr
    rows = load_csv(tmp_path / "velocity-bounds.csv")
    assert len({(r["V1"], r["V2"]) for r in rows}) == 9 and len(rows) == 45
    assert len(list(tmp_path.glob("velocity-bounds.old-*.csv"))) == 1


def test_accel_grid_change_is_refused(tmp_path):
    st = STUDIES["accel-bounds"]
    ident = {"version": "test"}
    with ResultStore(tmp_path, "accel-bounds", {"study": "accel-bounds", **ident,
                                                "space": st.space(3).describe()},
                     ["point", "A"]) as s:
        s.append([(0, "ok", "0,1.0\n")])
    with pytest.raises(StoreError, match=r"space\.grid\.A: 3 values 1\.\.1000 there, 5 "):
        ResultStore(tmp_path, "accel-bounds", {"study": "accel-bounds", **ident,
                                               "space": st.space(5).describe()}, ["point", "A"])


def test_second_sweep_on_the_same_output_is_refused(tmp_path):
    proc = subprocess.Popen(sweep_cmd(tmp_path, 6, "--workers", "1"), cwd=ROOT, env=ENV,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            start_new_session=True)
    try:
        lock = tmp_path / "velocity-bounds.lock"

        def holder():
            try:
                return lock.read_text().strip()
            except FileNotFoundError:
                return ""

        deadline = time.time() + 60
        while time.time() < deadline and holder() != str(proc.pid):
            time.sleep(0.05)
        # the first sweep is stopped (alive, holding its lock, its PID written) while the
        # second one runs: on a loaded machine it could otherwise end before that starts
        os.killpg(proc.pid, signal.SIGSTOP)
        assert holder() == str(proc.pid), "the first sweep holds no lock"
        out = tmp_path / "velocity-bounds.csv"
        before = out.read_bytes() if out.exists() else None
        r = subprocess.run(sweep_cmd(tmp_path, 6, "--workers", "1"), cwd=ROOT, env=ENV,
                           capture_output=True, text=True, timeout=120)
        assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, r.stderr
        assert f"PID {proc.pid}" in r.stderr
        # the refused sweep wrote nothing (no second header, no rows)
        assert (out.read_bytes() if out.exists() else None) == before
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
    if out.exists():
        rows = list(csv.DictReader(open(out)))
        assert all(r["point"] != "point" for r in rows)       # one header


# ---------------------------------------------------------------- an external cluster
def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _dask(*args):
    return subprocess.Popen([str(Path(sys.executable).parent / "dask"), *args],
                            cwd=ROOT, env=ENV, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)


@pytest.fixture
def external_cluster():
    port = _free_port()
    addr = f"tcp://127.0.0.1:{port}"
    sched = _dask("scheduler", "--host", "127.0.0.1", "--port", str(port),
                  "--dashboard-address", ":0")
    worker = _dask("worker", addr, "--nthreads", "1", "--nworkers", "1", "--no-nanny",
                   "--host", "127.0.0.1")
    procs = {"scheduler": sched, "worker": worker}
    try:
        from dask.distributed import Client
        with Client(addr, timeout="30s") as c:
            c.wait_for_workers(1, timeout=60)
        yield addr, procs
    finally:
        for p in procs.values():
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGKILL)
            p.wait(timeout=30)


@pytest.mark.slow
@pytest.mark.parametrize("victim", ["scheduler", "worker"])
def test_external_cluster_going_away_ends_the_sweep(tmp_path, external_cluster, victim):
    LOST_AFTER = 8.0                    # --lost-after (the default 30 s is the same code)

    addr, procs = external_cluster
    csvp = tmp_path / "velocity-bounds.csv"
    proc = subprocess.Popen(sweep_cmd(tmp_path, 20, "--scheduler", addr, "--lost-after",
                                      str(LOST_AFTER)), cwd=ROOT, env=ENV,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    try:
        deadline = time.time() + 120
        while time.time() < deadline and len(done_points(csvp)) < 3:
            time.sleep(0.1)
        assert len(done_points(csvp)) >= 3
        os.kill(procs[victim].pid, signal.SIGKILL)
        t_kill = time.time()
        out, err = proc.communicate(timeout=LOST_AFTER + 45)
        took = time.time() - t_kill
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=30)
    assert proc.returncode == 1, err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    assert ("scheduler unreachable" if victim == "scheduler" else "no worker") in err
    assert took < LOST_AFTER + 20
    kept = done_points(csvp)
    assert len(kept) >= 3
    counts, _ = _counts(csvp)
    assert set(counts) == {str(i) for i in kept} and set(counts.values()) == {5}
