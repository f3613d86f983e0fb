r"""Readable console summaries (studies only print)."""

from __future__ import annotations

import sys

from studies.markdown import fmt


def print_exam_summary(data: dict, out_dir) -> None:
    for section, values in data.items():
        if not isinstance(values, dict):
            continue
        print(f"== {section}")
        for k, v in values.items():
            if isinstance(v, str) and "\n" in v:
                v = v.replace("\n", " ")
            if isinstance(v, dict):
                v = {kk: (fmt(vv) if not isinstance(vv, str) else vv) for kk, vv in v.items()}
            print(f"  {k}: {fmt(v) if not isinstance(v, (str, dict)) else v}")
    print(f"wrote {out_dir}/exam.json and {out_dir}/exam.md")


def print_compare_summary(data: dict, out_dir) -> None:
    print(f"{'method':42s} {'T [s]':>10s} {'ratio':>8s} {'verified':>9s} {'time [ms]':>10s}")
    for r in data["rows"]:
        T = "n/a" if r["T"] is None else f"{r['T']:.6f}"
        ratio = "n/a" if r["ratio_to_reference"] is None else f"{r['ratio_to_reference']:.5f}"
        ver = "n/a" if r["verified"] is None else ("yes" if r["verified"] else "NO")
        ms = "n/a" if r["solve_time_s"] is None else f"{1e3 * r['solve_time_s']:.2f}"
        print(f"{r['method']:42s} {T:>10s} {ratio:>8s} {ver:>9s} {ms:>10s}")
    stem = "compare" if data.get("problem", "exam") == "exam" else f"compare-{data['problem']}"
    print(f"wrote {out_dir}/{stem}.json, {stem}.csv, {stem}.md")


def sweep_line(s) -> str:
    r"""One console line for a sweep: what it did and how long it took."""
    extra = "".join([f", {s.retried} errors retried" if s.retried else "",
                     ", CSV rebuilt from NAME.sqlite" if s.repaired else ""])
    return (f"sweep {s.name}: {s.written} points written, {s.skipped} already done, "
            f"{s.failed} failed{extra}, {s.seconds:.1f} s -> {s.csv}")


def print_sweep_summary(s) -> int:
    r"""Print the sweep's line (and, on stderr, why it stopped); returns the exit status."""
    print(sweep_line(s))
    if s.interrupted:
        print("interrupted: rerun the same command to resume", file=sys.stderr)
        return 130
    if s.lost:
        print(f"error: {s.name}: lost the cluster ({s.lost}); {s.skipped + s.written} of "
              f"{s.total} points kept, rerun to resume", file=sys.stderr)
        return 1
    if not s.complete:
        print(f"error: {s.name}: {s.total - s.skipped - s.written} points lost with a worker; "
              "rerun the same command to complete", file=sys.stderr)
        return 1
    return 0
