"""SQLite storage: WAL, persistence across restarts, one decision per trial under concurrency, CSV."""

from __future__ import annotations

import csv
import io
import sqlite3
import threading
from pathlib import Path

import pytest

from colav_explain.present.web.store import ConflictError, NotFoundError, Store
from colav_explain.present.web.study import export_csv

TRIALS = ["trial-1-head-on", "trial-2-crossing"]


def test_wal_mode_and_persistence_across_restarts(tmp_path: Path) -> None:
    path = tmp_path / "sub" / "db.sqlite3"
    store = Store(path)
    sid = store.create_session("P1", TRIALS)["session_id"]
    store.add_trial(sid, {"scenario_id": TRIALS[0], "decision": "accept", "decision_time_s": 95.0})
    store.add_decision({"scenario_id": TRIALS[0], "decision_time_s": 95.0, "decision": "decline",
                        "foil": {"kind": "nominal"}})
    with sqlite3.connect(path) as conn:
        assert conn.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    reopened = Store(path)
    assert reopened.session(sid)["results"][0]["decision"] == "accept"
    assert reopened.session(sid)["next_trial"] == 1
    assert reopened.decisions(TRIALS[0])[0]["foil"] == {"kind": "nominal"}


def test_one_decision_per_trial_even_when_requests_race(tmp_path: Path) -> None:
    store = Store(tmp_path / "db.sqlite3")
    sid = store.create_session("P1", TRIALS)["session_id"]
    outcomes: list[str] = []

    def answer() -> None:
        try:
            store.add_trial(sid, {"scenario_id": TRIALS[0], "decision": "accept"})
            outcomes.append("ok")
        except ConflictError:
            outcomes.append("conflict")

    threads = [threading.Thread(target=answer) for _ in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert outcomes.count("ok") == 1
    assert len(store.session(sid)["results"]) == 1


def test_unknown_session(tmp_path: Path) -> None:
    with pytest.raises(NotFoundError):
        Store(tmp_path / "db.sqlite3").session("0" * 32)


def test_csv_export_has_one_row_per_session(tmp_path: Path) -> None:
    store = Store(tmp_path / "db.sqlite3")
    done = store.create_session("P1", TRIALS)["session_id"]
    for trial in TRIALS:
        store.add_trial(done, {"scenario_id": trial, "decision": "decline", "decision_time_s": 100.0,
                               "at_time_s": 50.0})
    store.set_questionnaire(done, {"q1": 1, "q2": 2, "q3": 3, "q4": 4, "q5": 5, "q6": 6, "alternatives": "port,\n"
                                   "\"quoted\"", "timing": "", "comments": ""})
    store.create_session("P2", TRIALS)
    rows = list(csv.DictReader(io.StringIO(export_csv(store.sessions()))))
    assert [r["participant"] for r in rows] == ["P1", "P2"]
    assert rows[0]["trial_2_scenario_id"] == TRIALS[1] and rows[0]["trial_2_decision"] == "decline"
    assert rows[0]["q6"] == "6" and rows[0]["alternatives"] == "port,\n\"quoted\""
    assert rows[1]["q1"] == "" and rows[1]["trial_1_decision"] == ""
