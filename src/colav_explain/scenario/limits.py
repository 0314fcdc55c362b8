"""Every bound on an input, in one table: reading, physics, time, planner size and the overall cost.

A file that passes these bounds runs within the budget stated in ``docs/scenario-format.md`` (where
each bound is listed with its reason). Other modules take their bounds from here, so a new field can
reuse them (``Field(le=MAX_POSITION_M)``); nothing else in the package hard-codes a limit on input size.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from colav_explain.errors import Problem

# reading a file ----------------------------------------------------------------------------------
MAX_FILE_BYTES = 1_000_000
"""Largest scenario file read (the server's request body limit is the same)."""
MAX_NESTING_DEPTH = 16
"""Deepest nesting of mappings and lists (the format itself needs 4)."""
MAX_NUMBER_CHARS = 40
"""Longest number written in a file (2**53 has 16 digits), checked before it is converted."""
MAX_INT_ABS = 2**53
"""Largest integer magnitude (every integer up to it is exact as a float)."""
MIN_NORMAL_FLOAT = 2.2250738585072014e-308
"""Smallest non-zero float magnitude accepted (subnormal numbers are refused)."""
MAX_TEXT_CHARS = 5_000
"""Longest string value (a description)."""
MAX_NAME_CHARS = 100
"""Longest id (scenario id, target id, vessel model id)."""
MAX_TITLE_CHARS = 200
"""Longest title."""

# physics -----------------------------------------------------------------------------------------
MAX_POSITION_M = 1_000_000.0
"""Largest |north| or |east| of a position or waypoint (1000 km from the frame's origin)."""
MAX_SPEED_MPS = 50.0
"""Fastest ship or route speed (97 kn, above any high-speed craft)."""
MAX_COURSE_DEG = 360.0
"""Largest |course| in degrees."""
MAX_SHIP_LENGTH_M = 500.0
"""Longest ship (the largest ships afloat are about 460 m)."""
MAX_SHIP_WIDTH_M = 100.0
"""Widest ship."""
MAX_DISTANCE_M = 100_000.0
"""Largest guidance or planner distance (LOS lookahead, acceptance radius, d_init, d_close, d_safe)."""
MAX_WAYPOINTS = 1_000
"""Most waypoints of a route."""
MAX_TRACK_POINTS = 20_000
"""Most points of a recorded target track (a 2 h recording at 0.5 s)."""

# time --------------------------------------------------------------------------------------------
MAX_DURATION_S = 7_200.0
"""Longest scenario (two hours)."""
MIN_TIME_STEP_S = 0.01
"""Shortest simulation time step."""
MAX_TIME_STEPS = 20_000
"""Most simulation steps (``duration_s / time_step_s``)."""
MAX_TARGETS = 50
"""Most target ships."""

MAX_LOOK_AHEAD_S = 600.0
"""Longest look-ahead of an explanation for the next decision point."""

# planner -----------------------------------------------------------------------------------------
MIN_PERIOD_S = 1.0
"""Shortest re-planning period."""
MAX_PERIOD_S = 60.0
"""Longest re-planning period."""
MAX_HORIZON_S = 1_200.0
"""Longest prediction horizon (20 minutes)."""
MIN_SAMPLE_STEP_S = 0.1
"""Shortest cost sampling step."""
MAX_SAMPLES = 2_400
"""Most cost samples over the horizon (``horizon_s / sample_step_s``)."""
MIN_PREDICTION_STEP_S = 0.5
"""Shortest integration step of the own-ship rollouts."""
MAX_ROLLOUT_STEPS = 600
"""Most integration steps per rollout (``horizon_s / prediction_step_s``)."""
MAX_COURSE_OFFSETS = 361
"""Most candidate course offsets (every 0.5° over ±90°: dense decision spaces; the run cost estimate bounds
the product of candidates, samples and targets)."""
MAX_SPEED_FACTORS = 11
"""Most candidate speed factors (every 0.1 over [0, 1])."""
MAX_WEIGHT = 1.0e6
"""Largest cost weight (k_coll, kappa, k_p...)."""
MAX_EXPONENT = 10.0
"""Largest exponent p or q of the collision risk."""
MAX_ANGLE_RAD = math.pi
"""Largest planner angle (head-on, overtaking, side dead band)."""

# the overall cost of a run -----------------------------------------------------------------------
ROLLOUT_STEP_UNITS = 3_000
"""Cost units of one sequential rollout step (its numpy call overhead, measured)."""
SIM_STEP_UNITS = 300
"""Cost units of one simulation step per ship."""
MAX_COST_UNITS = 80_000_000
"""Largest estimated run cost; about 15 s on this project's loaded 2-core machine (0.2 µs a unit)."""
MAX_RUN_BYTES = 450_000_000
"""Largest estimated memory of a run (its plans keep every candidate's trajectory)."""


@dataclass(frozen=True, slots=True)
class RunSize:
    """The sizes that set what a closed-loop run costs."""

    plans: int
    """Planning calls: ``duration_s / period_s + 1``."""
    candidates: int
    """Course offsets × speed factors."""
    samples: int
    """Cost samples per candidate: ``horizon_s / sample_step_s``."""
    rollout_steps: int
    """Sequential integration steps per plan: ``horizon_s / prediction_step_s``."""
    targets: int
    steps: int
    """Simulation steps: ``duration_s / time_step_s``."""

    @property
    def cost_units(self) -> float:
        """Estimated run time in cost units: plans × (rollouts + candidates × samples × (1 + targets)) + steps."""
        per_plan = ROLLOUT_STEP_UNITS * self.rollout_steps + self.candidates * self.samples * (1 + self.targets)
        return float(self.plans * per_plan + self.steps * SIM_STEP_UNITS * (1 + self.targets))

    @property
    def memory_bytes(self) -> float:
        """Estimated peak memory: kept trajectories of every plan, one plan's work arrays, the kept states."""
        kept = self.plans * self.samples * (32 * self.candidates + 16 * self.targets + 64)
        work = 128 * self.candidates * self.samples * max(self.targets, 1)
        return float(kept + work + self.steps * 2_000 * (1 + self.targets))


_FACTORS = (("plans", "duration_s", "duration_s / planner.period_s", 100),
            ("candidates", "planner.course_offsets_rad", "planner.course_offsets_rad × planner.speed_factors", 39),
            ("samples", "planner.horizon_s", "planner.horizon_s / planner.sample_step_s", 600),
            ("targets", "targets", "the number of targets", 3))


def cost_problems(size: RunSize, source: str) -> list[Problem]:
    """A problem naming what to reduce when the run would exceed the time or memory budget."""
    over = []
    if size.cost_units > MAX_COST_UNITS:
        over.append(f"an estimated cost of {size.cost_units:.3g} units (budget {MAX_COST_UNITS:.3g}, about 15 s)")
    if size.memory_bytes > MAX_RUN_BYTES:
        over.append(f"an estimated {size.memory_bytes / 1e6:.0f} MB (budget {MAX_RUN_BYTES / 1e6:.0f} MB)")
    if not over:
        return []
    name, key, how, _ = max(_FACTORS, key=lambda f: getattr(size, f[0]) / f[3])
    listing = ", ".join(f"{n} {getattr(size, n)}" for n, *_ in _FACTORS)
    return [Problem(source, key, f"the run would take {' and '.join(over)}: {listing}; reduce the {name} "
                                 f"({how}), or another of these")]
