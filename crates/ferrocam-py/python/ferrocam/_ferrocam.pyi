"""Typed stubs of the native module. SI units: rad, s, N·m, kg·m² (see each docstring)."""

from os import PathLike
from typing import Any, Literal, TypeAlias, overload

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
FloatArray: TypeAlias = npt.NDArray[np.float64]
PathArg: TypeAlias = str | PathLike[str]

class FerrocamError(ValueError): ...
class ArgumentError(FerrocamError): ...
class ConfigError(FerrocamError): ...
class LoadError(FerrocamError): ...
class ProfileError(FerrocamError): ...
class OptimizeError(FerrocamError): ...
class SimulationError(FerrocamError): ...
class EstimateError(FerrocamError): ...
class OtgError(FerrocamError): ...
class IdentifyError(FerrocamError): ...
class RobotError(FerrocamError): ...
class SizingError(FerrocamError): ...

class Load:
    """J_l(θ) [kg·m²], dJ_l/dθ [kg·m²/rad], T_l(θ) [N·m] at motor angles θ [rad from A]."""
    def inertia(self, theta: ArrayLike) -> FloatArray: ...
    def slope(self, theta: ArrayLike) -> FloatArray: ...
    def torque(self, theta: ArrayLike) -> FloatArray: ...
    def check_motion(self, start: float, end: float, rotor_inertia: float = 0.0) -> None: ...
    @property
    def domain(self) -> tuple[float, float] | None: ...
    @property
    def is_constant(self) -> bool: ...
    @property
    def kind(self) -> Literal["constant", "table", "slider-crank", "polynomial"]: ...

def load_table(theta: ArrayLike, inertia: ArrayLike, torque: ArrayLike | None = None) -> Load: ...
def load_slider_crank(
    crank_radius: float = 0.05,
    rod_length: float = 0.22,
    rod_com: float = 0.11,
    rod_mass: float = 0.3,
    sledge_mass: float = 2.264,
    rod_inertia: float = 0.00121,
    crank_inertia: float = 0.001134,
    offset: float | None = None,
    stroke: float | None = None,
    gravity: tuple[float, float] = (0.0, 0.0),
) -> Load: ...
def load_polynomial(coefficients: ArrayLike, stroke: float) -> Load: ...
def load_constant(inertia: float, torque: float = 0.0) -> Load: ...
def load_reference() -> Load: ...

Direction: TypeAlias = Literal["forward", "backward"]
Shape: TypeAlias = Literal["trapezoidal", "cycloidal", "polynomial345", "modified_sine"]

class Law:
    """A rest-to-rest law on the scaled axes x, φ ∈ [−1, 1]."""
    def evaluate(self, x: ArrayLike) -> dict[str, FloatArray]: ...
    def movement(self, t: ArrayLike, stroke: float, duration: float) -> dict[str, FloatArray]: ...
    def reversal(self) -> tuple[float, float] | None: ...
    @property
    def direction(self) -> Direction: ...
    @property
    def degree(self) -> int | None: ...
    @property
    def coefficients(self) -> FloatArray | None: ...
    @property
    def free_coefficients(self) -> FloatArray | None: ...

def profile_chebyshev(free_coefficients: ArrayLike | None = None, direction: Direction = "forward") -> Law: ...
def profile_classic(shape: Shape, direction: Direction = "forward") -> Law: ...
def profile_characteristic_values(shape: Shape) -> tuple[float, float, float]: ...

class Optimized:
    """One optimized movement; torques in N·m."""
    direction: Direction
    degree: int
    rms_before: float
    rms_after: float
    peak_before: float
    peak_after: float
    iterations: int
    evaluations: int
    converged: bool
    reversal: tuple[float, float] | None
    solve_time_s: float
    @property
    def free_coefficients(self) -> FloatArray: ...
    @property
    def coefficients(self) -> FloatArray: ...
    @property
    def profile(self) -> Law: ...
    @property
    def rms_change(self) -> float: ...
    @property
    def peak_change(self) -> float: ...

@overload
def optimize_profile(
    config: PathArg | None = None,
    degree: int = 7,
    direction: Literal["forward", "backward"] = "forward",
    *,
    load: Load | None = None,
    include_load_torque: bool | None = None,
    **sections: dict[str, Any],
) -> Optimized: ...
@overload
def optimize_profile(
    config: PathArg | None,
    degree: int,
    direction: Literal["both"],
    *,
    load: Load | None = None,
    include_load_torque: bool | None = None,
    **sections: dict[str, Any],
) -> tuple[Optimized, Optimized]: ...

def sim_simulate(
    config: PathArg | None = None,
    *,
    cycles: int | None = None,
    profile: Literal["cheb5", "optimized"] = "cheb5",
    estimate: bool = False,
    noise: bool = False,
    **sections: dict[str, Any],
) -> tuple[dict[str, FloatArray], list[dict[str, Any]]]: ...
def sim_online(
    config: PathArg | None = None,
    *,
    cycles: int | None = None,
    mass_change: tuple[float, int] | None = None,
    degree: int | None = None,
    **sections: dict[str, Any],
) -> dict[str, Any]: ...

class Estimator:
    """The streaming inertia estimator: one step per controller sample."""
    def __init__(
        self, config: PathArg | None = None, *, frequency: float | None = None, **sections: dict[str, Any]
    ) -> None: ...
    def step(self, position: float, speed: float, torque: float, estimating: bool) -> dict[str, float | bool]: ...
    @property
    def window(self) -> int: ...
    @property
    def last_fit(self) -> FloatArray | None: ...
    def last_load(self) -> Load | None: ...

def estimate_run(
    position: ArrayLike,
    speed: ArrayLike,
    torque: ArrayLike,
    estimating: ArrayLike | None = None,
    *,
    config: PathArg | None = None,
    frequency: float | None = None,
    reference: Load | None = None,
    **sections: dict[str, Any],
) -> dict[str, Any]: ...
def estimate_fit_error(estimate: Load, truth: Load, stroke: float) -> float: ...

class Trajectory:
    """A planned time-optimal trajectory; s, rad, rad/s, N·m, N·m/s."""
    @property
    def duration(self) -> float: ...
    @property
    def continuous_duration(self) -> float: ...
    @property
    def planner(self) -> str: ...
    @property
    def sample_time(self) -> float | None: ...
    @overload
    def at(self, t: float) -> dict[str, float]: ...
    @overload
    def at(self, t: ArrayLike) -> dict[str, FloatArray]: ...
    def samples(self, h: float) -> dict[str, FloatArray]: ...
    def phases(self) -> list[tuple[float, Literal["torque_rate", "torque", "cruise", "line"], float]]: ...
    def limit_violation(self) -> float: ...
    def final_error(self) -> float: ...

def otg_plan(
    start_position: float,
    start_velocity: float,
    start_torque: float,
    target_position: float,
    target_velocity: float,
    torque_rate: float | None,
    torque: float,
    speed: float,
    inertia: float = 1.0,
    gear: float = 1.0,
    *,
    load: Load | None = None,
    mode: Literal["continuous", "sampled"] = "continuous",
    sample_time: float | None = None,
    torque_rate_min: float | None = None,
    torque_min: float | None = None,
    speed_min: float | None = None,
) -> Trajectory: ...
@overload
def otg_plan_batch(
    start_position: ArrayLike,
    start_velocity: ArrayLike,
    start_torque: ArrayLike,
    target_position: ArrayLike,
    target_velocity: ArrayLike,
    torque_rate: ArrayLike,
    torque: ArrayLike,
    speed: ArrayLike,
    inertia: ArrayLike | None = 1.0,
    gear: ArrayLike | None = 1.0,
    *,
    return_reasons: Literal[False] = False,
    threads: int | None = None,
) -> FloatArray: ...
@overload
def otg_plan_batch(
    start_position: ArrayLike,
    start_velocity: ArrayLike,
    start_torque: ArrayLike,
    target_position: ArrayLike,
    target_velocity: ArrayLike,
    torque_rate: ArrayLike,
    torque: ArrayLike,
    speed: ArrayLike,
    inertia: ArrayLike | None = 1.0,
    gear: ArrayLike | None = 1.0,
    *,
    return_reasons: Literal[True],
    threads: int | None = None,
) -> tuple[FloatArray, list[str | None]]: ...

class ArxEstimate:
    """y_{k+1} = Σ a_i y_{k+1−i} + Σ b_i u_{k+1−i}, i = 1…n."""
    @property
    def a(self) -> FloatArray: ...
    @property
    def b(self) -> FloatArray: ...
    @property
    def order(self) -> int: ...
    @property
    def sample_time(self) -> float: ...
    @property
    def method(self) -> Literal["ls", "iv"]: ...
    @property
    def covariance(self) -> FloatArray: ...
    @property
    def standard_errors(self) -> FloatArray: ...
    @property
    def residual_sigma(self) -> float: ...
    @property
    def rows(self) -> int: ...
    def simulate(self, input: ArrayLike) -> FloatArray: ...
    def step_response(self, samples: int) -> FloatArray: ...

def identify_arx_ls(input: ArrayLike, output: ArrayLike, order: int, sample_time: float) -> ArxEstimate: ...
def identify_arx_iv(
    input: ArrayLike, output: ArrayLike, order: int, sample_time: float, instrument_model: ArxEstimate | None = None
) -> ArxEstimate: ...
def identify_pendulum(
    total_time: float, oscillations: float, mass: float, com_distance: float, gravity: float = 9.81
) -> dict[str, float]: ...

class DeltaRobot:
    """The delta robot; positions [m], angles [rad], torques [N·m]; (3,) or (n, 3) arrays."""
    def __init__(self, config: PathArg | None = None, **sections: dict[str, Any]) -> None: ...
    def inverse_kinematics(self, position: ArrayLike) -> FloatArray: ...
    def forward_kinematics(self, theta: ArrayLike) -> FloatArray: ...
    def inverse_dynamics(
        self, position: ArrayLike, velocity: ArrayLike, acceleration: ArrayLike
    ) -> dict[str, FloatArray]: ...

def sizing_cycle_figures(
    config: PathArg | None = None,
    law: Literal["cheb5", "optimized", "trapezoidal", "cycloidal", "polynomial345", "modified_sine"] = "cheb5",
    **sections: dict[str, Any],
) -> dict[str, Any]: ...
