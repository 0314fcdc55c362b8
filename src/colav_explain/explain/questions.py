"""A small offline grammar that maps a plain-English question to a foil.

Examples: "why not turn to port?", "why not slow down?", "why not stop?", "why not hold course?",
"why not keep further from TS2?", "why not pass astern of TS1?", "why not starboard 30?",
"why not a smaller turn?", "why not pass TS1 earlier?". Unknown questions raise a RequestError that
lists what can be asked.
"""

from __future__ import annotations

import re

from colav_explain.errors import Problem, RequestError
from colav_explain.explain.foils import NOMINAL, FoilSpec

EXAMPLES = (
    "why not turn to port?", "why not turn to starboard?", "why not slow down?", "why not hold course?",
    "why not a smaller turn?", "why not a bigger turn?", "why not keep further from TS1?",
    "why not pass astern of TS1?", "why not pass ahead of TS1?", "why not pass TS1 earlier?",
    "why not pass TS1 later?", "why not starboard 30?", "why not port 15 at half speed?", "why not stop?",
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
_NOMINAL = r"\b(hold|keep|maintain|stay on|stand on|continue|follow)\b.*" \
           r"\b(course|route|track|heading|going|autopilot)\b" \
           r"|\b(do nothing|not (maneuver|manoeuvre)|no (maneuver|manoeuvre)|straight on)\b"
_SPECIFIC = re.compile(r"\b(port|starboard|left|right)\s*(\d{1,2})\b|\b(\d{1,2})\s*(°|deg|degrees?)?\s*(to\s*)?"
                       r"(port|starboard|left|right)\b")


def _speed_factor(q: str) -> float | None:
    if re.search(r"\bstop\b|\bfull stop\b|\bstopping\b", q):
        return 0.0
    if re.search(r"\bhalf speed\b|\bhalf\b", q):
        return 0.5
    return None


def interpret(question: str, target_ids: tuple[str, ...]) -> tuple[FoilSpec, str]:
    """The foil a question asks about and a short statement of how it was understood."""
    q = " ".join(question.lower().replace("?", " ").replace("’", "'").split())
    if not q:
        raise RequestError(Problem("<question>", "", "expected a question, e.g. \"why not turn to port?\""))
    for tid in target_ids:
        t = re.escape(tid.lower())
        for pattern, kind, meaning in _RULES:
            if re.search(pattern.replace("{t}", t), q):
                return FoilSpec(kind, target=tid), meaning.replace("{t}", tid)
    specific = _SPECIFIC.search(q)
    factor = _speed_factor(q)
    if specific:
        side = specific.group(1) or specific.group(6)
        value = int(specific.group(2) or specific.group(3))
        sign = 1 if side in ("starboard", "right") else -1
        speed = 1.0 if factor is None else factor
        return (FoilSpec("candidate", course_offset_deg=float(sign * value), speed_factor=speed),
                f"{side} {value}° at speed factor {speed:g}")
    if factor == 0.0:
        return FoilSpec("candidate", course_offset_deg=0.0, speed_factor=0.0), "stop (hold course, speed factor 0)"
    if re.search(_NOMINAL, q):
        return NOMINAL, "holding course and speed (the nominal: follow the autopilot)"
    for pattern, name, meaning in _CHARACTERISTIC_RULES:
        if re.search(pattern, q):
            return FoilSpec("characteristic", characteristic=name), meaning
    mentioned = [w for w in re.findall(r"\b[a-z]{1,4}\d+\b", q) if w not in {t.lower() for t in target_ids}]
    hint = f" (no target {mentioned[0].upper()!r}; targets: {', '.join(target_ids)})" if mentioned else ""
    raise RequestError(Problem("<question>", "", f"cannot understand {question!r}{hint}; you can ask, for example: "
                                                 + "; ".join(EXAMPLES)))
