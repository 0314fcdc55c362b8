"""Ahead-of-time simulation with the event trigger (paper §3.3), extended to every change of maneuver.

From a time t0 of a run, the loop state at the first plan at or after t0 is forked (it is immutable, so
the run is untouched) and the closed loop runs on — the own ship under the chosen behaviour, the targets
in straight lines, SB-MPC re-run every planner period — until the trigger fires or the limit is reached.

The paper's event trigger is the first plan that adds an offset to the autopilot references. A navigator
must also be told ahead of every later change, so the trigger here fires on the first plan whose chosen
candidate changes the orders in force: a course offset change of at least ``COURSE_CHANGE_RAD`` (10°),
any speed change, or the return to the route (the nominal chosen while an offset is in force). From the
autopilot, the first maneuver is such a change, so the paper's trigger is the special case.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from colav_explain.errors import Problem, RequestError
from colav_explain.pipeline import LoopState, RunRecord, simulate
from colav_explain.planner.sbmpc import PlanResult
from colav_explain.scenario.limits import MAX_LOOK_AHEAD_S

DEFAULT_LIMIT_S = 120.0
"""How far ahead the search looks by default (the predicted states are less reliable beyond)."""
COURSE_CHANGE_RAD = math.radians(10.0)
"""A change of course offset at least this large is a new decision point."""
DECISION_KINDS = ("maneuver", "change", "return", "none")
"""What a decision point is: the first maneuver from the autopilot, a change of maneuver, the return to
the route, or no change within the limit (the plan in force is explained)."""


def change_kind(in_force_offset_rad: float, in_force_factor: float, plan: PlanResult) -> str:
    """The kind of decision (``DECISION_KINDS``) the plan makes against the orders in force."""
    offset, factor = plan.chosen_course_offset_rad, plan.chosen_speed_factor
    nominal_before = in_force_offset_rad == 0.0 and in_force_factor == 1.0
    if abs(offset - in_force_offset_rad) < COURSE_CHANGE_RAD and factor == in_force_factor:
        return "none"
    if nominal_before:
        return "maneuver"
    return "return" if plan.chosen_index == plan.nominal_index else "change"


@dataclass(frozen=True, slots=True)
class DecisionPoint:
    """The plan an explanation is about."""

    requested_at_s: float
    plan: PlanResult
    """The triggering plan, or the first plan at or after t0 when nothing triggers within the limit."""
    kind: str
    """One of ``DECISION_KINDS``."""
    in_force_course_offset_rad: float
    """The course offset in force just before the plan."""
    in_force_speed_factor: float
    """The speed factor in force just before the plan."""

    @property
    def triggered(self) -> bool:
        """Whether a change was found within the limit."""
        return self.kind != "none"

    @property
    def time_s(self) -> float:
        """Time of the decision point."""
        return self.plan.time_s

    @property
    def lead_time_s(self) -> float:
        """How long before the decision point the explanation is given (never negative)."""
        return max(self.plan.time_s - self.requested_at_s, 0.0)


def check_time(run: RunRecord, at_time_s: float) -> None:
    """Raise a RequestError unless ``at_time_s`` lies within the run."""
    end = float(run.times_s[-1])
    if not (0.0 <= at_time_s <= end):
        raise RequestError(Problem("<request>", "at_time_s", f"time {at_time_s:g} s is outside the run; expected "
                                                             f"0 to {end:g} s"))


def first_plan_index(run: RunRecord, at_time_s: float) -> int:
    """Index of the first plan at or after ``at_time_s`` (the last plan if none is left)."""
    for i, p in enumerate(run.plans):
        if p.time_s >= at_time_s - 1e-9:
            return i
    return len(run.plans) - 1


def look_ahead(run: RunRecord, at_time_s: float = 0.0, limit_s: float = DEFAULT_LIMIT_S,
               fork: bool = False) -> DecisionPoint:
    """The next decision point within ``limit_s`` from the first plan at or after ``at_time_s``.

    The run record is itself the closed loop simulated ahead: a fork of it reproduces it exactly, so the
    search reads the recorded plans and forks the loop only past the run's end (or always, with ``fork``).
    """
    check_time(run, at_time_s)
    if not 0 < limit_s <= MAX_LOOK_AHEAD_S:
        raise RequestError(Problem("<request>", "limit_s", f"expected a time limit in (0, {MAX_LOOK_AHEAD_S:g}] s, "
                                                           f"got {limit_s!r}"))
    index = first_plan_index(run, at_time_s)
    until = max(run.plans[index].time_s, at_time_s) + limit_s
    found: list[tuple[LoopState, PlanResult]] = []

    def trigger(before: LoopState, result: PlanResult) -> bool:
        if change_kind(before.course_offset_rad, before.speed_factor, result) == "none":
            return False
        found.append((before, result))
        return True

    start = index
    if not fork:
        for start in range(index, len(run.plans)):
            if run.plans[start].time_s > until + 1e-9 or trigger(run.states[start], run.plans[start]):
                break
    if not found and run.plans[start].time_s <= until + 1e-9 and (fork or start == len(run.plans) - 1):
        # fork (past the run's end: from the last recorded plan, which is re-made and does not trigger)
        simulate(run.states[start], run.params, run.scenario.time_step_s, until, stop=trigger, skip_inactive=True)
    if found:
        before, plan = found[0]
        return DecisionPoint(at_time_s, plan, change_kind(before.course_offset_rad, before.speed_factor, plan),
                             before.course_offset_rad, before.speed_factor)
    start_state = run.states[index]
    return DecisionPoint(at_time_s, run.plans[index], "none", start_state.course_offset_rad,
                         start_state.speed_factor)
