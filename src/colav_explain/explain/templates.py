"""Text templates for contrastive explanations. They read a Contrast; they compute no costs."""

from __future__ import annotations

from colav_explain.explain import vocabulary as voc
from colav_explain.explain.characteristics import LABELS
from colav_explain.explain.contrast import Contrast, TermContrast
from colav_explain.planner.cost import VIOLATION_COLLISION, VIOLATIONS


def _cap(text: str) -> str:
    return text[:1].upper() + text[1:]


def reason(term: TermContrast, foil_words: str) -> str:
    """Why the fact is better on ``term`` (its semantic measure, fact vs foil)."""
    m = term.measure
    if term.name == "collision":
        return (f"keeps the CPA to {m['target']} at {voc.distance(m['fact_m'])} instead of "
                f"{voc.distance(m['foil_m'])}")
    if term.name == "colregs":
        duty = voc.RULE_DUTIES.get(m["rule"], "")
        return f"complies with Rule {m['rule']} ({duty}) towards {m['target']}"
    if term.name == "transition":
        return f"avoids a maneuver transition with {m['target']} ({m['foil']})"
    if term.name == "speed_deviation":
        return (f"keeps {voc.speed(_abs_speed(term, 'fact'))} instead of slowing to "
                f"{voc.speed(_abs_speed(term, 'foil'))}")
    if term.name == "course_deviation":
        gap = abs(m["foil_deg"]) - abs(m["fact_deg"])
        return (f"stays {voc.angle(gap)} closer to the autopilot course ({voc.angle(m['fact_deg'])} off instead "
                f"of {voc.angle(m['foil_deg'])})")
    if term.name == "speed_change":
        return (f"changes speed by {voc.speed(abs(m['fact_mps']))} instead of {voc.speed(abs(m['foil_mps']))} "
                "from the speed already ordered")
    return (f"changes course by {voc.angle(m['fact_deg'])} instead of {voc.angle(m['foil_deg'])} from the offset "
            "already in force")


def _abs_speed(term: TermContrast, who: str) -> float:
    return float(term.measure["ref_mps"] + term.measure[f"{who}_mps"])


def cost_of(term: TermContrast) -> str:
    """What the fact gives up on ``term`` (where the foil is better)."""
    m = term.measure
    if term.name == "collision":
        return f"a CPA to {m['target']} of {voc.distance(m['fact_m'])} instead of {voc.distance(m['foil_m'])}"
    if term.name == "colregs":
        return f"breaking Rule {m['rule']} ({m['fact']} with {m['target']})"
    if term.name == "transition":
        return f"a maneuver transition with {m['target']} ({m['fact']})"
    if term.name == "speed_deviation":
        return f"slowing to {voc.speed(_abs_speed(term, 'fact'))}"
    if term.name == "course_deviation":
        return f"a {voc.angle(abs(m['fact_deg']) - abs(m['foil_deg']))} larger course deviation"
    if term.name == "speed_change":
        return f"a speed change of {voc.speed(abs(m['fact_mps']))}"
    return f"a {voc.angle(abs(m['fact_deg']) - abs(m['foil_deg']))} larger change of course"


def feasibility_sentence(c: Contrast, foil_words: str) -> str:
    """'Holding course would collide with TS1 (CPA 12 m).' — said first, when it applies."""
    f = c.feasibility
    parts = [f"collide with {t} (CPA {voc.distance(d)})" for t, d in f.collisions]
    parts += [f"pass {t} at only {voc.distance(d)} (inside the {voc.distance(safe)} safety distance)"
              for t, d, safe in f.unsafe]
    colliding = {t for t, _ in f.collisions}
    grouped: dict[tuple[int, str, str], list[str]] = {}
    for t, r, s, v in f.violations:
        if not (t in colliding and v == VIOLATIONS[VIOLATION_COLLISION]):  # already said: "would collide"
            grouped.setdefault((r, v, voc.SITUATION_LABELS[s]), []).append(t)
    parts += [f"break Rule {r} by {v} with {' and '.join(ts)} ({s})" for (r, v, s), ts in grouped.items()]
    return f"{_cap(foil_words)} would {' and '.join(parts)}. " if parts else ""


def contrast_text(c: Contrast, fact_words: str, foil_words: str) -> str:
    """The explanation of fact vs foil: feasibility first, then the explaining cost, then the trade-off."""
    if c.explaining_cost is None:
        return (f"{_cap(foil_words)} scores the same as the proposed maneuver on every cost term; the CAS keeps "
                "its choice by its tie rule.")
    main = c.term(c.explaining_cost)
    lead = feasibility_sentence(c, foil_words)
    if not main.significant:
        significant = [t for t in c.terms if t.name in c.f_exp and t.significant]
        if not significant:
            return (f"{lead}{_cap(fact_words)} instead of {foil_words}: the two are practically equal; the largest "
                    f"difference, in {voc.TERM_LABELS[main.name]}, is below what a navigator would notice.")
        main = min(significant, key=lambda t: t.difference)
    text = f"{lead}{_cap(fact_words)} instead of {foil_words}: {reason(main, foil_words)}"
    worse = [t for t in c.terms if t.difference > 0 and t.significant]
    if worse:
        give_up = max(worse, key=lambda t: t.difference)
        text += f", at the cost of {cost_of(give_up)}"
    return text + "."


def unavailable_text(characteristic: str | None, what: str) -> str:
    """No candidate meets the requested constraint."""
    label = LABELS.get(characteristic or "", what)
    return f"No candidate maneuver is a {label}: there is no such alternative to compare with."


def same_text(role: str, characteristic: str | None) -> str:
    """The foil is the fact itself."""
    if role == "nominal":
        return "The CAS proposes no maneuver here: it follows the autopilot, so there is nothing to contrast."
    label = LABELS.get(characteristic or "", "requested")
    return f"The proposed maneuver is itself the cheapest {label} alternative; there is nothing to contrast."
