"""Navigator vocabulary: how measures, maneuvers and cost terms are worded. Kept apart from templates."""

from __future__ import annotations

from colav_explain.units import NAUTICAL_MILE_M, mps_to_knots

TERM_LABELS = {
    "collision": "collision risk", "colregs": "COLREG compliance", "transition": "maneuver transition",
    "speed_deviation": "speed deviation", "course_deviation": "course deviation", "speed_change": "speed change",
    "course_change": "course change",
}
"""What each cost term is called in text."""


SITUATION_LABELS = {
    "none": "no COLREG situation", "head-on": "head-on", "overtaking": "own ship overtaking",
    "overtaken": "being overtaken", "crossing-give-way": "crossing from starboard",
    "crossing-stand-on": "crossing from port",
}
"""How each situation id is said in text."""
ROLE_LABELS = {"give-way": "own ship gives way", "stand-on": "own ship stands on", "none": ""}
"""How each role is said in text."""

RULE_DUTIES = {
    13: "the overtaking vessel keeps out of the way",
    14: "in a head-on situation each alters course to starboard",
    15: "the give-way vessel keeps out of the way and avoids crossing ahead",
    17: "the stand-on vessel does not alter course to port for a vessel on her port side",
}
"""The duty each COLREG rule puts on the own ship, in a navigator's words."""


def distance(m: float) -> str:
    """A distance as a navigator reads it at this scale: metres, rounded to 5 m above 100 m."""
    if m >= NAUTICAL_MILE_M:
        return f"{m / NAUTICAL_MILE_M:.2f} NM"
    return f"{round(m / 5.0) * 5:.0f} m" if m >= 100.0 else f"{m:.0f} m"


def speed(mps: float) -> str:
    """A speed in knots."""
    return f"{mps_to_knots(mps):.1f} kn"


def angle(value_deg: float) -> str:
    """An unsigned angle in whole degrees."""
    return f"{abs(round(value_deg)):.0f}°"


def seconds(value_s: float) -> str:
    """A duration in whole seconds (or minutes and seconds above two minutes)."""
    s = round(value_s)
    return f"{s} s" if s < 120 else f"{s // 60} min {s % 60:02d} s"


def turn(course_offset_deg: float) -> str:
    """'starboard 30°', 'port 15°' or 'hold course'."""
    if round(course_offset_deg) == 0:
        return "hold course"
    return f"{'starboard' if course_offset_deg > 0 else 'port'} {angle(course_offset_deg)}"


def _speed_phrase(speed_factor: float, speed_ref_mps: float, gerund: bool = False) -> str:
    if speed_factor >= 1.0:
        return ""
    if speed_factor <= 0.0:
        return " and stopping" if gerund else " and stop"
    return f" and {'slowing' if gerund else 'slow'} to {speed(speed_factor * speed_ref_mps)}"


def maneuver(course_offset_deg: float, speed_factor: float, speed_ref_mps: float) -> str:
    """A whole behaviour: 'starboard 30°', 'hold course and slow to 7.8 kn', 'port 15° and stop'."""
    return turn(course_offset_deg) + _speed_phrase(speed_factor, speed_ref_mps)


def maneuver_order(course_offset_deg: float, speed_factor: float, speed_ref_mps: float) -> str:
    """The behaviour as an order the CAS will carry out: 'alter course 30° to starboard and slow to 7.8 kn'."""
    rounded = round(course_offset_deg)
    t = ("hold course" if rounded == 0 else
         f"alter course {angle(course_offset_deg)} to {'starboard' if rounded > 0 else 'port'}")
    return t + _speed_phrase(speed_factor, speed_ref_mps)


def maneuver_gerund(course_offset_deg: float, speed_factor: float, speed_ref_mps: float) -> str:
    """The behaviour as an alternative: 'holding course', 'turning port 15°', 'turning starboard 30° and stopping'."""
    t = "holding course" if round(course_offset_deg) == 0 else f"turning {turn(course_offset_deg)}"
    return t + _speed_phrase(speed_factor, speed_ref_mps, gerund=True)
