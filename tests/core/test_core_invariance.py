"""Rotating and shifting a whole scenario (NED plane) must not change any decision or any separation.

COLREG situations, CPA, LOS and every cost term depend only on relative geometry, so a rigid motion of
the whole picture (own ship, route, targets, courses) is a symmetry of the closed loop.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from colav_explain.metrics import run_metrics
from colav_explain.pipeline import run_scenario
from colav_explain.planner.cost import COST_NAMES
from colav_explain.planner.params import SbmpcParams
from colav_explain.planner.sbmpc import NOMINAL_MEMORY, plan
from colav_explain.scenario import library
from colav_explain.scenario.model import Scenario
from colav_explain.sim.world import initial_world, observe
from colav_explain.units import wrap_to_pi

ROTATION_DEG = 37.0
SHIFT_M = (1234.0, -777.0)


def transform(scenario: Scenario, rotation_deg: float = ROTATION_DEG, shift_m=SHIFT_M) -> Scenario:
    th = math.radians(rotation_deg)
    c, s = math.cos(th), math.sin(th)

    def point(n: float, e: float) -> tuple[float, float]:
        # a rotation by th clockwise (NED): bearing β -> β + th
        return c * n - s * e + shift_m[0], s * n + c * e + shift_m[1]

    def course(x: float) -> float:
        return float(wrap_to_pi(x + th))

    own = scenario.own_ship
    route = dataclasses.replace(own.route, waypoints_m=tuple(point(*w) for w in own.route.waypoints_m))
    n, e = point(own.north_m, own.east_m)
    new_own = dataclasses.replace(own, north_m=n, east_m=e, course_rad=course(own.course_rad), route=route)
    targets = []
    for t in scenario.targets:
        n, e = point(t.north_m, t.east_m)
        targets.append(dataclasses.replace(t, north_m=n, east_m=e, course_rad=course(t.course_rad)))
    return dataclasses.replace(scenario, own_ship=new_own, targets=tuple(targets))


def test_transform_is_a_rigid_motion(scenario_by_id):
    sc = scenario_by_id("trial-1-head-on")
    moved = transform(sc)
    d0 = math.dist((sc.own_ship.north_m, sc.own_ship.east_m), (sc.targets[0].north_m, sc.targets[0].east_m))
    d1 = math.dist((moved.own_ship.north_m, moved.own_ship.east_m),
                   (moved.targets[0].north_m, moved.targets[0].east_m))
    assert d1 == pytest.approx(d0, abs=1e-9)
    assert math.degrees(moved.own_ship.course_rad - sc.own_ship.course_rad) == pytest.approx(ROTATION_DEG)
    assert sc.own_ship.north_m == -1600.0  # the original is untouched (frozen dataclasses)


@pytest.mark.parametrize("scenario_id", library.list_ids())
def test_closed_loop_decisions_invariant_under_rotation_and_shift(run_by_id, scenario_by_id, scenario_id):
    a = run_by_id(scenario_id)
    b = run_scenario(transform(scenario_by_id(scenario_id)))
    assert len(a.plans) == len(b.plans)
    diffs = [(p.time_s, math.degrees(p.chosen_course_offset_rad), p.chosen_speed_factor,
              math.degrees(q.chosen_course_offset_rad), q.chosen_speed_factor)
             for p, q in zip(a.plans, b.plans, strict=True)
             if abs(p.chosen_course_offset_rad - q.chosen_course_offset_rad) > 1e-9
             or p.chosen_speed_factor != q.chosen_speed_factor]
    assert not diffs, f"{len(diffs)} plans differ, first (t, χ°, P, χ'°, P'): {diffs[:3]}"
    ma, mb = run_metrics(a), run_metrics(b)
    for ta, tb in zip(ma.targets, mb.targets, strict=True):
        assert tb.min_separation_m == pytest.approx(ta.min_separation_m, abs=1e-6), ta.target_id


PLAN_CASES = {
    "head-on slightly to starboard": [("TS1", 900.0, 20.0, 180.0, 8.0)],
    "give-way crossing": [("TS1", 700.0, 740.0, 270.0, 8.0)],
    # TCPA 92.5 s: clear of the Rule 17(a)(ii) point (90 s), where the stage, not the frame, decides
    "stand-on crossing": [("TS1", 700.0, -780.0, 90.0, 8.0)],
    # exact collision courses: holding on must be judged the same way in every frame, although the
    # predicted CPA is ~0 m and the passing side / crossing-ahead test sees only rounding noise there
    "head-on dead ahead, exact collision course": [("TS1", 900.0, 0.0, 180.0, 8.0)],
    "give-way crossing, exact collision course": [("TS1", 700.0, 700.0, 270.0, 8.0)],
    "overtaking a slower ship dead ahead": [("TS1", 720.0, 0.0, 0.0, 5.6)],
    "overtaking dead ahead with a port crosser": [("TS1", 720.0, 0.0, 0.0, 5.6), ("TS2", 36.5, -416.8, 10.0, 8.0)],
}


@pytest.mark.parametrize("rotation_deg", [1e-7, 37.0, 180.0, -123.0])
@pytest.mark.parametrize("targets", list(PLAN_CASES.values()), ids=list(PLAN_CASES))
def test_single_plan_costs_invariant_under_rotation(scenario_of, targets, rotation_deg):
    params = SbmpcParams()
    sc = scenario_of((0.0, 0.0, 0.0, 8.0), targets)
    moved = transform(sc, rotation_deg)
    pa = plan(observe(initial_world(sc)), NOMINAL_MEMORY, params)
    pb = plan(observe(initial_world(moved)), NOMINAL_MEMORY, params)
    np.testing.assert_array_equal(pa.encounter.situation, pb.encounter.situation)
    for name in COST_NAMES:
        np.testing.assert_allclose(pb.costs[name], pa.costs[name], rtol=1e-6, atol=1e-9, err_msg=name)
    assert pa.chosen_index == pb.chosen_index

