"""COLREG situation of each target at the planning time, and the own ship's role (pure, vectorised).

Situation (own ship's point of view), decided in this order:

1. ``none``: a ship is stationary, or the range is opening (the target has passed);
2. ``overtaken``: the target comes up from more than 22.5° abaft own beam and is faster (Rule 13;
   own ship stands on, Rule 17);
3. ``overtaking``: own ship comes up from more than 22.5° abaft the target's beam and is faster (Rule 13;
   own ship keeps out of the way);
4. ``head-on``: target within φ_HO of right ahead and courses reciprocal within φ_HO (Rule 14);
5. ``crossing-give-way``: target on own starboard side (Rule 15);
6. ``crossing-stand-on``: target on own port side (Rule 17).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from colav_explain.geometry import bearing_rad, cpa_tcpa, relative_bearing_rad, velocity
from colav_explain.planner.params import SbmpcParams
from colav_explain.units import wrap_to_pi

SITUATIONS = ("none", "head-on", "overtaking", "overtaken", "crossing-give-way", "crossing-stand-on")
"""Situation names; index = situation code."""
NONE, HEAD_ON, OVERTAKING, OVERTAKEN, CROSSING_GIVE_WAY, CROSSING_STAND_ON = range(6)
TIE_S = 1e-6
"""Margin of the time thresholds (s): a TCPA within it of a threshold counts as reaching it."""
RULES = (0, 14, 13, 13, 15, 17)
"""COLREG rule that governs the own ship in each situation (0: none)."""
ROLES = ("none", "give-way", "give-way", "stand-on", "give-way", "stand-on")
"""Own ship's role in each situation (in a head-on both ships give way)."""
STAND_ON_STAGES = ("none", "17(a)(i)", "17(a)(ii)", "17(b)")
"""Rule 17 stage of a stand-on own ship per target; index = stage code."""
STAND_ON_NONE, STAND_ON_KEEP, STAND_ON_MAY_ACT, STAND_ON_MUST_ACT = range(4)
"""Not stand-on; keep course and speed (17(a)(i)); may act alone (17(a)(ii)); must act (17(b))."""


@dataclass(frozen=True, slots=True, eq=False)
class Encounter:
    """Per-target geometry and COLREG situation at the planning time (arrays of shape (n_targets,))."""

    situation: NDArray[np.int64]
    """Situation code, an index into :data:`SITUATIONS`."""
    range_m: NDArray[np.float64]
    bearing_rad: NDArray[np.float64]
    """True bearing of the target from own ship."""
    relative_bearing_rad: NDArray[np.float64]
    """Bearing of the target relative to own course, positive to starboard."""
    aspect_rad: NDArray[np.float64]
    """Bearing of own ship relative to the target's course, positive to the target's starboard."""
    cpa_m: NDArray[np.float64]
    """Straight-line (current velocities) CPA distance."""
    tcpa_s: NDArray[np.float64]
    """Straight-line time to CPA (0 when the range is opening)."""


def classify(own_north_m: float, own_east_m: float, own_course_rad: float, own_speed_mps: float,
             north_m: NDArray[np.float64], east_m: NDArray[np.float64], course_rad: NDArray[np.float64],
             speed_mps: NDArray[np.float64], params: SbmpcParams) -> Encounter:
    """Classify every target's COLREG situation as seen from the own ship."""
    brg = bearing_rad(own_north_m, own_east_m, north_m, east_m)
    rel = relative_bearing_rad(own_course_rad, brg)
    aspect = relative_bearing_rad(course_rad, brg + np.pi)
    rng = np.hypot(north_m - own_north_m, east_m - own_east_m)
    own_vn, own_ve = velocity(own_course_rad, own_speed_mps)
    vn, ve = velocity(course_rad, speed_mps)
    cpa, tcpa = cpa_tcpa(north_m - own_north_m, east_m - own_east_m, vn - own_vn, ve - own_ve)
    closing = ((north_m - own_north_m) * (vn - own_vn) + (east_m - own_east_m) * (ve - own_ve)) < 0.0
    moving = (speed_mps > params.moving_speed_mps) & (own_speed_mps > params.moving_speed_mps)
    abaft = params.overtaking_angle_rad
    reciprocal = np.abs(wrap_to_pi(course_rad - own_course_rad - np.pi)) < params.head_on_angle_rad
    situation = np.where(rel >= 0.0, CROSSING_GIVE_WAY, CROSSING_STAND_ON)
    situation = np.where((np.abs(rel) < params.head_on_angle_rad) & reciprocal, HEAD_ON, situation)
    situation = np.where((np.abs(aspect) > abaft) & (own_speed_mps > speed_mps), OVERTAKING, situation)
    situation = np.where((np.abs(rel) > abaft) & (speed_mps > own_speed_mps), OVERTAKEN, situation)
    situation = np.where(moving & closing, situation, NONE).astype(np.int64)
    return Encounter(situation, rng, brg, rel, aspect, cpa, tcpa)


def stand_on_stage(situation: NDArray[np.int64], cpa_m: NDArray[np.float64], entry_s: NDArray[np.float64],
                   safe_distance_m: NDArray[np.float64], params: SbmpcParams) -> NDArray[np.int64]:
    """Rule 17 stage per target for a stand-on own ship (crossing stand-on or overtaken).

    From the straight-line track: while its CPA is clear of d_safe,i, or it enters d_safe,i later than
    ``stand_on_may_act_tcpa_s`` from now (``entry_s``), keep course and speed (17(a)(i)); once the give-way vessel
    has not acted by then, the own ship may act alone (17(a)(ii)); below ``stand_on_must_act_tcpa_s`` it must act
    (17(b)). (The parameter names keep "tcpa" from the scenario format; the time is to the entry into d_safe,i.)
    """
    stand_on = (situation == CROSSING_STAND_ON) | (situation == OVERTAKEN)
    risk = cpa_m < safe_distance_m
    stage = np.where(stand_on, STAND_ON_KEEP, STAND_ON_NONE)
    # thresholds compared with a 1 µs margin: a designed geometry often puts the TCPA exactly on them, and the
    # decision must not depend on rounding (the same in every frame)
    stage = np.where(stand_on & risk & (entry_s <= params.stand_on_may_act_tcpa_s + TIE_S), STAND_ON_MAY_ACT, stage)
    stage = np.where(stand_on & risk & (entry_s <= params.stand_on_must_act_tcpa_s + TIE_S), STAND_ON_MUST_ACT, stage)
    out = stage.astype(np.int64)
    out.setflags(write=False)
    return out
