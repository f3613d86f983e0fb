r"""``python -m studies compare``: every minimum-time method on exercise 3, verified.

One row per method of :data:`studies.compare.methods.METHODS`; every trajectory
is judged by :func:`planning.verify.verify` against the bounds of the problem it
solves, and its ``T`` is compared with the exact reference for that problem:

* fixed path, velocity bounds only: the closed-form infimum;
* fixed path, velocity and acceleration bounds: the phase-plane reference;
* free path (any path from q_A to q_B at rest): the bang-bang lower bound
  (which ignores the tangents, so it is only a bound);
* jerk-limited rows: the velocity-acceleration reference (a lower bound).
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

from planning.bounds import JointBounds
from planning.verify import verify
from studies.compare.methods import (
    CONE_SETTINGS,
    DEFAULT_CONE,
    JERK_CONVERGENCE_NS,
    METHODS,
    Context,
    Entry,
)
from studies.exam.data import EX3
from studies.exam.tangent import tangent_problem
from studies.io import write_json
from studies.markdown import figure_links, md_table, num

DEFAULT_ACCEL = (10.0, 10.0)
DEFAULT_JERK = (100.0, 100.0)


@dataclass(frozen=True)
class Comparison:
    r"""``json``: the content of ``compare.json``; ``trajectories``: method ->
    ``(trajectory, (s, sdot) profile or None)`` for the figures (not in the JSON)."""

    json: dict
    trajectories: dict = field(default_factory=dict)


@dataclass(frozen=True)
class CompareOutput:
    r"""What ``write_outputs`` wrote: the files, the Markdown text and the figures."""

    files: list
    markdown: str
    figures: list


def _row(e: Entry, c: Context) -> tuple[dict, tuple | None]:
    bare = isinstance(e.result, float)
    T = e.result if bare else e.result.T
    traj = e.traj if e.traj is not None else (None if bare else e.result.trajectory)
    ref = c.refs[e.problem]
    row = {"method": e.method, "path": e.path_kind, "timing": e.timing_kind,
           "problem": e.problem, "T": T, "reference": ref,
           "ratio_to_reference": None if T is None else T / ref,
           "solve_time_s": e.solve_time, "note": e.note,
           "status": "optimal" if bare else e.result.status.value,
           "message": "" if bare else e.result.message}
    if traj is None:
        row.update(verified=None, feasible=None, worst_violation=None,
                   tangents_honoured=None, peak_qdot_over_V=None, peak_qddot_over_A=None,
                   peak_jerk_over_J=None)
        return row, None
    rep = verify(traj, e.bounds, c.bc if e.bcs is None else e.bcs)
    full = verify(traj, c.VAJ if traj.max_order >= 3 else c.VA)
    row.update(verified=rep.feasible and rep.positions_ok, feasible=rep.feasible,
               worst_violation=rep.max_violation, tangents_honoured=bool(rep.directions_ok),
               departure_angle_deg=rep.boundary["departure_direction_deg"][0],
               arrival_angle_deg=rep.boundary["arrival_direction_deg"][0],
               peak_qdot_over_V=full.ratios["velocity"],
               peak_qddot_over_A=full.ratios.get("acceleration"),
               peak_jerk_over_J=full.ratios.get("jerk"))
    return row, (traj, e.profile)


def run_comparison(accel=DEFAULT_ACCEL, jerk=DEFAULT_JERK, repeats: int = 5,
                   cones=CONE_SETTINGS, prob=None, methods=METHODS,
                   jerk_ns=JERK_CONVERGENCE_NS) -> Comparison:
    r"""Every method of ``methods`` on ``prob`` (default: the exam's exercise 3);
    ``jerk_ns``: the grids of the fixed-path-jerk convergence (its converged estimate)."""
    prob = tangent_problem() if prob is None else prob
    c = Context(prob, JointBounds(EX3["V"]), JointBounds(EX3["V"], accel),
                JointBounds(EX3["V"], accel, jerk), repeats=repeats, cones=tuple(cones),
                jerk_ns=tuple(jerk_ns))
    rows, trajs = [], {}
    for m in methods:
        for entry in m.run(c):
            row, drawn = _row(entry, c)
            rows.append(row)
            if drawn is not None:
                trajs[entry.method] = drawn
    data = {"rows": rows, "velocity": [float(x) for x in c.V.v],
            "accel": [float(x) for x in c.VA.a], "jerk": [float(x) for x in c.VAJ.j],
            "references": c.refs,
            "cone_default": {"half_angle_deg": DEFAULT_CONE[0], "fraction": DEFAULT_CONE[1]}}
    return Comparison(data, trajs)


COLUMNS = ["method", "path", "timing", "T", "ratio_to_reference", "problem", "verified",
           "worst_violation", "tangents_honoured", "peak_qdot_over_V", "peak_qddot_over_A",
           "solve_time_s", "note"]


def _cell(v):
    if v is None:
        return "n/a"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, list):
        return "/".join(f"{x:.4f}" for x in v)
    return str(v)


def compare_markdown(data: dict, figs: list[Path]) -> str:
    r"""The text of ``compare.md``."""
    lines = ["# Minimum-time methods on exercise 3", "",
             f"Bounds: V = {num(data['velocity'])} rad/s, A = {num(data['accel'])} rad/s^2, "
             f"J = {num(data['jerk'])} rad/s^3. Every trajectory is judged by the same "
             "verifier "
             "(exact peak search plus dense sampling, tolerance 1e-6 relative); `T` is "
             "compared with the exact reference of the problem the method solves.", "",
             "References: " + "; ".join(f"{k}: {v:.6f} s"
                                        for k, v in data["references"].items()), "",
             md_table([c.replace("_", " ") for c in COLUMNS],
                      [[_cell(r.get(c)) for c in COLUMNS] for r in data["rows"]]), ""]
    lines += figure_links(figs)
    return "\n".join(lines) + "\n"


def write_rows_csv(path: Path, data: dict) -> Path:
    r"""The comparison's rows as CSV (the :data:`COLUMNS`, cells as in ``compare.md``)."""
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(COLUMNS)
        for r in data["rows"]:
            w.writerow([_cell(r.get(c)) for c in COLUMNS])
    return Path(path)


def write_outputs(comparison: Comparison, out: Path, figures: bool = True) -> CompareOutput:
    r"""``compare.json``, ``compare.csv``, ``compare.md`` and the figures."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    data = comparison.json
    files = [write_json(out / "compare.json", data), write_rows_csv(out / "compare.csv", data)]
    figs = []
    if figures:
        from studies.compare.figures import compare_figures
        figs = compare_figures(comparison, out / "figures")
    md = compare_markdown(data, figs)
    (out / "compare.md").write_text(md)
    files.append(out / "compare.md")
    return CompareOutput(files + figs, md, figs)


#: comparison problems beside the exam's: name -> module with ``run(repeats)``
EXTRA_PROBLEMS = ("ur5-waypoints",)


def run_problem(name: str, out: Path, *, repeats: int = 3, figures: bool = True) -> CompareOutput:
    r"""Run a named comparison problem and write ``compare-NAME.json/.csv/.md``.

    Returns the written files, the Markdown and the figures; ``.json`` is the data.
    """
    if name != "ur5-waypoints":
        from planning.errors import InvalidInputError

        raise InvalidInputError(f"problem: one of exam, {', '.join(EXTRA_PROBLEMS)}; got "
                                f"{name!r}")
    from studies.compare.ur5 import run_ur5, ur5_markdown

    data, trajs = run_ur5(repeats=repeats)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    stem = f"compare-{name}"
    files = [write_json(out / f"{stem}.json", data), write_rows_csv(out / f"{stem}.csv", data)]
    figs = []
    if figures:
        from studies.compare.ur5 import ur5_figures

        figs = ur5_figures(data, trajs, out / "figures")
    md = ur5_markdown(data, figs)
    (out / f"{stem}.md").write_text(md)
    files.append(out / f"{stem}.md")
    return ProblemOutput(files + figs, md, figs, data)


@dataclass(frozen=True)
class ProblemOutput(CompareOutput):
    r"""A comparison problem's outputs and its data (``json``)."""

    json: dict = field(default_factory=dict)
