r"""Writing results (JSON with plain floats and lists) and timing calls."""

from __future__ import annotations

import json
import math
import statistics
import time
from pathlib import Path

import numpy as np


def plain(obj):
    r"""Convert numpy scalars/arrays (recursively) to plain floats and lists."""
    if isinstance(obj, dict):
        return {str(k): plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return plain(obj.tolist())
    if isinstance(obj, (np.bool_, bool)):
        return bool(obj)
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        v = float(obj) + 0.0
        return v if math.isfinite(v) else str(v)
    return obj


def write_json(path: Path, data) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(plain(data), indent=2) + "\n")
    return path


def timed(fn, repeats: int = 1):
    r"""Run ``fn`` ``repeats`` times: ``(last result, median wall time [s])``."""
    times, out = [], None
    for _ in range(max(1, repeats)):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return out, statistics.median(times)
