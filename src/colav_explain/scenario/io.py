"""Read scenario files (YAML with the safe loader, or JSON), validate them strictly, convert units.

Every problem is reported with the file, the key path and what was expected. Degrees are converted
to radians here and nowhere else in the scenario layer. Reading is bounded (:mod:`.limits`): regular
files only, a size cap, no YAML aliases, a nesting depth, no huge integers, subnormal or non-finite
numbers; an error quotes at most a short prefix of a value.
"""

from __future__ import annotations

import json
import math
import os
import stat
from pathlib import Path
from typing import Annotated, Any

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from colav_explain.errors import Problem, ScenarioError, quote
from colav_explain.scenario import limits as lim
from colav_explain.scenario.model import OwnShipSpec, Route, Scenario, TargetSpec
from colav_explain.scenario.safe_yaml import load_yaml
from colav_explain.units import rad

FORMAT_VERSION = 1
"""The scenario format version this code reads and writes."""

Coordinate = Annotated[float, Field(strict=True, ge=-lim.MAX_POSITION_M, le=lim.MAX_POSITION_M, allow_inf_nan=False)]
Point = tuple[Coordinate, Coordinate]
Course = Annotated[float, Field(strict=True, ge=-lim.MAX_COURSE_DEG, le=lim.MAX_COURSE_DEG, allow_inf_nan=False)]
Speed = Annotated[float, Field(strict=True, ge=0.0, le=lim.MAX_SPEED_MPS, allow_inf_nan=False)]
RouteSpeed = Annotated[float, Field(strict=True, gt=0.0, le=lim.MAX_SPEED_MPS, allow_inf_nan=False)]
Distance = Annotated[float, Field(strict=True, gt=0.0, le=lim.MAX_DISTANCE_M, allow_inf_nan=False)]
Length = Annotated[float, Field(strict=True, gt=0.0, le=lim.MAX_SHIP_LENGTH_M, allow_inf_nan=False)]
Width = Annotated[float, Field(strict=True, gt=0.0, le=lim.MAX_SHIP_WIDTH_M, allow_inf_nan=False)]
Name = Annotated[str, Field(min_length=1, max_length=lim.MAX_NAME_CHARS)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=False, frozen=True)


class _RouteIn(_Strict):
    waypoints_m: list[Point] = Field(min_length=2, max_length=lim.MAX_WAYPOINTS)
    speed_mps: RouteSpeed
    lookahead_m: Distance | None = None
    acceptance_radius_m: Distance | None = None


class _OwnShipIn(_Strict):
    model: Name
    position_m: Point
    course_deg: Course
    speed_mps: Speed
    route: _RouteIn


class _TargetIn(_Strict):
    id: Name
    position_m: Point
    course_deg: Course
    speed_mps: Speed
    length_m: Length = 20.0
    width_m: Width = 5.0


class _ScenarioIn(_Strict):
    format_version: Annotated[int, Field(strict=True)]
    id: Annotated[str, Field(pattern=r"^[a-z0-9][a-z0-9-]*$", max_length=lim.MAX_NAME_CHARS)]
    title: Annotated[str, Field(min_length=1, max_length=lim.MAX_TITLE_CHARS)]
    description: Annotated[str, Field(max_length=lim.MAX_TEXT_CHARS)] = ""
    duration_s: Annotated[float, Field(strict=True, gt=0.0, le=lim.MAX_DURATION_S, allow_inf_nan=False)]
    time_step_s: Annotated[float, Field(strict=True, ge=lim.MIN_TIME_STEP_S, allow_inf_nan=False)]
    own_ship: _OwnShipIn
    targets: list[_TargetIn] = Field(default_factory=list, max_length=lim.MAX_TARGETS)
    planner: dict[str, Any] = Field(default_factory=dict, max_length=64)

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
    shown = quote(got) if not isinstance(got, dict | list) else type(got).__name__
    return f"{err['msg']} (got {shown})"


def _json_number(text: str) -> float | int:
    if len(text) > lim.MAX_NUMBER_CHARS:
        raise ValueError(f"number {text[:20]}… has {len(text)} characters; expected at most {lim.MAX_NUMBER_CHARS}")
    return int(text) if text.lstrip("-").isdigit() else float(text)


def _json_constant(text: str) -> float:
    return float(text)  # NaN, Infinity: refused with their key path by _walk


def _parse_text(text: str, source: str) -> Any:
    if len(text) > lim.MAX_FILE_BYTES:
        raise ScenarioError(Problem(source, "", f"the text has {len(text)} characters; expected at most "
                                                f"{lim.MAX_FILE_BYTES}"))
    suffix = Path(source).suffix.lower()
    try:
        if suffix == ".json":
            data = json.loads(text, parse_int=_json_number, parse_float=_json_number, parse_constant=_json_constant)
        else:
            data = load_yaml(text)
    except json.JSONDecodeError as exc:
        raise ScenarioError(Problem(source, "", f"malformed JSON at line {exc.lineno}, column {exc.colno}: "
                                               f"{exc.msg}")) from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        what = getattr(exc, "problem", None) or str(exc)
        raise ScenarioError(Problem(source, "", f"malformed YAML{where}: {what}")) from None
    except RecursionError:
        raise ScenarioError(Problem(source, "", f"nested too deeply; expected at most {lim.MAX_NESTING_DEPTH} "
                                                "levels")) from None
    except ValueError as exc:
        raise ScenarioError(Problem(source, "", f"unreadable value: {str(exc)[:200]}")) from None
    return data


def _value_problem(value: Any) -> str | None:
    """What is wrong with one decoded value, or None."""
    if value is None or isinstance(value, bool):
        return None
    if isinstance(value, int):
        return None if abs(value) <= lim.MAX_INT_ABS else f"expected a number of magnitude at most 2**53, got " \
                                                          f"{quote(value)}"
    if isinstance(value, float):
        if not math.isfinite(value):
            return f"expected a finite number, got {value!r}"
        if 0.0 < abs(value) < lim.MIN_NORMAL_FLOAT:
            return f"expected 0 or a number of magnitude at least {lim.MIN_NORMAL_FLOAT:.4g}, got {value!r}"
        return None
    if isinstance(value, str):
        return None if len(value) <= lim.MAX_TEXT_CHARS else (f"expected at most {lim.MAX_TEXT_CHARS} characters, "
                                                              f"got {len(value)}")
    if isinstance(value, dict | list):
        return None
    return f"expected a number, string, list or mapping, got {type(value).__name__} {quote(value)}"


def _walk(data: Any, source: str, max_problems: int = 20) -> tuple[list[Problem], list[Problem]]:
    """Problems of a decoded document, walked without recursion: (structure: depth, keys, types; values).

    A structure problem stops validation; value problems (numbers, strings) are reported with the others.
    """
    structure: list[Problem] = []
    values: list[Problem] = []
    stack: list[tuple[Any, tuple[int | str, ...]]] = [(data, ())]
    while stack and len(structure) + len(values) < max_problems:
        value, loc = stack.pop()
        if len(loc) > lim.MAX_NESTING_DEPTH:
            structure.append(Problem(source, _key_path(loc[:lim.MAX_NESTING_DEPTH]),
                                     f"nested too deeply; expected at most {lim.MAX_NESTING_DEPTH} levels"))
            continue
        message = _value_problem(value)
        if message is not None:
            (values if isinstance(value, int | float | str) else structure).append(
                Problem(source, _key_path(loc), message))
        elif isinstance(value, dict):
            for key, item in value.items():
                if not isinstance(key, str):
                    structure.append(Problem(source, _key_path(loc), f"expected string keys, got {quote(key)}"))
                else:
                    stack.append((item, (*loc, key)))
        elif isinstance(value, list):
            stack.extend((item, (*loc, i)) for i, item in enumerate(value))
    return structure, values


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
    elif doc.duration_s / doc.time_step_s > lim.MAX_TIME_STEPS:
        problems.append(Problem(source, "time_step_s", f"duration_s / time_step_s gives "
                                                       f"{doc.duration_s / doc.time_step_s:.0f} simulation steps; "
                                                       f"expected at most {lim.MAX_TIME_STEPS} (a longer time "
                                                       "step or a shorter duration)"))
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
                                 t.length_m, t.width_m) for t in doc.targets),
        planner=dict(doc.planner), source=source)


def parse_scenario(data: Any, source: str) -> Scenario:
    """Validate an already-decoded document (a dict) and build the :class:`Scenario`."""
    if not isinstance(data, dict):
        raise ScenarioError(Problem(source, "", f"expected a mapping at the top level, got {type(data).__name__}"))
    structure, values = _walk(data, source)
    if structure:
        raise ScenarioError(structure + values)
    try:
        doc = _ScenarioIn.model_validate(data)
    except ValidationError as exc:
        seen = {p.key_path for p in values}
        schema = [Problem(source, path, _describe(e)) for e in exc.errors()
                  if (path := _key_path(e["loc"])) not in seen]
        raise ScenarioError(values + schema) from None
    if values:
        raise ScenarioError(values)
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
    return parse_scenario(_parse_text(read_bounded(path), source), source)


def read_bounded(path: Path) -> str:
    """The UTF-8 text of a regular file of at most ``MAX_FILE_BYTES`` (FIFOs, devices, folders refused)."""
    source = str(path)
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except FileNotFoundError:
        raise ScenarioError(Problem(source, "", "no such file")) from None
    except OSError as exc:
        raise ScenarioError(Problem(source, "", f"cannot read the file: {exc.strerror}")) from None
    if not stat.S_ISREG(os.fstat(fd).st_mode):
        os.close(fd)
        raise ScenarioError(Problem(source, "", "not a regular file; expected a scenario file"))
    with os.fdopen(fd, "rb") as f:
        try:
            data = f.read(lim.MAX_FILE_BYTES + 1)
        except OSError as exc:
            raise ScenarioError(Problem(source, "", f"cannot read the file: {exc.strerror}")) from None
    if len(data) > lim.MAX_FILE_BYTES:
        raise ScenarioError(Problem(source, "", f"the file is larger than {lim.MAX_FILE_BYTES} bytes; expected a "
                                                "scenario file of at most that size"))
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ScenarioError(Problem(source, "", f"not UTF-8 text (byte {exc.start}); expected a UTF-8 "
                                                "scenario file")) from None


def parse_scenario_text(text: str, source: str) -> Scenario:
    """Validate scenario text (YAML or JSON by ``source``'s suffix), e.g. an uploaded file."""
    return parse_scenario(_parse_text(text, source), source)
