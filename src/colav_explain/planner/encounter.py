"""COLREG situation of each target at the planning time, and the own ship's role (pure; one compiled pass).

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

from colav_explain.jit import njit
from colav_explain.planner.params import SbmpcParams
from colav_explain.sim.state import frozen, kernel_array
from colav_explain.sim.vessel_models import wrap_kernel
from colav_explain.values import slot_init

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


@slot_init
@dataclass(frozen=True, slots=True, eq=False)
class Encounter:
    """Per-target geometry and COLREG situation at the planning time (read-only arrays of shape (n_targets,)).

    The geometry is one (6, n_targets) block; each quantity is a row of it (a view made on access).
    """

    situation: NDArray[np.int64]
    """Situation code, an index into :data:`SITUATIONS`."""
    geometry: NDArray[np.float64]
    """(6, n_targets) range (m), bearing, relative bearing, aspect (rad), straight-line CPA (m) and TCPA (s)."""

    @property
    def range_m(self) -> NDArray[np.float64]:
        """Range of the target from own ship."""
        return self.geometry[0]

    @property
    def bearing_rad(self) -> NDArray[np.float64]:
        """True bearing of the target from own ship."""
        return self.geometry[1]

    @property
    def relative_bearing_rad(self) -> NDArray[np.float64]:
        """Bearing of the target relative to own course, positive to starboard."""
        return self.geometry[2]

    @property
    def aspect_rad(self) -> NDArray[np.float64]:
        """Bearing of own ship relative to the target's course, positive to the target's starboard."""
        return self.geometry[3]

    @property
    def cpa_m(self) -> NDArray[np.float64]:
        """Straight-line (current velocities) CPA distance."""
        return self.geometry[4]

    @property
    def tcpa_s(self) -> NDArray[np.float64]:
        """Straight-line time to CPA (0 when the range is opening)."""
        return self.geometry[5]


@njit(cache=True)
def _classify_kernel(own_north_m: float, own_east_m: float, own_course_rad: float, own_speed_mps: float,
                     north_m: NDArray[np.float64], east_m: NDArray[np.float64], course_rad: NDArray[np.float64],
                     speed_mps: NDArray[np.float64], moving_speed_mps: float, head_on_angle_rad: float,
                     overtaking_angle_rad: float) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
    """Situation codes and the (6, n_targets) geometry: range, bearing, relative bearing, aspect, CPA, TCPA."""
    n = north_m.shape[0]
    situation = np.empty(n, dtype=np.int64)
    geometry = np.empty((6, n))
    own_vn, own_ve = own_speed_mps * np.cos(own_course_rad), own_speed_mps * np.sin(own_course_rad)
    abaft = overtaking_angle_rad
    for i in range(n):
        dn, de = north_m[i] - own_north_m, east_m[i] - own_east_m
        brg = wrap_kernel(np.arctan2(de, dn))
        rel = wrap_kernel(brg - own_course_rad)
        aspect = wrap_kernel(brg + np.pi - course_rad[i])
        speed = speed_mps[i]
        rvn, rve = speed * np.cos(course_rad[i]) - own_vn, speed * np.sin(course_rad[i]) - own_ve
        # closed-form CPA/TCPA (geometry.cpa_tcpa)
        v2 = rvn * rvn + rve * rve
        tcpa = -(dn * rvn + de * rve) / v2 if v2 > 1e-12 else 0.0
        tcpa = tcpa if tcpa >= 0.0 else 0.0
        geometry[0, i], geometry[1, i], geometry[2, i], geometry[3, i] = np.hypot(dn, de), brg, rel, aspect
        geometry[4, i], geometry[5, i] = np.hypot(dn + rvn * tcpa, de + rve * tcpa), tcpa
        closing = (dn * rvn + de * rve) < 0.0
        moving = (speed > moving_speed_mps) and (own_speed_mps > moving_speed_mps)
        reciprocal = abs(wrap_kernel(course_rad[i] - own_course_rad - np.pi)) < head_on_angle_rad
        # later rules override earlier ones
        code = CROSSING_GIVE_WAY if rel >= 0.0 else CROSSING_STAND_ON
        if abs(rel) < head_on_angle_rad and reciprocal:
            code = HEAD_ON
        if abs(aspect) > abaft and own_speed_mps > speed:
            code = OVERTAKING
        if abs(rel) > abaft and speed > own_speed_mps:
            code = OVERTAKEN
        situation[i] = code if moving and closing else NONE
    return situation, geometry


def classify(own_north_m: float, own_east_m: float, own_course_rad: float, own_speed_mps: float,
             north_m: NDArray[np.float64], east_m: NDArray[np.float64], course_rad: NDArray[np.float64],
             speed_mps: NDArray[np.float64], params: SbmpcParams) -> Encounter:
    """Classify every target's COLREG situation as seen from the own ship (one compiled pass)."""
    def f64(a: NDArray[np.float64]) -> NDArray[np.float64]:
        return kernel_array(a).reshape(-1)

    situation, geometry = _classify_kernel(float(own_north_m), float(own_east_m), float(own_course_rad),
                                           float(own_speed_mps), f64(north_m), f64(east_m), f64(course_rad),
                                           f64(speed_mps), float(params.moving_speed_mps),
                                           float(params.head_on_angle_rad), float(params.overtaking_angle_rad))
    return Encounter(*frozen(situation, geometry))


@njit(cache=True)
def stand_on_stage(situation: int, cpa_m: float, entry_s: float, safe_distance_m: float, may_act_s: float,
                   must_act_s: float) -> int:
    """Rule 17 stage of one target for a stand-on own ship (crossing stand-on or overtaken); compiled.

    From the straight-line track: while its CPA is clear of d_safe,i (m), or it enters d_safe,i later than
    ``may_act_s`` (``stand_on_may_act_tcpa_s``) from now (``entry_s``, s), keep course and speed (17(a)(i)); once
    the give-way vessel has not acted by then, the own ship may act alone (17(a)(ii)); below ``must_act_s``
    (``stand_on_must_act_tcpa_s``) it must act (17(b)). (The parameter names keep "tcpa" from the scenario format;
    the time is to the entry into d_safe,i.)
    """
    stand_on = situation in (CROSSING_STAND_ON, OVERTAKEN)
    risk = cpa_m < safe_distance_m
    stage = STAND_ON_KEEP if stand_on else STAND_ON_NONE
    # thresholds compared with a 1 µs margin: a designed geometry often puts the TCPA exactly on them, and the
    # decision must not depend on rounding (the same in every frame)
    if stand_on and risk and entry_s <= may_act_s + TIE_S:
        stage = STAND_ON_MAY_ACT
    if stand_on and risk and entry_s <= must_act_s + TIE_S:
        stage = STAND_ON_MUST_ACT
    return stage
