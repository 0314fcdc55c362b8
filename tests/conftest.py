"""Shared fixtures: scenarios by library id, cached closed-loop runs, small observation builders, the CLI."""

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
    """Run the real ``colav-explain`` command in a subprocess (``python -m colav_explain``)."""

    def run(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
        env = {k: v for k, v in os.environ.items() if k != "COLAV_EXPLAIN_DEBUG"}
        return subprocess.run([sys.executable, "-m", "colav_explain", *args], capture_output=True, text=True,
                              cwd=cwd or REPO, env=env, timeout=120, check=False)

    return run
