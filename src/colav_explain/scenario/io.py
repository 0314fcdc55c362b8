"""Read scenario files (YAML with the safe loader, or JSON), validate them strictly, convert units.

Every problem is reported with the file, the key path and what was expected. Degrees are converted
to radians here and nowhere else in the scenario layer.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Annotated, Any, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from colav_explain.errors import Problem, ScenarioError
from colav_explain.scenario.model import OwnShipSpec, Route, Scenario, TargetSpec
from colav_explain.units import rad

FORMAT_VERSION = 1
"""The scenario format version this code reads and writes."""

Finite = Annotated[float, Field(strict=True, allow_inf_nan=False)]
NonNegative = Annotated[float, Field(strict=True, ge=0.0, allow_inf_nan=False)]
Positive = Annotated[float, Field(strict=True, gt=0.0, allow_inf_nan=False)]
Point = tuple[Finite, Finite]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=False, frozen=True)


class _RouteIn(_Strict):
    waypoints_m: list[Point] = Field(min_length=2)
    speed_mps: Positive
    lookahead_m: Positive | None = None
    acceptance_radius_m: Positive | None = None


class _OwnShipIn(_Strict):
    model: str
    position_m: Point
    course_deg: Finite
    speed_mps: NonNegative
    route: _RouteIn


class _TargetIn(_Strict):
    id: Annotated[str, Field(min_length=1)]
    position_m: Point
    course_deg: Finite
    speed_mps: NonNegative
    length_m: Positive = 20.0
    width_m: Positive = 5.0
    behaviour: Literal["straight", "give-way"] = "straight"


class _ScenarioIn(_Strict):
    format_version: int
    id: Annotated[str, Field(pattern=r"^[a-z0-9][a-z0-9-]*$")]
    title: Annotated[str, Field(min_length=1)]
    description: str = ""
    duration_s: Positive
    time_step_s: Positive
    own_ship: _OwnShipIn
    targets: list[_TargetIn] = Field(default_factory=list)
    planner: dict[str, Any] = Field(default_factory=dict)

    @field_validator("format_version")
    @classmethod
    def _version(cls, value: int) -> int:
        if value != FORMAT_VERSION:
            raise ValueError(f"format_version {value} is not supported; expected {FORMAT_VERSION}")
        return value


def _key_path(loc: tuple[int | str, ...]) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out


def _describe(err: Any) -> str:
    kind = err["type"]
    if kind == "extra_forbidden":
        return "unknown key (not part of the scenario format)"
    if kind == "missing":
        return "required key is missing"
    got = err.get("input")
    shown = repr(got) if not isinstance(got, dict | list) else type(got).__name__
    return f"{err['msg']} (got {shown})"


def _parse_text(text: str, source: str) -> Any:
    suffix = Path(source).suffix.lower()
    try:
        if suffix == ".json":
            return json.loads(text, parse_constant=lambda c: float(c))
        return yaml.safe_load(text)
    except json.JSONDecodeError as exc:
        raise ScenarioError(Problem(source, "", f"malformed JSON at line {exc.lineno}, column {exc.colno}: "
                                               f"{exc.msg}")) from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        what = getattr(exc, "problem", None) or str(exc)
        raise ScenarioError(Problem(source, "", f"malformed YAML{where}: {what}")) from None


def _semantic_problems(doc: _ScenarioIn, source: str) -> list[Problem]:
    problems: list[Problem] = []
    seen: dict[str, int] = {}
    for i, target in enumerate(doc.targets):
        if target.id in seen:
            problems.append(Problem(source, f"targets[{i}].id",
                                    f"duplicate target id {target.id!r} (also targets[{seen[target.id]}].id); "
                                    "expected unique ids"))
        seen.setdefault(target.id, i)
        gap_m = math.dist(target.position_m, doc.own_ship.position_m)
        if gap_m < target.length_m / 2.0 + 5.0:
            problems.append(Problem(source, f"targets[{i}].position_m",
                                    f"target starts {gap_m:.1f} m from the own ship, on top of it; expected a "
                                    "start position clear of the own ship"))
    waypoints = doc.own_ship.route.waypoints_m
    for i in range(1, len(waypoints)):
        if math.dist(waypoints[i], waypoints[i - 1]) < 1.0:
            problems.append(Problem(source, f"own_ship.route.waypoints_m[{i}]",
                                    "waypoint repeats the previous one; expected legs at least 1 m long"))
    if doc.time_step_s > doc.duration_s:
        problems.append(Problem(source, "time_step_s", "time step is longer than duration_s"))
    return problems


def _to_model(doc: _ScenarioIn, source: str) -> Scenario:
    own = doc.own_ship
    route = Route(tuple((float(n), float(e)) for n, e in own.route.waypoints_m), own.route.speed_mps,
                  own.route.lookahead_m, own.route.acceptance_radius_m)
    return Scenario(
        format_version=doc.format_version, id=doc.id, title=doc.title, description=doc.description,
        duration_s=doc.duration_s, time_step_s=doc.time_step_s,
        own_ship=OwnShipSpec(own.model, own.position_m[0], own.position_m[1], rad(own.course_deg),
                             own.speed_mps, route),
        targets=tuple(TargetSpec(t.id, t.position_m[0], t.position_m[1], rad(t.course_deg), t.speed_mps,
                                 t.length_m, t.width_m, t.behaviour) for t in doc.targets),
        planner=dict(doc.planner), source=source)


def parse_scenario(data: Any, source: str) -> Scenario:
    """Validate an already-decoded document (a dict) and build the :class:`Scenario`."""
    if not isinstance(data, dict):
        raise ScenarioError(Problem(source, "", f"expected a mapping at the top level, got {type(data).__name__}"))
    try:
        doc = _ScenarioIn.model_validate(data)
    except ValidationError as exc:
        raise ScenarioError([Problem(source, _key_path(e["loc"]), _describe(e)) for e in exc.errors()]) from None
    problems = _semantic_problems(doc, source)
    stem = Path(source).stem
    if Path(source).suffix.lower() in {".yaml", ".yml", ".json"} and stem != doc.id:
        problems.append(Problem(source, "id", f"id {doc.id!r} does not match the file name; expected {stem!r}"))
    if problems:
        raise ScenarioError(problems)
    return _to_model(doc, source)


def load_scenario_file(path: str | Path) -> Scenario:
    """Read, validate and convert one scenario file (``.yaml``/``.yml`` or ``.json``)."""
    path = Path(path)
    source = str(path)
    if path.suffix.lower() not in {".yaml", ".yml", ".json"}:
        raise ScenarioError(Problem(source, "", "expected a .yaml, .yml or .json scenario file"))
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ScenarioError(Problem(source, "", "no such file")) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(Problem(source, "", f"cannot read the file: {exc}")) from None
    return parse_scenario(_parse_text(text, source), source)


def parse_scenario_text(text: str, source: str) -> Scenario:
    """Validate scenario text (YAML or JSON by ``source``'s suffix), e.g. an uploaded file."""
    return parse_scenario(_parse_text(text, source), source)
