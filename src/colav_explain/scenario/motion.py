"""Where a target that follows a recorded track or a route is at a given time (pure kinematics, SI units).

Both return the state a CAS would be given: position and velocity as (north_m, east_m, course_rad, speed_mps).
"""

from __future__ import annotations

import math

import numpy as np

from colav_explain.geometry import velocity
from colav_explain.scenario.model import TargetRoute, TargetTrack

State = tuple[float, float, float, float]
"""(north_m, east_m, course_rad, speed_mps)."""


def _state(north_m: float, east_m: float, vn_mps: float, ve_mps: float) -> State:
    return north_m, east_m, math.atan2(ve_mps, vn_mps), math.hypot(vn_mps, ve_mps)


def _reported_velocity(track: TargetTrack, i: int) -> tuple[float, float]:
    assert track.course_rad is not None and track.speed_mps is not None
    vn, ve = velocity(float(track.course_rad[i]), float(track.speed_mps[i]))
    return float(vn), float(ve)


def track_state(track: TargetTrack, time_s: float) -> State:
    """The track's state at ``time_s``: positions interpolated linearly between points.

    The velocity is the reported one interpolated linearly (north and east components) when the track has
    course and speed, else the velocity of the segment ``time_s`` lies on. After the last point the target keeps
    its last velocity (dead reckoning); before the first it is where the first point is.
    """
    t = track.times_s
    last = len(t) - 1
    reported = track.course_rad is not None and track.speed_mps is not None
    if time_s >= t[last]:
        if reported:
            vn, ve = _reported_velocity(track, last)
        else:
            dt = float(t[last] - t[last - 1])
            vn = float(track.north_m[last] - track.north_m[last - 1]) / dt
            ve = float(track.east_m[last] - track.east_m[last - 1]) / dt
        ahead = time_s - float(t[last])
        return _state(float(track.north_m[last]) + vn * ahead, float(track.east_m[last]) + ve * ahead, vn, ve)
    i = min(max(int(np.searchsorted(t, time_s, side="right")) - 1, 0), last - 1)
    span = float(t[i + 1] - t[i])
    frac = min(max((time_s - float(t[i])) / span, 0.0), 1.0)
    dn = float(track.north_m[i + 1] - track.north_m[i])
    de = float(track.east_m[i + 1] - track.east_m[i])
    if reported:
        vn0, ve0 = _reported_velocity(track, i)
        vn1, ve1 = _reported_velocity(track, i + 1)
        vn, ve = vn0 + frac * (vn1 - vn0), ve0 + frac * (ve1 - ve0)
    else:
        vn, ve = dn / span, de / span
    return _state(float(track.north_m[i]) + frac * dn, float(track.east_m[i]) + frac * de, vn, ve)


def route_state(route: TargetRoute, time_s: float) -> State:
    """The route's state at ``time_s``: from the first waypoint at t = 0, each leg at its speed.

    At a waypoint the next leg's course applies; after the last waypoint the target sails on along the last leg
    at its speed.
    """
    t_leg = 0.0
    last = len(route.speeds_mps) - 1
    for i, speed in enumerate(route.speeds_mps):
        (n0, e0), (n1, e1) = route.waypoints_m[i], route.waypoints_m[i + 1]
        length = math.hypot(n1 - n0, e1 - e0)
        duration = length / speed
        if time_s < t_leg + duration or i == last:
            run_m = speed * max(time_s - t_leg, 0.0)
            un, ue = (n1 - n0) / length, (e1 - e0) / length
            return _state(n0 + un * run_m, e0 + ue * run_m, un * speed, ue * speed)
        t_leg += duration
    raise AssertionError("a route has at least one leg")
