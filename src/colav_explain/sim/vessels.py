"""The vessel model library as plain data: each model's parameters, looked up by id (no compiled code).

The models' equations and their compiled kernels are in :mod:`.vessel_models`; this module does not import numba,
so that reading and validating a scenario does not load it.
"""

from __future__ import annotations

from dataclasses import dataclass

from colav_explain.errors import Problem, ScenarioError
from colav_explain.units import rad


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


def model_constants(model: VesselModel) -> tuple[float, float, float, float, float]:
    """(T_χ, T_U, r_max, a_max, U_max) of a model, the scalars the compiled kernels take."""
    return (model.course_time_constant_s, model.speed_time_constant_s, model.max_turn_rate_rad_s,
            model.max_acceleration_mps2, model.max_speed_mps)
