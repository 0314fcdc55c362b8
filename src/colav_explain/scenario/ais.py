r"""NMEA 0183 lines → AIS reports (pyais): positions, static data and the own ship's route.

Reads AIVDM/AIVDO sentences (message types 1/2/3, 5, 18, 19, 24, multi-part re-assembled), optional NMEA 4.10
tag blocks (``\c:<unix time>,...*hh\``, the time of each report) and the chart plotter's ``WPL``/``RTE``
sentences (the own ship's route). Nothing here raises on bad input: every line that cannot be used is counted
under a reason in :attr:`Decoded.skipped` and left out.
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass, field
from functools import reduce
from typing import Any

from pyais.messages import AISSentence

POSITION_TYPES = frozenset({1, 2, 3, 18, 19})
"""Message types that carry a position report."""
STATIC_TYPES = frozenset({5, 19, 24})
"""Message types that carry a name or dimensions."""
SUPPORTED_TYPES = POSITION_TYPES | STATIC_TYPES
SOG_NOT_AVAILABLE_KN = 102.3
COG_NOT_AVAILABLE_DEG = 360.0
HEADING_NOT_AVAILABLE_DEG = 511


@dataclass(frozen=True, slots=True)
class Report:
    """One AIS position report, in the units AIS gives (degrees, knots)."""

    mmsi: int
    time_s: float
    """UNIX time of the report (from its tag block)."""
    lat_deg: float
    lon_deg: float
    sog_kn: float
    cog_deg: float
    """Course over ground, degrees from true north."""
    own: bool
    """Sent as AIVDO (the own ship's transponder)."""


@dataclass(frozen=True, slots=True)
class Static:
    """Static data of one vessel: name and hull dimensions (metres, from the AIS dimension fields)."""

    name: str = ""
    length_m: float | None = None
    width_m: float | None = None


@dataclass
class Decoded:
    """What a stream of NMEA lines gave: reports in arrival order, static data, route, skip counts."""

    reports: list[Report] = field(default_factory=list)
    statics: dict[int, Static] = field(default_factory=dict)
    route_deg: list[tuple[float, float]] = field(default_factory=list)
    """The own ship's route from the last complete ``RTE`` (its ``WPL`` waypoints), [(lat, lon)]."""
    skipped: Counter[str] = field(default_factory=Counter)
    sentences: int = 0
    _fragments: dict[tuple[object, ...], list[AISSentence]] = field(default_factory=dict)
    _fragment_time: dict[tuple[object, ...], float | None] = field(default_factory=dict)
    _waypoints: dict[str, tuple[float, float]] = field(default_factory=dict)


def _xor(text: str) -> int:
    return reduce(lambda acc, ch: acc ^ ord(ch), text, 0)


def nmea_checksum(body: str) -> str:
    """The two hex digits of the NMEA checksum of ``body`` (the text between the start character and ``*``)."""
    return f"{_xor(body):02X}"


def _checked(body_and_sum: str) -> str | None:
    """``body`` of ``body*hh`` if the checksum is right, else None."""
    body, star, given = body_and_sum.rpartition("*")
    if not star or len(given.strip()) != 2:
        return None
    return body if nmea_checksum(body) == given.strip().upper() else None


def _tag_time(tag: str) -> tuple[float | None, str | None]:
    """(time, problem) of a tag block's contents ``c:...,s:...*hh``."""
    body = _checked(tag)
    if body is None:
        return None, "bad tag-block checksum"
    for item in body.split(","):
        key, _, value = item.partition(":")
        if key == "c":
            try:
                stamp = float(value)
            except ValueError:
                return None, "malformed tag-block time"
            if not math.isfinite(stamp) or stamp < 0:
                return None, "malformed tag-block time"
            return (stamp / 1000.0 if stamp > 1e11 else stamp), None
    return None, None


def _lat_lon(value: str, hemisphere: str, degree_digits: int) -> float | None:
    if len(value) <= degree_digits or hemisphere not in ("N", "S", "E", "W"):
        return None
    try:
        degrees, minutes = int(value[:degree_digits]), float(value[degree_digits:])
    except ValueError:
        return None
    out = degrees + minutes / 60.0
    return -out if hemisphere in ("S", "W") else out


def _route_sentence(body: str, decoded: Decoded) -> None:
    """A checked ``xxWPL`` or ``xxRTE`` body: remember waypoints; a complete route replaces the last one."""
    fields = body.split(",")
    kind = fields[0][2:]
    if kind == "WPL" and len(fields) >= 6:
        lat, lon = _lat_lon(fields[1], fields[2], 2), _lat_lon(fields[3], fields[4], 3)
        if lat is None or lon is None or abs(lat) > 90 or abs(lon) > 180:
            decoded.skipped["malformed WPL waypoint"] += 1
            return
        decoded._waypoints[fields[5]] = (lat, lon)
    elif kind == "RTE" and len(fields) >= 5 and fields[1] == "1" and fields[2] == "1":
        names = [n for n in fields[5:] if n]
        if len(names) < 2 or any(n not in decoded._waypoints for n in names):
            decoded.skipped["RTE with unknown waypoints"] += 1
            return
        decoded.route_deg = [decoded._waypoints[n] for n in names]
    else:
        decoded.skipped["unsupported route sentence"] += 1


def position_problem(lat: float, lon: float, sog_kn: float, cog_deg: float) -> str | None:
    """Why a reported position cannot be used (AIS "not available" values, out of range), or None."""
    values = (lat, lon, sog_kn, cog_deg)
    if not all(math.isfinite(v) for v in values):
        return "speed or course not available" if all(math.isfinite(v) for v in values[:2]) else \
            "position not available"
    if abs(lat - 91.0) < 1e-6 or abs(lon - 181.0) < 1e-6:
        return "position not available"
    if not (-90.0 <= lat <= 90.0 and -180.0 <= lon <= 180.0):
        return "impossible position"
    if sog_kn >= SOG_NOT_AVAILABLE_KN - 1e-6 or abs(cog_deg - COG_NOT_AVAILABLE_DEG) < 1e-6:
        return "speed or course not available"
    if not 0.0 <= cog_deg < COG_NOT_AVAILABLE_DEG or sog_kn < 0.0:
        return "impossible course" if sog_kn >= 0.0 else "impossible speed"
    return None


def _message(sentence: AISSentence, time_s: float | None, decoded: Decoded) -> None:
    try:
        msg: Any = sentence.decode()
    except Exception:  # pyais raises many kinds on a corrupt payload; a bad payload must not stop the import
        decoded.skipped["undecodable payload"] += 1
        return
    kind = int(getattr(msg, "msg_type", -1))
    if kind not in SUPPORTED_TYPES:
        decoded.skipped[f"unsupported message type {kind}"] += 1
        return
    mmsi = int(msg.mmsi)
    if kind in STATIC_TYPES:
        _static(msg, kind, mmsi, decoded)
    if kind not in POSITION_TYPES:
        return
    if time_s is None:
        decoded.skipped["position without a time (no tag block)"] += 1
        return
    lat, lon, sog, cog = float(msg.lat), float(msg.lon), float(msg.speed), float(msg.course)
    problem = position_problem(lat, lon, sog, cog)
    if problem:
        decoded.skipped[problem] += 1
    else:
        decoded.reports.append(Report(mmsi, time_s, lat, lon, sog, cog, sentence.type == "VDO"))


def _static(msg: object, kind: int, mmsi: int, decoded: Decoded) -> None:
    old = decoded.statics.get(mmsi, Static())
    name = str(getattr(msg, "shipname", "") or "").strip(" @") or old.name
    bow, stern = int(getattr(msg, "to_bow", 0) or 0), int(getattr(msg, "to_stern", 0) or 0)
    port, starboard = int(getattr(msg, "to_port", 0) or 0), int(getattr(msg, "to_starboard", 0) or 0)
    has_dims = kind != 24 or int(getattr(msg, "partno", 0)) == 1
    length = float(bow + stern) if has_dims and bow + stern > 0 else old.length_m
    width = float(port + starboard) if has_dims and port + starboard > 0 else old.width_m
    decoded.statics[mmsi] = Static(name, length, width)


def _ais_sentence(raw: str, time_s: float | None, decoded: Decoded) -> None:
    try:
        sentence = AISSentence(raw.encode("ascii"))
    except Exception:  # malformed fields, bad fragment counts, non-ASCII: pyais raises several kinds
        decoded.skipped["malformed AIS sentence"] += 1
        return
    if not sentence.is_valid:
        decoded.skipped["bad checksum"] += 1
        return
    if sentence.frag_cnt == 1:
        _message(sentence, time_s, decoded)
        return
    slot = (sentence.seq_id, sentence.channel, sentence.type, sentence.frag_cnt)
    parts = decoded._fragments.get(slot, [])
    if sentence.frag_num == 1:
        if parts:
            decoded.skipped["incomplete multi-part message"] += 1
        parts = [sentence]
        decoded._fragment_time[slot] = time_s
    elif parts and sentence.frag_num == len(parts) + 1:
        parts.append(sentence)
    else:
        decoded.skipped["out-of-order fragment"] += 1
        return
    if len(parts) < sentence.frag_cnt:
        decoded._fragments[slot] = parts
        return
    decoded._fragments.pop(slot, None)
    _message(AISSentence.assemble_from_iterable(parts), decoded._fragment_time.pop(slot, None), decoded)


def feed(decoded: Decoded, line: str | bytes, receive_time_s: float | None = None) -> None:
    """Decode one line into ``decoded``; ``receive_time_s`` dates reports without a tag-block time (live)."""
    text = line.decode("ascii", errors="replace") if isinstance(line, bytes) else line
    text = text.strip()
    if not text:
        return
    decoded.sentences += 1
    time_s = receive_time_s
    if text.startswith("\\"):
        tag, sep, text = text[1:].partition("\\")
        if not sep:
            decoded.skipped["unterminated tag block"] += 1
            return
        tag_time, problem = _tag_time(tag)
        if problem:
            decoded.skipped[problem] += 1
            return
        time_s = tag_time if tag_time is not None else time_s
    if text[:1] == "!" and text[3:6] in ("VDM", "VDO"):
        _ais_sentence(text, time_s, decoded)
    elif text[:1] == "$" and text[3:6] in ("WPL", "RTE"):
        body = _checked(text[1:])
        if body is None:
            decoded.skipped["bad checksum"] += 1
        else:
            _route_sentence(body, decoded)
    else:
        decoded.skipped["not an AIS or route sentence"] += 1


def decode_lines(lines: Iterable[str | bytes]) -> Decoded:
    """Decode every line; multi-part messages still incomplete at the end are counted as skipped."""
    decoded = Decoded()
    for line in lines:
        feed(decoded, line)
    decoded.skipped["incomplete multi-part message"] += len(decoded._fragments)
    decoded.skipped = +decoded.skipped
    return decoded
