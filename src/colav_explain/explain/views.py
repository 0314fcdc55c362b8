"""Typed views of a plan's candidates, passes and COLREG duties, in SI units (radians, metres, seconds).

They read only the :class:`PlanResult`. Words, degrees and rounding are the presentation layer's.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from colav_explain.planner import cost as costs
from colav_explain.planner import encounter as enc
from colav_explain.planner.sbmpc import PlanResult
from colav_explain.units import wrap_to_pi

HOLD_COURSE_RAD = math.radians(5.0)
"""A commanded course within this of the heading holds course (no turn is worded)."""
CLAUSES = ("13", "14", "15", "16", "17(a)(i)", "17(a)(ii)", "17(b)", "17(c)")
"""The COLREG rules and sub-clauses the explanations cite."""


@dataclass(frozen=True, slots=True)
class TargetPass:
    """How a candidate is predicted to pass one target, holding the candidate (straight-line target)."""

    target_id: str
    cpa_m: float
    tcpa_s: float
    """Time of the CPA after the plan (0 when the range is already opening)."""
    safety_distance_m: float
    """d_safe,i."""
    contact_m: float
    """The CPA below which the hulls touch ((L_own + L_i) / 2)."""
    assessed: bool
    """Whether the planner assesses the target by COLREG (within d_init and not passed)."""
    range_m: float
    """The range at the plan's time."""

    @property
    def hazard(self) -> bool:
        """Inside the safety distance."""
        return self.cpa_m < self.safety_distance_m

    @property
    def collision(self) -> bool:
        """Hull contact."""
        return self.cpa_m < self.contact_m


@dataclass(frozen=True, slots=True)
class RuleBreak:
    """A COLREG duty a candidate breaks (``strains`` False) or strains towards one target."""

    target_id: str
    clause: str
    """One of :data:`CLAUSES`."""
    situation: str
    violation: str
    """The planner's violation label (``cost.VIOLATIONS``)."""


@dataclass(frozen=True, slots=True)
class Candidate:
    """One candidate behaviour as ordered at the decision point."""

    index: int
    course_offset_rad: float
    """χ_ca added to the autopilot course."""
    speed_factor: float
    course_rad: float
    """The absolute course commanded at the decision point (autopilot course + χ_ca)."""
    speed_mps: float
    """The speed commanded (P · U_ref)."""
    turn_rad: float
    """The commanded course minus the current heading, wrapped, positive to starboard."""
    nominal: bool
    """The autopilot's behaviour (χ_ca = 0, P = 1): follow the route."""
    costs: Mapping[str, float]
    total_cost: float
    passes: tuple[TargetPass, ...]
    """The predicted pass of every target, holding this candidate."""
    breaks: tuple[RuleBreak, ...]
    """The COLREG duties this candidate breaks or strains."""

    @property
    def holds_course(self) -> bool:
        """The commanded course is within :data:`HOLD_COURSE_RAD` of the heading."""
        return abs(self.turn_rad) < HOLD_COURSE_RAD

    @property
    def stops(self) -> bool:
        """The candidate stops the ship."""
        return self.speed_factor == 0.0

    @property
    def hazards(self) -> tuple[TargetPass, ...]:
        """The targets passed inside their safety distance."""
        return tuple(p for p in self.passes if p.hazard)

    def passing(self, target_id: str) -> TargetPass:
        """The pass of one target."""
        return next(p for p in self.passes if p.target_id == target_id)


@dataclass(frozen=True, slots=True)
class TargetSituation:
    """What the own ship perceives of one target at the decision point."""

    target_id: str
    situation: str
    """``encounter.SITUATIONS``."""
    rule: int | None
    role: str
    stand_on_stage: str
    """``encounter.STAND_ON_STAGES``."""
    clause: str | None
    """The COLREG clause of the duty towards the target (``CLAUSES``), None when no situation."""
    assessed: bool
    range_m: float
    bearing_rad: float
    cpa_m: float
    """Straight-line CPA if nothing changes."""
    tcpa_s: float
    """Straight-line time to CPA; 0 when the range is opening."""
    passed: bool
    """Passed: the range opening, or passed earlier and not assessed again without a new risk of collision
    (``PlannerMemory.passed``)."""
    free_to_act: bool
    """Rule 17(a)(i) holds towards this vessel but the planner costed it lifted (``PlanResult.costed_stand_on_stage``):
    a give-way duty to another vessel, or keeping course and speed running into another's hazard, frees the own
    ship to act."""

    @property
    def opening(self) -> bool:
        """The range is opening (the CPA is behind)."""
        return self.tcpa_s <= 0.0


def duty_clause(situation: int, stage: int) -> str | None:
    """The clause of the own ship's duty towards a target in a situation and Rule 17 stage."""
    if situation in (enc.CROSSING_STAND_ON, enc.OVERTAKEN):
        return enc.STAND_ON_STAGES[stage] if stage else "17(a)(i)"
    return {enc.HEAD_ON: "14", enc.OVERTAKING: "13", enc.CROSSING_GIVE_WAY: "15"}.get(situation)


def violation_clause(situation: int, violation: int) -> str:
    """The clause a planner violation code breaks in a situation.

    Stand-on: a port turn breaks 17(c), standing on into a collision 17(b), any other code (manoeuvring
    while the stand-on vessel) 17(a)(i). Give-way: standing on into a collision breaks 16 (early and
    substantial action); otherwise the situation's rule (13, 14, 15).
    """
    if situation in (enc.CROSSING_STAND_ON, enc.OVERTAKEN):
        if violation == costs.VIOLATION_PORT_TURN:
            return "17(c)"
        return "17(b)" if violation == costs.VIOLATION_COLLISION else "17(a)(i)"
    if violation == costs.VIOLATION_COLLISION:
        return "16"
    return str(enc.RULES[situation])


def is_passed(plan: PlanResult, i: int) -> bool:
    """Target ``i`` is passed: range opening, or passed earlier and held from assessment (``PlannerMemory.passed``)."""
    return float(plan.encounter.tcpa_s[i]) <= 0.0 or plan.observation.targets.ids[i] in plan.memory_out.passed


def situations(plan: PlanResult) -> tuple[TargetSituation, ...]:
    """Every target's situation at the plan's time."""
    e = plan.encounter
    out = []
    for i, tid in enumerate(plan.observation.targets.ids):
        code, stage = int(e.situation[i]), int(plan.stand_on_stage[i])
        out.append(TargetSituation(tid, enc.SITUATIONS[code], enc.RULES[code] or None, enc.ROLES[code],
                                   enc.STAND_ON_STAGES[stage], duty_clause(code, stage), bool(plan.assessed[i]),
                                   float(e.range_m[i]), float(e.bearing_rad[i]), float(e.cpa_m[i]),
                                   float(e.tcpa_s[i]), is_passed(plan, i),
                                   stage == enc.STAND_ON_KEEP and int(plan.costed_stand_on_stage[i]) != stage))
    return tuple(out)


def _passes(plan: PlanResult, k: int) -> tuple[TargetPass, ...]:
    m, tg = plan.measures, plan.observation.targets
    contact = 0.5 * (plan.observation.own.model.length_m + np.asarray(tg.length_m))
    return tuple(TargetPass(tid, float(m.cpa_m[k, i]), float(m.tcpa_s[k, i]), float(plan.safe_distance_m[i]),
                            float(contact[i]), bool(plan.assessed[i]), float(plan.encounter.range_m[i]))
                 for i, tid in enumerate(tg.ids))


def _breaks(plan: PlanResult, k: int) -> tuple[RuleBreak, ...]:
    """The violations the planner counts, manoeuvring as stand-on vessel at 17(a)(i) among them.

    The codes follow the stage the planner costed (``PlanResult.costed_stand_on_stage``): when a give-way duty
    or another target's hazard lifted 17(a)(i), acting does not strain it, and holding the maneuver in force is
    keeping course and speed.
    """
    m, ids = plan.measures, plan.observation.targets.ids
    out = []
    for i, tid in enumerate(ids):
        code, v = int(plan.encounter.situation[i]), int(m.violation[k, i])
        if v:  # assessed targets, and port turns towards hazard-only ones (cost._port_turns_against)
            out.append(RuleBreak(tid, violation_clause(code, v), enc.SITUATIONS[code], costs.VIOLATIONS[v]))
    return tuple(out)


def candidate(plan: PlanResult, k: int) -> Candidate:
    """The typed view of candidate ``k``."""
    offset, factor = float(plan.course_offsets_rad[k]), float(plan.speed_factors[k])
    course = float(wrap_to_pi(plan.course_ref_rad + offset)) % (2.0 * math.pi)
    turn = float(wrap_to_pi(course - plan.observation.own.course_rad))
    return Candidate(k, offset, factor, course, plan.speed_ref_mps * factor, turn, k == plan.nominal_index,
                     MappingProxyType({name: float(plan.costs[name][k]) for name in costs.COST_NAMES}),
                     float(plan.total_cost[k]), _passes(plan, k), _breaks(plan, k))
