"""Helpers of the batch tests: short one-target scenario files (a batch of them takes seconds)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

HEAD_ON = {"target": (2000.0, 0.0, 180.0), "duration_s": 220}
CROSSING = {"target": (1200.0, 1200.0, 270.0), "duration_s": 240}


def scenario_doc(scenario_id: str, geometry: dict[str, Any], target_speed_mps: float = 8.0) -> dict[str, Any]:
    """The own ship northbound at 8 m/s on a 5 km route, one Telemetron-size target at ``geometry``."""
    north, east, course = geometry["target"]
    own_route = {"waypoints_m": [[0.0, 0.0], [5000.0, 0.0]], "speed_mps": 8.0}
    return {"format_version": 1, "id": scenario_id, "title": f"batch test {scenario_id}",
            "description": "a short encounter for the batch tests", "duration_s": geometry["duration_s"],
            "time_step_s": 0.5,
            "own_ship": {"model": "telemetron", "position_m": [0.0, 0.0], "course_deg": 0.0, "speed_mps": 8.0,
                         "route": own_route},
            "targets": [{"id": "TS1", "position_m": [north, east], "course_deg": course,
                         "speed_mps": target_speed_mps, "length_m": 8.45, "width_m": 2.71}]}


def write_scenario(folder: Path, scenario_id: str, geometry: dict[str, Any], target_speed_mps: float = 8.0) -> Path:
    """Write ``folder/<id>.yaml`` and return its path."""
    path = folder / f"{scenario_id}.yaml"
    path.write_text(yaml.safe_dump(scenario_doc(scenario_id, geometry, target_speed_mps), sort_keys=False),
                    encoding="utf-8")
    return path
