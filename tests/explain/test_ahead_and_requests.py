"""Ahead-of-time fork, demand-driven foils, question grammar and bad requests through the real CLI."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from colav_explain.errors import RequestError
from colav_explain.explain.ahead import look_ahead
from colav_explain.explain.api import ask_run, explain, explain_run
from colav_explain.explain.foils import FoilSpec
from colav_explain.explain.questions import interpret
from colav_explain.present.explanation_json import explanation_dict
from colav_explain.present.explanation_text import explanation_text, foil_text, timing_text, unavailable_text
from colav_explain.present.serialize import dumps, run_dict

TRIALS = ("trial-1-head-on", "trial-2-crossing", "trial-3-two-head-on", "trial-4-crossing-give-way-and-stand-on")


@pytest.fixture(scope="module")
def runs(run_by_id):
    return {sid: run_by_id(sid) for sid in TRIALS}


@pytest.fixture(scope="module")
def documents(runs):
    """Each trial run's JSON document as first seen by this module (serialising a run costs ~2.5 s of CPU)."""
    cache = {}

    def document(sid):
        if sid not in cache:
            cache[sid] = dumps(run_dict(runs[sid]))
        return cache[sid]

    return document


def _changes(run):
    """Independent truth: plan times whose chosen orders differ from those in force (≥ 10°, any speed, return)."""
    out = []
    for state, p in zip(run.states, run.plans, strict=True):
        course = abs(math.degrees(p.chosen_course_offset_rad - state.course_offset_rad))
        if round(course, 6) >= 10.0 or p.chosen_speed_factor != state.speed_factor:
            out.append(p.time_s)
    return out


@pytest.mark.parametrize("sid", TRIALS)
@pytest.mark.parametrize("at", [0.0, 97.5, 161.0])
def test_fork_gives_the_decision_point_of_running_on_and_leaves_the_run_alone(runs, documents, sid, at):
    run = runs[sid]
    before = documents(sid)  # taken before this module's first look-ahead at this run: no test may change it
    point = look_ahead(run, at)
    forked = look_ahead(run, at, fork=True)
    assert dumps(run_dict(run)) == before
    later = [t for t in _changes(run) if at <= t <= at + 120.0]
    assert point.triggered == bool(later) == forked.triggered
    assert point.time_s >= at or not point.triggered
    if later:
        assert point.plan.time_s == forked.plan.time_s == later[0]
        assert point.plan.chosen_index == forked.plan.chosen_index
        for name, values in point.plan.costs.items():
            np.testing.assert_array_equal(forked.plan.costs[name], values)


@pytest.mark.parametrize("sid", TRIALS)
def test_every_change_is_announced_before_it_happens(runs, sid):
    run = runs[sid]
    changes = _changes(run)
    assert len(changes) >= 2, "a maneuver and the return to the route"
    for t in changes:
        for ahead in (5.0, 1.0, 0.0):
            e = explain_run(run, t - ahead)
            first = min(c for c in changes if c >= t - ahead)
            assert e.decision.time_s == first and e.triggered and e.lead_time_s == first - (t - ahead)
            assert e.decision.kind in ("maneuver", "change", "return")
    last = changes[-1]
    assert explain_run(run, last).decision.kind == "return"


def test_every_trial_has_a_decision_point_ahead_of_time(runs):
    for sid in TRIALS:
        e = explain_run(runs[sid], 0.0)
        assert e.triggered and e.lead_time_s > 30.0, sid
        assert e.fact.turn_rad > 0, f"{sid}: expected a starboard maneuver"
        assert [f.role for f in e.foils] == ["nominal", "alternative"]
        assert explanation_text(e).startswith(f"In {round(e.lead_time_s)} s")


def test_demand_driven_foils(runs):
    run = runs["trial-3-two-head-on"]
    e = explain_run(run, 0.0, {"kind": "larger-cpa", "target": "TS2"})
    requested = next(f for f in e.foils if f.role == "requested")
    assert requested.candidate.passing("TS2").cpa_m > e.fact.passing("TS2").cpa_m
    assert "TS2" in foil_text(e, requested).split(".")[0]          # the answer is about the target asked
    e = explain_run(run, 0.0, {"kind": "candidate", "course_offset_deg": -30, "speed_factor": 1.0})
    requested = next(f for f in e.foils if f.role == "requested")
    assert (round(math.degrees(requested.candidate.course_offset_rad)), requested.candidate.speed_factor) == (-30, 1.0)
    assert not requested.contrast.feasibility.feasible
    assert foil_text(e, requested).startswith("The requested maneuver would")
    for kind in ("earlier-cpa", "later-cpa", "pass-astern", "pass-ahead"):
        if kind.startswith("pass-"):       # both targets are head-on: a one-line reason and a suggestion
            with pytest.raises(RequestError, match=r"head-on.*why not keep further from TS1"):
                explain_run(run, 0.0, {"kind": kind, "target": "TS1"})
            continue
        e = explain_run(run, 0.0, {"kind": kind, "target": "TS1"})
        requested = [f for f in e.foils if f.role == "requested"]
        assert requested or e.unavailable
        for f in requested:
            assert f.candidate.index != e.fact.index and "TS1" in foil_text(e, f)


def test_a_foil_is_never_the_fact_and_unavailable_foils_are_answers(runs):
    run = runs["trial-1-head-on"]
    e = explain_run(run, 0.0, alternative="starboard-turn")      # the fact is itself a starboard turn
    alt = next(f for f in e.foils if f.role == "alternative")
    assert e.fact.turn_rad > 0 and alt.candidate.course_offset_rad > 0
    assert alt.candidate.index != e.fact.index
    assert alt.candidate.total_cost >= e.fact.total_cost
    quiet = explain_run(run, 0.0, limit_s=10.0)            # nothing changes within 10 s: the fact is the nominal
    assert not quiet.triggered and quiet.fact.nominal
    assert [f.role for f in quiet.foils] == ["alternative"]
    nominal = next(u for u in quiet.unavailable if u.role == "nominal")
    assert "nominal itself" in unavailable_text(quiet, nominal)
    closer = explain_run(run, 0.0, limit_s=10.0, alternative="closer-to-route")  # nothing is closer than 0°
    assert [u.spec.characteristic for u in closer.unavailable] == [None, "closer-to-route"]
    assert "No candidate is closer to the route" in explanation_text(closer)
    same = explain_run(run, 0.0, FoilSpec("candidate", course_offset_deg=math.degrees(e.fact.course_offset_rad),
                                          speed_factor=e.fact.speed_factor))
    assert [u.role for u in same.unavailable] == ["requested"] and same.unavailable[0].fact_meets


def test_explain_accepts_a_plan(runs):
    run = runs["trial-1-head-on"]
    p = look_ahead(run, 0.0).plan
    e = explain(p, {"kind": "characteristic", "characteristic": "port-turn"})
    assert e.fact.index == p.chosen_index
    assert e.foils[1].characteristic == "port-turn"
    json.dumps(explanation_dict(e), allow_nan=False)


def test_why_now_and_why_not_later_simulate_the_same_maneuver_shifted(runs):
    run = runs["trial-1-head-on"]
    now = ask_run(run, "why now?")
    assert [t.shift_s for t in now.timings] == [-10.0, 10.0]
    (tcpa_s,) = now.plan.encounter.tcpa_s   # ordered this late, TS1 is at its straight-line CPA (30 m)
    shift_s = 5.0 * math.floor(tcpa_s / 5.0)
    e = ask_run(run, f"why not {shift_s:g} s later?")
    (later,) = e.timings
    assert later.shift_s == shift_s and later.order_time_s == e.decision.time_s + shift_s
    on_time = {o.target_id: o.on_time_m for o in later.outcomes}
    assert on_time["TS1"] == pytest.approx(float(np.min(np.hypot(run.targets_north_m[0] - run.own_north_m,
                                                                  run.targets_east_m[0] - run.own_east_m))), abs=1e-6)
    assert later.outcomes[0].shifted_m < 60.0 < on_time["TS1"]     # far too late: about the straight-line CPA
    assert f"{shift_s:g} s later" in explanation_text(e) and "TS1 at" in timing_text(e, later)
    with pytest.raises(RequestError, match="no change"):
        ask_run(run, "why not later?", run.plans[-1].time_s)   # nothing changes after the last plan


@pytest.mark.parametrize(("question", "kind", "extra"), [
    ("Why not turn to port?", "characteristic", "port-turn"),
    ("why not go to starboard instead", "characteristic", "starboard-turn"),
    ("why not slow down?", "characteristic", "reduced-speed"),
    ("why not just hold course?", "hold-course", None),
    ("why not follow the route?", "nominal", None),
    ("why not a smaller turn?", "characteristic", "closer-to-route"),
    ("why not keep further from TS2?", "larger-cpa", "TS2"),
    ("why not pass astern of TS1?", "pass-astern", "TS1"),
    ("why not cross ahead of TS1?", "pass-ahead", "TS1"),
    ("why not pass TS1 earlier?", "earlier-cpa", "TS1"),
    ("why not starboard 30?", "candidate", (30.0, 1.0)),
    ("why not 15 degrees to port at half speed?", "candidate", (-15.0, 0.5)),
    ("why not stop?", "stop", None),
])
def test_question_grammar(question, kind, extra):
    asked = interpret(question, ("TS1", "TS2"))
    spec = asked.foil
    assert spec is not None and spec.kind == kind and asked.meaning and not asked.shifts_s
    if kind == "characteristic":
        assert spec.characteristic == extra
    elif kind == "candidate":
        assert (spec.course_offset_deg, spec.speed_factor) == extra
    elif extra is not None:
        assert spec.target == extra


@pytest.mark.parametrize(("question", "shifts"), [
    ("why now?", (-10.0, 10.0)), ("Why not later?", (10.0,)), ("why not turn earlier?", (-10.0,)),
    ("why not 20 s later?", (20.0,)), ("why not wait a minute?", (60.0,)),
])
def test_timing_questions(question, shifts):
    asked = interpret(question, ("TS1",))
    assert asked.foil is None and asked.shifts_s == shifts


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
    for key in ("turn_deg", "course_deg", "heading_deg"):
        assert isinstance(doc["decision"][key], float)
    for foil in doc["foils"]:
        for key in ("role", "characteristic", "course_offset_deg", "speed_factor", "costs", "total_cost", "measures",
                    "explaining_cost", "msx", "text", "hazards", "reasons"):
            assert key in foil
        assert foil["text"] in r.stdout
    r = cli("explain", "trial-2-crossing", "--json", "-")
    assert json.loads(r.stdout)["scenario_id"] == "trial-2-crossing"


def test_a_port_turn_foil_is_taken_as_a_value_not_an_option():
    """`--foil -30,1` (a port turn, as docs/explanations.md writes it) is the requested candidate (`--foil=-30,1`)."""
    spaced, joined = (cli("explain", "trial-1-head-on", *foil, "--json", "-") for foil in
                      (["--foil", "-30,1"], ["--foil=-30,1"]))
    assert spaced.returncode == 0, spaced.stderr
    foils = json.loads(spaced.stdout)["foils"]
    assert [(f["course_offset_deg"], f["speed_factor"]) for f in foils if f["role"] == "requested"] == [(-30.0, 1.0)]
    assert spaced.stdout == joined.stdout
