"""The explanation document (``docs/explanation-format.md``): an :class:`Explanation` as JSON-ready dicts.

Degrees, 0-360 courses and the texts appear here; costs keep their exact values.
"""

from __future__ import annotations

from typing import Any

from colav_explain.explain.api import Explanation, Foil, Unavailable
from colav_explain.explain.contrast import Contrast, TermContrast
from colav_explain.explain.timing import Timing
from colav_explain.explain.views import Candidate, RuleBreak, TargetPass, TargetSituation
from colav_explain.planner.sbmpc import PlanResult
from colav_explain.present import explanation_text as text
from colav_explain.present.plan_json import candidate_measures, situation_dict, trajectory_dict
from colav_explain.units import course_deg_0_360, deg

EXPLANATION_FORMAT_VERSION = 2
"""Version of the explanation document."""


def _signed_deg(value_rad: float) -> float:
    return round(deg(value_rad), 3)


def hazard_dict(p: TargetPass) -> dict[str, Any]:
    """``{target_id, cpa_m, tcpa_s, safety_distance_m, assessed}``."""
    return {"target_id": p.target_id, "cpa_m": round(p.cpa_m, 1), "tcpa_s": round(p.tcpa_s, 1),
            "safety_distance_m": round(p.safety_distance_m, 1), "assessed": p.assessed}


def _break_dict(b: RuleBreak) -> dict[str, Any]:
    return {"target": b.target_id, "clause": b.clause, "rule": int(b.clause[:2]), "situation": b.situation,
            "violation": b.violation}


def _candidate(e: Explanation, c: Candidate) -> dict[str, Any]:
    plan: PlanResult = e.plan
    return {
        "candidate_index": c.index,
        "course_offset_deg": round(deg(c.course_offset_rad), 6),
        "speed_factor": c.speed_factor,
        "course_deg": round(course_deg_0_360(c.course_rad), 3),
        "turn_deg": _signed_deg(c.turn_rad),
        "speed_mps": round(c.speed_mps, 6),
        "maneuver": text.order(c, e.decision),
        "costs": dict(c.costs),
        "total_cost": c.total_cost,
        "measures": candidate_measures(plan, c.index),
        "hazards": [hazard_dict(h) for h in c.hazards],
        "breaks": [_break_dict(b) for b in c.breaks],
        "trajectory": trajectory_dict(plan, c.index),
    }


def _measure(t: TermContrast) -> dict[str, Any]:
    """A term's measure with radians given as degrees (``fact_deg``, ``foil_deg``)."""
    out = {}
    for key, value in t.measure.items():
        if key.endswith("_rad"):
            out[key[:-4] + "_deg"] = round(deg(value), 6)
        else:
            out[key] = value
    return out


def _contrast(c: Contrast) -> dict[str, Any]:
    f = c.feasibility
    return {
        "f_exp": list(c.f_exp), "explaining_cost": c.explaining_cost,
        "explaining_cost_significant": bool(c.explaining_cost and c.term(c.explaining_cost).significant),
        "reasons": list(c.reasons), "trade_offs": list(c.trade_offs),
        "cpa_trade_offs": [{"target_id": t.target_id, "fact_cpa_m": round(t.fact_cpa_m, 1),
                            "foil_cpa_m": round(t.foil_cpa_m, 1)} for t in c.cpa_trade_offs],
        "practically_equal": c.practically_equal,
        "msx": {"plus": list(c.msx_plus), "minus": list(c.msx_minus), "foil_advantage": c.foil_advantage},
        "terms": [{"name": t.name, "fact": t.fact_cost, "foil": t.foil_cost, "difference": t.difference,
                   "significant": t.significant, "measure": _measure(t)} for t in c.terms],
        "feasible": f.feasible,
        "feasibility": {"collisions": [{"target": h.target_id, "cpa_m": h.cpa_m, "assessed": h.assessed}
                                       for h in f.collisions],
                        "unsafe": [{"target": h.target_id, "cpa_m": h.cpa_m, "safe_distance_m": h.safety_distance_m,
                                    "assessed": h.assessed} for h in f.unsafe],
                        "violations": [_break_dict(b) for b in f.violations]},
    }


def _foil(e: Explanation, f: Foil) -> dict[str, Any]:
    return {"role": f.role, "characteristic": f.characteristic, "request": f.spec.to_dict(),
            **_candidate(e, f.candidate), **_contrast(f.contrast), "same_as_fact": False, "available": True,
            "text": text.foil_text(e, f)}


def _unavailable(e: Explanation, u: Unavailable) -> dict[str, Any]:
    return {"role": u.role, "characteristic": u.spec.characteristic, "request": u.spec.to_dict(), "available": False,
            "fact_meets": u.fact_meets, "text": text.unavailable_text(e, u)}


def _situation(s: TargetSituation, plan: PlanResult, i: int) -> dict[str, Any]:
    return {**situation_dict(plan, i), "opening": s.opening}


def _timing(e: Explanation, t: Timing) -> dict[str, Any]:
    return {"shift_s": t.shift_s, "order_time_s": t.order_time_s,
            "outcomes": [{"target_id": o.target_id, "on_time_m": round(o.on_time_m, 1),
                          "shifted_m": round(o.shifted_m, 1), "safety_distance_m": round(o.safety_distance_m, 1)}
                         for o in t.outcomes],
            "text": text.timing_text(e, t)}


def explanation_dict(e: Explanation) -> dict[str, Any]:
    """The explanation document."""
    d = e.decision
    return {
        "format_version": EXPLANATION_FORMAT_VERSION, "scenario_id": e.scenario_id,
        "requested_at_s": d.requested_at_s, "decision_time_s": d.time_s, "lead_time_s": round(d.lead_time_s, 6),
        "triggered": d.triggered, "plan_index": d.plan_index,
        "decision": {"kind": d.kind, "time_s": d.time_s, "lead_time_s": round(d.lead_time_s, 6),
                     "heading_deg": round(course_deg_0_360(d.heading_rad), 3),
                     "course_deg": round(course_deg_0_360(e.fact.course_rad), 3),
                     "turn_deg": _signed_deg(e.fact.turn_rad), "speed_mps": round(e.fact.speed_mps, 6),
                     "own_speed_mps": round(d.speed_mps, 6),
                     "in_force_course_offset_deg": round(deg(d.in_force_course_offset_rad), 6),
                     "in_force_speed_factor": d.in_force_speed_factor, "limit_s": d.limit_s},
        "suggested_characteristic": e.suggested_characteristic, "characteristics": list(e.characteristics),
        "situations": [_situation(s, e.plan, i) for i, s in enumerate(e.situations)],
        "fact": {"role": "fact", **_candidate(e, e.fact)},
        "foils": [_foil(e, f) for f in e.foils],
        "unavailable": [_unavailable(e, u) for u in e.unavailable],
        "hazards": [hazard_dict(h) for h in e.hazards],
        "timings": [_timing(e, t) for t in e.timings],
        "question": e.question, "interpreted_as": e.interpreted_as,
        "text": text.explanation_text(e),
    }
