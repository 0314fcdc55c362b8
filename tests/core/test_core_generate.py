"""The encounter generator (scenario/generate.py) and its CLI: valid, reproducible, the intended situation."""

from __future__ import annotations

import math

import pytest
import yaml

from colav_explain.errors import ScenarioError
from colav_explain.planner import encounter as enc
from colav_explain.planner.params import SbmpcParams
from colav_explain.scenario.generate import KINDS, generate
from colav_explain.scenario.io import load_scenario_file, parse_scenario
from colav_explain.sim.world import initial_world, observe

SITUATION = {"head-on": enc.HEAD_ON, "crossing-give-way": enc.CROSSING_GIVE_WAY,
             "crossing-stand-on": enc.CROSSING_STAND_ON, "overtaking": enc.OVERTAKING, "overtaken": enc.OVERTAKEN}


def _start_situations(doc):
    obs = observe(initial_world(parse_scenario(doc, f"{doc['id']}.yaml")))
    own, tg = obs.own, obs.targets
    e = enc.classify(own.north_m, own.east_m, own.course_rad, own.speed_mps, tg.north_m, tg.east_m, tg.course_rad,
                     tg.speed_mps, SbmpcParams())
    return e


@pytest.mark.parametrize("vessel", ["telemetron", "ferry"])
@pytest.mark.parametrize("kind", KINDS)
def test_generated_encounters_are_collision_courses_of_the_intended_kind(kind, vessel):
    docs = generate(kind, 5, seed=3, vessel=vessel)
    assert len({d["id"] for d in docs}) == 5
    for doc in docs:
        e = _start_situations(doc)
        n = len(doc["targets"])
        assert (2 <= n <= 5) if kind == "multi" else n == 1
        if kind != "multi":
            assert e.situation.tolist() == [SITUATION[kind]], doc["id"]
            assert f"intended kind: {kind}" in doc["description"]
        # on a collision course: the straight-line CPA is within the sideways miss of the meeting point (plus
        # the hulls), the TCPA positive
        assert e.cpa_m[0] < 0.3 * (150.0 if vessel == "telemetron" else 400.0) + 1.0 + 200.0
        assert e.tcpa_s[0] > 0.0
        for t in doc["targets"]:
            assert 8.0 <= t["length_m"] <= 200.0


def test_same_seed_same_documents_other_seed_other_documents():
    assert generate("multi", 4, seed=11) == generate("multi", 4, seed=11)
    assert generate("multi", 4, seed=11) != generate("multi", 4, seed=12)


def test_encounters_are_rotated_and_shifted():
    docs = generate("head-on", 20, seed=5)
    courses = [d["own_ship"]["course_deg"] for d in docs]
    starts = [d["own_ship"]["position_m"] for d in docs]
    assert max(courses) - min(courses) > 180.0
    assert max(math.hypot(*p) for p in starts) > 5000.0


def test_bad_kind_and_count_are_input_errors():
    with pytest.raises(ScenarioError, match="unknown kind"):
        generate("crossing", 1, seed=0)
    with pytest.raises(ScenarioError, match="positive count"):
        generate("head-on", 0, seed=0)


def test_cli_writes_valid_reproducible_files(cli, tmp_path):
    out = tmp_path / "gen"
    r = cli("generate", "--kind", "overtaken", "--count", "3", "--seed", "9", "--vessel", "ferry", "--out", str(out))
    assert r.returncode == 0, r.stderr
    files = sorted(out.glob("*.yaml"))
    assert [f.name for f in files] == [f"gen-overtaken-ferry-s9-00{i}.yaml" for i in (1, 2, 3)]
    for f in files:
        s = load_scenario_file(f)
        assert s.own_ship.model == "ferry"
        assert yaml.safe_load(f.read_text()) == generate("overtaken", 3, seed=9, vessel="ferry")[files.index(f)]
    assert cli("validate", *map(str, files)).returncode == 0
    bad = cli("generate", "--kind", "sideways", "--count", "1", "--out", str(out))
    assert bad.returncode == 2 and "invalid choice" in bad.stderr
