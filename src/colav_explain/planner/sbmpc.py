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
from colav_explain.planner.encounter import Encounter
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


def candidate_grid(params: SbmpcParams) -> tuple[Array, Array, int]:
    """All (χ_ca, P) pairs and the index of the nominal candidate (χ_ca = 0, P = 1).

    Speed factors in the given order, course offsets inside each (read-only arrays, shared between calls).
    """
    return _grid(params.course_offsets_rad, params.speed_factors)


@lru_cache(maxsize=8)
def _grid(course_offsets_rad: tuple[float, ...], speed_factors: tuple[float, ...]) -> tuple[Array, Array, int]:
    """:func:`candidate_grid`, cached on the two tuples (a pure function; hashing them is cheaper than the params)."""
    offsets = np.tile(np.asarray(course_offsets_rad, float), len(speed_factors))
    factors = np.repeat(np.asarray(speed_factors, float), len(course_offsets_rad))
    return readonly(offsets), readonly(factors), int(np.flatnonzero((offsets == 0.0) & (factors == 1.0))[0])


@lru_cache(maxsize=64)
def _leaving(course_offsets_rad: tuple[float, ...], speed_factors: tuple[float, ...], keep: int) -> NDArray[np.bool_]:
    """(k,) the candidates whose offsets differ from candidate ``keep``'s (read-only, cached: a pure function)."""
    offsets, factors, _ = _grid(course_offsets_rad, speed_factors)
    return readonly((offsets != offsets[keep]) | (factors != factors[keep]), bool)


@lru_cache(maxsize=64)
def _all(n: int) -> NDArray[np.bool_]:
    """(n,) read-only True (cached)."""
    return readonly(np.ones(n, dtype=bool), bool)


@njit(cache=True)
def _index(offsets: Array, factors: Array, course_offset_rad: float, speed_factor: float) -> int:
    """Index of the first candidate with these offsets (to 1e-9), or −1."""
    for k in range(offsets.shape[0]):
        if abs(offsets[k] - course_offset_rad) < 1e-9 and abs(factors[k] - speed_factor) < 1e-9:
            return k
    return -1


def _find(offsets: Array, factors: Array, course_offset_rad: float, speed_factor: float) -> int | None:
    """Index of the candidate with these offsets (to 1e-9), or None."""
    k = _index(offsets, factors, float(course_offset_rad), float(speed_factor))
    return None if k < 0 else k


@njit(cache=True)
def _choose(total: Array, offsets: Array, factors: Array) -> int:
    """Argmin of the total; exact ties go to the smaller |χ_ca|, then the higher P, then starboard, then the first."""
    best = 0
    for k in range(1, total.shape[0]):
        if (total[k], abs(offsets[k]), -factors[k], -offsets[k]) < (total[best], abs(offsets[best]), -factors[best],
                                                                     -offsets[best]):
            best = k
    return best


@dataclass(frozen=True, slots=True, eq=False)
class _Assessment:
    """The per-target quantities at the planning time, the planner memory applied (one kernel call)."""

    encounter: Encounter
    """The situations, a held situation kept for a target still in play (``PlannerMemory.situations``)."""
    contact_m: Array
    """Hull-contact distance (L_own + L_i) / 2."""
    safe_m: Array
    """d_safe,i."""
    passed: NDArray[np.bool_]
    """Passed and clear: the range opening beyond d_safe,i."""
    assessed: NDArray[np.bool_]
    """COLREG-assessed: a Rule 7 risk of collision (the range closing and the straight-line track within d_close +
    (d_safe,i − d_safe) of the own ship within ``risk_time_s``) or a held situation, within d_init, not passed
    and, when passed after being in play (``PlannerMemory.passed``), a new risk of collision (its track entering
    d_safe,i itself within ``risk_time_s``, not the wider Rule 7 ring), and a situation."""
    kept_passed: NDArray[np.bool_]
    """The passed targets kept from assessment only by that hysteresis (a Rule 7 risk, but no new one)."""
    passed_clear: NDArray[np.bool_]
    """Passed and clear (:func:`_passed_and_clear`): ``passed``, and when the own ship has slowed, also at its route
    speed."""
    held_in_play: NDArray[np.bool_]
    """In play at the last plan (``PlannerMemory.in_play``) and not yet passed and clear."""
    stage: NDArray[np.int64]
    """Rule 17 stage per assessed target (``encounter.stand_on_stage``), never going back from 17(a)(ii)/(b) once
    reached (``PlannerMemory.stand_on``)."""
    cost_stage: NDArray[np.int64]
    """The stage the costs are computed with first: 17(a)(i) lifted to none when the own ship acts anyway (a
    give-way duty to an assessed target, or a stand-on target past 17(a)(i))."""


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
                   held_situation: NDArray[np.int64], held_stage: NDArray[np.int64], was_passed: NDArray[np.bool_],
                   was_in_play: NDArray[np.bool_], d_safe_m: float, domain_lengths: float, d_close_m: float,
                   risk_time_s: float, d_init_m: float, moving_speed_mps: float, head_on_angle_rad: float,
                   overtaking_angle_rad: float, may_act_s: float,
                   must_act_s: float) -> tuple[NDArray[np.int64], Array, Array, NDArray[np.bool_]]:
    """The rows of :class:`_Assessment` for every target (``held_situation`` −1: none held).

    Returns the (3, n) situation, stage and costed stage codes, the (6, n) geometry
    (``encounter._classify_kernel``), the (2, n) contact distance and d_safe,i, and the (4, n) passed, assessed,
    kept-passed and held-in-play flags.
    """
    situation, geometry = enc._classify_kernel(own_north_m, own_east_m, own_course_rad, own_speed_mps, north_m, east_m,
                                               course_rad, speed_mps, moving_speed_mps, head_on_angle_rad,
                                               overtaking_angle_rad)
    n = north_m.shape[0]
    codes = np.empty((3, n), dtype=np.int64)
    rings = np.empty((2, n))
    flags = np.empty((4, n), dtype=np.bool_)
    for i in range(n):
        rng, cpa, tcpa = geometry[0, i], geometry[4, i], geometry[5, i]
        contact = 0.5 * (own_length_m + length_m[i])
        safe = max(d_safe_m, domain_lengths * length_m[i]) + contact
        dvn, dve = vn_mps[i] - own_vn_mps, ve_mps[i] - own_ve_mps
        speed = max(np.hypot(dvn, dve), 1e-9)
        entry = _entry_time_s(rng, cpa, tcpa, speed, safe)
        risk_entry = _entry_time_s(rng, cpa, tcpa, speed, safe + d_close_m - d_safe_m)
        passed = tcpa <= 0.0 and rng > safe
        near = rng < d_init_m and not passed
        risk = tcpa > 0.0 and risk_entry <= risk_time_s + enc.TIE_S
        # situation hysteresis: a target passed after being in play needs a new risk of collision (its track
        # entering d_safe,i itself, not the wider Rule 7 ring) to be assessed again
        new_risk = tcpa > 0.0 and entry <= risk_time_s + enc.TIE_S
        held = held_situation[i]
        candidate = near and (risk or held >= 0) and (not was_passed[i] or new_risk)
        code = situation[i]
        if candidate and held > 0:
            code = held
        assessed = candidate and code != enc.NONE
        stage = enc.stand_on_stage(code if assessed else enc.NONE, cpa, entry, safe, may_act_s, must_act_s)
        if stage != enc.STAND_ON_NONE:
            stage = max(stage, held_stage[i])
        codes[0, i], codes[1, i] = code, stage
        rings[0, i], rings[1, i] = contact, safe
        flags[0, i], flags[1, i] = passed, assessed
        flags[2, i] = near and risk and was_passed[i] and not new_risk
        flags[3, i] = was_in_play[i] and not passed
    # Rule 17(a)(i) binds only while the own ship is stand-on to every target it answers: a give-way duty to
    # another assessed target or a stand-on target past 17(a)(i) means it acts anyway (it still must not turn to
    # port for a port-side vessel, Rule 17(c)); then every target's full hazard counts
    acting = False
    for i in range(n):
        code = codes[0, i]
        give_way = code == enc.HEAD_ON or code == enc.OVERTAKING or code == enc.CROSSING_GIVE_WAY
        acting = acting or (flags[1, i] and give_way) or codes[1, i] > enc.STAND_ON_KEEP
    for i in range(n):
        codes[2, i] = enc.STAND_ON_NONE if acting and codes[1, i] == enc.STAND_ON_KEEP else codes[1, i]
    return codes, geometry, rings, flags


def _assess(observation: Observation, memory: PlannerMemory, params: SbmpcParams, vn_mps: Array,
            ve_mps: Array) -> _Assessment:
    """Classify every target, measure its distances and apply the planner memory (one compiled call).

    d_safe,i = max(d_safe, target_domain_lengths L_i) + (L_own + L_i) / 2: the clearance between hull ends is
    the own ship's safety distance, or the target's own domain abeam when that is larger (a big ship). The
    action points of Rule 17 are times before the straight-line track enters d_safe,i (not before the CPA): a
    slow overtaker, or a big target with a large domain, is inside the own ship's safety distance long before
    its CPA. ``vn_mps``, ``ve_mps``: the targets' velocities (``TargetStates.velocity``).
    """
    own, tg = observation.own, observation.targets
    own_vn, own_ve = own.speed_mps * np.cos(own.course_rad), own.speed_mps * np.sin(own.course_rad)
    situations, stages = dict(memory.situations), dict(memory.stand_on)
    passed, in_play = set(memory.passed), set(memory.in_play)
    was_in_play = np.array([tid in in_play for tid in tg.ids], dtype=np.bool_)

    def f64(a: Array) -> Array:
        return np.ascontiguousarray(a, dtype=np.float64)

    codes, geometry, rings, flags = _assess_kernel(
        float(own.north_m), float(own.east_m), float(own.course_rad), float(own.speed_mps), float(own_vn),
        float(own_ve), float(own.model.length_m), f64(tg.north_m), f64(tg.east_m), f64(tg.course_rad),
        f64(tg.speed_mps), f64(vn_mps), f64(ve_mps), f64(tg.length_m),
        np.array([situations.get(tid, -1) for tid in tg.ids], dtype=np.int64),
        np.array([stages.get(tid, 0) for tid in tg.ids], dtype=np.int64),
        np.array([tid in passed for tid in tg.ids], dtype=np.bool_),
        was_in_play, float(params.d_safe_m),
        float(params.target_domain_lengths), float(params.d_close_m), float(params.risk_time_s),
        float(params.d_init_m), float(params.moving_speed_mps), float(params.head_on_angle_rad),
        float(params.overtaking_angle_rad), float(params.stand_on_may_act_tcpa_s),
        float(params.stand_on_must_act_tcpa_s))
    costs.frozen(codes, geometry, rings, flags)
    rng, brg, rel, aspect, cpa, tcpa = geometry
    passed_now, held_in_play = flags[0], flags[3]
    passed_clear = _passed_and_clear(observation, passed_now, rings[1], vn_mps, ve_mps, params)
    if passed_clear is not passed_now:  # a target passed only because the own ship slowed stays in play
        held_in_play = readonly(held_in_play | (was_in_play & passed_now & ~passed_clear), bool)
    return _Assessment(Encounter(codes[0], rng, brg, rel, aspect, cpa, tcpa), rings[0], rings[1], passed_now, flags[1],
                       flags[2], passed_clear, held_in_play, codes[1], codes[2])


def _passed_and_clear(observation: Observation, passed: NDArray[np.bool_], safe_m: Array, vn_mps: Array,
                      ve_mps: Array, params: SbmpcParams) -> NDArray[np.bool_]:
    """Passed (range opening beyond d_safe,i) and clear; when the own ship has slowed, also at its route speed.

    Below ``SLOWED`` of the route speed, the straight-line track of the own ship from here on the autopilot's course
    at U_ref must not bring the target inside d_safe,i within ``risk_time_s`` (the return test of the prediction,
    item 10 of docs/planner.md): a slower vessel ahead whose range opens only because the own ship has stopped is
    not passed (Rule 13(d): "finally past and clear"). Returns ``passed`` itself when nothing changes.
    """
    own, tg = observation.own, observation.targets
    if not passed.any() or own.speed_mps >= SLOWED * own.route.speed_mps:
        return passed
    course_ref, _ = guide(own.route, own.north_m, own.east_m, own.leg_index)
    wn = vn_mps - own.route.speed_mps * math.cos(float(course_ref))
    we = ve_mps - own.route.speed_mps * math.sin(float(course_ref))
    pn, pe = tg.north_m - own.north_m, tg.east_m - own.east_m
    w2 = wn * wn + we * we
    t = np.clip(-(pn * wn + pe * we) / np.maximum(w2, 1e-12), 0.0, params.risk_time_s)
    clear = np.hypot(pn + wn * t, pe + we * t) > safe_m
    return readonly(passed & clear, bool)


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
    a = _assess(observation, memory, params, *observation.targets.velocity())
    # a passed target kept from assessment only by the memory keeps the planner running, so the memory is kept
    return bool(a.assessed.any() or a.kept_passed.any() or _recent_change(observation, memory, params)
                or a.held_in_play.any() or _may_come_close(observation, params, a.safe_m).any())


@njit(cache=True)
def _judge_hazards(hazard: Array, hazard_time_s: Array, tail_hazard: Array, tail_time_s: Array,
                   in_play: NDArray[np.bool_], stand_on_keep: NDArray[np.bool_],
                   keep_index: int) -> tuple[Array, NDArray[np.bool_]]:
    """The hazards the costs count, as a (2, k, i) block (hazard, its time in s), and (2, i) flags per target.

    1. The tails: once some target is in play (``in_play``: COLREG-assessed or held in play, or inside d_safe,i
       within the horizon for some candidate), every target's hazard is the straight-line tail beyond the horizon
       where that is larger: whether the planner acts is still decided within the horizon, but a candidate that
       merely postpones a closest approach past the horizon is no longer clear (``planner.cpa``).
    2. Rule 17(a)(i) (``stand_on_keep`` targets): a stand-on target's hazard counts only where a candidate makes
       it worse than standing on. While the give-way vessel still has room to act, the straight-line prediction
       of the target (which assumes it will not act) is the give-way vessel's problem; the own ship answers only
       for the risk its own maneuver adds: max(0, H_k,i − H_keep,i), ``keep_index`` being the candidate that
       keeps course and speed (a difference within 1e-9 of H_keep,i, rounding of equal hazards, is 0). The
       hazard time is then nan wherever the hazard is 0.

    The flags: some candidate's counted hazard is positive; the keeping candidate's is.
    """
    n_cand, n_targets = hazard.shape
    out = np.empty((2, n_cand, n_targets))
    flags = np.zeros((2, n_targets), dtype=np.bool_)
    tails = False
    for i in range(n_targets):
        tails = tails or in_play[i]
        for k in range(n_cand):
            tails = tails or hazard[k, i] > 0.0
    any_keep = False
    for i in range(n_targets):
        any_keep = any_keep or stand_on_keep[i]
    for k in range(n_cand):
        for i in range(n_targets):
            tail = tails and tail_hazard[k, i] > hazard[k, i]
            out[0, k, i] = tail_hazard[k, i] if tail else hazard[k, i]
            out[1, k, i] = tail_time_s[k, i] if tail else hazard_time_s[k, i]
    if any_keep:
        for i in range(n_targets):
            if not stand_on_keep[i]:
                continue
            kept = out[0, keep_index, i]
            for k in range(n_cand):
                worse = out[0, k, i] - kept
                out[0, k, i] = worse if worse > 1e-9 * kept else 0.0
        for k in range(n_cand):
            for i in range(n_targets):
                if not out[0, k, i] > 0.0:
                    out[1, k, i] = np.nan
    for i in range(n_targets):
        flags[1, i] = out[0, keep_index, i] > 0.0
        for k in range(n_cand):
            flags[0, i] = flags[0, i] or out[0, k, i] > 0.0
    return out, flags


def _judged(m: Measures, in_play: NDArray[np.bool_], stand_on_keep: NDArray[np.bool_],
            keep_index: int) -> tuple[Measures, NDArray[np.bool_], NDArray[np.bool_]]:
    """The measures with the hazards the costs count (:func:`_judge_hazards`) and its two flags per target."""
    block, flags = costs.frozen(*_judge_hazards(m.hazard, m.hazard_time_s, m.tail_hazard, m.tail_hazard_time_s,
                                                in_play, stand_on_keep, keep_index))
    return replace(m, hazard=block[0], hazard_time_s=block[1]), flags[0], flags[1]


def plan(observation: Observation, memory: PlannerMemory, params: SbmpcParams) -> PlanResult:
    """Evaluate every candidate behaviour and choose the cheapest (see module docstring)."""
    own, tg = observation.own, observation.targets
    vn, ve = tg.velocity()
    assessment = _assess(observation, memory, params, vn, ve)
    contact, safe = assessment.contact_m, assessment.safe_m
    encounter, assessed, stage = assessment.encounter, assessment.assessed, assessment.stage
    offsets, factors, nominal = candidate_grid(params)
    # Rule 17(a)(i) "keep course and speed": hold the offsets in force (none: follow the autopilot, the route and
    # its speed); a maneuver already under way for another target is kept, not dropped towards the give-way vessel
    in_force_index = _find(offsets, factors, memory.course_offset_rad, memory.speed_factor)
    keep = nominal if in_force_index is None else in_force_index
    maneuvering = _leaving(params.course_offsets_rad, params.speed_factors, keep)
    course_ref, leg_array = guide(own.route, own.north_m, own.east_m, own.leg_index)
    leg = int(leg_array)
    everyone = _all(tg.count)

    def predict(answered: NDArray[np.bool_], earlier: OwnPrediction | None = None) -> OwnPrediction:
        # the offset is held until the answered targets are passed along each candidate's prediction
        return predict_own(own.north_m, own.east_m, own.course_rad, own.speed_mps, leg, own.route, own.model,
                           offsets, factors, tg.north_m, tg.east_m, vn, ve, safe, params, answered, earlier)

    def measured(cost_stage: NDArray[np.int64]) -> Measures:
        return costs.measure(pred, tn, te, vn, ve, tg.course_rad, safe, contact, everyone, encounter, own.course_rad,
                             offsets, params, assessed, cost_stage, maneuvering, own.route.speed_mps)

    # Rule 17(a)(i) binds only while the own ship is stand-on to every target it answers (_assess_kernel); a hazard
    # from another target that keeping course and speed runs into means it acts anyway too (below)
    cost_stage = assessment.cost_stage
    held_in_play = assessment.held_in_play
    pred = predict(assessed)
    tn, te = predict_targets(tg.north_m, tg.east_m, vn, ve, pred.time_s)
    tn.setflags(write=False)
    te.setflags(write=False)
    m = measured(cost_stage)
    # every target in play holds the maneuver, the ones seen only through the tail beyond the horizon included: they
    # are in play at the next plan (memory), and a maneuver that returned before them would be dropped then
    seen = (m.hazard > 0.0).any(axis=0)
    hazards = seen | held_in_play
    if (assessed | hazards).any():
        hazards = hazards | (m.tail_hazard > 0.0).any(axis=0)
    if (hazards & ~assessed).any():  # hazard-only targets also hold the maneuver until they are passed
        pred = predict(assessed | hazards, pred)
        m = measured(cost_stage)
    # once the planner acts, it weighs every target's whole passing, the tail included
    in_play = assessed | held_in_play
    keeping = cost_stage == enc.STAND_ON_KEEP  # none when the own ship acts anyway
    judged, counted, kept_into = _judged(m, in_play, keeping, keep)
    if keeping.any() and (kept_into & ~keeping).any():
        cost_stage = readonly(np.where(stage == enc.STAND_ON_KEEP, enc.STAND_ON_NONE, stage), np.int64)
        # the same predictions and CPAs judged again: only the violations and transitions change
        judged, counted, _ = _judged(costs.rejudge(m, encounter, contact, offsets, params, assessed, cost_stage,
                                                   maneuvering), in_play, cost_stage == enc.STAND_ON_KEEP, keep)
    m = judged
    hazard_only = readonly(~assessed & counted, bool)
    # a hazard-only target on a collision course (straight-line CPA inside the Rule 7 ring d_close,i) that only the
    # time window keeps from assessment: a port turn towards it is judged (Rule 14(a), 17(c)); a clear passing is not
    any_hazard_only = bool(hazard_only.any())
    if any_hazard_only:
        on_course = hazard_only & (encounter.cpa_m < safe + params.d_close_m - params.d_safe_m)
        m = costs.with_port_turns_against(m, on_course, encounter.situation, encounter.relative_bearing_rad, offsets)
    m = costs.without_side_switches_far_astern(m, encounter.range_m >= safe + params.d_close_m - params.d_safe_m,
                                               encounter.situation)
    recent = _recent_change(observation, memory, params)
    active = bool(assessed.any() or any_hazard_only or recent)
    memory_in = memory if active else NOMINAL_MEMORY
    in_force = active and (memory_in.course_offset_rad != 0.0 or memory_in.speed_factor != 1.0 or recent)
    passed_clear = assessment.passed_clear
    # Rule 8(e): a speed reduction is kept only while necessary; at the plan where a target in play is first passed
    # and clear, the next action (resuming speed, with an alteration if another vessel needs one) is chosen afresh
    released = memory_in.speed_factor < 1.0 and any(g and tid in memory.in_play and tid not in memory.passed
                                                     for tid, g in zip(tg.ids, passed_clear.tolist(), strict=True))
    switch = params.recent_switch_cost if recent else (0.0 if released else params.switch_cost)
    terms, total = costs.cost_terms(m, encounter.situation, offsets, factors, params, memory_in.course_offset_rad,
                                    memory_in.speed_factor, switch if in_force else 0.0)
    chosen = _choose(total, offsets, factors)
    ids, situations, stages = tg.ids, encounter.situation.tolist(), stage.tolist()
    assessed_list, hazard_only_list, passed_now = assessed.tolist(), hazard_only.tolist(), passed_clear.tolist()
    held = tuple((tid, code) for tid, code, a in zip(ids, situations, assessed_list, strict=True) if a and code)
    held_stages = tuple((tid, s) for tid, s, a in zip(ids, stages, assessed_list, strict=True)
                        if a and s > enc.STAND_ON_KEEP)
    # a change from the offsets in force, the return to the route at an inactive plan included (the hold time then
    # runs from the return, so a new maneuver does not follow it within hold_s unless collision-grade)
    chosen_offset, chosen_factor = float(offsets[chosen]), float(factors[chosen])
    changed = chosen_offset != memory.course_offset_rad or chosen_factor != memory.speed_factor
    # passed after being in play (or passed before and not assessed again); kept through an inactive plan
    was_in_play = set(memory.in_play) | set(dict(memory.situations))
    passed = tuple(tid for tid, a, g in zip(ids, assessed_list, passed_now, strict=True)
                   if not a and (tid in memory.passed or (g and tid in was_in_play)))
    memory_out = PlannerMemory(chosen_offset, chosen_factor, held, held_stages,
                               observation.time_s if changed else memory_in.changed_at_s,
                               tuple(tid for tid, a, h in zip(ids, assessed_list, hazard_only_list, strict=True)
                                     if a or h), passed)
    return PlanResult(
        observation=observation, params=params, active=active, assessed=assessed, hazard_only=hazard_only,
        stand_on_stage=stage, costed_stand_on_stage=cost_stage,
        course_ref_rad=float(course_ref),
        speed_ref_mps=own.route.speed_mps, course_offsets_rad=offsets, speed_factors=factors, costs=terms,
        total_cost=total, chosen_index=chosen, nominal_index=nominal, encounter=encounter, safe_distance_m=safe,
        measures=m, prediction=pred, targets_north_m=tn, targets_east_m=te, memory_in=memory_in,
        memory_out=memory_out)
