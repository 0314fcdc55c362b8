"""Properties of the explanations' truth to the situation, over generated encounters (issue 8 acceptance).

Plans are generated with the own ship off its route and heading away from the route's course (so turns
from the heading and offsets from the route differ); runs are generated as encounters that meet the own
ship's route some minutes ahead.
"""

from __future__ import annotations

import math
import re

import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

from colav_explain.explain.api import explain_plan, explain_run
from colav_explain.explain.characteristics import CHARACTERISTICS
from colav_explain.explain.foils import NOMINAL, FoilSpec
from colav_explain.pipeline import run_scenario
from colav_explain.planner.params import SbmpcParams
from colav_explain.planner.sbmpc import PlannerMemory, plan
from colav_explain.present import words
from colav_explain.present.explanation_json import explanation_dict
from colav_explain.scenario.model import OwnShipSpec, Route, Scenario, TargetSpec
from colav_explain.sim.guidance import RouteGeometry
from colav_explain.sim.state import Observation, OwnShipState, TargetStates
from colav_explain.sim.vessels import TELEMETRON

SETTINGS = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
PARAMS = SbmpcParams(horizon_s=200.0, sample_step_s=1.0)

# a target: (range m, bearing from own ship rad, course rad, speed m/s)
target = st.tuples(st.floats(150.0, 2200.0), st.floats(-math.pi, math.pi), st.floats(-math.pi, math.pi),
                   st.floats(0.0, 10.0))
own_st = st.tuples(st.floats(-300.0, 300.0), st.floats(-0.7, 0.7))      # cross-track offset m, heading rad
memory_st = st.builds(PlannerMemory, course_offset_rad=st.sampled_from([math.radians(v) for v in (-30, 0, 15, 45)]),
                      speed_factor=st.sampled_from([1.0, 0.5]))


def observation(own: tuple[float, float], targets: list[tuple[float, float, float, float]]) -> Observation:
    route = RouteGeometry.from_waypoints(((0.0, 0.0), (8000.0, 0.0)), 8.0, TELEMETRON.lookahead_m,
                                         TELEMETRON.acceptance_radius_m)
    east, heading = own
    ship = OwnShipState(0.0, east, heading, 8.0, 0, route, TELEMETRON)
    n = len(targets)
    ts = TargetStates.build(tuple(f"TS{i + 1}" for i in range(n)), [r * math.cos(b) for r, b, _, _ in targets],
                            [east + r * math.sin(b) for r, b, _, _ in targets], [c for _, _, c, _ in targets],
                            [u for _, _, _, u in targets], [8.45] * n, [2.71] * n)
    return Observation(0.0, ship, ts)


def planned(own, targets, memory) -> tuple:
    p = plan(observation(own, targets), memory, PARAMS)
    foils = [("nominal", NOMINAL)] + [("alternative", FoilSpec("characteristic", c)) for c in CHARACTERISTICS]
    foils.append(("requested", FoilSpec("larger-cpa", target="TS1")))
    return p, explanation_dict(explain_plan(p, foils))


def documents(own, targets, memory) -> dict:
    return planned(own, targets, memory)[1]


def _turn_words_agree(entry: dict, heading_deg: float) -> None:
    words_ = entry["maneuver"]
    turn = entry["turn_deg"]
    if "hold course" in words_:
        off = (entry["course_deg"] - heading_deg + 180.0) % 360.0 - 180.0
        assert abs(off) < 5.0 and abs(turn) < 5.0
    if "to starboard" in words_:
        assert turn > 0
    if "to port" in words_:
        assert turn < 0
    if abs(turn) >= 5.0 and "follow the route" not in words_:
        assert ("to starboard" if turn > 0 else "to port") in words_
    if entry["speed_factor"] == 0.0:
        assert words_ == "stop" or words_.endswith("and stop")
    if words_ != "stop":
        assert f"{round(entry['course_deg']) % 360:03d}°" in words_


@SETTINGS
@given(own_st, st.lists(target, min_size=1, max_size=3), memory_st)
def test_maneuvers_are_worded_from_the_heading(own, targets, memory):
    doc = documents(own, targets, memory)
    heading = doc["decision"]["heading_deg"]
    assert doc["decision"]["turn_deg"] == doc["fact"]["turn_deg"]
    assert math.isclose(doc["decision"]["course_deg"], doc["fact"]["course_deg"])
    for entry in [doc["fact"], *doc["foils"]]:
        _turn_words_agree(entry, heading)


@SETTINGS
@given(own_st, st.lists(target, min_size=1, max_size=3), memory_st)
def test_every_hazard_is_named_and_no_foil_is_the_fact(own, targets, memory):
    p, doc = planned(own, targets, memory)
    ids = p.observation.targets.ids

    def inside(k: int) -> set[str]:     # independent truth: the plan's CPAs against d_safe,i
        return {tid for i, tid in enumerate(ids) if p.measures.cpa_m[k, i] < p.safe_distance_m[i]}

    fact = doc["fact"]
    assert {h["target_id"] for h in fact["hazards"]} == inside(fact["candidate_index"])
    before_foils = doc["text"].split("\n  Nominal:")[0].split("\n  Alternative")[0].split("\n  Requested")[0]
    for h in fact["hazards"]:
        # inside(k) above is the unrounded truth; the JSON rounds both to 0.1 m, so they may be equal here
        assert h["target_id"] in before_foils and h["cpa_m"] <= h["safety_distance_m"]
    for foil in doc["foils"]:
        assert foil["candidate_index"] != fact["candidate_index"]
        assert {h["target_id"] for h in foil["hazards"]} == inside(foil["candidate_index"])
        for h in foil["hazards"]:
            assert h["target_id"] in foil["text"]
            assert h["assessed"] == bool(p.assessed[ids.index(h["target_id"])])
            if not h["assessed"]:
                assert re.search(rf"{h['target_id']}(, | \()not yet assessed at", foil["text"])


@SETTINGS
@given(own_st, st.lists(target, min_size=1, max_size=3), memory_st)
def test_every_unassessed_target_gets_one_reason_on_every_surface(own, targets, memory):
    p, doc = planned(own, targets, memory)
    for i, s in enumerate(doc["situations"]):
        if s["assessed"]:
            assert s["unassessed_reason"] is None
            continue
        e = p.encounter      # independent truth: the straight-line geometry against the planner's range
        expected = ("passed" if e.tcpa_s[i] <= 0.0 else "beyond the planner's" if e.range_m[i] >= PARAMS.d_init_m
                    else "no risk of collision yet")
        assert s["unassessed_reason"].startswith(expected)
        assert f"{s['target_id']}: not yet assessed ({s['unassessed_reason']})" in doc["text"]


@SETTINGS
@given(own_st, st.lists(target, min_size=1, max_size=3), memory_st)
def test_the_first_reason_is_f_exp_and_trade_offs_go_the_right_way(own, targets, memory):
    doc = documents(own, targets, memory)
    for foil in doc["foils"]:
        terms = {t["name"]: t for t in foil["terms"]}
        if foil["explaining_cost"] is not None:
            assert foil["reasons"][0] == foil["explaining_cost"]
            for name in foil["reasons"]:
                assert terms[name]["difference"] < 0
        assert not set(foil["reasons"]) & set(foil["trade_offs"])
        for name in foil["trade_offs"]:
            assert terms[name]["difference"] > 0 and terms[name]["significant"]
            if name == "collision":
                m = terms[name]["measure"]
                assert m["fact_m"] < m["foil_m"]                       # a larger CPA is never a cost
        for t in foil["cpa_trade_offs"]:
            assert t["fact_cpa_m"] < t["foil_cpa_m"]
        for a, b in re.findall(r"passing \w+ (?:closer: predicted CPA|at) ([\d .,]+ (?:m|NM))[^;]*?"
                               r"(?:instead of|would pass at) ([\d .,]+ (?:m|NM))", foil["text"]):
            assert _metres(a) <= _metres(b)
        if "practically equal" in foil["text"]:
            assert not any(t["significant"] for t in foil["terms"]) and not foil["cpa_trade_offs"]
        elif foil["explaining_cost"] is not None:
            assert foil["practically_equal"] is False


def _metres(text: str) -> float:
    value, unit = text.rsplit(" ", 1)
    number = float(value.replace(" ", ""))
    return number * 1852.0 if unit == "NM" else number


# --- runs: generated encounters that meet the own ship's route -----------------------------------------------
meeting = st.tuples(st.floats(60.0, 160.0), st.floats(-60.0, 60.0), st.floats(-math.pi, math.pi),
                    st.floats(3.0, 9.0))             # time to meet s, lateral miss m, target course rad, speed m/s


def encounter(targets: list[tuple[float, float, float, float]]) -> Scenario:
    specs = []
    for i, (t_meet, miss, course, speed) in enumerate(targets):
        north = 8.0 * t_meet - speed * math.cos(course) * t_meet
        east = miss - speed * math.sin(course) * t_meet
        specs.append(TargetSpec(f"TS{i + 1}", north, east, course, speed, 8.45, 2.71))
    own = OwnShipSpec("telemetron", 0.0, 0.0, 0.0, 8.0, Route(((0.0, 0.0), (6000.0, 0.0)), 8.0))
    return Scenario(1, "generated", "generated", "", 240.0, 1.0, own, tuple(specs),
                    {"horizon_s": 200.0, "sample_step_s": 1.0})


RUN_SETTINGS = settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow],
                        phases=[Phase.explicit, Phase.reuse, Phase.generate])   # whole runs: too slow to shrink


@RUN_SETTINGS
@given(st.lists(meeting, min_size=1, max_size=2), st.lists(st.floats(0.0, 240.0), min_size=3, max_size=3))
def test_lead_time_is_never_negative_and_every_change_is_explained_before_it_happens(targets, times):
    run = run_scenario(encounter(targets))
    for at in times:
        e = explain_run(run, at)
        assert e.lead_time_s >= 0.0
        if e.triggered:
            assert e.decision.time_s >= at - 1e-9
    for state, p in zip(run.states, run.plans, strict=True):
        change = (abs(p.chosen_course_offset_rad - state.course_offset_rad) >= math.radians(10.0) - 1e-9
                  or p.chosen_speed_factor != state.speed_factor)
        if change and p.time_s >= 5.0:
            e = explain_run(run, p.time_s - 5.0)
            assert e.triggered and e.decision.time_s <= p.time_s
            assert e.lead_time_s >= 0.0


@pytest.mark.parametrize(("metres", "text"), [
    (0.4, "0 m"), (30.4, "30 m"), (99.4, "99 m"), (217.0, "215 m"), (218.0, "220 m"), (1549.0, "1 550 m"),
    (1851.0, "1 850 m"), (1852.0, "1.00 NM"), (2500.0, "1.35 NM"),
])
def test_the_wording_table_rounds_distances_once_for_every_surface(metres, text):
    assert words.distance(metres) == text


def test_the_wording_table_rounds_speeds_angles_courses_and_durations():
    assert words.speed(8.0) == "15.6 kn" and words.speed(0.0) == "0.0 kn"
    assert words.angle(math.radians(-44.6)) == "45°" and words.angle_deg(math.radians(-44.6)) == -45
    assert words.course(math.radians(-0.3)) == "000°" and words.course(math.radians(359.6)) == "000°"
    assert words.course(math.radians(45.4)) == "045°"
    assert words.seconds(95.4) == "95 s" and words.seconds(135.0) == "2 min 15 s"
    assert words.seconds(119.6) == "2 min 00 s"
    assert words.unassessed_reason(False, 2000.0, 1500.0, 300.0) == "beyond the planner's 1 500 m range"
    assert words.unassessed_reason(False, 900.0, 1500.0, 300.0) == (
        "no risk of collision yet: assessed 5 min 00 s before it comes close")
    assert words.unassessed_reason(True, 2000.0, 1500.0, 300.0) == "passed"
    assert words.clause("17(a)(i)") == "Rule 17(a)(i) (the stand-on vessel keeps her course and speed)"
    assert set(words.WORDS["clauses"]) == {"13", "14", "15", "16", "17(a)(i)", "17(a)(ii)", "17(b)", "17(c)"}
