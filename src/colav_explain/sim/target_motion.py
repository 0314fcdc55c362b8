"""How targets move, one small function per kind of motion: straight, give-way, along a recorded track, along a route.

Each returns the targets' states at the new time; the planner only ever sees the resulting position and
velocity (and predicts straight lines from them), as a real CAS fed by AIS would.
"""

from __future__ import annotations

import numpy as np

from colav_explain.scenario.model import TargetSpec
from colav_explain.scenario.motion import route_state, track_state
from colav_explain.sim.state import OwnShipState, TargetStates
from colav_explain.sim.target_behaviour import steer


def straight(targets: TargetStates, dt_s: float) -> TargetStates:
    """Every target one step along its constant velocity."""
    vn, ve = targets.velocity()
    return targets.moved(targets.north_m + vn * dt_s, targets.east_m + ve * dt_s)


def give_way(moved: TargetStates, before: TargetStates, specs: tuple[TargetSpec, ...], own: OwnShipState,
             dt_s: float) -> TargetStates:
    """``moved`` with each ``give-way`` target's course steered from its state ``before`` the step."""
    if not any(s.behaviour == "give-way" for s in specs):
        return moved
    course = steer(np.array([s.behaviour == "give-way" for s in specs]), np.array([s.course_rad for s in specs]),
                   before.north_m, before.east_m, before.course_rad, before.speed_mps, own.north_m, own.east_m,
                   own.course_rad, own.speed_mps, dt_s)
    return moved.moved(moved.north_m, moved.east_m, course)


def follow_motions(moved: TargetStates, specs: tuple[TargetSpec, ...], time_s: float) -> TargetStates:
    """``moved`` with each target that has a track or a route put at its state at ``time_s``."""
    if not any(s.track is not None or s.route is not None for s in specs):
        return moved
    north, east = moved.north_m.copy(), moved.east_m.copy()
    course, speed = moved.course_rad.copy(), moved.speed_mps.copy()
    for i, spec in enumerate(specs):
        if spec.track is not None:
            north[i], east[i], course[i], speed[i] = track_state(spec.track, time_s)
        elif spec.route is not None:
            north[i], east[i], course[i], speed[i] = route_state(spec.route, time_s)
    return moved.moved(north, east, course, speed)


def advance(targets: TargetStates, specs: tuple[TargetSpec, ...], own: OwnShipState, time_s: float,
            dt_s: float) -> TargetStates:
    """The targets at ``time_s + dt_s``, those with a track or route put on it.

    Dead-reckoned from ``time_s``; give-way ones steer against ``own`` (the own ship at ``time_s``).
    """
    moved = give_way(straight(targets, dt_s), targets, specs, own, dt_s)
    return follow_motions(moved, specs, time_s + dt_s)
