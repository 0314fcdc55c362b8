"""Property-based checks of the paper's definitions over generated encounters and parameter sets."""

from __future__ import annotations

import itertools
import math

import numpy as np
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from colav_explain.explain.api import explain_plan
from colav_explain.explain.characteristics import CHARACTERISTICS, CONSTRAINTS
from colav_explain.explain.contrast import contrast, minimal_sufficient
from colav_explain.explain.foils import NOMINAL, FoilSpec
from colav_explain.planner.cost import COST_NAMES
from colav_explain.planner.params import SbmpcParams
from colav_explain.planner.sbmpc import PlannerMemory, plan
from colav_explain.present import words as voc
from colav_explain.present.explanation_json import explanation_dict
from colav_explain.sim.guidance import RouteGeometry
from colav_explain.sim.state import Observation, OwnShipState, TargetStates
from colav_explain.sim.vessel_models import TELEMETRON

target = st.tuples(st.floats(300.0, 1400.0), st.floats(-math.pi, math.pi), st.floats(-math.pi, math.pi),
                   st.floats(0.0, 10.0))
params_st = st.builds(SbmpcParams, kappa=st.floats(0.5, 10.0), k_p=st.floats(1.0, 8.0),
                      d_safe_m=st.floats(50.0, 250.0), k_coll=st.floats(0.1, 2.0),
                      horizon_s=st.sampled_from([120.0, 200.0]), sample_step_s=st.just(1.0))
memory_st = st.builds(PlannerMemory, course_offset_rad=st.sampled_from([math.radians(v) for v in (-30, 0, 15, 45)]),
                      speed_factor=st.sampled_from([1.0, 0.5]))


def observation(targets: list[tuple[float, float, float, float]]) -> Observation:
    route = RouteGeometry.from_waypoints(((0.0, 0.0), (8000.0, 0.0)), 8.0, TELEMETRON.lookahead_m,
                                         TELEMETRON.acceptance_radius_m)
    own = OwnShipState(0.0, 0.0, 0.0, 8.0, 0, route, TELEMETRON)
    n = len(targets)
    ts = TargetStates.build(tuple(f"TS{i + 1}" for i in range(n)), [r * math.cos(b) for r, b, _, _ in targets],
                            [r * math.sin(b) for r, b, _, _ in targets], [c for _, _, c, _ in targets],
                            [u for _, _, _, u in targets], [8.45] * n, [2.71] * n)
    return Observation(0.0, own, ts)


SETTINGS = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(st.lists(target, min_size=1, max_size=3), params_st, memory_st)
def test_paper_definitions_hold_for_every_characteristic(targets, params, memory):
    p = plan(observation(targets), memory, params)
    total = sum((p.costs[name] for name in COST_NAMES), np.zeros(p.n_candidates))
    assert np.array_equal(total, p.total_cost)
    fact = p.chosen_index
    assert p.total_cost[fact] == p.total_cost.min()
    foils = [("nominal", NOMINAL)] + [("alternative", FoilSpec("characteristic", c)) for c in CHARACTERISTICS]
    e = explanation_dict(explain_plan(p, foils))
    for foil in e["foils"]:
        assert foil["total_cost"] >= e["fact"]["total_cost"]
        assert foil["candidate_index"] != e["fact"]["candidate_index"]
        assert math.isclose(sum(foil["costs"][n] for n in COST_NAMES), foil["total_cost"], rel_tol=0, abs_tol=1e-9)
        diffs = {n: e["fact"]["costs"][n] - foil["costs"][n] for n in COST_NAMES}
        f_exp = {n for n, d in diffs.items() if d < 0}
        assert set(foil["f_exp"]) == f_exp
        if f_exp:
            assert foil["explaining_cost"] in f_exp
            assert diffs[foil["explaining_cost"]] == min(diffs[n] for n in f_exp)
        else:
            assert foil["explaining_cost"] is None
        if foil["role"] == "alternative":
            mask = CONSTRAINTS[foil["characteristic"]](p.course_offsets_rad, p.speed_factors, fact)
            assert mask[foil["candidate_index"]]
            others = mask.copy()
            others[fact] = False
            assert foil["total_cost"] == p.total_cost[others].min()
    for missing in e["unavailable"]:
        if missing["role"] == "nominal":
            assert p.chosen_index == p.nominal_index
            continue
        mask = CONSTRAINTS[missing["characteristic"]](p.course_offsets_rad, p.speed_factors, fact)
        assert mask.sum() == missing["fact_meets"] and bool(mask[fact]) == missing["fact_meets"]


@SETTINGS
@given(st.lists(target, min_size=1, max_size=2), params_st, st.integers(0, 38))
def test_msx_is_sufficient_and_minimal(targets, params, foil_index):
    p = plan(observation(targets), PlannerMemory(), params)
    assume(foil_index != p.chosen_index)
    c = contrast(p, p.chosen_index, foil_index)
    adv = {t.name: t.foil_cost - t.fact_cost for t in c.terms}
    d = -sum(v for v in adv.values() if v < 0)
    plus = c.msx_plus
    if sum(v for v in adv.values() if v > 0) > d:
        assert sum(adv[n] for n in plus) > d                       # sufficient
        positives = [n for n, v in adv.items() if v > 0]
        for size in range(len(plus)):                              # minimal: no smaller set suffices
            assert all(sum(adv[n] for n in combo) <= d for combo in itertools.combinations(positives, size))
    if c.msx_minus:
        v_bound = sum(adv[n] for n in plus) - min(adv[n] for n in plus)
        assert -sum(adv[n] for n in c.msx_minus) > v_bound


def test_msx_worked_example():
    # fact better on collision (+5) and colregs (+3); foil better on course deviation (−2) and speed (−1)
    plus, minus, d = minimal_sufficient({"collision": 5.0, "colregs": 3.0, "course_deviation": -2.0,
                                         "speed_deviation": -1.0})
    assert d == 3.0
    assert plus == ("collision",)
    # v = ΣMSX+ minus its smallest element = 0, so the largest disadvantage alone exceeds it
    assert minus == ("course_deviation",)
    plus, minus, d = minimal_sufficient({"collision": 2.0, "colregs": 1.5, "transition": 1.0,
                                         "course_deviation": -3.0, "speed_change": -0.25})
    assert d == 3.25
    assert plus == ("collision", "colregs")          # 2 + 1.5 = 3.5 > 3.25, and no single term suffices
    assert minus == ("course_deviation",)            # 3 > v = 3.5 − 1.5 = 2


@SETTINGS
@given(st.lists(target, min_size=1, max_size=2), params_st)
def test_text_states_the_measure_the_json_states(targets, params):
    p = plan(observation(targets), PlannerMemory(), params)
    foils = [("nominal", NOMINAL), ("alternative", FoilSpec("characteristic", "port-turn"))]
    e = explanation_dict(explain_plan(p, foils))
    for foil in e["foils"]:
        name = foil["explaining_cost"]
        if name is None or not foil["explaining_cost_significant"]:
            continue
        m = next(t for t in foil["terms"] if t["name"] == name)["measure"]
        if name == "collision":
            assert voc.distance(m["fact_m"]) in foil["text"] and voc.distance(m["foil_m"]) in foil["text"]
            assert m["target"] in foil["text"]
        elif name == "colregs":
            assert f"Rule {m['foil_clause']}" in foil["text"]
        elif name == "course_deviation":  # each offset from the autopilot's course, a zero one as following it
            assert f"the autopilot's course {voc.course(math.radians(m['autopilot_course_deg']))}:" in foil["text"]
            for who, value in (("fact", m["fact_deg"]), ("foil", m["foil_deg"])):
                offset = math.radians(value)
                side = "starboard" if offset > 0 else "port"
                said = (f"{voc.angle(offset)} to {side} of it" if voc.angle_deg(offset)
                        else ("following it" if who == "fact" else "follows it"))
                assert said in foil["text"], (who, value)
        elif name == "speed_deviation":
            assert voc.speed(m["ref_mps"] + m["fact_mps"]) in foil["text"]
