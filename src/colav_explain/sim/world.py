"""The simulated world: initial state from a scenario, observation, and one fixed time step.

``sim`` never imports the planner: the closed loop is assembled in :mod:`colav_explain.pipeline`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit
from numpy.typing import NDArray

from colav_explain.scenario.model import Scenario, TargetSpec
from colav_explain.sim import target_motion
from colav_explain.sim.guidance import RouteGeometry, guide, guide_kernel, update_leg
from colav_explain.sim.state import Observation, OwnShipState, TargetStates
from colav_explain.sim.vessel_models import get_model, model_constants, rk4_kernel


@dataclass(frozen=True, slots=True)
class World:
    """The full simulation state at one time (immutable; ``step`` returns a new one)."""

    time_s: float
    own: OwnShipState
    targets: TargetStates
    target_specs: tuple[TargetSpec, ...] = ()
    """How each target moves (its behaviour, track or route); empty: every target straight."""


def initial_world(scenario: Scenario) -> World:
    """The world at t = 0 of a scenario."""
    spec = scenario.own_ship
    model = get_model(spec.model, scenario.source)
    route = RouteGeometry.from_waypoints(
        spec.route.waypoints_m, spec.route.speed_mps,
        spec.route.lookahead_m if spec.route.lookahead_m is not None else model.lookahead_m,
        spec.route.acceptance_radius_m if spec.route.acceptance_radius_m is not None else model.acceptance_radius_m)
    leg = int(update_leg(route, spec.north_m, spec.east_m, 0))
    own = OwnShipState(spec.north_m, spec.east_m, spec.course_rad, spec.speed_mps, leg, route, model)
    t = scenario.targets
    targets = TargetStates.build(tuple(x.id for x in t), [x.north_m for x in t], [x.east_m for x in t],
                                 [x.course_rad for x in t], [x.speed_mps for x in t], [x.length_m for x in t],
                                 [x.width_m for x in t])
    return World(0.0, own, targets, t)


def observe(world: World) -> Observation:
    """What the own ship's planner perceives (perfect knowledge of the targets)."""
    return Observation(world.time_s, world.own, world.targets)


def autopilot_references(world: World) -> tuple[float, float, int]:
    """LOS course reference (rad), speed reference (m/s) and active leg at the world's time."""
    own = world.own
    course_ref, leg = guide(own.route, own.north_m, own.east_m, own.leg_index)
    return float(course_ref), own.route.speed_mps, int(leg)


@njit(cache=True)
def own_step_kernel(legs: NDArray[np.float64], lookahead_m: float, acceptance_radius_m: float, north_m: float,
                    east_m: float, course_rad: float, speed_mps: float, leg: int, course_offset_rad: float,
                    speed_factor: float, speed_ref_mps: float, constants: tuple[float, float, float, float, float],
                    dt_s: float) -> tuple[float, float, float, float, int]:
    """One own-ship step: LOS reference (and leg switching) at the start, then RK4 with the offsets applied."""
    course_ref, new_leg = guide_kernel(legs, lookahead_m, acceptance_radius_m, north_m, east_m, leg)
    n, e, c, u = rk4_kernel(north_m, east_m, course_rad, speed_mps, course_ref + course_offset_rad,
                            speed_ref_mps * speed_factor, constants, dt_s)
    return n, e, c, u, new_leg


def step(world: World, course_offset_rad: float, speed_factor: float, dt_s: float) -> World:
    """Advance by ``dt_s``: the own ship under LOS + offsets (RK4), the targets by their kind of motion."""
    own = world.own
    n, e, c, u, leg = own_step_kernel(*own.route.kernel_args(), float(own.north_m), float(own.east_m),
                                      float(own.course_rad), float(own.speed_mps), int(own.leg_index),
                                      float(course_offset_rad), float(speed_factor), float(own.route.speed_mps),
                                      model_constants(own.model), float(dt_s))
    new_own = OwnShipState(n, e, c, u, leg, own.route, own.model)
    new_targets = target_motion.advance(world.targets, world.target_specs, own, world.time_s, dt_s)
    return World(world.time_s + dt_s, new_own, new_targets, world.target_specs)
