r"""The sweep engine: declarative parameter spaces evaluated on Dask, streamed to CSV.

* :class:`ParameterSpace`: a grid product (``grid={"V1": [...], "V2": [...]}``) or
  seeded random samples (``random={"x": (lo, hi, "log")}``, ``samples``, ``seed``).
* :func:`run_sweep`: evaluates a point function (given by the caller) per point on a
  ``dask.distributed`` cluster: an embedded :class:`~dask.distributed.LocalCluster`
  of worker processes by default (``workers``), or an existing scheduler
  (``scheduler="tcp://host:8786"``): the same code either way.
* Results go to a :class:`~studies.sweeps.store.ResultStore` as points finish
  (``DIR/NAME.sqlite``, the record, and ``DIR/NAME.csv``, one row per point and
  method); a rerun of the same sweep (same identity) skips the points recorded; a point
  that raises is recorded with its error and the sweep goes on; Ctrl-C, a kill or a
  killed worker loses at most the points in flight; a cluster that goes away ends the
  sweep after :data:`LOST_AFTER` seconds.
"""

from __future__ import annotations

import csv
import hashlib
import itertools
import math
import os
import time
import traceback
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from kinematics.errors import InvalidInputError

COMMON = ["method", "T", "verified", "status", "solve_time_s", "error"]


@dataclass(frozen=True)
class ParameterSpace:
    r"""Points of a sweep: a grid product or seeded random samples (not both)."""

    grid: dict = field(default_factory=dict)
    random: dict = field(default_factory=dict)
    samples: int = 0
    seed: int = 0

    def __post_init__(self):
        if bool(self.grid) == bool(self.random):
            raise InvalidInputError("ParameterSpace: give either grid or random")
        for k, v in self.grid.items():
            if len(v) == 0:
                raise InvalidInputError(f"grid: parameter {k!r} has no values")
        for k, spec in self.random.items():
            lo, hi, scale = spec
            if not lo < hi or scale not in ("lin", "log") or (scale == "log" and lo <= 0):
                raise InvalidInputError(f"random: bad range for {k!r}: {spec!r}")
        if self.random and self.samples <= 0:
            raise InvalidInputError(f"samples: must be positive, got {self.samples}")

    @property
    def names(self) -> list[str]:
        return list(self.grid or self.random)

    @property
    def size(self) -> int:
        r"""Number of points (without building them)."""
        return math.prod(len(v) for v in self.grid.values()) if self.grid else self.samples

    def describe(self) -> dict:
        r"""The space as plain data (part of a sweep's identity)."""
        if self.grid:
            return {"grid": {k: [float(x) for x in v] for k, v in self.grid.items()}}
        return {"random": {k: [float(lo), float(hi), s] for k, (lo, hi, s) in
                           self.random.items()}, "samples": self.samples, "seed": self.seed}

    def points(self) -> list[dict]:
        r"""All points, each a dict ``{"point": index, name: value, ...}``."""
        if self.grid:
            combos = itertools.product(*[list(v) for v in self.grid.values()])
            return [{"point": i, **dict(zip(self.names, map(float, c)))}
                    for i, c in enumerate(combos)]
        rng = np.random.default_rng(self.seed)
        out = []
        for i in range(self.samples):
            p = {"point": i}
            for k, (lo, hi, scale) in self.random.items():
                u = rng.random()
                p[k] = float(math.exp(math.log(lo) + u * (math.log(hi) - math.log(lo)))
                             if scale == "log" else lo + u * (hi - lo))
            out.append(p)
        return out


def evaluate_points(fn, points: list[dict], settings: dict) -> list[list[dict]]:
    r"""A chunk of points on one worker (fewer round trips to the scheduler)."""
    return [evaluate_point(fn, p, settings) for p in points]


def evaluate_point(fn, point: dict, settings: dict) -> list[dict]:
    r"""Run ``fn(point, settings)`` (on a worker); never raises.  Warnings raised meanwhile
    (numpy/scipy RuntimeWarnings, ...) go to the rows' ``warnings`` column, not to the
    console."""
    t0 = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            rows = fn(point, settings)
        except Exception as exc:  # noqa: BLE001 - a failing point is data, not a crash
            msg = f"{type(exc).__name__}: {exc}".replace("\n", " ")
            rows = [{"method": "*", "T": None, "verified": False, "status": "error",
                     "solve_time_s": time.perf_counter() - t0, "error": msg[:500],
                     "traceback": traceback.format_exc(limit=3)}]
    notes = "; ".join(dict.fromkeys(f"{w.category.__name__}: {w.message}"
                                    for w in caught)).replace("\n", " ")[:300]
    return [{**point, **r, "warnings": notes} for r in rows]


def _fmt(v):
    if v is None:
        return ""
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    if isinstance(v, np.integer):
        return str(int(v))
    return str(v)


@dataclass
class SweepSummary:
    r"""What a sweep did.  ``lost``: why the cluster was given up ("" if it was not)."""

    name: str
    csv: Path
    total: int
    skipped: int
    written: int
    failed: int
    interrupted: bool
    seconds: float
    lost: str = ""
    retried: int = 0
    repaired: bool = False

    @property
    def complete(self) -> bool:
        return self.skipped + self.written == self.total


#: seconds without a reachable scheduler or without any worker before a sweep gives up
LOST_AFTER = 30.0


def _client(workers: int | None, scheduler: str | None):
    import dask
    from dask.distributed import Client, LocalCluster

    if scheduler:
        return Client(scheduler, timeout="10s"), None
    n = workers or max(1, os.cpu_count() or 1)
    # the workers' statistical profiler samples every thread each 10 ms and costs
    # ~15 % of these CPU-bound points; the embedded cluster does not need it.  Nor
    # dask's MALLOC_TRIM_THRESHOLD_=65536 for the worker processes: setting it turns off
    # glibc's adaptive mmap threshold, so every numpy array above 64 KiB is mmapped and
    # unmapped again (measured: velocity-bounds point 104 -> 133 ms CPU with it).  The
    # periodic chores that serve a dashboard or an elastic cluster run less often: the
    # 20 ms event-loop tick, the 0.5 s system monitor, the 0.1 s memory monitor, and work
    # stealing (off: the sweep keeps 4 chunks a worker in flight).  Measured on an idle
    # 2-worker cluster: the scheduler's process 0.066 -> 0.010 s CPU a second, each
    # worker 0.027 -> 0.004 (about 6 % -> 1 % of the 2 cores).
    with dask.config.set({"distributed.worker.profile.enabled": False,
                          "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None,
                          "distributed.admin.tick.interval": "1s",
                          "distributed.admin.system-monitor.interval": "2s",
                          "distributed.worker.memory.monitor-interval": "1s",
                          "distributed.scheduler.work-stealing": False}):
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                               dashboard_address=":0", silence_logs=40)
    return Client(cluster), cluster


def _workers(client) -> int | None:
    r"""Workers the scheduler knew at its last report (cached: no round trip), or None
    if the client is not connected."""
    if client.status != "running":
        return None
    info = getattr(client, "_scheduler_identity", None) or {}
    n = info.get("n_workers")
    return len(info.get("workers", ())) if n is None else int(n)


def run_sweep(name: str, space: ParameterSpace, out_dir: Path, *, fn, columns: list[str],
              settings: dict | None = None, workers: int | None = None,
              scheduler: str | None = None, progress: bool = True,
              max_in_flight: int | None = None, chunk: int | None = None,
              identity: dict | None = None, fresh: bool = False, retry_errors: bool = False,
              lost_after: float = LOST_AFTER) -> SweepSummary:
    r"""Evaluate ``fn(point, settings)`` (a module-level function: it is pickled by
    reference) for every point not yet in the store ``out_dir/name.{sqlite,csv}`` and
    record its rows (:class:`~studies.sweeps.store.ResultStore`).

    ``columns``: the extra result columns after the common ones
    (``method, T, verified, status, solve_time_s, error``); a ``warnings`` column ends
    the header.  ``identity``: extra fields of the sweep's identity (e.g. the toolkit
    version) beside the name, the space, the settings and the header.  Points go to the
    workers in chunks of ``chunk`` (default: about 1/(16 x workers) of the sweep, at most
    8) and are recorded as each chunk returns.  If the scheduler is unreachable, or
    has no worker, for ``lost_after`` seconds, the sweep stops with ``lost`` set.
    Raises :class:`~studies.sweeps.store.StoreError` if the store cannot be used.
    """
    from dask.distributed import wait
    from tqdm import tqdm

    from .store import ResultStore, canonical, csv_lines

    settings = settings or {}
    header = ["point", *space.names, *COMMON, *columns, "warnings"]
    pts = space.points()
    ident = {"study": name, "space": space.describe(), "settings": settings,
             "points_sha256": hashlib.sha256(canonical(pts).encode()).hexdigest(),
             **(identity or {})}
    t0 = time.perf_counter()
    written = failed = 0
    interrupted = False
    lost = ""
    with ResultStore(out_dir, name, ident, header, fresh=fresh,
                     retry_errors=retry_errors) as store:
        path = store.csv
        todo = [p for p in pts if p["point"] not in store.done]
        skipped = len(pts) - len(todo)

        def summary():
            return SweepSummary(name, path, len(pts), skipped, written, failed, interrupted,
                                time.perf_counter() - t0, lost, store.retried,
                                store.repaired)

        if not todo:
            return summary()
        client = cluster = bar = None
        try:
            client, cluster = _client(workers, scheduler)
            bar = tqdm(total=len(pts), initial=skipped, unit="pt", desc=name,
                       disable=not progress, dynamic_ncols=True)
            nw = max(1, int(client.scheduler_info(n_workers=0).get("n_workers") or 1))
            size = chunk or int(min(8, max(1, len(todo) // (16 * nw))))
            queue = [todo[i:i + size] for i in range(0, len(todo), size)][::-1]
            limit = max_in_flight or 4 * nw
            pending = {}
            seen = nw
            dropped = 0          # points whose chunk was lost with a worker (rerun fills)
            bad_since = None
            while pending or queue:
                while queue and len(pending) < limit and client.status == "running":
                    c = queue.pop()
                    pending[client.submit(evaluate_points, fn, c, settings, pure=False)] = c
                finished = ()
                if pending:
                    try:
                        finished, _ = wait(list(pending), timeout=1.0,
                                           return_when="FIRST_COMPLETED")
                    except TimeoutError:
                        finished = ()
                    except Exception:  # noqa: BLE001 - a client going away: do not spin
                        finished = ()
                        time.sleep(0.5)
                else:
                    time.sleep(0.5)                     # reconnecting: nothing to wait on
                n = _workers(client)
                if n is None or n == 0:
                    bad_since = bad_since or time.monotonic()
                    if time.monotonic() - bad_since > lost_after:
                        lost = ("scheduler unreachable" if n is None else "no worker") + \
                            f" for {lost_after:.0f} s"
                        break
                else:
                    bad_since = None
                if n is not None and n != seen:
                    seen = n
                    bar.set_postfix(workers=n, failures=failed, lost_points=dropped)
                batch = []
                for fut in finished:
                    chunk_pts = pending.pop(fut)
                    try:
                        results = fut.result(timeout=5)
                    except Exception:  # noqa: BLE001 - killed worker / lost: rerun retries
                        dropped += len(chunk_pts)
                        bar.set_postfix(workers=n, failures=failed, lost_points=dropped)
                        continue
                    for rows in results:
                        err = any(r.get("status") == "error" for r in rows)
                        batch.append((int(rows[0]["point"]), "error" if err else "ok",
                                      csv_lines(header, rows, _fmt)))
                        failed += err
                store.append(batch)
                written += len(batch)
                if batch:
                    bar.update(len(batch))
                    bar.set_postfix(workers=n, failures=failed, lost_points=dropped,
                                    refresh=False)
        except KeyboardInterrupt:
            interrupted = True
        finally:
            if bar is not None:
                bar.close()
            _close(client, cluster)
        return summary()


def _close(client, cluster) -> None:
    for obj in (client, cluster):
        if obj is None:
            continue
        try:
            obj.close(timeout=5)
        except Exception:  # noqa: BLE001 - closing a cluster that is already gone
            pass


def load_csv(path: Path) -> list[dict]:
    r"""Rows of a sweep CSV with numbers parsed (empty cells -> None)."""
    out = []
    with open(path, newline="") as fh:
        for r in csv.DictReader(fh):
            row = {}
            for k, v in r.items():
                if v == "":
                    row[k] = None
                elif v in ("true", "false"):
                    row[k] = v == "true"
                else:
                    try:
                        row[k] = float(v)
                    except ValueError:
                        row[k] = v
            out.append(row)
    return out
