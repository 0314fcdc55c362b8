"""Latitude/longitude ↔ the local NED frame of a geographic scenario (pyproj, WGS 84).

The local frame is an **azimuthal equidistant projection centred at the scenario's origin** on the WGS 84
ellipsoid (PROJ ``aeqd``): distances and bearings from the origin are the true geodesic ones, the projection is
exact at the origin and inverts exactly, and within the 10–20 km of an encounter its scale error stays below
10⁻⁵ (a few centimetres). Grid north of the frame is true north at the origin only; elsewhere the meridian
convergence γ (a fraction of a degree at encounter ranges) turns true courses (AIS COG, compass) into grid
courses: ``grid = true + γ`` (:meth:`GeoFrame.grid_course_rad`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from colav_explain.units import rad, wrap_to_pi

if TYPE_CHECKING:
    from pyproj import Geod, Transformer

Array = NDArray[np.float64]


@lru_cache(maxsize=1)
def _wgs84() -> Geod:
    # pyproj is imported on first use: a run of a scenario in the NED frame never needs it (CLI start-up time)
    from pyproj import Geod

    return Geod(ellps="WGS84")


def distance_m(lat1_deg: float, lon1_deg: float, lat2_deg: float, lon2_deg: float) -> float:
    """Geodesic distance between two WGS 84 positions (m)."""
    return float(_wgs84().inv(lon1_deg, lat1_deg, lon2_deg, lat2_deg)[2])


@lru_cache(maxsize=32)
def _transformer(lat_deg: float, lon_deg: float) -> Transformer:
    from pyproj import Transformer

    aeqd = f"+proj=aeqd +lat_0={lat_deg!r} +lon_0={lon_deg!r} +x_0=0 +y_0=0 +ellps=WGS84 +units=m +no_defs"
    return Transformer.from_crs("EPSG:4326", aeqd, always_xy=True)


@dataclass(frozen=True, slots=True)
class GeoFrame:
    """The local NED frame of a geographic scenario, centred at ``(lat_deg, lon_deg)`` (WGS 84 degrees)."""

    lat_deg: float
    lon_deg: float

    def to_ned(self, lat_deg: ArrayLike, lon_deg: ArrayLike) -> tuple[Array, Array]:
        """(north_m, east_m) of WGS 84 positions."""
        east, north = _transformer(self.lat_deg, self.lon_deg).transform(
            np.asarray(lon_deg, float), np.asarray(lat_deg, float), errcheck=True)
        return np.asarray(north, float), np.asarray(east, float)

    def to_geo(self, north_m: ArrayLike, east_m: ArrayLike) -> tuple[Array, Array]:
        """(lat_deg, lon_deg) of local NED positions."""
        lon, lat = _transformer(self.lat_deg, self.lon_deg).transform(
            np.asarray(east_m, float), np.asarray(north_m, float), direction="INVERSE", errcheck=True)
        return np.asarray(lat, float), np.asarray(lon, float)

    def convergence_rad(self, lat_deg: float, lon_deg: float) -> float:
        """Meridian convergence γ at a position: the grid direction of true north, clockwise from grid north."""
        if abs(lat_deg) > 89.9:
            return 0.0
        step_deg = 1e-4
        n0, e0 = self.to_ned(lat_deg, lon_deg)
        n1, e1 = self.to_ned(lat_deg + step_deg, lon_deg)
        return math.atan2(float(e1 - e0), float(n1 - n0))

    def grid_course_rad(self, true_course_deg: float, lat_deg: float, lon_deg: float) -> float:
        """A true course (degrees from true north) at a position as a grid course of this frame (rad)."""
        return float(wrap_to_pi(rad(true_course_deg) + self.convergence_rad(lat_deg, lon_deg)))

    def true_course_rad(self, grid_course_rad: float, north_m: float, east_m: float) -> float:
        """A grid course (rad) at a local position as a true course (rad, clockwise from true north)."""
        lat, lon = self.to_geo(north_m, east_m)
        return float(wrap_to_pi(grid_course_rad - self.convergence_rad(float(lat), float(lon))))
