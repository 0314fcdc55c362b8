"""Pure NED geometry: relative bearing, closed-form CPA/TCPA. Positions are (north_m, east_m)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from colav_explain.units import wrap_to_pi


def bearing_rad(from_north_m: ArrayLike, from_east_m: ArrayLike,
                to_north_m: ArrayLike, to_east_m: ArrayLike) -> NDArray[np.float64]:
    """True bearing from one point to another, clockwise from north, in [-π, π)."""
    return wrap_to_pi(np.arctan2(np.asarray(to_east_m) - from_east_m, np.asarray(to_north_m) - from_north_m))


def relative_bearing_rad(heading_rad: ArrayLike, bearing: ArrayLike) -> NDArray[np.float64]:
    """Bearing relative to a heading, positive to starboard, in [-π, π)."""
    return wrap_to_pi(np.asarray(bearing) - np.asarray(heading_rad))


def velocity(course_rad: ArrayLike, speed_mps: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Velocity components (north, east) in m/s from course and speed."""
    course = np.asarray(course_rad, dtype=float)
    speed = np.asarray(speed_mps, dtype=float)
    return speed * np.cos(course), speed * np.sin(course)


def cpa_tcpa(rel_north_m: ArrayLike, rel_east_m: ArrayLike,
             rel_vn_mps: ArrayLike, rel_ve_mps: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Closed-form CPA distance (m) and time (s) for constant velocities.

    ``rel_*`` is the target relative to own ship: p = p_TS - p_OS, v = v_TS - v_OS.
    t_cpa = max(0, -p·v / |v|²), d_cpa = |p + v t_cpa|; for |v| ≈ 0, t_cpa = 0 and d_cpa = |p|.
    """
    pn, pe = np.asarray(rel_north_m, float), np.asarray(rel_east_m, float)
    vn, ve = np.asarray(rel_vn_mps, float), np.asarray(rel_ve_mps, float)
    v2 = vn * vn + ve * ve
    moving = v2 > 1e-12
    t = np.where(moving, -(pn * vn + pe * ve) / np.where(moving, v2, 1.0), 0.0)
    t = np.maximum(t, 0.0)
    d = np.hypot(pn + vn * t, pe + ve * t)
    return d, t
