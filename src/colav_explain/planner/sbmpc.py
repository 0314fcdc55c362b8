"""SB-MPC (Johansen et al. 2016) that keeps every candidate and every cost term.

*Decision space*: course offsets χ_ca × speed factors P (``SbmpcParams``), applied to the LOS autopilot's
references. *Prediction*: :mod:`colav_explain.planner.prediction`. *Cost terms*:
:mod:`colav_explain.planner.cost`. *Situation*: :mod:`colav_explain.planner.encounter`.

``plan`` is pure: the planner memory (the offsets chosen at the previous plan) comes in as an argument
and goes out in the result; parameters are never written to.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from itertools import compress
from typing import Any

import numpy as np
from numpy.typing import NDArray

from colav_explain.jit import njit
from colav_explain.planner import cost as costs
from colav_explain.planner import encounter as enc
from colav_explain.planner.cost import Measures, measure_kernel
from colav_explain.planner.cpa import ASPECT_RAD, CPA_M, HAZARD, HAZARD_TIME_S, TAIL_HAZARD, TAIL_TIME_S
from colav_explain.planner.encounter import Encounter
from colav_explain.planner.params import SbmpcParams
from colav_explain.planner.prediction import (
    OwnPrediction,
    SamplingGrid,
    on_route_distance2,
    predict_targets,
    prediction,
    rollout_kernel,
    sampling,
)
from colav_explain.sim.guidance import guide_kernel, leg_kernel
from colav_explain.sim.state import Observation, frozen, kernel_array, readonly
from colav_explain.sim.vessels import model_constants
from colav_explain.values import slot_init

Array = NDArray[np.float64]


@slot_init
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
    release_due: bool = False
    """A speed reduction in force whose release (Rule 8(e): a target in play first passed and clear) waits while a
    vessel in play is stood on for at 17(a)(i), which outranks it: the release comes at the first plan that stands on
    for none, unless the maneuver changes first."""


TAIL_HORIZONS = 1.0
"""How far the straight-line tail beyond the horizon reaches (``cost.measure_kernel``'s ``tail_s``), in horizons:
the planner's whole look-ahead is (1 + this) horizons, which the passed-and-clear test of a slowed own ship covers."""

SLOWED = 0.9
"""Below this fraction of its route speed the own ship has slowed down (the vessel models keep speed in a turn)."""

NOMINAL_MEMORY = PlannerMemory()
"""The memory of a planner that has not manoeuvred (follows the autopilot)."""


@slot_init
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
    cost_terms: Array
    """(8, n_candidates) the seven terms in ``cost.COST_NAMES`` order, then their sum (read-only)."""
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
    def costs(self) -> dict[str, Array]:
        """Each of the seven terms (``cost.COST_NAMES``) as an (n_candidates,) read-only row of ``cost_terms``."""
        return dict(zip(costs.COST_NAMES, self.cost_terms, strict=False))

    @property
    def total_cost(self) -> Array:
        """(n_candidates,) the sum of the seven terms."""
        return self.cost_terms[7]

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


@lru_cache(maxsize=256)
def _candidates(course_offsets_rad: tuple[float, ...], speed_factors: tuple[float, ...], course_offset_rad: float,
                speed_factor: float) -> tuple[Array, Array, int, int, NDArray[np.bool_]]:
    """The grid (:func:`candidate_grid`), the candidate that keeps course and speed and the ones leaving it.

    Rule 17(a)(i) "keep course and speed": hold the offsets in force (``course_offset_rad``, ``speed_factor``; not on
    the grid: follow the autopilot, the nominal candidate). Returns offsets, factors, the nominal index, the keeping
    index and (k,) the candidates whose offsets differ from its (read-only arrays; cached: a pure function).
    """
    offsets, factors, nominal = _grid(course_offsets_rad, speed_factors)
    in_force = _find(offsets, factors, course_offset_rad, speed_factor)
    keep = nominal if in_force is None else in_force
    return offsets, factors, nominal, keep, readonly((offsets != offsets[keep]) | (factors != factors[keep]), bool)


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


SITUATION, STAGE, COST_STAGE = range(3)
"""Rows of the assessment's int block: the situation (a held one kept for a target still in play,
``PlannerMemory.situations``); the Rule 17 stage per assessed target (``encounter.stand_on_stage``), never going
back from 17(a)(ii)/(b) once reached (``PlannerMemory.stand_on``), and 17(a)(i) for a stand-on vessel within d_init
not yet assessed nor passed; the stage the costs are computed with first:
17(a)(i) lifted to none when the own ship acts anyway (a give-way duty to an assessed target, or a stand-on target
past 17(a)(i))."""
RANGE, BEARING, RELATIVE_BEARING, ASPECT, CPA, TCPA, CONTACT, SAFE, VN, VE = range(10)
"""Rows of the assessment's float block: the geometry (``encounter._classify_kernel``), the hull-contact distance
(L_own + L_i) / 2, d_safe,i, and the target velocity north and east (m/s)."""
PASSED, ASSESSED, KEPT_PASSED, HELD_IN_PLAY, PASSED_CLEAR, MAY_COME_CLOSE, RELEASING, HOLD_SITUATION, HOLD_STAGE, \
    STAYS_PASSED = range(10)
"""Rows of the assessment's flags: passed (the range opening beyond d_safe,i); COLREG-assessed (a Rule 7 risk of
collision, the range closing and the straight-line track within d_close + (d_safe,i − d_safe) of the own ship within
``risk_time_s``, or a held situation, within d_init, not passed and, when passed after being in play
(``PlannerMemory.passed``), a new risk of collision, its track entering d_safe,i itself within ``risk_time_s``, not
the wider Rule 7 ring, and a situation); a passed target kept from assessment only by that hysteresis (a Rule 7
risk, but no new one); passed and clear (passed, and when the own ship has slowed below ``SLOWED`` of its route
speed, also clear at its route speed); in play at the last plan (``PlannerMemory.in_play``) and not passed and
clear; asked for by :func:`memory_at_rest` only, some candidate could bring it inside d_safe,i within the horizon (a
cheap superset: the own ship stays within max(U, U_ref) t of where it is); in play at the last plan and now first
passed and clear (a speed reduction in force is released, Rule 8(e)); and whether the memory out holds its situation
(assessed, a situation), its Rule 17 stage (assessed, past 17(a)(i)) and counts it passed (passed after being in
play, or passed before and not assessed again; kept through an inactive plan)."""
HELD_SITUATION, HELD_STAGE, WAS_PASSED, WAS_IN_PLAY = range(4)
"""Rows of the memory block (:func:`_memory_rows`): the situation code held for each target (−1: none), its Rule 17
stage held, and 1 for a target passed after being in play, or in play, at the last plan."""
HAZARD_ONLY, STAYS_IN_PLAY = range(2)
"""Rows of the decision's flags (:func:`_decide_kernel`): hazard-only; in play in the memory out (assessed or
hazard-only)."""


@lru_cache(maxsize=64)
def _no_memory(n: int) -> NDArray[np.int64]:
    """(4, n) memory rows of a planner that remembers nothing (read-only, cached)."""
    return readonly(np.array([[-1] * n, [0] * n, [0] * n, [0] * n], dtype=np.int64).reshape(4, n), np.int64)


def _memory_rows(memory: PlannerMemory, ids: tuple[str, ...]) -> NDArray[np.int64]:
    """The planner memory per target, as the (4, n) read-only rows ``HELD_SITUATION`` … ``WAS_IN_PLAY``."""
    if not (memory.situations or memory.stand_on or memory.passed or memory.in_play):
        return _no_memory(len(ids))
    return _held_rows(memory.situations, memory.stand_on, memory.passed, memory.in_play, ids)


@lru_cache(maxsize=256)
def _held_rows(held: tuple[tuple[str, int], ...], held_stages: tuple[tuple[str, int], ...], was_passed: tuple[str, ...],
               was_in_play: tuple[str, ...], ids: tuple[str, ...]) -> NDArray[np.int64]:
    """:func:`_memory_rows` of a memory with these four fields, read-only.

    Cached: a pure function of the tuples, which stay the same from plan to plan while an encounter lasts, and which
    hash in ~1 µs where building the rows took ~13 µs (2 targets).
    """
    situations, stages = dict(held), dict(held_stages)
    passed, in_play = set(was_passed), set(was_in_play)
    return readonly(np.array([[situations.get(tid, -1) for tid in ids], [stages.get(tid, 0) for tid in ids],
                              [tid in passed for tid in ids], [tid in in_play for tid in ids]],
                             dtype=np.int64).reshape(4, len(ids)), np.int64)


@lru_cache(maxsize=256)
def _remembered(ids: tuple[str, ...], codes: bytes, flags: bytes,
                in_play: bytes) -> tuple[tuple[tuple[str, int], ...], tuple[tuple[str, int], ...], tuple[str, ...],
                                         tuple[str, ...]]:
    """The inverse of :func:`_held_rows`: the memory's situations, stages, in-play and passed ids from a plan's rows.

    ``codes`` the bytes of the int block's rows ``SITUATION``, ``STAGE``; ``flags`` those of the flag rows
    ``HOLD_SITUATION`` … ``STAYS_PASSED``; ``in_play`` those of ``STAYS_IN_PLAY``. Cached: a pure function of values
    that stay the same from plan to plan while an encounter lasts.
    """
    n = len(ids)
    situations, stages = np.frombuffer(codes, dtype=np.int64).reshape(2, n).tolist()
    hold_situation, hold_stage, stays_passed = np.frombuffer(flags, dtype=np.bool_).reshape(3, n).tolist()
    return (tuple(compress(zip(ids, situations, strict=True), hold_situation)),
            tuple(compress(zip(ids, stages, strict=True), hold_stage)),
            tuple(compress(ids, np.frombuffer(in_play, dtype=np.bool_).tolist())), tuple(compress(ids, stays_passed)))


_PACKED: dict[int, tuple[SbmpcParams, Array, Array, Array, SamplingGrid]] = {}
""":func:`_packed`'s results by the identity of the parameters they were packed from (each entry keeps its parameters
alive, so that their id is not reused while it is there; hashing the 36 fields cost more than the packing saves)."""


def _packed(params: SbmpcParams) -> tuple[Array, Array, Array, SamplingGrid]:
    """The parameters of :func:`_assess_kernel`, of :func:`_decide_kernel` and of the rest of :func:`_plan_kernel`.

    Read-only float arrays; the third: K_coll, p, q, the horizon (s), the side deadband (rad) and the rollout step (s).
    Then the predictions' sampling grid (``prediction.sampling``).

    Cached: a pure function of the frozen parameters (numba takes an array faster than a tuple of floats).
    """
    entry = _PACKED.get(id(params))
    if entry is None or entry[0] is not params:
        p = params
        assess = (p.d_safe_m, p.target_domain_lengths, p.d_close_m, p.risk_time_s, p.d_init_m, p.moving_speed_mps,
                  p.head_on_angle_rad, p.overtaking_angle_rad, p.stand_on_may_act_tcpa_s,
                  p.stand_on_must_act_tcpa_s, p.horizon_s, p.prediction_step_s)
        decide = (p.kappa, p.kappa_against, p.kappa_tc, p.k_p, p.k_chi_starboard, p.k_chi_port, p.k_dp,
                  p.k_dchi_starboard, p.k_dchi_port, p.min_alteration_rad, p.switch_cost, p.recent_switch_cost,
                  p.side_deadband_rad, p.d_close_m, p.d_safe_m)
        scoring = (p.k_coll, p.p_exponent, p.q_exponent, p.horizon_s, p.side_deadband_rad, p.prediction_step_s)
        if len(_PACKED) >= 64:
            _PACKED.clear()
        entry = _PACKED[id(params)] = (params, readonly(assess), readonly(decide), readonly(scoring), sampling(params))
    return entry[1], entry[2], entry[3], entry[4]


@njit(cache=True)
def _entry_time_s(range_m: float, cpa_m: float, tcpa_s: float, speed_mps: float, ring_m: float) -> float:
    """When the straight-line track first comes within ``ring_m`` (0: inside now, inf: never); relative speed > 0."""
    if range_m <= ring_m:
        return 0.0
    if cpa_m >= ring_m:
        return np.inf
    return tcpa_s - np.sqrt(max(ring_m * ring_m - cpa_m * cpa_m, 0.0)) / speed_mps


@njit(cache=True)
def _assess_kernel(own: tuple[float, float, float, float, float, float, float, float], leg: int, legs: Array,
                   north_m: Array, east_m: Array, course_rad: Array, speed_mps: Array, length_m: Array,
                   memory: NDArray[np.int64], limits: Array,
                   reach: bool) -> tuple[NDArray[np.int64], Array, NDArray[np.bool_], float, int, bool]:
    """Classify every target, measure its distances and apply the planner memory: the rows of the three blocks.

    ``own``: north, east (m), course (rad), speed (m/s), length (m), route speed (m/s), lookahead Δ and acceptance
    radius (m) of the route ``legs``, ``leg`` the active one; ``memory`` the rows of :func:`_memory_rows`;
    ``limits`` as :func:`_packed` gives them; ``reach``: also the row ``MAY_COME_CLOSE``. Returns the (3, n) int,
    (10, n) float and (10, n) flag blocks, the autopilot's (LOS) course reference (rad) and active leg, and whether
    some target is assessed, kept from assessment by the memory, held in play or may come close.
    """
    own_north_m, own_east_m, own_course_rad, own_speed_mps, own_length_m, route_speed_mps, lookahead_m, \
        acceptance_m = own
    d_safe_m, domain_lengths, d_close_m, risk_time_s, d_init_m, moving_speed_mps, head_on_angle_rad, \
        overtaking_angle_rad, may_act_s, must_act_s, horizon_s, step_s = limits
    n = north_m.shape[0]
    values = np.empty((10, n))
    codes = np.empty((3, n), dtype=np.int64)
    flags = np.zeros((10, n), dtype=np.bool_)
    own_vn_mps, own_ve_mps = own_speed_mps * np.cos(own_course_rad), own_speed_mps * np.sin(own_course_rad)
    for i in range(n):
        values[VN, i], values[VE, i] = speed_mps[i] * np.cos(course_rad[i]), speed_mps[i] * np.sin(course_rad[i])
    situation, geometry = enc._classify_kernel(own_north_m, own_east_m, own_course_rad, own_speed_mps, north_m, east_m,
                                               course_rad, speed_mps, moving_speed_mps, head_on_angle_rad,
                                               overtaking_angle_rad)
    for row in range(6):  # element by element: a slice assignment compiles numba's shape-mismatch error message
        for i in range(n):
            values[row, i] = geometry[row, i]
    for i in range(n):
        rng, cpa, tcpa = geometry[0, i], geometry[4, i], geometry[5, i]
        contact = 0.5 * (own_length_m + length_m[i])
        safe = max(d_safe_m, domain_lengths * length_m[i]) + contact
        dvn, dve = values[VN, i] - own_vn_mps, values[VE, i] - own_ve_mps
        speed = max(np.hypot(dvn, dve), 1e-9)
        entry = _entry_time_s(rng, cpa, tcpa, speed, safe)
        risk_entry = _entry_time_s(rng, cpa, tcpa, speed, safe + d_close_m - d_safe_m)
        passed = tcpa <= 0.0 and rng > safe
        near = rng < d_init_m and not passed
        risk = tcpa > 0.0 and risk_entry <= risk_time_s + enc.TIE_S
        # situation hysteresis: a target passed after being in play needs a new risk of collision (its track
        # entering d_safe,i itself, not the wider Rule 7 ring) to be assessed again
        new_risk = tcpa > 0.0 and entry <= risk_time_s + enc.TIE_S
        held = memory[HELD_SITUATION, i]
        was_passed = memory[WAS_PASSED, i] != 0
        candidate = near and (risk or held >= 0) and (not was_passed or new_risk)
        code = situation[i]
        if candidate and held > 0:
            code = held
        assessed = candidate and code != enc.NONE
        unpassed = near and not was_passed  # within d_init, neither passed now nor remembered as passed
        stage = enc.stand_on_stage(code if assessed or unpassed else enc.NONE, cpa, entry, safe, may_act_s, must_act_s)
        if assessed and stage != enc.STAND_ON_NONE:
            stage = max(stage, memory[HELD_STAGE, i])
        elif stage != enc.STAND_ON_NONE:
            # a stand-on vessel stands on before the Rule 7 assessment too (item 22 of docs/planner.md): not yet
            # assessed, the track enters the risk ring, and so d_safe,i, later than risk_time_s, past the may-act
            # point; the planner may see it already (a candidate that runs into it, the tail), and answers only for
            # the risk its own maneuver adds (17(a)(i))
            stage = enc.STAND_ON_KEEP
        codes[SITUATION, i], codes[STAGE, i] = code, stage
        values[CONTACT, i], values[SAFE, i] = contact, safe
        flags[PASSED, i], flags[ASSESSED, i] = passed, assessed
        flags[KEPT_PASSED, i] = near and risk and was_passed and not new_risk
        flags[HELD_IN_PLAY, i] = memory[WAS_IN_PLAY, i] != 0 and not passed
    # Rule 17(a)(i) binds only while the own ship is stand-on to every target it answers: a give-way duty to
    # another assessed target or a stand-on target past 17(a)(i) means it acts anyway (it still must not turn to
    # port for a port-side vessel, Rule 17(c)); then every target's full hazard counts
    acting = False
    for i in range(n):
        code = codes[SITUATION, i]
        give_way = code == enc.HEAD_ON or code == enc.OVERTAKING or code == enc.CROSSING_GIVE_WAY
        acting = acting or (flags[ASSESSED, i] and give_way) or codes[STAGE, i] > enc.STAND_ON_KEEP
    for i in range(n):
        codes[COST_STAGE, i] = enc.STAND_ON_NONE if acting and codes[STAGE, i] == enc.STAND_ON_KEEP else codes[STAGE, i]
    course_ref_rad, leg = guide_kernel(legs, lookahead_m, acceptance_m, own_north_m, own_east_m, leg)
    # passed and clear: below SLOWED of the route speed, resuming the route at U_ref must not bring the target inside
    # d_safe,i within the planner's whole look-ahead, the horizon and the straight-line tail beyond it
    # (``TAIL_HORIZONS``): neither the straight line from here on the autopilot's course (the return test of the
    # prediction, item 10 of docs/planner.md) nor the route itself from the ship's foot on it, where LOS flattens the
    # return (change 24). A vessel ahead whose range opens only because the own ship has slowed is not passed (Rule
    # 13(d): "finally past and clear"); it stays in play
    slowed = not own_speed_mps >= SLOWED * route_speed_mps
    back_vn_mps, back_ve_mps = route_speed_mps * np.cos(course_ref_rad), route_speed_mps * np.sin(course_ref_rad)
    look_s = (1.0 + TAIL_HORIZONS) * horizon_s
    cross_m = leg_kernel(legs, leg, own_north_m, own_east_m)[1]
    for i in range(n):
        clear = True
        if slowed and flags[PASSED, i]:
            wn, we = values[VN, i] - back_vn_mps, values[VE, i] - back_ve_mps
            pn, pe = north_m[i] - own_north_m, east_m[i] - own_east_m
            w2 = wn * wn + we * we
            t = min(max(-(pn * wn + pe * we) / max(w2, 1e-12), 0.0), look_s)
            clear = np.hypot(pn + wn * t, pe + we * t) > values[SAFE, i] and on_route_distance2(
                own_north_m, own_east_m, legs, leg, cross_m, route_speed_mps, north_m[i], east_m[i], values[VN, i],
                values[VE, i], look_s) > values[SAFE, i] ** 2
        flags[PASSED_CLEAR, i] = flags[PASSED, i] and clear
        was_in_play = memory[WAS_IN_PLAY, i] != 0
        flags[HELD_IN_PLAY, i] = flags[HELD_IN_PLAY, i] or (was_in_play and flags[PASSED, i] and not clear)
        gone, assessed = flags[PASSED_CLEAR, i], flags[ASSESSED, i]
        flags[RELEASING, i] = gone and was_in_play and memory[WAS_PASSED, i] == 0
        flags[HOLD_SITUATION, i] = assessed and codes[SITUATION, i] != enc.NONE
        flags[HOLD_STAGE, i] = assessed and codes[STAGE, i] > enc.STAND_ON_KEEP
        flags[STAYS_PASSED, i] = not assessed and (memory[WAS_PASSED, i] != 0 or (gone and (
            was_in_play or memory[HELD_SITUATION, i] >= 0)))
    may_act = False
    if reach:
        # a target that never comes within d_safe,i of the disc the own ship can reach cannot be a hazard
        # (speed commands are at most U_ref), on 61 times over the horizon
        rate_mps, lead_m = 1.05 * max(own_speed_mps, route_speed_mps), step_s * own_speed_mps
        for i in range(n):
            for j in range(61):
                t = horizon_s if j == 60 else j * (horizon_s / 60)
                dn = (north_m[i] + values[VN, i] * t) - own_north_m
                de = (east_m[i] + values[VE, i] * t) - own_east_m
                if np.hypot(dn, de) - (rate_mps * t + lead_m) < values[SAFE, i]:
                    flags[MAY_COME_CLOSE, i] = True
                    break
            may_act = may_act or flags[ASSESSED, i] or flags[KEPT_PASSED, i] or flags[HELD_IN_PLAY, i] \
                or flags[MAY_COME_CLOSE, i]
    return codes, values, flags, course_ref_rad, leg, may_act


def _assess(observation: Observation, rows: NDArray[np.int64], limits: Array,
            reach: bool = False) -> tuple[NDArray[np.int64], Array, NDArray[np.bool_], float, int, bool]:
    """:func:`_assess_kernel` for this observation and memory rows (one compiled call); the blocks made read-only.

    d_safe,i = max(d_safe, target_domain_lengths L_i) + (L_own + L_i) / 2: the clearance between hull ends is
    the own ship's safety distance, or the target's own domain abeam when that is larger (a big ship). The
    action points of Rule 17 are times before the straight-line track enters d_safe,i (not before the CPA): a
    slow overtaker, or a big target with a large domain, is inside the own ship's safety distance long before
    its CPA.
    """
    own, tg = observation.own, observation.targets
    codes, values, flags, course_ref_rad, leg, may_act = _assess_kernel(
        _own_state(observation), int(own.leg_index), kernel_array(own.route.legs), kernel_array(tg.north_m),
        kernel_array(tg.east_m), kernel_array(tg.course_rad), kernel_array(tg.speed_mps), kernel_array(tg.length_m),
        kernel_array(rows, np.int64), limits, reach)
    frozen(codes, values, flags)
    return codes, values, flags, course_ref_rad, leg, may_act


def _own_state(observation: Observation) -> tuple[float, float, float, float, float, float, float, float]:
    """The own ship as :func:`_assess_kernel` takes it.

    North, east (m), course (rad), speed (m/s), length (m), route speed (m/s), LOS lookahead Δ, acceptance radius (m).
    """
    own = observation.own
    route = own.route
    return (float(own.north_m), float(own.east_m), float(own.course_rad), float(own.speed_mps),
            float(own.model.length_m), float(route.speed_mps), float(route.lookahead_m),
            float(route.acceptance_radius_m))


def _recent_change(observation: Observation, memory: PlannerMemory, params: SbmpcParams) -> bool:
    """Whether the offsets in force were changed less than ``hold_s`` ago (the planner stays active meanwhile)."""
    return observation.time_s - memory.changed_at_s < params.hold_s - 1e-9


def memory_at_rest(observation: Observation, params: SbmpcParams,
                   memory: PlannerMemory = NOMINAL_MEMORY) -> PlannerMemory | None:
    """The memory an inactive plan carries out, or None when the planner may be active.

    It may be active (a superset test) when the last change is recent or a target is assessed, kept from
    assessment only by the memory (so the memory is kept), held in play or could come inside d_safe,i; and the plan
    is needed when a maneuver is in force (even inactive, it returns to the route: a change). Otherwise
    :func:`plan` is inactive, chooses the nominal candidate and returns this memory: the situations reset, only
    the targets passed after being in play still remembered (``PlannerMemory.passed``), so a loop that skips the
    plan goes on exactly as one that makes it.
    """
    if (memory.course_offset_rad, memory.speed_factor) != (0.0, 1.0) or _recent_change(observation, memory, params):
        return None
    ids = observation.targets.ids
    _, _, flags, _, _, may_act = _assess(observation, _memory_rows(memory, ids), _packed(params)[0], True)
    if may_act:
        return None
    passed = tuple(compress(ids, flags[STAYS_PASSED].tolist()))
    return PlannerMemory(passed=passed) if passed else NOMINAL_MEMORY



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



@njit(cache=True)
def _answering(measured: Array, assessed: NDArray[np.bool_],
               held_in_play: NDArray[np.bool_]) -> tuple[bool, NDArray[np.bool_]]:
    """The targets that hold the maneuver, and whether some of them are not assessed (the rollout runs again).

    Every target in play: assessed, held in play from the last plan, or inside d_safe,i within the horizon for some
    candidate (a hazard > 0); once one is, also the targets seen only through the tail beyond the horizon (they are in
    play at the next plan, and a maneuver that returned before them would be dropped then). Hazard-only targets
    hold the maneuver until they are passed, as the assessed ones do. Reads only the columns of ``measured`` (the
    values block of ``cost.measure_kernel``) of the targets not assessed: the answer does not depend on the others'.
    """
    hazard, tail_hazard = measured[HAZARD], measured[TAIL_HAZARD]
    n_cand, n = hazard.shape
    answered = assessed.copy()
    tails = False
    for i in range(n):
        tails = tails or assessed[i]
        if not assessed[i]:
            answered[i] = held_in_play[i]
            for k in range(n_cand):
                answered[i] = answered[i] or hazard[k, i] > 0.0
            tails = tails or answered[i]
    again = False
    for i in range(n):
        if not assessed[i]:
            if tails:
                for k in range(n_cand):
                    answered[i] = answered[i] or tail_hazard[k, i] > 0.0
            again = again or answered[i]
    return again, answered


@njit(cache=True)
def _decide_kernel(measured: Array, side_at_cpa: NDArray[np.int64], crosses_ahead: NDArray[np.bool_],
                   measured_codes: NDArray[np.int64], codes: NDArray[np.int64], values: Array,
                   flags: NDArray[np.bool_], course_offsets_rad: Array, speed_factors: Array,
                   maneuvering: NDArray[np.bool_], keep_index: int, last_offset_rad: float, last_factor: float,
                   recent: bool, due: bool, weights: Array
                   ) -> tuple[int, bool, NDArray[np.bool_], NDArray[np.int64], Array, NDArray[np.int64], Array, bool]:
    """From the measures (``cost.measure_kernel``) to the choice, in one call (items 14–21 of docs/planner.md).

    The targets that hold the maneuver (:func:`_answering`) are known by now (the rollout ran with them).

    1. The hazards the costs count (:func:`_judge_hazards`); when Rule 17(a)(i) turns out not to bind because keeping
       course and speed runs into another target's hazard (the own ship acts anyway), 17(a)(i) is lifted to none and
       the same predictions and CPAs are judged again (``cost._rules``: only the violations and transitions change).
    2. Port turns towards hazard-only targets on a collision course (straight-line CPA inside the Rule 7 ring
       d_close,i that only the time window keeps from assessment; Rule 14(a), 17(c); ``cost._port_turns_against``),
       and no "switching sides" with a vessel overtaking or overtaken outside d_close,i
       (``cost._without_far_side_switches``).
    3. Active when a target is assessed or hazard-only or the last change is recent; while a maneuver is in force,
       leaving it pays the switching cost, not at the plan where a speed reduction is released (Rule 8(e): a target
       in play first passed and clear, or a release ``due`` from an earlier plan, the next action chosen afresh)
       unless a target in play is still stood on for at 17(a)(i) (the own ship keeps her course and speed): the
       release is then deferred. The seven terms (``cost._terms_kernel``) and
       the cheapest candidate (:func:`_choose`).

    ``measured``, ``side_at_cpa``, ``crosses_ahead``, ``measured_codes`` are ``cost.measure_kernel``'s blocks;
    ``codes``, ``values``, ``flags`` :func:`_assess_kernel`'s, ``weights`` :func:`_packed`'s; ``last_offset_rad``,
    ``last_factor`` the memory's offsets, ``recent`` whether they changed within ``hold_s`` and ``due`` the memory's
    deferred release (``PlannerMemory.release_due``). Returns
    the chosen index, ``active``, the (2, n) flags ``HAZARD_ONLY``, ``STAYS_IN_PLAY``, the (n,) costed Rule 17
    stages, the (2, k, n) counted hazards and their times, the (2, k, n) violation and transition codes and the
    (8, k) terms and total, and whether a release was deferred.
    """
    kappa, kappa_against, kappa_tc, k_p, k_chi_starboard, k_chi_port, k_dp, k_dchi_starboard, k_dchi_port, \
        min_alteration_rad, switch_cost, recent_switch_cost, band, d_close_m, d_safe_m = weights
    hazard, hazard_time_s, tail_hazard, tail_time_s = (measured[HAZARD], measured[HAZARD_TIME_S],
                                                       measured[TAIL_HAZARD], measured[TAIL_TIME_S])
    n = hazard.shape[1]
    situation, stage, assessed, held_in_play = codes[SITUATION], codes[STAGE], flags[ASSESSED], flags[HELD_IN_PLAY]
    out = np.zeros((2, n), dtype=np.bool_)
    # once the planner acts, it weighs every target's whole passing, the tail included
    in_play = assessed | held_in_play
    cost_stage = codes[COST_STAGE].copy()
    keeping = cost_stage == enc.STAND_ON_KEEP  # none when the own ship acts anyway
    judged, counted = _judge_hazards(hazard, hazard_time_s, tail_hazard, tail_time_s, in_play, keeping, keep_index)
    rules = measured_codes.copy()
    if keeping.any() and (counted[1] & ~keeping).any():
        for i in range(n):
            cost_stage[i] = enc.STAND_ON_NONE if stage[i] == enc.STAND_ON_KEEP else stage[i]
        costs._rules(measured[CPA_M], side_at_cpa, crosses_ahead, measured[ASPECT_RAD], situation,
                     values[RELATIVE_BEARING], values[ASPECT], assessed, cost_stage, values[CONTACT],
                     course_offsets_rad, maneuvering, band, np.ones(n, dtype=np.bool_), rules)
        judged, counted = _judge_hazards(hazard, hazard_time_s, tail_hazard, tail_time_s, in_play,
                                         cost_stage == enc.STAND_ON_KEEP, keep_index)
    any_hazard_only = False
    for i in range(n):  # element by element: a row assignment compiles numba's shape-mismatch error message
        out[HAZARD_ONLY, i] = not assessed[i] and counted[0, i]
        any_hazard_only = any_hazard_only or out[HAZARD_ONLY, i]
    far, on_course = np.empty(n, dtype=np.bool_), np.empty(n, dtype=np.bool_)
    for i in range(n):
        ring_m = values[SAFE, i] + d_close_m - d_safe_m
        on_course[i] = out[HAZARD_ONLY, i] and values[CPA, i] < ring_m
        far[i] = values[RANGE, i] >= ring_m
    if any_hazard_only:
        costs._port_turns_against(rules[0], on_course, situation, values[RELATIVE_BEARING], values[ASPECT],
                                  course_offsets_rad)
    costs._without_far_side_switches(rules[1], far, situation)
    active = assessed.any() or any_hazard_only or recent
    if not active:
        last_offset_rad, last_factor = 0.0, 1.0
    in_force = active and (last_offset_rad != 0.0 or last_factor != 1.0 or recent)
    # Rule 17(a)(i) outranks the release: while a target in play is still stood on for (its costed stage 17(a)(i)),
    # the own ship keeps her course and the speed she has, so the speed reduction is not released for free yet
    standing_on = False
    for i in range(n):
        standing_on = standing_on or ((assessed[i] or out[HAZARD_ONLY, i]) and cost_stage[i] == enc.STAND_ON_KEEP)
    releasing = last_factor < 1.0 and (flags[RELEASING].any() or due)
    released = releasing and not standing_on
    switch = recent_switch_cost if recent else (0.0 if released else switch_cost)
    terms = costs._terms_kernel(judged[0], rules[0], rules[1], situation, course_offsets_rad, speed_factors,
                                last_offset_rad, last_factor, switch if in_force else 0.0, kappa, kappa_against,
                                kappa_tc, k_p, k_chi_starboard, k_chi_port, k_dp, k_dchi_starboard, k_dchi_port,
                                min_alteration_rad, switch_cost)
    for i in range(n):
        out[STAYS_IN_PLAY, i] = assessed[i] or out[HAZARD_ONLY, i]
    return (_choose(terms[7], course_offsets_rad, speed_factors), active, out, cost_stage, judged, rules, terms,
            releasing and standing_on)


@njit(cache=True)
def _plan_kernel(own: tuple[float, float, float, float, float, float, float, float], leg: int, legs: Array,
                 north_m: Array, east_m: Array, course_rad: Array, speed_mps: Array, length_m: Array,
                 memory: NDArray[np.int64], limits: Array, weights: Array, scoring: Array, course_offsets_rad: Array,
                 speed_factors: Array, maneuvering: NDArray[np.bool_], keep_index: int, last_offset_rad: float,
                 last_factor: float, recent: bool, due: bool, constants: tuple[float, float, float, float, float],
                 n_nodes: int, basis: Array, first: NDArray[np.int64], time_s: Array) -> tuple[Any, ...]:
    """A whole plan in one compiled call: the assessment, the rollouts and their measures, the decision.

    1. :func:`_assess_kernel` (``own``, ``leg``, ``legs`` … ``limits`` as it takes them).
    2. The rollout of every candidate (``prediction.rollout_kernel``, ``constants`` the vessel model's, ``n_nodes``
       nodes; the assessed targets hold the offsets) and the straight-line targets on the cost grid (``time_s``,
       ``basis``, ``first``: ``prediction.sampling``).
    3. The measures (``cost.measure_kernel``): when some target is not assessed, its columns first, each stopping at
       its first candidate with a hazard (``detect``); if such targets hold the maneuver too (:func:`_answering`),
       the rollout again with them (restarted from each release) and every column of it, else the assessed
       targets' columns of this rollout (no column stopped: those measured are complete).
    4. :func:`_decide_kernel` (``weights``, the candidates and the memory's offsets, ``recent``, ``due``).

    ``scoring`` is K_coll, p, q, the horizon (s), the side deadband (rad) and the rollout step (s) (:func:`_packed`).
    Returns the assessment's three blocks and LOS course reference, the rollout's nodes, releases and answered
    targets, the targets' straight lines (2, n, n_samples + 1), the measures' (7, k, n) values, (k, n) side and
    ahead blocks, then the decision's outputs (:func:`_decide_kernel`).
    """
    codes, values, flags, course_ref_rad, leg, _ = _assess_kernel(own, leg, legs, north_m, east_m, course_rad,
                                                                  speed_mps, length_m, memory, limits, False)
    own_north_m, own_east_m, own_course_rad, own_speed_mps, _, route_speed_mps, lookahead_m, acceptance_m = own
    k_coll, p_exponent, q_exponent, horizon_s, band, step_s = scoring
    vn, ve, safe, contact = values[VN], values[VE], values[SAFE], values[CONTACT]
    assessed, situation, stage = flags[ASSESSED], codes[SITUATION], codes[COST_STAGE]
    n_cand, n = course_offsets_rad.shape[0], north_m.shape[0]
    answered = assessed.copy()
    nodes, release = rollout_kernel(own_north_m, own_east_m, own_course_rad, own_speed_mps, leg, n_nodes,
                                    np.empty((4, 0, 0)), np.empty((6, 0)), legs, lookahead_m, acceptance_m,
                                    route_speed_mps, constants, course_offsets_rad, speed_factors, north_m, east_m, vn,
                                    ve, safe, answered, step_s)
    targets = predict_targets(north_m, east_m, vn, ve, time_s)
    measured, side = np.empty((7, n_cand, n)), np.empty((n_cand, n), dtype=np.int64)
    ahead, rules = np.empty((n_cand, n), dtype=np.bool_), np.empty((2, n_cand, n), dtype=np.int64)
    everyone = np.ones(n, dtype=np.bool_)
    rest = everyone
    n_assessed = 0
    for i in range(n):
        n_assessed += assessed[i]
    for detect in (True, False):
        columns = ~assessed if detect else rest
        if not columns.any():
            continue
        measure_kernel(nodes, basis, first, step_s, time_s, targets[0], targets[1], vn, ve, course_rad,
                       own_course_rad, safe, everyone, k_coll, p_exponent, q_exponent, route_speed_mps,
                       TAIL_HORIZONS * horizon_s, situation, values[RELATIVE_BEARING], values[ASPECT], assessed, stage,
                       contact, course_offsets_rad, maneuvering, band, columns, detect, measured, side, ahead, rules)
        if detect:
            again, more = _answering(measured, assessed, flags[HELD_IN_PLAY])
            if again:
                # restarted from each release of the first rollout (``predict_own``), unless no target held that
                # one, which then released none: every candidate from the start
                earlier_nodes, earlier_release = (nodes, release) if n_assessed else (np.empty((4, 0, 0)),
                                                                                       np.empty((6, 0)))
                answered = more
                nodes, release = rollout_kernel(own_north_m, own_east_m, own_course_rad, own_speed_mps, leg, n_nodes,
                                                earlier_nodes, earlier_release, legs, lookahead_m, acceptance_m,
                                                route_speed_mps, constants, course_offsets_rad, speed_factors,
                                                north_m, east_m, vn, ve, safe, answered, step_s)
            else:
                rest = assessed
    chosen, active, out, costed_stage, judged, judged_rules, terms, deferred = _decide_kernel(
        measured, side, ahead, rules, codes, values, flags, course_offsets_rad, speed_factors, maneuvering,
        keep_index, last_offset_rad, last_factor, recent, due, weights)
    return (codes, values, flags, course_ref_rad, nodes, release, answered, targets, measured, side, ahead, out,
            costed_stage, judged, judged_rules, terms, chosen, active, deferred)


def plan(observation: Observation, memory: PlannerMemory, params: SbmpcParams) -> PlanResult:
    """Evaluate every candidate behaviour and choose the cheapest (see module docstring).

    One compiled call (:func:`_plan_kernel`): the assessment, the rollouts and their measures, the decision; here
    its inputs are gathered and its outputs made read-only and named.
    """
    own, tg = observation.own, observation.targets
    route = own.route
    limits, weights, scoring, grid = _packed(params)
    offsets, factors, nominal, keep, maneuvering = _candidates(params.course_offsets_rad, params.speed_factors,
                                                               memory.course_offset_rad, memory.speed_factor)
    time_s, basis, first, n_nodes = grid
    recent = _recent_change(observation, memory, params)
    codes, values, flags, course_ref_rad, nodes, release, answered, (tn, te), measured, side, ahead, out, \
        costed_stage, judged, rules, terms, chosen, active, deferred = _plan_kernel(
            _own_state(observation), int(own.leg_index), kernel_array(route.legs), kernel_array(tg.north_m),
            kernel_array(tg.east_m), kernel_array(tg.course_rad), kernel_array(tg.speed_mps),
            kernel_array(tg.length_m), _memory_rows(memory, tg.ids), limits, weights, scoring, offsets, factors,
            maneuvering, keep, float(memory.course_offset_rad), float(memory.speed_factor), recent,
            memory.release_due, model_constants(own.model), n_nodes, basis, first, time_s)
    frozen(codes, values, flags, tn, te, out, costed_stage, terms)  # the measures' blocks: ``cost.measures``
    pred = prediction(grid, float(params.prediction_step_s), nodes, release, answered)
    encounter = Encounter(codes[SITUATION], values[RANGE:TCPA + 1])  # the same rows as ``encounter.classify``'s
    memory_in = memory if active else NOMINAL_MEMORY
    held, held_stages, in_play, passed = _remembered(tg.ids, codes[:COST_STAGE].tobytes(),
                                                     flags[HOLD_SITUATION:].tobytes(), out[STAYS_IN_PLAY].tobytes())
    # a change from the offsets in force, the return to the route at an inactive plan included (the hold time then
    # runs from the return, so a new maneuver does not follow it within hold_s unless collision-grade)
    chosen_offset, chosen_factor = float(offsets[chosen]), float(factors[chosen])
    changed = chosen_offset != memory.course_offset_rad or chosen_factor != memory.speed_factor
    memory_out = PlannerMemory(chosen_offset, chosen_factor, held, held_stages,
                               observation.time_s if changed else memory_in.changed_at_s, in_play, passed,
                               bool(deferred) and not changed)
    return PlanResult(
        observation=observation, params=params, active=active, assessed=flags[ASSESSED], hazard_only=out[HAZARD_ONLY],
        stand_on_stage=codes[STAGE], costed_stand_on_stage=costed_stage, course_ref_rad=float(course_ref_rad),
        speed_ref_mps=route.speed_mps, course_offsets_rad=offsets, speed_factors=factors,
        cost_terms=terms, chosen_index=chosen,
        nominal_index=nominal, encounter=encounter, safe_distance_m=values[SAFE],
        measures=costs.measures((measured, side, ahead), judged, rules), prediction=pred, targets_north_m=tn,
        targets_east_m=te, memory_in=memory_in, memory_out=memory_out)
