"""The explanation engine's public API: ``explain_run``, ``explain_plan``, ``ask_run`` and the CLI glue.

An :class:`Explanation` is frozen and JSON-ready (``to_dict``), documented in
``docs/explanation-format.md``. It reads only the planner's :class:`PlanResult`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from colav_explain.errors import Problem, RequestError
from colav_explain.explain import vocabulary as voc
from colav_explain.explain.ahead import DEFAULT_LIMIT_S, DecisionPoint, look_ahead
from colav_explain.explain.characteristics import CHARACTERISTICS, LABELS
from colav_explain.explain.contrast import Contrast, contrast
from colav_explain.explain.foils import (
    NOMINAL,
    FoilSpec,
    characteristic_spec,
    parse_candidate_text,
    parse_foil,
    select,
    suggested_characteristic,
)
from colav_explain.explain.templates import contrast_text, same_text, unavailable_text
from colav_explain.pipeline import RunRecord, run_scenario
from colav_explain.planner import encounter as enc
from colav_explain.planner.report import candidate_costs, candidate_measures, situation_dict, trajectory_dict
from colav_explain.planner.sbmpc import PlanResult
from colav_explain.scenario.library import load
from colav_explain.units import course_deg_0_360, deg


@dataclass(frozen=True, slots=True)
class Explanation:
    """A contrastive explanation of one decision point against one or more foils."""

    scenario_id: str
    requested_at_s: float
    decision_time_s: float
    triggered: bool
    plan_index: int
    suggested_characteristic: str
    fact: dict[str, Any]
    foils: tuple[dict[str, Any], ...]
    unavailable: tuple[dict[str, Any], ...]
    situations: tuple[dict[str, Any], ...]
    text: str
    question: str | None = None
    interpreted_as: str | None = None
    characteristics: tuple[str, ...] = field(default=CHARACTERISTICS)

    @property
    def lead_time_s(self) -> float:
        """How far ahead of the decision point the explanation is given."""
        return self.decision_time_s - self.requested_at_s

    def to_dict(self) -> dict[str, Any]:
        """The explanation document (``docs/explanation-format.md``)."""
        return {
            "format_version": 1, "scenario_id": self.scenario_id, "requested_at_s": self.requested_at_s,
            "decision_time_s": self.decision_time_s, "lead_time_s": round(self.lead_time_s, 6),
            "triggered": self.triggered, "plan_index": self.plan_index,
            "suggested_characteristic": self.suggested_characteristic, "characteristics": list(self.characteristics),
            "situations": list(self.situations), "fact": self.fact, "foils": list(self.foils),
            "unavailable": list(self.unavailable), "question": self.question, "interpreted_as": self.interpreted_as,
            "text": self.text,
        }


def _words(plan: PlanResult, k: int, gerund: bool = False) -> str:
    make = voc.maneuver_gerund if gerund else voc.maneuver
    return make(deg(float(plan.course_offsets_rad[k])), float(plan.speed_factors[k]), plan.speed_ref_mps)


def _candidate_entry(plan: PlanResult, k: int) -> dict[str, Any]:
    return {
        "candidate_index": k,
        "course_offset_deg": round(deg(float(plan.course_offsets_rad[k])), 6),
        "speed_factor": float(plan.speed_factors[k]),
        "course_deg": round(course_deg_0_360(plan.course_ref_rad + float(plan.course_offsets_rad[k])), 3),
        "speed_mps": round(plan.speed_ref_mps * float(plan.speed_factors[k]), 6),
        "maneuver": _words(plan, k),
        "costs": candidate_costs(plan, k),
        "total_cost": float(plan.total_cost[k]),
        "measures": candidate_measures(plan, k),
        "trajectory": trajectory_dict(plan, k),
    }


def _contrast_fields(c: Contrast) -> dict[str, Any]:
    f = c.feasibility
    return {
        "f_exp": list(c.f_exp), "explaining_cost": c.explaining_cost,
        "explaining_cost_significant": bool(c.explaining_cost and c.term(c.explaining_cost).significant),
        "msx": {"plus": list(c.msx_plus), "minus": list(c.msx_minus), "foil_advantage": c.foil_advantage},
        "terms": [{"name": t.name, "fact": t.fact_cost, "foil": t.foil_cost, "difference": t.difference,
                   "significant": t.significant, "measure": t.measure} for t in c.terms],
        "feasible": f.feasible,
        "feasibility": {"collisions": [{"target": t, "cpa_m": d} for t, d in f.collisions],
                        "unsafe": [{"target": t, "cpa_m": d, "safe_distance_m": s} for t, d, s in f.unsafe],
                        "violations": [{"target": t, "rule": r, "situation": s, "violation": v}
                                       for t, r, s, v in f.violations]},
    }


def _foil_entry(plan: PlanResult, fact: int, role: str, spec: FoilSpec, index: int) -> dict[str, Any]:
    c = contrast(plan, fact, index)
    if c.same:
        text = same_text(role, spec.characteristic)
    else:
        text = contrast_text(c, _words(plan, fact), _words(plan, index, gerund=True))
    return {"role": role, "characteristic": spec.characteristic, "request": spec.to_dict(),
            **_candidate_entry(plan, index), **_contrast_fields(c), "same_as_fact": c.same, "available": True,
            "text": text}


def _situation_line(plan: PlanResult) -> list[dict[str, Any]]:
    return [situation_dict(plan, i) for i in range(plan.observation.targets.count)]


def _headline(point: DecisionPoint, plan: PlanResult, fact: int, limit_s: float) -> str:
    when = f"t = {point.time_s:g} s"
    if not point.triggered:
        return (f"No avoidance maneuver within the next {voc.seconds(limit_s)}: the CAS follows the autopilot "
                f"(explained at {when}).")
    offset_deg, factor = deg(float(plan.course_offsets_rad[fact])), float(plan.speed_factors[fact])
    kept = (abs(plan.memory_in.course_offset_rad - plan.course_offsets_rad[fact]) < 1e-9
            and plan.memory_in.speed_factor == factor)
    fact_words = (f"keep its {voc.maneuver(offset_deg, factor, plan.speed_ref_mps)} offset from the autopilot"
                  if kept else voc.maneuver_order(offset_deg, factor, plan.speed_ref_mps))
    course = course_deg_0_360(plan.course_ref_rad + float(plan.course_offsets_rad[fact]))
    speed = plan.speed_ref_mps * float(plan.speed_factors[fact])
    lead = point.lead_time_s
    prefix = f"In {voc.seconds(lead)} ({when})" if lead >= 1.0 else f"Now ({when})"
    return f"{prefix} the CAS will {fact_words}: course {course:03.0f}°, {voc.speed(speed)}."


def _render(point: DecisionPoint, plan: PlanResult, fact: int, foils: list[dict[str, Any]],
            unavailable: list[dict[str, Any]], limit_s: float) -> str:
    lines = [_headline(point, plan, fact, limit_s)]
    for i, tid in enumerate(plan.observation.targets.ids):
        s = plan.encounter
        code = int(s.situation[i])
        rule = f", Rule {enc.RULES[code]}, {voc.ROLE_LABELS[enc.ROLES[code]]}" if enc.RULES[code] else ""
        label = voc.SITUATION_LABELS[enc.SITUATIONS[code]]
        lines.append(f"  {tid}: {label}{rule}; range {voc.distance(float(s.range_m[i]))}, bearing "
                     f"{course_deg_0_360(float(s.bearing_rad[i])):03.0f}°, CPA {voc.distance(float(s.cpa_m[i]))} "
                     f"in {voc.seconds(float(s.tcpa_s[i]))} if nothing changes")
    lines.append(f"  Proposed: {_words(plan, fact)} (total cost {float(plan.total_cost[fact]):.3g})")
    for f in foils:
        label = "Nominal" if f["role"] == "nominal" else (
            f"Alternative ({LABELS[f['characteristic']]})" if f["role"] == "alternative" else "Requested")
        lines.append(f"  {label}: {f['maneuver']} (total cost {f['total_cost']:.3g})")
        lines.append(f"    {f['text']}")
    for u in unavailable:
        lines.append(f"  {u['text']}")
    return "\n".join(lines)


def explain_plan(plan: PlanResult, foils: list[tuple[str, FoilSpec]], scenario_id: str = "",
                 point: DecisionPoint | None = None, plan_index: int = -1,
                 limit_s: float = DEFAULT_LIMIT_S) -> Explanation:
    """Explain a plan's chosen candidate against ``(role, spec)`` foils."""
    fact = plan.chosen_index
    point = point or DecisionPoint(plan.time_s, plan, plan.maneuvers)
    entries, missing = [], []
    for role, spec in foils:
        choice = select(plan, spec, fact)
        if choice.index is None:
            missing.append({"role": role, "characteristic": spec.characteristic, "request": spec.to_dict(),
                            "available": False, "text": unavailable_text(spec.characteristic, spec.describe())})
        else:
            entries.append(_foil_entry(plan, fact, role, spec, choice.index))
    return Explanation(
        scenario_id=scenario_id, requested_at_s=point.requested_at_s, decision_time_s=plan.time_s,
        triggered=point.triggered, plan_index=plan_index, suggested_characteristic=suggested_characteristic(plan, fact),
        fact={"role": "fact", **_candidate_entry(plan, fact)}, foils=tuple(entries), unavailable=tuple(missing),
        situations=tuple(_situation_line(plan)), text=_render(point, plan, fact, entries, missing, limit_s))


def default_foils(plan: PlanResult, alternative: str | None = None,
                  requested: FoilSpec | None = None) -> list[tuple[str, FoilSpec]]:
    """The paper's two foils (nominal and an alternative), plus a requested one if given."""
    out: list[tuple[str, FoilSpec]] = [("nominal", NOMINAL)]
    if requested is None or alternative is not None:
        name = alternative or suggested_characteristic(plan, plan.chosen_index)
        out.append(("alternative", characteristic_spec(name)))
    if requested is not None:
        out.append(("requested", requested))
    return out


def _foils_for(plan: PlanResult, spec: FoilSpec | None, alternative: str | None) -> list[tuple[str, FoilSpec]]:
    """A characteristic asked for as the foil is the alternative; any other spec is a requested foil."""
    if spec is not None and spec.kind == "characteristic" and alternative is None:
        return default_foils(plan, spec.characteristic)
    return default_foils(plan, alternative, spec)


def explain_run(run: RunRecord, at_time_s: float = 0.0, foil: dict[str, Any] | FoilSpec | None = None,
                limit_s: float = DEFAULT_LIMIT_S, alternative: str | None = None,
                question: str | None = None, interpreted_as: str | None = None) -> Explanation:
    """Look ahead from ``at_time_s`` to the next decision point and explain it (see module docstring)."""
    spec = foil if isinstance(foil, FoilSpec) or foil is None else parse_foil(foil)
    if alternative is not None:
        characteristic_spec(alternative, "--alternative")
    point = look_ahead(run, at_time_s, limit_s)
    plan = point.plan
    index = round(plan.time_s / run.params.period_s)
    e = explain_plan(plan, _foils_for(plan, spec, alternative), run.scenario.id, point, index, limit_s)
    if question is None:
        return e
    text = f"Q: {question}\n(understood as: {interpreted_as})\n{e.text}"
    return Explanation(e.scenario_id, e.requested_at_s, e.decision_time_s, e.triggered, e.plan_index,
                       e.suggested_characteristic, e.fact, e.foils, e.unavailable, e.situations, text, question,
                       interpreted_as)


def explain(run_or_plan: RunRecord | PlanResult, foil: dict[str, Any] | FoilSpec | None = None,
            at_time_s: float = 0.0, limit_s: float = DEFAULT_LIMIT_S, alternative: str | None = None) -> Explanation:
    """Explain a run's next decision point from ``at_time_s``, or a single plan's choice, against ``foil``.

    With ``foil`` None the paper's two foils are used: the nominal and the alternative of the suggested (or
    given) characteristic. A plan is explained as it is (no look-ahead).
    """
    if isinstance(run_or_plan, RunRecord):
        return explain_run(run_or_plan, at_time_s, foil, limit_s, alternative)
    spec = foil if isinstance(foil, FoilSpec) or foil is None else parse_foil(foil)
    return explain_plan(run_or_plan, _foils_for(run_or_plan, spec, alternative), limit_s=limit_s)


def ask_run(run: RunRecord, question: str, at_time_s: float = 0.0, limit_s: float = DEFAULT_LIMIT_S) -> Explanation:
    """Answer a question in words ('why not turn to port?') by mapping it to a foil."""
    from colav_explain.explain.questions import interpret

    spec, meaning = interpret(question, run.target_ids)
    return explain_run(run, at_time_s, spec, limit_s, question=question, interpreted_as=meaning)


def explain_command(scenario: str, at_time_s: float = 0.0, alternative: str | None = None, foil: str | None = None,
                    horizon_s: float = DEFAULT_LIMIT_S) -> tuple[str, dict[str, Any]]:
    """What ``colav-explain explain`` prints and writes."""
    if alternative is not None:
        characteristic_spec(alternative, "--alternative")
    spec = parse_candidate_text(foil) if foil is not None else None
    run = run_scenario(load(scenario))
    e = explain_run(run, at_time_s, spec, horizon_s, alternative=alternative)
    return e.text, e.to_dict()


def ask_command(scenario: str, question: str, at_time_s: float = 0.0) -> tuple[str, dict[str, Any]]:
    """What ``colav-explain ask`` prints and writes."""
    if not question.strip():
        raise RequestError(Problem("<question>", "", "expected a question, e.g. \"why not turn to port?\""))
    run = run_scenario(load(scenario))
    e = ask_run(run, question, at_time_s)
    return e.text, e.to_dict()
