"""AIS reports → a scenario document: the own ship at a chosen time, the other ships as targets on recorded tracks.

Shared by every AIS importer (NMEA, CSV) and by the live picture. The document is in degrees (``origin`` = the
own ship's position at the chosen time, ``position_deg``, true courses) and is validated like any scenario file.
What cannot be used is counted under a reason and reported, never silently dropped or defaulted.
"""

from __future__ import annotations

import math
from collections import Counter, defaultdict
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

from colav_explain.errors import InputError, Problem
from colav_explain.scenario.ais import Report, Static
from colav_explain.scenario.geo import GeoFrame, distance_m
from colav_explain.units import KNOT_MPS, knots_to_mps

MAX_SPEED_KN = 60.0
"""Reports implying a faster jump from the previous one of the same ship are impossible for a surface ship."""
DEFAULT_LENGTH_M, DEFAULT_WIDTH_M = 20.0, 5.0
MODEL_LENGTHS_M = {"telemetron": 8.45, "ferry": 100.0}
"""Own-ship vessel models by hull length, for choosing one from the AIS dimensions."""
TIME_STEP_S = 0.5


@dataclass(frozen=True, slots=True)
class PictureOptions:
    """How to build the picture: own ship, time, horizon and what the AIS feed does not carry."""

    own_mmsi: int | None = None
    """The own ship; ``None``: the MMSI of the AIVDO reports."""
    at_unix_s: float | None = None
    """Scenario start; ``None``: the own ship's first report."""
    duration_s: float | None = None
    """``None``: up to the own ship's last report."""
    max_age_s: float = 180.0
    """A ship whose last report before the start is older than this is stale (the Class A interval at anchor)."""
    model: str | None = None
    """Own-ship vessel model; ``None``: the one nearest the own ship's AIS length."""
    route_speed_mps: float | None = None
    """The own ship's planned speed (not in AIS or RTE); ``None``: its speed over ground at the start."""
    planner: dict[str, Any] = field(default_factory=dict)
    scenario_id: str = "imported"
    title: str = "Imported AIS picture"


@dataclass
class Picture:
    """The document and what was left out of it (reason → count) plus notes on defaults taken."""

    document: dict[str, Any]
    skipped: Counter[str]
    notes: list[str]


def _clean_tracks(reports: Iterable[Report], skipped: Counter[str]) -> dict[int, list[Report]]:
    """Reports per MMSI in time order, without repeated times and impossible jumps."""
    by_ship: dict[int, list[Report]] = defaultdict(list)
    for r in sorted(reports, key=lambda r: (r.mmsi, r.time_s)):
        track = by_ship[r.mmsi]
        if track and r.time_s <= track[-1].time_s + 1e-9:
            skipped["repeated report time"] += 1
            continue
        if track:
            prev = track[-1]
            reach_m = MAX_SPEED_KN * KNOT_MPS * (r.time_s - prev.time_s) + 50.0
            if distance_m(prev.lat_deg, prev.lon_deg, r.lat_deg, r.lon_deg) > reach_m:
                skipped["impossible jump from the previous report"] += 1
                continue
        if r.sog_kn > MAX_SPEED_KN:
            skipped["impossible speed"] += 1
            continue
        track.append(r)
    return {m: t for m, t in by_ship.items() if t}


def _own_mmsi(reports: list[Report], given: int | None) -> int:
    if given is not None:
        return given
    own = sorted({r.mmsi for r in reports if r.own})
    if len(own) != 1:
        found = "no AIVDO report" if not own else f"AIVDO reports of {len(own)} MMSIs ({', '.join(map(str, own))})"
        raise InputError(Problem("--own-mmsi", "", f"{found}; expected --own-mmsi N to name the own ship"))
    return own[0]


def _state_at(track: list[Report], at: float) -> tuple[float, float, float, float]:
    """(lat, lon, cog, sog) interpolated at ``at`` between the reports around it (dead-reckoned past the last)."""
    i = max(k for k, r in enumerate(track) if r.time_s <= at + 1e-9)
    a = track[i]
    b = track[i + 1] if i + 1 < len(track) else None
    frame = GeoFrame(a.lat_deg, a.lon_deg)
    va = (knots_to_mps(a.sog_kn) * math.cos(math.radians(a.cog_deg)),
          knots_to_mps(a.sog_kn) * math.sin(math.radians(a.cog_deg)))
    if b is None:
        north, east = va[0] * (at - a.time_s), va[1] * (at - a.time_s)
        vn, ve = va
    else:
        frac = (at - a.time_s) / (b.time_s - a.time_s)
        bn, be = frame.to_ned(b.lat_deg, b.lon_deg)
        north, east = frac * float(bn), frac * float(be)
        vb = (knots_to_mps(b.sog_kn) * math.cos(math.radians(b.cog_deg)),
              knots_to_mps(b.sog_kn) * math.sin(math.radians(b.cog_deg)))
        vn, ve = va[0] + frac * (vb[0] - va[0]), va[1] + frac * (vb[1] - va[1])
    lat, lon = frame.to_geo(north, east)
    cog = math.degrees(math.atan2(ve, vn)) % 360.0
    return float(lat), float(lon), cog, math.hypot(vn, ve)


def _model(static: Static | None, options: PictureOptions, notes: list[str]) -> str:
    if options.model is not None:
        return options.model
    if static is None or static.length_m is None:
        raise InputError(Problem("--model", "", "the own ship's length is not in the AIS data (no type 5/19/24 "
                                                "dimensions); expected --model telemetron|ferry"))
    length = static.length_m
    model = min(MODEL_LENGTHS_M, key=lambda m: abs(math.log(MODEL_LENGTHS_M[m] / length)))
    notes.append(f"own ship model {model!r} chosen by its AIS length {length:g} m (override with --model)")
    return model


def _own_route(route_deg: list[tuple[float, float]], start: tuple[float, float, float, float], span_s: float,
               notes: list[str]) -> list[list[float]]:
    if route_deg:
        return [[lat, lon] for lat, lon in route_deg]
    lat, lon, cog, sog = start
    distance_m = max(sog * (span_s + 600.0), 2000.0)
    frame = GeoFrame(lat, lon)
    end = frame.to_geo(distance_m * math.cos(math.radians(cog)), distance_m * math.sin(math.radians(cog)))
    notes.append(f"no route (RTE/WPL) in the data: the own ship's route runs {distance_m:.0f} m straight ahead "
                 f"on its course over ground {cog:.1f}°")
    return [[lat, lon], [float(end[0]), float(end[1])]]


def _target(mmsi: int, track: list[Report], at: float, end: float, static: Static | None,
            used_ids: set[str], notes: list[str]) -> dict[str, Any]:
    name = static.name if static is not None and static.name else ""
    tid = name if name and name not in used_ids else str(mmsi)
    used_ids.add(tid)
    first = max(k for k, r in enumerate(track) if r.time_s <= at + 1e-9)
    points = [r for r in track[first:] if r.time_s <= end + 1e-9]
    out: dict[str, Any] = {"id": tid}
    if static is None or static.length_m is None or static.width_m is None:
        notes.append(f"{tid}: no AIS dimensions; default {DEFAULT_LENGTH_M:g} × {DEFAULT_WIDTH_M:g} m")
    out["length_m"] = static.length_m if static is not None and static.length_m else DEFAULT_LENGTH_M
    out["width_m"] = static.width_m if static is not None and static.width_m else DEFAULT_WIDTH_M
    if len(points) < 2:
        lat, lon, cog, sog = _state_at(track, at)
        out |= {"position_deg": [lat, lon], "course_deg": cog, "speed_mps": sog}
        return out
    out["track"] = [{"time_s": round(r.time_s - at, 3), "position_deg": [r.lat_deg, r.lon_deg],
                     "course_deg": r.cog_deg, "speed_mps": knots_to_mps(r.sog_kn)} for r in points]
    return out


def build_picture(reports: list[Report], statics: dict[int, Static], route_deg: list[tuple[float, float]],
                  options: PictureOptions) -> Picture:
    """The scenario document of the traffic around the own ship at ``options.at_unix_s``."""
    skipped: Counter[str] = Counter()
    notes: list[str] = []
    tracks = _clean_tracks(reports, skipped)
    own_mmsi = _own_mmsi(reports, options.own_mmsi)
    own_track = tracks.get(own_mmsi)
    if not own_track:
        raise InputError(Problem("--own-mmsi", "", f"no usable position report of the own ship (MMSI {own_mmsi})"))
    at = options.at_unix_s if options.at_unix_s is not None else own_track[0].time_s
    if not own_track[0].time_s - 1e-9 <= at <= own_track[-1].time_s + options.max_age_s:
        raise InputError(Problem("--at", "", "the own ship has no report at or shortly before this time; expected "
                                             "a time within its reports"))
    last = max(r.time_s for r in own_track if r.time_s <= at + 1e-9)
    if at - last > options.max_age_s:
        raise InputError(Problem("--at", "", f"the own ship's last report is {at - last:.0f} s old at this time"))
    span = options.duration_s if options.duration_s is not None else own_track[-1].time_s - at
    duration = math.floor(span / TIME_STEP_S) * TIME_STEP_S
    if duration < 5.0:
        raise InputError(Problem("--duration", "", f"expected at least 5 s of scenario after the start, got "
                                                   f"{span:g} s of own-ship reports"))
    start = _state_at(own_track, at)
    targets: list[dict[str, Any]] = []
    used: set[str] = set()
    for mmsi, track in sorted(tracks.items()):
        if mmsi == own_mmsi:
            continue
        before = [r for r in track if r.time_s <= at + 1e-9]
        if not before:
            skipped["ship first seen after the start"] += 1
            continue
        if at - before[-1].time_s > options.max_age_s:
            skipped["stale ship (last report older than the maximum age)"] += 1
            continue
        target = _target(mmsi, track, at, at + duration, statics.get(mmsi), used, notes)
        here = target.get("position_deg") or target["track"][0]["position_deg"]
        if distance_m(start[0], start[1], *here) < target["length_m"] / 2.0 + 5.0:
            skipped["ship on top of the own ship"] += 1
            used.discard(target["id"])
            continue
        targets.append(target)
    own_static = statics.get(own_mmsi)
    route_speed = options.route_speed_mps if options.route_speed_mps is not None else start[3]
    if route_speed < 0.5:
        raise InputError(Problem("--route-speed-kn", "", f"the own ship's planned speed would be its speed over "
                                                         f"ground, {start[3]:.2f} m/s; expected --route-speed-kn"))
    document = {
        "format_version": 1, "id": options.scenario_id, "title": options.title,
        "description": f"Imported from AIS: own ship MMSI {own_mmsi}, {len(targets)} targets.",
        "duration_s": duration, "time_step_s": TIME_STEP_S,
        "origin": {"lat_deg": start[0], "lon_deg": start[1]},
        "own_ship": {"model": _model(own_static, options, notes), "position_deg": [start[0], start[1]],
                     "course_deg": start[2], "speed_mps": start[3],
                     "route": {"waypoints_deg": _own_route(route_deg, start, duration, notes),
                               "speed_mps": route_speed}},
        "targets": targets,
    }
    if options.planner:
        document["planner"] = dict(options.planner)
    return Picture(document, skipped, notes)
