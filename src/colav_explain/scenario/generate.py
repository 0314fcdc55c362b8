"""Random collision-course encounters as scenario documents, reproducible by seed.

Every encounter is built in the own ship's frame and then rotated (own course uniform in [0°, 360°)) and
shifted (start uniform within ±20 km): the own ship sails a straight route at its planned speed and reaches a
meeting point after ``t_meet``; each target reaches the same point at about the same time, displaced sideways
by a small miss distance, so it is on a collision course. The target's course and speed are drawn from the
ranges of its intended COLREG situation (Rules 13–15, 17: 22.5° head-on and abaft-the-beam sectors) and the
draw is repeated until the geometry at the start has that situation. Target lengths are log-uniform in
8–200 m. The intended role is written into ``description``.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from colav_explain.errors import Problem, ScenarioError
from colav_explain.scenario.io import FORMAT_VERSION, parse_scenario

KINDS = ("head-on", "crossing-give-way", "crossing-stand-on", "overtaking", "overtaken", "multi")
"""Encounter kinds; ``multi`` has 2–5 targets of the other kinds."""
SINGLE_KINDS = KINDS[:-1]

ROLES = {
    "head-on": "head-on (Rule 14): both ships alter course to starboard and pass port to port",
    "crossing-give-way": "crossing from starboard (Rule 15): the own ship gives way and avoids crossing ahead",
    "crossing-stand-on": "crossing from port (Rule 17): the own ship stands on; it may act under 17(a)(ii) and "
                         "must under 17(b), never to port",
    "overtaking": "overtaking (Rule 13): the own ship overtakes a slower vessel and keeps out of its way",
    "overtaken": "overtaken (Rules 13, 17): a faster vessel overtakes the own ship, which stands on",
}
"""The intended role of the own ship, as written into the description."""


@dataclass(frozen=True, slots=True)
class VesselSetup:
    """What the generator needs to know of an own-ship model: speeds and the time to the meeting point."""

    length_m: float
    speed_range_mps: tuple[float, float]
    meet_range_s: tuple[float, float]
    """The own ship reaches the meeting point after a time drawn from this range."""
    after_s: float
    """The run lasts this long after the meeting (passing and return to the route); for a ferry with 3, 4, 5
    targets 200, 120, 100 s, so that the run stays within the run-cost budget of ``scenario.limits``."""
    time_step_s: float


VESSELS = {
    "telemetron": VesselSetup(8.45, (5.0, 10.0), (330.0, 420.0), 300.0, 0.5),
    "ferry": VesselSetup(100.0, (5.0, 8.0), (790.0, 860.0), 300.0, 1.0),
}
"""Own-ship models the generator knows (ids as in the scenario format)."""

_HEAD_ON_DEG, _ABAFT_DEG = 22.5, 112.5


def _wrap_deg(angle: float) -> float:
    return (angle + 180.0) % 360.0 - 180.0


def _situation(rel_course_deg: float, bearing_deg: float, aspect_deg: float, own_speed: float,
               speed: float) -> str:
    """The kind of a single target at the start, with the planner's order of tests (own frame, degrees)."""
    if abs(bearing_deg) > _ABAFT_DEG and speed > own_speed:
        return "overtaken"
    if abs(aspect_deg) > _ABAFT_DEG and own_speed > speed:
        return "overtaking"
    if abs(bearing_deg) < _HEAD_ON_DEG and abs(_wrap_deg(rel_course_deg - 180.0)) < _HEAD_ON_DEG:
        return "head-on"
    return "crossing-give-way" if bearing_deg >= 0.0 else "crossing-stand-on"


def _draw_target(rng: random.Random, kind: str, own_speed: float, t_meet: float,
                 miss_m: float) -> tuple[float, float, float, float, float]:
    """(north_m, east_m, course_deg, speed_mps, length_m) in the own frame (own ship at 0, 0 heading 000)."""
    meet_n = own_speed * t_meet
    for _ in range(1000):
        if kind == "head-on":
            rel, ratio = 180.0 + rng.uniform(-10.0, 10.0), rng.uniform(0.6, 1.5)
        elif kind == "crossing-give-way":
            rel, ratio = -rng.uniform(30.0, 150.0), rng.uniform(0.6, 1.5)
        elif kind == "crossing-stand-on":
            rel, ratio = rng.uniform(30.0, 150.0), rng.uniform(0.6, 1.5)
        elif kind == "overtaking":
            rel, ratio = rng.uniform(-15.0, 15.0), rng.uniform(0.3, 0.65)
        else:
            rel, ratio = rng.uniform(-15.0, 15.0), rng.uniform(1.35, 2.0)
        speed = min(max(ratio * own_speed, 1.5), 16.0)
        c = math.radians(rel)
        arrive = t_meet + rng.uniform(-5.0, 5.0)
        # start so as to pass the meeting point (displaced by the miss distance, across its track) at `arrive`
        n = meet_n - speed * arrive * math.cos(c) - miss_m * math.sin(c)
        e = -speed * arrive * math.sin(c) + miss_m * math.cos(c)
        bearing = math.degrees(math.atan2(e, n))
        aspect = _wrap_deg(math.degrees(math.atan2(-e, -n)) - rel)
        if math.hypot(n, e) > 200.0 and _situation(rel, bearing, aspect, own_speed, speed) == kind:
            length = math.exp(rng.uniform(math.log(8.0), math.log(200.0)))
            return n, e, rel, speed, length
    raise ScenarioError(Problem("<generate>", "kind", f"could not draw a {kind} encounter"))  # pragma: no cover


def _after_s(setup: VesselSetup, vessel: str, n_targets: int) -> float:
    """How long the run lasts after the meeting: shorter for a ferry with 3 or more targets (run-cost budget)."""
    if vessel != "ferry" or n_targets <= 2:
        return setup.after_s
    return {3: 200.0, 4: 120.0}.get(n_targets, 100.0)


def _rotate(n: float, e: float, angle_rad: float, origin: tuple[float, float]) -> list[float]:
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return [round(origin[0] + n * c - e * s, 2), round(origin[1] + n * s + e * c, 2)]


def encounter_document(kind: str, seed: int, index: int, vessel: str = "telemetron") -> dict[str, Any]:
    """One generated encounter as a scenario document (plain dict, degrees and metres as in the files)."""
    if kind not in KINDS:
        raise ScenarioError(Problem("<generate>", "kind", f"unknown kind {kind!r}; expected one of {', '.join(KINDS)}"))
    if vessel not in VESSELS:
        raise ScenarioError(Problem("<generate>", "vessel", f"unknown vessel {vessel!r}; expected one of "
                                                            f"{', '.join(VESSELS)}"))
    setup = VESSELS[vessel]
    rng = random.Random(f"{kind}/{vessel}/{seed}/{index}")
    own_speed = round(rng.uniform(*setup.speed_range_mps), 2)
    t_meet = rng.uniform(*setup.meet_range_s)
    kinds = [rng.choice(SINGLE_KINDS) for _ in range(rng.randint(2, 5))] if kind == "multi" else [kind]
    heading_deg = rng.uniform(0.0, 360.0)
    angle = math.radians(heading_deg)
    origin = (rng.uniform(-20_000.0, 20_000.0), rng.uniform(-20_000.0, 20_000.0))
    targets, roles = [], []
    for i, k in enumerate(kinds, start=1):
        miss = rng.uniform(-0.3, 0.3) * (150.0 if vessel == "telemetron" else 400.0)
        n, e, rel, speed, length = _draw_target(rng, k, own_speed, t_meet + (0.0 if i == 1 else rng.uniform(-40, 40)),
                                                miss)
        targets.append({"id": f"TS{i}", "position_m": _rotate(n, e, angle, origin),
                        "course_deg": round((heading_deg + rel) % 360.0, 2), "speed_mps": round(speed, 2),
                        "length_m": round(length, 1), "width_m": round(max(length / 6.0, 2.0), 1)})
        roles.append(f"TS{i} ({round(length)} m, {speed:.1f} m/s): {ROLES[k]}")
    route_end = _rotate(own_speed * (t_meet + setup.after_s) + 3000.0, 0.0, angle, origin)
    sid = f"gen-{kind}-{vessel}-s{seed}-{index:03d}"
    return {
        "format_version": FORMAT_VERSION, "id": sid,
        "title": f"Generated {kind} encounter {index} (seed {seed}, {vessel} own ship)",
        "description": (f"Generated by `colav-explain generate --kind {kind} --seed {seed} --vessel {vessel}` "
                        f"(encounter {index}); intended kind: {kind}. Own ship at {own_speed} m/s on course "
                        f"{heading_deg:.1f} deg reaches the meeting point after {t_meet:.0f} s. Intended roles: "
                        + "; ".join(roles) + "."),
        "duration_s": float(math.ceil((t_meet + _after_s(setup, vessel, len(kinds))) / 10.0) * 10),
        "time_step_s": setup.time_step_s,
        "own_ship": {"model": vessel, "position_m": [round(origin[0], 2), round(origin[1], 2)],
                     "course_deg": round(heading_deg, 2), "speed_mps": own_speed,
                     "route": {"waypoints_m": [[round(origin[0], 2), round(origin[1], 2)], route_end],
                               "speed_mps": own_speed}},
        "targets": targets,
    }


def generate(kind: str, count: int, seed: int, vessel: str = "telemetron") -> list[dict[str, Any]]:
    """``count`` encounters of one kind, each validated as a scenario (same arguments give the same documents)."""
    if count < 1:
        raise ScenarioError(Problem("<generate>", "count", f"expected a positive count, got {count}"))
    docs = [encounter_document(kind, seed, i, vessel) for i in range(1, count + 1)]
    for doc in docs:
        parse_scenario(doc, f"{doc['id']}.yaml")
    return docs


def write(docs: list[dict[str, Any]], out_dir: str | Path) -> list[Path]:
    """Write the documents as ``<id>.yaml`` files into ``out_dir`` (created if missing); returns the paths."""
    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
        paths = []
        for doc in docs:
            path = out / f"{doc['id']}.yaml"
            path.write_text(yaml.safe_dump(doc, sort_keys=False, width=110), encoding="utf-8")
            paths.append(path)
    except OSError as exc:
        raise ScenarioError(Problem(str(out), "", f"cannot write the scenarios: {exc.strerror}")) from None
    return paths
