"""AIS CSV files in the MarineCadastre and Danish Maritime Authority layouts become scenarios."""

from __future__ import annotations

import math
from datetime import UTC, datetime, timedelta

import yaml

START = datetime(2023, 1, 1, 10, 0, 0, tzinfo=UTC)


def ships(times):
    """(mmsi, time, lat, lon, sog, cog, name, length, width) rows of an own ship and a crossing target."""
    rows = []
    for t in times:
        when = START + timedelta(seconds=t)
        rows.append((367000001, when, 33.70 + 7.5 * t * 0.5144 / 111_320, -118.27, 15.0, 0.0, "OWN", 10, 3))
        east = -7.0 * t * 0.5144 / (111_320 * math.cos(math.radians(33.71)))
        rows.append((367000002, when, 33.71, -118.25 + east, 14.0, 270.0, "CARGO ONE", 180, 30))
    return rows


def test_marinecadastre_layout(cli, tmp_path):
    path = tmp_path / "AIS_2023_01_01.csv"
    lines = ["MMSI,BaseDateTime,LAT,LON,SOG,COG,Heading,VesselName,IMO,CallSign,VesselType,Status,Length,Width,"
             "Draft,Cargo,TransceiverClass"]
    for mmsi, when, lat, lon, sog, cog, name, length, width in ships(range(0, 301, 10)):
        lines.append(f"{mmsi},{when:%Y-%m-%dT%H:%M:%S},{lat:.6f},{lon:.6f},{sog},{cog},{cog:.0f},{name},,,70,0,"
                     f"{length},{width},5.0,,A")
    lines += ["367000003,2023-01-01T10:00:00,91.0,181.0,0.0,0.0,511,NOWHERE,,,,,,,,,A",
              "367000004,not a time,33.7,-118.2,1.0,2.0,511,,,,,,,,,,A",
              "367000005,2023-01-01T10:00:00,33.72,-118.26,102.3,360.0,511,,,,,,,,,,B"]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    out = tmp_path / "la.yaml"
    done = cli("import", "ais-csv", str(path), "--own-mmsi", "367000001", "--out", str(out))
    assert done.returncode == 0, done.stderr
    assert "own ship and 1 targets" in done.stdout
    for reason in ("position not available", "malformed row (MMSI or time)", "speed or course not available"):
        assert f"skipped 1: {reason}" in done.stdout
    doc = yaml.safe_load(out.read_text(encoding="utf-8"))
    (cargo,) = doc["targets"]
    assert cargo["id"] == "CARGO ONE" and (cargo["length_m"], cargo["width_m"]) == (180.0, 30.0)
    assert len(cargo["track"]) == 31 and doc["duration_s"] == 300.0
    assert doc["own_ship"]["speed_mps"] == 15.0 * 1852 / 3600
    assert cli("validate", str(out)).returncode == 0


def test_danish_maritime_authority_layout(cli, tmp_path):
    path = tmp_path / "aisdk-2023-01-01.csv"
    lines = ["# Timestamp,Type of mobile,MMSI,Latitude,Longitude,Navigational status,ROT,SOG,COG,Heading,IMO,"
             "Callsign,Name,Ship type,Cargo type,Width,Length,Type of position fixing device,Draught,Destination,"
             "ETA,Data source type,A,B,C,D"]
    for mmsi, when, lat, lon, sog, cog, name, length, width in ships(range(0, 121, 10)):
        lines.append(f"{when:%d/%m/%Y %H:%M:%S},Class A,{mmsi},{lat:.6f},{lon:.6f},Under way using engine,0.0,"
                     f"{sog},{cog},{cog:.0f},Unknown,XX,{name},Cargo,,{width},{length},GPS,5.0,X,,AIS,1,1,1,1")
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    out = tmp_path / "dk.yaml"
    done = cli("import", "ais-csv", str(path), "--own-mmsi", "367000001", "--out", str(out),
               "--at", "2023-01-01T10:00:30Z")
    assert done.returncode == 0, done.stderr
    doc = yaml.safe_load(out.read_text(encoding="utf-8"))
    assert doc["duration_s"] == 90.0
    assert doc["targets"][0]["track"][0]["time_s"] == 0.0


def test_a_csv_without_the_needed_columns_is_an_input_error(cli, tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("ship,when\n1,2\n", encoding="utf-8")
    done = cli("import", "ais-csv", str(path), "--own-mmsi", "1", "--out", str(tmp_path / "x.yaml"))
    assert done.returncode == 2 and "no column for mmsi, time, lat, lon, sog, cog" in done.stderr
