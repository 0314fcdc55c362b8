"""The seven SB-MPC cost terms, one function each, as arrays over candidates; plus their measures.

Cost terms (costs are minimised; every term is ≥ 0):

- ``collision`` f_DO = max_i max_t C_i(t) R_i(t), R = (d_safe,i / d)^q / t^p where d ≤ d_safe,i, else 0;
  C = K_coll max(|v_own − v_i|, U_ref)² (Johansen et al. 2016, with d_safe,i in the numerator; the floor
  keeps a close pass at a low relative speed, as in overtaking, from looking cheap).
- ``colregs`` f_CLRG = the sum over assessed targets of the weight of the rule the candidate breaks towards
  each (head-on: passing starboard to starboard or turning to port; crossing give-way: crossing ahead or
  turning to port; stand-on: manoeuvring at all while Rule 17(a)(i) applies, turning to port for a vessel on
  the port side, Rule 17(c)): ``kappa_against`` for a turn against the other vessel's expected action (Rule
  14(a), 17(c)), κ for any other (:func:`violation_weights`).
- ``transition`` f_Trans = κ_TC if any relevant target triggers a Hagen et al. 2018 transition:
  switching sides while overtaking or being overtaken, a port move in a starboard crossing, a head-on
  target moving from port to starboard.
- ``speed_deviation`` f_Uref = K_P (1 − P); ``course_deviation`` f_χref = K_χ χ_ca² (side-dependent K_χ).
- ``speed_change`` f_ΔU = K_ΔP |P − P_last|; ``course_change`` f_Δχ = K_Δχ (χ_ca − χ_last)², K_Δχ by the
  side of the change; while a maneuver is in force, leaving it adds ``switch_cost`` to one of the two
  (course_change if χ_ca changes, else speed_change): hysteresis against zig-zag (Rules 8 and 16); a course
  change under ``min_alteration_rad`` (30°) pays it as well (Rule 8(b): readily apparent, no small alterations).

The total is the plain sum of the seven terms (linearly additive, as the paper requires). The original
SB-MPC takes max_i max_t of (C R + κ μ + κ_TC τ) instead; see ``docs/planner.md``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numba import njit
from numpy.typing import NDArray

from colav_explain.planner import encounter as enc
from colav_explain.planner.cpa import cpa_and_hazard
from colav_explain.planner.params import SbmpcParams
from colav_explain.planner.prediction import OwnPrediction

Array = NDArray[np.float64]

COST_NAMES = ("collision", "colregs", "transition", "speed_deviation", "course_deviation", "speed_change",
              "course_change")
"""The seven cost components, in the order they are summed."""

(NO_VIOLATION, VIOLATION_STARBOARD_PASSING, VIOLATION_PORT_TURN, VIOLATION_CROSSING_AHEAD, VIOLATION_COLLISION,
 VIOLATION_STAND_ON_ACTION) = range(6)
VIOLATIONS = ("none", "a starboard-to-starboard passing", "a turn to port", "crossing ahead",
              "standing on into a collision", "manoeuvring while the stand-on vessel")
"""Why a candidate violates a target's rule; index = violation code (new codes are appended)."""
NO_TRANSITION, TRANSITION_SIDE_SWITCH, TRANSITION_PORT_MOVE, TRANSITION_PORT_TO_STARBOARD = range(4)
TRANSITIONS = ("none", "switching sides while overtaking", "port move in a starboard crossing",
               "head-on target moving from port to starboard")
"""Which Hagen-2018 transition a candidate triggers; index = transition code."""


@dataclass(frozen=True, slots=True, eq=False)
class Measures:
    """The quantities that give the costs meaning, per candidate (k) and target (i)."""

    cpa_m: Array
    """(k, i) CPA distance along the candidate's prediction."""
    tcpa_s: Array
    """(k, i) time of that CPA after the planning time."""
    side_at_cpa: NDArray[np.int64]
    """(k, i) +1: target passes on own starboard side, −1: on own port side."""
    crosses_ahead: NDArray[np.bool_]
    """(k, i) own ship is ahead of the target's beam at CPA (passes ahead of its bow)."""
    violation: NDArray[np.int64]
    """(k, i) violation code (index into :data:`VIOLATIONS`), 0 when compliant or not relevant."""
    transition: NDArray[np.int64]
    """(k, i) transition code (index into :data:`TRANSITIONS`)."""
    hazard: Array
    """(k, i) max_t C R for the target (0 if not relevant)."""
    hazard_time_s: Array
    """(k, i) time of that maximum (nan if none)."""
    tail_hazard: Array
    """(k, i) C R at the CPA of the straight-line tail beyond the horizon (0 if none; ``planner.cpa``)."""
    tail_hazard_time_s: Array
    """(k, i) time of that CPA (nan if none)."""
    aspect_at_cpa_rad: Array
    """(k, i) own ship's bearing from the target's course at the CPA (the side of its track; transitions)."""


def _readonly(*arrays: NDArray) -> tuple[NDArray, ...]:
    for a in arrays:
        a.setflags(write=False)
    return arrays


@njit(cache=True)
def _rules(cpa: Array, side: NDArray[np.int64], crosses_ahead: NDArray[np.bool_], aspect_cpa: Array,
           situation: NDArray[np.int64], relative_bearing_rad: Array, aspect_rad: Array, assessed: NDArray[np.bool_],
           stand_on_stage: NDArray[np.int64], contact_m: Array, course_offsets_rad: Array,
           maneuvering: NDArray[np.bool_], band: float) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Violation and transition codes (k, i), rule by rule; within each, a later rule overrides an earlier one."""
    n_cand, n_targets = cpa.shape
    violation = np.full((n_cand, n_targets), NO_VIOLATION, dtype=np.int64)
    transition = np.full((n_cand, n_targets), NO_TRANSITION, dtype=np.int64)
    for i in range(n_targets):
        sit, close = situation[i], assessed[i]
        head_on, give_way = sit == enc.HEAD_ON, sit == enc.CROSSING_GIVE_WAY
        # Rule 17: keep course and speed at 17(a)(i); never to port for a vessel on the port side (17(c)), also
        # when overtaken by a vessel on the port side
        port_side = relative_bearing_rad[i] < 0.0
        stand_on = (sit == enc.CROSSING_STAND_ON) or ((sit == enc.OVERTAKEN) and port_side)
        keep = stand_on_stage[i] == enc.STAND_ON_KEEP
        rel0, asp0 = relative_bearing_rad[i], aspect_rad[i]
        start_starboard = rel0 >= 0.0
        start_aspect_starboard = asp0 >= 0.0
        sided = (abs(rel0) >= band) and (abs(rel0) <= np.pi - band)
        aspect_sided = (abs(asp0) >= band) and (abs(asp0) <= np.pi - band)
        # overtaking or overtaken, on near-parallel courses: the side is that of the target's track the own ship
        # is on (the target's view), which the own ship's heading swinging through a turn does not change
        overtake = (sit == enc.OVERTAKING) or (sit == enc.OVERTAKEN)
        for k in range(n_cand):
            port_turn = course_offsets_rad[k] < 0.0
            starboard_side = side[k, i] > 0
            # COLREG violation, judged for every assessed target (not gated by the candidate's own CPA)
            v = NO_VIOLATION
            if head_on and port_turn:
                v = VIOLATION_PORT_TURN
            if head_on and starboard_side:
                v = VIOLATION_STARBOARD_PASSING
            if give_way and port_turn:
                v = VIOLATION_PORT_TURN
            if give_way and crosses_ahead[k, i]:
                v = VIOLATION_CROSSING_AHEAD
            if keep and maneuvering[k]:
                v = VIOLATION_STAND_ON_ACTION
            # a port turn for a vessel on the port side breaks 17(c) at every stage, the graver rule at 17(a)(i)
            if stand_on and port_turn:
                v = VIOLATION_PORT_TURN
            # on a collision course the passing side and "ahead" are undefined: not keeping clear is the violation
            colliding = cpa[k, i] < contact_m[i]
            if (head_on or give_way) and colliding:
                v = VIOLATION_COLLISION
            violation[k, i] = v if close else NO_VIOLATION
            t = NO_TRANSITION
            if overtake and aspect_sided and ((aspect_cpa[k, i] >= 0.0) != start_aspect_starboard):
                t = TRANSITION_SIDE_SWITCH
            if give_way and start_starboard and starboard_side and port_turn:
                t = TRANSITION_PORT_MOVE
            if head_on and not start_starboard and sided and starboard_side:
                t = TRANSITION_PORT_TO_STARBOARD
            if not (close and not colliding):
                t = NO_TRANSITION
            # standing on at 17(a)(i) is the rule: the give-way vessel's track, not the own ship, decides the side
            if keep and not maneuvering[k]:
                t = NO_TRANSITION
            transition[k, i] = t
    return violation, transition


def _judge(cpa: Array, side: NDArray[np.int64], crosses_ahead: NDArray[np.bool_], aspect_cpa: Array,
           encounter: enc.Encounter, contact_m: Array, course_offsets_rad: Array, params: SbmpcParams,
           assessed: NDArray[np.bool_], stand_on_stage: NDArray[np.int64],
           maneuvering: NDArray[np.bool_]) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """(k, i) violation and transition codes of the passing geometry at CPA (compiled ``_rules``)."""
    return _rules(cpa, side, crosses_ahead, aspect_cpa, encounter.situation, encounter.relative_bearing_rad,
                  encounter.aspect_rad, assessed, stand_on_stage, np.ascontiguousarray(contact_m, dtype=np.float64),
                  np.ascontiguousarray(course_offsets_rad, dtype=np.float64), maneuvering,
                  float(params.side_deadband_rad))


def measure(pred: OwnPrediction, targets_north_m: Array, targets_east_m: Array, targets_vn_mps: Array,
            targets_ve_mps: Array, targets_course_rad: Array, safe_distance_m: Array, contact_m: Array,
            relevant: NDArray[np.bool_],
            encounter: enc.Encounter, own_course_rad: float, course_offsets_rad: Array,
            params: SbmpcParams, assessed: NDArray[np.bool_], stand_on_stage: NDArray[np.int64],
            maneuvering: NDArray[np.bool_], speed_ref_mps: float = 0.0) -> Measures:
    """Evaluate CPA, passing geometry, hazard, violations and transitions for every candidate × target.

    ``contact_m`` is the CPA below which the hulls touch ((L_own + L_i) / 2). ``relevant`` masks the targets
    counted in the hazard (every target); ``assessed`` the COLREG-assessed ones, whose violations and
    transitions are judged for every candidate whatever its own CPA; ``stand_on_stage`` is the Rule 17 stage
    per target and ``maneuvering`` (k,) marks the candidates that leave the autopilot's references.
    ``speed_ref_mps`` is the floor of the relative speed in C (the autopilot's speed reference).
    """
    # CPA along each prediction, passing geometry at CPA and hazard C R of the relevant targets (compiled, planner.cpa)
    cpa, tcpa, side, crosses_ahead, aspect_cpa, hazard, hazard_time, tail, tail_time = cpa_and_hazard(
        pred.north_m, pred.east_m, pred.velocity_north_mps, pred.velocity_east_mps, pred.time_s, targets_north_m,
        targets_east_m, targets_vn_mps, targets_ve_mps, np.ascontiguousarray(targets_course_rad, dtype=np.float64),
        float(own_course_rad), safe_distance_m, relevant, params.k_coll, params.p_exponent, params.q_exponent,
        float(speed_ref_mps), params.horizon_s)
    violation, transition = _judge(cpa, side, crosses_ahead, aspect_cpa, encounter, contact_m, course_offsets_rad,
                                   params, assessed, stand_on_stage, maneuvering)
    return Measures(*_readonly(cpa, tcpa, side, crosses_ahead, violation, transition, hazard, hazard_time, tail,
                               tail_time, aspect_cpa))


def rejudge(m: Measures, encounter: enc.Encounter, contact_m: Array, course_offsets_rad: Array, params: SbmpcParams,
            assessed: NDArray[np.bool_], stand_on_stage: NDArray[np.int64],
            maneuvering: NDArray[np.bool_]) -> Measures:
    """The measures of the same predictions judged at other Rule 17 stages: new violations and transitions.

    CPA, passing geometry and hazards do not depend on the stages, so they are kept (no second CPA pass); the
    arguments mean what they mean in :func:`measure`.
    """
    violation, transition = _judge(m.cpa_m, m.side_at_cpa, m.crosses_ahead, m.aspect_at_cpa_rad, encounter, contact_m,
                                   course_offsets_rad, params, assessed, stand_on_stage, maneuvering)
    return replace(m, violation=_readonly(violation)[0], transition=_readonly(transition)[0])


def with_port_turns_against(m: Measures, seen: NDArray[np.bool_], situation: NDArray[np.int64],
                            relative_bearing_rad: Array, course_offsets_rad: Array) -> Measures:
    """Port turns towards the ``seen`` targets (hazard-only on a collision course) head-on or on the port side.

    A port turn for a head-on vessel (Rule 14(a)) or for a crossing or overtaking vessel on the own port side
    (Rule 17(c)) works against that vessel's own action to starboard whether or not a Rule 7 risk of collision is
    established yet by its time: a target on a collision course (straight-line CPA inside the Rule 7 ring) that some
    candidate brings inside its safety distance is seen by the planner, so these two rules are judged for it too
    (the other rules wait for the assessment; a clear passing is judged for none).
    """
    port_side = relative_bearing_rad < 0.0
    against = seen & ((situation == enc.HEAD_ON) | ((situation == enc.CROSSING_STAND_ON) & port_side)
                      | ((situation == enc.OVERTAKEN) & port_side))
    if not against.any():
        return m
    port = (course_offsets_rad < 0.0)[:, None] & against[None, :]
    violation = np.where(port, VIOLATION_PORT_TURN, m.violation)
    violation.setflags(write=False)
    return replace(m, violation=violation)


def without_side_switches_far_astern(m: Measures, far: NDArray[np.bool_], situation: NDArray[np.int64]) -> Measures:
    """Being overtaken, "switching sides" counts only while the overtaker is within the Rule 7 ring d_close,i.

    ``far`` (n_targets,) marks the targets outside d_close,i now. Hagen et al. 2018 (the Autosea SB-MPC) enter the
    being-overtaken state, and with it this transition, only for an obstacle within d_close: an alteration across
    the track of a vessel still far astern does not embarrass it (Rule 13 leaves it the whole room to keep out of
    the way); across its bow once it is close, it does.
    """
    lifted = (far & (situation == enc.OVERTAKEN))[None, :] & (m.transition == TRANSITION_SIDE_SWITCH)
    if not lifted.any():
        return m
    transition = np.where(lifted, NO_TRANSITION, m.transition)
    transition.setflags(write=False)
    return replace(m, transition=transition)


def collision_cost(m: Measures) -> Array:
    """f_DO: the largest C·R over targets and samples."""
    return m.hazard.max(axis=1, initial=0.0)


def violation_weights(m: Measures, situation: NDArray[np.int64], params: SbmpcParams) -> Array:
    """(k, i) COLREG penalty of each candidate's violation towards each target (0 when none).

    ``kappa_against`` for a turn against the other vessel's expected action — in a head-on a port turn or a
    starboard-to-starboard passing (Rule 14(a): each alters to starboard), a port turn of the stand-on vessel
    for a vessel on her port side (Rule 17(c)) — since the other vessel's own action (to starboard) then closes
    the two ships instead of opening them; κ for any other (crossing ahead, a port turn in a give-way crossing,
    manoeuvring at 17(a)(i), standing on into a collision, which the collision term weighs anyway).
    """
    v = m.violation
    port_turn_against = (v == VIOLATION_PORT_TURN) & (situation != enc.CROSSING_GIVE_WAY)[None, :]
    against = (v == VIOLATION_STARBOARD_PASSING) | port_turn_against
    return np.where(v == NO_VIOLATION, 0.0, np.where(against, params.kappa_against, params.kappa))


def colregs_cost(m: Measures, situation: NDArray[np.int64], params: SbmpcParams) -> Array:
    """f_CLRG: the sum over targets of the weight of the rule broken towards each (:func:`violation_weights`).

    Summed, not the largest: in a multi-vessel encounter where every alteration breaks some rule, a candidate
    that breaks the rule towards one more vessel must still cost more.
    """
    return violation_weights(m, situation, params).sum(axis=1)


def transition_cost(m: Measures, params: SbmpcParams) -> Array:
    """f_Trans = κ_TC when the candidate triggers any Hagen-2018 transition (assessed targets)."""
    return params.kappa_tc * (m.transition != NO_TRANSITION).any(axis=1)


def speed_deviation_cost(speed_factors: Array, params: SbmpcParams) -> Array:
    """f_Uref = K_P (1 − P)."""
    return params.k_p * (1.0 - speed_factors)


def course_deviation_cost(course_offsets_rad: Array, params: SbmpcParams) -> Array:
    """f_χref = K_χ χ_ca², with K_χ for starboard or port offsets."""
    weight = np.where(course_offsets_rad >= 0.0, params.k_chi_starboard, params.k_chi_port)
    return weight * course_offsets_rad**2


def speed_change_cost(speed_factors: Array, last_speed_factor: float, params: SbmpcParams,
                      course_offsets_rad: Array | None = None, last_course_offset_rad: float = 0.0,
                      switch_cost: float = 0.0) -> Array:
    """f_ΔU = K_ΔP |P − P_last|, plus ``switch_cost`` when only the speed factor leaves the maneuver in force."""
    cost = params.k_dp * np.abs(speed_factors - last_speed_factor)
    if switch_cost and course_offsets_rad is not None:
        switch = (speed_factors != last_speed_factor) & (course_offsets_rad == last_course_offset_rad)
        cost = cost + switch_cost * switch
    return cost


def course_change_cost(course_offsets_rad: Array, last_course_offset_rad: float, params: SbmpcParams,
                       switch_cost: float = 0.0) -> Array:
    """f_Δχ = K_Δχ (χ_ca − χ_last)², K_Δχ for a change to starboard or to port, plus the switching cost.

    While a maneuver is in force the planner passes ``switch_cost`` > 0: every candidate with another course
    offset pays it (Rules 8 and 16: hold one substantial action unless another is markedly better). A change
    smaller than ``min_alteration_rad`` pays ``params.switch_cost`` too (Rule 8(b): no small alterations).
    """
    change = course_offsets_rad - last_course_offset_rad
    weight = np.where(change >= 0.0, params.k_dchi_starboard, params.k_dchi_port)
    small = (change != 0.0) & (np.abs(change) < params.min_alteration_rad - 1e-12)
    moved = course_offsets_rad != last_course_offset_rad
    return weight * change**2 + switch_cost * moved + params.switch_cost * small
