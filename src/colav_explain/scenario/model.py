"""Scenario value types (radians, metres, seconds inside)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray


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


@dataclass(frozen=True, slots=True, eq=False)
class TargetTrack:
    """A recorded target track: timestamped positions, interpolated linearly (arrays of shape (n_points,)).

    ``course_rad``/``speed_mps`` are the reported course and speed at each point (e.g. AIS COG/SOG), or ``None``
    when only positions were recorded (the velocity is then that of each straight segment).
    """

    times_s: NDArray[np.float64]
    """Scenario time of each point, strictly increasing; the first at or before 0."""
    north_m: NDArray[np.float64]
    east_m: NDArray[np.float64]
    course_rad: NDArray[np.float64] | None = None
    speed_mps: NDArray[np.float64] | None = None


@dataclass(frozen=True, slots=True)
class TargetRoute:
    """A target's planned route: it starts at the first waypoint at t = 0 and sails each leg at its speed."""

    waypoints_m: tuple[tuple[float, float], ...]
    """(north_m, east_m) of each waypoint; at least two."""
    speeds_mps: tuple[float, ...]
    """Speed on each leg (one fewer than waypoints), > 0."""


@dataclass(frozen=True, slots=True)
class TargetSpec:
    """A target vessel: its state at t = 0 and how it moves (straight unless a track, route or give-way is set)."""

    id: str
    north_m: float
    east_m: float
    course_rad: float
    speed_mps: float
    length_m: float = 20.0
    width_m: float = 5.0
    behaviour: str = "straight"
    """``straight`` or ``give-way`` (see :mod:`colav_explain.sim.target_behaviour`)."""
    track: TargetTrack | None = None
    """Follows this recorded track (the state above is the track's at t = 0)."""
    route: TargetRoute | None = None
    """Follows this route (the state above is the route's at t = 0)."""


@dataclass(frozen=True, slots=True)
class GeoOrigin:
    """The WGS 84 position of the local frame's origin (degrees, at the edge; see ``scenario/geo.py``)."""

    lat_deg: float
    lon_deg: float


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
    origin: GeoOrigin | None = None
    """Geographic origin of the NED frame, when the scenario was given in (or located by) latitude/longitude."""
