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
from dataclasses import dataclass
from pathlib import Path

from colav_explain.errors import Problem, ScenarioError
from colav_explain.pipeline import RunRecord, build_params, run_scenario
from colav_explain.present.serialize import dumps, run_dict
from colav_explain.present.web.store import ConflictError, NotFoundError, Store
from colav_explain.scenario.io import load_scenario_file, parse_scenario_text
from colav_explain.scenario.model import Scenario

SCENARIO_ID = r"^[a-z0-9][a-z0-9-]{0,99}$"
"""Pattern of a scenario id (the scenario format's id pattern, bounded in length)."""
UPLOAD_NAME = r"^[^/\\\x00]{1,200}\.(ya?ml|json)$"
"""Pattern of an uploaded file's name: a bare name with a scenario suffix."""
MAX_UPLOAD_DURATION_S = 3600.0
"""Longest uploaded scenario the server runs (a request must not occupy it for minutes)."""
MAX_UPLOAD_STEPS = 20_000
MAX_UPLOAD_TARGETS = 20


@dataclass(frozen=True, slots=True, eq=False)
class CachedRun:
    """A finished run with its run document, serialised and gzipped once."""

    run: RunRecord
    document_gzip: bytes
    """``run_dict(run)`` as compact JSON, gzip-compressed."""
    origin: str
    """``library`` or ``upload``."""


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


def check_runnable(scenario: Scenario, filename: str) -> None:
    """Refuse uploaded scenarios too large to run within a request."""
    problems = []
    if scenario.duration_s > MAX_UPLOAD_DURATION_S:
        problems.append(Problem(filename, "duration_s", f"expected at most {MAX_UPLOAD_DURATION_S:g} s for an "
                                                        f"uploaded scenario, got {scenario.duration_s:g} s"))
    if scenario.duration_s / scenario.time_step_s > MAX_UPLOAD_STEPS:
        problems.append(Problem(filename, "time_step_s", f"expected at most {MAX_UPLOAD_STEPS} time steps for an "
                                                         "uploaded scenario; use a longer time step"))
    if len(scenario.targets) > MAX_UPLOAD_TARGETS:
        problems.append(Problem(filename, "targets", f"expected at most {MAX_UPLOAD_TARGETS} targets for an "
                                                     f"uploaded scenario, got {len(scenario.targets)}"))
    if problems:
        raise ScenarioError(problems)


class RunCache:
    """Runs by scenario id: each computed once on first request, at most ``max_runs`` kept in memory."""

    def __init__(self, scenario_dir: Path, store: Store, max_runs: int = 6,
                 runner: Callable[[Scenario], RunRecord] = run_scenario) -> None:
        self.scenario_dir = scenario_dir
        self.store = store
        self.max_runs = max_runs
        self._runner = runner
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

    def _scenario(self, scenario_id: str) -> tuple[Scenario, str]:
        """A known scenario (library first, then uploads) and its origin."""
        if scenario_id in self.library_ids():
            return self._library_scenario(scenario_id), "library"
        source, text = self.store.upload(scenario_id) or ("", "")
        return validate_text(source, text), "upload"

    def get(self, scenario_id: str) -> CachedRun:
        """The run of a scenario, computed on first use (concurrent first requests wait for one run)."""
        if not re.fullmatch(SCENARIO_ID, scenario_id):
            raise _not_found(scenario_id, self.library_ids())
        with self._lock:
            if scenario_id in self._runs:
                self._runs.move_to_end(scenario_id)
                return self._runs[scenario_id]
        if scenario_id not in self.library_ids() and self.store.upload(scenario_id) is None:
            raise _not_found(scenario_id, self.library_ids() + [u["id"] for u in self.store.uploads()])
        with self._lock:
            lock = self._locks.setdefault(scenario_id, threading.Lock())
        with lock:
            with self._lock:
                if scenario_id in self._runs:
                    return self._runs[scenario_id]
            scenario, origin = self._scenario(scenario_id)
            return self._keep(scenario_id, self._compute(scenario, origin))

    def _compute(self, scenario: Scenario, origin: str) -> CachedRun:
        run = self._runner(scenario)
        return CachedRun(run, gzip.compress(dumps(run_dict(run)).encode(), compresslevel=6), origin)

    def _keep(self, scenario_id: str, cached: CachedRun) -> CachedRun:
        with self._lock:
            self._runs[scenario_id] = cached
            self._runs.move_to_end(scenario_id)
            while len(self._runs) > self.max_runs:
                self._runs.popitem(last=False)
        return cached

    def add_upload(self, filename: str, text: str) -> tuple[str, CachedRun]:
        """Validate, run and keep an uploaded scenario; its id must not shadow a library scenario."""
        scenario = validate_text(filename, text)
        check_runnable(scenario, filename)
        if scenario.id in self.library_ids():
            raise ConflictError(Problem(filename, "id", f"{scenario.id!r} is a library scenario; give the "
                                                        "uploaded variant another id (and file name)"))
        cached = self._compute(scenario, "upload")
        self.store.save_upload(scenario.id, filename, scenario.title, text)
        return scenario.id, self._keep(scenario.id, cached)
