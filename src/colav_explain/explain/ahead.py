"""Ahead-of-time simulation with the event trigger (paper §3.3).

From a time t0 of a run, the loop state is forked (it is immutable, so the run is untouched) and the
closed loop runs on: the own ship under the chosen behaviour and the targets in straight lines, SB-MPC
re-run every planner period, until the event trigger fires (the first plan whose chosen candidate adds
an offset to the autopilot references) or the time limit is reached.
"""

from __future__ import annotations

from dataclasses import dataclass

from colav_explain.errors import Problem, RequestError
from colav_explain.pipeline import RunRecord, simulate
from colav_explain.planner.sbmpc import PlanResult
from colav_explain.scenario.limits import MAX_LOOK_AHEAD_S

DEFAULT_LIMIT_S = 120.0
"""How far ahead the search looks by default (the predicted states are less reliable beyond)."""


@dataclass(frozen=True, slots=True)
class DecisionPoint:
    """The plan an explanation is about."""

    requested_at_s: float
    plan: PlanResult
    """The triggering plan, or the plan in force at t0 when nothing triggers within the limit."""
    triggered: bool

    @property
    def time_s(self) -> float:
        """Time of the decision point."""
        return self.plan.time_s

    @property
    def lead_time_s(self) -> float:
        """How long before the decision point the explanation is given."""
        return self.plan.time_s - self.requested_at_s


def check_time(run: RunRecord, at_time_s: float) -> None:
    """Raise a RequestError unless ``at_time_s`` lies within the run."""
    end = float(run.times_s[-1])
    if not (0.0 <= at_time_s <= end):
        raise RequestError(Problem("<request>", "at_time_s", f"time {at_time_s:g} s is outside the run; expected "
                                                             f"0 to {end:g} s"))


def look_ahead(run: RunRecord, at_time_s: float = 0.0, limit_s: float = DEFAULT_LIMIT_S) -> DecisionPoint:
    """Fork the run at ``at_time_s`` and find the next decision point within ``limit_s``."""
    check_time(run, at_time_s)
    if not 0 < limit_s <= MAX_LOOK_AHEAD_S:
        raise RequestError(Problem("<request>", "limit_s", f"expected a time limit in (0, {MAX_LOOK_AHEAD_S:g}] s, "
                                                           f"got {limit_s!r}"))
    index = run.plan_index_at(at_time_s)
    start = run.states[index]
    _, found = simulate(start, run.params, run.scenario.time_step_s, start.world.time_s + limit_s,
                        stop=lambda result: result.maneuvers, skip_inactive=True)
    if found is not None:
        return DecisionPoint(at_time_s, found, True)
    return DecisionPoint(at_time_s, run.plans[index], False)  # the plan in force at t0, as the run made it
