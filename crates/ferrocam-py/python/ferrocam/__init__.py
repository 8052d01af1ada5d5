"""ferrocam: energy-optimal and time-optimal motion for servo axes whose dynamics change
with position, with the Rust library doing the work and numpy arrays in and out.

Submodules: ``ferrocam.load`` (load models), ``ferrocam.profile`` (Chebyshev and classic
laws), ``ferrocam.sim`` (closed-loop simulation and the on-line experiment),
``ferrocam.estimate`` (the inertia estimator), ``ferrocam.otg`` (time-optimal
trajectories), ``ferrocam.identify``, ``ferrocam.robot`` (the delta robot) and
``ferrocam.sizing``; ``ferrocam.optimize`` is the energy-optimal profile search.

SI units throughout: rad, s, N·m, kg·m². Every error is a ``ferrocam.FerrocamError``
(a ``ValueError``) with the library's message; see the per-area subclasses.
"""

from . import estimate, identify, load, otg, profile, robot, sim, sizing
from ._ferrocam import (
    ArgumentError,
    ConfigError,
    EstimateError,
    FerrocamError,
    IdentifyError,
    Load,
    LoadError,
    MultiTrajectory,
    Optimized,
    OptimizeError,
    OtgError,
    ProfileError,
    RobotError,
    SimulationError,
    SizingError,
    Trajectory,
)
from ._ferrocam import optimize_profile as optimize

__all__ = [
    "ArgumentError",
    "ConfigError",
    "EstimateError",
    "FerrocamError",
    "IdentifyError",
    "Load",
    "LoadError",
    "MultiTrajectory",
    "OptimizeError",
    "Optimized",
    "OtgError",
    "ProfileError",
    "RobotError",
    "SimulationError",
    "SizingError",
    "Trajectory",
    "estimate",
    "identify",
    "load",
    "optimize",
    "otg",
    "profile",
    "robot",
    "sim",
    "sizing",
]
__version__ = "0.1.0"
