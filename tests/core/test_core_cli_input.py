"""Bad input through the real CLI: exit code 2, no traceback, the file, the key path and what was expected."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
import yaml

from colav_explain.scenario import library

GOOD = """\
format_version: 1
id: {id}
title: Head-on test
description: a copy of trial 1
duration_s: 400
time_step_s: 0.5
own_ship:
  model: telemetron
  position_m: [0.0, 0.0]
  course_deg: 0.0
  speed_mps: 8.0
  route:
    waypoints_m: [[0.0, 0.0], [5000.0, 0.0]]
    speed_mps: 8.0
targets:
  - id: TS1
    position_m: [3000.0, 30.0]
    course_deg: 180.0
    speed_mps: 8.0
    length_m: 8.45
    width_m: 2.71
"""


def good_doc(name: str) -> dict:
    return yaml.safe_load(GOOD.format(id=name))


def write(tmp_path: Path, name: str, text: str, suffix: str = ".yaml") -> Path:
    path = tmp_path / f"{name}{suffix}"
    path.write_text(text, encoding="utf-8")
    return path


def edit(name: str, change) -> str:
    doc = good_doc(name)
    change(doc)
    return yaml.safe_dump(doc, sort_keys=False)


def assert_input_error(result, path: str, key_path: str, expected: str):
    assert result.returncode == 2, (result.returncode, result.stdout, result.stderr)
    err = result.stderr
    assert "Traceback" not in err and "internal error" not in err, err
    assert path in err, err
    if key_path:
        assert re.search(rf"(^|\s){re.escape(key_path)}:", err, re.M), err
    assert expected.lower() in err.lower(), err


def _set(path: str, value):
    def change(doc):
        keys = re.findall(r"[^.\[\]]+", path)
        node = doc
        for k in keys[:-1]:
            node = node[int(k)] if k.isdigit() else node[k]
        last = keys[-1]
        if last.isdigit():
            node[int(last)] = value
        else:
            node[last] = value
    return change


def _add_target(doc):
    doc["targets"].append({"id": "TS1", "position_m": [2000.0, 30.0], "course_deg": 180.0, "speed_mps": 8.0})


YAML_CASES = {
    # name: (edit, key path, what was expected)
    "speed-as-word": (_set("own_ship.speed_mps", "fast"), "own_ship.speed_mps", "valid number"),
    "speed-as-numeric-string": (_set("own_ship.speed_mps", "8.0"), "own_ship.speed_mps", "number"),
    "course-as-boolean": (_set("own_ship.course_deg", True), "own_ship.course_deg", "number"),
    "speed-nan": (_set("own_ship.speed_mps", float("nan")), "own_ship.speed_mps", "finite"),
    "duration-inf": (_set("duration_s", float("inf")), "duration_s", "finite"),
    "waypoint-minus-inf": (_set("own_ship.route.waypoints_m", [[0.0, 0.0], [float("-inf"), 0.0]]),
                           "own_ship.route.waypoints_m[1][0]", "finite"),
    "negative-target-speed": (_set("targets[0].speed_mps", -1.0), "targets[0].speed_mps", "greater than or equal to 0"),
    "negative-route-speed": (_set("own_ship.route.speed_mps", -8.0), "own_ship.route.speed_mps", "greater than 0"),
    "negative-duration": (_set("duration_s", -400), "duration_s", "greater than 0"),
    "zero-time-step": (_set("time_step_s", 0), "time_step_s", "greater than or equal to 0.01"),
    "one-waypoint": (_set("own_ship.route.waypoints_m", [[0.0, 0.0]]), "own_ship.route.waypoints_m", "at least 2"),
    "repeated-waypoint": (_set("own_ship.route.waypoints_m", [[0.0, 0.0], [0.0, 0.0], [10.0, 0.0]]),
                          "own_ship.route.waypoints_m[1]", "at least 1 m"),
    "duplicate-target-ids": (_add_target, "targets[1].id", "unique"),
    "target-on-own-ship": (_set("targets[0].position_m", [2.0, 1.0]), "targets[0].position_m", "clear of the own ship"),
    "unknown-top-level-key": (_set("colour", "red"), "colour", "unknown key"),
    "unknown-nested-key": (_set("own_ship.route.wind_mps", 3.0), "own_ship.route.wind_mps", "unknown key"),
    "unknown-target-key": (_set("targets[0].mmsi", 257000000), "targets[0].mmsi", "unknown key"),
    "missing-key": (lambda d: d.pop("duration_s"), "duration_s", "missing"),
    "unknown-vessel-model": (_set("own_ship.model", "submarine"), "own_ship.model", "telemetron"),
    "unknown-planner-parameter": (_set("planner", {"d_safety_m": 100.0}), "planner.d_safety_m",
                                  "unknown planner parameter"),
    "planner-parameter-wrong-type": (_set("planner", {"kappa": "high"}), "planner.kappa", "expected a number"),
    "planner-parameter-nan": (_set("planner", {"kappa": float("nan")}), "planner.kappa", "finite"),
    "planner-parameter-negative": (_set("planner", {"d_safe_m": -5.0}), "planner.d_safe_m", "positive"),
    "time-step-not-dividing-period": (_set("time_step_s", 3.0), "time_step_s", "divides the planner period"),
    "time-step-longer-than-duration": (_set("duration_s", 0.2), "time_step_s", "duration_s"),
    "wrong-format-version": (_set("format_version", 2), "format_version", "expected 1"),
    "id-not-matching-file-name": (_set("id", "something-else"), "id", "does not match the file name"),
    "bad-id-characters": (_set("id", "Bad Id!"), "id", "pattern"),
}


@pytest.mark.parametrize("case", list(YAML_CASES), ids=list(YAML_CASES))
def test_validate_rejects_bad_yaml(cli, tmp_path, case):
    change, key_path, expected = YAML_CASES[case]
    path = write(tmp_path, case, edit(case, change))
    assert_input_error(cli("validate", str(path)), str(path), key_path, expected)


@pytest.mark.parametrize("case", ["speed-as-word", "speed-nan", "unknown-vessel-model", "unknown-planner-parameter",
                                  "time-step-not-dividing-period", "duplicate-target-ids"])
def test_run_rejects_bad_yaml(cli, tmp_path, case):
    change, key_path, expected = YAML_CASES[case]
    path = write(tmp_path, case, edit(case, change))
    assert_input_error(cli("run", str(path)), str(path), key_path, expected)


def test_malformed_yaml(cli, tmp_path):
    path = write(tmp_path, "broken", "format_version: 1\nid: [unclosed\ntitle: x\n")
    result = cli("validate", str(path))
    assert_input_error(result, str(path), "", "malformed YAML")
    assert "line" in result.stderr


def test_malformed_json(cli, tmp_path):
    path = write(tmp_path, "broken", '{"format_version": 1, "id": "broken",', suffix=".json")
    result = cli("validate", str(path))
    assert_input_error(result, str(path), "", "malformed JSON")
    assert "line 1" in result.stderr


def test_json_nan_and_infinity(cli, tmp_path):
    doc = good_doc("nan-json")
    text = json.dumps(doc).replace('"speed_mps": 8.0, "route"', '"speed_mps": NaN, "route"')
    text = text.replace('"duration_s": 400', '"duration_s": Infinity')
    assert "NaN" in text and "Infinity" in text
    path = write(tmp_path, "nan-json", text, suffix=".json")
    result = cli("validate", str(path))
    assert_input_error(result, str(path), "own_ship.speed_mps", "finite")
    assert_input_error(result, str(path), "duration_s", "finite")


def test_good_json_file_validates(cli, tmp_path):
    path = write(tmp_path, "good-json", json.dumps(good_doc("good-json")), suffix=".json")
    result = cli("validate", str(path))
    assert result.returncode == 0, result.stderr


def test_list_at_top_level(cli, tmp_path):
    path = write(tmp_path, "a-list", "- 1\n- 2\n")
    assert_input_error(cli("validate", str(path)), str(path), "", "mapping")


def test_empty_file(cli, tmp_path):
    path = write(tmp_path, "empty", "")
    assert_input_error(cli("validate", str(path)), str(path), "", "mapping")


def test_missing_file(cli, tmp_path):
    path = tmp_path / "nowhere.yaml"
    assert_input_error(cli("validate", str(path)), str(path), "", "no such file")
    assert_input_error(cli("run", str(path)), str(path), "", "no such file")


def test_unknown_scenario_id_for_run(cli):
    result = cli("run", "no-such-scenario")
    assert_input_error(result, "no-such-scenario", "", "library ids")
    assert "trial-1-head-on" in result.stderr  # the message lists what would have been accepted


def test_wrong_suffix(cli, tmp_path):
    path = write(tmp_path, "scenario", GOOD.format(id="scenario"), suffix=".txt")
    assert_input_error(cli("validate", str(path)), str(path), "", ".yaml")


def test_validate_good_file_exits_0(cli, tmp_path):
    path = write(tmp_path, "good", GOOD.format(id="good"))
    result = cli("validate", str(path))
    assert result.returncode == 0, result.stderr
    assert f"{path}: ok" in result.stdout
    assert result.stderr == ""


def test_validate_the_whole_library(cli):
    files = [str(library.library_dir() / f"{sid}.yaml") for sid in library.list_ids()]
    result = cli("validate", *files)
    assert result.returncode == 0, result.stderr
    assert result.stdout.count(": ok") == len(files)


def test_validate_several_files_reports_every_problem(cli, tmp_path):
    good = write(tmp_path, "good", GOOD.format(id="good"))
    bad1 = write(tmp_path, "bad-one", edit("bad-one", _set("duration_s", -1)))

    def many(doc):  # three independent schema problems in one file
        doc["own_ship"]["speed_mps"] = float("nan")
        doc["targets"][0]["colour"] = "red"
        doc["time_step_s"] = 0

    bad2 = write(tmp_path, "bad-two", edit("bad-two", many))

    def semantic(doc):  # two semantic problems in one file
        _add_target(doc)
        doc["targets"][0]["position_m"] = [1.0, 1.0]

    bad3 = write(tmp_path, "bad-three", edit("bad-three", semantic))
    result = cli("validate", str(bad1), str(good), str(bad2), str(bad3))
    assert result.returncode == 2
    assert "Traceback" not in result.stderr
    assert f"{good}: ok" in result.stdout
    err = result.stderr
    assert f"{bad1}: duration_s:" in err
    assert f"{bad2}: own_ship.speed_mps:" in err
    assert f"{bad2}: targets[0].colour:" in err
    assert f"{bad2}: time_step_s:" in err
    assert f"{bad3}: targets[1].id:" in err
    assert f"{bad3}: targets[0].position_m:" in err


@pytest.mark.parametrize("planner", [{}, {"sample_step_s": 0.7}, {"horizon_s": 301.0}, {"prediction_step_s": 3.0},
                                     {"period_s": 2.5}])
def test_what_validate_accepts_run_can_run(cli, tmp_path, planner):
    # A file that validate calls ok must run (exit 0); otherwise both must reject it with exit 2.
    name = "params-" + re.sub(r"[^a-z0-9]+", "-", json.dumps(planner).lower()).strip("-") if planner else "params"
    doc = good_doc(name)
    doc["duration_s"] = 60
    if planner:
        doc["planner"] = planner
    path = write(tmp_path, name, yaml.safe_dump(doc, sort_keys=False))
    v = cli("validate", str(path))
    r = cli("run", str(path))
    assert "Traceback" not in v.stderr + r.stderr
    assert "internal error" not in r.stderr, r.stderr
    assert v.returncode in (0, 2) and r.returncode == v.returncode, (v.returncode, r.returncode, v.stderr, r.stderr)
