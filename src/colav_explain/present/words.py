"""The one wording and rounding table of the CLI text, the page and the images, and its Python reader.

``WORDS`` is plain JSON data: the server exports it (``GET /api/words``) so that the page rounds and
names things exactly as the texts and the images do. Every function here reads its rule from the table.
"""

from __future__ import annotations

from typing import Any

from colav_explain.units import course_deg_0_360, deg, mps_to_knots

WORDS: dict[str, Any] = {
    "version": 1,
    "rounding": {
        "distance": {"unit": "m", "steps_m": [[0, 1], [100, 5], [1000, 10]], "nautical_mile_m": 1852.0,
                     "nautical_mile_decimals": 2, "thousands_separator": " ",
                     "rule": "below 100 m to 1 m, below 1 000 m to 5 m, then to 10 m; from 1 852 m in NM to 0.01"},
        "speed": {"unit": "kn", "decimals": 1, "rule": "knots to 0.1"},
        "angle": {"unit": "°", "decimals": 0, "rule": "whole degrees, unsigned (the side is a word)"},
        "course": {"unit": "°", "digits": 3, "rule": "whole degrees 000-359"},
        "duration": {"unit": "s", "minutes_from_s": 120, "rule": "whole seconds; from 120 s as 'M min SS s'"},
    },
    "terms": {
        "collision": "collision risk", "colregs": "COLREG compliance", "transition": "maneuver transition",
        "speed_deviation": "speed deviation", "course_deviation": "course deviation", "speed_change": "speed change",
        "course_change": "course change",
    },
    "situations": {
        "none": "no COLREG situation", "head-on": "head-on", "overtaking": "own ship overtaking",
        "overtaken": "being overtaken", "crossing-give-way": "crossing from starboard",
        "crossing-stand-on": "crossing from port",
    },
    "roles": {"give-way": "own ship gives way", "stand-on": "own ship stands on", "none": ""},
    "clauses": {
        "13": "the overtaking vessel keeps out of the way",
        "14": "both alter course to starboard",
        "15": "the give-way vessel keeps out of the way and avoids crossing ahead",
        "16": "the give-way vessel takes early and substantial action to keep well clear",
        "17(a)(i)": "the stand-on vessel keeps her course and speed",
        "17(a)(ii)": "the stand-on vessel may act by her maneuver alone",
        "17(b)": "the stand-on vessel takes such action as will best aid to avoid collision",
        "17(c)": "the stand-on vessel does not alter course to port for a vessel on her port side",
    },
    "characteristics": {
        "reduced-speed": "reduced speed", "port-turn": "port turn", "starboard-turn": "starboard turn",
        "closer-to-route": "closer to the route", "farther-from-route": "farther from the route",
    },
    "requirements": {
        "reduced-speed": "has a reduced speed", "port-turn": "is a port turn", "starboard-turn": "is a starboard turn",
        "closer-to-route": "is closer to the route", "farther-from-route": "is farther from the route",
        "hold-course": "holds the present heading at full speed", "stop": "stops",
        "candidate": "is that candidate", "larger-cpa": "passes {target} wider",
        "earlier-cpa": "passes {target} earlier",
        "later-cpa": "passes {target} later", "pass-astern": "passes astern of {target}",
        "pass-ahead": "passes ahead of {target}", "nominal": "follows the route",
    },
    "foil_roles": {"fact": "Proposed", "nominal": "Nominal", "alternative": "Alternative", "requested": "Requested"},
    "decisions": {"maneuver": "first maneuver", "change": "change of maneuver", "return": "return to the route",
                  "none": "no change within the look-ahead"},
    "transitions": {
        "switching sides while overtaking": "switch to the other side of {target}'s track in the overtaking",
        "port move in a starboard crossing": "move to port with {target} crossing from starboard",
        "head-on target moving from port to starboard": "head-on {target} drawn from port to starboard",
    },
    "sides": {"starboard": "starboard", "port": "port"},
    "free_to_act": "set aside while the own ship acts for another vessel",
    "not_assessed": "not yet assessed",
    "unassessed": {"passed": "passed", "beyond-range": "beyond the planner's {range} range",
                   "no-risk": "no risk of collision yet: assessed {time} before it comes close"},
}
"""The wording and rounding table (JSON-ready)."""

_R = WORDS["rounding"]


def distance(value_m: float) -> str:
    """A distance as a navigator reads it: '30 m', '215 m', '1 550 m', '1.25 NM'."""
    rule = _R["distance"]
    if value_m >= rule["nautical_mile_m"]:
        return f"{value_m / rule['nautical_mile_m']:.{rule['nautical_mile_decimals']}f} NM"
    step = max(s for start, s in rule["steps_m"] if value_m >= start) if value_m >= 0 else 1
    rounded = round(value_m / step) * step
    return f"{rounded:,}".replace(",", rule["thousands_separator"]) + " m"


def speed(value_mps: float) -> str:
    """A speed in knots: '15.6 kn'."""
    return f"{mps_to_knots(value_mps):.{_R['speed']['decimals']}f} kn"


def angle(value_rad: float) -> str:
    """An unsigned angle in whole degrees: '45°'."""
    return f"{abs(round(deg(value_rad))):.0f}°"


def angle_deg(value_rad: float) -> int:
    """An angle as the whole, signed number of degrees the texts show."""
    return round(deg(value_rad))


def course(value_rad: float) -> str:
    """A course or bearing in three digits: '045°'."""
    value = round(course_deg_0_360(value_rad)) % 360
    return f"{value:0{_R['course']['digits']}d}°"


def seconds(value_s: float) -> str:
    """A duration: '95 s', '2 min 15 s'."""
    s = round(value_s)
    if s < _R["duration"]["minutes_from_s"]:
        return f"{s} s"
    return f"{s // 60} min {s % 60:02d} s"


def clause(name: str) -> str:
    """'Rule 17(a)(i) (the stand-on vessel keeps her course and speed)'."""
    return f"Rule {name} ({WORDS['clauses'][name]})"


def term(name: str) -> str:
    """What a cost term is called."""
    return str(WORDS["terms"][name])


def requirement(kind: str, target: str | None = None) -> str:
    """What a foil request asks of a candidate: 'is a port turn', 'passes astern of TS1'."""
    return str(WORDS["requirements"][kind]).replace("{target}", target or "")



def situation(name: str, role: str, clause_name: str | None, set_aside: bool) -> str:
    """An assessed target's situation: 'crossing from port, own ship stands on, Rule 17(a)(i) (...)[, set aside ...]'.

    The page composes the same words from this table (``format.js`` ``situationWords``).
    """
    role_words = "" if name == "head-on" else str(WORDS["roles"][role])  # in a head-on both give way
    rule = f", {clause(clause_name)}" if clause_name else ""
    if set_aside:
        rule += f", {WORDS['free_to_act']}"
    return f"{WORDS['situations'][name]}{', ' + role_words if role_words else ''}{rule}"


def transition(label: str, target: str) -> str:
    """A planner transition (``cost.TRANSITIONS`` label) as the move the own ship makes: 'move to port with TS1 ...'."""
    return str(WORDS["transitions"][label]).replace("{target}", target)


def unassessed_reason(passed: bool, range_m: float, assess_range_m: float, risk_time_s: float) -> str:
    """Why the planner does not COLREG-assess a target: passed, beyond its range, or no Rule 7 risk yet."""
    table = WORDS["unassessed"]
    if passed:
        return str(table["passed"])
    if range_m >= assess_range_m:
        return str(table["beyond-range"]).replace("{range}", distance(assess_range_m))
    return str(table["no-risk"]).replace("{time}", seconds(risk_time_s))
