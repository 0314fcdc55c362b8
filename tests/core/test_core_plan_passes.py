"""``plan()`` measures the targets not assessed first and the rest only as needed, with the result of full passes.

Its one compiled step (``sbmpc._plan_kernel``) measures the columns of the targets not assessed first, each stopping at
its first hazard, then either rolls out again and measures every column, or measures the assessed targets' columns of
the first rollout. The truth is the planner as it was before: after each rollout every candidate × target is measured
(the CPA kernel and the rules called directly), the targets that hold the maneuver are found from those full measures
(the rule of ``_decide_kernel`` step 1 written here in numpy), the rollout and the full measures run again when some
of them are not assessed, and the decision is made on the last measures. ``plan()`` must give the same result bit for
bit. The kernels are called with the array types the compiled step hands them (``sim.state.inner_array`` for those
it computes), so that each stays one version.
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
from colav_explain.sim.state import Observation, inner_array, kernel_array


def full_measures(pred: OwnPrediction, observation: Observation, values, codes, flags, offsets, maneuvering,
                  params: SbmpcParams):
    """Every candidate × target: the CPA kernel over all targets, then the rules over all of them."""
    own, tg = observation.own, observation.targets
    n = tg.count
    everyone = np.ones(n, dtype=bool)
    tn, te = predict_targets(kernel_array(tg.north_m), kernel_array(tg.east_m), inner_array(values[sbmpc.VN]),
                             inner_array(values[sbmpc.VE]), pred.time_s)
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
    limits, weights, _, _ = sbmpc._packed(params)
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
    decision = sbmpc._decide_kernel(got, side, ahead, rules, inner_array(codes, np.int64), inner_array(values),
                                    inner_array(flags, np.bool_), offsets, factors, maneuvering, keep,
                                    float(memory.course_offset_rad), float(memory.speed_factor),
                                    sbmpc._recent_change(observation, memory, params), memory.release_due, weights)
    return again, pred, measured, decision


def check(observation: Observation, memory: sbmpc.PlannerMemory, params: SbmpcParams) -> bool:
    """``plan()`` against :func:`two_full_passes`, bit for bit; returns ``again``."""
    again, pred, (got, side, ahead, _), decision = two_full_passes(observation, memory, params)
    chosen, _, out, _, judged, judged_rules, terms, _ = decision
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
    return again


def test_hazard_only_targets_roll_out_again_and_are_measured_in_full():
    # the bench's ten targets: seven assessed, three not assessed whose hazards hold the maneuver too
    observation = bench_observation(10)
    assert check(observation, sbmpc.NOMINAL_MEMORY, SbmpcParams())
    result = sbmpc.plan(observation, sbmpc.NOMINAL_MEMORY, SbmpcParams())
    assert int(np.count_nonzero(~result.assessed)) == 3 and result.prediction.answered.all()


@pytest.mark.parametrize("n_targets", [1, 4])
def test_every_target_assessed_plans_as_one_full_pass(n_targets):
    assert not check(bench_observation(n_targets), sbmpc.NOMINAL_MEMORY, SbmpcParams())


@settings(max_examples=8, deadline=None)
@given(kind=st.sampled_from(KINDS), vessel=st.sampled_from(["telemetron", "ferry"]), seed=st.integers(0, 10_000))
def test_generated_runs_plan_as_with_two_full_measures(kind, vessel, seed):
    scenario = parse_scenario(generate(kind, 1, seed, vessel)[0], "<generated>")
    run = run_scenario(scenario)
    for state, result in zip(run.states, run.plans, strict=True):
        check(result.observation, state.memory, run.params)


def test_generated_runs_meet_every_case():
    # over fixed generated encounters: plans with every target assessed, with targets not assessed and no second
    # rollout, and with hazard-only targets that make the rollout run again
    seen = set()
    for vessel in ("telemetron", "ferry"):
        for doc in generate("multi", 3, 9, vessel):
            run = run_scenario(parse_scenario(doc, "<generated>"))
            for state, result in zip(run.states, run.plans, strict=True):
                again = check(result.observation, state.memory, run.params)
                seen.add("all assessed" if result.assessed.all() else "again" if again else "once")
    assert seen == {"all assessed", "once", "again"}
