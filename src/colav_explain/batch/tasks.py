"""The unit of work of a batch: one scenario's text in, its summary row and run files out (never an exception).

A task runs in a worker (a spawned process or a Dask worker on another machine), so it takes and returns
only plain, picklable values: the scenario text is read by the batch process and the run files come back
as gzip bytes, which the batch process writes. Workers need no access to the batch's files.
"""

from __future__ import annotations

import gzip
import hashlib
import json
import traceback
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from colav_explain.batch.outcome import summarise, summarise_run
from colav_explain.errors import InputError
from colav_explain.pipeline import RunRecord, run_scenario
from colav_explain.scenario.io import parse_scenario_text, read_bounded

RUNS_DIR = "runs"
"""Sub-folder of the compact run forms and the full run documents."""
FAILURES_DIR = "failures"
"""Sub-folder of the error records of failed scenarios."""

Document = Callable[[RunRecord], dict[str, Any]]
"""Builds the full run document (``present.serialize.run_dict``, injected by the CLI: the batch layer sits below
presentation)."""


@dataclass(frozen=True, slots=True)
class Task:
    """One scenario file to run: how it was named, where it is, and a digest of its bytes."""

    source: str
    """The path as found from the command line (the row's key, with ``sha256``)."""
    path: str
    sha256: str

    @property
    def name(self) -> str:
        """File-name stem of this task's run files, unique per source."""
        return f"{Path(self.source).stem}-{hashlib.sha1(self.source.encode()).hexdigest()[:8]}"


def read_text(source: str) -> tuple[str | None, str | None]:
    """(text, None) of a scenario file read within the scenario limits, or (None, the reason it cannot be read)."""
    try:
        return read_bounded(Path(source)), None
    except InputError as exc:
        return None, "; ".join(str(p) for p in exc.problems)


def file_digest(source: str) -> str:
    """SHA-256 of a file's text (of the reason it cannot be read, for a file that cannot be read)."""
    text, error = read_text(source)
    return hashlib.sha256((text if text is not None else f"unreadable: {error}").encode()).hexdigest()


def gzip_json(document: dict[str, Any]) -> bytes:
    """Compact JSON, gzip-compressed (mtime 0, so identical documents give identical bytes).

    Level 1: about 10 % larger than level 6 and five times faster (for a four-target ferry run, 4 ms
    against 22 ms of a task's 1.2 s).
    """
    text = json.dumps(document, separators=(",", ":"), allow_nan=False)
    return gzip.compress(text.encode(), compresslevel=1, mtime=0)


Files = dict[str, bytes]
"""Run files of a task: path relative to the batch folder → contents."""


def failure_row(task: Task, error: str) -> dict[str, Any]:
    """The row of a scenario that could not be run."""
    return {"source": task.source, "path": task.path, "sha256": task.sha256, "scenario_id": Path(task.source).stem,
            "status": "failed",
            "error": error, "targets": [], "compact_run": None, "full_run": None,
            "failure_record": f"{FAILURES_DIR}/{task.name}.json.gz"}


def run_task(task: Task, text: str | None, read_error: str | None, keep_runs: bool,
             document: Document | None) -> tuple[dict[str, Any], Files]:
    """Run one scenario and return its summary row and run files; every failure becomes a row with its error."""
    record = f"{FAILURES_DIR}/{task.name}.json.gz"
    if text is None:
        error = read_error or f"{task.source}: cannot read the file"
        return failure_row(task, error), {record: gzip_json({"source": task.source, "error": error})}
    try:
        scenario = parse_scenario_text(text, task.source)
        # a run kept in full is made once, with its digest; one kept for a collision is found only after the digest
        outcome, run = summarise_run(scenario) if document is not None and keep_runs else (summarise(scenario), None)
    except InputError as exc:
        error = "; ".join(str(p) for p in exc.problems)
        return failure_row(task, error), {record: gzip_json({"source": task.source, "error": error})}
    except Exception as exc:  # a defect found by the batch: recorded with its traceback, the batch goes on
        error = f"{type(exc).__name__}: {exc}"
        return failure_row(task, error), {record: gzip_json({"source": task.source, "error": error,
                                                              "traceback": traceback.format_exc(), "scenario": text})}
    compact = f"{RUNS_DIR}/{task.name}.compact.json.gz"
    files = {compact: gzip_json(outcome.compact)}
    full = None
    if document is not None and (keep_runs or outcome.collision):
        full = f"{RUNS_DIR}/{task.name}.run.json.gz"
        files[full] = gzip_json(document(run if run is not None else run_scenario(scenario)))
    return ({"source": task.source, "path": task.path, "sha256": task.sha256, **outcome.row, "compact_run": compact,
             "full_run": full, "failure_record": None}, files)
