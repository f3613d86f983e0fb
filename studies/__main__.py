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
    return p


def main(argv=None) -> int:
    args = _parser().parse_args(argv)
    if args.command == "exam":
        from .exam import run
        from .summary import print_exam_summary
        data = run(args.out, figures=not args.no_figures)
        print_exam_summary(data, args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
