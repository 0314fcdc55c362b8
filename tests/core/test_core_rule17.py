"""Rule 17 (stand-on), the give-way target behaviour and the switching cost, against COLREG and hand values."""

from __future__ import annotations

import math

import numpy as np

from colav_explain.explain.api import explain_run
from colav_explain.pipeline import run_scenario
from colav_explain.planner import cost as costs
from colav_explain.planner import encounter as enc
from colav_explain.planner.params import SbmpcParams
from colav_explain.planner.sbmpc import NOMINAL_MEMORY, PlannerMemory, plan
from colav_explain.present.explanation_text import explanation_text
from colav_explain.sim import target_behaviour as tb
from colav_explain.sim.vessels import FERRY
from colav_explain.sim.world import initial_world, step

PARAMS = SbmpcParams()
U = 8.0


def port_crosser(observation_of, tcpa_s):
    """A Telemetron crossing from port at right angles; both reach (U t, 0) together after ``tcpa_s``."""
    d = U * tcpa_s
    return observation_of((0.0, 0.0, 0.0, U), [("TS1", d, -d, 90.0, U)])


def test_stand_on_keeps_course_and_speed_at_17a_i(observation_of):
    p = plan(port_crosser(observation_of, 200.0), NOMINAL_MEMORY, PARAMS)
    assert p.encounter.situation.tolist() == [enc.CROSSING_STAND_ON]
    assert enc.STAND_ON_STAGES[int(p.stand_on_stage[0])] == "17(a)(i)"
    assert p.chosen_index == p.nominal_index
    moving = ((p.course_offsets_rad != 0.0) | (p.speed_factors != 1.0)) & (p.course_offsets_rad >= 0.0)
    assert np.all(p.measures.violation[moving, 0] == costs.VIOLATION_STAND_ON_ACTION)
    assert np.all(p.costs["colregs"][moving] == PARAMS.kappa)
    # a port turn breaks 17(c) as well, the graver rule (it works against the give-way vessel's starboard turn)
    port = p.course_offsets_rad < 0.0
    assert np.all(p.measures.violation[port, 0] == costs.VIOLATION_PORT_TURN)
    assert np.all(p.costs["colregs"][port] == PARAMS.kappa_against)
    assert p.measures.violation[p.nominal_index, 0] == costs.NO_VIOLATION
    # the straight-line collision course is the give-way vessel's to resolve: standing on costs no hazard
    assert p.costs["collision"][p.nominal_index] == 0.0


def test_the_new_violation_code_is_appended():
    assert costs.VIOLATIONS[:5] == ("none", "a starboard-to-starboard passing", "a turn to port", "crossing ahead",
                                    "standing on into a collision")
    assert costs.VIOLATIONS[costs.VIOLATION_STAND_ON_ACTION] == "manoeuvring while the stand-on vessel"


def test_stand_on_may_act_at_17a_ii_and_never_to_port(observation_of):
    p = plan(port_crosser(observation_of, PARAMS.stand_on_may_act_tcpa_s - 5.0), NOMINAL_MEMORY, PARAMS)
    assert enc.STAND_ON_STAGES[int(p.stand_on_stage[0])] == "17(a)(ii)"
    assert p.maneuvers
    assert p.chosen_course_offset_rad >= 0.0  # Rule 17(c)
    assert not np.any(p.measures.violation[:, 0] == costs.VIOLATION_STAND_ON_ACTION)
    port = p.course_offsets_rad < 0.0
    assert np.all(p.measures.violation[port, 0] == costs.VIOLATION_PORT_TURN)
    # the stage is held: the own ship's action opening the straight-line CPA does not send it back to 17(a)(i)
    assert dict(p.memory_out.stand_on) == {"TS1": enc.STAND_ON_MAY_ACT}


def test_must_act_below_the_17b_point(observation_of):
    p = plan(port_crosser(observation_of, PARAMS.stand_on_must_act_tcpa_s - 5.0), NOMINAL_MEMORY, PARAMS)
    assert enc.STAND_ON_STAGES[int(p.stand_on_stage[0])] == "17(b)"


def test_switching_cost_while_a_maneuver_is_in_force(observation_of):
    # a give-way crossing with a 45° starboard maneuver in force, chosen 30 s ago: every other candidate pays
    obs = observation_of((0.0, 0.0, 0.0, U), [("TS1", 1200.0, 1200.0, 270.0, U)])
    memory = PlannerMemory(math.radians(45.0), 1.0, (("TS1", enc.CROSSING_GIVE_WAY),), (), -30.0)
    p = plan(obs, memory, PARAMS)
    k = p.candidate_index(math.radians(45.0), 1.0)
    j = p.candidate_index(math.radians(30.0), 1.0)
    slow = p.candidate_index(math.radians(45.0), 0.5)
    assert p.costs["course_change"][k] == 0.0 and p.costs["speed_change"][k] == 0.0
    small = PARAMS.switch_cost  # a 15° change is under the 30° of Rule 8(b)
    assert p.costs["course_change"][j] == PARAMS.k_dchi_port * math.radians(15.0) ** 2 + PARAMS.switch_cost + small
    assert p.costs["speed_change"][slow] == PARAMS.k_dp * 0.5 + PARAMS.switch_cost
    # within hold_s of the last change the switching cost is the recent one
    recent = plan(obs, PlannerMemory(math.radians(45.0), 1.0, memory.situations, (), -5.0), PARAMS)
    assert recent.costs["course_change"][j] == (PARAMS.k_dchi_port * math.radians(15.0) ** 2
                                                + PARAMS.recent_switch_cost + small)
    # the total is still the plain sum, the chosen candidate the cheapest
    assert np.array_equal(p.total_cost, sum(p.costs[n] for n in costs.COST_NAMES))
    assert p.total_cost[p.chosen_index] == p.total_cost.min()


def test_give_way_target_alters_to_starboard_and_returns(scenario_by_id):
    world = initial_world(scenario_by_id("crossing-give-way-target"))
    planned = float(world.targets.course_rad[0])
    courses = []
    for _ in range(900):
        world = step(world, 0.0, 1.0, 0.5)
        courses.append(float(world.targets.course_rad[0]))
    change = np.degrees(np.unwrap(np.array(courses) - planned))
    assert abs(change.max() - math.degrees(tb.GIVE_WAY_ALTERATION_RAD)) < 1e-9
    assert change.min() >= -1e-9  # only to starboard (Rule 15 / 8)
    first = int(np.argmax(change > 0.0))
    assert abs(first * 0.5 - (300.0 - tb.GIVE_WAY_TCPA_S)) <= 1.0  # acts when the planned TCPA reaches 180 s
    assert abs(change[-1]) < 1e-9  # back on its planned course once passed
    assert np.all(np.abs(np.diff(change)) <= math.degrees(tb.TURN_RATE_RAD_S) * 0.5 + 1e-9)


def test_own_ship_stands_on_while_the_give_way_target_acts(scenario_by_id):
    run = run_scenario(scenario_by_id("crossing-give-way-target"))
    assert not any(p.maneuvers for p in run.plans)
    stages = {int(p.stand_on_stage[0]) for p in run.plans if p.assessed[0]}
    assert stages == {enc.STAND_ON_KEEP}
    d = np.hypot(run.own_north_m - run.targets_north_m[0], run.own_east_m - run.targets_east_m[0])
    assert d.min() > PARAMS.d_safe_m + 8.45


def test_straight_targets_keep_course(scenario_by_id):
    world = initial_world(scenario_by_id("crossing-stand-on"))
    course = float(world.targets.course_rad[0])
    for _ in range(600):
        world = step(world, 0.0, 1.0, 0.5)
    assert float(world.targets.course_rad[0]) == course


def overtaker_far_astern(observation_of, astern_m):
    """The own ship at 6 m/s on a route north, overtaken by an 11.3 m/s vessel ``astern_m`` behind, 30 m to starboard
    (a straight-line CPA of 30 m): too far off for the Rule 7 assessment (its entry into the risk ring lies beyond
    risk_time_s), but close enough that stopping would bring it inside d_safe,i within the horizon."""
    return observation_of((0.0, 0.0, 0.0, 6.0), [("TS1", -astern_m, 30.0, 0.0, 11.3)])


def test_a_stand_on_vessel_not_yet_assessed_stands_on(observation_of):
    # risk entry (2 000 − ring) / 5.3 ≈ 319 s > risk_time_s = 300 s: not assessed; a stop meets TS1 at 177 s
    p = plan(overtaker_far_astern(observation_of, 2000.0), NOMINAL_MEMORY, PARAMS)
    ring = p.safe_distance_m[0] + PARAMS.d_close_m - PARAMS.d_safe_m
    assert (2000.0 - ring) / 5.3 > PARAMS.risk_time_s
    assert not p.assessed[0] and p.encounter.situation.tolist() == [enc.OVERTAKEN]
    assert enc.STAND_ON_STAGES[int(p.stand_on_stage[0])] == "17(a)(i)"
    assert int(p.costed_stand_on_stage[0]) == enc.STAND_ON_KEEP
    # the planner sees it (the stop runs into it within the horizon; standing on meets it in the tail) ...
    stop = p.candidate_index(0.0, 0.0)
    assert p.hazard_only[0] and p.measures.hazard[stop, 0] > 0.0
    assert p.measures.tail_hazard[p.nominal_index, 0] > 0.0
    # ... and answers only for the risk its own maneuver adds: it keeps course and speed, without a hazard
    assert p.measures.hazard[p.nominal_index, 0] == 0.0 and p.costs["collision"][p.nominal_index] == 0.0
    assert p.chosen_index == p.nominal_index and not p.maneuvers
    # no COLREG rule is judged before the assessment (its violation codes wait for it)
    assert np.all(p.measures.violation[:, 0] == costs.NO_VIOLATION)


def test_a_stand_on_vessel_acts_only_once_the_give_way_vessel_has_not(scenario_of):
    run = run_scenario(scenario_of((0.0, 0.0, 0.0, 6.0), [("TS1", -2000.0, 30.0, 0.0, 11.3)], duration_s=500.0))
    first = next(p for p in run.plans if p.maneuvers)
    assert first.assessed[0] and int(first.stand_on_stage[0]) >= enc.STAND_ON_MAY_ACT  # 17(a)(ii) or (b)
    # the explanation says why it stands on before the assessment
    text = explanation_text(explain_run(run, at_time_s=0.0))
    assert ("TS1: not yet assessed (no risk of collision yet: assessed 5 min 00 s before it comes close), "
            "being overtaken, own ship stands on, Rule 17(a)(i)") in text
    kept = [p for p in run.plans if int(p.stand_on_stage[0]) == enc.STAND_ON_KEEP]
    assert kept and not any(p.maneuvers for p in kept)
    d = np.hypot(run.own_north_m - run.targets_north_m[0], run.own_east_m - run.targets_east_m[0])
    assert d.min() > PARAMS.d_safe_m


def test_an_overtaker_is_on_the_side_of_its_track_the_own_ship_is_on():
    # nearly astern, 1° to port by bearing, but the own ship is on the overtaker's port side (aspect −1.2°): it
    # passes on the own starboard side, so a port turn is away from it; by bearing alone it would be a 17(c) turn
    rel, aspect = math.radians(-179.0), math.radians(-1.2)
    assert not costs.on_port_side(enc.OVERTAKEN, rel, aspect)
    assert costs.on_port_side(enc.OVERTAKEN, math.radians(179.0), math.radians(1.2))
    # any other situation by the relative bearing
    assert costs.on_port_side(enc.CROSSING_STAND_ON, rel, aspect)
    assert not costs.on_port_side(enc.HEAD_ON, math.radians(3.0), math.radians(-2.0))


def test_overtaken_from_the_starboard_quarter_the_turn_away_is_held(scenario_of):
    # generated overtaken encounter 6 of seed 2035 (ferry), shifted to the origin: a 29 m vessel at 9.5 m/s from
    # the own starboard quarter; the own ship's port turn away from it swings the overtaker's bearing through
    # dead astern to the port quarter, which must not make the turn a Rule 17(c) turn and reverse it
    run = run_scenario(scenario_of((0.0, 0.0, 43.33, 5.09), [("TS1", -3535.43, -1259.53, 32.39, 9.53)],
                                   model="ferry", target_length_m=29.4, duration_s=1000.0))
    acting = [p for p in run.plans if p.maneuvers and p.assessed[0]]
    assert acting and acting[0].chosen_course_offset_rad < 0.0  # away from the overtaker, to port
    assert all(p.chosen_course_offset_rad <= 0.0 for p in acting)  # never reversed to starboard
    swung = [p for p in acting if p.encounter.relative_bearing_rad[0] < 0.0]
    assert swung, "the overtaker's bearing crosses to the port quarter while the turn is held"
    for p in swung:
        assert p.measures.violation[p.chosen_index, 0] != costs.VIOLATION_PORT_TURN
    d = np.hypot(run.own_north_m - run.targets_north_m[0], run.own_east_m - run.targets_east_m[0])
    assert d.min() - (FERRY.length_m + 29.4) / 2.0 >= acting[0].safe_distance_m[0]  # hull clearance
