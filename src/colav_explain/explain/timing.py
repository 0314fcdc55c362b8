"""'Why now?': the same maneuver ordered some seconds earlier or later, simulated with the real closed loop.

From the run's loop state, the closed loop is forked twice: as the CAS decided (on time) and with the
decision's orders shifted — earlier: the maneuver is ordered ``shift`` seconds before the decision point and
held until it; later: the orders in force are kept ``shift`` seconds longer and the maneuver is ordered
then. After that the planner runs on as usual. The outcome is the closest approach to each target until the
planner's horizon after the later of the two orders (at most to the run's end), so that both have passed what
the decision answers; on time, it is read from the run itself.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from colav_explain.errors import Problem, RequestError
from colav_explain.explain.ahead import DecisionPoint, first_plan_index
from colav_explain.pipeline import RunRecord, simulate
from colav_explain.sim.world import Steps

DEFAULT_SHIFT_S = 10.0
"""How much earlier or later 'why not earlier/later?' shifts the maneuver unless a time is asked."""


@dataclass(frozen=True, slots=True)
class TimingOutcome:
    """The closest approach to one target, on time and shifted."""

    target_id: str
    on_time_m: float
    shifted_m: float
    safety_distance_m: float


@dataclass(frozen=True, slots=True)
class Timing:
    """The decision's maneuver shifted in time, against the decision on time."""

    shift_s: float
    """Positive: later; negative: earlier."""
    order_time_s: float
    """When the shifted maneuver is ordered."""
    outcomes: tuple[TimingOutcome, ...]


Order = Callable[[float], tuple[float, float] | None]


def _closest(run: RunRecord, start_index: int, until_s: float, override: Order | None) -> dict[str, float]:
    best: dict[str, float] = {}

    def keep(steps: Steps) -> None:
        d = np.hypot(steps.targets_north_m - steps.own_north_m[:, None],
                     steps.targets_east_m - steps.own_east_m[:, None])
        for tid, value in zip(steps.first.targets.ids, d.min(axis=0, initial=math.inf).tolist(), strict=True):
            best[tid] = min(best.get(tid, math.inf), value)

    simulate(run.states[start_index], run.params, run.scenario.time_step_s, until_s, on_steps=keep,
             skip_inactive=True, override=override)
    return best


def _recorded_closest(run: RunRecord, from_s: float, until_s: float) -> dict[str, float]:
    span = (run.times_s >= from_s - 1e-9) & (run.times_s <= until_s + 1e-9)
    d = np.hypot(run.targets_north_m[:, span] - run.own_north_m[span],
                 run.targets_east_m[:, span] - run.own_east_m[span])
    return {tid: float(d[i].min()) for i, tid in enumerate(run.target_ids)}


def shifted(run: RunRecord, point: DecisionPoint, shift_s: float) -> Timing:
    """The decision's maneuver ``shift_s`` later (negative: earlier), simulated (see module docstring)."""
    period = run.params.period_s
    if not point.triggered:
        raise RequestError(Problem("<question>", "", "the CAS plans no change within the look-ahead, so there is no "
                                                     "timing to compare; ask \"why not turn to starboard?\" instead"))
    steps = round(shift_s / period)
    if steps == 0:
        raise RequestError(Problem("<question>", "", f"expected a shift of at least one planner period "
                                                     f"({period:g} s), got {shift_s:g} s"))
    t_dec, shift = point.time_s, steps * period
    order_at = t_dec + shift
    if order_at < 0.0:
        raise RequestError(Problem("<question>", "", f"the run starts at 0 s: the maneuver cannot be ordered "
                                                     f"{-shift:g} s before the decision at {t_dec:g} s"))
    fact = (point.plan.chosen_course_offset_rad, point.plan.chosen_speed_factor)
    before = (point.in_force_course_offset_rad, point.in_force_speed_factor)
    start_time = min(t_dec, order_at)
    start = first_plan_index(run, start_time)
    if abs(run.plans[start].time_s - start_time) > 1e-6:
        raise RequestError(Problem("<question>", "", f"no plan of the run at {start_time:g} s to fork from"))

    def order(time_s: float) -> tuple[float, float] | None:
        if shift > 0:
            return before if time_s < order_at - 1e-9 else fact if time_s < order_at + 1e-9 else None
        return fact if time_s <= t_dec + 1e-9 else None

    until = min(max(t_dec, order_at) + run.params.horizon_s, float(run.times_s[-1]))
    on_time = _recorded_closest(run, start_time, until)  # the run is the closed loop on time
    late = _closest(run, start, until, order)
    safe = dict(zip(point.plan.observation.targets.ids, point.plan.safe_distance_m.tolist(), strict=True))
    outcomes = tuple(TimingOutcome(tid, on_time[tid], late[tid], safe[tid]) for tid in run.target_ids)
    return Timing(float(shift), float(order_at), outcomes)

