r"""The result store of a sweep: ``DIR/NAME.sqlite`` is the record, ``DIR/NAME.csv`` its copy
for people.

* The database holds the sweep's **identity** (study, the parameter space and a hash of
  every point, the settings, the CSV header, the toolkit version) and, per finished
  point, its status (``ok`` or ``error``) and its CSV lines.  A point is done when it is
  in the database: it was committed in one transaction with all of its rows.
* Opening a store with another identity raises :class:`StoreError` naming the first
  difference; ``fresh=True`` moves the old files aside (``NAME.old-STAMP.csv`` and
  ``.sqlite``) and starts over.  A CSV without a database (older code, or not a sweep)
  is refused the same way.
* Appends: one database transaction (synchronous, fsynced by SQLite), then one write of
  the same lines to the CSV, flushed and fsynced.  On open, the CSV is compared with the
  database; if it differs (a kill between the two writes, a torn or edited line, NUL
  bytes, another header) it is rebuilt from the database into a new file that replaces
  it by rename: never rewritten in place.
* ``DIR/NAME.lock`` (an ``flock``, released by the kernel if the holder dies) refuses a
  second sweep on the same output, naming the holder's PID.
"""

from __future__ import annotations

import contextlib
import csv
import fcntl
import io
import json
import os
import sqlite3
import time
from pathlib import Path


class StoreError(Exception):
    r"""The store cannot be used as asked (another sweep holds it, another identity, ...):
    a one-line message for the user."""


def canonical(obj) -> str:
    return json.dumps(obj, sort_keys=True, separators=(",", ":"), default=_plain)


def _plain(v):
    import numpy as np

    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, np.floating):
        return float(v)
    if isinstance(v, np.bool_):
        return bool(v)
    if isinstance(v, (tuple, set)):
        return list(v)
    raise TypeError(f"not JSON: {v!r}")


def _short(v) -> str:
    if isinstance(v, list) and v and all(isinstance(x, (int, float)) for x in v):
        return f"{len(v)} values {v[0]:g}..{v[-1]:g}"
    text = json.dumps(v, sort_keys=True) if not isinstance(v, str) else v
    return text if len(text) <= 60 else text[:57] + "..."


def difference(old: dict, new: dict, prefix: str = "") -> str | None:
    r"""The first difference between two identities, as ``key: X there, Y here``."""
    order = ["study", "space", "grid", "random", "samples", "seed", "settings", "header",
             "version"]
    for k in sorted(set(old) | set(new), key=lambda k: (order.index(k) if k in order
                                                       else len(order), k)):
        a, b = old.get(k), new.get(k)
        if a == b:
            continue
        if isinstance(a, dict) and isinstance(b, dict):
            d = difference(a, b, f"{prefix}{k}.")
            if d:
                return d
        return f"{prefix}{k}: {_short(a)} there, {_short(b)} here"
    return None


def _fsync_dir(d: Path) -> None:
    with contextlib.suppress(OSError):
        fd = os.open(d, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def atomic_write(path: Path, data: bytes) -> None:
    r"""Write ``data`` to a new file beside ``path`` and rename it over ``path``."""
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    with open(tmp, "wb") as fh:
        fh.write(data)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)
    _fsync_dir(path.parent)


def csv_lines(header: list[str], rows: list[dict], fmt) -> str:
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerows([[fmt(r.get(c)) for c in header]
                                                    for r in rows])
    return buf.getvalue()


class Lock:
    r"""An exclusive ``flock`` on ``path`` holding the owner's PID."""

    def __init__(self, path: Path, what: str):
        self.path = path
        for _ in range(10):
            fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                pid = os.pread(fd, 32, 0).decode(errors="replace").strip() or "unknown"
                os.close(fd)
                raise StoreError(f"{what} is in use by another sweep (PID {pid}); wait for "
                                 "it to end or stop it") from None
            try:
                same = os.fstat(fd).st_ino == os.stat(path).st_ino
            except FileNotFoundError:
                same = False
            if same:                  # not a file its previous holder unlinked meanwhile
                break
            os.close(fd)
        else:                          # pragma: no cover - a storm of lockers
            raise StoreError(f"{what}: could not take {path.name}")
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        self.fd = fd

    def release(self) -> None:
        if self.fd is None:
            return
        with contextlib.suppress(OSError):
            os.unlink(self.path)
        os.close(self.fd)
        self.fd = None


class ResultStore:
    r"""``DIR/NAME.sqlite`` + ``DIR/NAME.csv`` for one sweep identity (see the module)."""

    def __init__(self, out_dir: Path, name: str, identity: dict, header: list[str], *,
                 fresh: bool = False, retry_errors: bool = False):
        self.dir = Path(out_dir)
        self.name = name
        self.csv = self.dir / f"{name}.csv"
        self.db_path = self.dir / f"{name}.sqlite"
        self.header = list(header)
        self.identity = json.loads(canonical({**identity, "header": self.header}))
        self.moved: list[Path] = []
        self.retried = 0
        try:
            self.dir.mkdir(parents=True, exist_ok=True)
            self.lock = Lock(self.dir / f"{name}.lock", str(self.csv))
        except OSError as exc:
            raise StoreError(f"cannot use {self.dir}: {exc.strerror or exc}") from None
        try:
            self._open(fresh, retry_errors)
        except BaseException:
            self.close()
            raise

    # ------------------------------------------------------------------ opening
    def _open(self, fresh: bool, retry_errors: bool) -> None:
        if fresh:
            self._move_aside()
        if self.csv.exists() and not self.db_path.exists() and self.csv.stat().st_size:
            raise StoreError(f"{self.csv} has no record of its sweep ({self.db_path.name} "
                             "missing: older code or another file); rerun with --fresh to "
                             "move it aside and start over")
        new = not self.db_path.exists()
        try:
            self.db = sqlite3.connect(self.db_path, isolation_level=None)
            self.db.execute("PRAGMA journal_mode=WAL")
            self.db.execute("PRAGMA synchronous=FULL")
            self.db.execute("CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, "
                            "value TEXT NOT NULL)")
            self.db.execute("CREATE TABLE IF NOT EXISTS points (seq INTEGER PRIMARY KEY "
                            "AUTOINCREMENT, point INTEGER UNIQUE NOT NULL, status TEXT NOT "
                            "NULL, lines TEXT NOT NULL)")
            got = self.db.execute("SELECT value FROM meta WHERE key='identity'").fetchone()
        except sqlite3.DatabaseError as exc:
            raise StoreError(f"cannot read {self.db_path}: {exc}; rerun with --fresh to move "
                             "it aside and start over") from None
        if got is None:
            if not new and self.db.execute("SELECT count(*) FROM points").fetchone()[0]:
                raise StoreError(f"{self.db_path} has points but no identity; rerun with "
                                 "--fresh")
            self.db.execute("INSERT OR REPLACE INTO meta VALUES ('identity', ?)",
                            (canonical(self.identity),))
        else:
            old = json.loads(got[0])
            diff = difference(old, self.identity)
            if diff:
                raise StoreError(f"{self.csv} holds another sweep ({diff}); rerun with "
                                 "--fresh to move it aside and start over")
        if retry_errors:
            with self.db:
                self.db.execute("BEGIN")
                self.retried = self.db.execute(
                    "DELETE FROM points WHERE status='error'").rowcount
        self.done = dict(self.db.execute("SELECT point, status FROM points"))
        self._sync_csv()
        self.fh = open(self.csv, "a", newline="")

    def _move_aside(self) -> None:
        stamp = time.strftime("%Y%m%d-%H%M%S")
        for p in (self.csv, self.db_path, self.dir / f"{self.name}.md"):
            if p.exists():
                dest = p.with_name(f"{self.name}.old-{stamp}{p.suffix}")
                os.replace(p, dest)
                self.moved.append(dest)
        for suffix in ("-wal", "-shm"):
            side = self.db_path.with_name(self.db_path.name + suffix)
            if side.exists():
                os.replace(side, self.db_path.with_name(
                    f"{self.name}.old-{stamp}{self.db_path.suffix}{suffix}"))
        _fsync_dir(self.dir)

    def expected_csv(self) -> bytes:
        head = csv_lines(self.header, [dict(zip(self.header, self.header))], str)
        body = "".join(r[0] for r in self.db.execute("SELECT lines FROM points ORDER BY seq"))
        return (head + body).encode()

    def _sync_csv(self) -> None:
        want = self.expected_csv()
        try:
            have = self.csv.read_bytes()
        except FileNotFoundError:
            have = None
        self.repaired = have is not None and have != want
        if have != want:
            atomic_write(self.csv, want)

    # ------------------------------------------------------------------ writing
    def append(self, points: list[tuple[int, str, str]]) -> None:
        r"""Record finished points ``(index, status, csv_lines)``: one transaction, then one
        write of their lines to the CSV (flushed and fsynced)."""
        if not points:
            return
        with self.db:
            self.db.execute("BEGIN")
            self.db.executemany("INSERT OR REPLACE INTO points (point, status, lines) "
                                "VALUES (?, ?, ?)", points)
        self.fh.write("".join(p[2] for p in points))
        self.fh.flush()
        os.fsync(self.fh.fileno())
        for i, status, _ in points:
            self.done[i] = status

    def close(self) -> None:
        for what in ("fh", "db"):
            obj = getattr(self, what, None)
            if obj is not None:
                with contextlib.suppress(Exception):
                    obj.close()
                setattr(self, what, None)
        lock = getattr(self, "lock", None)
        if lock is not None:
            lock.release()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
