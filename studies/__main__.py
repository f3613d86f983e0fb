r"""Command line: ``python -m studies {exam,compare,sweep,report} ...``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m studies",
                                description="Exam report, comparisons and sweeps.")
    sub = p.add_subparsers(dest="command", required=True)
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
    return p


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    if args.command == "exam":
        from .exam import run
        from .summary import print_exam_summary
        data = run(args.out, figures=not args.no_figures)
        print_exam_summary(data, args.out)
    elif args.command == "compare":
        from .compare import run_comparison, write_outputs
        from .summary import print_compare_summary
        try:
            data = run_comparison(tuple(args.accel), tuple(args.jerk), repeats=args.repeats)
        except ValueError as exc:        # InvalidInputError included: bad bounds
            print(f"error: {exc}", file=sys.stderr)
            return 2
        write_outputs(data, args.out, figures=not args.no_figures)
        print_compare_summary(data, args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
