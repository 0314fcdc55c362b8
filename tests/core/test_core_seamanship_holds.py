"""Seamanship changes 19-21 (docs/planner.md): "switching sides" only with the overtaker close, every target in play
holds the maneuver, and a vessel ahead is not passed because the own ship has stopped."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from colav_explain.pipeline import run_scenario
from colav_explain.planner import cost as costs
from colav_explain.planner import encounter as enc
from colav_explain.planner.params import SbmpcParams
from colav_explain.planner.sbmpc import NOMINAL_MEMORY, PlannerMemory, plan
from colav_explain.seamanship import run_figures

PARAMS = SbmpcParams()
U = 8.0
HEAD_ON = ("TS2", 2600.0, 20.0, 180.0, U)
"""A head-on vessel 2.6 km ahead: the own ship gives way (Rule 14), which lifts 17(a)(i) towards an overtaker."""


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
    ring = far.safe_distance_m[0] + PARAMS.d_close_m - PARAMS.d_safe_m
    assert far.encounter.range_m[0] > ring
    assert not (far.measures.transition[:, 0] == costs.TRANSITION_SIDE_SWITCH).any()
    # the seamanlike answer: a substantial alteration to starboard at full speed, not slowing in front of it
    assert far.chosen_course_offset_rad >= math.radians(30.0) and far.chosen_speed_factor == 1.0
    # 290 m off, inside the ring, the same alteration across its bow is a transition again
    close = plan(observation_of((0.0, 0.0, 0.0, U), [overtaker(240.0), HEAD_ON]), NOMINAL_MEMORY, PARAMS)
    assert close.encounter.range_m[0] < close.safe_distance_m[0] + PARAMS.d_close_m - PARAMS.d_safe_m
    starboard = close.course_offsets_rad > 0.0
    assert (close.measures.transition[starboard, 0] == costs.TRANSITION_SIDE_SWITCH).any()
    np.testing.assert_array_equal(close.costs["transition"],
                                  PARAMS.kappa_tc * (close.measures.transition != 0).any(axis=1))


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
