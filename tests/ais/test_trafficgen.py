"""A maritime-schema TrafficSituation of the project's own imports, validates and runs."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

from colav_explain.errors import InputError
from colav_explain.scenario.trafficgen import import_trafficgen

SITUATION = Path(__file__).resolve().parents[1] / "data" / "trafficgen-situation.json"


def test_a_traffic_situation_imports_validates_and_runs(cli, tmp_path):
    out = tmp_path / "situation.yaml"
    done = cli("import", "trafficgen", str(SITUATION), "--out", str(out), "--duration", "300")
    assert done.returncode == 0, done.stderr
    assert "own ship and 2 targets" in done.stdout and "target_ship_2: no dimensions" in done.stdout
    doc = yaml.safe_load(out.read_text(encoding="utf-8"))
    head_on, crossing = doc["targets"]
    assert head_on["route"]["speeds_mps"] == [pytest.approx(12.0 * 1852 / 3600)]
    assert (head_on["length_m"], head_on["width_m"]) == (50.0, 10.0)
    assert crossing["course_deg"] == 270.0 and crossing["speed_mps"] == pytest.approx(10.0 * 1852 / 3600)
    assert doc["own_ship"]["model"] == "telemetron" and doc["duration_s"] == 300.0
    assert cli("validate", str(out)).returncode == 0
    ran = cli("run", str(out))
    assert ran.returncode == 0, ran.stderr
    assert "head-on (Rule 14)" in ran.stdout and "starboard" in ran.stdout


def test_the_own_route_and_positions_come_from_latitude_longitude(tmp_path):
    doc = import_trafficgen(SITUATION, "s").document
    assert doc["origin"] == {"lat_deg": 58.763449, "lon_deg": 10.490654}
    assert doc["own_ship"]["route"]["waypoints_deg"][1] == [58.83, 10.490654]
    assert doc["targets"][0]["route"]["waypoints_deg"][0] == [58.7904, 10.4912]


@pytest.mark.parametrize(("change", "key_path"), [
    (lambda d: d["ownShip"]["initial"].pop("sog"), "ownShip.initial.sog"),
    (lambda d: d["targetShips"][1]["initial"]["position"].update(lat=123.0), "targetShips[1].initial.position.lat"),
    (lambda d: d.pop("ownShip"), "ownShip"),
])
def test_bad_situations_name_the_key(change, key_path, tmp_path):
    data = json.loads(SITUATION.read_text(encoding="utf-8"))
    change(data)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    with pytest.raises(InputError) as err:
        import_trafficgen(path, "bad")
    assert [p.key_path for p in err.value.problems] == [key_path]
