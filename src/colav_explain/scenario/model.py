"""Scenario value types (radians, metres, seconds inside)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any


@dataclass(frozen=True, slots=True)
class Route:
    """The own ship's planned route: straight legs between waypoints, followed by LOS guidance."""

    waypoints_m: tuple[tuple[float, float], ...]
    """(north_m, east_m) of each waypoint; at least two."""
    speed_mps: float
    """Planned speed along the route (the autopilot's speed reference)."""
    lookahead_m: float | None = None
    """LOS lookahead distance Δ; ``None`` takes the vessel model's default."""
    acceptance_radius_m: float | None = None
    """Waypoint acceptance radius; ``None`` takes the vessel model's default."""


@dataclass(frozen=True, slots=True)
class OwnShipSpec:
    """Initial state, vessel model and route of the own ship."""

    model: str
    north_m: float
    east_m: float
    course_rad: float
    speed_mps: float
    route: Route


@dataclass(frozen=True, slots=True)
class TargetSpec:
    """A target vessel: straight at constant velocity, or a simple COLREG give-way maneuver (``behaviour``)."""

    id: str
    north_m: float
    east_m: float
    course_rad: float
    speed_mps: float
    length_m: float = 20.0
    width_m: float = 5.0
    behaviour: str = "straight"
    """``straight`` or ``give-way`` (see :mod:`colav_explain.sim.target_behaviour`)."""


@dataclass(frozen=True, slots=True)
class Scenario:
    """A complete, validated scenario."""

    format_version: int
    id: str
    title: str
    description: str
    duration_s: float
    time_step_s: float
    own_ship: OwnShipSpec
    targets: tuple[TargetSpec, ...]
    planner: dict[str, Any] = field(default_factory=dict)
    """Planner parameter overrides by ``SbmpcParams`` field name (validated when the params are built)."""
    source: str = "<memory>"
    """Where the scenario came from (file path or ``<memory>``), for error messages."""
