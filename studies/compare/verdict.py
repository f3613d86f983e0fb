r"""The comparison in plain words: a verdict table per problem and one paragraph per
family of methods, from the rows of ``compare.json`` as README.md documents them
(any number of rows; rows may carry a ``case``/``task`` key naming their problem).

Each row is measured against the reference of its own problem class: a method that
follows the given path against the fixed-path optimum (with the same bounds), a method
free to choose its path against the free-path bound (bang-coast-bang per joint, which
ignores the tangents, so a lower bound). Jerk-limited rows are measured against the
velocity-acceleration reference of their class, which is then a lower bound too.
"""

from __future__ import annotations

from studies.markdown import md_table, num
from studies.palette import FAMILIES, family

TOL = 1e-6      # the verifier's relative tolerance


def path_class(row: dict) -> str:
    r"""``"free"`` when the method chooses its own path, else ``"fixed"``."""
    kind = (row.get("path") or "").lower()
    prob = (row.get("problem") or "").lower()
    if kind.startswith(("free", "straight", "none")) or prob.startswith("free"):
        return "free"
    return "fixed"


def _bounds(row: dict) -> str:
    prob = row.get("problem") or ""
    if "J" in prob.replace("fixed", ""):
        return "V+A+J"
    return "V+A" if "A" in prob else "V"


def reference_for(row: dict, refs: dict) -> tuple[str, float | None, bool]:
    r"""``(name, T_ref, is_lower_bound)``: the reference of the row's problem class."""
    own = row.get("problem") or ""
    if "converged estimate" in own and refs.get(own):       # fixed-path-jerk: its own limit
        return "fixed path, V+A+J (converged estimate)", refs[own], False
    cls, b = path_class(row), _bounds(row)
    keys = list(refs)
    if cls == "free":
        k = next((k for k in keys if "free" in k.lower()), None)
        lower = True
    else:
        want = "V+A" if b in ("V+A", "V+A+J") else "V"
        k = next((k for k in keys if k.lower().startswith("fixed")
                  and k.split()[-1] == want), None)
        lower = b == "V+A+J"
    if k is None:
        return (row.get("problem") or "reference", row.get("reference"), False)
    name = "free path, V+A" if cls == "free" else f"fixed path, {k.split()[-1]}"
    return name, refs[k], lower or "lower bound" in k


def _gap(T, ref) -> str:
    if T is None or not ref:
        return "n/a"
    g = T / ref - 1
    if abs(g) < 5e-5:
        return "0 %"
    return f"{'+' if g > 0 else ''}{num(100 * g, 2)} %"


def honours(row: dict) -> str:
    r"""Plain words for the verifier's verdict, with the size of the worst violation."""
    v = row.get("verified")
    if v is None:
        return "no trajectory (a number)"
    extra = "" if row.get("tangents_honoured", True) else "; ignores the tangents"
    if v:
        return "yes" + extra
    w = row.get("worst_violation")
    if w is None:
        return "no" + extra
    if w <= TOL:
        return (f"no: bounds hold (worst excess {num(w, 2)}) but another check fails "
                f"(positions, rest or tangents; see compare.json){extra}")
    size = f"{num(100 * w, 2)} %" if w >= 1e-3 else f"{num(w, 2)} (relative)"
    return f"no: exceeds a bound by {size}{extra}"


def _ms(t) -> str:
    return "n/a" if t is None else num(1e3 * t, 2, "ms")


def _groups(rows: list[dict]) -> dict[str, list[dict]]:
    out: dict[str, list[dict]] = {}
    for r in rows:
        key = r.get("case") or r.get("task") or r.get("scenario") or ""
        out.setdefault(str(key), []).append(r)
    return out


def verdict_table(rows: list[dict], refs: dict) -> str:
    body = []
    for r in rows:
        name, ref, lower = reference_for(r, refs)
        body.append([f"`{r['method']}`", family(r["method"]),
                     _T(r.get("T")), f"{name}: {_T(ref)}" + (" (lower bound)" if lower else ""),
                     _gap(r.get("T"), ref), honours(r), _ms(r.get("solve_time_s"))])
    return md_table(["method", "family", "T", "its reference", "gap", "honours the bounds "
                     "everywhere", "solve time"], body)


def _best(rows, cls=None):
    ok = [r for r in rows if r.get("verified") and r.get("T") is not None
          and r.get("tangents_honoured", True) and (cls is None or path_class(r) == cls)]
    return min(ok, key=lambda r: r["T"]) if ok else None


def _T(x) -> str:
    return num(x, 4, "s", zeros=True)


def _summary(rows, refs) -> list[str]:
    out = []
    within = [r for r in rows if r.get("peak_qddot_over_A") is not None
              and max(r["peak_qddot_over_A"]) <= 1 + TOL]
    b = _best(within) or _best(rows)
    if b is not None:
        name, ref, lower = reference_for(b, refs)
        out.append(f"* **Fastest verified trajectory within every bound (velocity and "
                   f"acceleration): `{b['method']}`**, T = {_T(b['T'])}, "
                   f"{_gap(b['T'], ref)} from its reference ({name}, {_T(ref)}"
                   f"{', a lower bound' if lower else ''}).")
    seen = []
    for r in rows:
        name, ref, lower = reference_for(r, refs)
        if name in seen:
            continue
        seen.append(name)
        mine = [x for x in rows if reference_for(x, refs)[0] == name]
        b = _best(mine)
        best = (f"fastest verified: `{b['method']}`, {_T(b['T'])} ({_gap(b['T'], ref)})"
                if b is not None else "no verified trajectory")
        out.append(f"* {name[0].upper() + name[1:]}: reference {_T(ref)}"
                   f"{' (a lower bound)' if lower else ''}; {best}.")
    bad = [r for r in rows if r.get("verified") is False]
    if bad:
        out.append("* Rejected by the verifier: " + "; ".join(
            f"`{r['method']}` ({honours(r).removeprefix('no: ')})" for r in bad) + ".")
    return out


TITLES = {"analytic": "Analytic", "phase plane": "Phase plane", "toppra": "toppra",
          "casadi": "casadi", "ruckig": "ruckig", "jerk-limited": "Jerk-limited along the path",
          "other": "Other"}
FAMILY_WORDS = {
    "analytic": ("Analytic timings (uniform scaling of a fixed timing law, closed forms): "
                 "exact, instant and always feasible, but slow: a single speed scale "
                 "lets only one instant touch a bound. Use them for a guaranteed answer, "
                 "and the closed-form infimum as the benchmark of the velocity-only problem "
                 "(it needs velocity jumps at the ends, so it is a number, not a motion)."),
    "phase plane": ("The exact phase plane builds the optimum from closed-form arcs (a "
                    "saturated joint moves with constant acceleration, a velocity-limited "
                    "one at constant speed) joined at switching points found as polynomial "
                    "roots: the exact reference of the fixed-path V+A problem, in "
                    "milliseconds, with an exact s(t). Trust it for the optimum T."),
    "toppra": ("toppra (TOPP-RA) solves the fixed-path problem by reachability on a grid: "
               "fast (tens of ms) and within about 1e-4 of the optimum. Its raw "
               "constant-acceleration output overshoots the bounds between gridpoints by "
               "about the grid error (the `-raw` rows); the default output is repaired by "
               "tightening the bounds locally and re-solving, and passes the verifier."),
    "casadi": ("casadi (IPOPT) solves either the fixed-path problem (Verscheure's convex "
               "NLP) or the free-path problem (multiple shooting in joint space, tangents "
               "imposed as cones). The raw fixed-path optimum exceeds the bounds between "
               "nodes (`-raw`); the default is repaired (constraints added where it "
               "overshoots) and verified, at a cost of a few 1e-4 in T. The free-path rows "
               "are the fastest motions that still leave A and reach B along the required "
               "directions."),
    "jerk-limited": ("fixed-path-jerk is the minimum-time motion along the path with jerk "
                     "bounds as well: a direct transcription in casadi whose joint bounds "
                     "hold on every interval (Bernstein enclosures), warm-started from the "
                     "phase plane. Its time lies between the V+A optimum (a lower bound) "
                     "and ruckig along the path (an upper bound); it takes seconds."),
    "ruckig": ("ruckig produces jerk-limited motions in microseconds. Along the path its "
               "path-space limits are derived conservatively from the joint bounds, so it "
               "is safe but slow; in joint space it is fast but takes a straight joint path "
               "and ignores the Cartesian tangents, so it does not solve the exam's task."),
    "other": "Other methods.",
}


def family_paragraphs(rows: list[dict], refs: dict) -> list[str]:
    out = []
    for fam in FAMILIES:
        mine = [r for r in rows if family(r["method"]) == fam]
        if not mine:
            continue
        b = _best(mine)
        tail = ""
        if b is not None:
            name, ref, _ = reference_for(b, refs)
            tail = (f" Here its best verified row is `{b['method']}`: T = {_T(b['T'])} "
                    f"({_gap(b['T'], ref)} from {name}), solved in {_ms(b.get('solve_time_s'))}.")
        out += [f"**{TITLES[fam]}.** {FAMILY_WORDS[fam]}{tail}", ""]
    return out


def verdict_markdown(data: dict, heading: str = "###") -> str:
    r"""The verdict of one comparison (``compare.json``'s content): per problem a summary,
    the verdict table and one paragraph per family."""
    refs = data.get("references", {})
    V, A = data.get("velocity"), data.get("accel")
    lines = [f"Bounds: V = {num(V)} rad/s, A = {num(A)} rad/s², J = {num(data.get('jerk'))} "
             "rad/s³. Every trajectory is checked by the same verifier (exact peak search "
             "plus dense sampling, relative tolerance 1e-6). The gap of a row is measured "
             "against the reference of its own problem: the fixed-path optimum for a method "
             "that follows the exam's path, the free-path bound for a method that chooses "
             "its path.", ""]
    for key, rows in _groups(data["rows"]).items():
        if key:
            lines += [f"{heading} Problem: {key}", ""]
        lines += _summary(rows, refs) + [""]
        lines += [verdict_table(rows, refs), ""]
        lines += family_paragraphs(rows, refs)
    return "\n".join(lines)


def details_table(data: dict) -> str:
    r"""Every row with the verifier's numbers (peaks over the bounds per joint)."""
    body = []
    for r in data["rows"]:
        acc = r.get("peak_qddot_over_A") if "A" in (r.get("problem") or "") else None
        body.append([f"`{r['method']}`", r.get("path", ""), r.get("timing", ""),
                     r.get("problem", ""), num(r.get("peak_qdot_over_V"), 4),
                     num(acc, 4) if acc is not None else
                     f"not bounded here (peak {num(max(r['peak_qddot_over_A']), 2)} x A)"
                     if r.get("peak_qddot_over_A") is not None else "n/a",
                     num(r.get("peak_jerk_over_J"), 4) if r.get("peak_jerk_over_J")
                     else "n/a", r.get("note", "")])
    return md_table(["method", "path", "timing", "problem", "peak |dq/dt| / V",
                     "peak |d²q/dt²| / A", "peak jerk / J", "note"], body)
