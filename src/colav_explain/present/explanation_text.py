"""An :class:`Explanation` in a navigator's words (the CLI text; the page and the images show the same texts).

Maneuvers are worded from the heading at the decision point with the new absolute course and speed;
predicted CPAs are predictions of holding the maneuver; the paper's f_exp is the first reason; the
trade-offs say what the foil does better. Every number goes through ``present.words``.
"""

from __future__ import annotations

from colav_explain.explain.api import Decision, Explanation, Foil, Unavailable
from colav_explain.explain.contrast import Contrast, CpaTradeOff, TermContrast
from colav_explain.explain.timing import Timing
from colav_explain.explain.views import Candidate, RuleBreak, TargetPass, TargetSituation
from colav_explain.planner.params import SbmpcParams
from colav_explain.present import words as w
from colav_explain.units import KNOT_MPS

SAME_SPEED_MPS = 0.25 * KNOT_MPS
"""A commanded speed within this of the present speed keeps the speed."""
CAVEAT_MANEUVER = "a prediction: re-planning every period may ease the maneuver and pass closer"
CAVEAT_NOMINAL = "a prediction: the targets are assumed to keep their course and speed"
TIMING_NOTICE_M = 10.0
"""A shifted maneuver's closest approach differing by less than this is 'no notable difference'."""


def _cap(text: str) -> str:
    return text[:1].upper() + text[1:]


def turn_word(c: Candidate) -> str:
    """The turn as an order: 'alter course 45° to starboard, to 045°', 'hold course 357°', 'follow the route...'."""
    if c.holds_course:
        return f"hold course {w.course(c.course_rad)}"
    if c.nominal:
        return f"follow the route (course {w.course(c.course_rad)})"
    side = "starboard" if c.turn_rad > 0 else "port"
    return f"alter course {w.angle(c.turn_rad)} to {side}, to {w.course(c.course_rad)}"


def _speed_word(c: Candidate, d: Decision) -> str:
    if c.stops:
        return "stop"
    if abs(c.speed_mps - d.speed_mps) < SAME_SPEED_MPS:
        return f"keep {w.speed(c.speed_mps)}"
    return f"{'slow' if c.speed_mps < d.speed_mps else 'increase'} to {w.speed(c.speed_mps)}"


def order(c: Candidate, d: Decision) -> str:
    """'alter course 45° to starboard, to 045°, keep 15.6 kn'; 'stop'; 'follow the route (course 327°), ...'."""
    if c.stops and c.holds_course:
        return "stop"
    if c.stops:
        return f"{turn_word(c)}, and stop"
    return f"{turn_word(c)}, {_speed_word(c, d)}"


_GERUNDS = (("alter ", "altering "), ("hold ", "holding "), ("follow ", "following "), ("keep ", "keeping "),
            ("slow ", "slowing "), ("increase ", "increasing "), ("stop", "stopping"))


def gerund(c: Candidate, d: Decision) -> str:
    """The order as an alternative: 'altering course 30° to port, to 327°, keeping 15.6 kn'."""
    parts = []
    for part in order(c, d).split(", "):
        for verb, ing in _GERUNDS:
            if part.startswith(verb) or part.startswith("and " + verb):
                part = part.replace(verb, ing, 1)
                break
        parts.append(part)
    return ", ".join(parts)


def _who(p: TargetPass) -> str:
    """'TS1', or 'TS2, not yet assessed at 1 550 m,' for a target the planner does not assess yet."""
    return p.target_id if p.assessed else f"{p.target_id}, not yet assessed at {w.distance(p.range_m)},"


def _pass(p: TargetPass, with_time: bool = True) -> str:
    """'TS1 at 215 m in 1 min 30 s'; 'TS2, not yet assessed at 1 550 m, at 3 m ...'."""
    who = _who(p)
    when = f" in {w.seconds(p.tcpa_s)}" if with_time and p.tcpa_s > 0 else (" (range opening)" if with_time else "")
    inside = f", inside its {w.distance(p.safety_distance_m)} safety distance" if p.hazard else ""
    return f"{who} at {w.distance(p.cpa_m)}{when}{inside}"


def _situation_line(s: TargetSituation, params: SbmpcParams) -> str:
    if not s.assessed:
        why = w.unassessed_reason(s.passed, s.range_m, params.d_init_m, params.risk_time_s)
        head = f"{s.target_id}: not yet assessed ({why})"
    else:
        role = w.WORDS["roles"][s.role] if s.situation != "head-on" else ""  # in a head-on both give way
        rule = f", {w.clause(s.clause)}" if s.clause else ""
        if s.free_to_act:
            rule += f", {w.WORDS['free_to_act']}"
        head = f"{s.target_id}: {w.WORDS['situations'][s.situation]}{', ' + role if role else ''}{rule}"
    where = f"range {w.distance(s.range_m)}, bearing {w.course(s.bearing_rad)}"
    if s.opening:
        return f"  {head}; {where}, range opening"
    return f"  {head}; {where}; if nothing changes, CPA {w.distance(s.cpa_m)} in {w.seconds(s.tcpa_s)}"


def _break(b: RuleBreak) -> str:
    return f"{w.clause(b.clause)} towards {b.target_id}, by {b.violation}"


def _headline(e: Explanation) -> str:
    d, fact = e.decision, e.fact
    when = f"t = {d.time_s:g} s, heading {w.course(d.heading_rad)}"
    if not d.triggered:
        keeps = "follows the route" if fact.nominal else "keeps its maneuver"
        return (f"No change of maneuver within the next {w.seconds(d.limit_s)}: the CAS {keeps} — "
                f"{order(fact, d)} ({when}).")
    prefix = f"In {w.seconds(d.lead_time_s)} ({when})" if d.lead_time_s >= 1.0 else f"Now ({when})"
    what = "return to the route: " if d.kind == "return" else ""
    return f"{prefix} the CAS will {what}{order(fact, d)}."


def _prediction(e: Explanation) -> list[str]:
    closing = [p for p in e.fact.passes if p.tcpa_s > 0 or p.hazard]
    lines = []
    if closing:
        holding = "Following the route" if e.fact.nominal else "Holding this maneuver"
        lines.append(f"  {holding}, it is predicted to pass " + "; ".join(_pass(p) for p in closing)
                     + f" ({CAVEAT_NOMINAL if e.fact.nominal else CAVEAT_MANEUVER}).")
    shortfalls = [f"passes {_pass(p, with_time=False)}" for p in e.fact.hazards]
    shortfalls += [f"strains {_break(b)}" for b in e.fact.breaks]
    if shortfalls:
        lines.append("  Its own shortfalls: it " + "; it ".join(shortfalls) + ".")
    return lines


def reason(t: TermContrast, foil_noun: str) -> str:
    """Why the fact is better on term ``t``, with its semantic measure (a noun phrase)."""
    m = t.measure
    if t.name == "collision":
        return (f"a lower collision risk with {m['target']} (predicted CPA {w.distance(m['fact_m'])}"
                f"{_in(m['fact_tcpa_s'])}instead of {w.distance(m['foil_m'])}{_in(m['foil_tcpa_s']).rstrip()})")
    if t.name == "colregs":
        return f"keeping {w.clause(m['foil_clause'])} towards {m['target']}, which {foil_noun} breaks by {m['foil']}"
    if t.name == "transition":
        return f"no {m['foil']} with {m['target']}"
    if t.name == "speed_deviation":
        return f"keeping {w.speed(m['ref_mps'] + m['fact_mps'])} instead of {_slowing(m['ref_mps'] + m['foil_mps'])}"
    if t.name == "course_deviation":
        return (f"a course closer to the route ({w.angle(m['fact_rad'])} off the route's course instead of "
                f"{w.angle(m['foil_rad'])})")
    what, fact, foil = _change(t)
    if fact is None:
        return f"keeping the {what} in force instead of changing it by {foil}"
    return f"a smaller change of {what} ({fact} instead of {foil})"


def _in(tcpa_s: float) -> str:
    return f" in {w.seconds(tcpa_s)} " if tcpa_s > 0 else " "


def _slowing(speed_mps: float) -> str:
    return "stopping" if speed_mps <= 0 else f"slowing to {w.speed(speed_mps)}"


def _change(t: TermContrast) -> tuple[str, str | None, str]:
    """A speed or course-offset change term: what changes, the fact's change (None: no change), the foil's."""
    m = t.measure
    unit, key, what = (w.speed, "mps", "speed") if t.name == "speed_change" else (w.angle, "rad", "course offset")
    fact = None if abs(m[f"fact_{key}"]) < 1e-9 else unit(abs(m[f"fact_{key}"]))
    return what, fact, unit(abs(m[f"foil_{key}"]))


def cost(t: TermContrast) -> str:
    """What the fact gives up on term ``t`` (the foil is better there), in the right direction."""
    m = t.measure
    if t.name == "collision":  # only listed when the fact's CPA is the smaller one
        return (f"passing {m['target']} closer: predicted CPA {w.distance(m['fact_m'])} instead of "
                f"{w.distance(m['foil_m'])}")
    if t.name == "colregs":
        return f"breaking {w.clause(m['fact_clause'])} towards {m['target']} by {m['fact']}"
    if t.name == "transition":
        return f"{m['fact']} with {m['target']}"
    if t.name == "speed_deviation":
        return _slowing(m["ref_mps"] + m["fact_mps"])
    if t.name == "course_deviation":
        return (f"a larger course deviation from the route ({w.angle(m['fact_rad'])} instead of "
                f"{w.angle(m['foil_rad'])})")
    what, fact, foil = _change(t)
    return f"a larger change of {what} ({fact} instead of {foil})"


def _cpa_cost(t: CpaTradeOff, foil_noun: str) -> str:
    return (f"passing {t.target_id} at {w.distance(t.fact_cpa_m)} where {foil_noun} would pass at "
            f"{w.distance(t.foil_cpa_m)}")


def feasibility_sentence(c: Contrast, foil_noun: str) -> str:
    """'The nominal would collide with TS1 (CPA 0 m) and pass TS2 at ...' — said first, when it applies."""
    f = c.feasibility
    parts = [f"collide with {h.target_id} ({'' if h.assessed else f'not yet assessed at {w.distance(h.range_m)}; '}"
             f"CPA {w.distance(h.cpa_m)})" for h in f.collisions]
    parts += [f"pass {_pass(h, with_time=False)}" for h in f.unsafe]
    parts += [f"break {_break(b)}" for b in f.violations]
    return f"{_cap(foil_noun)} would {'; and '.join(parts)}. " if parts else ""


def contrast_text(c: Contrast, foil_noun: str) -> str:
    """The explanation of fact vs foil: feasibility first, then f_exp and the other advantages, then the costs."""
    lead = feasibility_sentence(c, foil_noun)
    if c.explaining_cost is None:
        return (f"{lead}{_cap(foil_noun)} scores the same as the proposal on every cost term or better on none; the "
                "CAS keeps its choice by its tie rule.")
    if c.practically_equal:
        return (f"{lead}The proposal and {foil_noun} are practically equal: every difference is below what a "
                f"navigator would notice; the CAS prefers the proposal on {w.term(c.explaining_cost)}.")
    reasons = [reason(c.term(name), foil_noun) for name in c.reasons]
    costs = [cost(c.term(name)) for name in c.trade_offs]
    costs += [_cpa_cost(t, foil_noun) for t in c.cpa_trade_offs]
    text = f"{lead}Against it the proposal gives " + "; ".join(reasons)
    if costs:
        text += "; at the cost of " + ", ".join(costs)
    return text + "."


def _focus(e: Explanation, foil: Foil) -> str:
    """For a request about a target: how the proposal and the foil pass it."""
    target = foil.spec.target
    if target is None:
        return ""
    a, b = e.fact.passing(target), foil.candidate.passing(target)
    return (f"About {target}: the proposal is predicted to pass {_pass(a)}; {FOIL_NOUNS[foil.role]} would pass "
            f"{_pass(b)}. ")


FOIL_NOUNS = {"nominal": "the nominal", "alternative": "the alternative", "requested": "the requested maneuver"}
"""How each foil role is referred to inside its own text (its maneuver is on the line above)."""


def foil_text(e: Explanation, foil: Foil) -> str:
    """The text of one foil."""
    return _focus(e, foil) + contrast_text(foil.contrast, FOIL_NOUNS[foil.role])


def unavailable_text(e: Explanation, u: Unavailable) -> str:
    """No candidate other than the fact meets the request: a plain answer."""
    spec = u.spec
    if spec.kind == "nominal":
        return ("The proposal is the nominal itself: the CAS follows the route, so there is no maneuver to "
                "contrast with.")
    need = w.requirement(spec.characteristic or spec.kind, spec.target)
    if spec.kind == "hold-course" and not u.fact_meets:
        return (f"No candidate {need}: the present heading is {w.course(e.decision.heading_rad)} and the route's "
                f"course is {w.course(e.plan.course_ref_rad)}; the nominal follows the route.")
    if u.fact_meets:
        return f"No other candidate {need}: the proposal itself does, so there is no such alternative to compare with."
    return f"No candidate {need}: there is no such alternative to compare with."


def timing_text(e: Explanation, t: Timing) -> str:
    """The same maneuver shifted: 'The same maneuver 10 s later ... would pass TS1 at 120 m instead of 180 m.'."""
    which = f"{w.seconds(abs(t.shift_s))} {'later' if t.shift_s > 0 else 'earlier'}"
    head = f"The same maneuver {which} (ordered at t = {t.order_time_s:g} s, simulated)"
    diffs = [o for o in t.outcomes if abs(o.shifted_m - o.on_time_m) >= TIMING_NOTICE_M]
    if not diffs:
        return f"{head} would make no notable difference: every closest approach within {TIMING_NOTICE_M:g} m."
    parts = []
    for o in diffs:
        inside = (f", inside its {w.distance(o.safety_distance_m)} safety distance"
                  if o.shifted_m < o.safety_distance_m else "")
        parts.append(f"{o.target_id} at {w.distance(o.shifted_m)} instead of {w.distance(o.on_time_m)}{inside}")
    return f"{head} would pass " + "; ".join(parts) + "."


def _role_label(foil: Foil | Unavailable) -> str:
    label = w.WORDS["foil_roles"][foil.role]
    if foil.role == "alternative" and foil.spec.characteristic:
        return f"{label} ({w.WORDS['characteristics'][foil.spec.characteristic]})"
    return label


def explanation_text(e: Explanation) -> str:
    """Everything the CLI prints for an explanation."""
    lines = []
    if e.question is not None:
        lines += [f"Q: {e.question}", f"(understood as: {e.interpreted_as})"]
    lines.append(_headline(e))
    lines += [_situation_line(s, e.plan.params) for s in e.situations]
    lines += _prediction(e)
    lines += [f"  {timing_text(e, t)}" for t in e.timings]
    for f in e.foils:
        lines.append(f"  {_role_label(f)}: {order(f.candidate, e.decision)}")
        lines.append(f"    {foil_text(e, f)}")
    for u in e.unavailable:
        lines.append(f"  {_role_label(u)}: {unavailable_text(e, u)}")
    return "\n".join(lines)
