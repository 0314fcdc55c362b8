"""``colav-explain import trafficgen``: a DNV maritime-schema ``TrafficSituation`` (JSON) → a scenario document.

Read (camelCase keys as the schema writes them): ``title``, ``description``, ``ownShip`` and ``targetShips[]``,
each with ``initial {position {lat, lon}, sog (kn), cog (°)}``, optional ``waypoints[] {position {lat, lon},
leg {sog (kn)}}`` and ``static {name, dimensions {length, width}}``. Targets with waypoints that start at
their initial position follow them as a route; others sail straight on their initial course and speed.
"""

from __future__ import annotations

import json
import math
from collections import Counter
from itertools import pairwise
from pathlib import Path
from typing import Any

from colav_explain.errors import InputError, Problem
from colav_explain.scenario.geo import GeoFrame, distance_m
from colav_explain.scenario.picture import DEFAULT_LENGTH_M, DEFAULT_WIDTH_M, MODEL_LENGTHS_M, TIME_STEP_S, Picture
from colav_explain.units import knots_to_mps


class _Reader:
    """Typed look-ups in the JSON document; every problem names the key path."""

    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, key: str, message: str) -> InputError:
        return InputError(Problem(self.source, key, message))

    def get(self, obj: Any, key: str, path: str) -> Any:
        if not isinstance(obj, dict) or key not in obj:
            raise self.fail(f"{path}.{key}" if path else key, "required key is missing")
        return obj[key]

    def number(self, obj: Any, key: str, path: str, low: float = -math.inf, high: float = math.inf) -> float:
        value = self.get(obj, key, path)
        if isinstance(value, bool) or not isinstance(value, int | float) or not low <= value <= high:
            raise self.fail(f"{path}.{key}", f"expected a number in [{low:g}, {high:g}], got {value!r}")
        return float(value)

    def position(self, obj: Any, path: str) -> list[float]:
        pos = self.get(obj, "position", path)
        return [self.number(pos, "lat", f"{path}.position", -90, 90),
                self.number(pos, "lon", f"{path}.position", -180, 180)]


def _ship(r: _Reader, ship: Any, path: str) -> dict[str, Any]:
    initial = r.get(ship, "initial", path)
    out: dict[str, Any] = {
        "position": r.position(initial, f"{path}.initial"),
        "sog_kn": r.number(initial, "sog", f"{path}.initial", 0, 102.2),
        "cog_deg": r.number(initial, "cog", f"{path}.initial", 0, 360),
        "name": "", "length_m": None, "width_m": None, "waypoints": [], "speeds_kn": []}
    static = ship.get("static") if isinstance(ship, dict) else None
    if isinstance(static, dict):
        out["name"] = str(static.get("name") or "").strip()
        dims = static.get("dimensions")
        if isinstance(dims, dict):
            for key in ("length", "width"):
                if dims.get(key) is not None:
                    out[f"{key}_m"] = r.number(dims, key, f"{path}.static.dimensions", 0.1, 1000)
    waypoints = ship.get("waypoints") if isinstance(ship, dict) else None
    if isinstance(waypoints, list):
        for i, wp in enumerate(waypoints):
            out["waypoints"].append(r.position(wp, f"{path}.waypoints[{i}]"))
            leg = wp.get("leg") if isinstance(wp, dict) else None
            if i < len(waypoints) - 1:
                speed = r.number(leg, "sog", f"{path}.waypoints[{i}].leg", 0, 102.2) if leg else out["sog_kn"]
                out["speeds_kn"].append(speed)
    return out


def _gap_m(a: list[float], b: list[float]) -> float:
    return distance_m(a[0], a[1], b[0], b[1])


def _target(ship: dict[str, Any], index: int, used: set[str], notes: list[str]) -> dict[str, Any]:
    tid = ship["name"] if ship["name"] and ship["name"] not in used else f"TS{index + 1}"
    used.add(tid)
    if ship["length_m"] is None or ship["width_m"] is None:
        notes.append(f"{tid}: no dimensions; default {DEFAULT_LENGTH_M:g} × {DEFAULT_WIDTH_M:g} m")
    out: dict[str, Any] = {"id": tid, "length_m": ship["length_m"] or DEFAULT_LENGTH_M,
                           "width_m": ship["width_m"] or DEFAULT_WIDTH_M}
    wps = ship["waypoints"]
    if len(wps) >= 2 and _gap_m(wps[0], ship["position"]) < 1.0 and all(v > 0 for v in ship["speeds_kn"]):
        out["route"] = {"waypoints_deg": wps, "speeds_mps": [knots_to_mps(v) for v in ship["speeds_kn"]]}
    else:
        if wps:
            notes.append(f"{tid}: waypoints do not start at its initial position; it sails straight instead")
        out |= {"position_deg": ship["position"], "course_deg": ship["cog_deg"],
                "speed_mps": knots_to_mps(ship["sog_kn"])}
    return out


def _route_length_m(waypoints: list[list[float]]) -> float:
    return sum(_gap_m(a, b) for a, b in pairwise(waypoints))


def import_trafficgen(path: str | Path, scenario_id: str, model: str | None = None,
                      duration_s: float | None = None) -> Picture:
    """The scenario document of a traffic situation file."""
    source = str(path)
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except OSError as exc:
        raise InputError(Problem(source, "", f"cannot read the file: {exc.strerror or exc}")) from None
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InputError(Problem(source, "", f"malformed JSON: {exc}")) from None
    r = _Reader(source)
    own = _ship(r, r.get(data, "ownShip", ""), "ownShip")
    targets_in = data.get("targetShips", [])
    if not isinstance(targets_in, list):
        raise r.fail("targetShips", "expected a list of ships")
    notes: list[str] = []
    if own["sog_kn"] <= 0:
        raise r.fail("ownShip.initial.sog", "expected the own ship under way (sog > 0)")
    route = own["waypoints"] if len(own["waypoints"]) >= 2 else []
    if not route:
        cog = math.radians(own["cog_deg"])
        end = GeoFrame(*own["position"]).to_geo(10_000 * math.cos(cog), 10_000 * math.sin(cog))
        route = [own["position"], [float(end[0]), float(end[1])]]
        notes.append("the own ship has no waypoints: its route runs 10 km straight ahead on its initial course")
    speed_kn = own["speeds_kn"][0] if own["speeds_kn"] and own["speeds_kn"][0] > 0 else own["sog_kn"]
    if model is None:
        length = own["length_m"] or DEFAULT_LENGTH_M
        model = min(MODEL_LENGTHS_M, key=lambda m: abs(math.log(MODEL_LENGTHS_M[m] / length)))
        notes.append(f"own ship model {model!r} chosen by its length {length:g} m (override with --model)")
    if duration_s is None:
        duration_s = min(_route_length_m(route) / knots_to_mps(speed_kn), 3600.0)
    used: set[str] = set()
    document = {
        "format_version": 1, "id": scenario_id, "title": str(data.get("title") or "Traffic situation"),
        "description": str(data.get("description") or "") + f" (imported from {Path(path).name})",
        "duration_s": max(math.floor(duration_s / 5.0) * 5.0, 5.0), "time_step_s": TIME_STEP_S,
        "origin": {"lat_deg": own["position"][0], "lon_deg": own["position"][1]},
        "own_ship": {"model": model, "position_deg": own["position"], "course_deg": own["cog_deg"],
                     "speed_mps": knots_to_mps(own["sog_kn"]),
                     "route": {"waypoints_deg": route, "speed_mps": knots_to_mps(speed_kn)}},
        "targets": [_target(_ship(r, ship, f"targetShips[{i}]"), i, used, notes) for i, ship in enumerate(targets_in)],
    }
    return Picture(document, Counter(), notes)
