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

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from colav_explain.jit import njit
from colav_explain.planner import encounter as enc
from colav_explain.planner.cpa import (
    ASPECT_RAD,
    CPA_M,
    TAIL_HAZARD,
    TAIL_TIME_S,
    TCPA_S,
    cpa_and_hazard,
)
from colav_explain.planner.params import SbmpcParams
from colav_explain.sim.state import frozen, kernel_array
from colav_explain.values import slot_init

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


@slot_init
@dataclass(frozen=True, slots=True, eq=False)
class Measures:
    """The quantities that give the costs meaning, per candidate (k) and target (i).

    Held as the planner's read-only blocks; each quantity is a (k, i) row of one of them (a view made on access,
    so that a plan does not make eleven views that most plans never read).
    """

    values: Array
    """(7, k, i) the CPA pass's values (rows ``cpa.CPA_M`` …, :func:`measure_kernel`)."""
    side_at_cpa: NDArray[np.int64]
    """(k, i) +1: target passes on own starboard side, −1: on own port side."""
    crosses_ahead: NDArray[np.bool_]
    """(k, i) own ship is ahead of the target's beam at CPA (passes ahead of its bow)."""
    judged: Array
    """(2, k, i) the hazards the costs count and their times (the planner's decision: the tails, Rule 17(a)(i))."""
    codes: NDArray[np.int64]
    """(2, k, i) the violation and transition codes judged with them."""

    @property
    def cpa_m(self) -> Array:
        """(k, i) CPA distance along the candidate's prediction."""
        return self.values[CPA_M]

    @property
    def tcpa_s(self) -> Array:
        """(k, i) time of that CPA after the planning time."""
        return self.values[TCPA_S]

    @property
    def violation(self) -> NDArray[np.int64]:
        """(k, i) violation code (index into :data:`VIOLATIONS`), 0 when compliant or not relevant."""
        return self.codes[0]

    @property
    def transition(self) -> NDArray[np.int64]:
        """(k, i) transition code (index into :data:`TRANSITIONS`)."""
        return self.codes[1]

    @property
    def hazard(self) -> Array:
        """(k, i) max_t C R for the target (0 if not relevant)."""
        return self.judged[0]

    @property
    def hazard_time_s(self) -> Array:
        """(k, i) time of that maximum (nan if none)."""
        return self.judged[1]

    @property
    def tail_hazard(self) -> Array:
        """(k, i) C R at the CPA of the straight-line tail beyond the horizon (0 if none; ``planner.cpa``)."""
        return self.values[TAIL_HAZARD]

    @property
    def tail_hazard_time_s(self) -> Array:
        """(k, i) time of that CPA (nan if none)."""
        return self.values[TAIL_TIME_S]

    @property
    def aspect_at_cpa_rad(self) -> Array:
        """(k, i) own ship's bearing from the target's course at the CPA (the side of its track; transitions)."""
        return self.values[ASPECT_RAD]


@njit(cache=True)
def on_port_side(situation: int, relative_bearing_rad: float, aspect_rad: float) -> bool:
    """Whether a target counts as on the own port side for Rule 17(c).

    An overtaker by the side of its track the own ship is on (the own ship on its starboard side: it overtakes on
    the own port side): nearly astern, its relative bearing changes sign as the own heading swings through a turn
    away from it, its track does not. Any other target by its relative bearing (rad, < 0 to port).
    """
    if situation == enc.OVERTAKEN:
        return aspect_rad > 0.0
    return relative_bearing_rad < 0.0


@njit(cache=True)
def _rules(cpa: Array, side: NDArray[np.int64], crosses_ahead: NDArray[np.bool_], aspect_cpa: Array,
           situation: NDArray[np.int64], relative_bearing_rad: Array, aspect_rad: Array, assessed: NDArray[np.bool_],
           stand_on_stage: NDArray[np.int64], contact_m: Array, course_offsets_rad: Array,
           maneuvering: NDArray[np.bool_], band: float, columns: NDArray[np.bool_], codes: NDArray[np.int64]) -> None:
    """The (2, k, i) violation and transition codes, rule by rule; a later rule overrides an earlier one.

    Only the targets ``columns`` selects, into their columns of ``codes`` (the others are left as they are).
    """
    n_cand, n_targets = cpa.shape
    violation, transition = codes[0], codes[1]
    for i in range(n_targets):
        if not columns[i]:
            continue
        sit, close = situation[i], assessed[i]
        head_on, give_way = sit == enc.HEAD_ON, sit == enc.CROSSING_GIVE_WAY
        # Rule 17: keep course and speed at 17(a)(i); never to port for a vessel on the port side (17(c)), also
        # when overtaken by a vessel on the port side
        port_side = on_port_side(sit, relative_bearing_rad[i], aspect_rad[i])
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


@njit(cache=True)
def measure_kernel(nodes: Array, basis: Array, first: NDArray[np.int64], step_s: float, time_s: Array,
                   targets_north_m: Array, targets_east_m: Array, targets_vn_mps: Array, targets_ve_mps: Array,
                   targets_course_rad: Array, own_course_rad: float, safe_distance_m: Array,
                   counted: NDArray[np.bool_], k_coll: float, p_exponent: float, q_exponent: float,
                   speed_floor_mps: float, tail_s: float, situation: NDArray[np.int64], relative_bearing_rad: Array,
                   aspect_rad: Array, assessed: NDArray[np.bool_], stand_on_stage: NDArray[np.int64],
                   contact_m: Array, course_offsets_rad: Array, maneuvering: NDArray[np.bool_], band: float,
                   columns: NDArray[np.bool_], detect: bool, values: Array, side: NDArray[np.int64],
                   ahead: NDArray[np.bool_], codes: NDArray[np.int64]) -> None:
    """``cpa_and_hazard`` then ``_rules`` in one call, for the targets ``columns`` selects, into their columns."""
    cpa_and_hazard(nodes, basis, first, step_s, time_s, targets_north_m, targets_east_m, targets_vn_mps,
                   targets_ve_mps, targets_course_rad, own_course_rad, safe_distance_m, counted, k_coll, p_exponent,
                   q_exponent, speed_floor_mps, tail_s, columns, detect, values, side, ahead)
    _rules(values[CPA_M], side, ahead, values[ASPECT_RAD], situation, relative_bearing_rad, aspect_rad, assessed,
           stand_on_stage, contact_m, course_offsets_rad, maneuvering, band, columns, codes)


def measures(blocks: tuple[Array, NDArray[np.int64], NDArray[np.bool_]], judged: Array,
             codes: NDArray[np.int64]) -> Measures:
    """The filled blocks of :func:`measure_kernel`, made read-only, as :class:`Measures`, judged.

    ``blocks`` the (7, k, i) values (rows ``cpa.CPA_M`` …) and the (k, i) side and ahead blocks; ``judged`` (2, k, i)
    the hazards the costs count and their times, ``codes`` (2, k, i) the violation and transition codes judged anew
    (the planner's decision: the tails, Rule 17(a)(i)).
    """
    values, side, ahead, judged, codes = frozen(*blocks, judged, codes)
    return Measures(values, side, ahead, judged, codes)


@njit(cache=True)
def _port_turns_against(violation: NDArray[np.int64], seen: NDArray[np.bool_], situation: NDArray[np.int64],
                        relative_bearing_rad: Array, aspect_rad: Array, course_offsets_rad: Array) -> None:
    """Port turns towards the ``seen`` targets (hazard-only on a collision course): head-on, from starboard, to port.

    A port turn for a head-on vessel (Rule 14(a)) or for a crossing or overtaking vessel on the own port side
    (Rule 17(c), the side by :func:`on_port_side`) works against that vessel's own action to starboard, and for a
    vessel crossing from starboard it heads across the bow of the vessel the own ship gives way to (Rules 15, 16:
    to starboard or slower, astern of it), whether or not a Rule 7 risk of collision is established yet by its time:
    a target on a collision course (straight-line CPA inside the Rule 7 ring) that some candidate brings inside its
    safety distance is seen by the planner, so these rules are judged for it too (the other rules wait for the
    assessment; a clear passing is judged for none). Writes the (k, i) ``violation`` codes in place.
    """
    for i in range(seen.shape[0]):
        sit = situation[i]
        port_side = on_port_side(sit, relative_bearing_rad[i], aspect_rad[i])
        if seen[i] and (sit == enc.HEAD_ON or sit == enc.CROSSING_GIVE_WAY
                        or ((sit == enc.CROSSING_STAND_ON or sit == enc.OVERTAKEN) and port_side)):
            for k in range(course_offsets_rad.shape[0]):
                if course_offsets_rad[k] < 0.0:
                    violation[k, i] = VIOLATION_PORT_TURN


@njit(cache=True)
def _without_far_side_switches(transition: NDArray[np.int64], far: NDArray[np.bool_],
                               situation: NDArray[np.int64]) -> None:
    """Overtaking or overtaken, "switching sides" counts only while the other vessel is within the ring d_close,i.

    ``far`` (n_targets,) marks the targets outside d_close,i now. The Hagen-2018 transitional cost enters the
    overtaking and being-overtaken states, and with them this transition, only for an obstacle within d_close (the
    Autosea SB-MPC the being-overtaken one, the PSB-MPC library both; docs/planner.md change 19): an
    alteration across the track of a vessel still far astern does not embarrass it (Rule 13 leaves it the whole
    room to keep out of the way), nor, overtaking, one across the track of a vessel far ahead, well astern of it;
    across its bow, or close astern of it, once it is close, it does. Writes the (k, i) ``transition`` codes in place.
    """
    for i in range(far.shape[0]):
        if far[i] and (situation[i] == enc.OVERTAKEN or situation[i] == enc.OVERTAKING):
            for k in range(transition.shape[0]):
                if transition[k, i] == TRANSITION_SIDE_SWITCH:
                    transition[k, i] = NO_TRANSITION


@njit(cache=True)
def _block_sum(values: Array, start: int, n: int) -> float:
    """Σ values[start:start + n], n ≤ 128, in numpy's order: sequential below 8 values, else 8 partial sums."""
    if n < 8:
        total = 0.0
        for i in range(start, start + n):
            total += values[i]
        return total
    r = values[start:start + 8].copy()
    i = 8
    while i < n - n % 8:
        for lane in range(8):
            r[lane] += values[start + i + lane]
        i += 8
    total = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]))
    while i < n:
        total += values[start + i]
        i += 1
    return total


@njit(cache=True)
def _pairwise_sum(values: Array) -> float:
    """Σ values in numpy's pairwise order (``np.sum``), so that sums keep their bits whichever computes them.

    Above 128 values numpy sums the two halves (the first a multiple of 8 long) apart; the halving runs here on
    an explicit stack, since numba caches no recursive function.
    """
    n = values.shape[0]
    if n <= 128:
        return _block_sum(values, 0, n)
    depth = 2 * (64 + 1)
    starts, sizes = np.empty(depth, dtype=np.int64), np.empty(depth, dtype=np.int64)
    combine = np.empty(depth, dtype=np.bool_)
    sums = np.empty(depth)
    starts[0], sizes[0], combine[0] = 0, n, False
    top, done = 1, 0
    while top > 0:
        top -= 1
        start, size = starts[top], sizes[top]
        if combine[top]:  # both halves summed: left + right
            done -= 1
            sums[done - 1] = sums[done - 1] + sums[done]
        elif size <= 128:
            sums[done] = _block_sum(values, start, size)
            done += 1
        else:
            half = size // 2
            half -= half % 8
            combine[top] = True  # revisited after both halves, which are popped left first
            starts[top + 1], sizes[top + 1], combine[top + 1] = start + half, size - half, False
            starts[top + 2], sizes[top + 2], combine[top + 2] = start, half, False
            top += 3
    return sums[0]


@njit(cache=True)
def _weight(violation: int, situation: int, kappa: float, kappa_against: float) -> float:
    """COLREG penalty of one violation code towards a target in ``situation`` (:func:`violation_weights`)."""
    if violation == NO_VIOLATION:
        return 0.0
    against = violation == VIOLATION_STARBOARD_PASSING or (violation == VIOLATION_PORT_TURN
                                                           and situation != enc.CROSSING_GIVE_WAY)
    return kappa_against if against else kappa


@njit(cache=True)
def _weights_kernel(violation: NDArray[np.int64], situation: NDArray[np.int64], kappa: float,
                    kappa_against: float) -> Array:
    """(k, i) :func:`_weight` of every candidate's violation towards every target."""
    n_cand, n_targets = violation.shape
    out = np.empty((n_cand, n_targets))
    for k in range(n_cand):
        for i in range(n_targets):
            out[k, i] = _weight(violation[k, i], situation[i], kappa, kappa_against)
    return out


def violation_weights(m: Measures, situation: NDArray[np.int64], params: SbmpcParams) -> Array:
    """(k, i) COLREG penalty of each candidate's violation towards each target (0 when none).

    ``kappa_against`` for a turn against the other vessel's expected action — in a head-on a port turn or a
    starboard-to-starboard passing (Rule 14(a): each alters to starboard), a port turn of the stand-on vessel
    for a vessel on her port side (Rule 17(c)) — since the other vessel's own action (to starboard) then closes
    the two ships instead of opening them; κ for any other (crossing ahead, a port turn in a give-way crossing,
    manoeuvring at 17(a)(i), standing on into a collision, which the collision term weighs anyway).
    """
    return _weights_kernel(kernel_array(m.violation, np.int64), kernel_array(situation, np.int64), float(params.kappa),
                           float(params.kappa_against))


@njit(cache=True)
def _terms_kernel(hazard: Array, violation: NDArray[np.int64], transition: NDArray[np.int64],
                  situation: NDArray[np.int64], course_offsets_rad: Array, speed_factors: Array,
                  last_course_offset_rad: float, last_speed_factor: float, switch_cost: float, kappa: float,
                  kappa_against: float, kappa_tc: float, k_p: float, k_chi_starboard: float, k_chi_port: float,
                  k_dp: float, k_dchi_starboard: float, k_dchi_port: float, min_alteration_rad: float,
                  small_change_cost: float) -> Array:
    """The (8, k) block: the seven terms in ``COST_NAMES`` order, then their sum (added in that order from 0)."""
    n_cand, n_targets = hazard.shape
    out = np.empty((8, n_cand))
    weights = np.empty(n_targets)
    for k in range(n_cand):
        offset, factor = course_offsets_rad[k], speed_factors[k]
        collision, transitions = 0.0, False
        for i in range(n_targets):
            collision = max(collision, hazard[k, i])
            transitions = transitions or transition[k, i] != NO_TRANSITION
            weights[i] = _weight(violation[k, i], situation[i], kappa, kappa_against)
        out[0, k] = collision
        out[1, k] = _pairwise_sum(weights)
        out[2, k] = kappa_tc * (1.0 if transitions else 0.0)
        out[3, k] = k_p * (1.0 - factor)
        out[4, k] = (k_chi_starboard if offset >= 0.0 else k_chi_port) * (offset * offset)
        speed_change = k_dp * abs(factor - last_speed_factor)
        if switch_cost != 0.0:
            only_speed = factor != last_speed_factor and offset == last_course_offset_rad
            speed_change = speed_change + switch_cost * (1.0 if only_speed else 0.0)
        out[5, k] = speed_change
        change = offset - last_course_offset_rad
        small = change != 0.0 and abs(change) < min_alteration_rad - 1e-12
        out[6, k] = ((k_dchi_starboard if change >= 0.0 else k_dchi_port) * (change * change)
                     + switch_cost * (1.0 if offset != last_course_offset_rad else 0.0)
                     + small_change_cost * (1.0 if small else 0.0))
        total = 0.0
        for term in range(7):
            total = total + out[term, k]
        out[7, k] = total
    return out


def cost_terms(m: Measures, situation: NDArray[np.int64], course_offsets_rad: Array, speed_factors: Array,
               params: SbmpcParams, last_course_offset_rad: float = 0.0, last_speed_factor: float = 1.0,
               switch_cost: float = 0.0) -> tuple[dict[str, Array], Array]:
    """The seven terms (module docstring) as read-only (k,) arrays by name, and their total (one compiled call).

    - collision: the largest C·R over targets (``m.hazard``);
    - colregs: the sum over targets of the weight of the rule broken towards each (:func:`violation_weights`),
      summed, not the largest: in a multi-vessel encounter where every alteration breaks some rule, a candidate
      that breaks the rule towards one more vessel must still cost more;
    - transition: κ_TC when the candidate triggers any Hagen-2018 transition (assessed targets);
    - speed_deviation K_P (1 − P); course_deviation K_χ χ_ca², K_χ for starboard or port offsets;
    - speed_change K_ΔP |P − P_last|, plus ``switch_cost`` when only the speed factor leaves the offsets in force;
    - course_change K_Δχ (χ_ca − χ_last)², K_Δχ for a change to starboard or to port, plus ``switch_cost`` for
      every other course offset (while a maneuver is in force the planner passes ``switch_cost`` > 0: Rules 8
      and 16, hold one substantial action unless another is markedly better), plus ``params.switch_cost`` for a
      change smaller than ``min_alteration_rad`` (Rule 8(b): no small alterations).

    The total is the sum of the seven in ``COST_NAMES`` order.
    """
    out, = frozen(_terms_kernel(
        kernel_array(m.hazard), kernel_array(m.violation, np.int64), kernel_array(m.transition, np.int64),
        kernel_array(situation, np.int64), kernel_array(course_offsets_rad), kernel_array(speed_factors),
        float(last_course_offset_rad), float(last_speed_factor), float(switch_cost), params.kappa,
        params.kappa_against, params.kappa_tc, params.k_p, params.k_chi_starboard, params.k_chi_port, params.k_dp,
        params.k_dchi_starboard, params.k_dchi_port, params.min_alteration_rad, params.switch_cost))
    return dict(zip(COST_NAMES, out[:7], strict=True)), out[7]
