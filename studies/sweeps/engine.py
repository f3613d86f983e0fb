r"""The sweep engine: declarative parameter spaces evaluated on Dask, streamed to CSV.

* :class:`ParameterSpace`: a grid product (``grid={"V1": [...], "V2": [...]}``) or
  seeded random samples (``random={"x": (lo, hi, "log")}``, ``samples``, ``seed``).
* :func:`run_sweep`: evaluates a point function (given by the caller) per point on a
  ``dask.distributed`` cluster: an embedded :class:`~dask.distributed.LocalCluster`
  of worker processes by default (``workers``), or an existing scheduler
  (``scheduler="tcp://host:8786"``): the same code either way.
* Results stream to ``DIR/NAME.csv`` as points finish (one row per point and
  method); a rerun skips the points already written; a point that raises is
  recorded with its error and the sweep goes on; Ctrl-C or a killed worker
  loses at most the points in flight.
"""

from __future__ import annotations

import csv
import itertools
import math
import os
import time
import traceback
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
    r"""Run ``fn(point, settings)`` (on a worker); never raises."""
    t0 = time.perf_counter()
    try:
        rows = fn(point, settings)
    except Exception as exc:  # noqa: BLE001 - a failing point is data, not a crash
        msg = f"{type(exc).__name__}: {exc}".replace("\n", " ")
        rows = [{"method": "*", "T": None, "verified": False, "status": "error",
                 "solve_time_s": time.perf_counter() - t0, "error": msg[:500],
                 "traceback": traceback.format_exc(limit=3)}]
    return [{**{k: v for k, v in point.items()}, **r} for r in rows]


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


def read_done(path: Path) -> set[int]:
    r"""Point indices already complete in ``path``; drops a torn last line."""
    if not path.exists():
        return set()
    text = path.read_text()
    if text and not text.endswith("\n"):            # killed mid-write: cut the torn line
        text = text[: text.rfind("\n") + 1]
        path.write_text(text)
    done = set()
    rows = list(csv.DictReader(text.splitlines()))
    for r in rows:
        if r.get("point", "") != "":
            done.add(int(r["point"]))
    return done


@dataclass
class SweepSummary:
    name: str
    csv: Path
    total: int
    skipped: int
    written: int
    failed: int
    interrupted: bool
    seconds: float


def _client(workers: int | None, scheduler: str | None):
    import dask
    from dask.distributed import Client, LocalCluster

    if scheduler:
        return Client(scheduler, timeout="20s"), None
    n = workers or max(1, os.cpu_count() or 1)
    # the workers' statistical profiler samples every thread each 10 ms and costs
    # ~15 % of these CPU-bound points; the embedded cluster does not need it
    with dask.config.set({"distributed.worker.profile.enabled": False}):
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                               dashboard_address=":0", silence_logs=40)
    return Client(cluster), cluster


def run_sweep(name: str, space: ParameterSpace, out_dir: Path, *, fn, columns: list[str],
              settings: dict | None = None, workers: int | None = None,
              scheduler: str | None = None, progress: bool = True,
              max_in_flight: int | None = None, chunk: int | None = None) -> SweepSummary:
    r"""Evaluate ``fn(point, settings)`` (a module-level function: it is pickled by
    reference) for every point not yet in ``out_dir/name.csv`` and append its rows.

    ``columns``: the extra result columns after the common ones
    (``method, T, verified, status, solve_time_s, error``).  Points go to the
    workers in chunks of ``chunk`` (default: about 1/(16 x workers) of the sweep,
    at most 8) and are written as each chunk returns.
    """
    from dask.distributed import as_completed
    from tqdm import tqdm

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / f"{name}.csv"
    header = ["point", *space.names, *COMMON, *columns]
    pts = space.points()
    done = read_done(path)
    todo = [p for p in pts if p["point"] not in done]
    t0 = time.perf_counter()
    written = failed = 0
    interrupted = False
    new_file = not path.exists() or path.stat().st_size == 0
    if not todo:
        return SweepSummary(name, path, len(pts), len(pts) - len(todo), 0, 0, False, 0.0)
    client, cluster = _client(workers, scheduler)
    bar = tqdm(total=len(pts), initial=len(pts) - len(todo), unit="pt", desc=name,
               disable=not progress, dynamic_ncols=True)
    try:
        with open(path, "a", newline="") as fh:
            w = csv.writer(fh)
            if new_file:
                w.writerow(header)
                fh.flush()
            nw = max(1, len(client.scheduler_info()["workers"]))
            size = chunk or int(min(8, max(1, len(todo) // (16 * nw))))
            chunks = [todo[i:i + size] for i in range(0, len(todo), size)]
            limit = max_in_flight or 4 * nw
            queue = iter(chunks)
            futures = as_completed()
            for c in itertools.islice(queue, limit):
                futures.add(client.submit(evaluate_points, fn, c, settings or {},
                                          pure=False))
            for fut in futures:
                try:
                    results = fut.result()
                except Exception as exc:  # noqa: BLE001 - a killed worker: retried on rerun
                    results = []
                    failed += 1
                    bar.write(f"worker failure, points left for a rerun: {exc}")
                for rows in results:
                    lines = [[_fmt(r.get(c)) for c in header] for r in rows]
                    w.writerows(lines)
                    written += 1
                    failed += any(r.get("status") == "error" for r in rows)
                fh.flush()
                bar.update(len(results))
                bar.set_postfix(failures=failed)
                nxt = next(queue, None)
                if nxt is not None:
                    futures.add(client.submit(evaluate_points, fn, nxt, settings or {},
                                              pure=False))
    except KeyboardInterrupt:
        interrupted = True
    finally:
        bar.close()
        client.close()
        if cluster is not None:
            cluster.close()
    return SweepSummary(name, path, len(pts), len(pts) - len(todo), written, failed,
                        interrupted, time.perf_counter() - t0)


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
