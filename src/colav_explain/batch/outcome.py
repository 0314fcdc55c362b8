"""One scenario's closed loop, digested while it runs into a summary row and a compact run form.

The loop is :func:`colav_explain.pipeline.simulate` (the same as ``colav-explain run``, with inactive plans
skipped: their outcome, the nominal candidate, is known). Plans are not kept: each is digested when it
is made (chosen candidate, situations, and at every decision point the real explanation engine's
invariants), so the memory of a task stays bounded whatever the length of the run.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from colav_explain.batch.scores import DEFAULT_SCORE_PARAMS, ScoreParams, score_encounter
from colav_explain.explain.api import explain
from colav_explain.pipeline import LoopState, RunRecord, initial_state, run_scenario, simulate
from colav_explain.planner import encounter as enc
from colav_explain.planner.encounter import classify
from colav_explain.planner.params import SbmpcParams
from colav_explain.planner.sbmpc import PlanResult, memory_at_rest
from colav_explain.run_setup import build_params
from colav_explain.scenario.generate import generate
from colav_explain.scenario.io import parse_scenario
from colav_explain.scenario.model import Scenario
from colav_explain.seamanship import route_distance_m, settle_time_s
from colav_explain.sim.guidance import leg_coordinates
from colav_explain.sim.state import OwnShipState
from colav_explain.sim.world import Steps
from colav_explain.units import course_deg_0_360, deg

BACK_ON_ROUTE_M = 25.0
"""At the end of a run the own ship is back on its route when the autopilot is in control and the cross-track
error is within this or one own-ship length, whichever is larger."""


def invariants(plan: PlanResult) -> tuple[bool, bool, bool]:
    """The explanation invariants of one plan, read from the real engine's explanation against its default foils.

    Returns (every foil differs from the fact, the fact is at most as costly as every foil, f_exp ∈ F_exp and
    F_exp is exactly the terms where the fact is cheaper, non-empty when the foil costs more).
    """
    e = explain(plan)
    fact = e.fact
    differs = all(f.candidate.index != fact.index for f in e.foils)
    cheapest = all(fact.total_cost <= f.candidate.total_cost for f in e.foils)
    in_fexp = True
    for f in e.foils:
        c = f.contrast
        cheaper = [t.name for t in c.terms if t.fact_cost < t.foil_cost]
        in_fexp &= list(c.f_exp) == cheaper
        in_fexp &= c.explaining_cost is None or c.explaining_cost in c.f_exp
        in_fexp &= f.candidate.total_cost <= fact.total_cost or bool(c.f_exp)
    return differs, cheapest, bool(in_fexp)


@dataclass(slots=True)
class _PlanDigest:
    """What is kept of one plan."""

    time_s: float
    active: bool
    course_offset_rad: float
    speed_factor: float
    total_cost: float
    costs: dict[str, float]
    situations: list[int]
    assessed: list[bool]
    tcpa_s: list[float]


@dataclass(slots=True)
class _Recorder:
    """Collects the trajectories and plan digests of a run through ``simulate``'s callbacks."""

    n_targets: int
    steps: list[Steps] = field(default_factory=list)
    """The worlds of every time step, as the loop hands them over (read-only arrays: no copy is made)."""
    plans: list[_PlanDigest] = field(default_factory=list)
    decisions: list[tuple[float, bool, bool, bool]] = field(default_factory=list)
    changes: int = 0
    last: tuple[float, float] = (0.0, 1.0)
    planner_time_s: float = 0.0
    _clock: float = field(default_factory=time.perf_counter)

    def on_steps(self, steps: Steps) -> None:
        self.steps.append(steps)
        self._clock = time.perf_counter()

    def on_plan(self, before: LoopState, result: PlanResult) -> None:
        self.planner_time_s += time.perf_counter() - self._clock
        in_force = (before.course_offset_rad, before.speed_factor)
        chosen = (result.chosen_course_offset_rad, result.chosen_speed_factor)
        self.changes += (in_force != self.last) + (chosen != in_force)  # a reset by inactive plans, then this plan
        self.last = chosen
        k = result.chosen_index
        self.plans.append(_PlanDigest(result.time_s, result.active, chosen[0], chosen[1], float(result.total_cost[k]),
                                      {n: float(v[k]) for n, v in result.costs.items()},
                                      result.encounter.situation.tolist(), result.assessed.tolist(),
                                      result.encounter.tcpa_s.tolist()))
        if result.maneuvers and chosen != in_force:
            self.decisions.append((result.time_s, *invariants(result)))
        self._clock = time.perf_counter()

    def arrays(self) -> dict[str, np.ndarray]:
        """Own (T,) and target (M, T) time series."""
        s = Steps.join(self.steps)
        return {"t": s.times_s, "on": s.own_north_m, "oe": s.own_east_m, "oc": s.own_course_rad,
                "ou": s.own_speed_mps, "tn": s.targets_north_m.T, "te": s.targets_east_m.T,
                "tc": s.targets_course_rad.T}


@dataclass(frozen=True, slots=True, eq=False)
class Outcome:
    """A digested run: its summary row and its compact form (trajectories and the chosen plan per period)."""

    row: dict[str, Any]
    compact: dict[str, Any]
    collision: bool


def _roles(scenario: Scenario, rec: _Recorder, params: SbmpcParams) -> list[int]:
    """Situation of each target: as the planner held it when the target was first COLREG-assessed, else at t = 0."""
    s0 = scenario.own_ship
    tg = scenario.targets
    first = classify(s0.north_m, s0.east_m, s0.course_rad, s0.speed_mps, np.array([t.north_m for t in tg]),
                     np.array([t.east_m for t in tg]), np.array([t.course_rad for t in tg]),
                     np.array([t.speed_mps for t in tg]), params).situation.tolist()
    out = []
    for i in range(len(tg)):
        held = next((p.situations[i] for p in rec.plans if p.assessed[i] and p.situations[i]), None)
        out.append(int(held if held is not None else first[i]))
    return out


def _direction(course_offset_rad: float, speed_factor: float) -> str:
    """The first manoeuvre's direction from the ship's heading."""
    turn = "starboard" if course_offset_rad > 1e-9 else "port" if course_offset_rad < -1e-9 else ""
    slow = "stop" if speed_factor == 0.0 else "slow" if speed_factor < 1.0 else ""
    return " and ".join(w for w in (turn, slow) if w) or "none"


def warm_up() -> None:
    """Compile the kernels a task runs (or load them from numba's on-disk cache) in this process.

    A batch calls it once before its local worker processes start, so that a cold cache is compiled once
    (minutes of CPU: the planner's compiled step alone ~100 s) and written, rather than by every worker at once; each
    worker then loads it (0.4 s).
    """
    scenario = parse_scenario(generate("multi", 1, 0)[0], "<warm-up>")
    params = build_params(scenario)
    simulate(initial_state(scenario), params, scenario.time_step_s, params.period_s)  # plans even when inactive
    summarise(replace(scenario, duration_s=2 * params.period_s))  # and the rest of a task, kernels and all


def summarise(scenario: Scenario, score_params: ScoreParams = DEFAULT_SCORE_PARAMS) -> Outcome:
    """Run ``scenario`` and digest it (see module docstring)."""
    params = build_params(scenario)
    rec = _Recorder(len(scenario.targets))
    started = time.perf_counter()
    end, _ = simulate(initial_state(scenario), params, scenario.time_step_s, scenario.duration_s,
                      on_steps=rec.on_steps, on_plan=rec.on_plan, skip_inactive=True)
    return _digest(scenario, params, score_params, rec, end, started)


def summarise_run(scenario: Scenario, score_params: ScoreParams = DEFAULT_SCORE_PARAMS) -> tuple[Outcome, RunRecord]:
    """:func:`summarise` and the whole run record (every plan kept) from one run of ``scenario``.

    The run makes every plan; the digest reads only those that :func:`summarise` makes, the others being the
    inactive plans it skips (``sbmpc.memory_at_rest``), so the outcome is the same (its timings aside: the planner
    time then includes the plans made for the record).
    """
    params = build_params(scenario)
    rec = _Recorder(len(scenario.targets))
    started = time.perf_counter()

    def digest_plan(before: LoopState, result: PlanResult) -> None:
        if memory_at_rest(result.observation, params, before.memory) is None:
            rec.on_plan(before, result)

    run = run_scenario(scenario, params, on_steps=rec.on_steps, on_plan=digest_plan)
    return _digest(scenario, params, score_params, rec, run.end, started), run


def _digest(scenario: Scenario, params: SbmpcParams, score_params: ScoreParams, rec: _Recorder, end: LoopState,
            started: float) -> Outcome:
    """The outcome of a run from its recorder and its end state (``started``: its ``time.perf_counter``)."""
    if (end.course_offset_rad, end.speed_factor) != rec.last:
        rec.changes += 1  # reset to the autopilot by inactive plans after the last active one
    a = rec.arrays()
    own_length = end.world.own.model.length_m
    roles = _roles(scenario, rec, params)
    targets = []
    for i, spec in enumerate(scenario.targets):
        d = np.hypot(a["on"] - a["tn"][i], a["oe"] - a["te"][i])
        j = int(np.argmin(d))
        scores = score_encounter(a["on"], a["oe"], a["oc"], a["ou"], a["tn"][i], a["te"][i], a["tc"][i], roles[i],
                                 score_params)
        targets.append({"target_id": spec.id, "situation": enc.SITUATIONS[roles[i]],
                        "rule": enc.RULES[roles[i]] or None, "role": enc.ROLES[roles[i]],
                        "min_separation_m": float(d[j]), "min_separation_time_s": float(a["t"][j]),
                        "clearance_m": float(d[j]) - 0.5 * (own_length + spec.length_m),
                        **scores.to_dict(), "rule_score": scores.governing})
    first = next((p for p in rec.plans if (p.course_offset_rad, p.speed_factor) != (0.0, 1.0)), None)
    for i, t in enumerate(targets):
        t["first_action_tcpa_s"] = first.tcpa_s[i] if first is not None and first.assessed[i] else None
    own = end.world.own
    _, cross = leg_coordinates(own.route, own.north_m, own.east_m, own.leg_index)
    nominal_end = (end.course_offset_rad, end.speed_factor) == (0.0, 1.0)
    row = _row(scenario, targets, first, rec, nominal_end, float(cross), own_length)
    if not row["back_on_route"] and not _long_enough(scenario, rec, a, own):
        row["back_on_route"] = None  # not judged: not back yet, and the run ended before LOS could bring it back
    row["planner_time_s"] = rec.planner_time_s
    row["run_time_s"] = time.perf_counter() - started
    collision = any(t["clearance_m"] < 0.0 for t in targets)
    return Outcome(row, _compact(scenario, params, rec, a), collision)


def _long_enough(scenario: Scenario, rec: _Recorder, a: dict[str, np.ndarray], own: OwnShipState) -> bool:
    """Whether the run went on long enough after its last active plan to judge the return to the route.

    The criterion of the seamanship figures (:func:`colav_explain.seamanship.settle_time_s`), from the cross-track
    error at the last active plan and this row's tolerance max(``BACK_ON_ROUTE_M``, own length).
    """
    active = [p.time_s for p in rec.plans if p.active]
    if not active:
        return True
    j = min(int(np.searchsorted(a["t"], active[-1] - 1e-9)), len(a["t"]) - 1)
    off = route_distance_m(scenario.own_ship.route.waypoints_m, float(a["on"][j]), float(a["oe"][j]))
    return bool(a["t"][-1] - active[-1] >= settle_time_s(own.model, own.route.lookahead_m, own.route.speed_mps, off,
                                                          max(BACK_ON_ROUTE_M, own.model.length_m)))


def _row(scenario: Scenario, targets: list[dict[str, Any]], first: _PlanDigest | None, rec: _Recorder,
         nominal_end: bool, cross_m: float, own_length_m: float) -> dict[str, Any]:
    kind = targets[0]["situation"] if len(targets) == 1 else "multi" if targets else "none"
    row: dict[str, Any] = {
        "scenario_id": scenario.id, "kind": kind, "own_vessel": scenario.own_ship.model,
        "n_targets": len(targets), "status": "ok", "error": None,
        "collision": any(t["clearance_m"] < 0.0 for t in targets),
        "min_clearance_m": min((t["clearance_m"] for t in targets), default=None),
        "first_maneuver_time_s": first.time_s if first else None,
        "first_maneuver_direction": _direction(first.course_offset_rad, first.speed_factor) if first else None,
        "first_maneuver_course_offset_deg": round(deg(first.course_offset_rad), 6) if first else None,
        "first_maneuver_speed_factor": first.speed_factor if first else None,
        "first_maneuver_tcpa_s": min((t["first_action_tcpa_s"] for t in targets
                                      if t["first_action_tcpa_s"] is not None), default=None),
        "maneuver_changes": rec.changes,
        "back_on_route": bool(nominal_end and abs(cross_m) <= max(BACK_ON_ROUTE_M, own_length_m)),
        "final_cross_track_m": cross_m,
        "decision_times_s": [d[0] for d in rec.decisions],
        "inv_foil_differs": [d[1] for d in rec.decisions],
        "inv_fact_cheapest": [d[2] for d in rec.decisions],
        "inv_fexp_in_Fexp": [d[3] for d in rec.decisions],
        "invariants_ok": all(all(d[1:]) for d in rec.decisions),
    }
    for name in ("safety", "rule_8", "rule_13", "rule_14", "rule_15", "rule_16", "rule_17"):
        values = [t[name] for t in targets if t[name] is not None]
        row[f"{name}_min"] = min(values) if values else None
    row["targets"] = targets
    return row


def _compact(scenario: Scenario, params: SbmpcParams, rec: _Recorder, a: dict[str, np.ndarray]) -> dict[str, Any]:
    """Trajectories (0.1 m, 0.1°, 0.01 m/s) and the chosen candidate of every planner period."""
    by_time = {round(p.time_s, 6): p for p in rec.plans}
    plans: list[dict[str, Any]] = []
    for k in range(int(scenario.duration_s / params.period_s + 1e-9) + 1):
        t = round(k * params.period_s, 6)
        p = by_time.get(t)
        if p is None:
            plans.append({"time_s": t, "active": False, "course_offset_deg": 0.0, "speed_factor": 1.0})
        else:
            plans.append({"time_s": t, "active": p.active, "course_offset_deg": round(deg(p.course_offset_rad), 6),
                          "speed_factor": p.speed_factor, "total_cost": p.total_cost, "costs": p.costs,
                          "situations": [enc.SITUATIONS[c] for c in p.situations]})

    def r(values: np.ndarray, nd: int) -> list[float]:
        rounded: list[float] = np.round(values, nd).tolist()
        return rounded

    return {
        "format": "colav-explain compact run", "format_version": 1, "scenario_id": scenario.id,
        "time_step_s": scenario.time_step_s, "t0_s": 0.0, "n_samples": len(a["t"]),
        "own_ship": {"model": scenario.own_ship.model, "north_m": r(a["on"], 1), "east_m": r(a["oe"], 1),
                     "course_deg": [round(course_deg_0_360(float(c)), 1) for c in a["oc"]], "speed_mps": r(a["ou"], 2)},
        "targets": [{"id": spec.id, "north_m": r(a["tn"][i], 1), "east_m": r(a["te"][i], 1)}
                    for i, spec in enumerate(scenario.targets)],
        "plans": plans,
    }
