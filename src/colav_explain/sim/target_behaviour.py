"""How a target steers: ``straight`` (constant velocity) or ``give-way`` (a simple COLREG give-way maneuver).

A ``give-way`` target keeps out of the way of the own ship when the own ship is on its starboard side
(Rule 15 crossing, or Rule 14 head-on): once its planned course would bring the own ship within
``GIVE_WAY_CPA_M`` within ``GIVE_WAY_TCPA_S`` (straight-line CPA of the planned course against the own ship's
current velocity), it alters ``GIVE_WAY_ALTERATION_RAD`` to starboard — a substantial alteration, readily
apparent (Rule 8(b)) — and holds it; when the planned course no longer brings a risk (passed, or clear), it
resumes the planned course. Course changes are limited to ``TURN_RATE_RAD_S``. Speed is kept.
The thresholds are tuned for the Telemetron own ship (its Rule 17(a)(ii) point is at 90 s): the target acts
early enough that the own ship can stand on.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from colav_explain.geometry import cpa_tcpa, velocity
from colav_explain.units import rad, wrap_to_pi

Array = NDArray[np.float64]

BEHAVIOURS = ("straight", "give-way")
"""Target behaviours of the scenario format (``targets[i].behaviour``)."""
GIVE_WAY_TCPA_S = 180.0
"""A give-way target acts once the straight-line TCPA of its planned course is this short..."""
GIVE_WAY_CPA_M = 500.0
"""...and its CPA is closer than this."""
GIVE_WAY_ALTERATION_RAD = rad(40.0)
"""Its alteration of course to starboard."""
TURN_RATE_RAD_S = rad(3.0)
"""Its course rate limit."""
_GIVE_WAY_SECTOR = (rad(5.0), rad(112.5))
"""The own ship is on the target's starboard side, forward of 22.5° abaft its beam (the target gives way)."""


def steer(give_way: NDArray[np.bool_], planned_course_rad: Array, north_m: Array, east_m: Array,
          course_rad: Array, speed_mps: Array, own_north_m: float, own_east_m: float, own_course_rad: float,
          own_speed_mps: float, dt_s: float) -> Array:
    """New target courses after ``dt_s``: straight targets keep theirs, give-way targets steer as documented."""
    own_vn, own_ve = velocity(own_course_rad, own_speed_mps)
    vn, ve = velocity(planned_course_rad, speed_mps)
    rel_n, rel_e = own_north_m - north_m, own_east_m - east_m
    own_side = wrap_to_pi(np.arctan2(rel_e, rel_n) - planned_course_rad)
    cpa, tcpa = cpa_tcpa(-rel_n, -rel_e, vn - own_vn, ve - own_ve)
    risk = (tcpa > 0.0) & (tcpa <= GIVE_WAY_TCPA_S + 1e-6) & (cpa < GIVE_WAY_CPA_M)  # 1 µs: frame-independent ties
    starboard = (own_side > _GIVE_WAY_SECTOR[0]) & (own_side < _GIVE_WAY_SECTOR[1])
    wanted = np.where(risk & starboard, planned_course_rad + GIVE_WAY_ALTERATION_RAD, planned_course_rad)
    step = np.clip(wrap_to_pi(wanted - course_rad), -TURN_RATE_RAD_S * dt_s, TURN_RATE_RAD_S * dt_s)
    return np.where(give_way, wrap_to_pi(course_rad + step), course_rad)

