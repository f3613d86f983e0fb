r"""One palette for every figure of the studies: a colour per family of methods,
a shade per method, a colour per joint, the styles of bounds and references.

Colours are Okabe-Ito (readable by colour-blind readers and in grey print).
Every figure that shows a method takes its colour from :func:`method_color`,
so ``toppra`` is the same green in the bars, the traces and the animation.
"""

from __future__ import annotations

import zlib

from matplotlib.colors import to_rgb

#: family -> base colour
FAMILY_COLORS = {
    "analytic": "#0072B2",      # blue: uniform scaling, closed forms, bounds
    "phase plane": "#000000",   # black: the reference
    "toppra": "#009E73",        # green
    "casadi": "#CC79A7",        # reddish purple
    "ruckig": "#E69F00",        # orange
    "jerk-limited": "#D55E00",  # vermillion: fixed-path-jerk
    "other": "#56B4E9",         # sky blue
}
FAMILIES = tuple(FAMILY_COLORS)

#: joint i -> colour (figures of one trajectory, where the series are joints)
JOINT_COLORS = ("#0072B2", "#D55E00", "#009E73")
#: line styles of joint i (figures where colour already means the method)
JOINT_STYLES = ("-", "--", ":")

BOUND = dict(color="#555555", ls="--", lw=0.9)     # a velocity/acceleration bound
REFERENCE_STYLES = ({"color": "#000000", "ls": "-"}, {"color": "#D55E00", "ls": "--"},
                    {"color": "#0072B2", "ls": "-."}, {"color": "#009E73", "ls": ":"})


def family(method: str) -> str:
    r"""The family of a method name of ``compare.json`` (``toppra-vel-acc`` -> ``toppra``)."""
    m = method.lower()
    if m.startswith("fixed-path-jerk"):
        return "jerk-limited"
    for key in ("toppra", "casadi", "ruckig"):
        if m.startswith(key):
            return key
    if "phase-plane" in m:
        return "phase plane"
    if m.startswith(("exam-", "uniform-scaling", "fixed-path-velocity", "bang-bang")):
        return "analytic"
    return "other"


def _shade(rgb, t: float):
    r"""``t`` in [-1, 1]: towards black (< 0) or white (> 0)."""
    target = (1.0, 1.0, 1.0) if t > 0 else (0.0, 0.0, 0.0)
    a = abs(t)
    return tuple((1 - a) * c + a * g for c, g in zip(rgb, target))


def method_color(method: str):
    r"""The colour of ``method``: its family's colour for the family's main methods, a
    stable lighter or darker shade (from the name) for variants (cone settings, ``-ends``,
    ``-scaled``, ...)."""
    fam = family(method)
    base = to_rgb(FAMILY_COLORS[fam])
    if method in KEY_SHADES:
        return _shade(base, KEY_SHADES[method]) if KEY_SHADES[method] else base
    h = zlib.crc32(method.encode()) % 1000 / 1000.0      # stable across runs
    if fam == "phase plane":
        return _shade(base, 0.25 + 0.4 * h)
    return _shade(base, (h - 0.5) * 0.9)


#: methods drawn in the family colour itself (0) or a fixed shade
KEY_SHADES = {"exam-uniform-scaling": 0.0, "fixed-path-phase-plane": 0.0,
              "toppra-vel-acc-scaled": 0.0, "casadi-free-path": 0.0, "ruckig-path": 0.0,
              "uniform-scaling-cubic": 0.35, "uniform-scaling-quintic": -0.4,
              "uniform-scaling-trapezoidal": 0.6, "toppra-vel-acc": -0.45,
              "toppra-velocity": 0.45, "toppra-velocity-scaled": 0.65,
              "casadi-fixed-path-vel-acc": -0.45, "casadi-fixed-path-velocity": 0.5,
              "casadi-fixed-path-vel-acc-ends": -0.7, "casadi-free-path-jerk": 0.35,
              "ruckig-joint-space": -0.45}


__all__ = ["FAMILY_COLORS", "FAMILIES", "JOINT_COLORS", "JOINT_STYLES", "BOUND",
           "REFERENCE_STYLES", "family", "method_color"]
