"""The built-in scenario library: ``scenarios/*.yaml`` in the repository, loaded by id or by path."""

from __future__ import annotations

import os
from pathlib import Path

from colav_explain.errors import Problem, ScenarioError
from colav_explain.scenario.io import load_scenario_file
from colav_explain.scenario.model import Scenario


def library_dir() -> Path:
    """The scenario folder: ``$COLAV_EXPLAIN_SCENARIOS`` if set, else the repository's ``scenarios/``."""
    env = os.environ.get("COLAV_EXPLAIN_SCENARIOS")
    return Path(env) if env else Path(__file__).resolve().parents[3] / "scenarios"


def list_ids() -> list[str]:
    """Ids of every scenario in the library, sorted."""
    return sorted(p.stem for p in library_dir().glob("*.yaml"))


def resolve(ref: str) -> Path:
    """Path of a scenario given by library id or by file path."""
    candidate = Path(ref)
    if candidate.suffix.lower() in {".yaml", ".yml", ".json"} or candidate.exists():
        return candidate
    path = library_dir() / f"{ref}.yaml"
    if not path.exists():
        known = ", ".join(list_ids())
        raise ScenarioError(Problem(ref, "", f"no scenario file and no library scenario with this id; "
                                             f"library ids: {known}"))
    return path


def load(ref: str) -> Scenario:
    """Load a scenario by library id (``trial-1-head-on``) or by path."""
    return load_scenario_file(resolve(ref))
