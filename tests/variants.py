"""Scenario documents for the hardening tests: library files with changes, and the largest files the bounds accept."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import yaml

from colav_explain.errors import ScenarioError
from colav_explain.run_setup import build_params
from colav_explain.scenario import limits
from colav_explain.scenario.io import parse_scenario
from colav_explain.scenario.library import library_dir

BASE_ID = "trial-1-head-on"
Change = Callable[[dict[str, Any]], None]


def base_doc(scenario_id: str = BASE_ID) -> dict[str, Any]:
    """A library scenario as the decoded YAML document."""
    return yaml.safe_load((library_dir() / f"{scenario_id}.yaml").read_text(encoding="utf-8"))


def doc_with(name: str, change: Change) -> dict[str, Any]:
    """Trial 1 with the id ``name`` and ``change`` applied."""
    doc = base_doc()
    doc["id"] = name
    change(doc)
    return doc


def set_key(path: str, value: Any) -> Change:
    """A change setting a dotted key path (list indices as numbers) to ``value``."""
    def change(doc: dict[str, Any]) -> None:
        *parents, last = path.split(".")
        node: Any = doc
        for p in parents:
            node = node[int(p)] if p.isdigit() else node.setdefault(p, {})
        node[int(last) if last.isdigit() else last] = value
    return change


def with_targets(n: int) -> Change:
    """A change replacing the targets by ``n`` copies of the first, spread ahead of the own ship."""
    def change(doc: dict[str, Any]) -> None:
        first = doc["targets"][0]
        doc["targets"] = [{**first, "id": f"T{i}", "position_m": [2000.0 + 3.0 * i, 40.0 + 7.0 * (i % 50)]}
                          for i in range(n)]
    return change


def largest(doc: dict[str, Any], name: str) -> dict[str, Any]:
    """``doc`` named ``name`` with the longest duration (a multiple of 5 s) that still validates."""
    doc = {**doc, "id": name}

    def valid(duration_s: float) -> bool:
        try:
            build_params(parse_scenario({**doc, "duration_s": duration_s}, f"{name}.yaml"))
        except ScenarioError:
            return False
        return True

    low, high = 1, int(limits.MAX_DURATION_S // 5)
    assert valid(5.0 * low)
    while low < high:
        mid = (low + high + 1) // 2
        low, high = (mid, high) if valid(5.0 * mid) else (low, mid - 1)
    return {**doc, "duration_s": 5.0 * low}


def maximal_docs() -> dict[str, dict[str, Any]]:
    """The largest files the bounds accept: most plans, candidates, targets, and the longest horizon."""
    candidates = set_key("planner", {"course_offsets_rad": [math.radians(v) for v in range(-90, 91, 5)],
                                     "speed_factors": [round(0.1 * k, 1) for k in range(11)]})
    horizon = set_key("planner", {"horizon_s": limits.MAX_HORIZON_S, "sample_step_s": 0.5,
                                  "prediction_step_s": limits.MAX_HORIZON_S / limits.MAX_ROLLOUT_STEPS})
    return {name: largest(doc_with(name, change), name) for name, change in (
        ("max-plans", with_targets(3)), ("max-candidates", candidates),
        ("max-targets", with_targets(limits.MAX_TARGETS)), ("max-horizon", horizon))}
