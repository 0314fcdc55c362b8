"""Plain-text summary of a run for the terminal."""

from __future__ import annotations

from colav_explain.metrics import run_metrics
from colav_explain.pipeline import RunRecord
from colav_explain.planner import encounter as enc
from colav_explain.units import deg


def offset_words(course_offset_rad: float, speed_factor: float) -> str:
    """A behaviour by its offsets from the autopilot: '30° to starboard of the autopilot's course, route speed'.

    A zero course offset is following the route (LOS), not holding a course.
    """
    angle = round(deg(course_offset_rad))
    turn = ("follow the route" if angle == 0
            else f"{abs(angle)}° to {'starboard' if angle > 0 else 'port'} of the autopilot's course")
    speed = ("route speed" if speed_factor == 1.0 else "stop" if speed_factor == 0.0
             else f"{speed_factor:g} × route speed")
    return f"{turn}, {speed}"


def run_summary(run: RunRecord) -> str:
    """Per target: situation at first sight, minimum separation and when; the first manoeuvre; collision."""
    m = run_metrics(run)
    lines = [f"{run.scenario.id}: {run.scenario.title}"]
    first_plan = run.plans[0]
    for i, t in enumerate(m.targets):
        code = int(first_plan.encounter.situation[i])
        rule = f" (Rule {enc.RULES[code]})" if enc.RULES[code] else ""
        lines.append(f"  {t.target_id:<6} {enc.SITUATIONS[code]}{rule}: minimum separation {t.min_separation_m:.0f} m"
                     f" at t = {t.min_separation_time_s:.1f} s{'  COLLISION' if t.collision else ''}")
    if m.first_maneuver_time_s is None:
        lines.append("  first manoeuvre: none (the autopilot was followed throughout)")
    else:
        words = offset_words(m.first_maneuver_course_offset_rad or 0.0, m.first_maneuver_speed_factor or 1.0)
        lines.append(f"  first manoeuvre: t = {m.first_maneuver_time_s:.1f} s, {words}")
    lines.append(f"  collision: {'yes' if m.collision else 'no'}")
    return "\n".join(lines)
