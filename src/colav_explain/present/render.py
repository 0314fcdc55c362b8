"""PNG snapshots (like the paper's Figure 5 panels) and GIF animations of a run, drawn with Pillow.

They are drawn from the same run document (``serialize.run_dict``) and explanation document
(``Explanation.to_dict``) as the web page, with the same palettes (``web/static/palettes.json``) and
the same line semantics: fact solid, alternative dashed, nominal dotted, requested dash-dot, dots
every 5 s, target predictions as dots in each target's colour, squares at the CPA points.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from PIL import Image, ImageDraw, ImageFont

from colav_explain.errors import InputError, Problem
from colav_explain.explain.api import explain_run
from colav_explain.pipeline import run_scenario
from colav_explain.present import words as voc
from colav_explain.present.explanation_json import explanation_dict
from colav_explain.present.serialize import run_dict
from colav_explain.present.web.palettes import palette as palette_colours
from colav_explain.scenario.library import load

Doc = dict[str, Any]
Point = tuple[float, float]

MAP_SIZE = (760, 720)
PANEL_WIDTH = 460
GIF_SIZE = (560, 560)
GIF_FRAME_MS = 120
MIN_SHIP_PX = 14.0
LINES = {  # role: (palette token, width, dash pattern in px or None, dot radius)
    "fact": ("fact", 3, None, 2.6),
    "alternative": ("alternative", 3, (10, 6), 2.2),
    "nominal": ("nominal", 2, (2, 6), 1.8),
    "requested": ("requested", 3, (14, 4, 3, 4), 2.2),
}


def _font(size: int, bold: bool = False) -> ImageFont.FreeTypeFont | ImageFont.ImageFont:
    try:
        return ImageFont.truetype("DejaVuSans-Bold.ttf" if bold else "DejaVuSans.ttf", size)
    except OSError:
        return ImageFont.load_default(size=size)


def _lerp_track(track: Doc, times: Sequence[float], t: float) -> Point:
    """Position on a {north_m, east_m} polyline sampled at ``times``, at time ``t`` (clamped)."""
    n, e = track["north_m"], track["east_m"]
    if t <= times[0]:
        return n[0], e[0]
    if t >= times[-1]:
        return n[-1], e[-1]
    i = min(int((t - times[0]) / (times[1] - times[0])), len(times) - 2)
    f = (t - times[i]) / (times[i + 1] - times[i])
    return n[i] + (n[i + 1] - n[i]) * f, e[i] + (e[i + 1] - e[i]) * f


def _ship_at(ship: Doc, doc: Doc, t: float) -> tuple[float, float, float]:
    """North, east and course of a ship series of the run document at time ``t``."""
    i = min(max(round(t / doc["time_step_s"]), 0), len(doc["times_s"]) - 1)
    return ship["north_m"][i], ship["east_m"][i], ship["course_deg"][i]


def _line(draw: ImageDraw.ImageDraw, points: Sequence[Point], colour: str, width: int,
          dash: Sequence[int] | None) -> None:
    """A polyline, solid or with a dash pattern (on, off, on, off... in pixels) carried across its vertices."""
    if dash is None:
        draw.line(list(points), fill=colour, width=width, joint="curve")
        return
    k, left, on = 0, float(dash[0]), True
    for (ax, ay), (bx, by) in itertools.pairwise(points):
        length, done = math.hypot(bx - ax, by - ay), 0.0
        while done < length:
            step = min(left, length - done)
            if on:
                f0, f1 = done / length, (done + step) / length
                draw.line([(ax + (bx - ax) * f0, ay + (by - ay) * f0), (ax + (bx - ax) * f1, ay + (by - ay) * f1)],
                          fill=colour, width=width)
            done += step
            left -= step
            if left <= 1e-9:
                k, on = (k + 1) % len(dash), not on
                left = float(dash[k])


class Chart:
    """A north-up metric chart on a Pillow image: world (north, east) to pixels, and its symbols."""

    def __init__(self, image: Image.Image, box: tuple[int, int, int, int], bounds: tuple[float, float, float, float],
                 colours: Doc) -> None:
        self.draw = ImageDraw.Draw(image)
        self.box = box
        self.c = colours
        x0, y0, x1, y1 = box
        min_n, max_n, min_e, max_e = bounds
        margin = 36
        self.scale = min((x1 - x0 - 2 * margin) / max(max_e - min_e, 50.0),
                         (y1 - y0 - 2 * margin) / max(max_n - min_n, 50.0))
        self.centre = ((min_n + max_n) / 2, (min_e + max_e) / 2)
        self.draw.rectangle(box, fill=colours["sea"])

    def xy(self, n: float, e: float) -> Point:
        """Pixel position of a world point."""
        x0, y0, x1, y1 = self.box
        return (x0 + x1) / 2 + (e - self.centre[1]) * self.scale, (y0 + y1) / 2 - (n - self.centre[0]) * self.scale

    def polyline(self, points: Sequence[Point], colour: str, width: int, dash: Sequence[int] | None = None) -> None:
        """A solid or dashed line through pixel points."""
        _line(self.draw, points, colour, width, dash)

    def track(self, track: Doc, role: str) -> None:
        """A trajectory in its role's style with its 5-second dots."""
        token, width, dash, r = LINES[role]
        pts = [self.xy(n, e) for n, e in zip(track["north_m"], track["east_m"], strict=True)]
        self.polyline(pts, self.c[token], width, dash)
        hollow = role == "alternative"
        for x, y in pts:
            self.draw.ellipse((x - r, y - r, x + r, y + r), fill=self.c["sea"] if hollow else self.c[token],
                              outline=self.c[token])

    def dots(self, track: Doc, colour: str, r: float = 1.6) -> None:
        """Equally time-spaced dots (target predictions, past tracks)."""
        for n, e in zip(track["north_m"], track["east_m"], strict=True):
            x, y = self.xy(n, e)
            self.draw.ellipse((x - r, y - r, x + r, y + r), fill=colour)

    def ship(self, n: float, e: float, course_deg: float, length_m: float, width_m: float, colour: str) -> None:
        """A ship-shaped hull at true size, or at the minimum symbol size."""
        length = max(length_m * self.scale, MIN_SHIP_PX)
        width = width_m * self.scale if length_m * self.scale >= MIN_SHIP_PX else max(length * width_m / length_m, 6.0)
        x, y = self.xy(n, e)
        c = math.radians(course_deg)
        shape = [(0.5, 0.0), (0.2, 0.5), (-0.5, 0.5), (-0.5, -0.5), (0.2, -0.5)]
        self.draw.polygon([(x + f * length * math.sin(c) + s * width * math.cos(c),
                            y - f * length * math.cos(c) + s * width * math.sin(c)) for f, s in shape],
                          outline=colour, fill=colour, width=2)

    def cpa(self, own: Point, target: Point, colour: str, label: str, font: Any) -> None:
        """The CPA points of own ship and target, joined, with the CPA distance."""
        (ox, oy), (tx, ty) = self.xy(*own), self.xy(*target)
        self.polyline([(ox, oy), (tx, ty)], colour, 1, (2, 3))
        self.draw.rectangle((ox - 4, oy - 4, ox + 4, oy + 4), outline=colour, width=2)
        self.draw.rectangle((tx - 3, ty - 3, tx + 3, ty + 3), outline=self.c["muted"], width=2)
        self.draw.text((ox + 7, oy - 16), label, fill=self.c["text"], font=font)

    def scale_bar(self, font: Any) -> None:
        """A round-length scale bar in the lower left corner."""
        limit = 120 / self.scale
        unit = 1852.0 if limit >= 1852 else 1.0
        power = 10 ** math.floor(math.log10(limit / unit))
        metres = unit * next((k * power for k in (5, 2, 1) if k * power <= limit / unit), power)
        x0, y1 = self.box[0] + 14, self.box[3] - 14
        x1 = x0 + metres * self.scale
        self.draw.line([(x0, y1 - 6), (x0, y1), (x1, y1), (x1, y1 - 6)], fill=self.c["text"], width=2)
        self.draw.text((x0, y1 - 22), voc.distance(metres), fill=self.c["text"], font=font)

    def north_arrow(self, font: Any) -> None:
        """North up."""
        x, y = self.box[2] - 26, self.box[1] + 14
        self.draw.polygon([(x, y), (x + 8, y + 24), (x, y + 18), (x - 8, y + 24)], fill=self.c["text"])
        self.draw.text((x - 4, y + 26), "N", fill=self.c["text"], font=font)


def _bounds(doc: Doc) -> tuple[float, float, float, float]:
    ns = list(doc["own_ship"]["north_m"]) + [v for s in doc["targets"] for v in s["north_m"]]
    es = list(doc["own_ship"]["east_m"]) + [v for s in doc["targets"] for v in s["east_m"]]
    return min(ns), max(ns), min(es), max(es)


def _draw_world(chart: Chart, doc: Doc, plan: Doc, lines: list[tuple[str, Doc]], t: float, font: Any) -> None:
    """Route, target predictions, trajectories, CPA points, past tracks and ships at time ``t``."""
    c = chart.c
    chart.polyline([chart.xy(n, e) for n, e in doc["own_ship"]["route"]["waypoints_m"]], c["route"], 2, (14, 5, 2, 5))
    colour = {s["id"]: c["targets"][i % len(c["targets"])] for i, s in enumerate(doc["targets"])}
    for p in plan["targets_prediction"]:
        chart.dots(p, colour[p["id"]], 1.8)
    order = ("nominal", "requested", "alternative", "fact")
    for role, entry in sorted(lines, key=lambda x: order.index(x[0])):
        chart.track(entry["trajectory"], role)
    relevant = {s["target_id"] for s in plan["situations"] if s["assessed"]}
    times = plan["prediction_time_s"]
    for role, entry in lines:
        for m in entry["measures"]["targets"]:
            pred = next((p for p in plan["targets_prediction"] if p["id"] == m["id"]), None)
            if pred is None or m["id"] not in relevant or not 0 < m["tcpa_s"] <= times[-1]:
                continue
            chart.cpa(_lerp_track(entry["trajectory"], times, m["tcpa_s"]), _lerp_track(pred, times, m["tcpa_s"]),
                      c[LINES[role][0]], f"CPA {voc.distance(m['cpa_m'])}", font)
    step = round(10.0 / doc["time_step_s"])
    now = round(t / doc["time_step_s"])
    for series, col in [(doc["own_ship"], c["own"]), *[(s, colour[s["id"]]) for s in doc["targets"]]]:
        past = range(max(now - 12 * step, 0), now, step)
        chart.dots({key: [series[key][i] for i in past] for key in ("north_m", "east_m")}, col)
    own = doc["own_ship"]
    chart.ship(*_ship_at(own, doc, t), own["length_m"], own["width_m"], c["own"])
    for s in doc["targets"]:
        n, e, course = _ship_at(s, doc, t)
        chart.ship(n, e, course, s["length_m"], s["width_m"], colour[s["id"]])
        x, y = chart.xy(n, e)
        chart.draw.text((x + 10, y - 18), s["id"], fill=colour[s["id"]], font=font)
    chart.scale_bar(font)
    chart.north_arrow(font)


def _wrap(draw: ImageDraw.ImageDraw, text: str, font: Any, width: float) -> list[str]:
    lines, line = [], ""
    for word in text.split():
        trial = f"{line} {word}".strip()
        if draw.textlength(trial, font=font) > width and line:
            lines.append(line)
            line = word
        else:
            line = trial
    return [*lines, line] if line else lines


def _role_label(entry: Doc) -> str:
    label = str(voc.WORDS["foil_roles"].get(entry["role"], entry["role"]))
    if entry["role"] == "alternative":
        return f"{label} ({voc.WORDS['characteristics'].get(entry['characteristic'], entry['characteristic'])})"
    return label


def _draw_panel(image: Image.Image, x0: int, explanation: Doc, t: float, c: Doc) -> None:
    """The action table with its explanation boxes beneath each foil, and the target table."""
    draw = ImageDraw.Draw(image)
    head, body, small, bold = _font(16), _font(13), _font(12), _font(13, bold=True)
    draw.rectangle((x0, 0, image.width, image.height), fill=c["panel"])
    x, y, right = x0 + 14, 12, image.width - 14
    lead = explanation["decision_time_s"] - t
    when = f"in {voc.seconds(lead)}" if lead >= 1 else "now"
    title = (f"Decision point t = {explanation['decision_time_s']:g} s · {when}" if explanation["triggered"]
             else "No avoidance maneuver ahead")
    draw.text((x, y), "CAS ACTION", fill=c["muted"], font=small)
    draw.text((x, y + 16), title, fill=c["text"], font=head)
    y += 48
    for entry in [explanation["fact"], *explanation["foils"], *explanation.get("unavailable", [])]:
        role = entry["role"]
        token, width, dash, _ = LINES.get(role, LINES["requested"])
        _line(draw, [(x, y + 9), (x + 26, y + 9)], c[token], width, dash)
        draw.text((x + 34, y), _role_label(entry), fill=c["text"], font=bold)
        action = entry["maneuver"] if entry.get("available", True) else "no such alternative"
        draw.text((x + 34, y + 18), action, fill=c["text"], font=body)
        y += 40
        if role == "fact":
            continue
        wrapped = _wrap(draw, entry["text"], body, right - x - 20)
        box_h = 8 + 17 * len(wrapped)
        draw.rectangle((x, y, right, y + box_h), fill=c.get(f"tint_{role}", c["tint_fact"]))
        draw.rectangle((x, y, x + 3, y + box_h), fill=c[token])
        for i, line in enumerate(wrapped):
            draw.text((x + 10, y + 4 + 17 * i), line, fill=c["text"], font=body)
        y += box_h + 10
    y += 8
    draw.text((x, y), "TARGETS", fill=c["muted"], font=small)
    y += 18
    for s in explanation.get("situations", []):
        rule = f", Rule {s['clause']}" if s["clause"] and s["assessed"] else ""
        what = voc.WORDS["situations"][s["situation"]] if s["assessed"] else voc.WORDS["not_assessed"]
        cpa = ("range opening" if s["opening"] else
               f"CPA {voc.distance(s['cpa_m'])} in {voc.seconds(s['tcpa_s'])} if nothing changes")
        line = (f"{s['target_id']}: {what}{rule}; range {voc.distance(s['range_m'])}, bearing "
                f"{voc.course(math.radians(s['bearing_deg']))}, {cpa}")
        for part in _wrap(draw, line, body, right - x):
            draw.text((x, y), part, fill=c["text"], font=body)
            y += 17


def snapshot(doc: Doc, explanation: Doc, t: float, palette: str = "dusk") -> Image.Image:
    """A Figure 5 style panel: the map at time ``t`` with the explained decision point, and the texts."""
    c = palette_colours(palette)
    image = Image.new("RGB", (MAP_SIZE[0] + PANEL_WIDTH, MAP_SIZE[1]), c["panel"])
    chart = Chart(image, (0, 0, *MAP_SIZE), _bounds(doc), c)
    plan = doc["plans"][explanation["plan_index"]]
    lines = [("fact", explanation["fact"]), *[(f["role"], f) for f in explanation["foils"]]]
    _draw_world(chart, doc, plan, lines, t, _font(12))
    chart.draw.text((12, 10), f"{doc['scenario_id']} · t = {t:g} s", fill=c["text"], font=_font(14))
    _draw_panel(image, MAP_SIZE[0], explanation, t, c)
    return image


def animation(doc: Doc, palette: str = "dusk", start_s: float = 0.0) -> list[Image.Image]:
    """One frame per plan from ``start_s``: ships, past tracks, the plan's proposed and nominal trajectories."""
    c = palette_colours(palette)
    bounds, font, frames = _bounds(doc), _font(12), []
    for plan in doc["plans"]:
        t = plan["time_s"]
        if t < start_s:
            continue
        image = Image.new("RGB", GIF_SIZE, c["sea"])
        chart = Chart(image, (0, 0, *GIF_SIZE), bounds, c)
        lines = [("fact", plan["candidates"][plan["chosen_index"]])]
        if plan["nominal_index"] != plan["chosen_index"]:
            lines.append(("nominal", plan["candidates"][plan["nominal_index"]]))
        _draw_world(chart, doc, plan, lines, t, font)
        state = "MANEUVER" if plan["chosen_index"] != plan["nominal_index"] else "autopilot"
        chart.draw.text((12, 10), f"{doc['scenario_id']} · t = {t:g} s · {state}", fill=c["text"], font=_font(14))
        frames.append(image)
    return frames


def render_command(scenario: str, out: str, at_time_s: float | None = None, palette: str = "dusk") -> str:
    """What ``colav-explain render`` does: a .png snapshot or a .gif animation; returns a one-line message."""
    path = Path(out)
    suffix = path.suffix.lower()
    if suffix not in (".png", ".gif"):
        raise InputError(Problem(out, "", "expected an output file ending in .png (snapshot) or .gif (animation)"))
    run = run_scenario(load(scenario))
    doc = run_dict(run)
    try:
        if suffix == ".png":
            t = at_time_s if at_time_s is not None else float(doc["metrics"]["first_maneuver_time_s"] or 0.0)
            explanation = explanation_dict(explain_run(run, t))
            snapshot(doc, explanation, t, palette).save(path)
            return (f"wrote {path}: snapshot at t = {t:g} s, decision point t = {explanation['decision_time_s']:g} s, "
                    f"{palette} palette")
        frames = animation(doc, palette, at_time_s or 0.0)
        frames[0].save(path, save_all=True, append_images=frames[1:], duration=GIF_FRAME_MS, loop=0)
    except OSError as exc:
        raise InputError(Problem(out, "", f"cannot write the file: {exc.strerror or exc}")) from None
    return f"wrote {path}: {len(frames)} frames, one per {doc['params']['period_s']:g} s plan, {palette} palette"
