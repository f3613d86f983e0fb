r"""Trajectory planning: paths, timing laws, feasibility, minimum time, tracking.

Solver adapters (toppra, ruckig, casadi) live in their own modules and are
imported lazily, so that ``import planning`` stays fast.
"""
