r"""``exam.md``: the exam's answers beside the printed ones."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .io import fmt, md_table
from .problems import PRINTED


def _agree(ours, printed, digits: int) -> str:
    try:
        a, b = np.asarray(ours, float), np.asarray(printed, float)
        if a.shape != b.shape:
            return "-"
        return "yes" if np.all(np.abs(a - b) <= 0.5 * 10.0**-digits + 1e-12) else \
            "**no** (see errata)"
    except (TypeError, ValueError):
        return "-"


def _rows(section: str, data: dict, keys: dict[str, int]):
    printed = PRINTED.get(section, {})
    rows = []
    for key, digits in keys.items():
        if key not in data:
            continue
        p = printed.get(key)
        rows.append([f"`{key}`", fmt(data[key], digits),
                     "-" if p is None else fmt(p, digits),
                     "-" if p is None else _agree(data[key], p, digits)])
    return rows


HEADER = ["quantity", "computed", "printed in the exam", "agrees to printed digits"]


def write_markdown(data: dict, path: Path, figures: list[Path]) -> Path:
    lines = ["# Robotics 1, February 16, 2024: the exam recomputed", "",
             "Every number below is computed by the toolkit from the exam's data "
             "(`studies/problems.py`). Where a computed value disagrees with the printed "
             "one, the computed value is verified by an independent route and the "
             "discrepancy is explained in [the errata](../docs/errata.md) "
             "(`docs/errata.md` in the repository).", ""]
    if "exercise1" in data:
        lines += ["## Exercise 1: stereo triangulation and PPR inverse kinematics", "",
                  md_table(HEADER, _rows("exercise1", data["exercise1"],
                                         {"A": 6, "b": 6, "c2_p": 4, "c1_p": 4, "b_p": 4,
                                          "alpha_d": 4, "q": 4})), ""]
    if "exercise2" in data:
        e = data["exercise2"]
        lines += ["## Exercise 2: cylindrical robot", "",
                  f"D-H table (rows alpha, a, d, theta; joints {e['joint_kinds']}): "
                  f"{fmt(e['dh_table'])}", "",
                  f"T03(q) (casadi): `{e['T03_symbolic'].replace(chr(10), ' ')}`", "",
                  f"det J(q) (casadi, equal to q3 since s1^2 + c1^2 = 1): `{e['det_J']}`", "",
                  f"At q_s = {fmt(e['q_s'])}: N(J) basis {fmt(e['null_J'])}, "
                  f"N(J^T) basis {fmt(e['null_JT'])}", "",
                  f"IK of p_d = {fmt(e['p_d'])}: all solutions {fmt(e['ik_solutions'])}; "
                  f"within the limits {fmt(e['ik_limits'])}: "
                  f"{fmt(e['ik_solutions_within_limits'])}", ""]
    for extra in ("exercise3_md", "compare_md"):
        if extra in data:
            lines += [data[extra], ""]
    if "exercise4" in data:
        e = data["exercise4"]
        lines += ["## Exercise 4: 3R arm tracking a helix", "",
                  md_table(HEADER, _rows("exercise4", e,
                                         {"p0": 4, "pd0": 4, "e0": 4, "dist_lowest": 4,
                                          "dist_highest": 4, "J0": 4, "RF0": 4, "omega": 4,
                                          "gain_base_frame": 4, "qdot0": 4})), "",
                  f"Whole helix inside the workspace: {fmt(e['workspace_ok'])} (minimum "
                  f"distance to the boundary {fmt(e['min_distance_to_workspace_boundary'])}).",
                  "",
                  f"Minimum distance to a singularity: "
                  f"{e['min_distance_to_singularity']['value']:.4f} m at s = "
                  f"{e['min_distance_to_singularity']['s']:.4f} "
                  f"({e['min_distance_to_singularity']['measure']}).", ""]
        if "decay_rates" in e:
            lines += [f"Measured decay rates (t, n, b): {fmt(e['decay_rates'])} 1/s; "
                      f"error norm at t = 3 s: {e['max_error_at_T']:.3e} m.", ""]
    if figures:
        lines += ["## Figures", ""]
        lines += [f"![{f.stem}](figures/{f.name})" for f in figures]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")
    return path
