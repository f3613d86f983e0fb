r"""The exam of February 16, 2024 (Robotics 1) as data.

The numbers live once, in ``exam_data.json`` beside this module (package data;
``tests/conftest.py`` reads the same file): the *problem statements* (lengths,
angles, bounds) as :data:`EX1` ... :data:`EX4`, the numbers printed in the
exam's solution as :data:`PRINTED` (only for the side-by-side table of
``exam.md`` and for the tests; never fed to the library) and the verified
values of the errata as :data:`VERIFIED`.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np

DATA_FILE = Path(__file__).with_name("exam_data.json")
_PI = re.compile(r"^(-?)(\d*)\*?pi(?:/(\d+))?$")


def _value(v):
    r"""JSON -> Python: lists become tuples, ``"k*pi/n"`` strings become floats."""
    if isinstance(v, dict):
        return {k: _value(x) for k, x in v.items()}
    if isinstance(v, list):
        return tuple(_value(x) for x in v)
    if isinstance(v, str) and (m := _PI.match(v)):
        k = int(m.group(2) or 1) * (-1 if m.group(1) else 1)
        x = k * np.pi
        return x / int(m.group(3)) if m.group(3) else x
    return v


def load(path: Path = DATA_FILE) -> dict:
    r"""The whole data file, angles evaluated, lists as tuples."""
    raw = json.loads(Path(path).read_text())
    return {k: _value(v) for k, v in raw.items() if not k.startswith("_")}


_DATA = load()
EX1 = _DATA["problem"]["exercise1"]   # two planar cameras and a PPR robot [m, rad]
EX2 = _DATA["problem"]["exercise2"]   # cylindrical robot
EX3 = _DATA["problem"]["exercise3"]   # 2R arm, rest-to-rest from A to B with tangents
EX4 = _DATA["problem"]["exercise4"]   # 3R spatial arm on a helix


def _lists(v):
    return {k: _lists(x) for k, x in v.items()} if isinstance(v, dict) else \
        [_lists(x) for x in v] if isinstance(v, tuple) else v


PRINTED = _lists(_DATA["printed"])    # as printed (lists, for the tables)
VERIFIED = _lists(_DATA["verified"])  # errata: the verified values


def exam_helix():
    r"""The helix of exercise 4 as a :class:`planning.tracking.curves.Helix`."""
    from planning.tracking.curves import Helix

    d = EX4
    return Helix(d["r"], d["h0"], d["h"], s_end=d["v"] * d["t_end"])
