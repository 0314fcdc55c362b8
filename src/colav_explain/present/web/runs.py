"""Scenario runs for the server: library and uploaded scenarios, each run once and kept (thread-safe).

Scenario ids are checked against the id pattern and the folder listing before any file is opened, so
nothing outside the scenario folder can be read.
"""

from __future__ import annotations

import gzip
import re
import threading
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

from colav_explain.errors import Problem, ScenarioError
from colav_explain.pipeline import RunRecord, run_scenario
from colav_explain.present.serialize import dumps, run_dict
from colav_explain.present.web.store import ConflictError, NotFoundError, Store
from colav_explain.present.web.workers import WorkerPool
from colav_explain.run_setup import build_params
from colav_explain.scenario.io import load_scenario_file, parse_scenario_text
from colav_explain.scenario.model import Scenario

SCENARIO_ID = r"^[a-z0-9][a-z0-9-]{0,99}$"
"""Pattern of a scenario id (the scenario format's id pattern, bounded in length)."""
UPLOAD_NAME = r"^[^/\\\x00]{1,200}\.(ya?ml|json)$"
"""Pattern of an uploaded file's name: a bare name with a scenario suffix."""
INLINE_TEXT_CHARS = 20_000
"""Uploaded text up to this length is validated in the request's thread (parsing it takes milliseconds)."""
MAX_CACHE_BYTES = 600_000_000
"""Largest total size of the runs kept in memory (each measured as its pickled size)."""


@dataclass(frozen=True, slots=True, eq=False)
class CachedRun:
    """A finished run with its run document, serialised and gzipped once."""

    run: RunRecord
    document_gzip: bytes
    """``run_dict(run)`` as compact JSON, gzip-compressed."""
    origin: str
    """``library`` or ``upload``."""
    nbytes: int = 0
    """Approximate memory held (the pickled size of the run plus the document)."""


def _not_found(scenario_id: str, known: list[str]) -> NotFoundError:
    return NotFoundError(Problem("<request>", "scenario_id", f"no scenario {scenario_id!r}; known ids: "
                                                             f"{', '.join(known)}"))


def validate_text(filename: str, text: str) -> Scenario:
    """Check uploaded scenario text exactly as ``colav-explain validate`` checks a file."""
    if not re.fullmatch(UPLOAD_NAME, filename):
        raise ScenarioError(Problem(filename or "<upload>", "", "expected a bare file name ending in .yaml, "
                                                                ".yml or .json"))
    scenario = parse_scenario_text(text, filename)
    build_params(scenario)
    return scenario


def _document(run: RunRecord) -> bytes:
    return gzip.compress(dumps(run_dict(run)).encode(), compresslevel=6)


def compute_library_run(path: Path) -> CachedRun:
    """Load and run a library scenario file (a worker job)."""
    run = run_scenario(load_scenario_file(path))
    return CachedRun(run, _document(run), "library")


def compute_upload_run(filename: str, text: str, library_ids: list[str]) -> CachedRun:
    """Validate and run uploaded text; its id must not shadow a library scenario (a worker job)."""
    scenario = validate_text(filename, text)
    if scenario.id in library_ids:
        raise ConflictError(Problem(filename, "id", f"{scenario.id!r} is a library scenario; give the "
                                                    "uploaded variant another id (and file name)"))
    run = run_scenario(scenario)
    return CachedRun(run, _document(run), "upload")


def check_text(filename: str, text: str) -> tuple[str, str]:
    """Id and title of valid uploaded text, or ScenarioError (a worker job)."""
    scenario = validate_text(filename, text)
    return scenario.id, scenario.title


class RunCache:
    """Runs by scenario id, each computed once (in a worker) on first request.

    At most ``max_runs`` and ``max_bytes`` are kept in memory, the least recently used dropped first.
    """

    def __init__(self, scenario_dir: Path, store: Store, pool: WorkerPool, max_runs: int = 6,
                 max_bytes: int = MAX_CACHE_BYTES) -> None:
        self.scenario_dir = scenario_dir
        self.store = store
        self.pool = pool
        self.max_runs = max_runs
        self.max_bytes = max_bytes
        self._runs: OrderedDict[str, CachedRun] = OrderedDict()
        self._locks: dict[str, threading.Lock] = {}
        self._titles: dict[str, str] = {}
        self._lock = threading.Lock()

    def library_ids(self) -> list[str]:
        """Ids of the scenario folder's ``*.yaml`` files, sorted."""
        return sorted(p.stem for p in self.scenario_dir.glob("*.yaml") if re.fullmatch(SCENARIO_ID, p.stem))

    def listing(self) -> list[dict[str, str]]:
        """Id, title and origin of every library and uploaded scenario."""
        out = []
        for sid in self.library_ids():
            if sid not in self._titles:
                try:
                    self._titles[sid] = self._library_scenario(sid).title
                except ScenarioError as exc:
                    self._titles[sid] = f"(invalid: {exc.problems[0].message})"
            out.append({"id": sid, "title": self._titles[sid], "origin": "library"})
        return out + [{**u, "origin": "upload"} for u in self.store.uploads()]

    def _library_scenario(self, scenario_id: str) -> Scenario:
        return load_scenario_file(self.scenario_dir / f"{scenario_id}.yaml")

    def _run_in_worker(self, scenario_id: str) -> CachedRun:
        """Compute the run of a known scenario (library first, then uploads) in a worker."""
        if scenario_id in self.library_ids():
            return self._measured(compute_library_run, self.scenario_dir / f"{scenario_id}.yaml")
        source, text = self.store.upload(scenario_id) or ("", "")
        return self._measured(compute_upload_run, source, text, self.library_ids())

    def _measured(self, job: Callable[..., CachedRun], *args: object) -> CachedRun:
        cached, nbytes = self.pool.run_sized(job, *args)
        return replace(cached, nbytes=nbytes)

    @property
    def nbytes(self) -> int:
        """Total size of the runs kept."""
        with self._lock:
            return sum(c.nbytes for c in self._runs.values())

    def require(self, scenario_id: str) -> None:
        """Raise NotFoundError unless ``scenario_id`` names a library or uploaded scenario (nothing is run)."""
        if not (re.fullmatch(SCENARIO_ID, scenario_id) and (scenario_id in self.library_ids()
                                                            or self.store.upload(scenario_id) is not None)):
            raise _not_found(scenario_id, self.library_ids() + [u["id"] for u in self.store.uploads()])

    def get(self, scenario_id: str) -> CachedRun:
        """The run of a scenario, computed on first use (concurrent first requests wait for one run)."""
        if not re.fullmatch(SCENARIO_ID, scenario_id):
            raise _not_found(scenario_id, self.library_ids())
        with self._lock:
            if scenario_id in self._runs:
                self._runs.move_to_end(scenario_id)
                return self._runs[scenario_id]
        self.require(scenario_id)
        with self._lock:
            lock = self._locks.setdefault(scenario_id, threading.Lock())
        with lock:
            with self._lock:
                if scenario_id in self._runs:
                    return self._runs[scenario_id]
            return self._keep(scenario_id, self._run_in_worker(scenario_id))

    def _keep(self, scenario_id: str, cached: CachedRun) -> CachedRun:
        with self._lock:
            self._runs[scenario_id] = cached
            self._runs.move_to_end(scenario_id)
            while len(self._runs) > 1 and (len(self._runs) > self.max_runs
                                           or sum(c.nbytes for c in self._runs.values()) > self.max_bytes):
                self._runs.popitem(last=False)
        return cached

    def validate(self, filename: str, text: str) -> tuple[str, str]:
        """Id and title of valid uploaded text, or ScenarioError; a long text is parsed in a worker."""
        if len(text) <= INLINE_TEXT_CHARS:
            return check_text(filename, text)
        return self.pool.run(check_text, filename, text)

    def add_upload(self, filename: str, text: str) -> tuple[str, CachedRun]:
        """Validate, run (in a worker) and keep an uploaded scenario; its id must not shadow a library one."""
        cached = self._measured(compute_upload_run, filename, text, self.library_ids())
        scenario = cached.run.scenario
        self.store.save_upload(scenario.id, filename, scenario.title, text)
        return scenario.id, self._keep(scenario.id, cached)
