"""The words of every decision point of generated encounters nobody wrote, against the plan's own numbers.

Encounters come from ``scenario.generate`` (every kind, multi-target ones included), moved along their
straight lines so that the meeting is two minutes ahead, and run closed loop with a short horizon. At every
decision point of every run the explanation text must name every target the fact's prediction brings
inside its safety distance, word the fact's and each foil's turn and speed from the ship's heading and speed
(the side and the degrees of the commanded course minus the heading), say "return to the route" exactly when
the CAS returns, and never state a zero change as a value ("instead of 0.0 kn", "0°").
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from colav_explain.explain.ahead import change_kind
from colav_explain.explain.api import Explanation, explain_run
from colav_explain.pipeline import RunRecord, run_scenario
from colav_explain.present.explanation_text import explanation_text
from colav_explain.scenario.generate import KINDS, encounter_document
from colav_explain.scenario.io import parse_scenario
from colav_explain.units import KNOT_MPS

LEAD_S, AFTER_S = 110.0, 70.0
"""The meeting this far ahead of the start; the run lasts this long after it."""
ENCOUNTERS = [(kind, index) for kind in KINDS for index in range(1, 8)]
HOLD_DEG, SAME_KN = 5.0, 0.25
ZERO = re.compile(r"(?<![\d.])0(?:\.0)? kn|(?<!\d)0°")


def _advanced(point: list[float], course_deg: float, speed_mps: float, t_s: float) -> list[float]:
    c = math.radians(course_deg)
    return [round(point[0] + speed_mps * t_s * math.cos(c), 2), round(point[1] + speed_mps * t_s * math.sin(c), 2)]


def closed_in(kind: str, index: int) -> dict:
    """A generated encounter with every vessel moved along its line until TS1's straight-line CPA is LEAD_S ahead."""
    doc = encounter_document(kind, seed=11, index=index)
    own, ts1 = doc["own_ship"], doc["targets"][0]
    velocity = [(s * math.cos(math.radians(c)), s * math.sin(math.radians(c)))
                for c, s in ((own["course_deg"], own["speed_mps"]), (ts1["course_deg"], ts1["speed_mps"]))]
    dp = np.subtract(ts1["position_m"], own["position_m"])
    dv = np.subtract(velocity[1], velocity[0])
    skip = max(-float(dp @ dv) / float(dv @ dv) - LEAD_S, 0.0)
    start = _advanced(own["position_m"], own["course_deg"], own["speed_mps"], skip)
    own["position_m"] = start
    own["route"]["waypoints_m"][0] = start
    for t in doc["targets"]:
        t["position_m"] = _advanced(t["position_m"], t["course_deg"], t["speed_mps"], skip)
    doc["duration_s"] = LEAD_S + AFTER_S
    doc["time_step_s"] = 1.0
    doc["planner"] = {"horizon_s": 200.0, "sample_step_s": 1.0}
    return doc


def decision_points(run: RunRecord) -> list[Explanation]:
    """The explanation of every plan of the run that changes the orders in force, asked at its own time."""
    return [explain_run(run, p.time_s) for state, p in zip(run.states, run.plans, strict=True)
            if change_kind(state.course_offset_rad, state.speed_factor, p) != "none"]


def _assert_order_words(order: str, e: Explanation, k: int, nominal_route: str) -> None:
    """The words of candidate ``k``'s order against the plan's numbers, from the ship's heading and speed."""
    p = e.plan
    own = p.observation.own
    course = p.course_ref_rad + p.course_offsets_rad[k]
    turn_deg = math.degrees(math.atan2(math.sin(course - own.course_rad), math.cos(course - own.course_rad)))
    if abs(turn_deg) >= HOLD_DEG:
        side, other = ("starboard", "port") if turn_deg > 0 else ("port", "starboard")
        assert f"alter course {round(abs(turn_deg))}° to {side}, to " in order, (order, turn_deg)
        assert f"to {other}" not in order and "hold course" not in order
    else:
        assert "to starboard" not in order and "to port" not in order, (order, turn_deg)
    if k == p.nominal_index:
        assert order.startswith(nominal_route) and "hold course" not in order, order
    speed = p.speed_ref_mps * p.speed_factors[k]
    if p.speed_factors[k] == 0.0:
        assert order == "stop" or order.endswith("and stop"), order
    elif speed < own.speed_mps - SAME_KN * KNOT_MPS:
        assert ", slow to " in order, (order, speed, own.speed_mps)
    elif speed > own.speed_mps + SAME_KN * KNOT_MPS:
        assert ", increase to " in order, (order, speed, own.speed_mps)
    else:
        assert ", keep " in order, (order, speed, own.speed_mps)


@pytest.mark.parametrize(("kind", "index"), ENCOUNTERS)
def test_every_decision_point_names_its_hazards_and_words_its_turn_from_the_heading(kind, index):
    run = run_scenario(parse_scenario(doc := closed_in(kind, index), f"{doc['id']}.yaml"))
    for e in decision_points(run):
        text = explanation_text(e)
        lines = text.split("\n")
        p, k = e.plan, e.fact.index
        fact_part = "\n".join(line for line in lines if not line.startswith(("  Nominal", "  Alternative",
                                                                             "  Requested", "    ")))
        ids = p.observation.targets.ids
        for i, tid in enumerate(ids):              # independent truth: the plan's CPAs against d_safe,i
            if p.measures.cpa_m[k, i] < p.safe_distance_m[i]:
                assert re.search(rf"\b{tid}\b", fact_part), (tid, text)
        returns = e.decision.kind == "return"
        assert returns == (k == p.nominal_index and (e.decision.in_force_course_offset_rad != 0.0
                                                     or e.decision.in_force_speed_factor != 1.0))
        head = lines[0]
        assert ("return to the route" in head) == returns, head
        order = head.split(" the CAS will ", 1)[1].rstrip(".")
        _assert_order_words(order, e, k, "return to the route" if returns else "follow the route")
        for f in e.foils:
            line = next(x for x in lines if x.startswith("  " + {"nominal": "Nominal", "alternative": "Alternative",
                                                                 "requested": "Requested"}[f.role]))
            _assert_order_words(line.split(": ", 1)[1], e, f.candidate.index, "follow the route")
        assert not ZERO.search(text), ZERO.search(text)
