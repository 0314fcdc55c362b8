"""The real ``colav-explain export nmea`` / ``import nmea`` commands: files, summaries, exit codes."""

from __future__ import annotations

import pytest
import yaml

from colav_explain.scenario.geo import GeoFrame
from colav_explain.scenario.library import load


def test_export_then_import_with_the_cli(cli, tmp_path):
    nmea, out = tmp_path / "t1.nmea", tmp_path / "t1-ais.yaml"
    done = cli("export", "nmea", "trial-1-head-on", "--out", str(nmea), "--interval", "10")
    assert done.returncode == 0, done.stderr
    lines = nmea.read_text(encoding="ascii").splitlines()
    assert lines[0].split("\\")[2].startswith("$ECWPL") and any("!AIVDO" in x for x in lines)
    times = [int(x.split("c:")[1].split(",")[0]) for x in lines]
    assert times == sorted(times) and times[-1] - times[0] == load("trial-1-head-on").duration_s
    done = cli("import", "nmea", str(nmea), "--out", str(out), "--route-speed-kn", "15.5508")
    assert done.returncode == 0, done.stderr
    assert "own ship and 1 targets" in done.stdout and "telemetron" in done.stdout
    doc = yaml.safe_load(out.read_text(encoding="utf-8"))
    assert doc["id"] == "t1-ais" and doc["targets"][0]["id"] == "TS1"
    assert cli("validate", str(out)).returncode == 0
    ran, original = cli("run", str(out)), cli("run", "trial-1-head-on")
    assert ran.returncode == 0 and original.returncode == 0
    first = [x for x in original.stdout.splitlines() if "first manoeuvre" in x]
    assert len(first) == 1 and first[0] in ran.stdout.splitlines()


def test_import_reports_bad_input_with_exit_2(cli, tmp_path):
    junk = tmp_path / "junk.nmea"
    junk.write_bytes(b"\x00\xff garbage\n!AIVDM,1,1,,A,13n30V@02LPgicbTCn;JS8L1P000,0*FF\n")
    done = cli("import", "nmea", str(junk), "--out", str(tmp_path / "x.yaml"))
    assert done.returncode == 2
    assert "no usable AIS position report" in done.stderr and "bad checksum" in done.stderr
    assert "Traceback" not in done.stderr
    missing = cli("import", "nmea", str(tmp_path / "none.nmea"), "--out", str(tmp_path / "x.yaml"))
    assert missing.returncode == 2 and "cannot read the file" in missing.stderr
    nmea = tmp_path / "t.nmea"
    assert cli("export", "nmea", "trial-1-head-on", "--out", str(nmea)).returncode == 0
    bad_at = cli("import", "nmea", str(nmea), "--out", str(tmp_path / "x.yaml"), "--at", "yesterday")
    assert bad_at.returncode == 2 and "--at" in bad_at.stderr
    early = cli("import", "nmea", str(nmea), "--out", str(tmp_path / "x.yaml"), "--at", "2020-01-01T00:00:00Z")
    assert early.returncode == 2 and "no report at or shortly before" in early.stderr
    bad_interval = cli("export", "nmea", "trial-1-head-on", "--out", str(nmea), "--interval", "0")
    assert bad_interval.returncode == 2 and "--interval" in bad_interval.stderr


def test_export_a_run_document(cli, tmp_path):
    run_json, nmea = tmp_path / "run.json", tmp_path / "run.nmea"
    assert cli("run", "trial-2-crossing", "--json", str(run_json)).returncode == 0
    done = cli("export", "nmea", str(run_json), "--out", str(nmea), "--origin", "59.9,10.7",
               "--start", "2026-05-01T12:00:00Z")
    assert done.returncode == 0, done.stderr
    first = nmea.read_text(encoding="ascii").splitlines()[0]
    north_m, east_m = load("trial-2-crossing").own_ship.route.waypoints_m[0]
    lat_deg, lon_deg = GeoFrame(59.9, 10.7).to_geo(north_m, east_m)
    assert lon_deg == pytest.approx(10.7) and -1600 / 1850 < (lat_deg - 59.9) * 60 < -1600 / 1860  # ~1 855 m per minute
    assert "c:1777636800" in first and f"{int(lat_deg)}{(lat_deg % 1) * 60:09.6f},N" in first
