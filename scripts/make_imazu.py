"""Generate the 22 Imazu-problem scenarios ``scenarios/imazu-01.yaml`` ... ``imazu-22.yaml``.

Source of the geometry: R. Sawada, K. Sato, T. Majima (2021), "Automatic ship collision avoidance using
deep reinforcement learning with LSTM in continuous action spaces", J. Mar. Sci. Technol. 26:509-524,
Table 4 (cases attributed to H. Imazu, 1987), as transcribed in captv89/autonomous-vessel-navigation,
docs/IMAZU.md (commit 5c36a280); this is the consensus reading ("Table A" of the project's reference
notes on scenarios, which agrees with TUD_RL FossenImazu.py), NED: north first, courses clockwise from north.

In the source, the own ship starts at (-6, 0) NM heading 000 and every target ship reaches the origin at
the same time as the own ship. Here the geometry is scaled to our own ship: Telemetron at 8 m/s, a time of
300 s to the common meeting point, so the own ship starts 2400 m south of it. The meeting point is put at
(2400, 0) m so that the own ship starts at (0, 0). A target with speed ratio r (to the own ship) and
course c starts r * 2400 m from the meeting point along its reciprocal course,

    position = meeting_point - r * 2400 * (cos c, sin c),   speed = r * 8 m/s.

Disputed cases follow Table A as given: case 8 is identical to case 5, case 22
is identical to case 15 and case 12 has two targets.

Usage: python scripts/make_imazu.py [OUTPUT_DIR]   (default: the repository's scenarios/ folder)
The output is deterministic: the same table always gives byte-identical files.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

OWN_SPEED_MPS = 8.0
TIME_TO_MEETING_S = 300.0
MEETING_POINT_M = (OWN_SPEED_MPS * TIME_TO_MEETING_S, 0.0)  # (north, east); the own ship starts at (0, 0)
ROUTE_END_M = (6000.0, 0.0)
DURATION_S = 500
TIME_STEP_S = 0.5
TARGET_LENGTH_M = 8.45  # Telemetron-size targets
TARGET_WIDTH_M = 2.71

HO, GW, SO, OT = "head-on", "crossing, own ship gives way", "crossing, own ship stands on", \
    "overtaking (own ship overtakes a slower vessel ahead)"

# Table A (Sawada et al. 2021, Table 4, via captv89 docs/IMAZU.md): per case, the target ships as
# (course in degrees, speed ratio to the own ship, situation for the own ship).
CASES: dict[int, list[tuple[float, float, str]]] = {
    1: [(180, 1.0, HO)],
    2: [(270, 1.0, GW)],
    3: [(0, 0.7, OT)],
    4: [(45, 1.0, SO)],
    5: [(180, 1.0, HO), (270, 1.0, GW)],
    6: [(350, 1.0, GW), (315, 1.0, GW)],
    7: [(0, 0.7, OT), (315, 1.0, GW)],
    8: [(180, 1.0, HO), (270, 1.0, GW)],
    9: [(330, 1.0, GW), (270, 1.0, GW)],
    10: [(270, 1.0, GW), (15, 1.0, SO)],
    11: [(90, 1.0, SO), (330, 1.0, GW)],
    12: [(315, 1.0, GW), (350, 1.0, GW)],
    13: [(180, 1.0, HO), (10, 1.0, SO), (45, 1.0, SO)],
    14: [(350, 1.0, GW), (315, 1.0, GW), (270, 1.0, GW)],
    15: [(0, 0.7, OT), (315, 1.0, GW), (270, 1.0, GW)],
    16: [(45, 0.7, SO), (90, 1.0, SO), (270, 1.0, GW)],
    17: [(0, 0.7, OT), (10, 1.0, SO), (315, 1.0, GW)],
    18: [(225, 1.0, GW), (345, 1.0, GW), (330, 1.0, GW)],
    19: [(15, 1.0, SO), (345, 1.0, GW), (225, 1.0, GW)],
    20: [(0, 0.7, OT), (345, 1.0, GW), (270, 1.0, GW)],
    21: [(345, 1.0, GW), (15, 1.0, SO), (270, 1.0, GW)],
    22: [(0, 0.7, OT), (315, 1.0, GW), (270, 1.0, GW)],
}

CASE_NOTES: dict[int, str] = {
    8: "Case 8 is taken from Table A as given and is therefore identical to case 5 (captv89, TUD_RL and "
       "KangHyoeun agree; the NTNU colav-simulator uses a different case 8).",
    12: "Case 12 is taken from Table A as given, with two targets (captv89, TUD_RL FossenImazu/Imazu); "
        "other transcriptions give it three. As given, its two ships are those of case 6 in the other order.",
    22: "Case 22 is taken from Table A as given and is therefore identical to case 15 (captv89, TUD_RL and "
        "NTNU agree; KangHyoeun 4c807f94 uses a different case 22).",
}

SHORT = {HO: "head-on", GW: "crossing give-way", SO: "crossing stand-on", OT: "overtaking"}


def _num(x: float, digits: int) -> str:
    value = round(x, digits)
    if value == 0.0:
        value = 0.0  # no "-0.0"
    return f"{value:.{digits}f}"


def _relative_bearing_deg(north: float, east: float) -> float:
    """Relative bearing of a point from the own ship at (0, 0) heading 000; + = starboard."""
    return math.degrees(math.atan2(east, north))


def target_state(course_deg: float, ratio: float) -> tuple[float, float, float]:
    """(north_m, east_m, speed_mps) of a target that reaches the meeting point with the own ship."""
    c = math.radians(course_deg)
    reach = ratio * OWN_SPEED_MPS * TIME_TO_MEETING_S
    north = MEETING_POINT_M[0] - reach * math.cos(c)
    east = MEETING_POINT_M[1] - reach * math.sin(c)
    return north, east, ratio * OWN_SPEED_MPS


def _wrap(text: str, width: int = 104, indent: str = "  ") -> list[str]:
    lines, line = [], ""
    for word in text.split():
        if line and len(line) + 1 + len(word) > width:
            lines.append(indent + line)
            line = word
        else:
            line = f"{line} {word}" if line else word
    if line:
        lines.append(indent + line)
    return lines


def render(case: int) -> str:
    ships = CASES[case]
    sid = f"imazu-{case:02d}"
    kinds = sorted({SHORT[s] for _, _, s in ships}, key=list(SHORT.values()).index)
    noun = "target" if len(ships) == 1 else "targets"
    title = f"Imazu case {case}: {len(ships)} {noun} ({', '.join(kinds)})"

    states = [target_state(c, r) for c, r, _ in ships]
    situations = []
    for i, ((course, ratio, situation), (n, e, _)) in enumerate(zip(ships, states, strict=True), start=1):
        bearing = _relative_bearing_deg(n, e)
        side = "dead ahead" if abs(bearing) < 0.05 else (f"{abs(bearing):.1f} deg to "
                                                          f"{'starboard' if bearing > 0 else 'port'}")
        situations.append(f"TS{i} course {course:03.0f}, {ratio:.1f} x own speed, starting "
                          f"{math.hypot(n, e):.0f} m away {side}: {situation}.")
    description = (
        f"Imazu problem case {case} (H. Imazu 1987) from Sawada et al. (2021), Table 4, as transcribed in "
        "captv89/autonomous-vessel-navigation docs/IMAZU.md (Table A of the reference notes), NED reading. "
        "Scaling: own ship Telemetron at 8 m/s heading 000 from (0, 0); time to the common meeting point "
        "(2400, 0) m is 300 s for every ship; each target starts speed ratio x 2400 m from the meeting point "
        "along its reciprocal course, at speed ratio x 8 m/s, so all ships (targets included) are on "
        "collision courses with one another. Situations: " + " ".join(situations)
    )
    if case in CASE_NOTES:
        description += " " + CASE_NOTES[case]

    out = [
        "# Generated by scripts/make_imazu.py; edit the table there, not this file.",
        "format_version: 1",
        f"id: {sid}",
        f"title: \"{title}\"",
        "description: >",
        *_wrap(description),
        f"duration_s: {DURATION_S}",
        f"time_step_s: {TIME_STEP_S}",
        "own_ship:",
        "  model: telemetron",
        "  position_m: [0.0, 0.0]",
        "  course_deg: 0.0",
        f"  speed_mps: {_num(OWN_SPEED_MPS, 2)}",
        "  route:",
        f"    waypoints_m: [[0.0, 0.0], [{_num(ROUTE_END_M[0], 1)}, {_num(ROUTE_END_M[1], 1)}]]",
        f"    speed_mps: {_num(OWN_SPEED_MPS, 2)}",
        "targets:",
    ]
    for i, ((course, _, _), (n, e, speed)) in enumerate(zip(ships, states, strict=True), start=1):
        gap = math.hypot(n, e)
        if gap < TARGET_LENGTH_M / 2.0 + 10.0:
            raise SystemExit(f"{sid}: TS{i} would start {gap:.1f} m from the own ship")
        out += [
            f"  - id: TS{i}",
            f"    position_m: [{_num(n, 1)}, {_num(e, 1)}]",
            f"    course_deg: {_num(course, 1)}",
            f"    speed_mps: {_num(speed, 2)}",
            f"    length_m: {TARGET_LENGTH_M}",
            f"    width_m: {TARGET_WIDTH_M}",
        ]
    return "\n".join(out) + "\n"


def main(argv: list[str]) -> int:
    out_dir = Path(argv[1]) if len(argv) > 1 else Path(__file__).resolve().parents[1] / "scenarios"
    out_dir.mkdir(parents=True, exist_ok=True)
    for case in sorted(CASES):
        path = out_dir / f"imazu-{case:02d}.yaml"
        path.write_text(render(case), encoding="utf-8")
        print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv))
