"""Ahead-of-time fork, demand-driven foils, question grammar and bad requests through the real CLI."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from colav_explain.errors import RequestError
from colav_explain.explain.ahead import look_ahead
from colav_explain.explain.api import ask_run, explain, explain_run
from colav_explain.explain.foils import FoilSpec
from colav_explain.explain.questions import interpret
from colav_explain.pipeline import run_scenario
from colav_explain.present.serialize import dumps, run_dict
from colav_explain.scenario.library import load

TRIALS = ("trial-1-head-on", "trial-2-crossing", "trial-3-two-head-on", "trial-4-crossing-give-way-and-stand-on")


@pytest.fixture(scope="module")
def runs():
    return {sid: run_scenario(load(sid)) for sid in TRIALS}


@pytest.mark.parametrize("sid", TRIALS)
@pytest.mark.parametrize("at", [0.0, 42.0, 97.5])
def test_fork_gives_the_decision_point_of_running_on_and_leaves_the_run_alone(runs, sid, at):
    run = runs[sid]
    before = dumps(run_dict(run))
    point = look_ahead(run, at)
    assert dumps(run_dict(run)) == before
    start = run.plan_index_at(at)
    later = [p for p in run.plans[start:] if p.chosen_index != p.nominal_index and p.time_s <= start * 5.0 + 120.0]
    assert point.triggered == bool(later)
    expected = later[0] if later else run.plans[start]
    assert point.plan.time_s == expected.time_s
    assert point.plan.chosen_index == expected.chosen_index
    for name, values in expected.costs.items():
        np.testing.assert_array_equal(point.plan.costs[name], values)


def test_every_trial_has_a_decision_point_ahead_of_time(runs):
    for sid in TRIALS:
        e = explain_run(runs[sid], 0.0)
        assert e.triggered and e.lead_time_s > 30.0, sid
        assert e.fact["course_offset_deg"] > 0, f"{sid}: expected a starboard maneuver"
        assert [f["role"] for f in e.foils] == ["nominal", "alternative"]
        assert e.text.startswith(f"In {round(e.lead_time_s)} s")


def test_demand_driven_foils(runs):
    run = runs["trial-3-two-head-on"]
    e = explain_run(run, 0.0, {"kind": "larger-cpa", "target": "TS2"})
    requested = next(f for f in e.foils if f["role"] == "requested")
    fact_cpa = next(t["cpa_m"] for t in e.fact["measures"]["targets"] if t["id"] == "TS2")
    foil_cpa = next(t["cpa_m"] for t in requested["measures"]["targets"] if t["id"] == "TS2")
    assert foil_cpa > fact_cpa
    e = explain_run(run, 0.0, {"kind": "candidate", "course_offset_deg": -30, "speed_factor": 1.0})
    requested = next(f for f in e.foils if f["role"] == "requested")
    assert (requested["course_offset_deg"], requested["speed_factor"]) == (-30.0, 1.0)
    assert not requested["feasible"] and requested["text"].startswith("Turning port 30° would")
    for kind in ("earlier-cpa", "later-cpa", "pass-astern", "pass-ahead"):
        e = explain_run(run, 0.0, {"kind": kind, "target": "TS1"})
        assert any(f["role"] == "requested" for f in e.foils) or e.unavailable


def test_same_candidate_and_unavailable_characteristic_are_answers_not_errors(runs):
    run = runs["trial-1-head-on"]
    e = explain_run(run, 0.0, alternative="starboard-turn")
    alt = next(f for f in e.foils if f["role"] == "alternative")
    assert alt["same_as_fact"] or alt["total_cost"] >= e.fact["total_cost"]
    quiet = explain_run(run, 0.0, limit_s=10.0)            # nothing triggers within 10 s: fact is the nominal
    nominal = quiet.foils[0]
    assert not quiet.triggered and nominal["same_as_fact"] and "nothing to contrast" in nominal["text"]
    closer = explain_run(run, 0.0, limit_s=10.0, alternative="closer-to-route")  # nothing is closer than 0°
    assert [u["characteristic"] for u in closer.unavailable] == ["closer-to-route"]
    assert "no such alternative" in closer.unavailable[0]["text"] and "no such alternative" in closer.text


def test_explain_accepts_a_plan(runs):
    run = runs["trial-1-head-on"]
    p = look_ahead(run, 0.0).plan
    e = explain(p, {"kind": "characteristic", "characteristic": "port-turn"})
    assert e.fact["candidate_index"] == p.chosen_index
    assert e.foils[1]["characteristic"] == "port-turn"
    json.dumps(e.to_dict(), allow_nan=False)


@pytest.mark.parametrize(("question", "kind", "extra"), [
    ("Why not turn to port?", "characteristic", "port-turn"),
    ("why not go to starboard instead", "characteristic", "starboard-turn"),
    ("why not slow down?", "characteristic", "reduced-speed"),
    ("why not just hold course?", "nominal", None),
    ("why not a smaller turn?", "characteristic", "closer-to-route"),
    ("why not keep further from TS2?", "larger-cpa", "TS2"),
    ("why not pass astern of TS1?", "pass-astern", "TS1"),
    ("why not cross ahead of TS1?", "pass-ahead", "TS1"),
    ("why not pass TS1 earlier?", "earlier-cpa", "TS1"),
    ("why not starboard 30?", "candidate", (30.0, 1.0)),
    ("why not 15 degrees to port at half speed?", "candidate", (-15.0, 0.5)),
    ("why not stop?", "candidate", (0.0, 0.0)),
])
def test_question_grammar(question, kind, extra):
    spec, meaning = interpret(question, ("TS1", "TS2"))
    assert spec.kind == kind and meaning
    if kind == "characteristic":
        assert spec.characteristic == extra
    elif kind == "candidate":
        assert (spec.course_offset_deg, spec.speed_factor) == extra
    elif kind != "nominal":
        assert spec.target == extra


def test_unknown_questions_list_what_can_be_asked(runs):
    with pytest.raises(RequestError, match="why not turn to port"):
        interpret("what is the weather like?", ("TS1",))
    with pytest.raises(RequestError, match="no target 'TS9'"):
        ask_run(runs["trial-1-head-on"], "why not keep further from TS9?")


def test_unknown_foils_raise_with_the_valid_choices(runs):
    run = runs["trial-1-head-on"]
    with pytest.raises(RequestError, match="course offsets"):
        explain_run(run, 0.0, FoilSpec("candidate", course_offset_deg=7.0, speed_factor=1.0))
    with pytest.raises(RequestError, match="expected one of TS1"):
        explain_run(run, 0.0, {"kind": "larger-cpa", "target": "TS4"})
    with pytest.raises(RequestError, match="port-turn"):
        explain_run(run, 0.0, {"kind": "characteristic", "characteristic": "hard-a-port"})
    with pytest.raises(RequestError, match="outside the run"):
        explain_run(run, 10_000.0)


def cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "colav_explain", *args], capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize(("args", "needle"), [
    (["explain", "trial-1-head-on", "--alternative", "sideways"], "reduced-speed, port-turn, starboard-turn"),
    (["explain", "trial-1-head-on", "--foil", "7,1"], "course offsets [-90"),
    (["explain", "trial-1-head-on", "--foil", "abc"], "COURSE_DEG,SPEED_FACTOR"),
    (["explain", "trial-1-head-on", "--at", "9999"], "expected 0 to 600 s"),
    (["explain", "trial-1-head-on", "--at", "-5"], "outside the run"),
    (["ask", "trial-1-head-on", "how is the weather?"], "you can ask"),
    (["ask", "trial-1-head-on", "   "], "expected a question"),
    (["explain", "no-such-scenario"], "library ids: "),
])
def test_bad_requests_exit_2_with_the_valid_choices(args, needle):
    r = cli(*args)
    assert r.returncode == 2, r.stderr
    assert needle in r.stderr and "Traceback" not in r.stderr


def test_explain_cli_writes_the_documented_json(tmp_path):
    out = tmp_path / "e.json"
    r = cli("explain", "trial-2-crossing", "--alternative", "port-turn", "--json", str(out))
    assert r.returncode == 0, r.stderr
    doc = json.loads(out.read_text())
    assert doc["decision_time_s"] > 0 and doc["fact"]["role"] == "fact"
    for foil in doc["foils"]:
        for key in ("role", "characteristic", "course_offset_deg", "speed_factor", "costs", "total_cost", "measures",
                    "explaining_cost", "msx", "text"):
            assert key in foil
        assert foil["text"] in r.stdout
    r = cli("explain", "trial-2-crossing", "--json", "-")
    assert json.loads(r.stdout)["scenario_id"] == "trial-2-crossing"
