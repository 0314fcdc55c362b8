"""Seamanship changes 19-21, 23 and 24 (docs/planner.md): "switching sides" only with the other vessel close, every
target in play holds the maneuver, a vessel ahead is not passed because the own ship has stopped or slowed (nor while
the route it returns to runs into it), and a speed reduction is not released while a vessel is stood on for at
17(a)(i)."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from colav_explain.pipeline import run_scenario
from colav_explain.planner import cost as costs
from colav_explain.planner import encounter as enc
from colav_explain.planner.params import SbmpcParams
from colav_explain.planner.sbmpc import NOMINAL_MEMORY, PlannerMemory, PlanResult, plan
from colav_explain.scenario.model import Scenario
from colav_explain.seamanship import run_figures
from colav_explain.sim.state import Observation
from colav_explain.sim.world import initial_world, observe

PARAMS = SbmpcParams()
U = 8.0
HEAD_ON = ("TS2", 2600.0, 20.0, 180.0, U)
"""A head-on vessel 2.6 km ahead: the own ship gives way (Rule 14), which lifts 17(a)(i) towards an overtaker."""


def ring_m(p: PlanResult) -> float:
    """The Rule 7 ring d_close,i of the plan's first target (m): its safety distance widened by d_close − d_safe."""
    return float(p.safe_distance_m[0]) + PARAMS.d_close_m - PARAMS.d_safe_m


def overtaker(astern_m: float) -> tuple[str, float, float, float, float]:
    """A vessel at 16 m/s coming up on the own starboard quarter (32° abaft the beam) on a collision course."""
    return ("TS1", -astern_m, 0.632 * astern_m, 343.2, 16.0)


def test_crossing_the_track_of_an_overtaker_far_astern_is_no_transition(observation_of):
    # the overtaker is 2.2 km astern, beyond the Rule 7 ring d_close,i: altering to starboard for the head-on vessel
    # crosses its track, which it has all the room to answer (Rule 13); Hagen et al. 2018 charge "switching sides"
    # only for a vessel within d_close
    far = plan(observation_of((0.0, 0.0, 0.0, U), [overtaker(1900.0), HEAD_ON]), NOMINAL_MEMORY, PARAMS)
    assert [enc.SITUATIONS[int(s)] for s in far.encounter.situation] == ["overtaken", "head-on"]
    assert far.assessed.all()
    assert far.encounter.range_m[0] > ring_m(far)
    assert not (far.measures.transition[:, 0] == costs.TRANSITION_SIDE_SWITCH).any()
    # the seamanlike answer: a substantial alteration to starboard at full speed, not slowing in front of it
    assert far.chosen_course_offset_rad >= math.radians(30.0) and far.chosen_speed_factor == 1.0
    # 290 m off, inside the ring, the same alteration across its bow is a transition again
    close = plan(observation_of((0.0, 0.0, 0.0, U), [overtaker(240.0), HEAD_ON]), NOMINAL_MEMORY, PARAMS)
    assert close.encounter.range_m[0] < ring_m(close)
    starboard = close.course_offsets_rad > 0.0
    assert (close.measures.transition[starboard, 0] == costs.TRANSITION_SIDE_SWITCH).any()
    np.testing.assert_array_equal(close.costs["transition"],
                                  PARAMS.kappa_tc * (close.measures.transition != 0).any(axis=1))


Own = tuple[float, float, float, float]
Target = tuple[str, float, float, float, float]


def slower_vessel_ahead(ahead_m: float) -> tuple[Own, Target]:
    """The own ship (8 m/s, course 015°) and a vessel at 3 m/s on course 000° dead ahead of her, ``ahead_m`` off:
    the own ship overtakes it from its port quarter (aspect −165°)."""
    b = math.radians(15.0)
    return (0.0, 0.0, 15.0, U), ("TS1", ahead_m * math.cos(b), ahead_m * math.sin(b), 0.0, 3.0)


def test_crossing_the_track_of_a_vessel_overtaken_far_ahead_is_no_transition(observation_of):
    # overtaking, an alteration to starboard crosses the track of the slower vessel 1.6 km ahead, far astern of it,
    # and passes it on its starboard side: it does not embarrass it (Rule 13 asks the overtaking vessel to keep out
    # of the way, on either side); the PSB-MPC library's Hagen-2018 cost charges "switching sides" only within d_close
    own, ts1 = slower_vessel_ahead(1600.0)
    far = plan(observation_of(own, [ts1]), NOMINAL_MEMORY, PARAMS)
    assert [enc.SITUATIONS[int(s)] for s in far.encounter.situation] == ["overtaking"] and far.assessed[0]
    assert far.encounter.range_m[0] > ring_m(far)
    assert math.degrees(abs(float(far.encounter.aspect_rad[0]))) < 180.0 - math.degrees(PARAMS.side_deadband_rad)
    starboard = far.course_offsets_rad > 0.0
    assert float(far.encounter.aspect_rad[0]) < 0.0  # the own ship is on its port side ...
    assert (far.measures.aspect_at_cpa_rad[starboard, 0] >= 0.0).any()  # ... some pass it on its other side ...
    assert not (far.measures.transition[:, 0] == costs.TRANSITION_SIDE_SWITCH).any()  # ... at no cost
    # 260 m off, inside the ring, crossing close astern of it to its other side is a transition again
    own, ts1 = slower_vessel_ahead(260.0)
    close = plan(observation_of(own, [ts1]), NOMINAL_MEMORY, PARAMS)
    assert close.encounter.range_m[0] < ring_m(close)
    assert (close.measures.transition[starboard, 0] == costs.TRANSITION_SIDE_SWITCH).any()


def test_with_an_overtaker_far_astern_and_a_head_on_vessel_the_run_keeps_clear_of_both(scenario_of):
    run = run_scenario(scenario_of((0.0, 0.0, 0.0, U), [overtaker(1900.0), HEAD_ON], duration_s=400.0))
    first = next(p for p in run.plans if p.maneuvers)
    assert first.chosen_course_offset_rad > 0.0 and first.chosen_speed_factor == 1.0
    f = run_figures(run)
    assert {t.target_id for t in f.targets} == {"TS1", "TS2"}
    assert all(t.clearance_m >= t.required_m for t in f.targets), f.targets
    assert f.quick_changes == 0


def test_a_target_seen_only_beyond_the_horizon_holds_the_maneuver_like_the_next_plan_will(observation_of):
    # TS1 from starboard is assessed; TS2 head-on meets the own ship beyond the horizon and is a hazard only through
    # the straight-line tail. It is in play from now on (memory), so the maneuver chosen now must already be held
    # until TS2 is passed: else the next plan, holding it, judges that maneuver differently and changes it 5 s later
    d = U * 120.0
    obs = observation_of((0.0, 0.0, 0.0, U), [("TS1", d, d, 270.0, U), ("TS2", 6000.0, -30.0, 180.0, U)])
    p = plan(obs, NOMINAL_MEMORY, PARAMS)
    assert p.assessed.tolist() == [True, False] and p.hazard_only.tolist() == [False, True]
    assert p.prediction.answered.tolist() == [True, True]
    assert p.memory_out.in_play == ("TS1", "TS2")
    again = plan(obs, replace(NOMINAL_MEMORY, in_play=p.memory_out.in_play), PARAMS)
    assert (again.chosen_course_offset_rad, again.chosen_speed_factor) == (p.chosen_course_offset_rad,
                                                                           p.chosen_speed_factor)
    np.testing.assert_array_equal(again.prediction.return_time_s, p.prediction.return_time_s)
    # and the answer is the one Rules 14 and 15 ask for: to starboard
    assert p.chosen_course_offset_rad > 0.0


STOPPED = (0.0, 0.0, 0.0, 0.0)
"""The own ship stopped on its route (north, route speed 8 m/s) after giving way."""
PASSED_CROSSER = ("TS1", 300.0, 600.0, 90.0, U)
"""The crosser it stopped for, past ahead and drawing away to the east."""


def test_a_slower_vessel_ahead_is_not_passed_because_the_own_ship_has_stopped(observation_of):
    # TS2 ahead at 3 m/s: its range opens only because the own ship is stopped; resuming the route speed brings it
    # inside d_safe,i within the Rule 7 window, so it is not "finally past and clear" (Rule 13(d)) and stays in play
    obs = observation_of(STOPPED, [PASSED_CROSSER, ("TS2", 1500.0, 0.0, 0.0, 3.0)])
    p = plan(obs, PlannerMemory(0.0, 0.0, in_play=("TS1", "TS2"), changed_at_s=-100.0), PARAMS)
    assert float(p.encounter.tcpa_s[1]) == 0.0 and p.encounter.range_m[1] > p.safe_distance_m[1]  # range opening
    assert p.active
    assert p.memory_out.passed == ("TS1",)
    assert "TS2" in p.memory_out.in_play
    # Rule 8(e): the stop is kept only while necessary; the crosser it was for is past, so the next action is chosen
    # afresh (no switching cost): the own ship resumes its speed with an alteration to overtake TS2 with room
    resume = p.candidate_index(0.0, 1.0)
    assert p.costs["speed_change"][resume] == PARAMS.k_dp * 1.0
    assert p.chosen_speed_factor == 1.0 and abs(p.chosen_course_offset_rad) >= PARAMS.min_alteration_rad
    assert p.measures.hazard[p.chosen_index, 1] == 0.0
    # at full speed the own ship's own motion opens the range: passed and clear as before
    moving = plan(observation_of((0.0, 0.0, 180.0, U), [("TS2", 1500.0, 0.0, 0.0, 3.0)], route_course_deg=180.0),
                  PlannerMemory(in_play=("TS2",)), PARAMS)
    assert moving.memory_out.passed == ("TS2",)


def test_the_stop_is_held_while_the_vessels_it_answers_are_in_play(observation_of):
    # nothing passed yet: the switching cost still guards the stop (Rules 8 and 16, item 4)
    obs = observation_of(STOPPED, [("TS1", 300.0, -200.0, 90.0, U), ("TS2", 1500.0, 0.0, 0.0, 3.0)])
    p = plan(obs, PlannerMemory(0.0, 0.0, in_play=("TS1", "TS2"), changed_at_s=-100.0), PARAMS)
    assert p.memory_out.passed == ()
    resume = p.candidate_index(0.0, 1.0)
    assert p.costs["speed_change"][resume] == PARAMS.k_dp * 1.0 + PARAMS.switch_cost


HALF = (0.0, 0.0, 0.0, U / 2.0)
"""The own ship at half speed on its route (north, route speed U) after giving way."""


def at_route_speed(scenario: Scenario, route_speed_mps: float = U) -> Observation:
    """The t = 0 observation of ``scenario`` with its route speed set (the own ship then goes slower than it)."""
    own = scenario.own_ship
    return observe(initial_world(replace(scenario, own_ship=replace(own, route=replace(own.route,
                                                                                        speed_mps=route_speed_mps)))))


def test_a_slower_vessel_ahead_met_beyond_the_horizon_at_route_speed_is_not_passed_while_the_own_ship_slows(
        scenario_of):
    # TS1 ahead at 5 m/s, the own ship at 4 m/s after slowing for it: the range opens, but resuming U = 8 m/s
    # closes it at 3 m/s and brings TS1 inside d_safe,i after ~430 s: beyond the horizon (300 s), within the tail
    # the costs look at (another horizon). Still not "finally past and clear" (Rule 13(d)): it stays in play
    # and the speed reduction is kept, not released and retaken when the next plans see TS1 again
    obs = at_route_speed(scenario_of(HALF, [("TS1", 1450.0, 0.0, 0.0, 5.0)]))
    p = plan(obs, PlannerMemory(0.0, 0.5, in_play=("TS1",), changed_at_s=-100.0), PARAMS)
    assert float(p.encounter.tcpa_s[0]) == 0.0 and p.encounter.range_m[0] > p.safe_distance_m[0]  # range opening
    entry_s = (float(p.encounter.range_m[0]) - float(p.safe_distance_m[0])) / (U - 5.0)
    assert PARAMS.horizon_s < entry_s < 2.0 * PARAMS.horizon_s
    assert p.active and p.memory_out.passed == () and p.memory_out.in_play == ("TS1",)
    resume = p.candidate_index(0.0, 1.0)
    assert p.costs["speed_change"][resume] == PARAMS.k_dp * 0.5 + PARAMS.switch_cost
    assert (p.chosen_course_offset_rad, p.chosen_speed_factor) == (0.0, 0.5)
    # twice as far ahead, the route speed does not bring it close within the planner's look-ahead: passed
    far = plan(at_route_speed(scenario_of(HALF, [("TS1", 2000.0 + 2.0 * PARAMS.horizon_s * (U - 5.0), 0.0, 0.0,
                                                          5.0)])),
               PlannerMemory(0.0, 0.5, in_play=("TS1",), changed_at_s=-100.0), PARAMS)
    assert far.memory_out.passed == ("TS1",) and far.memory_out.in_play == ()


def test_overtaking_after_slowing_for_a_big_ship_ahead_makes_no_quick_changes(scenario_of):
    # gen-overtaking-telemetron-s2027-003 turned about: a 196 m ship 1 km ahead at 5.6 m/s, the own ship at 8.6 m/s
    # halved its speed. Before change 23 TS1 counted as passed at 260 s (its entry at route speed just beyond
    # the 300 s Rule 7 window), the own ship resumed its speed and turned 45° to port 10 s later. Since change 24
    # (the return to the route held until the route itself is clear of TS1) it overtakes with an alteration to
    # starboard at full speed instead, and returns once TS1 is abaft the beam
    run = run_scenario(scenario_of((0.0, 0.0, 0.0, 8.6), [("TS1", 1008.0, -109.0, 3.55, 5.58)],
                                   target_length_m=195.6, duration_s=640.0))
    f = run_figures(run)
    assert f.quick_changes == 0
    (ts1,) = f.targets
    assert ts1.clearance_m >= ts1.required_m
    # never released while still ahead: TS1 leaves play only abaft the own ship's beam
    ahead = [p for p in run.plans if abs(float(p.encounter.relative_bearing_rad[0])) < math.pi / 2]
    assert len(ahead) > len(run.plans) // 2
    assert all("TS1" in p.memory_out.in_play for p in ahead)


def test_a_speed_reduction_is_not_released_while_a_vessel_is_stood_on_for(scenario_of):
    # TS1, the crosser the own ship slowed for, is past (Rule 8(e) would release the speed reduction), but TS2
    # crossing from port is stood on for at 17(a)(i), not assessed yet, a hazard only for some candidates: the
    # stand-on vessel keeps her course and speed (gen-multi-telemetron-s2027-020 sped up here), so leaving the
    # reduction pays the switching cost and it is kept
    ts2 = ("TS2", 1200.0, -1140.0, 90.0, 6.0)
    memory = PlannerMemory(0.0, 0.5, in_play=("TS1", "TS2"), changed_at_s=-100.0)
    p = plan(at_route_speed(scenario_of(HALF, [PASSED_CROSSER, ts2])), memory, PARAMS)
    assert p.memory_out.passed == ("TS1",)
    assert p.assessed.tolist() == [False, False] and p.hazard_only.tolist() == [False, True]
    assert enc.SITUATIONS[int(p.encounter.situation[1])] == "crossing-stand-on"
    assert int(p.costed_stand_on_stage[1]) == enc.STAND_ON_KEEP
    resume = p.candidate_index(0.0, 1.0)
    assert p.measures.hazard[resume].tolist() == [0.0, 0.0]  # resuming would be clear: only the rule keeps it
    assert p.costs["speed_change"][resume] == PARAMS.k_dp * 0.5 + PARAMS.switch_cost
    assert (p.chosen_course_offset_rad, p.chosen_speed_factor) == (0.0, 0.5)
    # the release is deferred, not lost: at the first plan that stands on for none (TS2 gone, a slower vessel ahead
    # keeping the planner active), leaving the reduction pays no switching cost, as at the passing itself
    assert p.memory_out.release_due
    ahead = at_route_speed(scenario_of(HALF, [PASSED_CROSSER, ("TS3", 1500.0, 0.0, 0.0, 3.0)]))
    later = plan(ahead, replace(p.memory_out, in_play=("TS3",)), PARAMS)
    assert later.active and later.memory_out.passed == ("TS1",) and "TS3" in later.memory_out.in_play
    resume = later.candidate_index(0.0, 1.0)
    assert later.costs["speed_change"][resume] == PARAMS.k_dp * 0.5
    assert not later.memory_out.release_due
    due_none = plan(ahead, replace(p.memory_out, in_play=("TS3",), release_due=False), PARAMS)
    assert due_none.costs["speed_change"][resume] == PARAMS.k_dp * 0.5 + PARAMS.switch_cost
    # without a vessel stood on for, the same passing releases it: nothing is left in play, back to the route
    alone = plan(at_route_speed(scenario_of(HALF, [PASSED_CROSSER])), replace(memory, in_play=("TS1",)), PARAMS)
    assert alone.memory_out.passed == ("TS1",) and not alone.active
    assert (alone.chosen_course_offset_rad, alone.chosen_speed_factor) == (0.0, 1.0)


def test_a_slowed_ship_off_its_route_has_not_passed_a_vessel_it_would_overtake_back_on_the_route(scenario_of):
    # change 24: the own ship, slowed to half speed 600 m to port of its route, lets a 5 m/s vessel on the route
    # draw ahead (the range opens). Resuming at U_ref on the LOS course (63° across the route) passes well clear of it
    # within the look-ahead (2 T), but LOS flattens the return onto the route, and the route from the ship's foot on
    # it runs into the vessel from astern at 3 m/s: not finally past and clear (Rule 13(d)), it stays in play
    def planned(ahead_m: float) -> object:
        scenario = scenario_of((0.0, -600.0, 0.0, U / 2.0), [("TS1", ahead_m, 0.0, 0.0, 5.0)],
                               waypoints_m=((-1000.0, 0.0), (20_000.0, 0.0)), duration_s=600.0)
        return plan(at_route_speed(scenario), PlannerMemory(0.0, 0.5, in_play=("TS1",), changed_at_s=-100.0), PARAMS)

    p = planned(800.0)
    assert float(p.encounter.tcpa_s[0]) == 0.0 and p.encounter.range_m[0] > p.safe_distance_m[0]  # range opening
    # the straight line at U_ref on the autopilot's course, the older test, is clear over the whole look-ahead
    t = np.linspace(0.0, 2.0 * PARAMS.horizon_s, 2001)
    gap_n = 800.0 + 5.0 * t - U * math.cos(p.course_ref_rad) * t
    gap_e = 600.0 - U * math.sin(p.course_ref_rad) * t
    assert math.degrees(p.course_ref_rad) > 45.0 and np.hypot(gap_n, gap_e).min() > 2.0 * p.safe_distance_m[0]
    assert "TS1" in p.memory_out.in_play and p.memory_out.passed == ()
    # far enough ahead that sailing the route at U_ref does not catch it within 2 T: passed and clear
    far = planned(800.0 + 3.0 * 2.0 * PARAMS.horizon_s + 2.0 * float(p.safe_distance_m[0]))
    assert far.memory_out.passed == ("TS1",) and "TS1" not in far.memory_out.in_play
