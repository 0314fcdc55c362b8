"""The supervisor display at laptop and desktop sizes (issue 11): every hazard marked, one decision per
decision point, keyboard, layout, ECDIS overlays, accessibility (axe-core), study integrity, and the
pure JavaScript functions of the page (formatting, plan lookup, interpolation) run in the browser.

One browser context and page per viewport size, shared by the tests of this module (the machine is small).
"""

from __future__ import annotations

import json
import sqlite3
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from webtools import LiveServer, wait_until

from colav_explain.present import words

pytestmark = pytest.mark.browser

REPO = Path(__file__).resolve().parents[2]
AXE = REPO / ".venv" / "axe" / "node_modules" / "axe-core" / "axe.min.js"
TRIALS = ["trial-1-head-on", "trial-2-crossing", "trial-3-two-head-on", "trial-4-crossing-give-way-and-stand-on"]
THREE_TARGETS = "imazu-13"
SIZES = {"1600x1000": (1600, 1000), "1280x720": (1280, 720)}


def tid(name: str) -> str:
    return f"[data-testid={name}]"


@pytest.fixture(scope="module", params=list(SIZES))
def shared(request: pytest.FixtureRequest, browser: Any, live: LiveServer) -> Iterator[Any]:
    """One page per viewport size for the whole module; page errors fail the module."""
    w, h = SIZES[request.param]
    context = browser.new_context(viewport={"width": w, "height": h})
    page = context.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.set_default_timeout(60_000)
    page.size_name = request.param  # type: ignore[attr-defined]
    yield page
    context.close()
    assert not errors, errors


def open_scenario(page: Any, live: LiveServer, scenario: str) -> dict[str, Any]:
    """Open a scenario afresh (empty localStorage) and return its run document."""
    page.goto(live.url + "/")
    page.evaluate("localStorage.clear()")
    page.goto(live.url + f"/?scenario={scenario}")
    wait_until(page, f"document.body.dataset.ready === 'true' && window.__xai.state().scenarioId === '{scenario}'", 90)
    return json.loads(_doc(live, scenario))


def _doc(live: LiveServer, scenario: str) -> str:
    import gzip

    return gzip.decompress(live.app.state.runs.get(scenario).document_gzip).decode()


def seek(page: Any, t: float) -> None:
    page.evaluate(f"window.__xai.seek({t})")
    wait_until(page, "window.__xai.state().ready", 60)


def decision_points(doc: dict[str, Any]) -> list[float]:
    """Independent truth: plans whose chosen maneuver differs from the previous plan's and is not the nominal."""
    out, last = [], None
    for p in doc["plans"]:
        c = p["candidates"][p["chosen_index"]]
        m = None if p["chosen_index"] == p["nominal_index"] else (c["course_offset_deg"], c["speed_factor"])
        if m is not None and m != last:
            out.append(p["time_s"])
        last = m
    return out


def in_view(page: Any, name: str) -> bool:
    box = page.locator(tid(name)).bounding_box()
    vw, vh = page.viewport_size["width"], page.viewport_size["height"]
    return box is not None and box["y"] >= 0 and box["y"] + box["height"] <= vh and box["x"] + box["width"] <= vw


# ------------------------------------------------------------------------------------------ pure JS functions


SITUATIONS = [  # (situation, role, clause, stand_on_stage, costed_stand_on_stage) as in the run document
    ("head-on", "give-way", "14", "none", "none"), ("crossing-give-way", "give-way", "15", "none", "none"),
    ("crossing-stand-on", "stand-on", "17(a)(i)", "17(a)(i)", "none"),
    ("crossing-stand-on", "stand-on", "17(a)(i)", "17(a)(i)", "17(a)(i)"),
    ("overtaken", "stand-on", "17(b)", "17(b)", "17(b)"), ("overtaking", "give-way", "13", "none", "none"),
    ("none", "none", None, "none", "none"),
]


def test_pure_functions_in_the_browser(shared: Any, live: LiveServer) -> None:
    page = shared
    page.goto(live.url + "/")
    wait_until(page, "document.body.dataset.ready === 'true'", 90)
    r = page.evaluate("""async () => {
        const SITUATIONS = """ + json.dumps(SITUATIONS) + """;
        const f = await import('/static/format.js');
        const run = await import('/static/run.js');
        const map = await import('/static/map.js');
        const words = await (await fetch('/api/words')).json();
        const plans = [[0, 6, 6, 0, 1], [5, 9, 6, 45, 1], [10, 9, 6, 45, 1], [15, 8, 6, 30, 1],
                       [20, 6, 6, 0, 1], [25, 9, 6, 45, 1]]
          .map(([t, chosen, nominal, off, fac]) => {
            const candidates = [];
            candidates[chosen] = { course_offset_deg: off, speed_factor: fac };
            candidates[nominal] = candidates[nominal] || { course_offset_deg: 0, speed_factor: 1 };
            return { time_s: t, chosen_index: chosen, nominal_index: nominal, candidates };
          });
        const placer = new map.LabelPlacer();
        const a = placer.place(100, 100, 'TS1 1.2 cbl');
        const b = placer.place(100, 100, 'TS2 0.5 cbl');
        const overlap = a.box[0] < b.box[2] && a.box[2] > b.box[0] && a.box[1] < b.box[3] && a.box[3] > b.box[1];
        return {
          stbd: f.maneuverLabel({ role: 'fact', headingDeg: 0, courseDeg: 45 }),
          fromHeading: f.maneuverLabel({ role: 'fact', headingDeg: 32, courseDeg: 29 }),
          nominalTurn: f.maneuverLabel({ role: 'nominal', headingDeg: 32, courseDeg: 344 }),
          nominalHold: f.maneuverLabel({ role: 'nominal', headingDeg: 327.2, courseDeg: 327 }),
          slow: f.maneuverLabel({ role: 'alternative', headingDeg: 0, courseDeg: 0, speedFactor: 0.5, speedMps: 4 }),
          stop: f.maneuverLabel({ role: 'alternative', headingDeg: 350, courseDeg: 20, speedFactor: 0 }),
          turns: [f.turnDeg(350, 10), f.turnDeg(10, 350), f.turnDeg(0, 180)],
          nm: [f.distance(1852 * 1.25), f.distance(185.2 * 3), f.distance(215.4, 'm'), f.distance(null)],
          rot: [f.rateOfTurn(6), f.rateOfTurn(-3.25), f.rateOfTurn(0.01)],
          countdown: [f.countdown(20), f.countdown(0.2), f.countdown(-5)],
          dps: run.decisionPoints(plans),
          pending: [[5, 15, 25, 0], [5, 15, 25, 5.2], [5, 15, 25, 5.3], [5, 9]]
            .map((a) => run.pendingDecision(a.slice(0, -1), a[a.length - 1])),
          planAt: [-1, 4.99, 5, 99].map((t) => run.planIndexAt(plans, t)),
          since: run.inForceSince(plans, 2).time_s,
          point: run.pointAt({ north_m: [0, 10, 30], east_m: [0, -10, 10] }, [0, 5, 10], 7.5),
          beyond: run.pointAt({ north_m: [0, 10], east_m: [0, 10] }, [0, 5], 9),
          angles: [run.lerpAngle(350, 10, 0.5), run.lerpAngle(10, 350, 0.25), run.lerpAngle(90, 270, 0)],
          overlap,
          note: f.targetNote({ assessed: false, hazard_only: true, unassessed_reason: 'no risk yet' }, 95, words, 'm'),
          far: f.targetNote({ assessed: false, hazard_only: false, unassessed_reason: 'passed' }, 800, words, 'm'),
          standing: f.targetNote({ assessed: false, hazard_only: false, unassessed_reason: 'no risk yet',
                                   situation: 'overtaken', role: 'stand-on', clause: '17(a)(i)',
                                   stand_on_stage: '17(a)(i)', costed_stand_on_stage: '17(a)(i)' }, null, words, 'm'),
          assessedNote: f.targetNote({ assessed: true, stand_on_stage: '17(a)(i)' }, 300, words),
          situations: SITUATIONS.map(([situation, role, clause, stage, costed]) => f.situationWords(
            { assessed: true, situation, role, clause, stand_on_stage: stage, costed_stand_on_stage: costed }, words)),
          unassessedWords: f.situationWords({ assessed: false, situation: 'head-on' }, words),
          nice: [map.niceLength(1000, 'm'), map.niceLength(600, 'nm'), map.niceLength(4000, 'nm')],
        };
    }""")
    assert r["stbd"] == "starboard 45° → 045°"
    assert r["fromHeading"] == "port 3° → 029°"  # from the heading, not from the autopilot course
    assert r["nominalTurn"] == "follow route: port 48° → 344°"
    assert r["nominalHold"] == "follow route, hold heading 327°"
    assert r["slow"] == "hold heading 000°, slow to 7.8 kn"
    assert r["stop"] == "starboard 30° → 020°, stop"
    assert r["turns"] == [20, -20, 180]
    assert r["nm"] == ["1.25 NM", "3.0 cbl", "215 m", "–"]
    assert r["rot"] == ["6.0°/min stbd", "3.3°/min port", "0°/min"]
    assert r["countdown"] == ["in 20 s", "now", "5 s ago"]
    assert r["dps"] == [5, 15, 25]  # a start and each change of maneuver; holding it or returning is none
    assert r["pending"] == [5, 5, 15, None]
    assert r["planAt"] == [0, 0, 1, 5] and r["since"] == 5
    assert r["point"] == [20, 0] and r["beyond"] == [18, 18]  # straight on past the last sample
    assert r["angles"] == [0, 5, 90]
    assert not r["overlap"]
    unassessed = words.WORDS["not_assessed"]
    assert r["note"] == f"{unassessed} (no risk yet) — passes 95 m on the proposed maneuver"
    assert r["far"] == f"{unassessed} (passed)"  # no hazard: no CPA along the proposed maneuver
    # a stand-on vessel not yet assessed is stood on for already: its duty is said, as in the text
    assert r["standing"] == f"{unassessed} (no risk yet), {words.situation('overtaken', 'stand-on', '17(a)(i)', False)}"
    # the page words situations, roles, Rule 17 stages and their set-aside with the server's table, as the text does
    assert r["situations"] == [words.situation(sit, role, clause, stage == "17(a)(i)" and costed != stage)
                               for sit, role, clause, stage, costed in SITUATIONS]
    assert r["situations"][2].endswith(f"Rule 17(a)(i) ({words.WORDS['clauses']['17(a)(i)']}), "
                                       f"{words.WORDS['free_to_act']}")
    assert r["assessedNote"] is None and r["unassessedWords"] is None
    assert r["nice"] == [1000, 463, 3704]  # 1 km; 2.5 cables; 2 NM


# ------------------------------------------------------------------------------------------ hazards


@pytest.mark.parametrize("scenario", TRIALS)
def test_every_cpa_relevant_target_has_marks_and_a_reason(shared: Any, live: LiveServer, scenario: str) -> None:
    page = shared
    doc = open_scenario(page, live, scenario)
    dps = decision_points(doc)
    assert page.evaluate("window.__xai.state().decisionTimes") == dps
    seek(page, max(dps[0] - 20, 0))
    state = page.evaluate("(() => { const s = window.__xai.state(); return {e: s.explanation, pi: s.planIndex}; })()")
    e = state["e"]
    assert e["decision_time_s"] == dps[0]
    in_force = doc["plans"][state["pi"]]["situations"]
    dp_plan = doc["plans"][e["plan_index"]]["situations"]
    relevant = {s["target_id"] for s in dp_plan if s["assessed"] or s["hazard_only"]}
    assert relevant, "every trial has a hazard at its first decision point"
    marked = 0
    for line in [e["fact"], *e["foils"]]:
        role = "fact" if line is e["fact"] else line["role"]
        for m in line["measures"]["targets"]:
            if m["id"] in relevant and m["tcpa_s"] >= 0:  # a CPA past the horizon is marked on the tail too
                assert page.locator(tid(f"cpa-{role}-{m['id']}")).count() == 1, (role, m["id"])
                marked += 1
    assert marked >= len(relevant)
    for s in in_force:
        note = page.locator(tid(f"target-note-{s['target_id']}"))
        if s["hazard_only"]:
            assert page.locator(tid(f"hazard-{s['target_id']}")).count() == 1
        if not s["assessed"]:  # the server's reason, worded as in the explanation text
            assert note.inner_text().startswith(f"{words.WORDS['not_assessed']} ({s['unassessed_reason']})")
        else:  # the situation, role and duty in the explanation text's words (present/words.py)
            set_aside = s["stand_on_stage"] == "17(a)(i)" and s["costed_stand_on_stage"] != "17(a)(i)"
            assert page.locator(tid(f"target-words-{s['target_id']}")).inner_text() == words.situation(
                s["situation"], s["role"], s["clause"], set_aside)
    labels = page.eval_on_selector_all(".cpa-label", "els => els.map(e => { const b = e.getBBox(); "
                                                     "return [b.x, b.y, b.width, b.height]; })")
    for i, a in enumerate(labels):
        for b in labels[:i]:
            assert not (a[0] < b[0] + b[2] and a[0] + a[2] > b[0] and a[1] < b[1] + b[3] and a[1] + a[3] > b[1]), (a, b)


# ------------------------------------------------------------------------------------------ decisions and layout


def test_one_decision_per_decision_point_and_space_after_decline(shared: Any, live: LiveServer) -> None:
    page = shared
    doc = open_scenario(page, live, "trial-3-two-head-on")
    dps = decision_points(doc)
    assert len(dps) >= 1
    seek(page, dps[0] - 30)
    assert "in 30 s" in page.inner_text(tid("decision-countdown"))
    hdg = page.inner_text(tid("own-hdg"))
    assert hdg.endswith("°") and page.inner_text(tid("own-sog")).endswith("kn")
    assert "°/min" in page.inner_text(tid("own-rot"))
    query = "SELECT decision, decision_time_s, comment FROM decisions WHERE scenario_id = ? AND client_id = ?"
    client = page.evaluate("localStorage.getItem('colav.client')")
    page.click(tid("decision-decline"))
    page.fill(tid("decline-reason-text"), "I would call TS2 first")
    page.click(tid("decline-confirm"))
    wait_until(page, f"document.querySelector('{tid('decision-status')}').textContent.startsWith('Declined')")
    assert page.evaluate("document.activeElement === document.body || document.activeElement === null")
    playing = page.evaluate("window.__xai.state().playing")
    page.keyboard.press("Space")
    page.keyboard.press("Space")
    page.keyboard.press("Enter")
    assert page.evaluate("window.__xai.state().playing") == playing  # two Spaces: play and pause again
    assert page.is_disabled(tid("decision-accept")) and page.is_disabled(tid("decision-decline"))
    with sqlite3.connect(live.db_path) as conn:
        rows = conn.execute(query, ("trial-3-two-head-on", client)).fetchall()
    assert [r for r in rows if r[1] == dps[0]] == [("decline", dps[0], "I would call TS2 first")]
    # during the maneuver the panel shows the maneuver in force and the next decision point, not the same one again
    seek(page, dps[0] + 10)
    assert "since t = " + f"{dps[0]:g} s" in page.inner_text(tid("in-force"))
    countdown = page.inner_text(tid("decision-countdown"))
    assert (f"t = {dps[1]:g} s" in countdown) if len(dps) > 1 else "none ahead" in countdown


def test_decision_and_explanation_stay_visible_with_three_targets_and_a_selection(shared: Any,
                                                                                  live: LiveServer) -> None:
    page = shared
    doc = open_scenario(page, live, THREE_TARGETS)
    assert len(doc["targets"]) == 3
    dps = decision_points(doc)
    seek(page, max(dps[0] - 20, 0))
    first = doc["targets"][0]["id"]
    page.click(tid(f"target-row-{first}"))
    assert page.locator(tid("target-detail")).is_visible()
    for name in ("decision-accept", "decision-decline", "decision-countdown", "own-hdg"):
        assert in_view(page, name), name
    box = page.locator(".explanation").first.bounding_box()
    panel = page.locator(tid("action-panel")).bounding_box()
    assert box is not None and box["y"] >= panel["y"] and box["y"] + 20 <= panel["y"] + panel["height"]
    table = page.locator(tid("target-table")).bounding_box()
    side = page.locator("aside.side").bounding_box()
    assert table["x"] + table["width"] <= side["x"] + side["width"] + 1
    page.click(tid("toggle-explanations"))
    assert page.locator(tid("decision-box")).is_visible() and in_view(page, "decision-accept")
    assert page.locator(tid("explanation-nominal")).count() == 0
    page.click(tid("toggle-explanations"))
    wait_until(page, "window.__xai.state().ready")


def test_transport_keys_work_wherever_focus_is(shared: Any, live: LiveServer) -> None:
    page = shared
    doc = open_scenario(page, live, "trial-1-head-on")
    dps = decision_points(doc)
    page.evaluate("window.__xai.seek(10)")
    page.focus(tid("scrub"))
    page.keyboard.press("PageDown")
    assert page.evaluate("window.__xai.state().time") == dps[0]
    page.focus(tid("characteristic-select"))
    before = page.input_value(tid("characteristic-select"))
    page.keyboard.press("ArrowRight")
    assert page.input_value(tid("characteristic-select")) == before
    assert page.evaluate("window.__xai.state().time") == dps[0] + doc["params"]["period_s"]
    page.click(tid("step-back"))
    assert page.evaluate("document.activeElement.tagName") != "BUTTON"
    page.fill(tid("question-input"), "why not slow down")
    page.keyboard.press("Home")
    assert page.evaluate("window.__xai.state().time") == dps[0]  # typing: Home moves the caret only


def test_ecdis_overlays(shared: Any, live: LiveServer) -> None:
    page = shared
    open_scenario(page, live, "trial-2-crossing")
    assert page.locator(tid("heading-line")).count() == 1
    assert page.locator("[data-layer=rings] .range-ring").count() == 4
    page.click(f"{tid('display-menu')} summary")
    page.fill(tid("vrm-input"), "5")
    page.fill(tid("ebl-input"), "45")
    assert page.locator(tid("vrm")).count() == 1 and page.locator(tid("ebl")).count() == 1
    r = float(page.get_attribute(tid("vrm"), "r"))
    assert r == pytest.approx(5 * 185.2 * page.evaluate("window.__xai.state().scale"), rel=1e-6)
    page.select_option(tid("unit-select"), "m")
    assert page.inner_text(tid("scale-bar-label")).endswith(" m")
    assert page.locator(".ring-label").first.text_content().endswith(" m")
    page.evaluate("document.activeElement.blur()")  # out of the EBL field: keys are shortcuts again
    page.keyboard.press("h")
    assert "HEAD UP" in page.inner_text(tid("vector-mode"))
    seek(page, 150)
    heading = page.evaluate("window.__xai.state().rotation")
    x1, y1, x2, y2 = (float(page.get_attribute(tid("heading-line"), a)) for a in ("x1", "y1", "x2", "y2"))
    assert abs(x2 - x1) < 2 and y2 < y1  # head-up: the heading line points up
    arrow = page.evaluate("getComputedStyle(document.querySelector('[data-testid=north-arrow]')).transform")
    assert arrow != "none" or heading == 0
    page.keyboard.press("h")
    page.click(f"{tid('legend')} summary")
    legend = page.eval_on_selector_all("[data-legend]", "els => els.map(e => e.dataset.legend)")
    for symbol in ("own", "target", "danger", "selected", "fact", "alternative", "nominal", "requested", "candidate",
                   "route", "prediction", "cpa", "ghost", "vector", "past", "rings", "ebl", "hazard"):
        assert symbol in legend
    page.click(f"{tid('legend')} summary")


# ------------------------------------------------------------------------------------------ playback at 16x


def test_panel_keeps_up_with_the_map_at_16x(browser: Any, live: LiveServer) -> None:
    context = browser.new_context(viewport={"width": 1280, "height": 720})
    page = context.new_page()
    try:
        page.clock.install()
        page.goto(live.url + "/?scenario=trial-3-two-head-on")
        wait_until(page, "document.body.dataset.ready === 'true'", 90)
        doc = json.loads(_doc(live, "trial-3-two-head-on"))
        dps = decision_points(doc)
        period = doc["params"]["period_s"]
        page.select_option(tid("speed"), "16")
        page.click(tid("play"))
        seen = set()
        for _ in range(80):
            page.clock.run_for(250)
            s = page.evaluate("(() => { const s = window.__xai.state(); "
                              "return {t: s.time, dp: s.panelDecision, ready: s.ready,"
                              " e: s.explanation && s.explanation.decision_time_s, playing: s.playing,"
                              " shown: document.querySelector('[data-testid=decision-countdown]').textContent}; })()")
            pending = next((d for d in dps if d >= s["t"] - 0.25), None)
            assert s["dp"] == pending, s
            if s["ready"] and s["e"] is not None and s["dp"] is not None:
                assert f"t = {s['dp']:g} s" in s["shown"]
                lag = s["t"] - s["e"] if s["e"] < s["t"] else 0
                assert lag <= period
                seen.add(s["e"])
            if not s["playing"]:
                break
        assert seen & set(dps)
    finally:
        context.close()


# ------------------------------------------------------------------------------------------ accessibility, screenshots


def test_axe_finds_no_serious_violation_in_any_palette(shared: Any, live: LiveServer) -> None:
    assert AXE.exists(), f"`make test` installs axe-core (npm install --prefix .venv/axe axe-core@4); missing {AXE}"
    page = shared
    doc = open_scenario(page, live, "trial-4-crossing-give-way-and-stand-on")
    seek(page, decision_points(doc)[0] - 20)
    page.add_script_tag(path=str(AXE))
    for palette in ("day", "dusk", "night"):
        page.select_option(tid("palette-select"), palette)
        found = page.evaluate("axe.run(document, {resultTypes: ['violations']}).then(r => r.violations"
                              ".filter(v => v.impact === 'serious' || v.impact === 'critical')"
                              ".map(v => [v.id, v.nodes.map(n => n.target.join(' ')).slice(0, 5)]))")
        assert found == [], (palette, found)


@pytest.mark.parametrize("scenario", TRIALS)
def test_trial_screenshots(shared: Any, live: LiveServer, scenario: str) -> None:
    page = shared
    doc = open_scenario(page, live, scenario)
    seek(page, max(decision_points(doc)[0] - 20, 0))
    shots = REPO / "artifacts" / "screenshots"
    shots.mkdir(parents=True, exist_ok=True)
    path = shots / f"{scenario}-{page.size_name}.png"
    page.screenshot(path=str(path))
    assert path.stat().st_size > 20_000
    assert in_view(page, "decision-accept")
