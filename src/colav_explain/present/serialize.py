"""Run records and plans as JSON-ready dicts (the public contract, ``docs/run-format.md``).

Degrees and knots appear here, at the edge; numbers are rounded only where noted (trajectory
positions to 0.1 m) so that costs keep their exact values and ``total_cost`` stays the exact sum.
"""

from __future__ import annotations

import json
from typing import Any

from colav_explain.metrics import RunMetrics, run_metrics
from colav_explain.pipeline import RunRecord
from colav_explain.planner.sbmpc import PlanResult
from colav_explain.present.plan_json import (
    candidate_costs,
    candidates_measures,
    offset_deg,
    rounded,
    situation_dict,
    trajectory_dicts,
    trajectory_indices,
)
from colav_explain.scenario.geo import GeoFrame
from colav_explain.units import course_deg_0_360

RUN_FORMAT_VERSION = 1
"""Version of the run document."""


def plan_dict(plan: PlanResult, with_trajectories: bool = True) -> dict[str, Any]:
    """One plan: every candidate with its costs, total, measures and (optionally) trajectory."""
    idx = trajectory_indices(plan)
    out: dict[str, Any] = {
        "time_s": round(plan.time_s, 6), "active": plan.active,
        "chosen_index": plan.chosen_index, "nominal_index": plan.nominal_index,
        "course_ref_deg": round(course_deg_0_360(plan.course_ref_rad), 3),
        "speed_ref_mps": plan.speed_ref_mps,
        "last_course_offset_deg": offset_deg(plan.memory_in.course_offset_rad),
        "last_speed_factor": plan.memory_in.speed_factor,
        "situations": [situation_dict(plan, i) for i in range(plan.observation.targets.count)],
    }
    if with_trajectories:
        out["prediction_time_s"] = rounded(plan.prediction.time_s[idx], 3)
        out["targets_prediction"] = [{"id": tid, "north_m": rounded(plan.targets_north_m[i, idx], 1),
                                      "east_m": rounded(plan.targets_east_m[i, idx], 1)}
                                     for i, tid in enumerate(plan.observation.targets.ids)]
    cands = []
    measures = candidates_measures(plan, range(plan.n_candidates))
    trajectories = trajectory_dicts(plan, range(plan.n_candidates)) if with_trajectories else []
    for k in range(plan.n_candidates):
        c: dict[str, Any] = {
            "index": k, "course_offset_deg": offset_deg(float(plan.course_offsets_rad[k])),
            "speed_factor": float(plan.speed_factors[k]), "costs": candidate_costs(plan, k),
            "total_cost": float(plan.total_cost[k]), "measures": measures[k],
        }
        if with_trajectories:
            c["trajectory"] = trajectories[k]
        cands.append(c)
    out["candidates"] = cands
    return out


def metrics_dict(metrics: RunMetrics) -> dict[str, Any]:
    """The run's safety metrics."""
    return {
        "min_separation_m": {t.target_id: round(t.min_separation_m, 2) for t in metrics.targets},
        "min_separation_time_s": {t.target_id: t.min_separation_time_s for t in metrics.targets},
        "collisions": {t.target_id: t.collision for t in metrics.targets},
        "collision": metrics.collision,
        "first_maneuver_time_s": metrics.first_maneuver_time_s,
        "first_maneuver": None if metrics.first_maneuver_time_s is None else {
            "course_offset_deg": offset_deg(metrics.first_maneuver_course_offset_rad or 0.0),
            "speed_factor": metrics.first_maneuver_speed_factor},
    }


def _with_geo(doc: dict[str, Any], run: RunRecord) -> dict[str, Any]:
    """Add ``origin`` and per-time ``lat_deg``/``lon_deg`` of every ship (7 decimals, about 1 cm) to a run document."""
    origin = run.scenario.origin
    if origin is None:
        return doc
    frame = GeoFrame(origin.lat_deg, origin.lon_deg)
    doc["origin"] = {"lat_deg": origin.lat_deg, "lon_deg": origin.lon_deg}
    ships = [(doc["own_ship"], run.own_north_m, run.own_east_m)]
    ships += [(doc["targets"][i], run.targets_north_m[i], run.targets_east_m[i]) for i in range(len(run.target_ids))]
    for ship, north, east in ships:
        lat, lon = frame.to_geo(north, east)
        ship["lat_deg"], ship["lon_deg"] = rounded(lat, 7), rounded(lon, 7)
    return doc


def run_dict(run: RunRecord, with_plans: bool = True) -> dict[str, Any]:
    """The whole run document (``with_plans=False``: without ``plans``, for exports that need only the tracks)."""
    s = run.scenario
    own0 = run.plans[0].observation.own if run.plans else None
    return _with_geo({
        "format_version": RUN_FORMAT_VERSION,
        "scenario_id": s.id, "title": s.title, "description": s.description,
        "params": run.params.to_dict(),
        "time_step_s": s.time_step_s,
        "times_s": rounded(run.times_s, 6),
        "own_ship": {
            "model": s.own_ship.model,
            "length_m": own0.model.length_m if own0 else None, "width_m": own0.model.width_m if own0 else None,
            "route": {"waypoints_m": [list(w) for w in s.own_ship.route.waypoints_m],
                      "speed_mps": s.own_ship.route.speed_mps},
            "north_m": rounded(run.own_north_m, 2), "east_m": rounded(run.own_east_m, 2),
            "course_deg": [round(course_deg_0_360(float(c)), 3) for c in run.own_course_rad],
            "speed_mps": rounded(run.own_speed_mps, 3),
        },
        "targets": [{
            "id": tid, "length_m": s.targets[i].length_m, "width_m": s.targets[i].width_m,
            "north_m": rounded(run.targets_north_m[i], 2), "east_m": rounded(run.targets_east_m[i], 2),
            "course_deg": [round(course_deg_0_360(float(c)), 3) for c in run.targets_course_rad[i]],
            "speed_mps": rounded(run.targets_speed_mps[i], 3),
        } for i, tid in enumerate(run.target_ids)],
        "plans": [plan_dict(p) for p in run.plans] if with_plans else [],
        "metrics": metrics_dict(run_metrics(run)),
    }, run)


def dumps(document: dict[str, Any]) -> str:
    """Deterministic, compact JSON text (keys in insertion order, no NaN)."""
    return json.dumps(document, separators=(",", ":"), allow_nan=False)
