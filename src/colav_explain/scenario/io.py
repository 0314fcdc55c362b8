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
from typing import Annotated, Any, Literal

import numpy as np
import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from colav_explain.errors import Problem, ScenarioError, quote
from colav_explain.scenario import limits as lim
from colav_explain.scenario.geo import GeoFrame
from colav_explain.scenario.model import (
    GeoOrigin,
    OwnShipSpec,
    Route,
    Scenario,
    TargetRoute,
    TargetSpec,
    TargetTrack,
)
from colav_explain.scenario.motion import route_state, track_state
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
Latitude = Annotated[float, Field(strict=True, ge=-90.0, le=90.0, allow_inf_nan=False)]
Longitude = Annotated[float, Field(strict=True, ge=-180.0, le=180.0, allow_inf_nan=False)]
LatLon = tuple[Latitude, Longitude]
TrackTime = Annotated[float, Field(strict=True, ge=-lim.MAX_DURATION_S, le=lim.MAX_DURATION_S, allow_inf_nan=False)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=False, frozen=True)


class _OriginIn(_Strict):
    lat_deg: Latitude
    lon_deg: Longitude


class _RouteIn(_Strict):
    waypoints_m: list[Point] | None = Field(default=None, min_length=2, max_length=lim.MAX_WAYPOINTS)
    waypoints_deg: list[LatLon] | None = Field(default=None, min_length=2, max_length=lim.MAX_WAYPOINTS)
    speed_mps: RouteSpeed
    lookahead_m: Distance | None = None
    acceptance_radius_m: Distance | None = None


class _OwnShipIn(_Strict):
    model: Name
    position_m: Point | None = None
    position_deg: LatLon | None = None
    course_deg: Course
    speed_mps: Speed
    route: _RouteIn


class _TrackPointIn(_Strict):
    time_s: TrackTime
    position_m: Point | None = None
    position_deg: LatLon | None = None
    course_deg: Course | None = None
    speed_mps: Speed | None = None


class _TargetRouteIn(_Strict):
    waypoints_m: list[Point] | None = Field(default=None, min_length=2, max_length=lim.MAX_WAYPOINTS)
    waypoints_deg: list[LatLon] | None = Field(default=None, min_length=2, max_length=lim.MAX_WAYPOINTS)
    speeds_mps: list[RouteSpeed] = Field(min_length=1, max_length=lim.MAX_WAYPOINTS)


class _TargetIn(_Strict):
    id: Name
    position_m: Point | None = None
    position_deg: LatLon | None = None
    course_deg: Course | None = None
    speed_mps: Speed | None = None
    length_m: Length = 20.0
    width_m: Width = 5.0
    behaviour: Literal["straight", "give-way"] = "straight"
    track: list[_TrackPointIn] | None = Field(default=None, min_length=2, max_length=lim.MAX_TRACK_POINTS)
    route: _TargetRouteIn | None = None


class _ScenarioIn(_Strict):
    format_version: Annotated[int, Field(strict=True)]
    id: Annotated[str, Field(pattern=r"^[a-z0-9][a-z0-9-]*$", max_length=lim.MAX_NAME_CHARS)]
    title: Annotated[str, Field(min_length=1, max_length=lim.MAX_TITLE_CHARS)]
    description: Annotated[str, Field(max_length=lim.MAX_TEXT_CHARS)] = ""
    duration_s: Annotated[float, Field(strict=True, gt=0.0, le=lim.MAX_DURATION_S, allow_inf_nan=False)]
    time_step_s: Annotated[float, Field(strict=True, ge=lim.MIN_TIME_STEP_S, allow_inf_nan=False)]
    origin: _OriginIn | None = None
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


class _Resolver:
    """Turns the document's positions (metres or degrees) into NED metres, collecting every problem."""

    def __init__(self, origin: _OriginIn | None, source: str) -> None:
        self.frame = GeoFrame(origin.lat_deg, origin.lon_deg) if origin is not None else None
        self.source = source
        self.problems: list[Problem] = []

    def problem(self, key_path: str, message: str) -> None:
        self.problems.append(Problem(self.source, key_path, message))

    def point(self, metres: tuple[float, float] | None, degrees: tuple[float, float] | None, key: str,
              name: str = "position") -> tuple[float, float] | None:
        """One position from ``{key}.{name}_m`` or ``{key}.{name}_deg`` (exactly one of them)."""
        prefix = f"{key}.{name}" if key else name
        if (metres is None) == (degrees is None):
            self.problem(f"{prefix}_m", f"expected exactly one of {name}_m ([north, east] in metres) or "
                                        f"{name}_deg ([latitude, longitude] in degrees)")
            return None
        if metres is not None:
            return float(metres[0]), float(metres[1])
        assert degrees is not None
        if self.frame is None:
            self.problem(f"{prefix}_deg", "a position in degrees needs the top-level origin: {lat_deg, lon_deg}")
            return None
        north, east = self.frame.to_ned(degrees[0], degrees[1])
        return float(north), float(east)

    def points(self, metres: list[Point] | None, degrees: list[LatLon] | None,
               key: str) -> list[tuple[float, float]] | None:
        """A list of waypoints from ``{key}.waypoints_m`` or ``{key}.waypoints_deg``."""
        if (metres is None) == (degrees is None):
            self.problem(f"{key}.waypoints_m", "expected exactly one of waypoints_m ([north, east] in metres) or "
                                               "waypoints_deg ([latitude, longitude] in degrees)")
            return None
        if metres is not None:
            out = [(float(n), float(e)) for n, e in metres]
        else:
            assert degrees is not None
            if self.frame is None:
                self.problem(f"{key}.waypoints_deg", "waypoints in degrees need the top-level origin: "
                                                     "{lat_deg, lon_deg}")
                return None
            out = [self.point(None, d, "") or (0.0, 0.0) for d in degrees]
        for i in range(1, len(out)):
            if math.dist(out[i], out[i - 1]) < 1.0:
                self.problem(f"{key}.waypoints_{'m' if metres is not None else 'deg'}[{i}]",
                             "waypoint repeats the previous one; expected legs at least 1 m long")
        return out

    def course(self, course_deg: float, at: tuple[float, float]) -> float:
        """A course in radians: a true course turned to the grid in a geographic scenario, else as given."""
        if self.frame is None:
            return rad(course_deg)
        lat, lon = self.frame.to_geo(at[0], at[1])
        return self.frame.grid_course_rad(course_deg, float(lat), float(lon))


def _frozen(values: list[float]) -> Any:
    out = np.array(values, dtype=float)
    out.setflags(write=False)
    return out


def _track(points: list[_TrackPointIn], key: str, r: _Resolver) -> TargetTrack | None:
    times = [p.time_s for p in points]
    bad = [i for i in range(1, len(times)) if times[i] <= times[i - 1]]
    for i in bad:
        r.problem(f"{key}[{i}].time_s", f"expected times strictly increasing, got {times[i]:g} s after "
                                        f"{times[i - 1]:g} s")
    if times[0] > 0.0:
        r.problem(f"{key}[0].time_s", f"expected the track to start at or before t = 0 s, got {times[0]:g} s")
    reported = [p.course_deg is not None and p.speed_mps is not None for p in points]
    if any(reported) and not all(reported):
        r.problem(key, "expected course_deg and speed_mps on every track point or on none")
    places = [r.point(p.position_m, p.position_deg, f"{key}[{i}]") for i, p in enumerate(points)]
    if bad or times[0] > 0.0 or None in places or (any(reported) and not all(reported)):
        return None
    north = [p[0] for p in places if p is not None]
    east = [p[1] for p in places if p is not None]
    if not all(reported):
        return TargetTrack(_frozen(times), _frozen(north), _frozen(east))
    course = [r.course(float(p.course_deg or 0.0), (n, e)) for p, n, e in zip(points, north, east, strict=True)]
    return TargetTrack(_frozen(times), _frozen(north), _frozen(east), _frozen(course),
                       _frozen([float(p.speed_mps or 0.0) for p in points]))


def _target_route(route: _TargetRouteIn, key: str, r: _Resolver) -> TargetRoute | None:
    waypoints = r.points(route.waypoints_m, route.waypoints_deg, key)
    if waypoints is None:
        return None
    if len(route.speeds_mps) != len(waypoints) - 1:
        r.problem(f"{key}.speeds_mps", f"expected one speed per leg ({len(waypoints) - 1}), "
                                       f"got {len(route.speeds_mps)}")
        return None
    return TargetRoute(tuple(waypoints), tuple(float(v) for v in route.speeds_mps))


def _target(t: _TargetIn, key: str, r: _Resolver) -> TargetSpec | None:
    moving = [name for name in ("track", "route") if getattr(t, name) is not None]
    if moving:
        given = [k for k in ("position_m", "position_deg", "course_deg", "speed_mps") if getattr(t, k) is not None]
        for k in given:
            r.problem(f"{key}.{k}", f"not allowed with {moving[0]} (the {moving[0]} gives the state at t = 0)")
        if len(moving) > 1:
            r.problem(f"{key}.route", "expected either track or route, not both")
        if t.behaviour != "straight":
            r.problem(f"{key}.behaviour", f"not allowed with {moving[0]} (the {moving[0]} gives the motion)")
        if given or len(moving) > 1 or t.behaviour != "straight":
            return None
        track = _track(t.track, f"{key}.track", r) if t.track is not None else None
        route = _target_route(t.route, f"{key}.route", r) if t.route is not None else None
        if track is not None:
            n, e, c, u = track_state(track, 0.0)
        elif route is not None:
            n, e, c, u = route_state(route, 0.0)
        else:
            return None
        return TargetSpec(t.id, n, e, c, u, t.length_m, t.width_m, track=track, route=route)
    missing = [k for k in ("course_deg", "speed_mps") if getattr(t, k) is None]
    for k in missing:
        r.problem(f"{key}.{k}", "required key is missing (or give a track or a route)")
    place = r.point(t.position_m, t.position_deg, key)
    if place is None or missing:
        return None
    return TargetSpec(t.id, place[0], place[1], r.course(float(t.course_deg or 0.0), place), float(t.speed_mps or 0.0),
                      t.length_m, t.width_m, t.behaviour)


def _to_model(doc: _ScenarioIn, source: str) -> tuple[Scenario | None, list[Problem]]:
    r = _Resolver(doc.origin, source)
    own = doc.own_ship
    start = r.point(own.position_m, own.position_deg, "own_ship")
    waypoints = r.points(own.route.waypoints_m, own.route.waypoints_deg, "own_ship.route")
    targets = [_target(t, f"targets[{i}]", r) for i, t in enumerate(doc.targets)]
    seen: dict[str, int] = {}
    for i, target in enumerate(doc.targets):
        if target.id in seen:
            r.problem(f"targets[{i}].id", f"duplicate target id {target.id!r} (also targets[{seen[target.id]}].id); "
                                          "expected unique ids")
        seen.setdefault(target.id, i)
    for i, spec in enumerate(targets):
        if spec is None or start is None:
            continue
        gap_m = math.dist((spec.north_m, spec.east_m), start)
        if gap_m < spec.length_m / 2.0 + 5.0:
            where = "track" if spec.track else "route" if spec.route else \
                "position_m" if doc.targets[i].position_m is not None else "position_deg"
            r.problem(f"targets[{i}].{where}", f"target starts {gap_m:.1f} m from the own ship, on top of it; "
                                               "expected a start position clear of the own ship")
    if doc.time_step_s > doc.duration_s:
        r.problem("time_step_s", "time step is longer than duration_s")
    elif doc.duration_s / doc.time_step_s > lim.MAX_TIME_STEPS:
        r.problem("time_step_s", f"duration_s / time_step_s gives {doc.duration_s / doc.time_step_s:.0f} simulation "
                                 f"steps; expected at most {lim.MAX_TIME_STEPS} (a longer time step or a shorter "
                                 "duration)")
    if r.problems or start is None or waypoints is None or None in targets:
        return None, r.problems
    route = Route(tuple(waypoints), own.route.speed_mps, own.route.lookahead_m, own.route.acceptance_radius_m)
    origin = GeoOrigin(doc.origin.lat_deg, doc.origin.lon_deg) if doc.origin is not None else None
    return Scenario(
        format_version=doc.format_version, id=doc.id, title=doc.title, description=doc.description,
        duration_s=doc.duration_s, time_step_s=doc.time_step_s,
        own_ship=OwnShipSpec(own.model, start[0], start[1], r.course(own.course_deg, start), own.speed_mps, route),
        targets=tuple(t for t in targets if t is not None), planner=dict(doc.planner), source=source,
        origin=origin), []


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
    scenario, problems = _to_model(doc, source)
    stem = Path(source).stem
    if Path(source).suffix.lower() in {".yaml", ".yml", ".json"} and stem != doc.id:
        problems.append(Problem(source, "id", f"id {doc.id!r} does not match the file name; expected {stem!r}"))
    if problems or scenario is None:
        raise ScenarioError(problems)
    return scenario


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


def dump_document(document: dict[str, Any]) -> str:
    """Scenario document text (YAML, keys in the document's order) as the importers write it."""
    return yaml.safe_dump(document, sort_keys=False, allow_unicode=True, width=120)
