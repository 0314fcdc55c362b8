"""The loop that skips inactive plans (``simulate(skip_inactive=True)``: the batch, the explanation's look-ahead)
runs exactly as the one that makes every plan (``colav-explain run``, the page).

gen-multi-ferry-s2027-001 was the case that parted them: the skipped plans reset the memory to nominal and forgot
two crossers passed after being in play, so at 915 s the skipping loop assessed them again and turned 60° to port
where the full loop stayed on its route (the own tracks 689 m apart by the end). Since a vessel overtaken far ahead
costs no "switching sides" (docs/planner.md change 19) that run stays active to its end and skips no plan; the first
case is now gen-multi-ferry-s7-009, whose 51 skipped plans carry targets passed after being in play.
"""

from __future__ import annotations

import numpy as np
import pytest

from colav_explain.pipeline import initial_state, run_scenario, simulate
from colav_explain.planner.sbmpc import memory_at_rest
from colav_explain.run_setup import build_params
from colav_explain.scenario.generate import encounter_document
from colav_explain.scenario.io import parse_scenario
from colav_explain.scenario.model import Scenario
from colav_explain.sim.world import Steps

CASES = [("multi", 7, 9, "ferry"), ("multi", 7, 3, "telemetron"), ("head-on", 2027, 2, "telemetron"),
         ("crossing-stand-on", 2027, 4, "ferry"), ("overtaken", 2027, 5, "telemetron")]


def scenario(kind: str, seed: int, index: int, vessel: str) -> Scenario:
    doc = encounter_document(kind, seed, index, vessel)
    return parse_scenario(doc, f"{doc['id']}.yaml")


@pytest.mark.parametrize("case", CASES, ids=lambda c: f"{c[0]}-{c[3]}-s{c[1]}-{c[2]:03d}")
def test_skipping_inactive_plans_changes_nothing(case: tuple[str, int, int, str]) -> None:
    sc = scenario(*case)
    params = build_params(sc)
    runs = []
    for skip in (False, True):
        steps: list[Steps] = []
        plans: dict[float, tuple[float, float]] = {}
        end, _ = simulate(initial_state(sc), params, sc.time_step_s, sc.duration_s, on_steps=steps.append,
                          on_plan=lambda _, p, plans=plans: plans.update(
                              {p.time_s: (p.chosen_course_offset_rad, p.chosen_speed_factor)}),
                          skip_inactive=skip)
        runs.append((Steps.join(steps), plans, end))
    (full, full_plans, full_end), (skipped, skipped_plans, skipped_end) = runs
    for name in ("times_s", "own_north_m", "own_east_m", "own_course_rad", "own_speed_mps"):
        np.testing.assert_array_equal(getattr(skipped, name), getattr(full, name), err_msg=name)
    assert skipped_end.memory == full_end.memory
    assert set(skipped_plans) < set(full_plans)  # some plans were skipped, and every plan made is the full one's
    assert all(full_plans[t] == chosen for t, chosen in skipped_plans.items())
    assert all(full_plans[t] == (0.0, 1.0) for t in set(full_plans) - set(skipped_plans))


def test_the_memory_at_rest_is_the_memory_an_inactive_plan_carries_out() -> None:
    run = run_scenario(scenario(*CASES[0]))
    rested = 0
    for before, p in zip(run.states, run.plans, strict=True):
        rest = memory_at_rest(p.observation, run.params, before.memory)
        if p.active or (before.memory.course_offset_rad, before.memory.speed_factor) != (0.0, 1.0):
            assert rest is None  # a superset test: an active plan, or a return to the route, is always made
        elif rest is not None:
            rested += 1
            assert (p.chosen_course_offset_rad, p.chosen_speed_factor) == (0.0, 1.0)
            assert rest == p.memory_out
    assert rested > 10
    assert any(r.memory_out.passed for r in run.plans if not r.active)  # the case that matters: passed ones kept
