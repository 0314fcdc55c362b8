r"""A run document → NMEA 0183 (AIS and route sentences), so a chart plotter such as OpenCPN can replay a run.

The own ship is sent as ``!AIVDO``, targets as ``!AIVDM``: a type 1 position report of every ship every
``interval_s`` and a type 5 static report (name, dimensions) at the start and every 6 minutes, each line with an
NMEA 4.10 tag block ``\c:<unix time>,s:colav-explain*hh\`` and in time order. The own ship's route goes first as
``$ECWPL`` waypoints and one ``$ECRTE``. Courses are converted from the run's grid to true with the meridian
convergence; speeds to knots; positions with the run's origin (or ``origin`` for a run in plain metres).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pyais.encode import encode_dict

from colav_explain.errors import InputError, Problem
from colav_explain.pipeline import run_scenario
from colav_explain.present.serialize import run_dict
from colav_explain.scenario.ais import nmea_checksum
from colav_explain.scenario.geo import GeoFrame
from colav_explain.scenario.library import load
from colav_explain.scenario.model import GeoOrigin
from colav_explain.units import course_deg_0_360, mps_to_knots, rad

DEFAULT_ORIGIN = GeoOrigin(63.44, 10.40)
"""Where a run in plain NED metres is placed (Trondheimsfjorden) unless told otherwise."""
Field = str | int | float | bytes | bool
"""A value of a pyais message field."""
STATIC_EVERY_S = 360.0
"""Type 5 repetition interval (the AIS standard's 6 minutes)."""


@dataclass(frozen=True, slots=True)
class ExportOptions:
    """How to export: report interval (s), start time (UNIX s), MMSIs, and the origin of a metre-only run."""

    interval_s: int = 5
    start_unix_s: int = 1_735_689_600  # 2025-01-01T00:00:00Z
    own_mmsi: int = 257_999_000
    origin: GeoOrigin = DEFAULT_ORIGIN


def _tagged(sentence: str, unix_s: int) -> str:
    tag = f"c:{unix_s},s:colav-explain"
    return f"\\{tag}*{nmea_checksum(tag)}\\{sentence}"


def _ddmm(value_deg: float, degree_digits: int, hemispheres: str) -> tuple[str, str]:
    hemisphere = hemispheres[0] if value_deg >= 0 else hemispheres[1]
    minutes_total = round(abs(value_deg) * 60.0, 6)
    degrees, minutes = divmod(minutes_total, 60.0)
    return f"{int(degrees):0{degree_digits}d}{minutes:09.6f}", hemisphere


def _route_sentences(waypoints_deg: list[tuple[float, float]]) -> list[str]:
    out, names = [], []
    for i, (lat, lon) in enumerate(waypoints_deg):
        name = f"WP{i + 1:03d}"
        names.append(name)
        la, ns = _ddmm(lat, 2, "NS")
        lo, ew = _ddmm(lon, 3, "EW")
        body = f"ECWPL,{la},{ns},{lo},{ew},{name}"
        out.append(f"${body}*{nmea_checksum(body)}")
    body = "ECRTE,1,1,c,ROUTE," + ",".join(names)
    out.append(f"${body}*{nmea_checksum(body)}")
    return out


def _dimensions(length_m: float, width_m: float) -> dict[str, int]:
    length, width = max(round(length_m), 2), max(round(width_m), 2)
    return {"to_bow": length // 2, "to_stern": length - length // 2,
            "to_port": width // 2, "to_starboard": width - width // 2}


def _static_sentences(mmsi: int, name: str, length_m: float, width_m: float, own: bool) -> list[str]:
    data: dict[str, Field] = {"type": 5, "mmsi": mmsi, "shipname": name.upper()[:20], "ship_type": 0, "ais_version": 0,
            **_dimensions(length_m, width_m)}
    return list(encode_dict(data, talker_id="AI", sentence_type="VDO" if own else "VDM", radio_channel="A",
                            seq_id=1))


def _tenths(value: float, modulo: int | None = None) -> float:
    """``value`` to the nearest 0.1 as pyais encodes it (it truncates ``value * 10``: aim at mid-step)."""
    n = round(value * 10.0)
    n = n % modulo if modulo else n
    return (n + 0.5) / 10.0


def _position_sentence(mmsi: int, lat: float, lon: float, cog_deg: float, sog_kn: float, second: int,
                       own: bool) -> str:
    data: dict[str, Field] = {"type": 1, "mmsi": mmsi, "status": 0, "turn": 0, "speed": _tenths(sog_kn), "accuracy": 1,
            "lon": lon, "lat": lat, "course": _tenths(cog_deg, 3600), "heading": round(cog_deg) % 360,
            "second": second}
    return encode_dict(data, talker_id="AI", sentence_type="VDO" if own else "VDM", radio_channel="A")[0]


def _ships(run: dict[str, Any]) -> list[dict[str, Any]]:
    own = run["own_ship"]
    ships = [{"name": "OWN SHIP", "own": True, "length_m": own["length_m"], "width_m": own["width_m"], "series": own}]
    ships += [{"name": t["id"], "own": False, "length_m": t["length_m"], "width_m": t["width_m"], "series": t}
              for t in run["targets"]]
    return ships


def run_document(ref: str) -> dict[str, Any]:
    """A run document from a run JSON file (``colav-explain run --json``), or by running a scenario."""
    path = Path(ref)
    if path.suffix.lower() == ".json" and path.exists():
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise InputError(Problem(ref, "", f"cannot read the run document: {exc}")) from None
        if isinstance(data, dict) and "times_s" in data and "own_ship" in data:
            return data
    return run_dict(run_scenario(load(ref)), with_plans=False)


def export_nmea(run: dict[str, Any], options: ExportOptions = ExportOptions()) -> list[str]:
    """The NMEA lines of a run document (``docs/run-format.md``), in time order."""
    times = run["times_s"]
    step = float(run["time_step_s"])
    every = options.interval_s / step
    if options.interval_s <= 0 or abs(every - round(every)) > 1e-9:
        raise InputError(Problem("--interval", "", f"expected a whole number of seconds that is a multiple of the "
                                                    f"run's time step ({step:g} s), got {options.interval_s}"))
    origin = run.get("origin")
    frame = GeoFrame(origin["lat_deg"], origin["lon_deg"]) if origin else GeoFrame(options.origin.lat_deg,
                                                                                     options.origin.lon_deg)
    ships = _ships(run)
    mmsis = [options.own_mmsi + i for i in range(len(ships))]
    route = [frame.to_geo(n, e) for n, e in run["own_ship"]["route"]["waypoints_m"]]
    lines = [_tagged(s, options.start_unix_s) for s in _route_sentences([(float(a), float(b)) for a, b in route])]
    for i in range(0, len(times), round(every)):
        unix_s = options.start_unix_s + round(times[i])
        if times[i] % STATIC_EVERY_S < 1e-9 or i == 0:
            for ship, mmsi in zip(ships, mmsis, strict=True):
                lines += [_tagged(s, unix_s) for s in _static_sentences(mmsi, ship["name"], ship["length_m"],
                                                                        ship["width_m"], ship["own"])]
        for ship, mmsi in zip(ships, mmsis, strict=True):
            series = ship["series"]
            north, east = series["north_m"][i], series["east_m"][i]
            lat, lon = frame.to_geo(north, east)
            cog = course_deg_0_360(frame.true_course_rad(rad(series["course_deg"][i]), north, east))
            lines.append(_tagged(_position_sentence(mmsi, float(lat), float(lon), cog,
                                                    mps_to_knots(series["speed_mps"][i]), unix_s % 60, ship["own"]),
                                 unix_s))
    return lines

