"""``world.advance`` (many steps at once) against the truth of calling ``world.step`` once per step, bit for bit."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from colav_explain.scenario.generate import KINDS, generate
from colav_explain.scenario.io import parse_scenario
from colav_explain.sim.world import World, advance, initial_world, step


def stepped(world: World, offset: float, factor: float, dt_s: float, n_steps: int, limit_s: float) -> list[World]:
    """``world`` and the worlds after each step, one ``step`` call at a time, stopping as documented."""
    worlds = [world]
    while len(worlds) <= n_steps and worlds[-1].time_s + dt_s <= limit_s:
        worlds.append(step(worlds[-1], offset, factor, dt_s))
    return worlds


def same_world(a: World, b: World) -> None:
    assert a.time_s == b.time_s
    assert (a.own.north_m, a.own.east_m, a.own.course_rad, a.own.speed_mps) == \
        (b.own.north_m, b.own.east_m, b.own.course_rad, b.own.speed_mps)
    assert a.own.leg_index == b.own.leg_index and a.own.route is b.own.route and a.own.model is b.own.model
    assert a.targets.ids == b.targets.ids and a.target_specs is b.target_specs
    for name in ("north_m", "east_m", "course_rad", "speed_mps", "length_m", "width_m"):
        assert np.array_equal(getattr(a.targets, name), getattr(b.targets, name)), name
        assert not getattr(a.targets, name).flags.writeable


def check(world: World, offset: float, factor: float, dt_s: float, n_steps: int, limit_s: float) -> None:
    truth = stepped(world, offset, factor, dt_s, n_steps, limit_s)
    passed, reached = advance(world, offset, factor, dt_s, n_steps, limit_s)
    expected_passed = truth[:-1] if len(truth) == n_steps + 1 else truth
    assert passed.count == len(expected_passed)
    assert passed.world(0) is world
    for j, w in enumerate(expected_passed):
        same_world(passed.world(j), w)
        assert passed.own[j].tolist() == [w.time_s, w.own.north_m, w.own.east_m, w.own.course_rad, w.own.speed_mps,
                                          w.own.leg_index]
        assert np.array_equal(passed.targets_north_m[j], w.targets.north_m)
        assert np.array_equal(passed.targets_course_rad[j], w.targets.course_rad)
    if len(truth) == n_steps + 1:
        assert reached is not None
        same_world(reached, truth[-1])
    else:
        assert reached is None


@settings(max_examples=25, deadline=None)
@given(kind=st.sampled_from(KINDS), vessel=st.sampled_from(["telemetron", "ferry"]), seed=st.integers(0, 10_000),
       offset_deg=st.sampled_from([-90.0, -30.0, 0.0, 15.0, 60.0]), factor=st.sampled_from([0.0, 0.5, 1.0]),
       start_steps=st.integers(0, 400), n_steps=st.integers(1, 30))
def test_generated_straight_targets_match_step_by_step(kind, vessel, seed, offset_deg, factor, start_steps, n_steps):
    scenario = parse_scenario(generate(kind, 1, seed, vessel)[0], "<generated>")
    world = initial_world(scenario)
    for _ in range(start_steps):  # start from a turned, slowed world somewhere along the route
        world = step(world, math.radians(offset_deg), factor, scenario.time_step_s)
    check(world, math.radians(offset_deg), factor, scenario.time_step_s, n_steps, math.inf)


def test_the_limit_stops_before_a_step_past_it(scenario_by_id):
    world = initial_world(scenario_by_id("trial-2-crossing"))
    dt = 0.5
    for limit, n_steps in ((0.0, 10), (0.4, 10), (2.0 + 1e-9, 10), (2.0 + 1e-9, 4), (2.0 + 1e-9, 5), (5.0, 3)):
        check(world, 0.0, 1.0, dt, n_steps, limit)
    passed, reached = advance(world, 0.0, 1.0, dt, 10, 2.0 + 1e-9)
    assert reached is None and passed.times_s.tolist() == [0.0, 0.5, 1.0, 1.5, 2.0]


def test_give_way_targets_match_step_by_step(scenario_by_id):
    scenario = scenario_by_id("crossing-give-way-target")
    assert any(t.behaviour == "give-way" for t in scenario.targets)
    world = initial_world(scenario)
    courses = []
    for _ in range(12):  # through the target's give-way turn (it acts 180 s before the closest approach)
        check(world, 0.0, 1.0, scenario.time_step_s, 50, math.inf)
        passed, reached = advance(world, 0.0, 1.0, scenario.time_step_s, 50, math.inf)
        assert reached is not None
        courses += passed.targets_course_rad[:, 0].tolist()
        world = reached
    assert max(courses) - min(courses) > math.radians(30.0)  # it did turn


def test_track_and_route_targets_match_step_by_step():
    doc = {"format_version": 1, "id": "motion", "title": "motion", "duration_s": 100.0, "time_step_s": 0.5,
           "own_ship": {"model": "telemetron", "position_m": [0.0, 0.0], "course_deg": 0.0, "speed_mps": 8.0,
                        "route": {"waypoints_m": [[0.0, 0.0], [6000.0, 0.0]], "speed_mps": 8.0}},
           "targets": [{"id": "TRK", "length_m": 30.0, "width_m": 8.0,
                        "track": [{"time_s": 0.0, "position_m": [2400.0, 900.0]},
                                  {"time_s": 20.0, "position_m": [2300.0, 800.0]},
                                  {"time_s": 40.0, "position_m": [2220.0, 680.0]}]},
                       {"id": "RTE", "length_m": 20.0, "width_m": 6.0,
                        "route": {"waypoints_m": [[1000.0, -500.0], [1000.0, 0.0], [1400.0, 300.0]],
                                  "speeds_mps": [6.0, 5.0]}},
                       {"id": "STR", "position_m": [3000.0, 0.0], "course_deg": 180.0, "speed_mps": 5.0}]}
    world = initial_world(parse_scenario(doc, "<test>"))
    check(world, 0.0, 1.0, 0.5, 120, math.inf)
    check(world, 0.1, 0.9, 0.5, 120, 30.0 + 1e-9)
