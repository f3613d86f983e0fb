r"""The one registry of sweeps: ``python -m studies sweep NAME``.

Each entry holds the study's parameter space (sized by ``--points``), its point
function (module level, so that it pickles by reference to the workers), the extra
CSV columns, the default size, the description and the figure function.  The
engine does not know this table: the run passes it the point function.
"""

from __future__ import annotations

from dataclasses import dataclass

from studies.sweeps import (
    accel_bounds,
    grid_resolution,
    jerk_bounds,
    random_tasks,
    random_waypoints,
    tangent_magnitudes,
    velocity_bounds,
)


@dataclass(frozen=True)
class Study:
    name: str
    space: object            # points -> ParameterSpace
    fn: object               # (point, settings) -> rows (module-level, picklable)
    columns: list
    default_points: int
    description: str
    figures: object          # (rows, out, baseline) -> (figure paths, Markdown table)
    baseline: dict | None = None   # a point evaluated beside the sweep for the summary
    settings: dict | None = None   # passed to fn; part of the sweep's identity


def _study(module) -> Study:
    return Study(module.NAME, module.space, module.point, list(module.COLUMNS),
                 module.DEFAULT_POINTS, module.DESCRIPTION, module.figures,
                 getattr(module, "BASELINE", None), getattr(module, "SETTINGS", None))


STUDIES = {s.name: s for s in map(_study, (velocity_bounds, tangent_magnitudes, accel_bounds,
                                           grid_resolution, random_tasks, random_waypoints,
                                           jerk_bounds))}
