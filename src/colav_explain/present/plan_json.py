"""A plan's contents as JSON-ready dicts in navigator units (degrees, 0-360 courses).

Shared by the run document (``present.serialize``) and the explanation document (``present.explanation_json``).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from colav_explain.explain.views import duty_clause, is_passed
from colav_explain.planner import cost as costs
from colav_explain.planner import encounter as enc
from colav_explain.planner.sbmpc import PlanResult
from colav_explain.present import words
from colav_explain.units import course_deg_0_360, deg

TRAJECTORY_STEP_S = 5.0
"""Spacing of the predicted trajectory points written to JSON (the paper's equally time-spaced dots)."""


def json_float(value: float) -> float | None:
    """A JSON-safe float: non-finite values become None."""
    return float(value) if math.isfinite(value) else None


def offset_deg(value_rad: float) -> float:
    """A signed offset in degrees, rounded to 1e-6."""
    return round(deg(value_rad), 6)


def situation_dict(plan: PlanResult, i: int) -> dict[str, Any]:
    """What the own ship perceives of target ``i`` at the plan's time."""
    e = plan.encounter
    code = int(e.situation[i])
    return {
        "target_id": plan.observation.targets.ids[i],
        "situation": enc.SITUATIONS[code], "rule": enc.RULES[code] or None, "role": enc.ROLES[code],
        "assessed": bool(plan.assessed[i]), "hazard_only": bool(plan.hazard_only[i]),
        "stand_on_stage": enc.STAND_ON_STAGES[int(plan.stand_on_stage[i])],
        "costed_stand_on_stage": enc.STAND_ON_STAGES[int(plan.costed_stand_on_stage[i])],
        "clause": duty_clause(code, int(plan.stand_on_stage[i])),
        "unassessed_reason": None if plan.assessed[i] else words.unassessed_reason(
            is_passed(plan, i), float(e.range_m[i]), plan.params.d_init_m, plan.params.risk_time_s),
        "range_m": round(float(e.range_m[i]), 1), "bearing_deg": round(course_deg_0_360(float(e.bearing_rad[i])), 1),
        "relative_bearing_deg": round(deg(float(e.relative_bearing_rad[i])), 1),
        "cpa_m": round(float(e.cpa_m[i]), 1), "tcpa_s": round(float(e.tcpa_s[i]), 1),
        "course_deg": round(course_deg_0_360(float(plan.observation.targets.course_rad[i])), 1),
        "speed_mps": round(float(plan.observation.targets.speed_mps[i]), 2),
    }


def candidate_measures(plan: PlanResult, k: int) -> dict[str, Any]:
    """The semantic measures of candidate ``k`` (navigator units)."""
    m = plan.measures
    ids = plan.observation.targets.ids
    offset, factor = float(plan.course_offsets_rad[k]), float(plan.speed_factors[k])
    hazards = m.hazard[k]
    decisive = int(np.argmax(hazards)) if hazards.size and hazards.max() > 0 else None
    return {
        "course_offset_deg": offset_deg(offset),
        "speed_factor": factor,
        "speed_offset_mps": round((factor - 1.0) * plan.speed_ref_mps, 6),
        "course_change_deg": offset_deg(offset - plan.memory_in.course_offset_rad),
        "speed_factor_change": round(factor - plan.memory_in.speed_factor, 6),
        "speed_change_mps": round((factor - plan.memory_in.speed_factor) * plan.speed_ref_mps, 6),
        "return_time_s": json_float(float(plan.prediction.return_time_s[k])),
        "collision_target": ids[decisive] if decisive is not None else None,
        "collision_time_s": json_float(float(m.hazard_time_s[k, decisive])) if decisive is not None else None,
        "targets": [{
            "id": ids[i],
            "cpa_m": round(float(m.cpa_m[k, i]), 1),
            "tcpa_s": round(float(m.tcpa_s[k, i]), 1),
            "passes": "starboard" if m.side_at_cpa[k, i] > 0 else "port",
            "crosses_ahead": bool(m.crosses_ahead[k, i]),
            "situation": enc.SITUATIONS[int(plan.encounter.situation[i])],
            "rule": enc.RULES[int(plan.encounter.situation[i])] or None,
            "violates": bool(m.violation[k, i] != costs.NO_VIOLATION),
            "violation": costs.VIOLATIONS[int(m.violation[k, i])] if m.violation[k, i] else None,
            "transition": costs.TRANSITIONS[int(m.transition[k, i])] if m.transition[k, i] else None,
            "hazard": float(m.hazard[k, i]),
        } for i in range(len(ids))],
    }


def candidate_costs(plan: PlanResult, k: int) -> dict[str, float]:
    """The seven cost terms of candidate ``k``."""
    return {name: float(plan.costs[name][k]) for name in costs.COST_NAMES}


def trajectory_indices(plan: PlanResult, step_s: float = TRAJECTORY_STEP_S) -> np.ndarray:
    """Indices of the prediction samples written out (every ``step_s``)."""
    stride = max(round(step_s / plan.params.sample_step_s), 1)
    return np.arange(0, plan.prediction.time_s.shape[0], stride)




def rounded(values: np.ndarray, digits: int) -> list[float]:
    """Array values as a list of floats rounded to ``digits``."""
    return [round(float(v), digits) for v in values]


def trajectory_dict(plan: PlanResult, k: int) -> dict[str, list[float]]:
    """Candidate ``k``'s predicted track every ``TRAJECTORY_STEP_S`` (positions to 0.1 m)."""
    idx = trajectory_indices(plan)
    pred = plan.prediction
    return {"north_m": rounded(pred.north_m[k, idx], 1), "east_m": rounded(pred.east_m[k, idx], 1)}
