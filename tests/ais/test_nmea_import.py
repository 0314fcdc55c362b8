"""NMEA decoding against published oracles; what is skipped is counted; fuzzed input never crashes the import."""

from __future__ import annotations

import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pyais.encode import encode_dict

from colav_explain.errors import InputError
from colav_explain.scenario.ais import Static, decode_lines, nmea_checksum
from colav_explain.scenario.io import parse_scenario
from colav_explain.scenario.picture import PictureOptions, build_picture

# pyais README / test suite: a two-part type 5 of the pilot vessel P/V_GOLDEN_GATE, 14 + 7 m by 4 + 2 m.
GOLDEN_GATE = ["!AIVDM,2,1,4,A,55O0W7`00001L@gCWGA2uItLth@DqtL5@F22220j1h742t0Ht0000000,0*08",
               "!AIVDM,2,2,4,A,000000000000000,2*20"]
T0 = 1_735_689_600


def tagged(sentence, unix_s):
    tag = f"c:{unix_s}"
    return f"\\{tag}*{nmea_checksum(tag)}\\{sentence}"


def vdm(data, unix_s=T0):
    return [tagged(s, unix_s) for s in encode_dict(data, talker_id="AI", sentence_type="VDM")]


def position(mmsi, unix_s, lat, lon, sog_kn, cog_deg, own=False, kind=1):
    data = {"type": kind, "mmsi": mmsi, "lat": lat, "lon": lon, "speed": sog_kn + 0.05, "course": cog_deg + 0.05,
            "heading": round(cog_deg) % 360, "second": unix_s % 60}
    return [tagged(s, unix_s) for s in encode_dict(data, talker_id="AI", sentence_type="VDO" if own else "VDM")]


def straight(mmsi, lat, lon, sog_kn, cog_deg, times, own=False, kind=1):
    """Reports of a ship sailing a straight line (small-distance flat-earth steps, enough for a test input)."""
    out = []
    for t in times:
        d_m = sog_kn * 1852 / 3600 * t
        dlat = d_m * math.cos(math.radians(cog_deg)) / 111_320.0
        dlon = d_m * math.sin(math.radians(cog_deg)) / (111_320.0 * math.cos(math.radians(lat)))
        out += position(mmsi, T0 + t, lat + dlat, lon + dlon, sog_kn, cog_deg, own, kind)
    return out


def static5(mmsi, name, bow, stern, port, starboard, own=False):
    data = {"type": 5, "mmsi": mmsi, "shipname": name, "to_bow": bow, "to_stern": stern, "to_port": port,
            "to_starboard": starboard}
    return [tagged(s, T0) for s in encode_dict(data, talker_id="AI", sentence_type="VDO" if own else "VDM",
                                               seq_id=1)]


TIMES = list(range(0, 121, 10))
OWN = static5(257000001, "OWN", 4, 4, 1, 2, own=True) + straight(257000001, 63.44, 10.40, 15.0, 0.0, TIMES, own=True)
TARGET = static5(257000002, "FERRY", 60, 40, 8, 8) + straight(257000002, 63.47, 10.402, 15.0, 180.0, TIMES)


def picture_of(lines, **options):
    d = decode_lines(lines)
    picture = build_picture(d.reports, d.statics, d.route_deg, PictureOptions(scenario_id="imported", **options))
    picture.skipped.update(d.skipped)
    return picture


def test_checksums_match_published_sentences():
    assert nmea_checksum("AIVDM,1,1,,B,15M67FC000G?ufbE`FepT@3n00Sa,0") == "5C"
    assert nmea_checksum("s:2573135,c:1671620143") == "0B"  # a GPSD-documented tag block


def test_two_part_type_5_gives_name_and_dimensions():
    assert decode_lines(GOLDEN_GATE).statics[368060190] == Static("P/V_GOLDEN_GATE", 21.0, 6.0)


def test_class_b_types_18_19_and_24_give_positions_and_dimensions():
    lines = list(OWN)
    lines += straight(338000001, 63.46, 10.45, 6.0, 270.0, TIMES, kind=18)
    lines += vdm({"type": 24, "mmsi": 338000001, "partno": 0, "shipname": "SAILOR"})
    lines += vdm({"type": 24, "mmsi": 338000001, "partno": 1, "to_bow": 6, "to_stern": 6, "to_port": 2,
                  "to_starboard": 2})
    lines += vdm({"type": 19, "mmsi": 338000002, "lat": 63.43, "lon": 10.43, "speed": 5.05, "course": 300.05,
                  "shipname": "TUG", "to_bow": 10, "to_stern": 5, "to_port": 3, "to_starboard": 3})
    doc = picture_of(lines).document
    by_id = {t["id"]: t for t in doc["targets"]}
    assert (by_id["SAILOR"]["length_m"], by_id["SAILOR"]["width_m"]) == (12.0, 4.0)
    assert len(by_id["SAILOR"]["track"]) == len(TIMES)
    assert by_id["TUG"]["length_m"] == 15.0 and by_id["TUG"]["speed_mps"] == pytest.approx(5.0 * 1852 / 3600)
    assert doc["own_ship"]["model"] == "telemetron"
    parse_scenario(doc, "imported.yaml")


def test_a_clean_recording_becomes_a_scenario_with_tracks_and_static_data():
    picture = picture_of(OWN + TARGET)
    doc = picture.document
    assert not picture.skipped
    (ferry,) = doc["targets"]
    assert ferry["id"] == "FERRY" and (ferry["length_m"], ferry["width_m"]) == (100.0, 16.0)
    assert [p["time_s"] for p in ferry["track"]] == [float(t) for t in TIMES]
    assert doc["duration_s"] == 120.0
    assert any("no route" in n for n in picture.notes)
    scenario = parse_scenario(doc, "imported.yaml")
    assert scenario.own_ship.speed_mps == pytest.approx(15.0 * 1852 / 3600)


def test_every_kind_of_bad_line_is_counted_and_skipped():
    good = OWN + TARGET
    body = good[3].split("\\")[2]
    bad_checksum = good[3][:-1] + ("0" if good[3][-1] != "0" else "1")
    type4 = vdm({"type": 4, "mmsi": 2570001, "lat": 63.0, "lon": 10.0})[0]
    orphan = tagged(GOLDEN_GATE[1], T0)
    no_time = body
    no_position = position(257000009, T0, 91.0, 181.0, 1.0, 10.0)[0]
    not_available_sog = vdm({"type": 1, "mmsi": 257000010, "lat": 63.45, "lon": 10.41, "speed": 102.35,
                             "course": 10.05})[0]
    jump = position(257000002, T0 + 125, 64.5, 10.40, 15.0, 180.0)[0]
    stale = position(257000011, T0 - 400, 63.45, 10.42, 5.0, 90.0)[0]
    later = position(257000012, T0 + 50, 63.45, 10.42, 5.0, 90.0)[0]
    lines = [*good, bad_checksum, type4, orphan, no_time, no_position, not_available_sog, jump, stale, later,
             "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47", "garbage \x00\xff", "",
             "\\c:1*00\\" + body]
    picture = picture_of(lines, at_unix_s=float(T0))
    assert picture.skipped == {
        "bad checksum": 1, "unsupported message type 4": 1, "out-of-order fragment": 1,
        "position without a time (no tag block)": 1, "position not available": 1,
        "speed or course not available": 1, "impossible jump from the previous report": 1,
        "stale ship (last report older than the maximum age)": 1, "ship first seen after the start": 1,
        "not an AIS or route sentence": 2, "bad tag-block checksum": 1}
    assert [t["id"] for t in picture.document["targets"]] == ["FERRY"]


def test_own_ship_by_mmsi_when_there_is_no_aivdo():
    as_vdm = [line.replace("AIVDO", "AIVDM") for line in OWN]
    fixed = []
    for line in as_vdm:
        tag, sentence = line[1:].split("\\", 1)
        body = sentence[1:].rsplit("*", 1)[0]
        fixed.append(f"\\{tag}\\!{body}*{nmea_checksum(body)}")
    with pytest.raises(InputError, match="no AIVDO report"):
        picture_of(fixed + TARGET)
    doc = picture_of(fixed + TARGET, own_mmsi=257000001).document
    assert [t["id"] for t in doc["targets"]] == ["FERRY"]


def mutate(line, data):
    kind = data.draw(st.sampled_from(["flip", "truncate", "checksum", "random", "insert"]))
    raw = bytearray(line.encode())
    if kind == "flip" and raw:
        i = data.draw(st.integers(0, len(raw) - 1))
        raw[i] ^= 1 << data.draw(st.integers(0, 7))
    elif kind == "truncate":
        raw = raw[:data.draw(st.integers(0, len(raw)))]
    elif kind == "checksum":
        raw = raw[:-2] + data.draw(st.binary(min_size=2, max_size=2))
    elif kind == "random":
        raw = bytearray(data.draw(st.binary(max_size=120)))
    else:
        i = data.draw(st.integers(0, len(raw)))
        raw[i:i] = data.draw(st.binary(min_size=1, max_size=8))
    return bytes(raw)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_fuzzed_nmea_never_crashes_the_import(data):
    lines = [line.encode() for line in OWN + TARGET + GOLDEN_GATE]
    for _ in range(data.draw(st.integers(1, 12))):
        i = data.draw(st.integers(0, len(lines) - 1))
        lines[i] = mutate(lines[i].decode("ascii", "replace"), data)
    decoded = decode_lines(lines)
    try:
        picture = build_picture(decoded.reports, decoded.statics, decoded.route_deg, PictureOptions())
        scenario = parse_scenario(picture.document, "<fuzz>")
    except InputError as exc:  # a reason the user can read, never another exception
        assert exc.problems
    else:
        assert scenario.own_ship.model in ("telemetron", "ferry")
