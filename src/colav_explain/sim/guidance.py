"""Lookahead-based LOS guidance (Breivik & Fossen 2008) along straight route legs.

For the active leg from waypoint i with leg angle α, the cross-track error is
e = −(N − N_i) sin α + (E − E_i) cos α and the course reference χ_d = α + atan(−e / Δ).
The leg switches to the next one when the along-track distance passes (leg length − R_a): the ship
is within the acceptance radius R_a of the next waypoint or has passed its normal. After the last
waypoint the last leg is extended. All functions are vectorised over ships (arrays of leg indices).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


@dataclass(frozen=True, slots=True, eq=False)
class RouteGeometry:
    """Precomputed leg geometry of a route (read-only arrays, one entry per leg)."""

    start_north_m: Array
    start_east_m: Array
    angle_rad: Array
    length_m: Array
    speed_mps: float
    lookahead_m: float
    acceptance_radius_m: float

    @staticmethod
    def from_waypoints(waypoints_m: tuple[tuple[float, float], ...], speed_mps: float, lookahead_m: float,
                       acceptance_radius_m: float) -> RouteGeometry:
        """Build the legs of a route from its waypoints."""
        wp = np.asarray(waypoints_m, dtype=float)
        d = np.diff(wp, axis=0)
        arrays = (wp[:-1, 0].copy(), wp[:-1, 1].copy(), np.arctan2(d[:, 1], d[:, 0]), np.hypot(d[:, 0], d[:, 1]))
        for a in arrays:
            a.setflags(write=False)
        return RouteGeometry(*arrays, speed_mps=speed_mps, lookahead_m=lookahead_m,
                             acceptance_radius_m=acceptance_radius_m)

    @property
    def n_legs(self) -> int:
        """Number of legs (waypoints − 1)."""
        return int(self.angle_rad.shape[0])


def leg_coordinates(route: RouteGeometry, north_m: Array | float, east_m: Array | float,
                    leg: NDArray[np.int64] | int) -> tuple[Array, Array]:
    """Along-track distance and cross-track error (m, positive = starboard of the leg) on a leg."""
    dn = np.asarray(north_m) - route.start_north_m[leg]
    de = np.asarray(east_m) - route.start_east_m[leg]
    ca, sa = np.cos(route.angle_rad[leg]), np.sin(route.angle_rad[leg])
    return dn * ca + de * sa, -dn * sa + de * ca


def guide(route: RouteGeometry, north_m: Array | float, east_m: Array | float,
          leg: NDArray[np.int64] | int) -> tuple[Array, NDArray[np.int64]]:
    """LOS course reference (rad) and the active leg after waypoint switching, in one pass."""
    leg = np.asarray(leg, dtype=np.int64)
    while True:
        along, cross = leg_coordinates(route, north_m, east_m, leg)
        switch = (along >= route.length_m[leg] - route.acceptance_radius_m) & (leg < route.n_legs - 1)
        if not np.any(switch):
            return route.angle_rad[leg] - np.arctan(cross / route.lookahead_m), leg
        leg = leg + switch


def update_leg(route: RouteGeometry, north_m: Array | float, east_m: Array | float,
               leg: NDArray[np.int64] | int) -> NDArray[np.int64]:
    """Active leg index after waypoint switching (may advance several legs at once)."""
    return guide(route, north_m, east_m, leg)[1]


def los_course(route: RouteGeometry, north_m: Array | float, east_m: Array | float,
               leg: NDArray[np.int64] | int) -> Array:
    """LOS course reference χ_d = α + atan(−e / Δ) (rad) on the active leg."""
    _, cross = leg_coordinates(route, north_m, east_m, leg)
    return route.angle_rad[leg] - np.arctan(cross / route.lookahead_m)
