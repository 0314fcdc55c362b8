"""SB-MPC (Johansen et al. 2016) that keeps every candidate and every cost term.

*Decision space*: course offsets χ_ca × speed factors P (``SbmpcParams``), applied to the LOS autopilot's
references. *Prediction*: :mod:`colav_explain.planner.prediction`. *Cost terms*:
:mod:`colav_explain.planner.cost`. *Situation*: :mod:`colav_explain.planner.encounter`.

``plan`` is pure: the planner memory (the offsets chosen at the previous plan) comes in as an argument
and goes out in the result; parameters are never written to.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from colav_explain.planner import cost as costs
from colav_explain.planner.cost import Measures
from colav_explain.planner.encounter import Encounter, classify, stand_on_stage
from colav_explain.planner.params import SbmpcParams
from colav_explain.planner.prediction import OwnPrediction, predict_own, predict_targets
from colav_explain.sim.guidance import guide
from colav_explain.sim.state import Observation, readonly

Array = NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class PlannerMemory:
    """What the planner carries from one plan to the next: the offsets it chose last and the situations."""

    course_offset_rad: float = 0.0
    speed_factor: float = 1.0
    situations: tuple[tuple[str, int], ...] = ()
    """(target id, situation code) of every relevant target: a situation, once classified, holds until
    the target is passed and clear (Rule 13(d) for overtaking; it also keeps give-way and stand-on roles
    from flickering when the range briefly opens during a maneuver)."""


NOMINAL_MEMORY = PlannerMemory()
"""The memory of a planner that has not manoeuvred (follows the autopilot)."""


@dataclass(frozen=True, slots=True, eq=False)
class PlanResult:
    """Everything one planning call produced; the explanation engine reads only this."""

    observation: Observation
    params: SbmpcParams
    active: bool
    """False when no target is relevant: the memory is reset and the nominal candidate is chosen."""
    assessed: NDArray[np.bool_]
    """(n_targets,) COLREG-assessed targets: within d_init and not yet passed."""
    hazard_only: NDArray[np.bool_]
    """(n_targets,) targets not COLREG-assessed that some candidate's prediction brings inside d_safe,i."""
    stand_on_stage: NDArray[np.int64]
    """(n_targets,) Rule 17 stage code per target (``encounter.STAND_ON_STAGES``; 0 when not stand-on)."""
    course_ref_rad: float
    """Autopilot (LOS) course reference at the planning time."""
    speed_ref_mps: float
    """Autopilot speed reference."""
    course_offsets_rad: Array
    """(n_candidates,) χ_ca of every candidate."""
    speed_factors: Array
    """(n_candidates,) P of every candidate."""
    costs: dict[str, Array]
    """Each of the seven terms (``cost.COST_NAMES``) as an (n_candidates,) read-only array."""
    total_cost: Array
    """(n_candidates,) the sum of the seven terms."""
    chosen_index: int
    nominal_index: int
    """Index of the candidate (χ_ca = 0, P = 1), which follows the autopilot."""
    encounter: Encounter
    safe_distance_m: Array
    """(n_targets,) d_safe,i."""
    measures: Measures
    prediction: OwnPrediction
    targets_north_m: Array
    """(n_targets, n_samples + 1) straight-line target predictions."""
    targets_east_m: Array
    memory_in: PlannerMemory
    """The memory the costs were computed with (reset to nominal when inactive)."""
    memory_out: PlannerMemory
    """The memory to pass to the next plan."""

    @property
    def time_s(self) -> float:
        """Planning time."""
        return self.observation.time_s

    @property
    def chosen_course_offset_rad(self) -> float:
        """χ_ca of the chosen candidate."""
        return float(self.course_offsets_rad[self.chosen_index])

    @property
    def chosen_speed_factor(self) -> float:
        """P of the chosen candidate."""
        return float(self.speed_factors[self.chosen_index])

    @property
    def maneuvers(self) -> bool:
        """True when the chosen candidate adds an offset to the autopilot references (the event trigger)."""
        return self.chosen_index != self.nominal_index

    @property
    def n_candidates(self) -> int:
        """Number of candidates."""
        return int(self.course_offsets_rad.shape[0])

    def candidate_index(self, course_offset_rad: float, speed_factor: float) -> int | None:
        """Index of the candidate with these offsets (to 1e-9), or None."""
        hit = np.flatnonzero((np.abs(self.course_offsets_rad - course_offset_rad) < 1e-9)
                             & (np.abs(self.speed_factors - speed_factor) < 1e-9))
        return int(hit[0]) if hit.size else None


@lru_cache(maxsize=8)
def candidate_grid(params: SbmpcParams) -> tuple[Array, Array]:
    """All (χ_ca, P) pairs: speed factors in the given order, course offsets inside each (read-only, shared)."""
    offsets = np.tile(np.asarray(params.course_offsets_rad, float), len(params.speed_factors))
    factors = np.repeat(np.asarray(params.speed_factors, float), len(params.course_offsets_rad))
    return readonly(offsets), readonly(factors)


def _choose(total: Array, offsets: Array, factors: Array) -> int:
    """Argmin of the total; exact ties go to the smaller |χ_ca|, then the higher P, then starboard."""
    order = np.lexsort((-offsets, -factors, np.abs(offsets), total))
    return int(order[0])


def _distances(observation: Observation, params: SbmpcParams) -> tuple[Array, Array]:
    """Hull-contact distance (L_own + L_i) / 2 and safety distance d_safe,i per target (m)."""
    contact = readonly(0.5 * (observation.own.model.length_m + observation.targets.length_m))
    return contact, readonly(params.d_safe_m + contact)


def _encounter(observation: Observation, params: SbmpcParams, safe: Array,
               memory: PlannerMemory | None = None) -> tuple[Encounter, NDArray[np.bool_]]:
    own, tg = observation.own, observation.targets
    encounter = classify(own.north_m, own.east_m, own.course_rad, own.speed_mps, tg.north_m, tg.east_m,
                         tg.course_rad, tg.speed_mps, params)
    passed = (encounter.tcpa_s <= 0.0) & (encounter.range_m > safe)
    relevant = readonly((encounter.range_m < params.d_init_m) & ~passed, bool)
    held = dict(memory.situations) if memory is not None else {}
    if held:
        codes = encounter.situation.tolist()
        situation = np.array([held.get(tid, 0) or code if relevant[i] else code
                              for i, (tid, code) in enumerate(zip(tg.ids, codes, strict=True))], dtype=np.int64)
        situation.setflags(write=False)
        encounter = replace(encounter, situation=situation)
    return encounter, relevant


def is_active(observation: Observation, params: SbmpcParams) -> bool:
    """Whether any target is relevant: within d_init and not passed (range opening and outside d_safe,i).

    An inactive plan chooses the nominal candidate.
    """
    return bool(_encounter(observation, params, _distances(observation, params)[1])[1].any())


def plan(observation: Observation, memory: PlannerMemory, params: SbmpcParams) -> PlanResult:
    """Evaluate every candidate behaviour and choose the cheapest (see module docstring)."""
    own, tg = observation.own, observation.targets
    contact, safe = _distances(observation, params)
    encounter, relevant = _encounter(observation, params, safe, memory)
    active = bool(relevant.any())
    memory_in = memory if active else NOMINAL_MEMORY
    vn, ve = tg.velocity()
    offsets, factors = candidate_grid(params)
    course_ref, leg_array = guide(own.route, own.north_m, own.east_m, own.leg_index)
    leg = int(leg_array)
    pred = predict_own(own.north_m, own.east_m, own.course_rad, own.speed_mps, leg, own.route, own.model,
                       offsets, factors, tg.north_m[relevant], tg.east_m[relevant], vn[relevant], ve[relevant],
                       safe[relevant], params)
    tn, te = predict_targets(tg.north_m, tg.east_m, vn, ve, pred.time_s)
    tn.setflags(write=False)
    te.setflags(write=False)
    m = costs.measure(pred, tn, te, vn, ve, tg.course_rad, safe, contact, relevant, encounter, own.course_rad, offsets,
                      params)
    terms = {
        "collision": costs.collision_cost(m),
        "colregs": costs.colregs_cost(m, params),
        "transition": costs.transition_cost(m, params),
        "speed_deviation": costs.speed_deviation_cost(factors, params),
        "course_deviation": costs.course_deviation_cost(offsets, params),
        "speed_change": costs.speed_change_cost(factors, memory_in.speed_factor, params),
        "course_change": costs.course_change_cost(offsets, memory_in.course_offset_rad, params),
    }
    total = np.zeros(offsets.shape[0])
    for name in costs.COST_NAMES:
        terms[name] = readonly(terms[name])
        total = total + terms[name]
    total.setflags(write=False)
    chosen = _choose(total, offsets, factors)
    nominal = int(np.flatnonzero((offsets == 0.0) & (factors == 1.0))[0])
    held = tuple((tid, int(code)) for tid, code, rel in zip(tg.ids, encounter.situation, relevant, strict=True)
                 if rel and code)
    hazard_only = readonly(~relevant & (m.cpa_m < safe[None, :]).any(axis=0), bool)
    stage = stand_on_stage(np.where(relevant, encounter.situation, 0), encounter.cpa_m, encounter.tcpa_s, safe, params)
    memory_out = PlannerMemory(float(offsets[chosen]), float(factors[chosen]), held)
    return PlanResult(
        observation=observation, params=params, active=active, assessed=relevant, hazard_only=hazard_only,
        stand_on_stage=stage,
        course_ref_rad=float(course_ref),
        speed_ref_mps=own.route.speed_mps, course_offsets_rad=offsets, speed_factors=factors, costs=terms,
        total_cost=total, chosen_index=chosen, nominal_index=nominal, encounter=encounter, safe_distance_m=safe,
        measures=m, prediction=pred, targets_north_m=tn, targets_east_m=te, memory_in=memory_in,
        memory_out=memory_out)
