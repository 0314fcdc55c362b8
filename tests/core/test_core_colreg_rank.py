"""The ranked COLREG term, port turns towards hazard-only vessels, the passed-target hysteresis, the hold after the
return to the route and the costed Rule 17 stage, against the COLREG table."""

from __future__ import annotations

import math

import numpy as np

from colav_explain.explain.api import explain
from colav_explain.explain.views import candidate
from colav_explain.pipeline import run_scenario
from colav_explain.planner import cost as costs
from colav_explain.planner import encounter as enc
from colav_explain.planner.params import SbmpcParams
from colav_explain.planner.sbmpc import NOMINAL_MEMORY, PlannerMemory, plan
from colav_explain.present.explanation_text import explanation_text
from colav_explain.present.plan_json import situation_dict
from colav_explain.scenario.io import parse_scenario
from colav_explain.scenario.model import Scenario
from colav_explain.sim.world import initial_world, observe

PARAMS = SbmpcParams()
U = 8.0
AGAINST = {
    # a turn against the other vessel's expected action (to starboard): Rule 14(a) and Rule 17(c)
    (enc.HEAD_ON, costs.VIOLATION_PORT_TURN), (enc.HEAD_ON, costs.VIOLATION_STARBOARD_PASSING),
    (enc.CROSSING_STAND_ON, costs.VIOLATION_PORT_TURN), (enc.OVERTAKEN, costs.VIOLATION_PORT_TURN),
}
"""(situation, violation) pairs weighted ``kappa_against``; every other violation weighs κ (COLREG Rules 14-17)."""


def port_crosser(tcpa_s: float, tid: str = "TS2") -> tuple[str, float, float, float, float]:
    """A crosser from port at right angles reaching (U t, 0) with the own ship after ``tcpa_s``."""
    d = U * tcpa_s
    return (tid, d, -d, 90.0, U)


def starboard_crosser(tcpa_s: float, tid: str = "TS1") -> tuple[str, float, float, float, float]:
    """A crosser from starboard at right angles reaching (U t, 0) with the own ship after ``tcpa_s``."""
    d = U * tcpa_s
    return (tid, d, d, 270.0, U)


def table_weights(p) -> np.ndarray:
    """The COLREG penalty per candidate and target from the table above, independent of ``cost.py``."""
    out = np.zeros(p.measures.violation.shape)
    for k, i in np.ndindex(out.shape):
        v, sit = int(p.measures.violation[k, i]), int(p.encounter.situation[i])
        if v:
            out[k, i] = PARAMS.kappa_against if (sit, v) in AGAINST else PARAMS.kappa
    return out


CASES = {
    "head-on": [("TS1", 900.0, 20.0, 180.0, U)],
    "give-way": [starboard_crosser(87.5)],
    "stand-on at 17(a)(ii)": [port_crosser(PARAMS.stand_on_may_act_tcpa_s - 5.0)],
    "head-on and a port crosser": [("TS1", 1200.0, -30.0, 180.0, U), port_crosser(PARAMS.stand_on_may_act_tcpa_s)],
    "give-way and a port crosser": [starboard_crosser(90.0), port_crosser(80.0)],
}


def test_each_violation_weighs_by_the_colreg_table_and_the_term_sums_over_targets(observation_of):
    seen = set()
    for name, targets in CASES.items():
        p = plan(observation_of((0.0, 0.0, 0.0, U), targets), NOMINAL_MEMORY, PARAMS)
        expected = table_weights(p)
        np.testing.assert_array_equal(p.costs["colregs"], expected.sum(axis=1), err_msg=name)
        seen |= {(int(p.encounter.situation[i]), int(p.measures.violation[k, i]))
                 for k, i in np.ndindex(expected.shape) if p.measures.violation[k, i]}
        if p.observation.targets.count > 1:  # breaking the rule towards two vessels costs both
            both = (p.measures.violation != 0).all(axis=1)
            assert both.any(), name
            assert np.all(p.costs["colregs"][both] > max(PARAMS.kappa, PARAMS.kappa_against)), name
    # the cases exercise both weights
    assert seen & AGAINST and seen - AGAINST


def test_a_port_turn_of_the_stand_on_vessel_at_17a_i_is_judged_under_17c(observation_of):
    p = plan(observation_of((0.0, 0.0, 0.0, U), [port_crosser(200.0)]), NOMINAL_MEMORY, PARAMS)
    assert int(p.stand_on_stage[0]) == enc.STAND_ON_KEEP
    port = p.course_offsets_rad < 0.0
    assert np.all(p.measures.violation[port, 0] == costs.VIOLATION_PORT_TURN)
    assert np.all(p.costs["colregs"][port] == PARAMS.kappa_against)
    moving_starboard = ~port & ((p.course_offsets_rad != 0.0) | (p.speed_factors != 1.0))
    assert np.all(p.measures.violation[moving_starboard, 0] == costs.VIOLATION_STAND_ON_ACTION)


def test_with_a_head_on_vessel_and_a_port_crosser_the_ship_turns_to_starboard_or_slows(observation_of):
    # every alteration breaks some rule towards one of them: the planner must not pass the head-on vessel
    # starboard to starboard nor turn to port for the vessel on its port side (Rules 14(a), 17(c))
    for ahead_east_m in (-60.0, -30.0, 30.0):
        obs = observation_of((0.0, 0.0, 0.0, U), [("TS1", 1200.0, ahead_east_m, 180.0, U),
                                                  port_crosser(PARAMS.stand_on_may_act_tcpa_s)])
        p = plan(obs, NOMINAL_MEMORY, PARAMS)
        k = p.chosen_index
        assert p.maneuvers
        assert p.chosen_course_offset_rad >= 0.0, ahead_east_m
        assert p.measures.violation[k, 0] != costs.VIOLATION_STARBOARD_PASSING, ahead_east_m


def test_a_passed_target_is_not_assessed_again_without_a_new_risk_of_collision(observation_of):
    # the own ship returns to its route astern of a slower crosser it has passed: it now comes up on the
    # target's quarter (geometrically "overtaking") with a straight-line CPA inside the Rule 7 ring d_close,i
    # but outside d_safe,i; Rule 7: no new risk of collision, so no new COLREG situation
    obs = observation_of((0.0, 0.0, 0.0, U), [("TS1", 300.0, 150.0, 20.0, 4.0)])
    fresh = plan(obs, NOMINAL_MEMORY, PARAMS)
    safe = float(fresh.safe_distance_m[0])
    assert safe < float(fresh.encounter.cpa_m[0]) < safe + PARAMS.d_close_m - PARAMS.d_safe_m
    assert fresh.assessed[0] and int(fresh.encounter.situation[0]) == enc.OVERTAKING
    passed = PlannerMemory(passed=("TS1",))
    after = plan(obs, passed, PARAMS)
    assert not after.assessed[0]
    assert after.memory_out.passed == ("TS1",)  # held while it stays a non-risk
    # the text and the run JSON give that reason, not "no risk of collision yet"
    assert "TS1: not yet assessed (passed)" in explanation_text(explain(after))
    assert situation_dict(after, 0)["unassessed_reason"] == "passed"
    # a new risk of collision (the track entering d_safe,i) assesses it again, by its present geometry
    closer = observation_of((0.0, 0.0, 0.0, U), [("TS1", 300.0, 60.0, 20.0, 4.0)])
    again = plan(closer, passed, PARAMS)
    assert float(again.encounter.cpa_m[0]) < float(again.safe_distance_m[0])
    assert again.assessed[0] and int(again.encounter.situation[0]) == enc.OVERTAKING
    assert again.memory_out.passed == ()


def test_a_target_in_play_that_is_passed_is_remembered_as_passed(observation_of):
    # the target is astern, range opening and outside d_safe,i: passed and clear
    obs = observation_of((0.0, 0.0, 0.0, U), [("TS1", -400.0, 200.0, 270.0, U)])
    p = plan(obs, PlannerMemory(in_play=("TS1",)), PARAMS)
    assert not p.assessed[0]
    assert p.memory_out.passed == ("TS1",)
    assert plan(obs, NOMINAL_MEMORY, PARAMS).memory_out.passed == ()


def test_17a_i_lifted_by_a_give_way_duty_is_not_said_to_be_strained(observation_of):
    # give way to TS1 from starboard (TCPA 90 s) while TS2 from port is still at 17(a)(i) (TCPA 250 s):
    # the own ship acts for TS1 (Rule 15), which lifts 17(a)(i) towards TS2 for the costs and for the words
    obs = observation_of((0.0, 0.0, 0.0, U), [starboard_crosser(90.0), port_crosser(250.0)])
    p = plan(obs, NOMINAL_MEMORY, PARAMS)
    assert [enc.SITUATIONS[int(s)] for s in p.encounter.situation] == ["crossing-give-way", "crossing-stand-on"]
    assert int(p.stand_on_stage[1]) == enc.STAND_ON_KEEP
    assert int(p.costed_stand_on_stage[1]) == enc.STAND_ON_NONE
    assert p.maneuvers and p.chosen_course_offset_rad > 0.0
    assert p.measures.violation[p.chosen_index, 1] == costs.NO_VIOLATION
    text = explanation_text(explain(p))
    assert "17(a)(i) (the stand-on vessel keeps her course and speed) towards TS2" not in text
    # the situation line and the run JSON say that 17(a)(i) is set aside, not that the own ship keeps course
    assert "TS2: crossing from port, own ship stands on, Rule 17(a)(i) (the stand-on vessel keeps her course and " \
           "speed), set aside while the own ship acts for another vessel" in text
    assert situation_dict(p, 1)["stand_on_stage"] == "17(a)(i)"
    assert situation_dict(p, 1)["costed_stand_on_stage"] == "none"
    # standing on for TS2 alone, the same alteration is costed as manoeuvring at 17(a)(i)
    alone = plan(observation_of((0.0, 0.0, 0.0, U), [port_crosser(250.0)]), NOMINAL_MEMORY, PARAMS)
    assert int(alone.costed_stand_on_stage[0]) == enc.STAND_ON_KEEP
    k = alone.candidate_index(p.chosen_course_offset_rad, p.chosen_speed_factor)
    assert alone.measures.violation[k, 0] == costs.VIOLATION_STAND_ON_ACTION
    assert alone.costs["colregs"][k] == PARAMS.kappa
    assert "set aside" not in explanation_text(explain(alone))
    assert situation_dict(alone, 0)["costed_stand_on_stage"] == "17(a)(i)"


def test_a_port_turn_towards_a_hazard_only_port_side_vessel_breaks_17c(observation_of):
    # TS1 from starboard is assessed (TCPA 120 s); TS2 from port meets the own ship after 340 s, beyond the Rule 7
    # window (risk_time_s = 300 s): not assessed, but seen as a hazard (beyond the horizon, once TS1 is in play)
    obs = observation_of((0.0, 0.0, 0.0, U), [starboard_crosser(120.0), port_crosser(340.0)])
    p = plan(obs, NOMINAL_MEMORY, PARAMS)
    assert p.assessed.tolist() == [True, False] and p.hazard_only.tolist() == [False, True]
    assert int(p.encounter.situation[1]) == enc.CROSSING_STAND_ON
    port = p.course_offsets_rad < 0.0
    assert np.all(p.measures.violation[port, 1] == costs.VIOLATION_PORT_TURN)  # Rule 17(c)
    assert np.all(p.measures.violation[~port, 1] == costs.NO_VIOLATION)  # the other rules wait for Rule 7
    np.testing.assert_array_equal(p.costs["colregs"], table_weights(p).sum(axis=1))
    assert p.chosen_course_offset_rad >= 0.0
    k = p.candidate_index(math.radians(-30.0), 1.0)
    assert any(b.target_id == "TS2" and b.clause == "17(c)" for b in candidate(p, k).breaks)


def test_the_return_to_the_route_starts_the_hold_time(observation_of):
    # nothing in play: the planner returns to the route; that is a change of maneuver, so for hold_s after it a
    # new maneuver pays the recent switching cost (Rule 8: no change hard on the heels of the last)
    quiet = plan(observation_of((0.0, 0.0, 0.0, U)), PlannerMemory(math.radians(45.0), 1.0, changed_at_s=-100.0),
                 PARAMS)
    assert not quiet.active and quiet.chosen_index == quiet.nominal_index
    assert quiet.memory_out.changed_at_s == 0.0
    p = plan(observation_of((0.0, 0.0, 0.0, U), [starboard_crosser(150.0)]), quiet.memory_out, PARAMS)
    assert p.active
    moved = p.course_offsets_rad != 0.0
    assert np.all(p.costs["course_change"][moved] >= PARAMS.recent_switch_cost)


def crossing_squeeze() -> Scenario:
    """Generated multi encounter 3 of seed 3008 (Telemetron), shifted to the origin: TS1 (133 m) fine on the
    starboard bow crossing to port, meeting the own ship after about 400 s; TS2 (66 m) overtaking from the
    starboard quarter. Neither is assessed at t = 0 (beyond the Rule 7 window); both are seen as hazards."""
    def at(north_m: float, east_m: float) -> list[float]:
        return [round(north_m - 9961.17, 2), round(east_m + 2655.32, 2)]

    doc = {"format_version": 1, "id": "crossing-squeeze", "title": "t", "duration_s": 700.0, "time_step_s": 1.0,
           "own_ship": {"model": "telemetron", "position_m": at(9961.17, -2655.32), "course_deg": 254.32,
                        "speed_mps": 8.08, "route": {"waypoints_m": [at(9961.17, -2655.32), at(7604.76, -11050.36)],
                                                     "speed_mps": 8.08}},
           "targets": [{"id": "TS1", "position_m": at(10325.99, -8899.94), "course_deg": 111.47, "speed_mps": 8.21,
                        "length_m": 132.8, "width_m": 22.1},
                       {"id": "TS2", "position_m": at(11098.71, -1470.38), "course_deg": 245.6, "speed_mps": 11.67,
                        "length_m": 66.4, "width_m": 11.1}]}
    return parse_scenario(doc, "crossing-squeeze.yaml")


def test_a_port_turn_towards_a_hazard_only_give_way_crosser_breaks_rule_15():
    scenario = crossing_squeeze()
    p = plan(observe(initial_world(scenario)), NOMINAL_MEMORY, PARAMS)
    assert p.encounter.situation.tolist() == [enc.CROSSING_GIVE_WAY, enc.OVERTAKEN]
    assert p.assessed.tolist() == [False, False] and p.hazard_only.tolist() == [True, True]
    port = p.course_offsets_rad < 0.0
    assert np.all(p.measures.violation[port, 0] == costs.VIOLATION_PORT_TURN)
    assert np.all(p.measures.violation[~port, 0] == costs.NO_VIOLATION)  # the other rules wait for Rule 7
    np.testing.assert_array_equal(p.costs["colregs"], table_weights(p).sum(axis=1))
    k = p.candidate_index(math.radians(-45.0), 1.0)
    assert any(b.target_id == "TS1" and b.clause == "15" for b in candidate(p, k).breaks)
    # the give-way vessel's first action is to starboard or a speed reduction (Rules 15, 16), not 45° to port
    assert p.maneuvers and p.chosen_course_offset_rad >= 0.0
    run = run_scenario(scenario)
    first = next(q for q in run.plans if q.maneuvers)
    assert first.chosen_course_offset_rad >= 0.0
