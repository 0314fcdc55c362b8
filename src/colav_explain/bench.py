"""``colav-explain bench``: planner, closed-loop and explanation timings (medians over repeats).

The planner cases mirror the reference timing of colav-simulator's Python SB-MPC
(``shared/reference/sbmpc.md`` §12): own ship at the origin heading north at 7 m/s; (a) one head-on
target at (900, 0) m with velocity (−7, 0) m/s; (b) four targets. Our horizon is 600 samples
(300 s at 0.5 s), ten times the reference's 60.
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Callable
from functools import partial

from colav_explain.explain.api import explain_run
from colav_explain.pipeline import run_scenario
from colav_explain.planner.params import SbmpcParams
from colav_explain.planner.sbmpc import NOMINAL_MEMORY, plan
from colav_explain.scenario.library import load
from colav_explain.sim.guidance import RouteGeometry
from colav_explain.sim.state import Observation, OwnShipState, TargetStates
from colav_explain.sim.vessel_models import TELEMETRON

_CASE_A = [(900.0, 0.0, -7.0, 0.0)]
_CASE_B = [(900.0, 20.0, -6.0, 0.0), (500.0, 500.0, 0.0, -6.0), (300.0, -10.0, 2.0, 0.0), (600.0, -600.0, 0.0, 6.0)]


def _observation(targets: list[tuple[float, float, float, float]]) -> Observation:
    route = RouteGeometry.from_waypoints(((0.0, 0.0), (10000.0, 0.0)), 7.0, TELEMETRON.lookahead_m,
                                         TELEMETRON.acceptance_radius_m)
    own = OwnShipState(0.0, 0.0, 0.0, 7.0, 0, route, TELEMETRON)
    ts = TargetStates.build(tuple(f"TS{i + 1}" for i in range(len(targets))), [t[0] for t in targets],
                            [t[1] for t in targets], [math.atan2(t[3], t[2]) for t in targets],
                            [math.hypot(t[2], t[3]) for t in targets], [10.0] * len(targets), [3.0] * len(targets))
    return Observation(0.0, own, ts)


def _median_ms(fn: Callable[[], object], repeats: int, warmup: int = 3) -> float:
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return 1000.0 * statistics.median(times)


def run_benchmarks(repeats: int = 50) -> str:
    """Run every benchmark and return a plain-text report."""
    params = SbmpcParams()
    lines = [f"planner: {len(params.course_offsets_rad) * len(params.speed_factors)} candidates, "
             f"{params.n_samples}-sample horizon ({params.horizon_s:g} s at {params.sample_step_s:g} s), "
             f"rollouts integrated every {params.prediction_step_s:g} s"]
    for name, targets in (("1 target (head-on)", _CASE_A), ("4 targets", _CASE_B)):
        obs = _observation(targets)
        ms = _median_ms(partial(plan, obs, NOMINAL_MEMORY, params), repeats)
        lines.append(f"  plan(), {name}: median {ms:.2f} ms")
    scenario = load("trial-4-crossing-give-way-and-stand-on")
    small = max(repeats // 10, 3)
    ms_run = _median_ms(lambda: run_scenario(scenario), small, warmup=1)
    run = run_scenario(scenario)
    lines.append(f"  whole run of {scenario.id} ({scenario.duration_s:g} s, {len(run.plans)} plans): "
                 f"median {ms_run:.0f} ms")
    ms_explain = _median_ms(lambda: explain_run(run, at_time_s=0.0), small, warmup=1)
    point = explain_run(run, at_time_s=0.0)
    lines.append(f"  one explanation of {scenario.id} from t = 0 (ahead-of-time search to t = "
                 f"{point.decision_time_s:g} s plus both foils): median {ms_explain:.1f} ms")
    return "\n".join(lines)
