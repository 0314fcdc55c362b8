"""The supervisor page in Debian's chromium: playback, explanations, foils, decisions, study, upload, palettes."""

from __future__ import annotations

import csv
import io
import json
import re
import sqlite3
from pathlib import Path
from typing import Any

import pytest
from webtools import LiveServer, seek_and_wait, wait_until, xai

from colav_explain.explain.api import ask_run, explain_run
from colav_explain.present.explanation_json import explanation_dict
from colav_explain.present.web.palettes import palettes
from colav_explain.present.words import WORDS

pytestmark = pytest.mark.browser

REPO = Path(__file__).resolve().parents[2]
TRIAL_1 = "trial-1-head-on"
TRIAL_4 = "trial-4-crossing-give-way-and-stand-on"


def tid(name: str) -> str:
    return f"[data-testid={name}]"


def text(page: Any, name: str) -> str:
    return page.locator(tid(name)).inner_text().strip()


def foil_text(explanation: Any, role: str) -> str:
    return next(f["text"] for f in explanation_dict(explanation)["foils"] if f["role"] == role)


def set_range(page: Any, name: str, value: float) -> None:
    page.evaluate(f"""(() => {{ const el = document.querySelector('[data-testid={name}]');
        el.value = '{value}'; el.dispatchEvent(new Event('input', {{bubbles: true}})); }})()""")


def key(page: Any, k: str) -> None:
    page.evaluate("document.activeElement && document.activeElement.blur()")
    page.keyboard.press(k)


def run_of(live: LiveServer, scenario_id: str = TRIAL_1) -> Any:
    return live.app.state.runs.get(scenario_id).run


def first_decision(page: Any) -> float:
    return float(xai(page)["decisionTimes"][0])


def test_playback_transport_and_keyboard(open_page: Any) -> None:
    page = open_page(install_clock=True)
    s = xai(page)
    assert s["time"] == 0 and not s["playing"] and s["duration"] > 0
    page.select_option(tid("speed"), "16")
    start_ms = page.evaluate("performance.now()")
    page.click(tid("play"))
    page.clock.run_for(1000)
    s = xai(page)
    # the installed clock also flows with real time: 1 s of it run on, plus however long the calls took (load)
    elapsed_s = (page.evaluate("performance.now()") - start_ms) / 1000.0
    assert elapsed_s >= 1.0
    assert s["playing"] and s["rate"] == 16 and 10.0 <= s["time"] <= 16.0 * elapsed_s + 1e-9, (s["time"], elapsed_s)
    key(page, "Space")
    paused = xai(page)
    assert not paused["playing"]
    page.clock.run_for(1000)
    assert xai(page)["time"] == paused["time"]
    set_range(page, "scrub", 60)
    assert xai(page)["time"] == 60
    key(page, "ArrowRight")
    assert xai(page)["time"] == 65
    key(page, "Shift+ArrowLeft")
    assert xai(page)["time"] == 64.5
    page.click(tid("step-back"))
    assert xai(page)["time"] == 59.5
    key(page, "Home")
    assert xai(page)["time"] == 0
    page.click(tid("next-decision"))
    dp = first_decision(page)
    assert xai(page)["time"] == dp
    key(page, "]")
    key(page, "[")
    assert xai(page)["time"] == dp
    key(page, "-")
    assert xai(page)["rate"] == 8
    start_ms = page.evaluate("performance.now()")  # before play, as above: the clock runs from the key press on
    key(page, "Space")
    page.clock.run_for(500)
    s = xai(page)
    elapsed_s = (page.evaluate("performance.now()") - start_ms) / 1000.0
    assert s["playing"] and dp < s["time"] <= dp + 8.0 * elapsed_s + 1e-9, (s["time"], dp, elapsed_s)
    # on to the end: a jump of the clock (a closed laptop lid, opened again) fires the next frame once, and the time
    # stops at the duration (running every frame of 120 s took about 100 s of the suite)
    page.clock.fast_forward(120_000)
    page.clock.run_for(100)
    s = xai(page)
    assert s["time"] == s["duration"] and not s["playing"]
    assert text(page, "time").startswith(f"t = {s['duration']:.1f} s")
    key(page, "End")
    page.click(tid("rewind"))
    assert xai(page)["time"] == 0
    key(page, "?")
    assert page.locator(tid("help-dialog")).is_visible() and "Space" in text(page, "help-list")
    page.keyboard.press("Escape")
    assert page.locator(tid("help-dialog")).is_hidden()


def test_switching_scenarios_fetches_each_run_once(open_page: Any) -> None:
    page = open_page()
    runs: list[str] = []
    page.on("request", lambda r: runs.append(r.url) if "/api/scenarios/" in r.url else None)
    page.select_option(tid("scenario-select"), TRIAL_4)
    wait_until(page, f"window.__xai.state().scenarioId === '{TRIAL_4}' && window.__xai.state().ready")
    assert "crossing" in text(page, "scenario-title").lower() and f"scenario={TRIAL_4}" in page.url
    page.select_option(tid("scenario-select"), TRIAL_1)
    page.select_option(tid("scenario-select"), TRIAL_4)
    wait_until(page, f"window.__xai.state().scenarioId === '{TRIAL_4}'")
    assert [u.rsplit("/", 1)[1] for u in runs] == [TRIAL_4]


def test_decision_point_action_table_and_explanations_match_the_engine(open_page: Any, live: LiveServer,
                                                                       cli: Any) -> None:
    page = open_page()
    run = run_of(live)
    wait_until(page, "window.__xai.state().ready")
    printed = cli("explain", TRIAL_1).stdout
    dp = first_decision(page)
    at_start = explain_run(run, dp)  # the page explains the next decision point ahead of time
    for role in ("nominal", "alternative"):
        assert text(page, f"explanation-{role}") == foil_text(at_start, role)
        assert foil_text(at_start, role) in printed
    s = seek_and_wait(page, dp - 45)
    expected = explain_run(run, dp - 45)
    assert s["explanation"]["decision_time_s"] == expected.decision_time_s == dp
    assert text(page, "decision-countdown") == f"t = {dp:g} s · in 45 s"
    fact = explanation_dict(expected)["fact"]
    row = text(page, "action-fact")
    assert f"→ {fact['course_deg']:03.0f}°" in row and ("starboard" in row or "port" in row)
    for role in ("fact", "nominal", "alternative"):  # the row labels are the explanation text's (foil_roles)
        assert text(page, f"action-{role}").startswith(WORDS["foil_roles"][role])
    for role in ("nominal", "alternative"):
        assert text(page, f"explanation-{role}") == foil_text(expected, role)
    dashes = {role: page.eval_on_selector(f"{tid('trajectory-' + role)} polyline",
                                          "el => getComputedStyle(el).strokeDasharray")
              for role in ("fact", "alternative", "nominal")}
    assert len(set(dashes.values())) == 3, dashes
    assert page.locator(f"{tid('trajectory-fact')} circle").count() == len(fact["trajectory"]["north_m"])
    assert page.locator("[data-testid^=cpa-fact-]").count() >= 1
    assert page.locator("[data-testid^=prediction-]").count() == len(run.target_ids)
    page.evaluate(f"window.__xai.seek({dp})")
    wait_until(page, "window.__xai.state().ready")
    assert text(page, "decision-countdown").endswith("now")
    later = [d for d in xai(page)["decisionTimes"] if d > dp]
    page.evaluate(f"window.__xai.seek({dp + 2})")
    wait_until(page, "window.__xai.state().ready")
    assert (f"t = {later[0]:g} s" if later else "none ahead") in text(page, "decision-countdown")
    page.evaluate(f"window.__xai.seek({dp - 45})")   # a decision point ahead: its explanation is shown
    wait_until(page, "window.__xai.state().ready")
    page.click(tid("toggle-explanations"))
    assert page.locator(tid("explanation-nominal")).count() == 0
    assert "hidden" in text(page, "explanation-note")
    key(page, "e")
    wait_until(page, "window.__xai.state().ready")
    assert page.locator(tid("explanation-nominal")).is_visible()


def _click_on_polyline(page: Any, selector: str) -> None:
    """A real mouse click on a point of an SVG polyline that no other element covers (and that takes the click)."""
    points = page.evaluate(f"""(() => {{
        const line = document.querySelector("{selector}");
        const box = line.ownerSVGElement.getBoundingClientRect();
        return line.getAttribute("points").split(" ").reverse().map((p) => p.split(",").map(Number))
            .map(([x, y]) => [box.x + x, box.y + y])
            .filter(([x, y]) => document.elementFromPoint(x, y) === line);
    }})()""")
    assert points, f"no uncovered point on {selector}"
    for x, y in points:
        page.mouse.click(x, y)
        if page.evaluate("window.__xai.state().requested !== null"):
            return
    raise AssertionError(f"no click on {selector} was taken")


def test_characteristic_candidate_click_and_question(open_page: Any, live: LiveServer) -> None:
    page = open_page()
    run = run_of(live)
    dp = first_decision(page)
    at = dp - 30
    seek_and_wait(page, at)
    page.select_option(tid("characteristic-select"), "starboard-turn")
    wait_until(page, "window.__xai.state().ready && window.__xai.state().characteristic === 'starboard-turn'")
    assert text(page, "explanation-alternative") == foil_text(explain_run(run, dp, alternative="starboard-turn"),
                                                              "alternative")
    selector = "[data-course-offset='-90'][data-speed-factor='1']"
    _click_on_polyline(page, selector)
    foil = {"kind": "candidate", "course_offset_deg": -90, "speed_factor": 1}
    wait_until(page, "window.__xai.state().requested !== null && window.__xai.state().ready")
    assert xai(page)["requested"] == foil
    expected = explain_run(run, dp, foil, alternative="starboard-turn")
    assert text(page, "explanation-requested") == foil_text(expected, "requested")
    assert page.locator(tid("trajectory-requested")).count() == 1
    question = "why not turn to port?"
    page.fill(tid("question-input"), question)
    page.click(tid("question-submit"))
    wait_until(page, f"document.querySelector('{tid('answer')}').textContent.includes({json.dumps(question)})")
    wait_until(page, "window.__xai.state().ready")
    answer = ask_run(run, question, dp)
    assert answer.interpreted_as in text(page, "answer")
    assert text(page, "explanation-alternative") == foil_text(answer, "alternative")
    page.fill(tid("question-input"), "what is the meaning of life")
    page.click(tid("question-submit"))
    wait_until(page, f"document.querySelector('{tid('question-error')}').textContent.length > 0")


def test_accept_is_stored_and_restored_after_reload(open_page: Any, live: LiveServer) -> None:
    page = open_page()
    dp = first_decision(page)
    seek_and_wait(page, dp - 20)
    page.click(tid("decision-accept"))
    wait_until(page, f"document.querySelector('{tid('decision-status')}').textContent.startsWith('Accepted')")
    with sqlite3.connect(live.db_path) as conn:
        rows = conn.execute("SELECT scenario_id, decision, decision_time_s, at_time_s FROM decisions").fetchall()
    assert (TRIAL_1, "accept", dp, dp - 20) in rows
    page.reload()
    wait_until(page, "document.body.dataset.ready === 'true'")
    seek_and_wait(page, dp - 10)
    assert text(page, "decision-status").startswith("Accepted at t = ")


def test_study_session_is_stored_resumed_and_exported(open_page: Any, live: LiveServer) -> None:
    page = open_page()
    page.click(tid("study-start"))
    page.fill(tid("study-participant"), "P-browser")
    page.click(tid("study-begin"))
    # starting a session runs every trial's scenario first (minutes on a busy two-core machine)
    trials = wait_until(page, "window.__xai.state().study && window.__xai.state().study.trials", 300)
    decisions = ["accept", "decline", "accept", "accept"]
    for i, scenario_id in enumerate(trials):
        if i == 2:
            page.reload()
            wait_until(page, "document.body.dataset.ready === 'true'")
        wait_until(page, f"window.__xai.state().scenarioId === '{scenario_id}' && window.__xai.state().ready "
                         "&& window.__xai.state().explanation.triggered")
        assert f"trial {i + 1} of {len(trials)}" in text(page, "study-banner-text")
        assert page.is_disabled(tid("scenario-select")) and page.is_disabled(tid("upload-button"))  # locked
        page.click(tid(f"decision-{decisions[i]}"))
        if decisions[i] == "decline":
            page.fill(tid("decline-reason-text"), "would call the other vessel first")
            page.click(tid("decline-confirm"))
        wait_until(page, "window.__xai.state().study === null || "
                         f"window.__xai.state().study.results.length === {i + 1}")
    page.locator(tid("questionnaire")).wait_for(state="visible")
    assert text(page, "q1-value") == "not answered"  # not the neutral 5 until moved
    ratings = {"q1": 9, "q2": 8, "q3": 10, "q4": 6, "q5": 4, "q6": 9}
    for k, v in ratings.items():
        set_range(page, k, v)
    page.fill(tid("free-alternatives"), "a port turn when COLREGs allow")
    page.fill(tid("free-timing"), "a minute before the maneuver")
    page.reload()
    wait_until(page, "document.body.dataset.ready === 'true'")
    page.locator(tid("questionnaire")).wait_for(state="visible")
    assert page.input_value(tid("q3")) == "10"
    assert page.input_value(tid("free-timing")) == "a minute before the maneuver"
    page.fill(tid("free-comments"), "useful")
    page.click(tid("questionnaire-submit"))
    page.locator(tid("questionnaire-close")).wait_for(state="visible")
    assert page.locator("a[href*='export']").count() == 0  # the export is the experimenter's, not the participant's
    exported = page.request.get(live.url + "/api/study/export.csv").text()
    row = next(r for r in csv.DictReader(io.StringIO(exported)) if r["participant"] == "P-browser")
    assert [row[f"trial_{i + 1}_decision"] for i in range(4)] == decisions
    assert row["trial_2_comment"] == "would call the other vessel first"
    assert {k: int(row[k]) for k in ratings} == ratings and row["comments"] == "useful"
    with sqlite3.connect(live.db_path) as conn:
        stored = conn.execute("SELECT q1, q6, timing FROM questionnaires WHERE session_id = ?",
                              (row["session_id"],)).fetchone()
    assert stored == (9, 9, "a minute before the maneuver")
    assert page.locator(tid("study-banner")).is_hidden()


def test_upload_shows_validation_errors_with_key_paths(open_page: Any, cli: Any, tmp_path: Path) -> None:
    page = open_page()
    source = (REPO / "scenarios" / f"{TRIAL_1}.yaml").read_text(encoding="utf-8")
    bad = tmp_path / "broken-trial.yaml"
    broken = re.sub(r"(?m)^duration_s: .*$", "duration_s: -5", source.replace(f"id: {TRIAL_1}", "id: broken-trial"))
    bad.write_text(broken.replace("time_step_s: 0.5", "time_step_s: 0.5\nweather: calm"), encoding="utf-8")
    page.set_input_files(tid("upload-input"), str(bad))
    page.locator(tid("upload-problems")).wait_for(state="visible")
    shown = [li.strip() for li in page.locator(f"{tid('upload-problems-list')} li").all_inner_texts()]
    printed = cli("validate", bad.name, cwd=tmp_path).stderr.strip().splitlines()
    assert shown == printed and any("duration_s" in line for line in shown) and any("weather" in line for line in shown)
    good = tmp_path / "uploaded-head-on.yaml"
    good.write_text(source.replace(f"id: {TRIAL_1}", "id: uploaded-head-on"), encoding="utf-8")
    page.set_input_files(tid("upload-input"), str(good))
    wait_until(page, "window.__xai.state().scenarioId === 'uploaded-head-on'")
    assert page.locator(tid("upload-problems")).is_hidden()
    assert page.input_value(tid("scenario-select")) == "uploaded-head-on"


def test_map_overlays_zoom_pan_and_target_table(open_page: Any, live: LiveServer) -> None:
    page = open_page(TRIAL_4)
    seek_and_wait(page, first_decision(page) - 30)
    assert text(page, "vector-mode") == "VECTORS TRUE · 1 min · GND STAB · NORTH UP"
    page.click(f"{tid('display-menu')} summary")
    key(page, "v")
    page.select_option(tid("vector-time"), "2")
    assert text(page, "vector-mode") == "VECTORS RELATIVE · 2 min · GND STAB · NORTH UP"
    assert page.locator(".vector.relative").count() == 2
    page.check(tid("toggle-guard"))
    assert page.locator(tid("guard-ring")).count() == 1
    page.uncheck(tid("toggle-track"))
    assert page.locator("[data-layer=track] .past circle").count() == 0
    page.check(tid("toggle-track"))
    assert page.locator("[data-layer=track] .past circle").count() > 0
    assert page.locator(tid("north-arrow")).is_visible()
    s0 = xai(page)
    own_length = live.app.state.runs.get(TRIAL_4).run.plans[0].observation.own.model.length_m
    hull = page.locator(tid("ship-own")).bounding_box()
    assert max(hull["width"], hull["height"]) == pytest.approx(18, abs=2)
    page.click(tid("zoom-in"))
    assert xai(page)["scale"] == pytest.approx(s0["scale"] * 1.5)
    label = text(page, "scale-bar-label")
    box = page.locator(tid("map")).bounding_box()
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    page.mouse.wheel(0, -600)
    wait_until(page, f"window.__xai.state().scale > {s0['scale'] * 1.6}")
    assert text(page, "scale-bar-label") != label
    before = xai(page)["center"]
    page.mouse.down()
    page.mouse.move(box["x"] + box["width"] / 2 + 120, box["y"] + box["height"] / 2 + 60, steps=5)
    page.mouse.up()
    after = xai(page)["center"]
    assert after["e"] < before["e"] and after["n"] > before["n"]
    page.click(tid("zoom-fit"))
    while xai(page)["scale"] * own_length < 40:
        page.click(tid("zoom-in"))
    page.evaluate("window.__xai.seek(window.__xai.state().time)")
    hull = page.locator(tid("ship-own")).bounding_box()
    true_px = own_length * xai(page)["scale"]
    assert true_px * 0.7 <= max(hull["width"], hull["height"]) <= true_px * 1.05
    page.click(tid("sort-range_m"))
    order = page.eval_on_selector_all("[data-target]", "rows => rows.map(r => r.dataset.target)")
    ranges = {r["target_id"]: r["range_m"] for r in xai(page)["situations"]}
    assert order == sorted(ranges, key=ranges.get)
    page.click(tid("sort-range_m"))
    assert page.eval_on_selector_all("[data-target]", "rows => rows.map(r => r.dataset.target)") == order[::-1]
    page.fill(tid("cpa-limit"), "5000")
    page.fill(tid("tcpa-limit"), "3600")
    page.press(tid("tcpa-limit"), "Enter")
    page.evaluate("document.activeElement.blur()")
    wait_until(page, "document.querySelectorAll('tr[data-target].danger').length === 2")
    assert page.locator(tid("alarm-indicator")).is_visible() and "TS1" in text(page, "alarm-indicator")
    assert "flash" in page.get_attribute(tid("ship-TS1"), "class")
    page.click(tid("ack-TS1"))
    classes = page.get_attribute(tid("ship-TS1"), "class")
    assert "danger" in classes and "flash" not in classes


def test_palette_screenshots(open_page: Any) -> None:
    page = open_page()
    seek_and_wait(page, first_decision(page) - 45)
    shots = REPO / "artifacts" / "screenshots"
    shots.mkdir(parents=True, exist_ok=True)
    for name in ("day", "dusk", "night"):
        page.select_option(tid("palette-select"), name)
        assert page.evaluate("document.documentElement.dataset.palette") == name
        sea = palettes()["palettes"][name]["sea"]
        rgb = tuple(int(sea[i:i + 2], 16) for i in (1, 3, 5))
        assert page.eval_on_selector(".map-pane", "el => getComputedStyle(el).backgroundColor") == f"rgb{rgb}"
        page.screenshot(path=str(shots / f"{name}.png"))  # docs/img/interface-dusk.png is a reviewed copy
    assert all((shots / f"{n}.png").stat().st_size > 20_000 for n in ("day", "dusk", "night"))


def _circles(page: Any, selector: str) -> int:
    return page.locator(f"{selector} circle").count()


def test_target_layer_toggle_hides_prediction_vector_and_track_and_is_restored(open_page: Any) -> None:
    page = open_page(TRIAL_4)
    seek_and_wait(page, first_decision(page) - 30)
    ids = [s["target_id"] for s in xai(page)["situations"]]
    assert len(ids) == 2
    first, other = ids
    cls = page.get_attribute(tid(f"ship-{first}"), "class").split()
    tgt = next(c for c in cls if c.startswith("tgt-"))
    assert _circles(page, tid(f"prediction-{first}")) > 0 and _circles(page, f"[data-layer=track] .past.{tgt}") > 0
    assert page.locator(f".vector.{tgt}").count() == 1
    assert page.is_checked(tid(f"target-toggle-{first}"))
    page.click(tid(f"target-toggle-{first}"))
    assert not page.is_checked(tid(f"target-toggle-{first}"))
    assert page.locator(tid(f"prediction-{first}")).count() == 0
    assert _circles(page, f"[data-layer=track] .past.{tgt}") == 0 and page.locator(f".vector.{tgt}").count() == 0
    assert _circles(page, tid(f"prediction-{other}")) > 0
    assert "dimmed" in page.get_attribute(tid(f"ship-{first}"), "class")
    assert xai(page)["selected"] is None and xai(page)["hidden"] == [first]  # the toggle does not select
    page.reload()
    wait_until(page, "document.body.dataset.ready === 'true'")
    seek_and_wait(page, first_decision(page) - 30)
    assert xai(page)["hidden"] == [first] and not page.is_checked(tid(f"target-toggle-{first}"))
    assert page.locator(tid(f"prediction-{first}")).count() == 0
    page.focus(tid(f"target-toggle-{first}"))
    page.keyboard.press("Space")
    assert xai(page)["hidden"] == [] and page.is_checked(tid(f"target-toggle-{first}"))
    assert _circles(page, tid(f"prediction-{first}")) > 0
    assert "dimmed" not in page.get_attribute(tid(f"ship-{first}"), "class")


def test_selected_target_marks_and_detail_panel(open_page: Any, live: LiveServer) -> None:
    page = open_page(TRIAL_1)
    page.select_option(tid("unit-select"), "m")
    dp = first_decision(page)
    s = seek_and_wait(page, dp - 45)
    doc = page.request.get(f"{live.url}/api/scenarios/{TRIAL_1}").json()
    situation = doc["plans"][s["planIndex"]]["situations"][0]
    target = situation["target_id"]
    assert not page.locator(tid("target-detail")).is_visible()
    page.click(tid(f"target-row-{target}"))
    assert page.locator(tid("target-detail")).is_visible()
    assert text(page, "target-detail-id") == target
    assert text(page, "target-detail-cpa") == f"{round(situation['cpa_m'])} m"
    assert text(page, "target-detail-range") == f"{round(situation['range_m'])} m"
    named = WORDS["situations"][situation["situation"]]
    assert text(page, "target-detail-situation") == (
        named if situation["assessed"] else f"{WORDS['not_assessed']} ({named} by geometry)")
    assert text(page, "target-detail-role") == (WORDS["roles"][situation["role"]] or "–")
    expected = explanation_dict(explain_run(run_of(live), dp))
    fact_cpa = next(m for m in expected["fact"]["measures"]["targets"] if m["id"] == target)["cpa_m"]
    assert text(page, "target-detail-cpa-fact").startswith(f"{round(fact_cpa)} m")
    alternative = next(f for f in expected["foils"] if f["role"] == "alternative")
    alt_cpa = next(m for m in alternative["measures"]["targets"] if m["id"] == target)["cpa_m"]
    assert text(page, "target-detail-cpa-alternative").startswith(f"{round(alt_cpa)} m")
    assert page.locator(tid(f"selected-marks-{target}")).count() == 1
    assert page.get_attribute(tid(f"target-row-{target}"), "aria-selected") == "true"
    range_before = text(page, "target-detail-range")
    seek_and_wait(page, dp + 20)
    later = doc["plans"][xai(page)["planIndex"]]["situations"][0]
    assert text(page, "target-detail-range") == f"{round(later['range_m'])} m" != range_before
    page.click(tid(f"target-row-{target}"))
    assert not page.locator(tid("target-detail")).is_visible()
    assert page.locator(tid(f"selected-marks-{target}")).count() == 0
    page.click(tid(f"ship-{target}"))
    assert xai(page)["selected"] == target and page.locator(tid("target-detail")).is_visible()
    page.click(tid("target-detail-close"))
    assert xai(page)["selected"] is None
    page.focus(tid(f"target-row-{target}"))
    page.keyboard.press("Enter")
    assert xai(page)["selected"] == target and not xai(page)["playing"]
    page.keyboard.press("Enter")
    assert xai(page)["selected"] is None and not xai(page)["playing"]
    page.keyboard.press("Space")  # Space is play/pause wherever the focus is (but a text field)
    assert xai(page)["playing"] and xai(page)["selected"] is None
    page.keyboard.press("Space")
