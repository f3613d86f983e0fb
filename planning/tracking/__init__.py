r"""Frenet-frame trajectory tracking: curves, the kinematic control law, closed-loop
simulation."""
