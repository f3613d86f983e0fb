r"""Command line: ``python -m studies {exam,compare,sweep,report} ...``.

Every bad argument or unusable output path exits with status 2 and one line on stderr
before any work starts; Ctrl-C exits with 130 and one line; a sweep that loses its
cluster exits with 1 and one line.
"""

from __future__ import annotations

import argparse
import math
import re
import signal
import sys
import tempfile
from pathlib import Path

#: the largest bound (|V|, |A|, |J|) the command line accepts
MAX_BOUND = 1e6
#: the comparison problems of ``compare --problem``
PROBLEMS = ("exam", "ur5-waypoints")
#: the most timing repeats of ``compare``
MAX_REPEATS = 1000
#: the most local worker processes of a sweep
MAX_WORKERS = 256
#: seconds to wait for a scheduler to answer before refusing ``--scheduler``
CONNECT_TIMEOUT = 5.0
#: the range of ``sweep --lost-after`` [s]
LOST_AFTER_RANGE = (1.0, 3600.0)


class _Parser(argparse.ArgumentParser):
    """Bad arguments: one line on stderr, exit status 2, no traceback."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def _parsed(text: str, conv, what: str):
    r"""``conv(text)``, or an argparse error "expected WHAT, got TEXT"."""
    try:
        return conv(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}") from None


def _int_in(lo: int, hi: int):
    def parse(text: str) -> int:
        v = _parsed(text, int, "an integer")
        if not lo <= v <= hi:
            raise argparse.ArgumentTypeError(f"expected an integer in [{lo}, {hi}], got {v}")
        return v
    return parse


_positive_int = _int_in(1, 10**9)


def _seconds(text: str) -> float:
    lo, hi = LOST_AFTER_RANGE
    v = _parsed(text, float, "a number of seconds")
    if not lo <= v <= hi:
        raise argparse.ArgumentTypeError(f"expected seconds in [{lo:g}, {hi:g}], got {text!r}")
    return v


def _bound(text: str) -> float:
    v = _parsed(text, float, "a number")
    if not (math.isfinite(v) and 0 < v <= MAX_BOUND):
        raise argparse.ArgumentTypeError(f"expected a finite bound in (0, {MAX_BOUND:g}], "
                                         f"got {text!r}")
    return v


def _out_dir(text: str) -> Path:
    if not text.strip():
        raise argparse.ArgumentTypeError("expected a folder, got an empty path")
    return Path(text)


def _address(text: str) -> str:
    m = re.fullmatch(r"(?:(tcp|tls)://)?(\[[0-9a-fA-F:]+\]|[A-Za-z0-9_.-]+):(\d{1,5})",
                     text.strip())
    if not m or not 0 < int(m.group(3)) < 65536:
        raise argparse.ArgumentTypeError(f"expected a scheduler address tcp://HOST:PORT, got "
                                         f"{text!r}")
    return f"{m.group(1) or 'tcp'}://{m.group(2)}:{m.group(3)}"


def _parser() -> argparse.ArgumentParser:
    from studies.sweeps.registry import STUDIES

    p = _Parser(prog="python -m studies", description="Exam report, comparisons and sweeps.")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    def out(sp):
        sp.add_argument("--out", type=_out_dir, default=Path("results"),
                        help="output folder (default: results)")

    def store(sp):
        sp.add_argument("--fresh", action="store_true", help="move the sweep's old results "
                        "aside (NAME.old-STAMP.csv/.sqlite) and start over")
        sp.add_argument("--retry-errors", action="store_true",
                        help="recompute the points recorded with an error")

    e = sub.add_parser("exam", help="recompute the exam; writes DIR/exam.json and exam.md")
    out(e)
    e.add_argument("--no-figures", action="store_true")
    c = sub.add_parser("compare", help="every minimum-time method on a problem; writes "
                       "DIR/compare.json, compare.csv, compare.md (exam) or "
                       "DIR/compare-PROBLEM.json/.csv/.md")
    out(c)
    c.add_argument("--problem", choices=PROBLEMS, default="exam",
                   help="exam (exercise 3, default) or ur5-waypoints (a UR5 through 5 "
                        "waypoints; --accel/--jerk apply to the exam only)")
    c.add_argument("--accel", type=_bound, nargs=2, metavar=("A1", "A2"), default=(10.0, 10.0))
    c.add_argument("--jerk", type=_bound, nargs=2, metavar=("J1", "J2"),
                   default=(100.0, 100.0))
    c.add_argument("--repeats", type=_int_in(1, MAX_REPEATS), default=5,
                   help=f"timing repeats (median; 1 to {MAX_REPEATS})")
    c.add_argument("--no-figures", action="store_true")
    w = sub.add_parser("sweep", help="a parameter sweep; writes DIR/NAME.csv and figures")
    w.add_argument("name", choices=sorted(STUDIES))
    out(w)
    g = w.add_mutually_exclusive_group()
    g.add_argument("--workers", type=_int_in(1, MAX_WORKERS), default=None,
                   help="local worker processes (default: number of cores)")
    g.add_argument("--scheduler", type=_address, default=None,
                   help="address of a Dask scheduler, tcp://HOST:PORT")
    w.add_argument("--points", type=_positive_int, default=None,
                   help="grid values per axis, or number of random samples")
    w.add_argument("--lost-after", type=_seconds, default=None, metavar="SECONDS",
                   help="give up after this long without a reachable scheduler or without "
                        "any worker (default: 30)")
    store(w)
    w.add_argument("--no-progress", action="store_true")
    w.add_argument("--no-figures", action="store_true")
    r = sub.add_parser("report", help="exam, comparison and every sweep in DIR/REPORT.md "
                       "and REPORT.html")
    out(r)
    r.add_argument("--workers", type=_int_in(1, MAX_WORKERS), default=None)
    store(r)
    r.add_argument("--no-progress", action="store_true")
    return p


def _usable_dir(path: Path) -> str | None:
    r"""Why ``path`` cannot take outputs (None if it can); creates it if missing."""
    if path.exists() and not path.is_dir():
        return f"--out {path} is not a folder"
    try:
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=path):
            pass
    except OSError as exc:
        return f"--out {path} is not usable: {exc.strerror or exc}"
    return None


def _reachable(address: str) -> str | None:
    import socket

    host, port = address.split("://", 1)[1].rsplit(":", 1)
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=CONNECT_TIMEOUT).close()
    except OSError as exc:
        return f"--scheduler {address}: cannot connect ({exc.strerror or exc})"
    return None


def _quiet_libraries() -> None:
    r"""Dask's own log lines (reconnecting, worker restarts) stay off the console: the
    sweep reports lost workers and clusters itself."""
    import logging

    import distributed  # noqa: F401 - its import configures its loggers: override them

    for name in ["distributed", "tornado", "asyncio", *logging.root.manager.loggerDict]:
        if name.split(".")[0] in ("distributed", "tornado", "asyncio"):
            logging.getLogger(name).setLevel(logging.CRITICAL)


def _check(p, args) -> None:
    r"""Everything that can be refused before work starts (exit 2 via ``p.error``)."""
    if args.command == "sweep":
        from studies.sweeps.run import space_of
        try:
            space_of(args.name, args.points)
        except ValueError as exc:
            p.error(str(exc))
        if args.scheduler:
            why = _reachable(args.scheduler)
            if why:
                p.error(why)
    why = _usable_dir(args.out)                   # last: it creates the folder
    if why:
        p.error(why)


def _run(args) -> int:
    from studies.sweeps.store import StoreError

    try:
        return _command(args)
    except StoreError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


def _command(args) -> int:
    if args.command == "exam":
        from studies.exam.run import run
        from studies.summary import print_exam_summary
        print_exam_summary(run(args.out, figures=not args.no_figures).json, args.out)
    elif args.command == "compare":
        from studies.compare.run import run_comparison, run_problem, write_outputs
        from studies.summary import print_compare_summary
        if args.problem != "exam":
            res = run_problem(args.problem, args.out, repeats=args.repeats,
                              figures=not args.no_figures)
            print_compare_summary(res.json, args.out)
            return 0
        try:
            data = run_comparison(tuple(args.accel), tuple(args.jerk), repeats=args.repeats)
        except ValueError as exc:        # InvalidInputError included: bad bounds
            print(f"error: {exc}", file=sys.stderr)
            return 2
        write_outputs(data, args.out, figures=not args.no_figures)
        print_compare_summary(data.json, args.out)
    elif args.command == "sweep":
        from studies.summary import print_sweep_summary
        from studies.sweeps.run import run_named
        summary = run_named(args.name, args.out, points=args.points, workers=args.workers,
                            scheduler=args.scheduler, progress=not args.no_progress,
                            figures=not args.no_figures, fresh=args.fresh,
                            retry_errors=args.retry_errors,
                            lost_after=args.lost_after).summary
        return print_sweep_summary(summary)
    elif args.command == "report":
        from studies.report import ReportCutShort, build_report
        try:
            path = build_report(args.out, workers=args.workers, progress=not args.no_progress,
                                fresh=args.fresh, retry_errors=args.retry_errors)
        except ReportCutShort as exc:
            print(f"{exc.reason}: wrote what finished to {exc.path}; rerun the same command "
                  "to complete it", file=sys.stderr)
            return exc.status
        print(f"wrote {path} and {path.with_suffix('.html')}")
    return 0


def main(argv=None) -> int:
    p = _parser()
    try:
        args = p.parse_args(argv)
        _check(p, args)
        if args.command in ("sweep", "report"):
            _quiet_libraries()
        return _run(args)
    except KeyboardInterrupt:
        # a second Ctrl-C while the line is printed must not print a traceback; the
        # handler is restored afterwards (an ignored SIGINT would outlive main() in the
        # calling process and be inherited by every process it starts)
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
        try:
            print("interrupted: rerun the same command to resume", file=sys.stderr)
        finally:
            signal.signal(signal.SIGINT, previous)
        return 130


if __name__ == "__main__":
    code = main()
    if code == 130:          # exiting after Ctrl-C: a second one must not interrupt that
        signal.signal(signal.SIGINT, signal.SIG_IGN)
    sys.exit(code)
