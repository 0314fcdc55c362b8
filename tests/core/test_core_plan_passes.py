"""``plan()`` measures each target's columns once: the targets not assessed first, the rest only as needed.

The truth is the planner as it was before: after each rollout every candidate × target is measured (the CPA kernel
and the rules called directly), the targets that hold the maneuver are found from those full measures (the rule of
``_decide_kernel`` step 1 written here in numpy), the rollout and the full measures run again when some of them are
not assessed, and the decision is made on the last measures. ``plan()`` must give the same result bit for bit.
"""

from __future__ import annotations

import numpy as np
import pytest
from cpa_call import cpa_kernel
from hypothesis import given, settings
from hypothesis import strategies as st

from colav_explain.bench import bench_observation
from colav_explain.pipeline import run_scenario
from colav_explain.planner import cost as costs
from colav_explain.planner import sbmpc
from colav_explain.planner.cpa import (
    ASPECT_RAD,
    CPA_M,
    HAZARD,
    TAIL_HAZARD,
    TAIL_TIME_S,
    TCPA_S,
)
from colav_explain.planner.params import SbmpcParams
from colav_explain.planner.prediction import OwnPrediction, predict_own, predict_targets
from colav_explain.scenario.generate import KINDS, generate
from colav_explain.scenario.io import parse_scenario
from colav_explain.sim.state import Observation


def full_measures(pred: OwnPrediction, observation: Observation, values, codes, flags, offsets, maneuvering,
                  params: SbmpcParams):
    """Every candidate × target: the CPA kernel over all targets, then the rules over all of them."""
    own, tg = observation.own, observation.targets
    n = tg.count
    everyone = np.ones(n, dtype=bool)
    tn, te = predict_targets(tg.north_m, tg.east_m, values[sbmpc.VN], values[sbmpc.VE], pred.time_s)
    got, side, ahead = cpa_kernel(pred.nodes, pred.basis, pred.first_sample, pred.step_s, pred.time_s, tn, te,
                                  values[sbmpc.VN], values[sbmpc.VE], tg.course_rad, own.course_rad,
                                  values[sbmpc.SAFE], everyone, params.k_coll, params.p_exponent, params.q_exponent,
                                  own.route.speed_mps, params.horizon_s)
    rules = np.empty((2, *side.shape), dtype=np.int64)
    costs._rules(got[CPA_M], side, ahead, got[ASPECT_RAD], codes[sbmpc.SITUATION], values[sbmpc.RELATIVE_BEARING],
                 values[sbmpc.ASPECT], flags[sbmpc.ASSESSED], codes[sbmpc.COST_STAGE], values[sbmpc.CONTACT],
                 offsets, maneuvering, params.side_deadband_rad, everyone, rules)
    return got, side, ahead, rules


def two_full_passes(observation: Observation, memory: sbmpc.PlannerMemory, params: SbmpcParams):
    """The planner's passes as before: the full measures after each rollout, then the decision on the last."""
    own, tg = observation.own, observation.targets
    limits, weights = sbmpc._packed(params)
    codes, values, flags, _, leg, _ = sbmpc._assess(observation, sbmpc._memory_rows(memory, tg.ids), limits)
    offsets, factors, _, keep, maneuvering = sbmpc._candidates(params.course_offsets_rad, params.speed_factors,
                                                               memory.course_offset_rad, memory.speed_factor)
    assessed, held = flags[sbmpc.ASSESSED], flags[sbmpc.HELD_IN_PLAY]

    def rollout(answered, earlier=None):
        return predict_own(own.north_m, own.east_m, own.course_rad, own.speed_mps, leg, own.route, own.model,
                           offsets, factors, tg.north_m, tg.east_m, values[sbmpc.VN], values[sbmpc.VE],
                           values[sbmpc.SAFE], params, answered, earlier)

    pred = rollout(assessed)
    measured = full_measures(pred, observation, values, codes, flags, offsets, maneuvering, params)
    # step 1 as it was: the targets in play hold the maneuver, the tails once one is
    hazards = held | (measured[0][HAZARD] > 0.0).any(axis=0)
    if (assessed | hazards).any():
        hazards = hazards | (measured[0][TAIL_HAZARD] > 0.0).any(axis=0)
    again = bool((hazards & ~assessed).any())
    if again:
        pred = rollout(assessed | hazards, pred)
        measured = full_measures(pred, observation, values, codes, flags, offsets, maneuvering, params)
    got, side, ahead, rules = measured
    decision = sbmpc._decide_kernel(got, side, ahead, rules, codes, values, flags, offsets, factors, maneuvering, keep,
                                    float(memory.course_offset_rad), float(memory.speed_factor),
                                    sbmpc._recent_change(observation, memory, params), weights)
    return again, pred, measured, decision


class Spy:
    """Records which columns ``cost.measure`` fills, for which prediction."""

    def __init__(self, monkeypatch: pytest.MonkeyPatch) -> None:
        self.calls: list[tuple[OwnPrediction, np.ndarray]] = []
        real = costs.measure

        def spy(blocks, columns, pred, *rest):
            self.calls.append((pred, np.array(columns, dtype=bool)))
            return real(blocks, columns, pred, *rest)

        monkeypatch.setattr(costs, "measure", spy)


def check(observation: Observation, memory: sbmpc.PlannerMemory, params: SbmpcParams, spy: Spy) -> bool:
    """``plan()`` against :func:`two_full_passes`, and each column measured once; returns ``again``."""
    again, pred, (got, side, ahead, _), decision = two_full_passes(observation, memory, params)
    chosen, _, out, _, judged, judged_rules, terms = decision
    spy.calls.clear()
    result = sbmpc.plan(observation, memory, params)
    np.testing.assert_array_equal(result.prediction.nodes, pred.nodes)
    np.testing.assert_array_equal(result.prediction.return_time_s, pred.return_time_s)
    np.testing.assert_array_equal(result.prediction.answered, pred.answered)
    m = result.measures
    for name, truth in (("cpa_m", got[CPA_M]), ("tcpa_s", got[TCPA_S]), ("aspect_at_cpa_rad", got[ASPECT_RAD]),
                        ("tail_hazard", got[TAIL_HAZARD]), ("tail_hazard_time_s", got[TAIL_TIME_S]),
                        ("side_at_cpa", side), ("crosses_ahead", ahead), ("hazard", judged[0]),
                        ("hazard_time_s", judged[1]), ("violation", judged_rules[0]),
                        ("transition", judged_rules[1])):
        np.testing.assert_array_equal(getattr(m, name), truth, err_msg=name)
    np.testing.assert_array_equal(result.total_cost, terms[7])
    np.testing.assert_array_equal(result.hazard_only, out[sbmpc.HAZARD_ONLY])
    assert result.chosen_index == chosen
    # the passes: the columns of the targets not assessed first, then every column of a second rollout, or the
    # assessed targets' columns of the first; one call when every target is assessed
    assessed, n = result.assessed, observation.targets.count
    calls = [(p is result.prediction, columns.tolist()) for p, columns in spy.calls]
    if n == 0:
        assert calls == []
    elif assessed.all():
        assert calls == [(True, [True] * n)]
    elif again:
        assert calls == [(False, (~assessed).tolist()), (True, [True] * n)]
    else:
        assert calls == [(True, (~assessed).tolist())] + ([(True, assessed.tolist())] if assessed.any() else [])
    return again


def test_hazard_only_targets_roll_out_again_and_are_measured_in_full_once(monkeypatch):
    # the bench's ten targets: seven assessed, three hazard-only that hold the maneuver too
    spy = Spy(monkeypatch)
    observation = bench_observation(10)
    assert check(observation, sbmpc.NOMINAL_MEMORY, SbmpcParams(), spy)
    assert len(spy.calls) == 2 and spy.calls[0][1].sum() == 3


@pytest.mark.parametrize("n_targets", [1, 4])
def test_every_target_assessed_measures_once(monkeypatch, n_targets):
    spy = Spy(monkeypatch)
    assert not check(bench_observation(n_targets), sbmpc.NOMINAL_MEMORY, SbmpcParams(), spy)


@settings(max_examples=8, deadline=None)
@given(kind=st.sampled_from(KINDS), vessel=st.sampled_from(["telemetron", "ferry"]), seed=st.integers(0, 10_000))
def test_generated_runs_plan_as_with_two_full_measures(kind, vessel, seed):
    scenario = parse_scenario(generate(kind, 1, seed, vessel)[0], "<generated>")
    run = run_scenario(scenario)
    with pytest.MonkeyPatch.context() as monkeypatch:
        spy = Spy(monkeypatch)
        for state, result in zip(run.states, run.plans, strict=True):
            check(result.observation, state.memory, run.params, spy)


def test_generated_runs_meet_every_case(monkeypatch):
    # over fixed generated encounters: plans with every target assessed, with targets not assessed and no second
    # rollout, and with hazard-only targets that make the rollout run again
    spy = Spy(monkeypatch)
    seen = set()
    for vessel in ("telemetron", "ferry"):
        for doc in generate("multi", 3, 9, vessel):
            run = run_scenario(parse_scenario(doc, "<generated>"))
            for state, result in zip(run.states, run.plans, strict=True):
                again = check(result.observation, state.memory, run.params, spy)
                seen.add("all assessed" if result.assessed.all() else "again" if again else "once")
    assert seen == {"all assessed", "once", "again"}
