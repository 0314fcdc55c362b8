"""The closed loop: scenario → world → (plan every period → advance) → run record.

The same :func:`simulate` serves a whole run and the explanation engine's ahead-of-time fork, so a
fork from any time gives exactly what running on would.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from colav_explain.planner.params import SbmpcParams
from colav_explain.planner.sbmpc import NOMINAL_MEMORY, PlannerMemory, PlanResult, memory_at_rest, plan
from colav_explain.run_setup import build_params
from colav_explain.scenario.model import Scenario
from colav_explain.sim.state import readonly
from colav_explain.sim.world import Steps, World, advance, initial_world, observe

Array = NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class LoopState:
    """A point of the closed loop that can be forked: the world, the planner memory, the offsets in force."""

    world: World
    memory: PlannerMemory
    course_offset_rad: float
    speed_factor: float


@dataclass(frozen=True, slots=True, eq=False)
class RunRecord:
    """A whole closed-loop run: time series of every ship and every plan."""

    scenario: Scenario
    params: SbmpcParams
    times_s: Array
    own_north_m: Array
    own_east_m: Array
    own_course_rad: Array
    own_speed_mps: Array
    target_ids: tuple[str, ...]
    targets_north_m: Array
    """(n_targets, n_times)."""
    targets_east_m: Array
    targets_course_rad: Array
    targets_speed_mps: Array
    plans: tuple[PlanResult, ...]
    states: tuple[LoopState, ...]
    """The loop state just before each plan (what a fork at that plan starts from)."""
    end: LoopState
    """The loop state at the end of the run."""

    def plan_index_at(self, time_s: float) -> int:
        """Index of the last plan at or before ``time_s``."""
        times = np.array([p.time_s for p in self.plans])
        return max(int(np.searchsorted(times, time_s + 1e-9, side="right")) - 1, 0)


def initial_state(scenario: Scenario) -> LoopState:
    """The loop state at t = 0: nothing planned yet, following the autopilot."""
    return LoopState(initial_world(scenario), NOMINAL_MEMORY, 0.0, 1.0)


def simulate(state: LoopState, params: SbmpcParams, dt_s: float, until_s: float,
             stop: Callable[[LoopState, PlanResult], bool] | None = None,
             on_steps: Callable[[Steps], None] | None = None,
             on_plan: Callable[[LoopState, PlanResult], None] | None = None,
             skip_inactive: bool = False,
             override: Callable[[float], tuple[float, float] | None] | None = None) -> tuple[LoopState,
                                                                                              PlanResult | None]:
    """Run the closed loop from ``state`` until ``until_s`` or until ``stop(state before, plan)`` is true.

    A plan is made whenever the time is a multiple of the planner period. With ``skip_inactive`` a
    plan whose planner is inactive while the autopilot is already followed is not built: its outcome
    is known (the nominal candidate, nothing changes, and the memory ``sbmpc.memory_at_rest``), so the run is
    the same as without it. ``override(time_s)``, when it
    returns ``(course_offset_rad, speed_factor)``, replaces the planner at that plan time (a
    counterfactual order, e.g. the same maneuver some seconds later); the memory then carries those
    offsets. ``on_steps`` receives the loop's worlds as :class:`~colav_explain.sim.world.Steps`, each world once,
    in order, from one plan time to the step before the next. Returns the state reached and the plan that
    stopped the loop (None if none did).
    """
    steps_per_plan = round(params.period_s / dt_s)
    world, memory = state.world, state.memory
    offset, factor = state.course_offset_rad, state.speed_factor
    k = round(world.time_s / dt_s)
    limit_s = until_s + 1e-9
    if world.time_s > limit_s:
        return LoopState(world, memory, offset, factor), None
    while True:
        forced = override(world.time_s) if override is not None and k % steps_per_plan == 0 else None
        if forced is not None:
            changed = forced != (offset, factor)
            offset, factor = forced
            memory = replace(memory, course_offset_rad=offset, speed_factor=factor,
                             changed_at_s=world.time_s if changed else memory.changed_at_s)
        elif (k % steps_per_plan == 0 and skip_inactive
              and (rest := memory_at_rest(observe(world), params, memory)) is not None):
            memory = rest
        elif k % steps_per_plan == 0:
            before = LoopState(world, memory, offset, factor)
            result = plan(observe(world), memory, params)
            if on_plan is not None:
                on_plan(before, result)
            memory = result.memory_out
            offset, factor = result.chosen_course_offset_rad, result.chosen_speed_factor
            if stop is not None and stop(before, result):
                return LoopState(world, memory, offset, factor), result
        to_plan = steps_per_plan - k % steps_per_plan
        passed, reached = advance(world, offset, factor, dt_s, to_plan, limit_s)  # up to the next plan time
        if on_steps is not None:
            on_steps(passed)
        if reached is None:  # the end came first
            world = passed.world(passed.count - 1)
            break
        world = reached
        k += to_plan
    return LoopState(world, memory, offset, factor), None


def run_scenario(scenario: Scenario, params: SbmpcParams | None = None,
                 on_steps: Callable[[Steps], None] | None = None,
                 on_plan: Callable[[LoopState, PlanResult], None] | None = None) -> RunRecord:
    """Run a scenario's closed loop over its whole duration.

    ``on_steps`` and ``on_plan`` also see the loop's worlds and plans as :func:`simulate` hands them over (for a
    digest made in the same run).
    """
    params = params if params is not None else build_params(scenario)
    parts: list[Steps] = []
    plans: list[PlanResult] = []
    states: list[LoopState] = []

    def keep_steps(steps: Steps) -> None:
        parts.append(steps)
        if on_steps is not None:
            on_steps(steps)

    def keep_plan(before: LoopState, result: PlanResult) -> None:
        states.append(before)
        plans.append(result)
        if on_plan is not None:
            on_plan(before, result)

    end, _ = simulate(initial_state(scenario), params, scenario.time_step_s, scenario.duration_s,
                      on_steps=keep_steps, on_plan=keep_plan)
    steps = Steps.join(parts)
    n_t = len(scenario.targets)

    def stack(values: Array) -> Array:
        return readonly(values.T.reshape(n_t, steps.count))

    return RunRecord(
        scenario=scenario, params=params, times_s=readonly(steps.times_s), own_north_m=readonly(steps.own_north_m),
        own_east_m=readonly(steps.own_east_m), own_course_rad=readonly(steps.own_course_rad),
        own_speed_mps=readonly(steps.own_speed_mps), target_ids=tuple(t.id for t in scenario.targets),
        targets_north_m=stack(steps.targets_north_m), targets_east_m=stack(steps.targets_east_m),
        targets_course_rad=stack(steps.targets_course_rad), targets_speed_mps=stack(steps.targets_speed_mps),
        plans=tuple(plans), states=tuple(states), end=end)
