"""The JSON API: every endpoint, good and bad input (FastAPI TestClient on a temporary database)."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import pytest
from fastapi import FastAPI

from colav_explain.explain.api import ask_run, explain_run
from colav_explain.present.explanation_json import explanation_dict
from colav_explain.present.web import server
from colav_explain.present.web.runs import UPLOAD_NAME
from colav_explain.present.web.server import create_app

if TYPE_CHECKING:
    from fastapi.testclient import TestClient

REPO = Path(__file__).resolve().parents[2]
TRIAL_1 = "trial-1-head-on"
TRIAL_1_TEXT = (REPO / "scenarios" / f"{TRIAL_1}.yaml").read_text(encoding="utf-8")


def plain(document: dict[str, Any]) -> Any:
    """A document as JSON would carry it (numpy scalars become plain values)."""
    return json.loads(json.dumps(document, default=lambda v: v.item() if isinstance(v, np.generic) else str(v)))


def variant(new_id: str, **replace: str) -> str:
    """Trial 1's text with another id (and optional textual replacements)."""
    text = TRIAL_1_TEXT.replace(f"id: {TRIAL_1}", f"id: {new_id}")
    for old, new in replace.items():
        text = text.replace(old, new)
    return text


def problems(response: Any) -> list[str]:
    return [p["key_path"] for p in response.json()["problems"]]


def run_of(app: FastAPI, scenario_id: str = TRIAL_1) -> Any:
    return app.state.runs.get(scenario_id).run


# --- page, config, schema ------------------------------------------------------------------------

def test_page_and_static_files_are_served(client: TestClient) -> None:
    page = client.get("/")
    assert page.status_code == 200 and 'data-testid="map"' in page.text
    for name in ("app.js", "map.js", "style.css", "palettes.json"):
        assert client.get(f"/static/{name}").status_code == 200
    assert client.get("/static/../server.py").status_code == 404
    assert client.get("/static/%2e%2e/server.py").status_code == 404


def test_config_lists_characteristics_palettes_and_the_questionnaire(client: TestClient) -> None:
    cfg = client.get("/api/config").json()
    assert cfg["default_scenario"] == TRIAL_1
    assert {c["id"] for c in cfg["characteristics"]} == {"port-turn", "starboard-turn", "reduced-speed",
                                                         "closer-to-route", "farther-from-route"}
    assert cfg["palettes"]["order"] == ["day", "dusk", "night"]
    assert list(cfg["study"]["questions"]) == ["q1", "q2", "q3", "q4", "q5", "q6"]
    assert len(cfg["study"]["trials"]) == 4


def test_words_endpoint_serves_the_one_wording_and_rounding_table(client: TestClient) -> None:
    from colav_explain.present.words import WORDS

    table = client.get("/api/words").json()
    assert table == WORDS
    assert table["rounding"]["distance"]["steps_m"] == [[0, 1], [100, 5], [1000, 10]]
    assert {c["id"]: c["label"] for c in client.get("/api/config").json()["characteristics"]} == \
        table["characteristics"]


def test_openapi_schema_documents_every_endpoint(client: TestClient) -> None:
    paths = client.get("/openapi.json").json()["paths"]
    for path in ("/api/config", "/api/scenarios", "/api/scenarios/{scenario_id}", "/api/scenarios/validate",
                 "/api/runs", "/api/explain", "/api/ask", "/api/words", "/api/decisions", "/api/study/sessions",
                 "/api/study/sessions/{session_id}", "/api/study/sessions/{session_id}/trials",
                 "/api/study/sessions/{session_id}/questionnaire", "/api/study/export.csv"):
        assert path in paths, path


def test_unknown_route_and_method(client: TestClient) -> None:
    assert client.get("/api/nothing").status_code == 404
    assert client.put("/api/explain", json={}).status_code == 405


# --- scenarios and runs --------------------------------------------------------------------------

def test_scenario_list_has_the_library_with_titles(client: TestClient) -> None:
    listing = {s["id"]: s for s in client.get("/api/scenarios").json()["scenarios"]}
    assert {TRIAL_1, "trial-2-crossing", "imazu-01"} <= set(listing)
    assert listing[TRIAL_1]["origin"] == "library" and listing[TRIAL_1]["title"].startswith("Single-vessel")


def test_run_document_is_gzipped_cached_and_complete(app: FastAPI, client: TestClient) -> None:
    first = client.get(f"/api/scenarios/{TRIAL_1}", headers={"Accept-Encoding": "gzip"})
    assert first.status_code == 200 and first.headers["content-encoding"] == "gzip"
    doc = first.json()
    assert doc["scenario_id"] == TRIAL_1 and doc["format_version"] == 1
    assert len(doc["plans"]) == len(run_of(app).plans) and "candidates" in doc["plans"][0]
    assert app.state.runs.get(TRIAL_1) is app.state.runs.get(TRIAL_1)
    raw = client.get(f"/api/scenarios/{TRIAL_1}", headers={"Accept-Encoding": "identity"})
    assert "content-encoding" not in raw.headers and raw.json() == doc


@pytest.mark.parametrize("ref", ["nope", "trial-1-head-on.yaml", "..", "UPPER", "a" * 101, "%2e%2e%2fpyproject"])
def test_unknown_or_malformed_scenario_ids_are_refused(client: TestClient, ref: str) -> None:
    response = client.get(f"/api/scenarios/{ref}")
    assert response.status_code in (404, 422)
    body = client.post("/api/explain", json={"scenario_id": ref})
    assert body.status_code in (404, 422) and body.json()["problems"]


def test_only_files_of_the_scenario_folder_are_readable(tmp_path: Path, client_for: Callable[..., Any]) -> None:
    folder = tmp_path / "scenarios"
    folder.mkdir()
    (folder / f"{TRIAL_1}.yaml").write_text(TRIAL_1_TEXT, encoding="utf-8")
    (tmp_path / "outside.yaml").write_text(variant("outside"), encoding="utf-8")
    c = client_for(create_app(db_path=tmp_path / "db.sqlite3", scenario_dir=folder))
    assert [s["id"] for s in c.get("/api/scenarios").json()["scenarios"]] == [TRIAL_1]
    assert c.get("/api/scenarios/outside").status_code == 404
    assert c.get("/api/scenarios/..%2Foutside").status_code == 404


def test_default_scenario_must_exist(tmp_path: Path) -> None:
    from colav_explain.errors import ScenarioError

    with pytest.raises(ScenarioError):
        create_app(db_path=tmp_path / "db.sqlite3", default_scenario="no-such-trial")


# --- validation and upload -----------------------------------------------------------------------

def test_validate_accepts_a_good_file(client: TestClient) -> None:
    r = client.post("/api/scenarios/validate", json={"filename": f"{TRIAL_1}.yaml", "text": TRIAL_1_TEXT})
    assert r.status_code == 200 and r.json() == {"ok": True, "scenario_id": TRIAL_1, "title": r.json()["title"],
                                                 "problems": [], "text": f"{TRIAL_1}.yaml: ok"}


def test_validate_reports_problems_exactly_as_the_cli(client: TestClient, cli: Any, tmp_path: Path) -> None:
    bad = variant("bad-one", **{"speed_mps: 8.0\n    length_m": "speed_mps: -3\n    colour: red\n    length_m"})
    r = client.post("/api/scenarios/validate", json={"filename": "bad-one.yaml", "text": bad})
    assert r.status_code == 200 and r.json()["ok"] is False
    assert {"targets[0].speed_mps", "targets[0].colour"} <= set(problems(r))
    (tmp_path / "bad-one.yaml").write_text(bad, encoding="utf-8")
    printed = cli("validate", "bad-one.yaml", cwd=tmp_path)
    assert printed.returncode == 2
    assert [p["text"] for p in r.json()["problems"]] == printed.stderr.strip().splitlines()


@pytest.mark.parametrize(("filename", "text", "key"), [
    ("bad.yaml", "id: [unclosed", ""),
    ("bad.json", "{not json", ""),
    ("wrong-name.yaml", variant("other-id"), "id"),
])
def test_validate_malformed_inputs(client: TestClient, filename: str, text: str, key: str) -> None:
    r = client.post("/api/scenarios/validate", json={"filename": filename, "text": text})
    assert r.status_code == 200 and r.json()["ok"] is False and key in problems(r)


@pytest.mark.parametrize("filename", ["../escape.yaml", "noext", "a/b.yaml"])
def test_upload_file_name_pattern_is_part_of_the_schema(client: TestClient, filename: str) -> None:
    schema = client.get("/openapi.json").json()["components"]["schemas"]["ScenarioUpload"]
    assert schema["properties"]["filename"]["pattern"] == UPLOAD_NAME
    r = client.post("/api/scenarios/validate", json={"filename": filename, "text": variant("escape")})
    assert r.status_code == 422 and "filename" in problems(r)


def test_upload_runs_keeps_and_returns_the_scenario(app: FastAPI, client: TestClient,
                                                   client_for: Callable[..., Any]) -> None:
    r = client.post("/api/runs", json={"filename": "my-head-on.yaml", "text": variant("my-head-on")})
    assert r.status_code == 201 and r.headers["location"] == "/api/scenarios/my-head-on"
    assert r.json()["scenario_id"] == "my-head-on"
    listing = {s["id"]: s["origin"] for s in client.get("/api/scenarios").json()["scenarios"]}
    assert listing["my-head-on"] == "upload"
    assert client.post("/api/explain", json={"scenario_id": "my-head-on", "at_time_s": 0}).status_code == 200
    restarted = client_for(create_app(db_path=app.state.store.path))
    assert restarted.get("/api/scenarios/my-head-on").json()["scenario_id"] == "my-head-on"


@pytest.mark.parametrize(("filename", "text", "status", "key"), [
    (f"{TRIAL_1}.yaml", TRIAL_1_TEXT, 409, "id"),
    ("long-one.yaml", variant("long-one", **{"duration_s: 600": "duration_s: 7200"}), 422, "duration_s"),
    ("neg-one.yaml", variant("neg-one", **{"duration_s: 600": "duration_s: -1"}), 422, "duration_s"),
])
def test_upload_refusals(client: TestClient, filename: str, text: str, status: int, key: str) -> None:
    r = client.post("/api/runs", json={"filename": filename, "text": text})
    assert r.status_code == status and key in problems(r)


def test_upload_body_must_be_well_formed(client: TestClient) -> None:
    assert client.post("/api/runs", json={"filename": "x.yaml"}).status_code == 422
    assert client.post("/api/runs", json={"filename": "x.yaml", "text": "", "extra": 1}).status_code == 422


# --- explanations --------------------------------------------------------------------------------

def test_explain_default_is_the_engine_answer(app: FastAPI, client: TestClient) -> None:
    for at in (0.0, 45.0, 200.0):
        r = client.post("/api/explain", json={"scenario_id": TRIAL_1, "at_time_s": at})
        assert r.status_code == 200
        assert r.json() == plain(explanation_dict(explain_run(run_of(app), at)))


@pytest.mark.parametrize("foil", [
    {"kind": "nominal"},
    {"kind": "characteristic", "characteristic": "starboard-turn"},
    {"kind": "candidate", "course_offset_deg": -30, "speed_factor": 1.0},
    {"kind": "larger-cpa", "target": "TS1"},
    {"kind": "earlier-cpa", "target": "TS1"},
    {"kind": "later-cpa", "target": "TS1"},
])
def test_explain_with_a_foil(app: FastAPI, client: TestClient, foil: dict[str, Any]) -> None:
    r = client.post("/api/explain", json={"scenario_id": TRIAL_1, "at_time_s": 0, "foil": foil})
    assert r.status_code == 200
    assert r.json() == plain(explanation_dict(explain_run(run_of(app), 0.0, foil)))


def test_explain_with_an_alternative_and_a_requested_foil(app: FastAPI, client: TestClient) -> None:
    foil = {"kind": "candidate", "course_offset_deg": 30, "speed_factor": 0.5}
    r = client.post("/api/explain", json={"scenario_id": TRIAL_1, "foil": foil, "alternative": "reduced-speed"})
    roles = {f["role"]: f for f in r.json()["foils"]}
    assert roles["alternative"]["characteristic"] == "reduced-speed" and "requested" in roles
    assert r.json() == plain(explanation_dict(explain_run(run_of(app), 0.0, foil, alternative="reduced-speed")))


@pytest.mark.parametrize(("body", "status", "key"), [
    ({"scenario_id": TRIAL_1, "foil": {"kind": "characteristic", "characteristic": "zigzag"}}, 422,
     "foil.characteristic.characteristic"),
    ({"scenario_id": TRIAL_1, "foil": {"kind": "candidate", "course_offset_deg": 33, "speed_factor": 1}}, 422, "foil"),
    ({"scenario_id": TRIAL_1, "foil": {"kind": "larger-cpa", "target": "TS9"}}, 422, "foil.target"),
    ({"scenario_id": TRIAL_1, "foil": {"kind": "teleport"}}, 422, "foil"),
    ({"scenario_id": TRIAL_1, "at_time_s": 10_000}, 422, "at_time_s"),
    ({"scenario_id": TRIAL_1, "at_time_s": -1}, 422, "at_time_s"),
    ({"scenario_id": TRIAL_1, "limit_s": 0}, 422, "limit_s"),
    ({"scenario_id": TRIAL_1, "at_time_s": "soon"}, 422, "at_time_s"),
    ({"scenario_id": TRIAL_1, "colour": "red"}, 422, "colour"),
    ({"at_time_s": 0}, 422, "scenario_id"),
    ({"scenario_id": "no-such-trial"}, 404, "scenario_id"),
])
def test_explain_bad_requests(client: TestClient, body: dict[str, Any], status: int, key: str) -> None:
    r = client.post("/api/explain", json=body)
    assert r.status_code == status and key in problems(r), r.json()


def test_explain_rejects_malformed_json(client: TestClient) -> None:
    r = client.post("/api/explain", content=b"{nope", headers={"Content-Type": "application/json"})
    assert r.status_code == 422 and r.json()["problems"]


def test_ask_maps_a_question_to_a_foil(app: FastAPI, client: TestClient) -> None:
    q = "why not turn to port?"
    r = client.post("/api/ask", json={"scenario_id": TRIAL_1, "at_time_s": 0, "question": q})
    assert r.status_code == 200 and r.json()["question"] == q and r.json()["interpreted_as"]
    assert r.json() == plain(explanation_dict(ask_run(run_of(app), q, 0.0)))


@pytest.mark.parametrize(("question", "status"), [("colourless green ideas sleep furiously", 422), ("", 422),
                                                   ("x" * 501, 422)])
def test_ask_bad_questions(client: TestClient, question: str, status: int) -> None:
    r = client.post("/api/ask", json={"scenario_id": TRIAL_1, "question": question})
    assert r.status_code == status and r.json()["problems"]


# --- limits and robustness -----------------------------------------------------------------------

def test_request_bodies_are_size_limited(client: TestClient) -> None:
    big = {"filename": "big.yaml", "text": "x" * (server.MAX_BODY_BYTES + 10)}
    assert client.post("/api/runs", json=big).status_code == 413

    def chunks() -> Any:
        for _ in range(30):
            yield b"x" * 50_000

    r = client.post("/api/scenarios/validate", content=chunks(), headers={"Content-Type": "application/json"})
    assert r.status_code == 413 and r.json()["problems"]


def test_a_crash_in_one_request_returns_500_and_the_next_succeeds(client: TestClient,
                                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    def boom(*_: Any, **__: Any) -> None:
        raise RuntimeError("simulated defect")

    monkeypatch.setattr(server, "explain_run", boom)
    r = client.post("/api/explain", json={"scenario_id": TRIAL_1})
    assert r.status_code == 500 and r.json()["detail"] == "internal error: RuntimeError"
    monkeypatch.undo()
    assert client.post("/api/explain", json={"scenario_id": TRIAL_1}).status_code == 200


# --- decisions -----------------------------------------------------------------------------------

def test_decisions_are_stored_and_listed(client: TestClient) -> None:
    body = {"scenario_id": TRIAL_1, "decision_time_s": 95, "decision": "accept", "at_time_s": 50,
            "client_id": "test-client", "characteristic": "port-turn",
            "foil": {"kind": "candidate", "course_offset_deg": -30, "speed_factor": 1}}
    r = client.post("/api/decisions", json=body)
    assert r.status_code == 201 and r.json()["id"] > 0
    listed = client.get("/api/decisions", params={"scenario_id": TRIAL_1, "client_id": "test-client"}).json()
    assert listed["decisions"][-1]["foil"] == body["foil"] and listed["decisions"][-1]["decision"] == "accept"


@pytest.mark.parametrize(("change", "status"), [
    ({"decision": "maybe"}, 422), ({"decision_time_s": -5}, 422), ({"scenario_id": "no-such-trial"}, 404),
    ({"client_id": "bad id!"}, 422), ({"foil": {"kind": "wish"}}, 422), ({"extra": True}, 422),
])
def test_bad_decisions(client: TestClient, change: dict[str, Any], status: int) -> None:
    body = {"scenario_id": TRIAL_1, "decision_time_s": 95, "decision": "decline", **change}
    assert client.post("/api/decisions", json=body).status_code == status


def test_one_decision_per_decision_point_and_client(client: TestClient, app: Any) -> None:
    body = {"scenario_id": TRIAL_1, "decision_time_s": 105, "decision": "decline", "client_id": "once-client",
            "comment": "call TS1 first"}
    first = client.post("/api/decisions", json=body)
    again = client.post("/api/decisions", json=body)
    assert first.status_code == again.status_code == 201 and again.json()["id"] == first.json()["id"]
    other = client.post("/api/decisions", json={**body, "decision": "accept"})
    assert other.status_code == 409 and "decision_time_s" in problems(other) and "one decision" in other.text
    elsewhere = client.post("/api/decisions", json={**body, "decision": "accept", "client_id": "other-client"})
    assert elsewhere.status_code == 201
    stored = [d for d in app.state.store.decisions(TRIAL_1, "once-client") if d["decision_time_s"] == 105]
    assert [(d["decision"], d["comment"]) for d in stored] == [("decline", "call TS1 first")]


# --- study ---------------------------------------------------------------------------------------

def _answers(**change: Any) -> dict[str, Any]:
    return {"q1": 8, "q2": 7, "q3": 9, "q4": 6, "q5": 5, "q6": 10, "alternatives": "a smaller turn",
            "timing": "a minute ahead", "comments": "clear", **change}


def test_study_session_trials_questionnaire_and_csv(client: TestClient) -> None:
    s = client.post("/api/study/sessions", json={"participant": "P1"}).json()
    sid, trials = s["session_id"], s["trials"]
    assert len(trials) == 4 and s["next_trial"] == 0
    assert client.post(f"/api/study/sessions/{sid}/questionnaire", json=_answers()).status_code == 409
    wrong = client.post(f"/api/study/sessions/{sid}/trials", json={"scenario_id": trials[1], "decision": "accept"})
    assert wrong.status_code == 409
    for i, trial in enumerate(trials):
        r = client.post(f"/api/study/sessions/{sid}/trials",
                        json={"scenario_id": trial, "decision": "decline" if i == 2 else "accept",
                              "decision_time_s": 95, "at_time_s": 40 + i})
        assert r.status_code == 201
    assert r.json()["next_trial"] is None
    again = client.post(f"/api/study/sessions/{sid}/trials", json={"scenario_id": trials[0], "decision": "accept"})
    assert again.status_code == 409
    done = client.post(f"/api/study/sessions/{sid}/questionnaire", json=_answers())
    assert done.status_code == 201 and done.json()["complete"] and done.json()["questionnaire"]["q6"] == 10
    csv = client.get("/api/study/export.csv")
    assert csv.headers["content-type"].startswith("text/csv")
    row = next(line for line in csv.text.splitlines() if line.startswith(sid))
    assert ",P1," in row and ",decline," in row and "a minute ahead" in row


def test_unanswered_ratings_are_stored_as_not_answered(client: TestClient) -> None:
    sid = client.post("/api/study/sessions", json={"participant": "P-na", "trials": [TRIAL_1]}).json()["session_id"]
    client.post(f"/api/study/sessions/{sid}/trials", json={"scenario_id": TRIAL_1, "decision": "decline",
                                                            "decision_time_s": 95, "comment": "would call first"})
    done = client.post(f"/api/study/sessions/{sid}/questionnaire", json=_answers(q2=None, q5=None))
    assert done.status_code == 201 and done.json()["questionnaire"]["q2"] is None
    import csv as csvlib
    import io as iolib

    rows = list(csvlib.DictReader(iolib.StringIO(client.get("/api/study/export.csv").text)))
    row = next(r for r in rows if r["session_id"] == sid)
    assert row["q2"] == row["q5"] == "not answered" and row["q1"] == "8"
    assert row["trial_1_comment"] == "would call first"


@pytest.mark.parametrize(("answers", "key"), [
    (_answers(q1=11), "q1"), (_answers(q3=-1), "q3"), (_answers(q2=5.5), "q2"), (_answers(q4="good"), "q4"),
    ({k: v for k, v in _answers().items() if k != "q5"}, "q5"), (_answers(comments="x" * 5001), "comments"),
    (_answers(q7=3), "q7"),
])
def test_questionnaire_validation(client: TestClient, answers: dict[str, Any], key: str) -> None:
    sid = client.post("/api/study/sessions", json={"participant": "P2", "trials": [TRIAL_1]}).json()["session_id"]
    r = client.post(f"/api/study/sessions/{sid}/questionnaire", json=answers)
    assert r.status_code == 422 and key in problems(r)


def test_study_bad_requests(client: TestClient) -> None:
    assert client.post("/api/study/sessions", json={"participant": ""}).status_code == 422
    assert client.post("/api/study/sessions", json={"participant": "P", "trials": []}).status_code == 422
    assert client.post("/api/study/sessions", json={"participant": "P", "trials": ["no-such"]}).status_code == 404
    assert client.get("/api/study/sessions/0123456789abcdef0123456789abcdef").status_code == 404
    assert client.get("/api/study/sessions/../../etc").status_code in (404, 422)
    assert client.get("/api/study/sessions/not-hex").status_code == 422


def test_gzip_applies_to_json_answers(client: TestClient) -> None:
    r = client.post("/api/explain", json={"scenario_id": TRIAL_1}, headers={"Accept-Encoding": "gzip"})
    assert r.headers.get("content-encoding") == "gzip"
    assert r.json()["scenario_id"] == TRIAL_1
