"""Run many scenarios: expand the inputs, skip what a previous attempt finished, run the rest, write the tables.

Resumable: every finished task appends its row as one JSON line to ``DIR/journal.jsonl`` (flushed and
synced), written only by this process. A batch started again with the same ``DIR`` reads the journal and
runs only the scenarios (source path and content digest) that have no row yet; a line cut short by an
interruption is dropped. The summary tables are rebuilt from the journal, in input order, so they do not
depend on which executor ran the tasks or in which order they finished.
"""

from __future__ import annotations

import json
import os
import sys
from collections.abc import Iterable
from concurrent.futures import FIRST_COMPLETED, Executor, Future, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from colav_explain.batch.executors import describe, open_executor
from colav_explain.batch.manifest import write_manifest
from colav_explain.batch.outcome import warm_up
from colav_explain.batch.tables import write_tables
from colav_explain.batch.tasks import Document, Files, Task, file_digest, read_text, run_task
from colav_explain.errors import ColavError, InputError, Problem
from colav_explain.scenario.library import resolve

JOURNAL = "journal.jsonl"
SCENARIO_SUFFIXES = (".yaml", ".yml", ".json")
"""Files taken from a folder given as input (searched recursively, sorted)."""


@dataclass(frozen=True, slots=True)
class BatchResult:
    """What a batch did."""

    rows: tuple[dict[str, Any], ...]
    """One summary row per input scenario, in input order."""
    ran: int
    """Tasks run by this call (the others were found finished in the journal)."""
    out_dir: Path

    @property
    def failed(self) -> int:
        """Scenarios that could not be run."""
        return sum(r["status"] != "ok" for r in self.rows)

    @property
    def collisions(self) -> int:
        """Runs that ended in a collision."""
        return sum(bool(r.get("collision")) for r in self.rows)


def _inside(path: Path, folder: Path | None) -> bool:
    return folder is not None and path.resolve().is_relative_to(folder)


def expand(inputs: Iterable[str], out_dir: Path | None = None) -> list[Task]:
    """Scenario files named by files, folders (recursively) or library ids; each file once, in input order.

    Files inside ``out_dir`` (the batch's own output, e.g. its manifest) are never inputs.
    """
    tasks: list[Task] = []
    seen: set[str] = set()
    out = out_dir.resolve() if out_dir is not None else None
    for ref in inputs:
        path = Path(ref)
        if path.is_dir():
            files = sorted(p for p in path.rglob("*") if p.is_file() and p.suffix.lower() in SCENARIO_SUFFIXES
                           and not _inside(p, out))
            if not files:
                raise InputError(Problem(ref, "", "expected a folder holding scenario files (.yaml, .yml, .json)"))
        elif path.exists():
            files = [path]
        else:
            files = [resolve(ref)]
            if not files[0].exists():
                raise InputError(Problem(ref, "", "no such scenario file or folder"))
        for f in files:
            source = str(f)
            if source not in seen:
                seen.add(source)
                tasks.append(Task(source, str(f.resolve()), file_digest(source)))
    if not tasks:
        raise InputError(Problem("<inputs>", "", "expected at least one scenario file, folder or library id"))
    return tasks


def read_journal(path: Path) -> dict[tuple[str, str], dict[str, Any]]:
    """Finished rows by (source, sha256); a last line cut short by an interruption is removed from the file."""
    rows: dict[tuple[str, str], dict[str, Any]] = {}
    if not path.exists():
        return rows
    good = 0
    with path.open("rb") as f:
        for line in f:
            try:
                row = json.loads(line)
            except ValueError:
                break
            if not line.endswith(b"\n"):
                break
            rows[(row["source"], row["sha256"])] = row
            good += len(line)
    if good < path.stat().st_size:
        with path.open("r+b") as f:
            f.truncate(good)
    return rows


def _append(journal: Any, row: dict[str, Any]) -> None:
    journal.write(json.dumps(row, separators=(",", ":"), allow_nan=False) + "\n")
    journal.flush()
    os.fsync(journal.fileno())


def _progress(total: int, initial: int, quiet: bool) -> Any:
    from tqdm import tqdm

    return tqdm(total=total, initial=initial, disable=quiet, unit="run", file=sys.stderr, dynamic_ncols=True,
                desc="batch")


def _run_all(executor: Executor, slots: int, todo: list[Task], out: Path, keep_runs: bool,
             document: Document | None, journal: Any, bar: Any) -> None:
    """Keep at most two tasks per slot in flight (one when serial); journal each row as it arrives."""
    window = 2 * slots if slots > 1 else 1
    pending = iter(todo)
    running: dict[Future[tuple[dict[str, Any], Files]], Task] = {}

    def fill() -> None:
        while len(running) < window:
            task = next(pending, None)
            if task is None:
                return
            running[executor.submit(run_task, task, *read_text(task.source), keep_runs, document)] = task

    fill()
    while running:
        done, _ = wait(running, return_when=FIRST_COMPLETED)
        for future in done:
            task = running.pop(future)
            try:
                row, files = future.result()
            except BrokenProcessPool:
                raise ColavError("a worker process died (out of memory?); run the same command again to resume") \
                    from None
            except Exception as exc:  # the task itself never raises: this is the executor (e.g. a lost Dask worker)
                raise ColavError(f"the executor lost {task.source}: {type(exc).__name__}: {exc}; run the same "
                                 f"command again to resume") from None
            for name, data in files.items():  # the run files first: a journalled row always has its files
                (out / name).parent.mkdir(parents=True, exist_ok=True)
                (out / name).write_bytes(data)
            _append(journal, row)
            bar.update(1)
        fill()


def run_batch(inputs: Iterable[str], out_dir: str | Path, workers: int | None = None, dask: str | None = None,
              keep_runs: bool = False, quiet: bool = False, document: Document | None = None) -> BatchResult:
    """Run every scenario of ``inputs`` not yet finished in ``out_dir`` and write the summary tables there.

    ``workers``: parallel tasks (default: the machine's cores; 1 runs in this process). ``dask``: ``local``
    for a LocalCluster of ``workers`` single-threaded processes, or a scheduler address (``tcp://host:8786``).
    ``document``: builds the full run document kept for collisions and with ``keep_runs``.
    """
    if workers is not None and workers < 1:
        raise InputError(Problem("--workers", "", f"expected a positive number of workers, got {workers}"))
    out = Path(out_dir)
    tasks = expand(inputs, out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(Problem(str(out), "", f"cannot create the output folder: {exc.strerror}")) from None
    workers = workers if workers is not None else os.cpu_count() or 1
    finished = read_journal(out / JOURNAL)
    todo = [t for t in tasks if (t.source, t.sha256) not in finished]
    settings = {"workers": workers, "dask": dask, "executor": describe(workers, dask), "keep_runs": keep_runs,
                "inputs": [t.source for t in tasks]}
    write_manifest(out, settings, tasks, finished=False)
    if not quiet and len(todo) < len(tasks):
        print(f"resuming: {len(tasks) - len(todo)} of {len(tasks)} scenarios already done in {out}", file=sys.stderr)
    bar = _progress(len(tasks), len(tasks) - len(todo), quiet)
    try:
        if todo:
            if (workers > 1 and len(todo) > 1 and dask is None) or dask == "local":
                warm_up()  # local workers share this machine's numba cache: fill it once, before they start
            with open_executor(min(workers, len(todo)) if dask is None else workers, dask) as (executor, slots), \
                    (out / JOURNAL).open("a", encoding="utf-8") as journal:
                _run_all(executor, slots, todo, out, keep_runs, document, journal, bar)
    finally:
        bar.close()
    finished = read_journal(out / JOURNAL)
    rows = tuple(finished[(t.source, t.sha256)] for t in tasks)
    write_tables(rows, out)
    write_manifest(out, settings, tasks, finished=True)
    return BatchResult(rows, len(todo), out)
