"""Shared fixtures: scenarios by library id, cached closed-loop runs, small observation builders, the CLI.

Also the hooks for running the suite on two processes (``make test``: ``pytest -n 2 --dist loadgroup``).
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

import pytest

from colav_explain.pipeline import RunRecord, run_scenario
from colav_explain.scenario import library
from colav_explain.scenario.model import OwnShipSpec, Route, Scenario, TargetSpec
from colav_explain.sim.state import Observation
from colav_explain.sim.world import initial_world, observe

REPO = Path(__file__).resolve().parents[1]
"""The repository root (the folder holding ``src/`` and ``scenarios/``)."""
BROWSER_GROUP = "browser"
"""The pytest-xdist group of every test that drives chromium or uses the shared live server."""


def _uses_the_browser(item: pytest.Item) -> bool:
    fixtures = set(getattr(item, "fixturenames", ()))
    return item.get_closest_marker("browser") is not None or bool(fixtures & {"browser", "live"})


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """On a pytest-xdist worker: one group per test file, so that module-scoped fixtures are computed once, and
    one group for all browser and live-server tests, so that one chromium and one live server serve them all.

    The browser group, the longest, is put first so that it is handed out first (``--dist loadgroup`` hands out
    groups in collection order); every worker sorts the same way, so the collections agree.
    """
    if not hasattr(config, "workerinput"):
        return
    for item in items:
        group = BROWSER_GROUP if _uses_the_browser(item) else item.nodeid.split("::")[0]
        item.add_marker(pytest.mark.xdist_group(group))
    items.sort(key=lambda item: not _uses_the_browser(item))  # stable: file and parameter order are kept


def pytest_sessionstart(session: pytest.Session) -> None:
    """Before pytest-xdist starts its workers: fill numba's on-disk cache once (a clean clone has none).

    Otherwise both workers, and the CLI subprocesses they start, would compile the same kernels at once
    (about 10 s of CPU each). Numba writes its cache files atomically, so what is compiled later is safe too.
    """
    config = session.config
    if hasattr(config, "workerinput") or not getattr(config.option, "numprocesses", None):
        return
    from colav_explain.batch.outcome import warm_up
    from colav_explain.bench import bench_observation
    from colav_explain.explain.api import explain_run
    from colav_explain.planner.params import SbmpcParams
    from colav_explain.planner.sbmpc import NOMINAL_MEMORY, plan

    warm_up()
    explain_run(run_scenario(library.load("trial-4-crossing-give-way-and-stand-on")), 0.0)
    # hazard-only targets: the per-column measure, `_answering` and the restarted second rollout
    plan(bench_observation(10), NOMINAL_MEMORY, SbmpcParams())


@pytest.fixture(scope="session")
def scenario_by_id() -> Callable[[str], Scenario]:
    """Load a library scenario by id (``trial-1-head-on``); each id is read from disk once per session."""
    cache: dict[str, Scenario] = {}

    def load(scenario_id: str) -> Scenario:
        if scenario_id not in cache:
            cache[scenario_id] = library.load(scenario_id)
        return cache[scenario_id]

    return load


@pytest.fixture(scope="session")
def run_by_id(scenario_by_id: Callable[[str], Scenario]) -> Callable[[str], RunRecord]:
    """The closed-loop run of a library scenario, computed once per session (runs are deterministic)."""
    cache: dict[str, RunRecord] = {}

    def run(scenario_id: str) -> RunRecord:
        if scenario_id not in cache:
            cache[scenario_id] = run_scenario(scenario_by_id(scenario_id))
        return cache[scenario_id]

    return run


def make_scenario(own: tuple[float, float, float, float],
                  targets: Sequence[tuple[str, float, float, float, float]] = (),
                  route_course_deg: float | None = None, route_length_m: float = 10_000.0,
                  waypoints_m: Sequence[tuple[float, float]] | None = None, model: str = "telemetron",
                  target_length_m: float = 8.45, duration_s: float = 300.0) -> Scenario:
    """An in-memory scenario. ``own`` = (north_m, east_m, course_deg, speed_mps); each target is
    (id, north_m, east_m, course_deg, speed_mps). The route starts at the own ship and runs along
    ``route_course_deg`` (default: the own course) unless ``waypoints_m`` is given."""
    n, e, course_deg, speed = own
    if waypoints_m is None:
        c = math.radians(course_deg if route_course_deg is None else route_course_deg)
        waypoints_m = ((n, e), (n + route_length_m * math.cos(c), e + route_length_m * math.sin(c)))
    route = Route(tuple((float(a), float(b)) for a, b in waypoints_m), speed if speed > 0 else 8.0)
    own_spec = OwnShipSpec(model, float(n), float(e), math.radians(course_deg), float(speed), route)
    tgs = tuple(TargetSpec(tid, float(tn), float(te), math.radians(tc), float(ts), target_length_m, 2.71)
                for tid, tn, te, tc, ts in targets)
    return Scenario(1, "test", "test", "", duration_s, 0.5, own_spec, tgs)


@pytest.fixture(scope="session")
def scenario_of() -> Callable[..., Scenario]:
    """Factory of in-memory scenarios (see :func:`make_scenario`)."""
    return make_scenario


@pytest.fixture(scope="session")
def observation_of() -> Callable[..., Observation]:
    """Factory of the t = 0 observation of an in-memory scenario (same arguments as :func:`make_scenario`)."""

    def build(*args: object, **kwargs: object) -> Observation:
        return observe(initial_world(make_scenario(*args, **kwargs)))

    return build


@pytest.fixture(scope="session")
def cli() -> Callable[..., subprocess.CompletedProcess[str]]:
    """Run the real ``colav-explain`` command in a subprocess (``python -m colav_explain``).

    As a shell runs it: with Python's bytecode cache even where ``PYTHONDONTWRITEBYTECODE`` is set, so that each
    command does not compile every module of the package from source again (~0.3 s of CPU).
    """

    def run(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
        env = {k: v for k, v in os.environ.items() if k not in ("COLAV_EXPLAIN_DEBUG", "PYTHONDONTWRITEBYTECODE")}
        return subprocess.run([sys.executable, "-m", "colav_explain", *args], capture_output=True, text=True,
                              cwd=cwd or REPO, env=env, timeout=120, check=False)

    return run
