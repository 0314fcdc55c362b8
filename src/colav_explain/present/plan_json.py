"""A plan's contents as JSON-ready dicts in navigator units (degrees, 0-360 courses).

Shared by the run document (``present.serialize``) and the explanation document (``present.explanation_json``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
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
    return candidates_measures(plan, [k])[0]


def candidates_measures(plan: PlanResult, ks: Sequence[int]) -> list[dict[str, Any]]:
    """:func:`candidate_measures` of each candidate in ``ks``, the per-target figures rounded in one pass."""
    m, rows = plan.measures, np.asarray(ks, dtype=np.intp)
    ids = plan.observation.targets.ids
    codes = [int(c) for c in plan.encounter.situation]
    situations, rules = [enc.SITUATIONS[c] for c in codes], [enc.RULES[c] or None for c in codes]
    cpa, tcpa = rounded(m.cpa_m[rows], 1), rounded(m.tcpa_s[rows], 1)
    starboard, ahead = (m.side_at_cpa[rows] > 0).tolist(), m.crosses_ahead[rows].tolist()
    violation, transition, hazard = m.violation[rows].tolist(), m.transition[rows].tolist(), m.hazard[rows].tolist()
    out = []
    for row, k in enumerate(ks):
        offset, factor = float(plan.course_offsets_rad[k]), float(plan.speed_factors[k])
        hazards = hazard[row]
        decisive = hazards.index(max(hazards)) if hazards and max(hazards) > 0 else None
        out.append({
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
                "cpa_m": cpa[row][i],
                "tcpa_s": tcpa[row][i],
                "passes": "starboard" if starboard[row][i] else "port",
                "crosses_ahead": ahead[row][i],
                "situation": situations[i],
                "rule": rules[i],
                "violates": violation[row][i] != costs.NO_VIOLATION,
                "violation": costs.VIOLATIONS[violation[row][i]] if violation[row][i] else None,
                "transition": costs.TRANSITIONS[transition[row][i]] if transition[row][i] else None,
                "hazard": hazards[i],
            } for i in range(len(ids))],
        })
    return out


def candidate_costs(plan: PlanResult, k: int) -> dict[str, float]:
    """The seven cost terms of candidate ``k``."""
    return {name: float(plan.costs[name][k]) for name in costs.COST_NAMES}


def trajectory_indices(plan: PlanResult, step_s: float = TRAJECTORY_STEP_S) -> np.ndarray:
    """Indices of the prediction samples written out (every ``step_s``)."""
    stride = max(round(step_s / plan.params.sample_step_s), 1)
    return np.arange(0, plan.prediction.time_s.shape[0], stride)


_TIE_MARGIN = 2.0 ** -40
"""How near (relative to the scaled value) a half-integer counts as a possible tie for :func:`rounded`."""
_EXACT_LIMIT = 2.0 ** 52
"""Scaled values from here on are integers in float64 (and an integer beyond 2⁵³ is not exact)."""


def rounded(values: np.ndarray, digits: int) -> list[Any]:
    """An array as (nested) lists of floats, each exactly ``round(float(v), digits)`` (0 ≤ digits ≤ 15), vectorised.

    Python's ``round`` rounds the exact binary value half-to-even to ``digits`` decimals and returns the double
    nearest that decimal m / 10^d. Here m = rint(v · 10^d): the product has one rounding error, below
    |v · 10^d| · 2⁻⁵³, so it is the same m unless the product lies within that of a half-integer; then m / 10^d,
    one correctly rounded division of two exact numbers, is that same nearest double. The few values near a
    half-integer, beyond 2⁵², or not finite go through ``round`` itself.
    """
    v, scale = np.asarray(values, dtype=np.float64), float(10 ** digits)
    with np.errstate(over="ignore", invalid="ignore"):
        scaled = v * scale
        out = np.rint(scaled) / scale
        near_tie = np.abs(scaled - np.floor(scaled) - 0.5) <= _TIE_MARGIN * np.maximum(np.abs(scaled), 1.0)
        flat_out, flat_v = out.reshape(-1), v.reshape(-1)
        for i in np.flatnonzero(near_tie | ~(np.abs(scaled) < _EXACT_LIMIT)):
            flat_out[i] = round(float(flat_v[i]), digits)
    return out.tolist()


def trajectory_dict(plan: PlanResult, k: int) -> dict[str, list[float]]:
    """Candidate ``k``'s predicted track every ``TRAJECTORY_STEP_S`` (positions to 0.1 m)."""
    return trajectory_dicts(plan, [k])[0]


def trajectory_dicts(plan: PlanResult, ks: Sequence[int]) -> list[dict[str, list[float]]]:
    """:func:`trajectory_dict` of each candidate in ``ks``, rounded in one pass."""
    rows, pred = np.ix_(np.asarray(ks, dtype=np.intp), trajectory_indices(plan)), plan.prediction
    north, east = rounded(pred.north_m[rows], 1), rounded(pred.east_m[rows], 1)
    return [{"north_m": n, "east_m": e} for n, e in zip(north, east, strict=True)]
