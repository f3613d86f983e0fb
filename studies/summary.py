r"""Readable console summaries (studies only print)."""

from __future__ import annotations

from .io import fmt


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
