"""Helpers of the batch tests: short scenario files written from a template."""

from __future__ import annotations

from pathlib import Path

SCENARIO = """format_version: 1
id: {id}
title: batch test {id}
description: a short encounter for the batch tests
duration_s: {duration}
time_step_s: 0.5
own_ship:
  model: telemetron
  position_m: [0.0, 0.0]
  course_deg: 0.0
  speed_mps: 8.0
  route:
    waypoints_m: [[0.0, 0.0], [5000.0, 0.0]]
    speed_mps: 8.0
targets:
  - id: TS1
    position_m: [{north}, {east}]
    course_deg: {course}
    speed_mps: 8.0
    length_m: 8.45
    width_m: 2.71
"""

HEAD_ON = {"north": 2000.0, "east": 0.0, "course": 180.0, "duration": 220}
CROSSING = {"north": 1200.0, "east": 1200.0, "course": 270.0, "duration": 240}


def write_scenario(folder: Path, scenario_id: str, geometry: dict[str, float]) -> Path:
    path = folder / f"{scenario_id}.yaml"
    path.write_text(SCENARIO.format(id=scenario_id, **geometry), encoding="utf-8")
    return path
