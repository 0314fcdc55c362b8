"""The unit of work of a batch: one scenario file in, one summary row out (never an exception).

A task runs in a worker (a spawned process or a Dask worker), so it takes and returns only plain,
picklable values and writes its own run files into the batch folder.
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

from colav_explain.batch.outcome import summarise
from colav_explain.errors import InputError
from colav_explain.pipeline import RunRecord, run_scenario
from colav_explain.scenario.io import load_scenario_file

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


def file_digest(path: Path) -> str:
    """SHA-256 of a file's bytes (an unreadable file gets the digest of nothing; its task records the error)."""
    try:
        return hashlib.sha256(path.read_bytes()).hexdigest()
    except OSError:
        return hashlib.sha256(b"").hexdigest()


def write_gzip_json(path: Path, document: dict[str, Any]) -> None:
    """Write compact JSON, gzip-compressed (mtime 0, so identical documents give identical files)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    data = json.dumps(document, separators=(",", ":"), allow_nan=False).encode()
    path.write_bytes(gzip.compress(data, mtime=0))


def failure_row(task: Task, error: str) -> dict[str, Any]:
    """The row of a scenario that could not be run."""
    return {"source": task.source, "path": task.path, "sha256": task.sha256, "scenario_id": Path(task.source).stem,
            "status": "failed",
            "error": error, "targets": [], "compact_run": None, "full_run": None,
            "failure_record": f"{FAILURES_DIR}/{task.name}.json.gz"}


def run_task(task: Task, out_dir: str, keep_runs: bool, document: Document | None) -> dict[str, Any]:
    """Run one scenario and return its summary row; every failure becomes a row with its error."""
    out = Path(out_dir)
    try:
        scenario = load_scenario_file(task.path)
        outcome = summarise(scenario)
    except InputError as exc:
        error = "; ".join(str(p) for p in exc.problems)
        write_gzip_json(out / FAILURES_DIR / f"{task.name}.json.gz", {"source": task.source, "error": error})
        return failure_row(task, error)
    except Exception as exc:  # a defect found by the batch: recorded with its traceback, the batch goes on
        error = f"{type(exc).__name__}: {exc}"
        write_gzip_json(out / FAILURES_DIR / f"{task.name}.json.gz",
                        {"source": task.source, "error": error, "traceback": traceback.format_exc()})
        return failure_row(task, error)
    compact = f"{RUNS_DIR}/{task.name}.compact.json.gz"
    write_gzip_json(out / compact, outcome.compact)
    full = None
    if document is not None and (keep_runs or outcome.collision):
        full = f"{RUNS_DIR}/{task.name}.run.json.gz"
        write_gzip_json(out / full, document(run_scenario(scenario)))
    return {"source": task.source, "path": task.path, "sha256": task.sha256, **outcome.row, "compact_run": compact,
            "full_run": full, "failure_record": None}
