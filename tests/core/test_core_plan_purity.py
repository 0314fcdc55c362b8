"""plan() is a pure function: same inputs give the same result, inputs are untouched, memory goes out explicitly."""

from __future__ import annotations

import copy
import dataclasses
import math

import numpy as np
import pytest

from colav_explain.planner.cost import COST_NAMES
from colav_explain.planner.params import SbmpcParams
from colav_explain.planner.sbmpc import NOMINAL_MEMORY, PlannerMemory, plan
from colav_explain.sim.state import Observation, TargetStates

PARAMS = SbmpcParams()


def encounter_observation(observation_of):
    # a head-on and a give-way crosser at once, both relevant
    return observation_of((0.0, 0.0, 0.0, 8.0), [("TS1", 900.0, 25.0, 180.0, 8.0), ("TS2", 600.0, 600.0, 270.0, 7.0)])


def assert_same_plan(a, b):
    assert a.chosen_index == b.chosen_index and a.nominal_index == b.nominal_index and a.active == b.active
    assert a.memory_in == b.memory_in and a.memory_out == b.memory_out
    for name in COST_NAMES:
        assert np.array_equal(a.costs[name], b.costs[name]), name
    assert np.array_equal(a.total_cost, b.total_cost)
    assert np.array_equal(a.course_offsets_rad, b.course_offsets_rad)
    assert np.array_equal(a.speed_factors, b.speed_factors)
    assert np.array_equal(a.assessed, b.assessed)
    for f in dataclasses.fields(a.measures):
        assert np.array_equal(getattr(a.measures, f.name), getattr(b.measures, f.name), equal_nan=True), f.name
    for f in dataclasses.fields(a.prediction):
        assert np.array_equal(getattr(a.prediction, f.name), getattr(b.prediction, f.name)), f.name
    for f in dataclasses.fields(a.encounter):
        assert np.array_equal(getattr(a.encounter, f.name), getattr(b.encounter, f.name)), f.name
    assert np.array_equal(a.targets_north_m, b.targets_north_m)
    assert np.array_equal(a.targets_east_m, b.targets_east_m)


@pytest.mark.parametrize("memory", [NOMINAL_MEMORY, PlannerMemory(math.radians(45.0), 0.5)])
def test_same_inputs_same_result(observation_of, memory):
    obs = encounter_observation(observation_of)
    a = plan(obs, memory, PARAMS)
    # an unrelated plan in between must not leave any state behind
    plan(observation_of((0.0, 0.0, 90.0, 5.0), [("X", 100.0, 500.0, 0.0, 3.0)]), PlannerMemory(-0.5, 0.0), PARAMS)
    b = plan(obs, memory, PARAMS)
    assert_same_plan(a, b)
    assert a.active


def test_params_are_not_written(observation_of):
    params = SbmpcParams().replace({"kappa": 4.0, "d_safe_m": 120.0})
    snapshot = copy.deepcopy(params.to_dict())
    result = plan(encounter_observation(observation_of), PlannerMemory(math.radians(15.0), 1.0), params)
    assert params.to_dict() == snapshot
    assert result.params == params
    with pytest.raises(dataclasses.FrozenInstanceError):
        params.kappa = 1.0  # type: ignore[misc]
    assert (SbmpcParams().kappa, SbmpcParams().d_safe_m) != (4.0, 120.0)  # the defaults are untouched too


def test_input_arrays_are_not_modified(observation_of):
    obs = encounter_observation(observation_of)
    tg = obs.targets
    # writable copies handed straight to the dataclass (bypassing ``build``'s read-only copies)
    arrays = {f.name: np.array(getattr(tg, f.name), dtype=float) for f in dataclasses.fields(tg) if f.name != "ids"}
    for a in arrays.values():
        a.flags.writeable = True
    writable = TargetStates(tg.ids, **arrays)
    before = {k: v.copy() for k, v in arrays.items()}
    own_before = (obs.own.north_m, obs.own.east_m, obs.own.course_rad, obs.own.speed_mps, obs.own.leg_index)
    route = obs.own.route
    route_before = [a.copy() for a in (route.start_north_m, route.start_east_m, route.angle_rad, route.length_m)]
    result = plan(Observation(obs.time_s, obs.own, writable), NOMINAL_MEMORY, PARAMS)
    for k, v in arrays.items():
        np.testing.assert_array_equal(v, before[k], err_msg=k)
    assert (obs.own.north_m, obs.own.east_m, obs.own.course_rad, obs.own.speed_mps, obs.own.leg_index) == own_before
    for a, b in zip((route.start_north_m, route.start_east_m, route.angle_rad, route.length_m), route_before,
                    strict=True):
        np.testing.assert_array_equal(a, b)
    # and the result equals the plan on the original (read-only) observation
    assert_same_plan(result, plan(obs, NOMINAL_MEMORY, PARAMS))
    # result arrays are read-only, so nobody downstream can change a recorded plan
    for name in COST_NAMES:
        assert not result.costs[name].flags.writeable
    assert not result.total_cost.flags.writeable


@pytest.mark.parametrize("memory", [NOMINAL_MEMORY, PlannerMemory(math.radians(30.0), 0.5),
                                    PlannerMemory(math.radians(-60.0), 0.0)])
def test_memory_out_is_the_chosen_offsets(observation_of, memory):
    p = plan(encounter_observation(observation_of), memory, PARAMS)
    assert p.memory_in == memory
    assert p.memory_out.course_offset_rad == float(p.course_offsets_rad[p.chosen_index])
    assert p.memory_out.speed_factor == float(p.speed_factors[p.chosen_index])


INACTIVE = {
    "no targets": [],
    "target beyond d_init": [("FAR", 5000.0, 30.0, 180.0, 8.0)],
    "target passed, opening astern": [("PASSED", -800.0, 40.0, 180.0, 8.0)],
    "stationary and far": [("BUOY", 4000.0, 0.0, 0.0, 0.0)],
}


@pytest.mark.parametrize("targets", list(INACTIVE.values()), ids=list(INACTIVE))
@pytest.mark.parametrize("memory", [NOMINAL_MEMORY, PlannerMemory(math.radians(45.0), 0.5)], ids=["nominal", "stale"])
def test_inactive_plan_chooses_nominal_with_zero_hazard(observation_of, targets, memory):
    p = plan(observation_of((0.0, 0.0, 0.0, 8.0), targets), memory, PARAMS)
    assert not p.active
    assert not p.assessed.any()
    assert p.chosen_index == p.nominal_index
    assert p.chosen_course_offset_rad == 0.0 and p.chosen_speed_factor == 1.0
    for name in ("collision", "colregs", "transition"):
        assert np.all(p.costs[name] == 0.0), name
    assert p.memory_in == NOMINAL_MEMORY  # the stale memory is reset
    assert (p.memory_out.course_offset_rad, p.memory_out.speed_factor) == (0.0, 1.0)
    assert p.total_cost[p.nominal_index] == 0.0
    assert np.count_nonzero(p.total_cost == 0.0) == 1


def test_target_within_d_init_and_closing_activates(observation_of):
    d = PARAMS.d_init_m
    near = plan(observation_of((0.0, 0.0, 0.0, 8.0), [("TS1", d - 50.0, 30.0, 180.0, 8.0)]), NOMINAL_MEMORY, PARAMS)
    far = plan(observation_of((0.0, 0.0, 0.0, 8.0), [("TS1", d + 50.0, 30.0, 180.0, 8.0)]), NOMINAL_MEMORY, PARAMS)
    assert near.active and near.assessed.tolist() == [True]
    assert not far.active
