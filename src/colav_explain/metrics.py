"""Safety metrics of a finished run: realised minimum separation, collision, first manoeuvre."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from colav_explain.pipeline import RunRecord


@dataclass(frozen=True, slots=True)
class TargetMetrics:
    """Realised outcome of the encounter with one target."""

    target_id: str
    min_separation_m: float
    """Smallest centre-to-centre distance over the run."""
    min_separation_time_s: float
    collision: bool
    """True when the hull circles (radius = half length) overlapped."""


@dataclass(frozen=True, slots=True)
class RunMetrics:
    """Outcome of a whole run."""

    targets: tuple[TargetMetrics, ...]
    first_maneuver_time_s: float | None
    """Time of the first plan that added an offset to the autopilot references (None if never)."""
    first_maneuver_course_offset_rad: float | None
    first_maneuver_speed_factor: float | None

    @property
    def collision(self) -> bool:
        """True if the own ship collided with any target."""
        return any(t.collision for t in self.targets)


def run_metrics(run: RunRecord) -> RunMetrics:
    """Compute the metrics of a run from its trajectories and plans."""
    per_target = []
    own_length = run.plans[0].observation.own.model.length_m if run.plans else 0.0
    for i, target_id in enumerate(run.target_ids):
        d = np.hypot(run.own_north_m - run.targets_north_m[i], run.own_east_m - run.targets_east_m[i])
        j = int(np.argmin(d))
        contact = 0.5 * (own_length + run.scenario.targets[i].length_m)
        per_target.append(TargetMetrics(target_id, float(d[j]), float(run.times_s[j]), bool(d[j] < contact)))
    first = next((p for p in run.plans if p.maneuvers), None)
    return RunMetrics(tuple(per_target), first.time_s if first else None,
                      first.chosen_course_offset_rad if first else None,
                      first.chosen_speed_factor if first else None)
