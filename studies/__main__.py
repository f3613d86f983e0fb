r"""Command line: ``python -m studies {exam,compare,sweep,report} ...``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


class _Parser(argparse.ArgumentParser):
    """Bad arguments: one line on stderr, exit status 2, no traceback."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def _parser() -> argparse.ArgumentParser:
    from studies.sweeps.registry import STUDIES

    p = _Parser(prog="python -m studies", description="Exam report, comparisons and sweeps.")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    e = sub.add_parser("exam", help="recompute the exam; writes DIR/exam.json and exam.md")
    e.add_argument("--out", type=Path, default=Path("results"))
    e.add_argument("--no-figures", action="store_true")
    c = sub.add_parser("compare", help="every minimum-time method on exercise 3; writes "
                       "DIR/compare.json, compare.csv, compare.md")
    c.add_argument("--out", type=Path, default=Path("results"))
    c.add_argument("--accel", type=float, nargs=2, metavar=("A1", "A2"), default=(10.0, 10.0))
    c.add_argument("--jerk", type=float, nargs=2, metavar=("J1", "J2"), default=(100.0, 100.0))
    c.add_argument("--repeats", type=int, default=5, help="timing repeats (median)")
    c.add_argument("--no-figures", action="store_true")
    w = sub.add_parser("sweep", help="a parameter sweep; writes DIR/NAME.csv and figures")
    w.add_argument("name", choices=sorted(STUDIES))
    w.add_argument("--out", type=Path, default=Path("results"))
    g = w.add_mutually_exclusive_group()
    g.add_argument("--workers", type=_positive_int, default=None,
                   help="local worker processes (default: number of cores)")
    g.add_argument("--scheduler", default=None, help="address of a Dask scheduler")
    w.add_argument("--points", type=_positive_int, default=None,
                   help="grid values per axis, or number of random samples")
    w.add_argument("--no-progress", action="store_true")
    w.add_argument("--no-figures", action="store_true")
    r = sub.add_parser("report", help="exam, comparison and every sweep in DIR/REPORT.md "
                       "and REPORT.html")
    r.add_argument("--out", type=Path, default=Path("results"))
    r.add_argument("--workers", type=_positive_int, default=None)
    r.add_argument("--no-progress", action="store_true")
    return p


def _positive_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}") from None
    if v <= 0:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}")
    return v


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    if args.command == "exam":
        from studies.exam.run import run
        from studies.summary import print_exam_summary
        print_exam_summary(run(args.out, figures=not args.no_figures).json, args.out)
    elif args.command == "compare":
        from studies.compare.run import run_comparison, write_outputs
        from studies.summary import print_compare_summary
        try:
            data = run_comparison(tuple(args.accel), tuple(args.jerk), repeats=args.repeats)
        except ValueError as exc:        # InvalidInputError included: bad bounds
            print(f"error: {exc}", file=sys.stderr)
            return 2
        write_outputs(data, args.out, figures=not args.no_figures)
        print_compare_summary(data.json, args.out)
    elif args.command == "sweep":
        from studies.sweeps.run import run_named
        summary = run_named(args.name, args.out, points=args.points, workers=args.workers,
                            scheduler=args.scheduler, progress=not args.no_progress,
                            figures=not args.no_figures).summary
        print(f"{summary.name}: {summary.written} points written, {summary.skipped} already "
              f"done, {summary.failed} failed, {summary.seconds:.1f} s -> {summary.csv}")
        if summary.interrupted:
            print("interrupted: rerun the same command to resume", file=sys.stderr)
            return 130
    elif args.command == "report":
        from studies.report import build_report
        path = build_report(args.out, workers=args.workers, progress=not args.no_progress)
        print(f"wrote {path} and {path.with_suffix('.html')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
