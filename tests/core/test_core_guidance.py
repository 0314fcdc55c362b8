"""LOS guidance (sim/guidance.py) in the closed simulation loop (sim/world.py)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from colav_explain.sim.guidance import RouteGeometry, leg_coordinates, los_course, update_leg
from colav_explain.sim.world import initial_world, step


def leg_route(angle_deg: float, length_m: float = 20_000.0, lookahead_m: float = 150.0,
              acceptance_m: float = 30.0) -> RouteGeometry:
    a = math.radians(angle_deg)
    return RouteGeometry.from_waypoints(((0.0, 0.0), (length_m * math.cos(a), length_m * math.sin(a))), 8.0,
                                        lookahead_m, acceptance_m)


@pytest.mark.parametrize(("angle_deg", "point", "cross"), [
    (0.0, (100.0, 50.0), 50.0),      # northbound leg, ship to the east: starboard
    (0.0, (100.0, -50.0), -50.0),    # ... to the west: port
    (90.0, (-40.0, 300.0), 40.0),    # eastbound leg, ship to the south: starboard
    (90.0, (40.0, 300.0), -40.0),
    (180.0, (-500.0, -20.0), 20.0),  # southbound leg, ship to the west: starboard
    (-90.0, (25.0, -10.0), 25.0),    # westbound leg, ship to the north: starboard
])
def test_cross_track_sign_starboard_positive(angle_deg, point, cross):
    route = leg_route(angle_deg)
    along, e = leg_coordinates(route, point[0], point[1], 0)
    assert float(e) == pytest.approx(cross, abs=1e-9)
    assert float(along) == pytest.approx(math.hypot(*point) * math.cos(math.atan2(point[1], point[0])
                                                                        - math.radians(angle_deg)), abs=1e-9)
    # the LOS law steers back towards the leg: to port when starboard of it, and by atan(e / Δ)
    chi = float(los_course(route, point[0], point[1], 0))
    expected = math.radians(angle_deg) - math.atan(cross / route.lookahead_m)
    assert math.remainder(chi - expected, 2 * math.pi) == pytest.approx(0.0, abs=1e-12)
    assert math.copysign(1.0, math.remainder(chi - math.radians(angle_deg), 2 * math.pi)) == -math.copysign(1.0, cross)


def test_on_the_leg_the_reference_is_the_leg_course():
    route = leg_route(30.0)
    for s in (0.0, 100.0, 5000.0):
        n, e = s * math.cos(math.radians(30.0)), s * math.sin(math.radians(30.0))
        assert float(los_course(route, n, e, 0)) == pytest.approx(math.radians(30.0), abs=1e-12)


@pytest.mark.parametrize("offset_m", [200.0, -200.0])
@pytest.mark.parametrize("leg_deg", [0.0, 30.0, -120.0])
def test_los_converges_onto_the_leg_from_200_m(scenario_of, offset_m, leg_deg):
    # Own ship starts 200 m to one side of the leg, heading along it; simulate 5 min with no offsets.
    a = math.radians(leg_deg)
    n0, e0 = -math.sin(a) * offset_m, math.cos(a) * offset_m  # starboard normal of the leg: (-sin a, cos a)
    sc = scenario_of((n0, e0, leg_deg, 8.0), waypoints_m=((0.0, 0.0), (20_000 * math.cos(a), 20_000 * math.sin(a))))
    world = initial_world(sc)
    route = world.own.route
    assert float(leg_coordinates(route, world.own.north_m, world.own.east_m, 0)[1]) == pytest.approx(offset_m)
    cross = []
    for _ in range(600):
        world = step(world, 0.0, 1.0, 0.5)
        cross.append(float(leg_coordinates(route, world.own.north_m, world.own.east_m, 0)[1]))
    assert abs(cross[-1]) < 1.0
    assert max(abs(c) for c in cross[-60:]) < 1.0  # settled over the last 30 s, not just passing through 0
    assert max(abs(c) for c in cross) <= abs(offset_m) + 1e-6  # no excursion beyond the start
    assert world.own.speed_mps == pytest.approx(8.0)
    assert math.remainder(world.own.course_rad - a, 2 * math.pi) == pytest.approx(0.0, abs=math.radians(0.5))


def test_constant_course_offset_settles_at_lookahead_tan_offset(scenario_of):
    # With LOS in the loop a constant offset χ_m gives a parallel track at e* = Δ tan χ_m (reference §6.1).
    sc = scenario_of((0.0, 0.0, 0.0, 8.0))
    world = initial_world(sc)
    route = world.own.route
    chi = math.radians(30.0)
    for _ in range(1200):
        world = step(world, chi, 1.0, 0.5)
    e = float(leg_coordinates(route, world.own.north_m, world.own.east_m, 0)[1])
    assert e == pytest.approx(route.lookahead_m * math.tan(chi), abs=0.5)
    assert math.remainder(world.own.course_rad, 2 * math.pi) == pytest.approx(0.0, abs=1e-3)


def test_update_leg_switches_inside_the_acceptance_radius():
    route = RouteGeometry.from_waypoints(((0.0, 0.0), (1000.0, 0.0), (1000.0, 1000.0), (0.0, 1000.0)), 8.0,
                                         150.0, 30.0)
    assert int(update_leg(route, 1000.0 - 30.5, 0.0, 0)) == 0
    assert int(update_leg(route, 1000.0 - 29.5, 0.0, 0)) == 1
    # past the waypoint's normal, even far to the side
    assert int(update_leg(route, 1010.0, -400.0, 0)) == 1
    # several legs at once, never past the last leg
    assert int(update_leg(route, 990.0, 990.0, 0)) == 2
    assert int(update_leg(route, -500.0, 1000.0, 2)) == 2
    # vectorised over ships
    np.testing.assert_array_equal(update_leg(route, np.array([0.0, 980.0]), np.array([0.0, 0.0]),
                                             np.array([0, 0])), [0, 1])


def test_waypoint_switch_in_simulation_happens_within_acceptance_radius(scenario_of):
    waypoints = ((0.0, 0.0), (1000.0, 0.0), (1000.0, 1500.0))
    sc = scenario_of((0.0, 0.0, 0.0, 8.0), waypoints_m=waypoints)
    world = initial_world(sc)
    r_a = world.own.route.acceptance_radius_m
    legs, dist = [world.own.leg_index], [math.hypot(world.own.north_m - 1000.0, world.own.east_m)]
    for _ in range(500):
        world = step(world, 0.0, 1.0, 0.5)
        legs.append(world.own.leg_index)
        dist.append(math.hypot(world.own.north_m - 1000.0, world.own.east_m))
    legs_a = np.array(legs)
    assert np.all(np.diff(legs_a) >= 0) and legs_a[-1] == 1
    switch = int(np.flatnonzero(legs_a == 1)[0])
    # ``step`` records the leg chosen from the position at the start of the step
    trigger = dist[switch - 1]
    assert trigger <= r_a + 1e-9
    assert trigger > r_a - 8.0 * 0.5 - 1e-6  # the first position inside (8 m/s x 0.5 s per step)
    assert min(dist[: switch - 1]) > r_a
    # and the ship then converges onto the second (eastbound) leg
    e = float(leg_coordinates(world.own.route, world.own.north_m, world.own.east_m, 1)[1])
    assert abs(e) < 1.0


def test_route_geometry_arrays_are_read_only():
    route = leg_route(10.0)
    for a in (route.start_north_m, route.start_east_m, route.angle_rad, route.length_m):
        assert not a.flags.writeable


def test_initial_world_picks_up_route_defaults_from_model(scenario_of):
    sc = scenario_of((0.0, 0.0, 0.0, 8.0))
    world = initial_world(sc)
    assert world.own.route.lookahead_m == world.own.model.lookahead_m
    sc2 = dataclasses.replace(sc, own_ship=dataclasses.replace(
        sc.own_ship, route=dataclasses.replace(sc.own_ship.route, lookahead_m=77.0, acceptance_radius_m=12.0)))
    w2 = initial_world(sc2)
    assert (w2.own.route.lookahead_m, w2.own.route.acceptance_radius_m) == (77.0, 12.0)
