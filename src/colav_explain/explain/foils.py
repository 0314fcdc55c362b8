"""Foil selection: nominal, the paper's characteristic alternatives, and demand-driven foils.

Every foil comes from the planner's own candidate set. A constraint foil is the minimum-total-cost
candidate meeting its constraint (paper Eq. 3); none meeting it is an answer ("no such alternative"),
not an error. Specs that cannot be answered at all (unknown characteristic or target, a candidate not
on the grid) raise :class:`RequestError` naming the valid choices.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from colav_explain.errors import Problem, RequestError
from colav_explain.explain.characteristics import CHARACTERISTICS, CONSTRAINTS
from colav_explain.explain.significance import DEFAULT_THRESHOLDS, Thresholds
from colav_explain.explain.views import HOLD_COURSE_RAD
from colav_explain.planner import encounter as enc
from colav_explain.planner.sbmpc import PlanResult
from colav_explain.units import deg, rad, wrap_to_pi

TARGET_KINDS = ("larger-cpa", "earlier-cpa", "later-cpa", "pass-astern", "pass-ahead")
"""Demand-driven foil kinds that constrain a measure with respect to a named target."""
FOIL_KINDS = ("nominal", "characteristic", "candidate", "hold-course", "stop", *TARGET_KINDS)
"""Every foil kind accepted by :func:`parse_foil`."""


@dataclass(frozen=True, slots=True)
class FoilSpec:
    """What the supervisor asks to compare against."""

    kind: str
    characteristic: str | None = None
    course_offset_deg: float | None = None
    speed_factor: float | None = None
    target: str | None = None

    def describe(self) -> str:
        """A short label of the request."""
        if self.kind == "characteristic":
            return str(self.characteristic)
        if self.kind == "candidate":
            return f"candidate {self.course_offset_deg:+g}°, speed factor {self.speed_factor:g}"
        if self.kind in TARGET_KINDS:
            return f"{self.kind} {self.target}"
        return self.kind

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (only the fields that apply)."""
        return {k: v for k in ("kind", "characteristic", "course_offset_deg", "speed_factor", "target")
                if (v := getattr(self, k)) is not None}


NOMINAL = FoilSpec("nominal")


def parse_foil(data: dict[str, Any] | None, source: str = "<request>") -> FoilSpec | None:
    """Validate a foil dict (API/JSON form) into a :class:`FoilSpec`."""
    if data is None:
        return None
    if not isinstance(data, dict):
        raise RequestError(Problem(source, "foil", "expected an object with a 'kind'"))
    if data.get("kind") not in FOIL_KINDS:
        raise RequestError(Problem(source, "foil.kind", f"unknown foil kind {data.get('kind')!r}; expected one of "
                                                        + ", ".join(FOIL_KINDS)))
    kind = str(data["kind"])
    allowed = {"kind"} | {"nominal": set(), "hold-course": set(), "stop": set(), "characteristic": {"characteristic"},
                          "candidate": {"course_offset_deg", "speed_factor"}}.get(kind, {"target"})
    extra = set(data) - allowed
    if extra:
        raise RequestError(Problem(source, f"foil.{sorted(extra)[0]}", f"not a field of a {kind} foil; expected "
                                                                        + ", ".join(sorted(allowed))))
    if kind == "characteristic":
        return characteristic_spec(data.get("characteristic"), source)
    if kind == "candidate":
        course, speed = data.get("course_offset_deg"), data.get("speed_factor")
        for key, value in (("course_offset_deg", course), ("speed_factor", speed)):
            if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
                raise RequestError(Problem(source, f"foil.{key}", f"expected a finite number, got {value!r}"))
        assert isinstance(course, int | float) and isinstance(speed, int | float)  # checked just above
        return FoilSpec("candidate", course_offset_deg=float(course), speed_factor=float(speed))
    if kind in TARGET_KINDS:
        target = data.get("target")
        if not isinstance(target, str) or not target:
            raise RequestError(Problem(source, "foil.target", "expected a target id"))
        return FoilSpec(kind, target=target)
    return NOMINAL if kind == "nominal" else FoilSpec(kind)


def characteristic_spec(name: object, source: str = "<request>") -> FoilSpec:
    """A characteristic foil, or a RequestError listing the valid characteristics."""
    if name not in CHARACTERISTICS:
        raise RequestError(Problem(source, "characteristic", f"unknown characteristic {name!r}; expected one of "
                                                             + ", ".join(CHARACTERISTICS)))
    return FoilSpec("characteristic", characteristic=str(name))


def parse_candidate_text(text: str, source: str = "--foil") -> FoilSpec:
    """Parse 'COURSE_DEG,SPEED_FACTOR' (e.g. '-30,1') into a candidate foil."""
    parts = text.split(",")
    try:
        course, speed = (float(p) for p in parts)
    except ValueError:
        raise RequestError(Problem(source, "", f"expected COURSE_DEG,SPEED_FACTOR such as '-30,1', got {text!r}")) \
            from None
    spec = parse_foil({"kind": "candidate", "course_offset_deg": course, "speed_factor": speed}, source)
    assert spec is not None  # a dict always gives a spec
    return spec


@dataclass(frozen=True, slots=True)
class FoilChoice:
    """The candidate a spec selects (``index`` None when no candidate meets the constraint)."""

    spec: FoilSpec
    index: int | None
    fact_meets: bool = False
    """Whether the fact itself meets the constraint (the foil is then the cheapest *other* candidate)."""


def _cheapest(plan: PlanResult, mask: NDArray[np.bool_]) -> int | None:
    if not mask.any():
        return None
    total = np.where(mask, plan.total_cost, np.inf)
    best = np.flatnonzero(total == total.min())
    # ties: the smaller |offset|, then the higher speed factor (the planner's own tie rule)
    key = sorted(best, key=lambda k: (abs(plan.course_offsets_rad[k]), -plan.speed_factors[k],
                                      -plan.course_offsets_rad[k]))
    return int(key[0])


def _target_index(plan: PlanResult, target: str) -> int:
    ids = plan.observation.targets.ids
    if target not in ids:
        raise RequestError(Problem("<request>", "foil.target", f"unknown target {target!r}; expected one of "
                                                              + (", ".join(ids) or "(no targets)")))
    return ids.index(target)


def _other(spec: FoilSpec, plan: PlanResult, mask: NDArray[np.bool_], fact: int) -> FoilChoice:
    """The cheapest candidate meeting ``mask`` other than the fact (a foil is never the fact)."""
    others = mask.copy()
    others[fact] = False
    return FoilChoice(spec, _cheapest(plan, others), bool(mask[fact]))


def holds_course_mask(plan: PlanResult) -> NDArray[np.bool_]:
    """Candidates at full speed whose commanded course is within 5° of the heading."""
    turn = wrap_to_pi(plan.course_ref_rad + plan.course_offsets_rad - plan.observation.own.course_rad)
    return (np.abs(turn) < HOLD_COURSE_RAD) & (plan.speed_factors == 1.0)


def select(plan: PlanResult, spec: FoilSpec, fact: int, thresholds: Thresholds = DEFAULT_THRESHOLDS) -> FoilChoice:
    """The candidate of ``plan`` that ``spec`` designates, relative to the fact; never the fact itself."""
    chi, u = plan.course_offsets_rad, plan.speed_factors
    if spec.kind == "nominal":
        nominal = plan.nominal_index
        return FoilChoice(spec, None if nominal == fact else nominal, nominal == fact)
    if spec.kind == "characteristic":
        return _other(spec, plan, CONSTRAINTS[str(spec.characteristic)](chi, u, fact), fact)
    if spec.kind == "hold-course":
        return _other(spec, plan, holds_course_mask(plan), fact)
    if spec.kind == "stop":
        return _other(spec, plan, u == 0.0, fact)
    if spec.kind == "candidate":
        index = plan.candidate_index(rad(spec.course_offset_deg or 0.0), float(spec.speed_factor or 0.0))
        if index is None:
            offsets = ", ".join(f"{deg(v):g}" for v in plan.params.course_offsets_rad)
            factors = ", ".join(f"{v:g}" for v in plan.params.speed_factors)
            raise RequestError(Problem("<request>", "foil", f"no candidate {spec.course_offset_deg:g}°, speed factor "
                                                            f"{spec.speed_factor:g}; the grid has course offsets "
                                                            f"[{offsets}] deg and speed factors [{factors}]"))
        return FoilChoice(spec, None if index == fact else index, index == fact)
    i = _target_index(plan, str(spec.target))
    m = plan.measures
    if spec.kind in ("pass-astern", "pass-ahead") and int(plan.encounter.situation[i]) == enc.HEAD_ON:
        raise RequestError(Problem("<request>", "foil.kind", f"{spec.target} is head-on: the ships pass side by side, "
                                                            f"neither ahead nor astern; ask instead \"why not keep "
                                                            f"further from {spec.target}?\""))
    if spec.kind == "larger-cpa":
        mask = m.cpa_m[:, i] >= m.cpa_m[fact, i] + max(thresholds.cpa_m, thresholds.cpa_relative * m.cpa_m[fact, i])
    elif spec.kind == "earlier-cpa":
        mask = m.tcpa_s[:, i] <= m.tcpa_s[fact, i] - thresholds.tcpa_s
    elif spec.kind == "later-cpa":
        mask = m.tcpa_s[:, i] >= m.tcpa_s[fact, i] + thresholds.tcpa_s
    elif spec.kind == "pass-astern":
        mask = ~m.crosses_ahead[:, i]
    else:
        mask = m.crosses_ahead[:, i].copy()
    return _other(spec, plan, mask, fact)


_SUGGESTED = {
    enc.HEAD_ON: "port-turn",
    enc.CROSSING_GIVE_WAY: "closer-to-route",
    enc.CROSSING_STAND_ON: "closer-to-route",
    enc.OVERTAKING: "port-turn",
    enc.OVERTAKEN: "starboard-turn",
}
_FALLBACK = ("port-turn", "closer-to-route", "starboard-turn", "farther-from-route", "reduced-speed")


def suggested_characteristic(plan: PlanResult, fact: int) -> str:
    """A first alternative a navigator would likely want, by the most urgent relevant target's situation.

    Head-on: a port turn (the paper's choice); crossing: a smaller turn (closer to the route); being
    overtaken: a starboard turn. Falls back through the other characteristics if no candidate meets it.
    """
    m = plan.measures
    urgent = [i for i in np.argsort(m.tcpa_s[fact], kind="stable") if plan.assessed[i]]
    first = _SUGGESTED.get(int(plan.encounter.situation[urgent[0]])) if urgent else None
    chi, u = plan.course_offsets_rad, plan.speed_factors
    for name in ((first,) if first else ()) + _FALLBACK:
        if CONSTRAINTS[name](chi, u, fact).any():
            return name
    return first or _FALLBACK[0]
