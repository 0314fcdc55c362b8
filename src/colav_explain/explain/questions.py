"""A small offline grammar that maps a plain-English question to a foil.

Examples: "why not turn to port?", "why not slow down?", "why not stop?", "why not hold course?",
"why not keep further from TS2?", "why not pass astern of TS1?", "why not starboard 30?",
"why not a smaller turn?", "why not pass TS1 earlier?", "why now?", "why not 20 s later?". Unknown
questions raise a RequestError that lists what can be asked.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from colav_explain.errors import Problem, RequestError
from colav_explain.explain.foils import NOMINAL, FoilSpec
from colav_explain.explain.timing import DEFAULT_SHIFT_S


@dataclass(frozen=True, slots=True)
class Asked:
    """What a question asks for: a foil, or the same maneuver shifted in time (or both)."""

    foil: FoilSpec | None
    meaning: str
    """How the question was understood, in words."""
    shifts_s: tuple[float, ...] = ()
    """The time shifts to simulate (positive: later)."""

EXAMPLES = (
    "why not turn to port?", "why not turn to starboard?", "why not slow down?", "why not hold course?",
    "why not a smaller turn?", "why not a bigger turn?", "why not keep further from TS1?",
    "why not pass astern of TS1?", "why not pass ahead of TS1?", "why not pass TS1 earlier?",
    "why not pass TS1 later?", "why not starboard 30?", "why not port 15 at half speed?", "why not stop?",
    "why not follow the route?", "why now?", "why not earlier?", "why not 20 s later?",
)
"""Questions the grammar understands (with any target id in place of TS1)."""

_RULES: tuple[tuple[str, str, str], ...] = (
    # (pattern, foil kind or characteristic, meaning); first match wins; {t} is a target id
    (r"\b(astern|behind|stern)\b.*\b{t}\b|\b{t}\b.*\b(astern|behind)\b", "pass-astern", "pass astern of {t}"),
    (r"\b(ahead of|in front of|across the bow of|cross ahead of)\b.*\b{t}\b", "pass-ahead", "pass ahead of {t}"),
    (r"\b(further|farther|more room|more space|more distance|more clearance|larger cpa|bigger cpa|wider)\b.*"
     r"\b{t}\b|\b{t}\b.*\b(further|farther|wider|larger cpa)\b", "larger-cpa", "a larger CPA to {t}"),
    (r"\b(earlier|sooner)\b.*\b{t}\b|\b{t}\b.*\b(earlier|sooner)\b", "earlier-cpa", "an earlier CPA with {t}"),
    (r"\b(later)\b.*\b{t}\b|\b{t}\b.*\blater\b", "later-cpa", "a later CPA with {t}"),
)
_CHARACTERISTIC_RULES: tuple[tuple[str, str, str], ...] = (
    (r"\b(smaller|less|lesser|gentler|closer to (the )?(route|track|course))\b", "closer-to-route",
     "a maneuver closer to the route"),
    (r"\b(bigger|larger|more|harder|sharper|wider|further from (the )?(route|track)|farther from)\b",
     "farther-from-route", "a maneuver farther from the route"),
    (r"\b(port|left)\b", "port-turn", "a turn to port"),
    (r"\b(starboard|right)\b", "starboard-turn", "a turn to starboard"),
    (r"\b(slow|slower|reduce speed|reduced speed|speed reduction|slacken|ease)\b", "reduced-speed", "reduced speed"),
)
_HOLD = r"\b(hold|keep|maintain|stand on|continue on)\b.*\b(course|heading)\b|\bstraight on\b"
_NOMINAL = r"\b(stay on|follow|keep to|back to|return to|resume)\b.*\b(route|track|autopilot|path)\b" \
           r"|\b(do nothing|not (maneuver|manoeuvre)|no (maneuver|manoeuvre))\b"
_NOW = r"\bwhy (now|at this (time|moment)|this early|so early|so soon|so late)\b"
_SHIFT = re.compile(r"\b(earlier|sooner|later|wait)\b")
_SECONDS = re.compile(r"\b(\d{1,3})\s*(s|sec|secs|seconds?)\b|\b(a|one|\d)\s*(min|minutes?)\b")
_SPECIFIC = re.compile(r"\b(port|starboard|left|right)\s*(\d{1,2})\b|\b(\d{1,2})\s*(°|deg|degrees?)?\s*(to\s*)?"
                       r"(port|starboard|left|right)\b")


def _speed_factor(q: str) -> float | None:
    if re.search(r"\bstop\b|\bfull stop\b|\bstopping\b", q):
        return 0.0
    if re.search(r"\bhalf speed\b|\bhalf\b", q):
        return 0.5
    return None


def _shift_s(q: str) -> float:
    found = _SECONDS.search(q)
    if not found:
        return DEFAULT_SHIFT_S
    if found.group(1):
        return float(found.group(1))
    return 60.0 * (1.0 if found.group(3) in ("a", "one") else float(found.group(3)))


def _timing(q: str) -> Asked | None:
    if re.search(_NOW, q):
        return Asked(None, f"why the maneuver now: the same maneuver {_shift_s(q):g} s earlier and later",
                     (-_shift_s(q), _shift_s(q)))
    shift = _SHIFT.search(q)
    if shift is None:
        return None
    later = shift.group(1) in ("later", "wait")
    return Asked(None, f"the same maneuver {_shift_s(q):g} s {'later' if later else 'earlier'}",
                 (_shift_s(q) if later else -_shift_s(q),))


def interpret(question: str, target_ids: tuple[str, ...]) -> Asked:
    """What a question asks about, and a short statement of how it was understood."""
    q = " ".join(question.lower().replace("?", " ").replace("’", "'").split())
    if not q:
        raise RequestError(Problem("<question>", "", "expected a question, e.g. \"why not turn to port?\""))
    for tid in target_ids:
        t = re.escape(tid.lower())
        for pattern, kind, meaning in _RULES:
            if re.search(pattern.replace("{t}", t), q):
                return Asked(FoilSpec(kind, target=tid), meaning.replace("{t}", tid))
    timing = _timing(q)
    if timing is not None:
        return timing
    specific = _SPECIFIC.search(q)
    factor = _speed_factor(q)
    if specific:
        side = specific.group(1) or specific.group(6)
        value = int(specific.group(2) or specific.group(3))
        sign = 1 if side in ("starboard", "right") else -1
        speed = 1.0 if factor is None else factor
        return Asked(FoilSpec("candidate", course_offset_deg=float(sign * value), speed_factor=speed),
                     f"course offset {side} {value}° from the route at speed factor {speed:g}")
    if factor == 0.0:
        return Asked(FoilSpec("stop"), "stop (the cheapest candidate that stops)")
    if re.search(_NOMINAL, q):
        return Asked(NOMINAL, "the nominal: follow the route (the autopilot)")
    if re.search(_HOLD, q):
        return Asked(FoilSpec("hold-course"), "hold the present heading and speed")
    for pattern, name, meaning in _CHARACTERISTIC_RULES:
        if re.search(pattern, q):
            return Asked(FoilSpec("characteristic", characteristic=name), meaning)
    mentioned = [w for w in re.findall(r"\b[a-z]{1,4}\d+\b", q) if w not in {t.lower() for t in target_ids}]
    hint = f" (no target {mentioned[0].upper()!r}; targets: {', '.join(target_ids)})" if mentioned else ""
    raise RequestError(Problem("<question>", "", f"cannot understand {question!r}{hint}; you can ask, for example: "
                                                 + "; ".join(EXAMPLES)))
