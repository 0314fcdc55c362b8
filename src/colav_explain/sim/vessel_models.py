"""Vessel models as pure functions: a first-order course and speed response with rate limits.

State (north_m, east_m, course_rad, speed_mps); command (course_cmd_rad, speed_cmd_mps):

    dN/dt = U cos χ,   dE/dt = U sin χ,
    dχ/dt = sat(wrap(χ_d − χ) / T_χ, ±r_max),
    dU/dt = sat((sat(U_d, 0, U_max) − U) / T_U, ±a_max).

Every function accepts scalars or arrays of any (matching) shape and never modifies its inputs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from colav_explain.errors import Problem, ScenarioError
from colav_explain.units import rad, wrap_to_pi

Array = NDArray[np.float64]
_TWO_PI = 2.0 * np.pi


@dataclass(frozen=True, slots=True)
class VesselModel:
    """Parameters of a first-order kinematic vessel model."""

    id: str
    """Model id used in scenario files."""
    description: str
    length_m: float
    width_m: float
    course_time_constant_s: float
    """T_χ: time constant of the course response."""
    speed_time_constant_s: float
    """T_U: time constant of the speed response."""
    max_turn_rate_rad_s: float
    """r_max: course rate limit."""
    max_acceleration_mps2: float
    """a_max: speed rate limit (both signs)."""
    max_speed_mps: float
    """U_max: the speed command is saturated to [0, U_max]."""
    lookahead_m: float
    """Default LOS lookahead distance Δ for routes sailed by this model."""
    acceptance_radius_m: float
    """Default waypoint acceptance radius."""


TELEMETRON = VesselModel(
    id="telemetron",
    description="Telemetron 8.45 m RBB (Maritime Robotics): fast and agile, up to about 17 m/s",
    length_m=8.45, width_m=2.71,
    course_time_constant_s=3.0, speed_time_constant_s=5.0,
    max_turn_rate_rad_s=rad(10.0), max_acceleration_mps2=1.0, max_speed_mps=17.0,
    lookahead_m=300.0, acceptance_radius_m=30.0,
)
"""Telemetron. T_χ 3 s and T_U 5 s are colav-simulator's CSOG defaults; r_max 10°/s lies between its
4°/s and the kinetic model's 15°/s; U_max 17 m/s from the paper."""

FERRY = VesselModel(
    id="ferry",
    description="100 m double-ended car ferry: high inertia, slow turn rate",
    length_m=100.0, width_m=16.0,
    course_time_constant_s=20.0, speed_time_constant_s=60.0,
    max_turn_rate_rad_s=rad(1.0), max_acceleration_mps2=0.1, max_speed_mps=10.0,
    lookahead_m=700.0, acceptance_radius_m=250.0,
)
"""A ~100 m ferry: 1°/s turn rate (a 460 m turning radius at 8 m/s), slow speed response."""

MODELS: dict[str, VesselModel] = {m.id: m for m in (TELEMETRON, FERRY)}
"""The built-in vessel model library, by id."""


def get_model(model_id: str, source: str = "<input>", key_path: str = "own_ship.model") -> VesselModel:
    """Look a vessel model up by id, or raise a :class:`ScenarioError` naming the valid ids."""
    try:
        return MODELS[model_id]
    except KeyError:
        raise ScenarioError(Problem(source, key_path, f"unknown vessel model {model_id!r}; expected one of "
                                                      f"{', '.join(sorted(MODELS))}")) from None


def rates(course_rad: Array | float, speed_mps: Array | float, course_cmd_rad: Array | float,
          speed_cmd_mps: Array | float, model: VesselModel) -> tuple[Array, Array]:
    """Course rate (rad/s) and acceleration (m/s²) of the first-order model."""
    error = (np.subtract(course_cmd_rad, course_rad) + np.pi) % _TWO_PI - np.pi
    r_max, a_max = model.max_turn_rate_rad_s, model.max_acceleration_mps2
    course_rate = np.minimum(np.maximum(error * (1.0 / model.course_time_constant_s), -r_max), r_max)
    target = np.minimum(np.maximum(speed_cmd_mps, 0.0), model.max_speed_mps)
    accel = np.minimum(np.maximum((target - speed_mps) * (1.0 / model.speed_time_constant_s), -a_max), a_max)
    return course_rate, accel


def rk4_step(north_m: Array | float, east_m: Array | float, course_rad: Array | float, speed_mps: Array | float,
             course_cmd_rad: Array | float, speed_cmd_mps: Array | float, model: VesselModel,
             dt_s: float) -> tuple[Array, Array, Array, Array]:
    """Advance the state by one classical Runge-Kutta 4 step with the command held over the step.

    Returns new (north_m, east_m, course_rad, speed_mps); the course is wrapped to [-π, π).
    """
    half = 0.5 * dt_s
    c1, u1 = np.asarray(course_rad, float), np.asarray(speed_mps, float)
    r1, a1 = rates(c1, u1, course_cmd_rad, speed_cmd_mps, model)
    c2, u2 = c1 + half * r1, u1 + half * a1
    r2, a2 = rates(c2, u2, course_cmd_rad, speed_cmd_mps, model)
    c3, u3 = c1 + half * r2, u1 + half * a2
    r3, a3 = rates(c3, u3, course_cmd_rad, speed_cmd_mps, model)
    c4, u4 = c1 + dt_s * r3, u1 + dt_s * a3
    r4, a4 = rates(c4, u4, course_cmd_rad, speed_cmd_mps, model)
    sixth = dt_s / 6.0
    vn = u1 * np.cos(c1) + 2.0 * u2 * np.cos(c2) + 2.0 * u3 * np.cos(c3) + u4 * np.cos(c4)
    ve = u1 * np.sin(c1) + 2.0 * u2 * np.sin(c2) + 2.0 * u3 * np.sin(c3) + u4 * np.sin(c4)
    course = wrap_to_pi(c1 + sixth * (r1 + 2.0 * r2 + 2.0 * r3 + r4))
    speed = np.maximum(u1 + sixth * (a1 + 2.0 * a2 + 2.0 * a3 + a4), 0.0)
    return np.asarray(north_m) + sixth * vn, np.asarray(east_m) + sixth * ve, course, speed
