"""Time-optimal trajectories: torque-rate-, torque- and speed-limited motion of one axis
found by iterating forward and backward in time (A. Bäckström, "Time-Optimal Control by
Iterating Forward and Backward in Time", MSc thesis, Lund University, 2014), and of several
axes moved together (``plan_multi``: time, phase or no synchronisation)."""

from ._ferrocam import MultiTrajectory, Trajectory
from ._ferrocam import otg_plan as plan
from ._ferrocam import otg_plan_batch as plan_batch
from ._ferrocam import otg_plan_multi as plan_multi

__all__ = ["MultiTrajectory", "Trajectory", "plan", "plan_batch", "plan_multi"]
