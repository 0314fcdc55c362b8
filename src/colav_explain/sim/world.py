"""The simulated world: initial state from a scenario, observation, and one fixed time step.

``sim`` never imports the planner: the closed loop is assembled in :mod:`colav_explain.pipeline`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from colav_explain.jit import njit
from colav_explain.scenario.model import Scenario, TargetSpec
from colav_explain.sim import target_motion
from colav_explain.sim.guidance import RouteGeometry, guide, guide_kernel, update_leg
from colav_explain.sim.state import Observation, OwnShipState, TargetStates, frozen, readonly
from colav_explain.sim.vessel_models import rk4_kernel
from colav_explain.sim.vessels import get_model, model_constants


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


@njit(cache=True)
def _straight_steps_kernel(legs: NDArray[np.float64], lookahead_m: float, acceptance_radius_m: float, time_s: float,
                           north_m: float, east_m: float, course_rad: float, speed_mps: float, leg: int,
                           course_offset_rad: float, speed_factor: float, speed_ref_mps: float,
                           constants: tuple[float, float, float, float, float], dt_s: float, limit_s: float,
                           n_steps: int, targets_north_m: NDArray[np.float64], targets_east_m: NDArray[np.float64],
                           targets_course_rad: NDArray[np.float64], targets_speed_mps: NDArray[np.float64],
                           targets_vn_mps: NDArray[np.float64], targets_ve_mps: NDArray[np.float64]
                           ) -> tuple[NDArray[np.float64], NDArray[np.float64], int]:
    """Up to ``n_steps`` steps of :func:`step` with every target straight: the operations of one step, in order.

    No step is taken from a time t with t + dt_s > limit_s. Returns the own ship's (n_steps + 1, 6) rows (time,
    north, east, course, speed, leg), the targets' (n_steps + 1, 4, n_targets) rows (north, east, course,
    speed), row 0 being the start, and the number of steps taken m (rows past m are not filled).
    """
    n_t = targets_north_m.shape[0]
    own = np.empty((n_steps + 1, 6))
    tg = np.empty((n_steps + 1, 4, n_t))
    own[0, 0], own[0, 1], own[0, 2], own[0, 3], own[0, 4], own[0, 5] = time_s, north_m, east_m, course_rad, \
        speed_mps, leg
    for i in range(n_t):
        tg[0, 0, i], tg[0, 1, i] = targets_north_m[i], targets_east_m[i]
    m = 0
    while m < n_steps and not time_s + dt_s > limit_s:
        north_m, east_m, course_rad, speed_mps, leg = own_step_kernel(
            legs, lookahead_m, acceptance_radius_m, north_m, east_m, course_rad, speed_mps, leg, course_offset_rad,
            speed_factor, speed_ref_mps, constants, dt_s)
        time_s = time_s + dt_s
        m += 1
        own[m, 0], own[m, 1], own[m, 2], own[m, 3], own[m, 4], own[m, 5] = time_s, north_m, east_m, course_rad, \
            speed_mps, leg
        for i in range(n_t):
            tg[m, 0, i] = tg[m - 1, 0, i] + targets_vn_mps[i] * dt_s
            tg[m, 1, i] = tg[m - 1, 1, i] + targets_ve_mps[i] * dt_s
    for j in range(m + 1):
        for i in range(n_t):
            tg[j, 2, i], tg[j, 3, i] = targets_course_rad[i], targets_speed_mps[i]
    return own, tg, m


def _column(block: str, index: int, doc: str) -> property:
    """A read-only view of one quantity of a :class:`Steps` block (``own`` or ``targets``) over time."""
    return property(lambda self: getattr(self, block)[:, index], doc=doc)


@dataclass(frozen=True, slots=True, eq=False)
class Steps:
    """Consecutive worlds of the loop as read-only arrays, row j one time step; row 0 is the world ``first``.

    Legs are stored as floats (exact for any leg index) so that the own ship is one array.
    """

    first: World
    own: NDArray[np.float64]
    """(m, 6): time (s), north (m), east (m), course (rad), speed (m/s), leg index."""
    targets: NDArray[np.float64]
    """(m, 4, n_targets): north (m), east (m), course (rad), speed (m/s)."""

    @staticmethod
    def from_worlds(worlds: list[World]) -> Steps:
        """The steps of a list of worlds."""
        own = readonly([(w.time_s, w.own.north_m, w.own.east_m, w.own.course_rad, w.own.speed_mps, w.own.leg_index)
                        for w in worlds])
        targets = readonly([(w.targets.north_m, w.targets.east_m, w.targets.course_rad, w.targets.speed_mps)
                            for w in worlds]).reshape(len(worlds), 4, worlds[0].targets.count)
        return Steps(worlds[0], own, targets)

    @staticmethod
    def join(parts: list[Steps]) -> Steps:
        """Consecutive steps as one (``parts`` not empty)."""
        own, targets = np.concatenate([p.own for p in parts]), np.concatenate([p.targets for p in parts])
        return Steps(parts[0].first, *frozen(own, targets))

    @property
    def count(self) -> int:
        """Number of time steps (rows)."""
        return int(self.own.shape[0])

    times_s = _column("own", 0, "(m,) times (s).")
    own_north_m = _column("own", 1, "(m,) own ship north (m).")
    own_east_m = _column("own", 2, "(m,) own ship east (m).")
    own_course_rad = _column("own", 3, "(m,) own ship course (rad).")
    own_speed_mps = _column("own", 4, "(m,) own ship speed (m/s).")
    targets_north_m = _column("targets", 0, "(m, n_targets) north (m).")
    targets_east_m = _column("targets", 1, "(m, n_targets) east (m).")
    targets_course_rad = _column("targets", 2, "(m, n_targets) course (rad).")
    targets_speed_mps = _column("targets", 3, "(m, n_targets) speed (m/s).")

    def world(self, j: int) -> World:
        """The world of row ``j`` (row 0: ``first`` itself)."""
        return self.first if j == 0 else _world_at(self.first, self.own, self.targets, j)


def _world_at(first: World, own_rows: NDArray[np.float64], target_rows: NDArray[np.float64], j: int) -> World:
    """The world of row ``j`` of :class:`Steps` arrays that start at ``first``."""
    t, n, e, c, u, leg = own_rows[j].tolist()
    own, tg = first.own, first.targets
    row = target_rows[j]
    return World(t, OwnShipState(n, e, c, u, int(leg), own.route, own.model),
                 TargetStates(tg.ids, row[0], row[1], row[2], row[3], tg.length_m, tg.width_m), first.target_specs)


def _all_straight(specs: tuple[TargetSpec, ...]) -> bool:
    """Whether every target sails a constant velocity (no give-way behaviour, track or route)."""
    return all(s.behaviour == "straight" and s.track is None and s.route is None for s in specs)


def advance(world: World, course_offset_rad: float, speed_factor: float, dt_s: float, n_steps: int,
            limit_s: float) -> tuple[Steps, World | None]:
    """Up to ``n_steps`` steps of :func:`step` from ``world``: the worlds passed through and the world reached.

    Returns ``(passed, reached)``: after ``n_steps`` steps, ``passed`` holds ``world`` and the worlds before
    ``reached``; when a step would go from a time t with t + dt_s > limit_s, the steps stop there, ``passed``
    ends with that last world and ``reached`` is None. Identical, bit for bit, to calling :func:`step`
    repeatedly. When every target is straight the steps run in one compiled call and no :class:`World` is
    built for them (:meth:`Steps.world` builds one on request); else they are stepped one by one.
    """
    if not _all_straight(world.target_specs):
        worlds = [world]
        while len(worlds) <= n_steps and not worlds[-1].time_s + dt_s > limit_s:
            worlds.append(step(worlds[-1], course_offset_rad, speed_factor, dt_s))
        if len(worlds) > n_steps:
            return Steps.from_worlds(worlds[:-1]), worlds[-1]
        return Steps.from_worlds(worlds), None
    own, tg = world.own, world.targets
    own_rows, target_rows, m = _straight_steps_kernel(
        *own.route.kernel_args(), float(world.time_s), float(own.north_m), float(own.east_m), float(own.course_rad),
        float(own.speed_mps), int(own.leg_index), float(course_offset_rad), float(speed_factor),
        float(own.route.speed_mps), model_constants(own.model), float(dt_s), float(limit_s), int(n_steps), tg.north_m,
        tg.east_m, tg.course_rad, tg.speed_mps, *tg.velocity())
    frozen(own_rows, target_rows)
    if m == n_steps:
        return Steps(world, own_rows[:m], target_rows[:m]), _world_at(world, own_rows, target_rows, m)
    return Steps(world, own_rows[:m + 1], target_rows[:m + 1]), None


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
