"""An :class:`Explanation` in a navigator's words (the CLI text; the page and the images show the same texts).

Maneuvers are worded from the heading at the decision point with the new absolute course and speed;
predicted CPAs are predictions of holding the maneuver; the paper's f_exp is the first reason; the
trade-offs say what the foil does better. Every number goes through ``present.words``.
"""

from __future__ import annotations

from typing import Any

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


def turn_word(c: Candidate, route: str = "follow the route") -> str:
    """The turn as an order from the heading: 'alter course 45° to starboard, to 045°', 'hold course 357°'.

    The nominal is '{route} (course 000°)' within 5° of the heading, else '{route}: alter course ...', never
    'hold course'.
    """
    if c.nominal and c.holds_course:
        return f"{route} (course {w.course(c.course_rad)})"
    if c.holds_course:
        return f"hold course {w.course(c.course_rad)}"
    side = "starboard" if c.turn_rad > 0 else "port"
    turn = f"alter course {w.angle(c.turn_rad)} to {side}, to {w.course(c.course_rad)}"
    return f"{route}: {turn}" if c.nominal else turn


def _speed_word(c: Candidate, d: Decision) -> str:
    if c.stops:
        return "stop"
    if abs(c.speed_mps - d.speed_mps) < SAME_SPEED_MPS:
        return f"keep {w.speed(c.speed_mps)}"
    return f"{'slow' if c.speed_mps < d.speed_mps else 'increase'} to {w.speed(c.speed_mps)}"


def order(c: Candidate, d: Decision, route: str = "follow the route") -> str:
    """'alter course 45° to starboard, to 045°, keep 15.6 kn'; 'stop'; 'follow the route (course 327°), ...'."""
    if c.stops and c.holds_course and not c.nominal:
        return "stop"
    if c.stops:
        return f"{turn_word(c, route)}, and stop"
    return f"{turn_word(c, route)}, {_speed_word(c, d)}"


def _who(p: TargetPass) -> str:
    """'TS1', or 'TS2, not yet assessed at 1 550 m,' for a target the planner does not assess yet."""
    return p.target_id if p.assessed else f"{p.target_id}, {w.WORDS['not_assessed']} at {w.distance(p.range_m)},"


def _pass(p: TargetPass, with_time: bool = True) -> str:
    """'TS1 at 215 m in 1 min 30 s'; 'TS2, not yet assessed at 1 550 m, at 3 m ...'."""
    who = _who(p)
    when = f" in {w.seconds(p.tcpa_s)}" if with_time and p.tcpa_s > 0 else (" (range opening)" if with_time else "")
    inside = f", inside its {w.distance(p.safety_distance_m)} safety distance" if p.hazard else ""
    return f"{who} at {w.distance(p.cpa_m)}{when}{inside}"


def _situation_line(s: TargetSituation, params: SbmpcParams) -> str:
    if not s.assessed:
        why = w.unassessed_reason(s.passed, s.range_m, params.d_init_m, params.risk_time_s)
        head = f"{s.target_id}: {w.WORDS['not_assessed']} ({why})"
        if s.stand_on_stage == "17(a)(i)":  # a stand-on vessel stood on before its assessment too
            head += f", {w.situation(s.situation, s.role, s.clause, s.free_to_act)}"
    else:
        head = f"{s.target_id}: {w.situation(s.situation, s.role, s.clause, s.free_to_act)}"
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
    route = "return to the route" if d.kind == "return" else "follow the route"
    return f"{prefix} the CAS will {order(fact, d, route)}."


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
    return _phrase(t, foil_noun, better=True)


def cost(t: TermContrast, foil_noun: str) -> str:
    """What the fact gives up on term ``t`` (the foil is better there), in the right direction (a noun phrase)."""
    return _phrase(t, foil_noun, better=False)


def _phrase(t: TermContrast, foil: str, better: bool) -> str:
    m = t.measure
    if t.name == "collision":
        return _collision(m, better)
    if t.name == "colregs":
        return _colregs(m, foil, better)
    if t.name == "transition":
        moved = w.transition(m["foil" if better else "fact"], m["target"])
        return f"no {moved}, which {foil} makes" if better else f"a {moved}"
    return {"speed_deviation": _speed_deviation, "course_deviation": _course_deviation,
            "speed_change": _speed_change, "course_change": _course_change}[t.name](m, foil, better)


def _in(tcpa_s: float) -> str:
    return f" in {w.seconds(tcpa_s)}" if tcpa_s > 0 else ""


def _collision(m: dict[str, Any], better: bool) -> str:
    fact = f"{w.distance(m['fact_m'])}{_in(m['fact_tcpa_s'])}"
    foil = f"{w.distance(m['foil_m'])}{_in(m['foil_tcpa_s'])}"
    if better:
        closer = ""  # the hazard weighs time and relative speed along the prediction too, not the CPA alone
        if m["fact_m"] < m["foil_m"] and w.distance(m["fact_m"]) != w.distance(m["foil_m"]):
            later = m["fact_tcpa_s"] > m["foil_tcpa_s"]
            closer = f", a closer pass that the CAS weighs less{' for being later' if later else ''}"
        return f"a lower collision risk with {m['target']} (predicted CPA {fact} instead of {foil}{closer})"
    return f"passing {m['target']} closer: predicted CPA {fact} instead of {foil}"  # listed only when it is closer


def _colregs(m: dict[str, Any], foil: str, better: bool) -> str:
    """The rule the costlier of the two breaks towards the measure's target, and what the other does there."""
    target = m["target"]
    if better:
        foil_breaks = f"{w.clause(m['foil_clause'])} by {m['foil']}"
        if m["fact"] is None:
            return f"compliance with {w.clause(m['foil_clause'])} towards {target}, which {foil} breaks by {m['foil']}"
        return (f"a lighter COLREG breach towards {target}: breaking {w.clause(m['fact_clause'])} by {m['fact']} "
                f"where {foil} breaks {foil_breaks}")
    text = f"breaking {w.clause(m['fact_clause'])} towards {target} by {m['fact']}"
    if m["foil"] is None:
        return f"{text}, which {foil} keeps"
    return f"{text} where {foil} breaks only {w.clause(m['foil_clause'])} by {m['foil']}"


def _verb(base: str, third: bool) -> str:
    """'keep' as the proposal's gerund ('keeping') or the foil's third person ('keeps')."""
    if third:
        return base + "s"
    return {"stop": "stopping"}.get(base, (base[:-1] if base.endswith("e") else base) + "ing")


def _head(better: bool, fact: float, foil: float, shown: tuple[str, str], what: str, ref: str = "",
          note: str = "") -> str:
    """'a smaller/larger {what}, {ref},' when the shown magnitudes say so; else '... that the CAS weighs less (why)'."""
    of = f", {ref}," if ref else ""
    if shown[0] != shown[1] and (abs(fact) < abs(foil)) == better:
        return f"a {'smaller' if better else 'larger'} {what}{of}".rstrip(",")
    return f"a {what}{of} that the CAS weighs {'less' if better else 'more'}{note}"


def _side(value_rad: float) -> str:
    return "starboard" if value_rad > 0 else "port"


def _side_note(fact_rad: float, foil_rad: float) -> str:
    sides = {_side(v) for v in (fact_rad, foil_rad) if w.angle_deg(v)}
    return " (it weighs an alteration to port more than one to starboard)" if len(sides) == 2 else ""


def _where(head: str, fact: str, foil: str, foil_does: str) -> str:
    """'{head}: {fact} where {foil} {foil_does}' (a comma before 'where' when the fact's words have one)."""
    return f"{head}: {fact}{', where' if ',' in fact else ' where'} {foil} {foil_does}"


def _steer(offset_rad: float, autopilot_rad: float, third: bool) -> str:
    """'steering 045°, 45° to starboard of it' (of the autopilot's course), 'following it'."""
    if w.angle_deg(offset_rad) == 0:
        return f"{_verb('follow', third)} it"
    return (f"{_verb('steer', third)} {w.course(autopilot_rad + offset_rad)}, {w.angle(offset_rad)} to "
            f"{_side(offset_rad)} of it")


def _course_deviation(m: dict[str, Any], foil: str, better: bool) -> str:
    fact_rad, foil_rad, autopilot = m["fact_rad"], m["foil_rad"], m["autopilot_course_rad"]
    ref = f"the autopilot's course {w.course(autopilot)}"
    head = _head(better, fact_rad, foil_rad, (w.angle(fact_rad), w.angle(foil_rad)), f"course off {ref}",
                 note=_side_note(fact_rad, foil_rad))
    if head.startswith(("a smaller", "a larger")):
        head = f"a course {'nearer' if better else 'farther from'} {ref}"
    return _where(head, _steer(fact_rad, autopilot, False), foil, _steer(foil_rad, autopilot, True))


def _alter(change_rad: float, in_force_rad: float, autopilot_rad: float, third: bool) -> str:
    """'altering 30° to port, to 330°' (from the course in force), 'returning to the route, ...', 'keeping it'."""
    if w.angle_deg(change_rad) == 0:
        return f"{_verb('keep', third)} it"
    turn = f"{w.angle(change_rad)} to {_side(change_rad)}, to {w.course(autopilot_rad + in_force_rad + change_rad)}"
    if w.angle_deg(in_force_rad + change_rad) == 0:
        return f"{_verb('return', third)} to the route, {turn}"
    return f"{_verb('alter', third)} {turn}"


def _course_change(m: dict[str, Any], foil: str, better: bool, brief: bool = False) -> str:
    fact_rad, foil_rad, in_force, autopilot = m["fact_rad"], m["foil_rad"], m["in_force_rad"], m["autopilot_course_rad"]
    small = [v for v in (fact_rad, foil_rad) if 0 < abs(w.angle_deg(v)) < 30]
    note = " (an alteration under 30° is not readily apparent, Rule 8(b))" if small else _side_note(fact_rad, foil_rad)
    if m["reference"] == "in_force":
        what, ref = "change of the course in force", w.course(autopilot + in_force)
    else:  # the planner at rest counts the change from the autopilot's course, as the deviation
        what, ref = "change of course", f"from the autopilot's {w.course(autopilot)}"
    head = _head(better, fact_rad, foil_rad, (w.angle(fact_rad), w.angle(foil_rad)), what, "" if brief else ref, note)
    if brief:
        return head
    return _where(head, _alter(fact_rad, in_force, autopilot, False), foil, _alter(foil_rad, in_force, autopilot, True))


def _speed_at(speed_mps: float, own_mps: float, third: bool) -> str:
    """The speed ordered, from the ship's present speed: 'keeping 15.6 kn', 'slows to 7.8 kn', 'stopping'."""
    if speed_mps <= 0.0:
        return _verb("stop", third)
    if abs(speed_mps - own_mps) < SAME_SPEED_MPS:
        return f"{_verb('keep', third)} {w.speed(speed_mps)}"
    return f"{_verb('slow' if speed_mps < own_mps else 'increase', third)} to {w.speed(speed_mps)}"


def _speed_deviation(m: dict[str, Any], foil: str, better: bool) -> str:
    ref, own = m["ref_mps"], m["own_mps"]
    head = "a speed nearer" if better else "a speed farther below"
    return _where(f"{head} the route's {w.speed(ref)}", _speed_at(ref + m["fact_mps"], own, False), foil,
                  _speed_at(ref + m["foil_mps"], own, True))


def _speed_by(change_mps: float, in_force_mps: float, third: bool) -> str:
    """The change from the speed in force: 'slowing by 7.8 kn, to 7.8 kn', 'stops', 'keeping it'."""
    if w.speed(abs(change_mps)) == w.speed(0.0):
        return f"{_verb('keep', third)} it"
    new = in_force_mps + change_mps
    if new <= 1e-9:
        return _verb("stop", third)
    verb = _verb("slow", third) if change_mps < 0 else f"{_verb('increase', third)} speed"
    return f"{verb} by {w.speed(abs(change_mps))}, to {w.speed(new)}"


def _speed_change(m: dict[str, Any], foil: str, better: bool, brief: bool = False) -> str:
    fact, foil_mps, in_force = m["fact_mps"], m["foil_mps"], m["in_force_mps"]
    if m["reference"] != "in_force":  # the planner at rest counts the change from the route's speed
        what, ref = "change of speed", f"from the route's {w.speed(in_force)}"
    elif in_force <= 0:
        what, ref = "change from the stop in force", ""
    else:
        what, ref = "change of the speed in force", w.speed(in_force)
    head = _head(better, fact, foil_mps, (w.speed(abs(fact)), w.speed(abs(foil_mps))), what, "" if brief else ref)
    if brief:
        return head
    return _where(head, _speed_by(fact, in_force, False), foil, _speed_by(foil_mps, in_force, True))


_PAIRS = {"course_change": "course_deviation", "speed_change": "speed_deviation"}
"""A change term and the deviation term that measures the same offset when the autopilot's reference is in force."""


def _same_offsets(c: Contrast, change: str) -> bool:
    """The change term's reference in force is the autopilot's, so its changes are the deviation term's offsets."""
    m = c.term(change).measure
    return m["in_force_rad"] == 0.0 if change == "course_change" else m["in_force_mps"] == m["ref_mps"]


def _phrases(c: Contrast, names: tuple[str, ...], foil_noun: str, better: bool) -> list[str]:
    """The reasons or costs; a change term said with its deviation term when it measures the same offsets.

    With the autopilot's reference in force the change of an offset is the offset itself, so the change
    follows the deviation as '..., and so a larger change of the course in force' instead of the same numbers twice.
    """
    merged = {change for change, deviation in _PAIRS.items()
              if change in names and deviation in names and _same_offsets(c, change)}
    out = {name: _phrase(c.term(name), foil_noun, better) for name in names if name not in merged}
    for change in merged:
        brief = (_course_change if change == "course_change" else _speed_change)(
            c.term(change).measure, foil_noun, better, brief=True)
        out[_PAIRS[change]] += f", and so {brief}"
    return list(out.values())


def _cpa_cost(t: CpaTradeOff, foil_noun: str) -> str:
    return (f"passing {t.target_id} at {w.distance(t.fact_cpa_m)} where {foil_noun} would pass at "
            f"{w.distance(t.foil_cpa_m)}")


def feasibility_sentence(c: Contrast, foil_noun: str) -> str:
    """'The nominal would collide with TS1 (CPA 0 m) and pass TS2 at ...' — said first, when it applies."""
    f = c.feasibility
    unassessed = w.WORDS["not_assessed"]
    parts = [f"collide with {h.target_id} ({'' if h.assessed else f'{unassessed} at {w.distance(h.range_m)}; '}"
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
    reasons = _phrases(c, c.reasons, foil_noun, better=True)
    costs = _phrases(c, c.trade_offs, foil_noun, better=False)
    costs += [_cpa_cost(t, foil_noun) for t in c.cpa_trade_offs]
    text = f"{lead}Against it the proposal gives " + "; ".join(reasons)
    if costs:
        text += "; at the cost of " + "; ".join(costs)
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
