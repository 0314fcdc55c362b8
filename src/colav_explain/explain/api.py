"""The explanation engine's public API: ``explain_run``, ``explain_plan``, ``ask_run``.

An :class:`Explanation` is a frozen, typed result in SI units (like a control library's result object):
the decision point, the fact, the foils with their contrasts and term contrasts, the hazards and the
targets' situations. It reads only the planner's :class:`PlanResult`. Words and JSON are made from it by
``colav_explain.present`` (``present/explanation_text.py``, ``present/explanation_json.py``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from colav_explain.explain.ahead import DEFAULT_LIMIT_S, DecisionPoint, look_ahead
from colav_explain.explain.characteristics import CHARACTERISTICS
from colav_explain.explain.contrast import Contrast, TermContrast, contrast
from colav_explain.explain.foils import (
    NOMINAL,
    FoilSpec,
    characteristic_spec,
    parse_foil,
    select,
    suggested_characteristic,
)
from colav_explain.explain.timing import Timing, shifted
from colav_explain.explain.views import Candidate, TargetPass, TargetSituation, candidate, situations
from colav_explain.pipeline import RunRecord
from colav_explain.planner.sbmpc import PlanResult


@dataclass(frozen=True, slots=True)
class Decision:
    """The decision point an explanation is about."""

    requested_at_s: float
    time_s: float
    kind: str
    """``ahead.DECISION_KINDS``: maneuver, change, return, or none (no change within the limit)."""
    plan_index: int
    """Index of the decision point's plan in the run (−1 for a lone plan)."""
    heading_rad: float
    """The own ship's heading (course over ground) at the decision point."""
    speed_mps: float
    """The own ship's speed at the decision point."""
    in_force_course_offset_rad: float
    in_force_speed_factor: float
    limit_s: float
    """How far the look-ahead searched."""

    @property
    def triggered(self) -> bool:
        """Whether a change was found within the limit."""
        return self.kind != "none"

    @property
    def lead_time_s(self) -> float:
        """How long before the decision point the explanation is given (never negative)."""
        return max(self.time_s - self.requested_at_s, 0.0)


@dataclass(frozen=True, slots=True)
class Foil:
    """A foil: the candidate compared with the fact, and the contrast."""

    role: str
    """``nominal``, ``alternative`` or ``requested``."""
    spec: FoilSpec
    candidate: Candidate
    contrast: Contrast

    @property
    def characteristic(self) -> str | None:
        """The characteristic id of an alternative."""
        return self.spec.characteristic


@dataclass(frozen=True, slots=True)
class Unavailable:
    """A foil asked for that no candidate other than the fact meets (an answer, not an error)."""

    role: str
    spec: FoilSpec
    fact_meets: bool
    """The fact itself meets it ("no *other* candidate is a port turn")."""


@dataclass(frozen=True, slots=True, eq=False)
class Explanation:
    """A contrastive explanation of one decision point against one or more foils (SI units)."""

    scenario_id: str
    decision: Decision
    plan: PlanResult
    """The decision point's plan (every candidate and term, for the trajectories and measures)."""
    fact: Candidate
    foils: tuple[Foil, ...]
    unavailable: tuple[Unavailable, ...]
    situations: tuple[TargetSituation, ...]
    suggested_characteristic: str
    timings: tuple[Timing, ...] = ()
    """For 'why now?' / 'why not earlier/later?': the same maneuver shifted in time."""
    question: str | None = None
    interpreted_as: str | None = None
    characteristics: tuple[str, ...] = field(default=CHARACTERISTICS)

    @property
    def contrasts(self) -> tuple[Contrast, ...]:
        """The contrast of each foil."""
        return tuple(f.contrast for f in self.foils)

    @property
    def term_contrasts(self) -> tuple[tuple[TermContrast, ...], ...]:
        """Per foil, the seven term contrasts."""
        return tuple(f.contrast.terms for f in self.foils)

    @property
    def hazards(self) -> tuple[TargetPass, ...]:
        """Every target the fact or a foil is predicted to pass inside its safety distance (closest pass each)."""
        best: dict[str, TargetPass] = {}
        for h in (*self.fact.hazards, *(h for f in self.foils for h in f.candidate.hazards)):
            if h.target_id not in best or h.cpa_m < best[h.target_id].cpa_m:
                best[h.target_id] = h
        return tuple(best.values())

    @property
    def lead_time_s(self) -> float:
        """How far ahead of the decision point the explanation is given."""
        return self.decision.lead_time_s

    @property
    def decision_time_s(self) -> float:
        """Time of the decision point."""
        return self.decision.time_s

    @property
    def triggered(self) -> bool:
        """Whether a change of maneuver was found within the limit."""
        return self.decision.triggered


def explain_plan(plan: PlanResult, foils: list[tuple[str, FoilSpec]], scenario_id: str = "",
                 point: DecisionPoint | None = None, plan_index: int = -1,
                 limit_s: float = DEFAULT_LIMIT_S) -> Explanation:
    """Explain a plan's chosen candidate against ``(role, spec)`` foils."""
    fact = plan.chosen_index
    if point is None:
        memory = plan.memory_in
        kind = "none" if not plan.maneuvers else "maneuver"
        point = DecisionPoint(plan.time_s, plan, kind, memory.course_offset_rad, memory.speed_factor)
    entries, missing = [], []
    for role, spec in foils:
        choice = select(plan, spec, fact)
        if choice.index is None:
            missing.append(Unavailable(role, spec, choice.fact_meets))
        else:
            entries.append(Foil(role, spec, candidate(plan, choice.index), contrast(plan, fact, choice.index)))
    own = plan.observation.own
    decision = Decision(point.requested_at_s, plan.time_s, point.kind, plan_index, own.course_rad, own.speed_mps,
                        point.in_force_course_offset_rad, point.in_force_speed_factor, limit_s)
    return Explanation(scenario_id, decision, plan, candidate(plan, fact), tuple(entries), tuple(missing),
                       situations(plan), suggested_characteristic(plan, fact))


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
    """A characteristic asked for as the foil is the alternative; the nominal asked for is the nominal."""
    if spec is not None and spec.kind == "characteristic" and alternative is None:
        return default_foils(plan, spec.characteristic)
    if spec is not None and spec.kind == "nominal":
        return default_foils(plan, alternative)
    return default_foils(plan, alternative, spec)


def explain_run(run: RunRecord, at_time_s: float = 0.0, foil: dict[str, object] | FoilSpec | None = None,
                limit_s: float = DEFAULT_LIMIT_S, alternative: str | None = None,
                question: str | None = None, interpreted_as: str | None = None,
                shifts_s: tuple[float, ...] = ()) -> Explanation:
    """Look ahead from ``at_time_s`` to the next decision point and explain it against the foils.

    ``shifts_s`` adds the same maneuver simulated that many seconds later (negative: earlier).
    """
    spec = foil if isinstance(foil, FoilSpec) or foil is None else parse_foil(foil)
    if alternative is not None:
        characteristic_spec(alternative, "--alternative")
    point = look_ahead(run, at_time_s, limit_s)
    plan = point.plan
    index = round(plan.time_s / run.params.period_s)
    e = explain_plan(plan, _foils_for(plan, spec, alternative), run.scenario.id, point, index, limit_s)
    timings = tuple(shifted(run, point, s) for s in shifts_s)
    return Explanation(e.scenario_id, e.decision, e.plan, e.fact, e.foils, e.unavailable, e.situations,
                       e.suggested_characteristic, timings, question, interpreted_as)


def explain(run_or_plan: RunRecord | PlanResult, foil: dict[str, object] | FoilSpec | None = None,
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
    """Answer a question in words ('why not turn to port?', 'why now?') by mapping it to a foil or a timing."""
    from colav_explain.explain.questions import interpret

    asked = interpret(question, run.target_ids)
    return explain_run(run, at_time_s, asked.foil, limit_s, question=question, interpreted_as=asked.meaning,
                       shifts_s=asked.shifts_s)
