"""``colav-explain import ais-csv``: published AIS CSV layouts → AIS reports (see ``docs/ais.md``).

Columns are found by name (case and a leading ``#`` ignored), so these layouts are read as published:

- US MarineCadastre / NOAA AccessAIS: ``MMSI, BaseDateTime, LAT, LON, SOG, COG, Heading, VesselName, ...,
  Length, Width``; times ISO 8601 (UTC).
- Danish Maritime Authority: ``# Timestamp, Type of mobile, MMSI, Latitude, Longitude, ..., SOG, COG, Heading, ...,
  Name, ..., Width, Length, ...``; times ``dd/mm/yyyy HH:MM:SS`` (UTC).
- Generic: ``mmsi, timestamp|time|datetime, lat|latitude, lon|longitude, sog, cog`` and optional
  ``name|shipname``, ``length``, ``width|beam``; times ISO 8601 or UNIX seconds.
"""

from __future__ import annotations

import csv
import math
from collections import Counter
from datetime import UTC, datetime
from pathlib import Path

from colav_explain.errors import InputError, Problem
from colav_explain.scenario.ais import Report, Static, position_problem

COLUMNS = {
    "mmsi": ("mmsi",),
    "time": ("basedatetime", "timestamp", "time", "datetime"),
    "lat": ("lat", "latitude"),
    "lon": ("lon", "longitude", "long"),
    "sog": ("sog",),
    "cog": ("cog",),
    "name": ("vesselname", "name", "shipname"),
    "length": ("length",),
    "width": ("width", "beam"),
}
REQUIRED = ("mmsi", "time", "lat", "lon", "sog", "cog")


def _time(text: str) -> float:
    text = text.strip()
    try:
        return float(text)
    except ValueError:
        pass
    for parse in (datetime.fromisoformat, lambda t: datetime.strptime(t, "%d/%m/%Y %H:%M:%S")):
        try:
            when = parse(text)
        except ValueError:
            continue
        return (when if when.tzinfo else when.replace(tzinfo=UTC)).timestamp()
    raise ValueError(text)


def _number(text: str | None) -> float:
    """A number; empty or unparseable is NaN (not available)."""
    try:
        return float(text) if text not in (None, "") else math.nan
    except ValueError:
        return math.nan


def read_ais_csv(path: str | Path, own_mmsi: int) -> tuple[list[Report], dict[int, Static], Counter[str], int]:
    """Reports, static data, skip counts and the number of rows of an AIS CSV file."""
    source = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8-sig")
    except OSError as exc:
        raise InputError(Problem(source, "", f"cannot read the file: {exc.strerror or exc}")) from None
    except UnicodeDecodeError as exc:
        raise InputError(Problem(source, "", f"not a readable CSV file: {exc}")) from None
    reports: list[Report] = []
    statics: dict[int, Static] = {}
    skipped: Counter[str] = Counter()
    rows = 0
    try:
        reader = csv.reader(text.splitlines())
        header = [h.strip().lstrip("#").strip().lower() for h in next(reader, [])]
        where = {key: next((header.index(n) for n in names if n in header), None) for key, names in COLUMNS.items()}
        missing = [k for k in REQUIRED if where[k] is None]
        if missing:
            raise InputError(Problem(source, "", f"no column for {', '.join(missing)}; expected a header such as "
                                                 "MMSI,BaseDateTime,LAT,LON,SOG,COG (see docs/ais.md)"))
        for row in reader:
            rows += 1

            def cell(key: str, row: list[str] = row) -> str | None:
                i = where[key]
                return row[i].strip() if i is not None and i < len(row) else None

            try:
                mmsi, time_s = int(cell("mmsi") or ""), _time(cell("time") or "")
            except ValueError:
                skipped["malformed row (MMSI or time)"] += 1
                continue
            lat, lon = _number(cell("lat")), _number(cell("lon"))
            sog, cog = _number(cell("sog")), _number(cell("cog"))
            problem = position_problem(lat, lon, sog, cog)
            if problem:
                skipped[problem] += 1
                continue
            reports.append(Report(mmsi, time_s, lat, lon, sog, cog, mmsi == own_mmsi))
            length, width = _number(cell("length")), _number(cell("width"))
            if mmsi not in statics or statics[mmsi].length_m is None:
                statics[mmsi] = Static(cell("name") or "", length if length > 0 else None,
                                       width if width > 0 else None)
    except csv.Error as exc:
        raise InputError(Problem(source, "", f"not a readable CSV file: {exc}")) from None
    return reports, statics, skipped, rows
