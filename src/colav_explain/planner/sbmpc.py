"""SB-MPC (Johansen et al. 2016) that keeps every candidate and every cost term.

*Decision space*: course offsets χ_ca × speed factors P (``SbmpcParams``), applied to the LOS autopilot's
references. *Prediction*: :mod:`colav_explain.planner.prediction`. *Cost terms*:
:mod:`colav_explain.planner.cost`. *Situation*: :mod:`colav_explain.planner.encounter`.

``plan`` is pure: the planner memory (the offsets chosen at the previous plan) comes in as an argument
and goes out in the result; parameters are never written to.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np
from numba import njit
from numpy.typing import NDArray

from colav_explain.planner import cost as costs
from colav_explain.planner import encounter as enc
from colav_explain.planner.cost import Measures
from colav_explain.planner.encounter import Encounter, stand_on_stage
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
    """(target id, situation code) of every assessed target: a situation, once classified, holds until
    the target is passed and clear (Rule 13(d) for overtaking; it also keeps give-way and stand-on roles
    from flickering when the range briefly opens during a maneuver)."""
    stand_on: tuple[tuple[str, int], ...] = ()
    """(target id, Rule 17 stage) of every assessed target past 17(a)(i): once the own ship may or must act,
    it does not go back to keeping course and speed because its own action opened the straight-line CPA."""
    changed_at_s: float = -math.inf
    """Time of the last change of the chosen offsets (the hold time of the switching cost runs from it)."""
    in_play: tuple[str, ...] = ()
    """Ids of the targets assessed or a hazard at the last plan: each stays in play (its hazard counted with the
    tail beyond the horizon, the planner active) until it is passed, so that slowing down or turning away, which
    moves the closest approach past the horizon, does not make it vanish and the planner fall back at once."""
    passed: tuple[str, ...] = ()
    """Ids of the targets passed and clear after being in play: such a target is not COLREG-assessed again, into a
    new situation, unless a new risk of collision develops (its straight-line track entering d_safe,i within
    ``risk_time_s``, Rule 7); a ship that has passed astern of a crosser and returns to its route is not
    overtaking it. Its hazard still counts in the collision term like any other target's."""


SLOWED = 0.9
"""Below this fraction of its route speed the own ship has slowed down (the vessel models keep speed in a turn)."""

NOMINAL_MEMORY = PlannerMemory()
"""The memory of a planner that has not manoeuvred (follows the autopilot)."""


@dataclass(frozen=True, slots=True, eq=False)
class PlanResult:
    """Everything one planning call produced; the explanation engine reads only this."""

    observation: Observation
    params: SbmpcParams
    active: bool
    """False when no target is assessed or a hazard and the last change of maneuver is ``hold_s`` old: the memory
    is reset and the nominal candidate is chosen."""
    assessed: NDArray[np.bool_]
    """(n_targets,) COLREG-assessed targets: a Rule 7 risk of collision (straight-line CPA clearance under
    d_close within risk_tcpa_s) or held from an earlier plan, within d_init and not yet passed."""
    hazard_only: NDArray[np.bool_]
    """(n_targets,) targets not COLREG-assessed that some candidate's prediction brings inside d_safe,i:
    counted in the collision term only."""
    stand_on_stage: NDArray[np.int64]
    """(n_targets,) Rule 17 stage code per target (``encounter.STAND_ON_STAGES``; 0 when not stand-on)."""
    costed_stand_on_stage: NDArray[np.int64]
    """(n_targets,) the Rule 17 stage the costs were computed with: ``stand_on_stage``, except that 17(a)(i) is
    lifted to 0 when the own ship acts anyway (a give-way duty to another target, a stand-on target past 17(a)(i),
    or keeping course and speed running into another target's hazard); the violation codes follow it."""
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
        return _find(self.course_offsets_rad, self.speed_factors, course_offset_rad, speed_factor)


@lru_cache(maxsize=8)
def candidate_grid(params: SbmpcParams) -> tuple[Array, Array]:
    """All (χ_ca, P) pairs: speed factors in the given order, course offsets inside each (read-only, shared)."""
    offsets = np.tile(np.asarray(params.course_offsets_rad, float), len(params.speed_factors))
    factors = np.repeat(np.asarray(params.speed_factors, float), len(params.course_offsets_rad))
    return readonly(offsets), readonly(factors)


def _find(offsets: Array, factors: Array, course_offset_rad: float, speed_factor: float) -> int | None:
    """Index of the candidate with these offsets (to 1e-9), or None."""
    hit = np.flatnonzero((np.abs(offsets - course_offset_rad) < 1e-9) & (np.abs(factors - speed_factor) < 1e-9))
    return int(hit[0]) if hit.size else None


def _choose(total: Array, offsets: Array, factors: Array) -> int:
    """Argmin of the total; exact ties go to the smaller |χ_ca|, then the higher P, then starboard."""
    order = np.lexsort((-offsets, -factors, np.abs(offsets), total))
    return int(order[0])


@dataclass(frozen=True, slots=True, eq=False)
class _Assessment:
    """The per-target quantities at the planning time that do not depend on the planner memory (one kernel call)."""

    encounter: Encounter
    """The situations as classified now (held situations not yet applied)."""
    contact_m: Array
    """Hull-contact distance (L_own + L_i) / 2."""
    safe_m: Array
    """d_safe,i."""
    entry_s: Array
    """When the straight-line track first comes within d_safe,i (0: inside, inf: never; Rule 17 stages)."""
    passed: NDArray[np.bool_]
    """Passed and clear: the range opening beyond d_safe,i."""
    near: NDArray[np.bool_]
    """Within d_init and not passed."""
    risk: NDArray[np.bool_]
    """A Rule 7 risk of collision: the range closing and the straight-line track within d_close + (d_safe,i −
    d_safe) of the own ship within ``risk_time_s``."""


@njit(cache=True)
def _entry_time_s(range_m: float, cpa_m: float, tcpa_s: float, speed_mps: float, ring_m: float) -> float:
    """When the straight-line track first comes within ``ring_m`` (0: inside now, inf: never); relative speed > 0."""
    if range_m <= ring_m:
        return 0.0
    if cpa_m >= ring_m:
        return np.inf
    return tcpa_s - np.sqrt(max(ring_m * ring_m - cpa_m * cpa_m, 0.0)) / speed_mps


@njit(cache=True)
def _assess_kernel(own_north_m: float, own_east_m: float, own_course_rad: float, own_speed_mps: float,
                   own_vn_mps: float, own_ve_mps: float, own_length_m: float, north_m: Array, east_m: Array,
                   course_rad: Array, speed_mps: Array, vn_mps: Array, ve_mps: Array, length_m: Array,
                   d_safe_m: float, domain_lengths: float, d_close_m: float, risk_time_s: float, d_init_m: float,
                   moving_speed_mps: float, head_on_angle_rad: float,
                   overtaking_angle_rad: float) -> tuple[NDArray[np.int64], Array, Array, NDArray[np.bool_]]:
    """Situations and the rows of :class:`_Assessment` for every target.

    Returns the situation codes, their (6, n) geometry (``encounter._classify_kernel``), the (3, n) contact
    distance, d_safe,i and entry time into d_safe,i, and the (3, n) passed, near and risk flags.
    """
    situation, geometry = enc._classify_kernel(own_north_m, own_east_m, own_course_rad, own_speed_mps, north_m, east_m,
                                               course_rad, speed_mps, moving_speed_mps, head_on_angle_rad,
                                               overtaking_angle_rad)
    n = north_m.shape[0]
    rings = np.empty((3, n))
    flags = np.empty((3, n), dtype=np.bool_)
    for i in range(n):
        rng, cpa, tcpa = geometry[0, i], geometry[4, i], geometry[5, i]
        contact = 0.5 * (own_length_m + length_m[i])
        safe = max(d_safe_m, domain_lengths * length_m[i]) + contact
        dvn, dve = vn_mps[i] - own_vn_mps, ve_mps[i] - own_ve_mps
        speed = max(np.hypot(dvn, dve), 1e-9)
        entry = _entry_time_s(rng, cpa, tcpa, speed, safe)
        risk_entry = _entry_time_s(rng, cpa, tcpa, speed, safe + d_close_m - d_safe_m)
        passed = tcpa <= 0.0 and rng > safe
        rings[0, i], rings[1, i], rings[2, i] = contact, safe, entry
        flags[0, i], flags[1, i] = passed, rng < d_init_m and not passed
        flags[2, i] = tcpa > 0.0 and risk_entry <= risk_time_s + enc.TIE_S
    return situation, geometry, rings, flags


def _assess(observation: Observation, params: SbmpcParams) -> _Assessment:
    """Classify every target and measure its distances and straight-line entry times (one compiled call).

    d_safe,i = max(d_safe, target_domain_lengths L_i) + (L_own + L_i) / 2: the clearance between hull ends is
    the own ship's safety distance, or the target's own domain abeam when that is larger (a big ship).
    """
    own, tg = observation.own, observation.targets
    vn, ve = tg.velocity()
    own_vn, own_ve = own.speed_mps * np.cos(own.course_rad), own.speed_mps * np.sin(own.course_rad)

    def f64(a: Array) -> Array:
        return np.ascontiguousarray(a, dtype=np.float64).reshape(-1)

    situation, geometry, rings, flags = _assess_kernel(
        float(own.north_m), float(own.east_m), float(own.course_rad), float(own.speed_mps), float(own_vn),
        float(own_ve), float(own.model.length_m), f64(tg.north_m), f64(tg.east_m), f64(tg.course_rad),
        f64(tg.speed_mps), f64(vn), f64(ve), f64(tg.length_m), float(params.d_safe_m),
        float(params.target_domain_lengths), float(params.d_close_m), float(params.risk_time_s),
        float(params.d_init_m), float(params.moving_speed_mps), float(params.head_on_angle_rad),
        float(params.overtaking_angle_rad))
    for a in (situation, geometry, rings, flags):
        a.setflags(write=False)
    rng, brg, rel, aspect, cpa, tcpa = geometry
    return _Assessment(Encounter(situation, rng, brg, rel, aspect, cpa, tcpa), rings[0], rings[1], rings[2],
                       flags[0], flags[1], flags[2])


def _encounter(observation: Observation, a: _Assessment, memory: PlannerMemory,
               params: SbmpcParams) -> tuple[Encounter, NDArray[np.bool_], NDArray[np.bool_]]:
    """The encounter (held situations applied), the COLREG-assessed targets and the passed ones held back.

    The third mask marks the passed targets kept from assessment only by the hysteresis (``PlannerMemory.passed``:
    a Rule 7 risk, but no new one).
    """
    tg = observation.targets
    encounter = a.encounter
    held = dict(memory.situations)
    was_held = np.array([tid in held for tid in tg.ids], dtype=bool)
    # situation hysteresis: a target passed after being in play needs a new risk of collision (its track entering
    # d_safe,i itself, not the wider Rule 7 ring) to be assessed again
    new_risk = (encounter.tcpa_s > 0.0) & (a.entry_s <= params.risk_time_s + enc.TIE_S)
    was_passed = np.array([tid in memory.passed for tid in tg.ids], dtype=bool)
    candidate = a.near & (a.risk | was_held) & (~was_passed | new_risk)
    if held:
        codes = encounter.situation.tolist()
        situation = np.array([held.get(tid, 0) or code if candidate[i] else code
                              for i, (tid, code) in enumerate(zip(tg.ids, codes, strict=True))], dtype=np.int64)
        situation.setflags(write=False)
        encounter = replace(encounter, situation=situation)
    kept_passed = a.near & a.risk & was_passed & ~new_risk
    return encounter, readonly(candidate & (encounter.situation != enc.NONE), bool), readonly(kept_passed, bool)


def _passed_and_clear(observation: Observation, a: _Assessment, params: SbmpcParams) -> NDArray[np.bool_]:
    """Passed (range opening beyond d_safe,i) and clear; when the own ship has slowed, also at its route speed.

    Below ``SLOWED`` of the route speed, the straight-line track of the own ship from here on the autopilot's course
    at U_ref must not bring the target inside d_safe,i within ``risk_time_s`` (the return test of the prediction,
    item 10 of docs/planner.md): a slower vessel ahead whose range opens only because the own ship has stopped is
    not passed (Rule 13(d): "finally past and clear").
    """
    own, tg = observation.own, observation.targets
    if not a.passed.any() or own.speed_mps >= SLOWED * own.route.speed_mps:
        return a.passed
    course_ref, _ = guide(own.route, own.north_m, own.east_m, own.leg_index)
    vn, ve = tg.velocity()
    wn = vn - own.route.speed_mps * math.cos(float(course_ref))
    we = ve - own.route.speed_mps * math.sin(float(course_ref))
    pn, pe = tg.north_m - own.north_m, tg.east_m - own.east_m
    w2 = wn * wn + we * we
    t = np.clip(-(pn * wn + pe * we) / np.maximum(w2, 1e-12), 0.0, params.risk_time_s)
    clear = np.hypot(pn + wn * t, pe + we * t) > a.safe_m
    return readonly(a.passed & clear, bool)


def _held_in_play(observation: Observation, a: _Assessment, memory: PlannerMemory,
                  passed: NDArray[np.bool_]) -> NDArray[np.bool_]:
    """Targets in play at the last plan and not yet passed and clear (``PlannerMemory.in_play``)."""
    held = set(memory.in_play)
    return readonly(np.array([tid in held for tid in observation.targets.ids], dtype=bool) & ~passed, bool)


def _recent_change(observation: Observation, memory: PlannerMemory, params: SbmpcParams) -> bool:
    """Whether the offsets in force were changed less than ``hold_s`` ago (the planner stays active meanwhile)."""
    return observation.time_s - memory.changed_at_s < params.hold_s - 1e-9


def _may_come_close(observation: Observation, params: SbmpcParams, safe: Array) -> NDArray[np.bool_]:
    """Targets that some candidate could bring inside d_safe,i within the horizon (a cheap superset).

    The own ship stays within max(U, U_ref) t of where it is (speed commands are at most U_ref); a target
    that never comes that close cannot be a hazard for any candidate.
    """
    own, tg = observation.own, observation.targets
    t = np.linspace(0.0, params.horizon_s, 61)
    vn, ve = tg.velocity()
    reach = 1.05 * max(own.speed_mps, own.route.speed_mps) * t + params.prediction_step_s * own.speed_mps
    dn = tg.north_m[:, None] + vn[:, None] * t[None, :] - own.north_m
    de = tg.east_m[:, None] + ve[:, None] * t[None, :] - own.east_m
    return np.asarray((np.hypot(dn, de) - reach[None, :] < safe[:, None]).any(axis=1), dtype=bool)


def is_active(observation: Observation, params: SbmpcParams, memory: PlannerMemory | None = None) -> bool:
    """Whether the planner may be active: a target assessed, or one that could come inside d_safe,i.

    When this is False, :func:`plan` is inactive too and chooses the nominal candidate (a superset test).
    """
    memory = memory or NOMINAL_MEMORY
    a = _assess(observation, params)
    _, assessed, kept_passed = _encounter(observation, a, memory, params)
    # a passed target kept from assessment only by the memory keeps the planner running, so the memory is kept
    return bool(assessed.any() or kept_passed.any() or _recent_change(observation, memory, params)
                or _held_in_play(observation, a, memory, _passed_and_clear(observation, a, params)).any()
                or _may_come_close(observation, params, a.safe_m).any())


def _stand_on_stages(observation: Observation, encounter: Encounter, assessed: NDArray[np.bool_], a: _Assessment,
                     memory: PlannerMemory, params: SbmpcParams) -> NDArray[np.int64]:
    """Rule 17 stage per target, never going back from 17(a)(ii)/(b) once reached (held in memory).

    The action points are times before the straight-line track enters d_safe,i (not before the CPA): a slow
    overtaker, or a big target with a large domain, is inside the own ship's safety distance long before its CPA.
    """
    stage = stand_on_stage(np.where(assessed, encounter.situation, 0), encounter.cpa_m, a.entry_s, a.safe_m, params)
    if not memory.stand_on:
        return stage
    held = dict(memory.stand_on)
    before = np.array([held.get(tid, 0) for tid in observation.targets.ids], dtype=np.int64)
    out = np.where(stage != enc.STAND_ON_NONE, np.maximum(stage, before), stage)
    return readonly(out, np.int64)


def _with_tail(m: Measures) -> Measures:
    """Every target's hazard, with the straight-line tail beyond the horizon where that is larger.

    The planner counts the tails once some target is in play (COLREG-assessed, inside d_safe,i within the horizon
    for some candidate, or held in play): whether it acts is still decided within the horizon, but a candidate
    that merely postpones a closest approach past the horizon is no longer clear (``planner.cpa``).
    """
    tail = m.tail_hazard > m.hazard
    if not tail.any():
        return m
    hazard = np.where(tail, m.tail_hazard, m.hazard)
    hazard_time = np.where(tail, m.tail_hazard_time_s, m.hazard_time_s)
    hazard.setflags(write=False)
    hazard_time.setflags(write=False)
    return replace(m, hazard=hazard, hazard_time_s=hazard_time)


def _stand_on_hazard(m: Measures, stage: NDArray[np.int64], keep_index: int) -> Measures:
    """Rule 17(a)(i): a stand-on target's hazard counts only where a candidate makes it worse than standing on.

    While the give-way vessel still has room to act, the straight-line prediction of the target (which
    assumes it will not act) is the give-way vessel's problem; the own ship answers only for the risk its
    own maneuver adds: max(0, H_k,i − H_keep,i), ``keep_index`` being the candidate that keeps course and speed.
    """
    keep = stage == enc.STAND_ON_KEEP
    if not keep.any():
        return m
    worse = m.hazard - m.hazard[keep_index][None, :]
    worse = np.where(worse > 1e-9 * m.hazard[keep_index][None, :], worse, 0.0)  # rounding of equal hazards is 0
    hazard = np.where(keep[None, :], worse, m.hazard)
    hazard_time = np.where(hazard > 0.0, m.hazard_time_s, np.nan)
    hazard.setflags(write=False)
    hazard_time.setflags(write=False)
    return replace(m, hazard=hazard, hazard_time_s=hazard_time)


def plan(observation: Observation, memory: PlannerMemory, params: SbmpcParams) -> PlanResult:
    """Evaluate every candidate behaviour and choose the cheapest (see module docstring)."""
    own, tg = observation.own, observation.targets
    assessment = _assess(observation, params)
    contact, safe = assessment.contact_m, assessment.safe_m
    encounter, assessed, _ = _encounter(observation, assessment, memory, params)
    stage = _stand_on_stages(observation, encounter, assessed, assessment, memory, params)
    vn, ve = tg.velocity()
    offsets, factors = candidate_grid(params)
    nominal = int(np.flatnonzero((offsets == 0.0) & (factors == 1.0))[0])
    # Rule 17(a)(i) "keep course and speed": hold the offsets in force (none: follow the autopilot, the route and
    # its speed); a maneuver already under way for another target is kept, not dropped towards the give-way vessel
    in_force_index = _find(offsets, factors, memory.course_offset_rad, memory.speed_factor)
    keep = nominal if in_force_index is None else in_force_index
    maneuvering = readonly((offsets != offsets[keep]) | (factors != factors[keep]), bool)
    course_ref, leg_array = guide(own.route, own.north_m, own.east_m, own.leg_index)
    leg = int(leg_array)
    everyone = readonly(np.ones(tg.count, dtype=bool), bool)

    def predict(answered: NDArray[np.bool_], earlier: OwnPrediction | None = None) -> OwnPrediction:
        # the offset is held until the answered targets are passed along each candidate's prediction
        return predict_own(own.north_m, own.east_m, own.course_rad, own.speed_mps, leg, own.route, own.model,
                           offsets, factors, tg.north_m, tg.east_m, vn, ve, safe, params, answered, earlier)

    def measured(cost_stage: NDArray[np.int64]) -> Measures:
        return costs.measure(pred, tn, te, vn, ve, tg.course_rad, safe, contact, everyone, encounter, own.course_rad,
                             offsets, params, assessed, cost_stage, maneuvering, own.route.speed_mps)

    def with_tails(m: Measures, cost_stage: NDArray[np.int64]) -> Measures:
        # once the planner acts, it weighs every target's whole passing, the tail included
        in_play = assessed | (m.hazard > 0.0).any(axis=0) | held_in_play
        return _stand_on_hazard(_with_tail(m) if in_play.any() else m, cost_stage, keep)

    # Rule 17(a)(i) binds only while the own ship is stand-on to every target it answers: a give-way duty to
    # another assessed target, a stand-on target past 17(a)(i), or a hazard from another target that keeping
    # course and speed runs into means it acts anyway (it still must not turn to port for a port-side vessel,
    # Rule 17(c)); then every target's full hazard counts
    sit = encounter.situation
    give_way_duty = assessed & ((sit == enc.HEAD_ON) | (sit == enc.OVERTAKING) | (sit == enc.CROSSING_GIVE_WAY))
    acting = bool(give_way_duty.any() or (stage > enc.STAND_ON_KEEP).any())
    cost_stage = readonly(np.where(acting & (stage == enc.STAND_ON_KEEP), enc.STAND_ON_NONE, stage), np.int64)
    passed_clear = _passed_and_clear(observation, assessment, params)
    held_in_play = _held_in_play(observation, assessment, memory, passed_clear)
    pred = predict(assessed)
    tn, te = predict_targets(tg.north_m, tg.east_m, vn, ve, pred.time_s)
    tn.setflags(write=False)
    te.setflags(write=False)
    m = measured(cost_stage)
    # every target in play holds the maneuver, the ones seen only through the tail beyond the horizon included: they
    # are in play at the next plan (memory), and a maneuver that returned before them would be dropped then
    seen = (m.hazard > 0.0).any(axis=0) | held_in_play
    hazards = ((_with_tail(m) if (assessed | seen).any() else m).hazard > 0.0).any(axis=0) | held_in_play
    if (hazards & ~assessed).any():  # hazard-only targets also hold the maneuver until they are passed
        pred = predict(assessed | hazards, pred)
        m = measured(cost_stage)
    judged = with_tails(m, cost_stage)
    kept_into = (judged.hazard[keep] > 0.0) & (cost_stage != enc.STAND_ON_KEEP)
    if not acting and (cost_stage == enc.STAND_ON_KEEP).any() and kept_into.any():
        cost_stage = readonly(np.where(stage == enc.STAND_ON_KEEP, enc.STAND_ON_NONE, stage), np.int64)
        # the same predictions and CPAs judged again: only the violations and transitions change
        judged = with_tails(costs.rejudge(m, encounter, contact, offsets, params, assessed, cost_stage, maneuvering),
                            cost_stage)
    m = judged
    hazard_only = readonly(~assessed & (m.hazard > 0.0).any(axis=0), bool)
    # a hazard-only target on a collision course (straight-line CPA inside the Rule 7 ring d_close,i) that only the
    # time window keeps from assessment: a port turn towards it is judged (Rule 14(a), 17(c)); a clear passing is not
    on_course = hazard_only & (encounter.cpa_m < safe + params.d_close_m - params.d_safe_m)
    m = costs.with_port_turns_against(m, on_course, encounter.situation, encounter.relative_bearing_rad, offsets)
    m = costs.without_side_switches_far_astern(m, encounter.range_m >= safe + params.d_close_m - params.d_safe_m,
                                               encounter.situation)
    recent = _recent_change(observation, memory, params)
    active = bool(assessed.any() or hazard_only.any() or recent)
    memory_in = memory if active else NOMINAL_MEMORY
    in_force = active and (memory_in.course_offset_rad != 0.0 or memory_in.speed_factor != 1.0 or recent)
    # Rule 8(e): a speed reduction is kept only while necessary; at the plan where a target in play is first passed
    # and clear, the next action (resuming speed, with an alteration if another vessel needs one) is chosen afresh
    released = memory_in.speed_factor < 1.0 and any(g and tid in memory.in_play and tid not in memory.passed
                                                     for tid, g in zip(tg.ids, passed_clear, strict=True))
    switch = params.recent_switch_cost if recent else (0.0 if released else params.switch_cost)
    terms = {
        "collision": costs.collision_cost(m),
        "colregs": costs.colregs_cost(m, encounter.situation, params),
        "transition": costs.transition_cost(m, params),
        "speed_deviation": costs.speed_deviation_cost(factors, params),
        "course_deviation": costs.course_deviation_cost(offsets, params),
        "speed_change": costs.speed_change_cost(factors, memory_in.speed_factor, params, offsets,
                                                memory_in.course_offset_rad, switch if in_force else 0.0),
        "course_change": costs.course_change_cost(offsets, memory_in.course_offset_rad, params,
                                                  switch if in_force else 0.0),
    }
    total = np.zeros(offsets.shape[0])
    for name in costs.COST_NAMES:
        terms[name] = readonly(terms[name])
        total = total + terms[name]
    total.setflags(write=False)
    chosen = _choose(total, offsets, factors)
    held = tuple((tid, int(code)) for tid, code, a in zip(tg.ids, encounter.situation, assessed, strict=True)
                 if a and code)
    held_stages = tuple((tid, int(s)) for tid, s, a in zip(tg.ids, stage, assessed, strict=True)
                        if a and s > enc.STAND_ON_KEEP)
    # a change from the offsets in force, the return to the route at an inactive plan included (the hold time then
    # runs from the return, so a new maneuver does not follow it within hold_s unless collision-grade)
    changed = offsets[chosen] != memory.course_offset_rad or factors[chosen] != memory.speed_factor
    # passed after being in play (or passed before and not assessed again); kept through an inactive plan
    was_in_play = set(memory.in_play) | set(dict(memory.situations))
    passed = tuple(tid for tid, a, g in zip(tg.ids, assessed, passed_clear, strict=True)
                   if not a and (tid in memory.passed or (g and tid in was_in_play)))
    memory_out = PlannerMemory(float(offsets[chosen]), float(factors[chosen]), held, held_stages,
                               observation.time_s if changed else memory_in.changed_at_s,
                               tuple(tid for tid, a, h in zip(tg.ids, assessed, hazard_only, strict=True) if a or h),
                               passed)
    return PlanResult(
        observation=observation, params=params, active=active, assessed=assessed, hazard_only=hazard_only,
        stand_on_stage=stage, costed_stand_on_stage=cost_stage,
        course_ref_rad=float(course_ref),
        speed_ref_mps=own.route.speed_mps, course_offsets_rad=offsets, speed_factors=factors, costs=terms,
        total_cost=total, chosen_index=chosen, nominal_index=nominal, encounter=encounter, safe_distance_m=safe,
        measures=m, prediction=pred, targets_north_m=tn, targets_east_m=te, memory_in=memory_in,
        memory_out=memory_out)
