"""SQLite storage of decisions, study sessions, questionnaires and uploaded scenarios (stdlib ``sqlite3``).

One short-lived connection per operation, WAL journal, every write committed before the call returns,
so nothing entered is lost when the page reloads or the server restarts.
"""

from __future__ import annotations

import json
import os
import sqlite3
import uuid
from collections.abc import Iterator
from contextlib import closing, contextmanager
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from colav_explain.errors import Problem, RequestError

DEFAULT_DB = "colav-explain.sqlite3"
"""Database file used when neither ``db_path`` nor ``$COLAV_EXPLAIN_DB`` is given (in the working folder)."""

_SCHEMA = """
CREATE TABLE IF NOT EXISTS decisions (
    id INTEGER PRIMARY KEY AUTOINCREMENT, created_at TEXT NOT NULL, client_id TEXT, scenario_id TEXT NOT NULL,
    decision_time_s REAL NOT NULL, at_time_s REAL, decision TEXT NOT NULL, characteristic TEXT, foil TEXT,
    comment TEXT);
CREATE TABLE IF NOT EXISTS sessions (
    id TEXT PRIMARY KEY, created_at TEXT NOT NULL, participant TEXT NOT NULL, trials TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS trials (
    session_id TEXT NOT NULL REFERENCES sessions(id), position INTEGER NOT NULL, scenario_id TEXT NOT NULL,
    created_at TEXT NOT NULL, decision TEXT NOT NULL, decision_time_s REAL, at_time_s REAL, comment TEXT,
    PRIMARY KEY (session_id, position));
CREATE TABLE IF NOT EXISTS questionnaires (
    session_id TEXT PRIMARY KEY REFERENCES sessions(id), created_at TEXT NOT NULL,
    q1 INTEGER, q2 INTEGER, q3 INTEGER, q4 INTEGER, q5 INTEGER, q6 INTEGER,
    alternatives TEXT, timing TEXT, comments TEXT);
CREATE TABLE IF NOT EXISTS uploads (
    id TEXT PRIMARY KEY, created_at TEXT NOT NULL, source TEXT NOT NULL, title TEXT NOT NULL, text TEXT NOT NULL);
"""

QUESTION_KEYS = ("q1", "q2", "q3", "q4", "q5", "q6")
"""The rating answers of the questionnaire (0-10)."""
FREE_TEXT_KEYS = ("alternatives", "timing", "comments")
"""The free-text answers of the questionnaire."""


class ConflictError(RequestError):
    """A request that contradicts what is stored (a second decision for a trial, an unknown session...)."""


class NotFoundError(RequestError):
    """A request naming a record that does not exist."""


def default_db_path() -> Path:
    """``$COLAV_EXPLAIN_DB`` if set, else ``colav-explain.sqlite3`` in the working folder."""
    return Path(os.environ.get("COLAV_EXPLAIN_DB") or DEFAULT_DB)


def _now() -> str:
    return datetime.now(UTC).isoformat(timespec="milliseconds")


def _problem(key_path: str, message: str) -> Problem:
    return Problem("<request>", key_path, message)


class Store:
    """The interface's database."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with self._connect() as conn:
            conn.execute("PRAGMA journal_mode=WAL")
            conn.executescript(_SCHEMA)

    @contextmanager
    def _connect(self) -> Iterator[sqlite3.Connection]:
        """A connection whose transaction is committed (or rolled back) and closed on exit."""
        with closing(sqlite3.connect(self.path, timeout=30.0)) as conn:
            conn.row_factory = sqlite3.Row
            conn.execute("PRAGMA foreign_keys=ON")
            with conn:
                yield conn

    # decisions -------------------------------------------------------------------------------------

    def add_decision(self, record: dict[str, Any]) -> dict[str, Any]:
        """Store an accept/decline decision, one per decision point and client; returns the stored record.

        Idempotent by decision point: repeating the stored decision returns the stored record; a
        different decision for a decision point already decided is a ConflictError.
        """
        row = {"created_at": _now(), **record, "foil": json.dumps(record.get("foil"))}
        cols = ("created_at", "client_id", "scenario_id", "decision_time_s", "at_time_s", "decision",
                "characteristic", "foil", "comment")
        with self._connect() as conn:
            conn.execute("BEGIN IMMEDIATE")
            key = (record["scenario_id"], record["decision_time_s"], record.get("client_id"))
            stored = conn.execute("SELECT * FROM decisions WHERE scenario_id = ? AND decision_time_s = ? AND "
                                  "client_id IS ? ORDER BY id LIMIT 1", key).fetchone()
            if stored is None:
                cur = conn.execute(f"INSERT INTO decisions ({','.join(cols)}) VALUES ({','.join('?' * len(cols))})",
                                   [row.get(c) for c in cols])
                return {"id": cur.lastrowid, "created_at": row["created_at"], **record}
        if stored["decision"] != record["decision"]:
            raise ConflictError(_problem("decision_time_s", f"the decision point t = {stored['decision_time_s']:g} s "
                                         f"was already answered ({stored['decision']} at {stored['created_at']}); "
                                         "one decision per decision point"))
        return {**dict(stored), "foil": json.loads(stored["foil"]) if stored["foil"] else None}

    def decisions(self, scenario_id: str | None = None, client_id: str | None = None) -> list[dict[str, Any]]:
        """Stored decisions, oldest first, optionally for one scenario and one client."""
        query, args = "SELECT * FROM decisions WHERE 1=1", []
        for column, value in (("scenario_id", scenario_id), ("client_id", client_id)):
            if value is not None:
                query += f" AND {column} = ?"
                args.append(value)
        with self._connect() as conn:
            rows = conn.execute(query + " ORDER BY id", args).fetchall()
        return [{**dict(r), "foil": json.loads(r["foil"]) if r["foil"] else None} for r in rows]

    # study -----------------------------------------------------------------------------------------

    def create_session(self, participant: str, trials: list[str]) -> dict[str, Any]:
        """Start a study session over ``trials`` (scenario ids, in order)."""
        session_id = uuid.uuid4().hex
        with self._connect() as conn:
            conn.execute("INSERT INTO sessions VALUES (?, ?, ?, ?)",
                         (session_id, _now(), participant, json.dumps(trials)))
        return self.session(session_id)

    def session(self, session_id: str) -> dict[str, Any]:
        """A session with its recorded trials and questionnaire (None until answered)."""
        with self._connect() as conn:
            row = conn.execute("SELECT * FROM sessions WHERE id = ?", (session_id,)).fetchone()
            if row is None:
                raise NotFoundError(_problem("session_id", f"no study session {session_id!r}"))
            trials = conn.execute("SELECT * FROM trials WHERE session_id = ? ORDER BY position",
                                  (session_id,)).fetchall()
            answers = conn.execute("SELECT * FROM questionnaires WHERE session_id = ?", (session_id,)).fetchone()
        planned = json.loads(row["trials"])
        results = [{k: r[k] for k in ("position", "scenario_id", "decision", "decision_time_s", "at_time_s",
                                      "comment", "created_at")} for r in trials]
        questionnaire = None if answers is None else {k: answers[k] for k in
                                                      ("created_at", *QUESTION_KEYS, *FREE_TEXT_KEYS)}
        return {"session_id": row["id"], "participant": row["participant"], "created_at": row["created_at"],
                "trials": planned, "results": results, "next_trial": len(results) if len(results) < len(planned)
                else None, "questionnaire": questionnaire, "complete": questionnaire is not None}

    def add_trial(self, session_id: str, record: dict[str, Any]) -> dict[str, Any]:
        """Record the decision of the session's next trial (one decision per trial, in order)."""
        session = self.session(session_id)
        position = session["next_trial"]
        if position is None:
            raise ConflictError(_problem("scenario_id", "every trial of this session already has a decision"))
        expected = session["trials"][position]
        if record["scenario_id"] != expected:
            raise ConflictError(_problem("scenario_id", f"trial {position + 1} is {expected!r}, "
                                                        f"got {record['scenario_id']!r}"))
        cols = ("session_id", "position", "scenario_id", "created_at", "decision", "decision_time_s",
                "at_time_s", "comment")
        row = {**record, "session_id": session_id, "position": position, "created_at": _now()}
        try:
            with self._connect() as conn:
                conn.execute(f"INSERT INTO trials ({','.join(cols)}) VALUES ({','.join('?' * len(cols))})",
                             [row.get(c) for c in cols])
        except sqlite3.IntegrityError:  # a concurrent request recorded this trial first
            raise ConflictError(_problem("scenario_id", f"trial {position + 1} already has a decision")) from None
        return self.session(session_id)

    def set_questionnaire(self, session_id: str, answers: dict[str, Any]) -> dict[str, Any]:
        """Store the questionnaire once every trial has its decision (a later submission replaces it)."""
        session = self.session(session_id)
        if session["next_trial"] is not None:
            raise ConflictError(_problem("session_id", f"trial {session['next_trial'] + 1} has no decision yet; "
                                                       "the questionnaire follows the trials"))
        cols = ("session_id", "created_at", *QUESTION_KEYS, *FREE_TEXT_KEYS)
        row = {**answers, "session_id": session_id, "created_at": _now()}
        with self._connect() as conn:
            conn.execute(f"INSERT OR REPLACE INTO questionnaires ({','.join(cols)}) "
                         f"VALUES ({','.join('?' * len(cols))})", [row.get(c) for c in cols])
        return self.session(session_id)

    def sessions(self) -> list[dict[str, Any]]:
        """Every session, oldest first."""
        with self._connect() as conn:
            ids = [r["id"] for r in conn.execute("SELECT id FROM sessions ORDER BY created_at, id")]
        return [self.session(i) for i in ids]

    # uploaded scenarios ----------------------------------------------------------------------------

    def save_upload(self, scenario_id: str, source: str, title: str, text: str) -> None:
        """Keep an uploaded scenario's text (a later upload with the same id replaces it)."""
        with self._connect() as conn:
            conn.execute("INSERT OR REPLACE INTO uploads VALUES (?, ?, ?, ?, ?)",
                         (scenario_id, _now(), source, title, text))

    def upload(self, scenario_id: str) -> tuple[str, str] | None:
        """``(source, text)`` of an uploaded scenario, or None."""
        with self._connect() as conn:
            row = conn.execute("SELECT source, text FROM uploads WHERE id = ?", (scenario_id,)).fetchone()
        return None if row is None else (row["source"], row["text"])

    def uploads(self) -> list[dict[str, str]]:
        """Id and title of every uploaded scenario, sorted by id."""
        with self._connect() as conn:
            return [dict(r) for r in conn.execute("SELECT id, title FROM uploads ORDER BY id")]
