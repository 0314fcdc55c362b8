"""The only place that converts units. Radians, metres and m/s inside; degrees and knots at the edges."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

KNOT_MPS = 1852.0 / 3600.0
"""One knot in metres per second."""
NAUTICAL_MILE_M = 1852.0
"""One nautical mile in metres."""


def deg(value_rad: float) -> float:
    """Radians to degrees for one scalar."""
    return math.degrees(value_rad)


def rad(value_deg: float) -> float:
    """Degrees to radians for one scalar."""
    return math.radians(value_deg)


def mps_to_knots(speed_mps: float) -> float:
    """Metres per second to knots."""
    return speed_mps / KNOT_MPS


def knots_to_mps(speed_kn: float) -> float:
    """Knots to metres per second."""
    return speed_kn * KNOT_MPS


def wrap_to_pi(angle_rad: ArrayLike) -> NDArray[np.float64]:
    """Wrap angles to [-π, π) (vectorised)."""
    return (np.asarray(angle_rad, dtype=float) + np.pi) % (2.0 * np.pi) - np.pi


def course_deg_0_360(course_rad: float) -> float:
    """A course in radians as degrees in [0, 360), the way a navigator reads it."""
    value = math.degrees(course_rad) % 360.0
    return 0.0 if value >= 359.9999999 else value
