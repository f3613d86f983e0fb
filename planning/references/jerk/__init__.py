r"""Jerk-limited minimum-time motion along a fixed path (``fixed-path-jerk``).

:func:`fixed_path_jerk` solves the direct transcription (see :mod:`.solve`);
:func:`jerk_convergence` runs it on a sequence of grids and gives the fitted
order and the Richardson estimate of the converged optimum.
"""

from .convergence import ConvergenceResult, jerk_convergence, richardson
from .solve import DEFAULT_N, METHOD, WarmStart, fixed_path_jerk, va_warm_start
from .trajectory import JerkTrajectory

__all__ = ["fixed_path_jerk", "jerk_convergence", "ConvergenceResult", "richardson",
           "JerkTrajectory", "WarmStart", "va_warm_start", "DEFAULT_N", "METHOD"]
