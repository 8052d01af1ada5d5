"""The delta robot: inverse and forward kinematics and inverse dynamics on (n, 3) arrays."""

from ._ferrocam import DeltaRobot

__all__ = ["DeltaRobot"]
