"""COLREG and safety scores of a finished encounter, from the trajectories alone (planner-agnostic).

The formulas are those of Woerner, Benjamin, Novitzky & Leonard, "Quantifying protocol evaluation for
autonomous collision avoidance", Autonomous Robots 43(4), 2019, in the formulation of Hagen, Vassbotn,
Skogvold, Johansen & Brekke, "Safety and COLREG evaluation for marine collision avoidance algorithms",
Ocean Engineering 288:115991, 2023 (equation numbers below are Hagen 2023's, as tagged in the open
reconstruction ``marinehdk/colav-simulator`` ``evaluation/scoring.py``). Every score lies in [0, 1], 1 best.

Angles: α is the contact angle, the bearing of the own ship seen from the target relative to the target's
course (positive to the target's starboard, in [−π, π)); β is the relative bearing of the target from the
own ship, clockwise from the bow, in [0, 2π). Stages follow the range between the ships: stage 2 inside
``stage2_range_m``, stage 3 inside ``stage3_range_m``, stage 4 inside ``stage4_range_m``.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from colav_explain.geometry import bearing_rad, relative_bearing_rad
from colav_explain.planner import encounter as enc
from colav_explain.units import wrap_to_pi

Array = NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class ScoreParams:
    """Parameters of the scores: Hagen 2023 Table 6 (``oe2023_simulated-v1``) and NTNU's evaluator weights."""

    stage2_range_m: float = 1900.0
    stage3_range_m: float = 700.0
    stage4_range_m: float = 200.0
    r_pref_m: float = 200.0
    """Preferred passing distance: no range penalty at or beyond it."""
    r_min_m: float = 100.0
    r_nm_m: float = 50.0
    """Near-miss range."""
    r_col_m: float = 35.0
    """Collision range: the range score is 0 inside it."""
    gamma_min: float = 0.2
    gamma_nm: float = 0.3
    gamma_col: float = 0.5
    gamma_alpha: float = 0.25
    gamma_beta: float = 0.75
    course_md_rad: float = math.radians(2.0)
    """Δχ_md: a course change up to this is no manoeuvre at all."""
    course_app_rad: float = math.radians(30.0)
    """Δχ_app: a course change of at least this is readily apparent."""
    speed_md: float = 0.07
    """Δu_md: relative speed reduction that is no manoeuvre."""
    speed_app: float = 0.25
    """Δu_app: relative speed reduction that is readily apparent."""
    ho_starboard_min_rad: float = math.radians(10.0)
    ho_starboard_app_rad: float = math.radians(30.0)
    gamma_ho_nsb: float = 0.4
    gamma_ho_sts: float = 0.6
    gamma_ahead_ot: float = 0.3
    gamma_ahead_cr: float = 0.5
    ahead_ot_rad: float = math.radians(45.0)
    ahead_cr_low_rad: float = math.radians(-25.0)
    ahead_cr_high_rad: float = math.radians(165.0)
    port_turn_rad: float = math.radians(2.0)
    """A port turn of at least this in stage 4 with the contact to starboard breaks Rule 17(c)."""

    def to_dict(self) -> dict[str, float]:
        """All parameters by name (radians as stored)."""
        return asdict(self)


DEFAULT_SCORE_PARAMS = ScoreParams()


def range_score(r_m: float, p: ScoreParams = DEFAULT_SCORE_PARAMS) -> float:
    """S_r, the range score at CPA (Hagen 2023 Eq. 3)."""
    if r_m >= p.r_pref_m:
        return 1.0
    if r_m >= p.r_min_m:
        return 1.0 - p.gamma_min * (p.r_pref_m - r_m) / (p.r_pref_m - p.r_min_m)
    if r_m >= p.r_nm_m:
        return 1.0 - p.gamma_min - p.gamma_nm * (p.r_min_m - r_m) / (p.r_min_m - p.r_nm_m)
    if r_m >= p.r_col_m:
        return 1.0 - p.gamma_min - p.gamma_nm - p.gamma_col * (p.r_nm_m - r_m) / (p.r_nm_m - p.r_col_m)
    return 0.0


def pose_score(alpha_rad: float, beta_rad: float, p: ScoreParams = DEFAULT_SCORE_PARAMS) -> float:
    """S_θ = γ_α s_α + γ_β s_β, the pose score at CPA (Hagen 2023 Eqs. 4–6); β in [0, 2π)."""
    a = abs(alpha_rad)
    s_alpha = (1.0 - math.cos(a)) / (1.0 - math.cos(math.pi / 2)) if a < math.pi / 2 else 1.0
    if beta_rad < math.pi / 2:
        s_beta = (1.0 - math.cos(beta_rad)) / (1.0 - math.cos(math.pi / 2))
    elif beta_rad > 1.5 * math.pi:
        s_beta = (1.0 - math.cos(beta_rad)) / (1.0 - math.cos(1.5 * math.pi))
    else:
        s_beta = 1.0
    return p.gamma_alpha * s_alpha + p.gamma_beta * s_beta


def safety_score(r_m: float, alpha_rad: float, beta_rad: float, p: ScoreParams = DEFAULT_SCORE_PARAMS) -> float:
    """S_safety = S_r + (1 − S_r) S_θ (Hagen 2023 Eq. 2); 0 inside the collision range."""
    s_r = range_score(r_m, p)
    if s_r == 0.0:
        return 0.0
    return s_r + (1.0 - s_r) * pose_score(alpha_rad, beta_rad, p)


def non_apparent_penalty(delta: float, minimum: float, apparent: float) -> float:
    """P(Δ): 1 up to Δ_md, 0 from Δ_app, 1 − ((Δ − Δ_md)/(Δ_app − Δ_md))² between (Hagen 2023 Eqs. 10–14)."""
    if delta <= minimum:
        return 1.0
    if delta >= apparent:
        return 0.0
    return 1.0 - ((delta - minimum) / (apparent - minimum)) ** 2


def apparent_score(course_change_rad: float, speed_reduction: float, p: ScoreParams = DEFAULT_SCORE_PARAMS) -> float:
    """S_apparent = 1 − ½ P_Δχ − ½ P_Δu (Hagen 2023 Eq. 9), from the largest course change and speed reduction."""
    p_course = non_apparent_penalty(course_change_rad, p.course_md_rad, p.course_app_rad)
    p_speed = non_apparent_penalty(speed_reduction, p.speed_md, p.speed_app)
    return 1.0 - 0.5 * p_course - 0.5 * p_speed


def delay_penalty(range_at_maneuver_m: float | None, p: ScoreParams = DEFAULT_SCORE_PARAMS) -> float:
    """P_delay = (r_3 − r_man)/r_3 for a first manoeuvre inside the stage-3 range r_3, else 0 (Hagen 2023 Eq. 8).

    No manoeuvre at all before CPA (``None``) is the full penalty, 1.
    """
    if range_at_maneuver_m is None:
        return 1.0
    if range_at_maneuver_m >= p.stage3_range_m:
        return 0.0
    return (p.stage3_range_m - range_at_maneuver_m) / p.stage3_range_m


def rule16_score(safety: float, apparent: float, delay: float) -> float:
    """S16 = S_safety · S_apparent · (1 − P_delay): take early and substantial action (Hagen 2023 Eq. 7)."""
    return safety * apparent * (1.0 - delay)


def rule8_score(apparent: float, delay: float) -> float:
    """S8 = S_apparent · (1 − P_delay): action readily apparent and in ample time (Rule 8; Hagen 2023 Eqs. 8–9)."""
    return apparent * (1.0 - delay)


def stage_penalty(course_change_rad: float, speed_reduction: float, p: ScoreParams = DEFAULT_SCORE_PARAMS) -> float:
    """P_stage = ½ P_course + ½ P_speed, P_x = clip((Δx − Δx_md)/(Δx_app − Δx_md), 0, 1) (Hagen 2023 Eqs. 16–23)."""
    p_course = min(max((course_change_rad - p.course_md_rad) / (p.course_app_rad - p.course_md_rad), 0.0), 1.0)
    p_speed = min(max((speed_reduction - p.speed_md) / (p.speed_app - p.speed_md), 0.0), 1.0)
    return 0.5 * p_course + 0.5 * p_speed


def rule17_score(safety: float, stage2: float, stage3: float, port_turn: bool) -> float:
    """S17 = S_safety (1 − P_stage2)(1 − P_stage3)(1 − P_port-turn): stand on, no port turn (Hagen 2023 Eqs. 15, 24)."""
    return safety * (1.0 - stage2) * (1.0 - stage3) * (0.0 if port_turn else 1.0)


def rule13_score(s16: float, alpha_cpa_rad: float, p: ScoreParams = DEFAULT_SCORE_PARAMS) -> float:
    """S13 = S16 − γ P_ahead, P_ahead = 1 when |α_cpa| < 45° (passing ahead of the overtaken ship; Eqs. 25–26)."""
    ahead = abs(alpha_cpa_rad) < p.ahead_ot_rad
    return max(s16 - p.gamma_ahead_ot * float(ahead), 0.0)


def head_on_starboard_penalty(starboard_change_rad: float, p: ScoreParams = DEFAULT_SCORE_PARAMS) -> float:
    """P_nsb: 1 below 10° to starboard, 0 above 30°, 1 − ((Δ − 10°)/20°)² between (Hagen 2023 Eq. 28)."""
    return non_apparent_penalty(starboard_change_rad, p.ho_starboard_min_rad, p.ho_starboard_app_rad)


def starboard_to_starboard_penalty(alpha_rad: float, beta_rad: float) -> float:
    """P_sts = 1 − ((sin α − 1)/2)² ((sin β − 1)/2)² (Hagen 2023 Eq. 29): 0 port to port, 1 starboard to starboard.

    With α positive to the target's starboard and β clockwise from the own bow, a port-to-port passing has
    sin α = sin β = −1 (the reference's "(sin + 1)/2" variant assumes the opposite signs).
    """
    return 1.0 - ((math.sin(alpha_rad) - 1.0) / 2.0) ** 2 * ((math.sin(beta_rad) - 1.0) / 2.0) ** 2


def rule14_score(starboard_change_rad: float, course_change_rad: float, alpha_cpa_rad: float, beta_cpa_rad: float,
                 delay: float, p: ScoreParams = DEFAULT_SCORE_PARAMS) -> float:
    """S14 = (1 − 0.4 P_nsb − 0.6 P_sts)(1 − P_Δχ)(1 − P_delay): head-on, both alter to starboard (Eqs. 27–30)."""
    p_nsb = head_on_starboard_penalty(starboard_change_rad, p)
    p_sts = starboard_to_starboard_penalty(alpha_cpa_rad, beta_cpa_rad)
    p_course = non_apparent_penalty(course_change_rad, p.course_md_rad, p.course_app_rad)
    return max(1.0 - p.gamma_ho_nsb * p_nsb - p.gamma_ho_sts * p_sts, 0.0) * (1.0 - p_course) * (1.0 - delay)


def rule15_score(s16: float, alpha_cpa_rad: float, p: ScoreParams = DEFAULT_SCORE_PARAMS) -> float:
    """S15 = S16 − γ P_ahead, P_ahead = 1 when −25° < α_cpa < 165° (crossing ahead; Hagen 2023 Eqs. 31–32)."""
    ahead = p.ahead_cr_low_rad < alpha_cpa_rad < p.ahead_cr_high_rad
    return max(s16 - p.gamma_ahead_cr * float(ahead), 0.0)


RULE_COLUMNS = ("safety", "rule_8", "rule_13", "rule_14", "rule_15", "rule_16", "rule_17")
"""The scores of one encounter, in column order."""


@dataclass(frozen=True, slots=True)
class EncounterScores:
    """The scores of one own-ship/target encounter; ``None`` where a rule does not apply to the role."""

    safety: float
    rule_8: float | None = None
    rule_13: float | None = None
    rule_14: float | None = None
    rule_15: float | None = None
    rule_16: float | None = None
    rule_17: float | None = None

    @property
    def governing(self) -> float | None:
        """The score of the rule that governs the role (13, 14, 15 or 17), if any."""
        for value in (self.rule_14, self.rule_15, self.rule_13, self.rule_17):
            if value is not None:
                return value
        return None

    def to_dict(self) -> dict[str, Any]:
        """Scores by column name."""
        return {name: getattr(self, name) for name in RULE_COLUMNS}


def _window_changes(course_rad: Array, speed_mps: Array, idx: NDArray[np.intp], course0: float,
                    speed0: float) -> tuple[float, float, float]:
    """Largest |course change|, largest starboard change and largest relative speed reduction over ``idx``."""
    if idx.size == 0:
        return 0.0, 0.0, 0.0
    change = wrap_to_pi(course_rad[idx] - course0)
    reduction = (speed0 - speed_mps[idx]) / speed0 if speed0 > 0 else np.zeros(idx.size)
    return float(np.max(np.abs(change))), max(float(np.max(change)), 0.0), max(float(np.max(reduction)), 0.0)


def score_encounter(own_north_m: Array, own_east_m: Array, own_course_rad: Array, own_speed_mps: Array,
                    tg_north_m: Array, tg_east_m: Array, tg_course_rad: Array, situation: int,
                    p: ScoreParams = DEFAULT_SCORE_PARAMS) -> EncounterScores:
    """Score one encounter from time series sampled at the same times (the realised CPA is the closest sample).

    The evaluation starts when the range first comes inside stage 2 (or at the first sample if already
    inside); course and speed changes are measured from the own ship's course and speed then, up to CPA.
    An encounter that never enters stage 2 gets only its safety score.
    """
    rng = np.hypot(tg_north_m - own_north_m, tg_east_m - own_east_m)
    j = int(np.argmin(rng))
    beta = float(relative_bearing_rad(own_course_rad[j], bearing_rad(own_north_m[j], own_east_m[j], tg_north_m[j],
                                                                      tg_east_m[j]))) % (2.0 * math.pi)
    alpha = float(relative_bearing_rad(tg_course_rad[j], bearing_rad(tg_north_m[j], tg_east_m[j], own_north_m[j],
                                                                      own_east_m[j])))
    safety = safety_score(float(rng[j]), alpha, beta, p)
    inside = np.flatnonzero(rng[: j + 1] <= p.stage2_range_m)
    if situation == enc.NONE or inside.size == 0:
        return EncounterScores(safety)
    start = int(inside[0])
    window = np.arange(start, j + 1)
    course0, speed0 = float(own_course_rad[start]), float(own_speed_mps[start])
    if enc.ROLES[situation] == "stand-on":
        s17 = _stand_on(own_course_rad, own_speed_mps, rng, window, tg_north_m, tg_east_m, own_north_m, own_east_m,
                        safety, p)
        return EncounterScores(safety, rule_13=s17 if situation == enc.OVERTAKEN else None, rule_17=s17)
    dchi, dchi_stbd, du = _window_changes(own_course_rad, own_speed_mps, window, course0, speed0)
    moved = (np.abs(wrap_to_pi(own_course_rad[window] - course0)) > p.course_md_rad) | (
        (speed0 - own_speed_mps[window]) > p.speed_md * speed0)
    onset = np.flatnonzero(moved)
    delay = delay_penalty(float(rng[window[onset[0]]]) if onset.size else None, p)
    apparent = apparent_score(dchi, du, p)
    s16 = rule16_score(safety, apparent, delay)
    s8 = rule8_score(apparent, delay)
    if situation == enc.HEAD_ON:
        return EncounterScores(safety, rule_8=s8, rule_14=rule14_score(dchi_stbd, dchi, alpha, beta, delay, p),
                               rule_16=s16)
    if situation == enc.OVERTAKING:
        return EncounterScores(safety, rule_8=s8, rule_13=rule13_score(s16, alpha, p), rule_16=s16)
    return EncounterScores(safety, rule_8=s8, rule_15=rule15_score(s16, alpha, p), rule_16=s16)


def _stage_changes(course_rad: Array, speed_mps: Array, idx: NDArray[np.intp]) -> tuple[float, float, float]:
    """The changes made during a stage: measured from the course and speed at its first sample."""
    if idx.size == 0:
        return 0.0, 0.0, 0.0
    return _window_changes(course_rad, speed_mps, idx, float(course_rad[idx[0]]), float(speed_mps[idx[0]]))


def _stand_on(own_course_rad: Array, own_speed_mps: Array, rng: Array, window: NDArray[np.intp],
              tg_north_m: Array, tg_east_m: Array, own_north_m: Array, own_east_m: Array,
              safety: float, p: ScoreParams) -> float:
    """S17 over the stages of ``window``; each stage's changes are measured from the course and speed at its entry."""
    r = rng[window]
    stage2 = window[(r <= p.stage2_range_m) & (r > p.stage3_range_m)]
    stage3 = window[(r <= p.stage3_range_m) & (r > p.stage4_range_m)]
    stage4 = window[r <= p.stage4_range_m]
    c2, _, u2 = _stage_changes(own_course_rad, own_speed_mps, stage2)
    c3, _, u3 = _stage_changes(own_course_rad, own_speed_mps, stage3)
    port_turn = False
    if stage4.size:
        turn = wrap_to_pi(own_course_rad[stage4] - own_course_rad[stage4[0]])
        rel = relative_bearing_rad(own_course_rad[stage4], bearing_rad(own_north_m[stage4], own_east_m[stage4],
                                                                        tg_north_m[stage4], tg_east_m[stage4]))
        port_turn = bool(np.any((turn <= -p.port_turn_rad) & (rel > 0.0)))
    return rule17_score(safety, stage_penalty(c2, u2, p), stage_penalty(c3, u3, p), port_turn)
