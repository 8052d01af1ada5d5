"""Time-optimal trajectories of one axis: torque-rate-, torque- and speed-limited motion
found by iterating forward and backward in time (A. Bäckström, "Time-Optimal Control by
Iterating Forward and Backward in Time", MSc thesis, Lund University, 2014)."""

from ._ferrocam import Trajectory
from ._ferrocam import otg_plan as plan
from ._ferrocam import otg_plan_batch as plan_batch

__all__ = ["Trajectory", "plan", "plan_batch"]
