// The supervisor interface (paper Figure 4): wires the clock, the map, the panels, the questions,
// decisions, study mode and uploads to the JSON API. Explanations are requested on demand, once
// per planner period of the playback time, and cached.

import { api } from "./api.js";
import { PlaybackClock } from "./clock.js";
import { escapeHtml } from "./format.js";
import { MapView } from "./map.js";
import { ActionPanel, TargetDetail, TargetTable } from "./panels.js";
import { RunModel } from "./run.js";
import { Study } from "./study.js";
import { SHORTCUTS, Transport } from "./transport.js";

const PREFS_KEY = "colav.prefs";
const CLIENT_KEY = "colav.client";
const HIDDEN_KEY = "colav.hiddenTargets";
const STUDY_LEAD_S = 60;
const $ = (id) => document.querySelector(`[data-testid=${id}]`);

const state = {
  config: null,
  run: null,
  runs: new Map(),
  explanations: true,
  characteristic: null,
  requested: null,
  answer: null,
  explanation: null,
  shownKey: null,
  wantedKey: null,
  inflight: false,
  explainError: null,
  cache: new Map(),
  decisions: new Map(),
  acked: new Set(),
  selected: null,
  hidden: new Set(),
  planIndex: -1,
  palette: "dusk",
  options: { vectorMode: "true", vectorMinutes: 1, pastTrack: true, guardRing: false, candidates: true },
  limits: { cpaM: 150, tcpaS: 120 },
};

let clock, map, actions, targets, detail, transport, study;

function clientId() {
  let id = localStorage.getItem(CLIENT_KEY);
  if (!id) {
    id = Array.from(crypto.getRandomValues(new Uint8Array(12)), (b) => b.toString(16).padStart(2, "0")).join("");
    localStorage.setItem(CLIENT_KEY, id);
  }
  return id;
}

function savePrefs() {
  const { palette, options, limits, explanations } = state;
  localStorage.setItem(PREFS_KEY, JSON.stringify({ palette, options, limits, explanations }));
}

function loadPrefs() {
  const prefs = JSON.parse(localStorage.getItem(PREFS_KEY) || "{}");
  Object.assign(state.options, prefs.options || {});
  Object.assign(state.limits, prefs.limits || {});
  if (typeof prefs.explanations === "boolean") state.explanations = prefs.explanations;
  return prefs.palette;
}

/** Per-scenario layer toggles: {scenarioId: [target ids whose prediction, vector and track are hidden]}. */
function hiddenTargets() {
  try {
    const all = JSON.parse(localStorage.getItem(HIDDEN_KEY) || "{}");
    return all && typeof all === "object" ? all : {};
  } catch {
    return {};
  }
}

function loadHidden(scenarioId) {
  const ids = hiddenTargets()[scenarioId];
  state.hidden = new Set(Array.isArray(ids) ? ids.filter((id) => typeof id === "string") : []);
}

function toggleTarget(id) {
  if (state.hidden.has(id)) state.hidden.delete(id);
  else state.hidden.add(id);
  const all = hiddenTargets();
  if (state.hidden.size) all[state.run.id] = [...state.hidden].sort();
  else delete all[state.run.id];
  localStorage.setItem(HIDDEN_KEY, JSON.stringify(all));
  render();
}

function selectTarget(id) {
  state.selected = id === null || state.selected === id ? null : id;
  render();
}

// ---------------------------------------------------------------------------------------------- palette

function applyPalette(name) {
  const table = state.config.palettes.palettes[name];
  if (!table) return;
  state.palette = name;
  const root = document.documentElement;
  root.dataset.palette = name;
  for (const [token, value] of Object.entries(table)) {
    if (typeof value === "string") root.style.setProperty(`--c-${token.replace(/_/g, "-")}`, value);
  }
  table.targets.forEach((c, i) => root.style.setProperty(`--c-target-${i}`, c));
  $("palette-select").value = name;
  savePrefs();
}

function nextPalette() {
  const order = state.config.palettes.order;
  applyPalette(order[(order.indexOf(state.palette) + 1) % order.length]);
}

// ---------------------------------------------------------------------------------------------- explanations

/** The explanation request for a plan time; with a requested foil the alternative is kept in the table. */
function requestBody(planTime) {
  const alternative = state.characteristic ?? (state.requested ? state.explanation?.suggested_characteristic ?? null : null);
  return { scenario_id: state.run.id, at_time_s: planTime, foil: state.requested, alternative };
}

function wantExplanation(planTime) {
  const key = JSON.stringify(requestBody(planTime));
  if (key === state.wantedKey) return;
  state.wantedKey = key;
  state.explainError = null;
  if (state.cache.has(key)) {
    state.explanation = state.cache.get(key);
    state.shownKey = key;
  } else {
    pump();
  }
}

async function pump() {
  const key = state.wantedKey;
  if (state.inflight || key === null || state.cache.has(key)) return;
  state.inflight = true;
  try {
    const explanation = await api.explain(JSON.parse(key));
    state.cache.set(key, explanation);
    if (key === state.wantedKey) {
      state.explanation = explanation;
      state.shownKey = key;
    }
  } catch (err) {
    if (key === state.wantedKey) Object.assign(state, { explanation: null, shownKey: key, explainError: err.message });
  } finally {
    state.inflight = false;
    if (state.wantedKey !== key) pump();
    render();
  }
}

function resetFoil() {
  state.requested = null;
  state.answer = null;
  showAnswer();
  render();
}

function chooseCandidate(candidate) {
  state.requested = { kind: "candidate", course_offset_deg: candidate.course_offset_deg, speed_factor: candidate.speed_factor };
  state.answer = null;
  showAnswer();
  if (!state.explanations) toggleExplanations();
  render();
}

function showAnswer() {
  $("answer").textContent = state.answer ? `Q: ${state.answer.question} · understood as: ${state.answer.interpreted_as}` : "";
  $("clear-foil").hidden = !(state.requested || state.answer);
}

async function ask(question) {
  const run = state.run;
  const planTime = run.plans[run.planIndexAt(clock.time)].time_s;
  $("question-error").textContent = "";
  let answer;
  try {
    answer = await api.ask({ scenario_id: run.id, at_time_s: planTime, question });
  } catch (err) {
    $("question-error").innerHTML = escapeHtml(err.message).replace(/\n/g, "<br>");
    return;
  }
  const requested = [...answer.foils, ...(answer.unavailable || [])].find((f) => f.role === "requested");
  const alternative = answer.foils.find((f) => f.role === "alternative");
  state.requested = requested ? requested.request : null;
  if (!requested && alternative) state.characteristic = alternative.characteristic;
  $("characteristic-select").value = state.characteristic || "";
  state.answer = answer;
  const body = requestBody(planTime);
  const sameFoils = (body.alternative ?? null) === (requested ? null : alternative?.characteristic ?? null);
  if (sameFoils) state.cache.set(JSON.stringify(body), answer);
  state.wantedKey = null;
  if (!state.explanations) toggleExplanations();
  showAnswer();
  render();
}

function toggleExplanations() {
  state.explanations = !state.explanations;
  syncExplanations();
}

function syncExplanations() {
  const button = $("toggle-explanations");
  button.setAttribute("aria-pressed", String(state.explanations));
  button.textContent = state.explanations ? "Explanations: shown" : "Explanations: hidden";
  document.body.classList.toggle("explanations-hidden", !state.explanations);
  state.wantedKey = null;
  savePrefs();
  render();
}

// ---------------------------------------------------------------------------------------------- decisions

function decisionText() {
  const e = state.explanation;
  if (study.active) return `Study trial ${study.session.next_trial + 1} of ${study.session.trials.length}: your answer ends the trial.`;
  const d = e && state.decisions.get(e.decision_time_s);
  if (!d) return "Awaiting your decision.";
  return `${d.decision === "accept" ? "Accepted" : "Declined"} at t = ${Number(d.at_time_s).toFixed(1)} s.`;
}

async function decide(decision) {
  const e = state.explanation;
  if (!e?.triggered || !state.explanations) return;
  try {
    if (study.active) {
      if (study.trialScenario === state.run.id) await study.record(decision, e.decision_time_s, clock.time);
      return;
    }
    const record = await api.decide({
      scenario_id: state.run.id, decision_time_s: e.decision_time_s, decision, at_time_s: clock.time,
      client_id: clientId(), characteristic: state.characteristic, foil: state.requested,
    });
    state.decisions.set(e.decision_time_s, record);
  } catch (err) {
    actions.setStatus(`Not stored: ${err.message}`);
    return;
  }
  actions.setStatus(decisionText());
}

// ---------------------------------------------------------------------------------------------- scenarios

async function refreshScenarios(selected) {
  const { scenarios } = await api.scenarios();
  $("scenario-select").innerHTML = scenarios
    .map((s) => `<option value="${escapeHtml(s.id)}">${escapeHtml(s.id)}${s.origin === "upload" ? " (uploaded)" : ""}</option>`)
    .join("");
  if (selected) $("scenario-select").value = selected;
}

async function openScenario(id, { doc = null, startAt = null } = {}) {
  if (!state.runs.has(id)) state.runs.set(id, new RunModel(doc || (await api.run(id))));
  const run = state.runs.get(id);
  Object.assign(state, { run, requested: null, answer: null, explanation: null, shownKey: null, wantedKey: null, explainError: null, planIndex: -1, selected: null });
  state.acked.clear();
  state.decisions.clear();
  loadHidden(id);
  showAnswer();
  $("scenario-select").value = id;
  $("scenario-title").textContent = run.title;
  const url = new URL(window.location.href);
  url.searchParams.set("scenario", id);
  history.replaceState(null, "", url);
  map.fit(run.bounds());
  clock.reset(run.duration, startAt ?? 0);
  try {
    const { decisions } = await api.decisions(id, clientId());
    for (const d of decisions) state.decisions.set(d.decision_time_s, d);
  } catch {
    /* decisions are shown when they can be read */
  }
  render();
}

async function openTrial(id) {
  if (!state.explanations) toggleExplanations();
  if (!state.runs.has(id)) state.runs.set(id, new RunModel(await api.run(id)));
  const first = state.runs.get(id).decisionTimes[0];
  await openScenario(id, { startAt: first === undefined ? 0 : Math.max(0, first - STUDY_LEAD_S) });
}

async function upload(file) {
  const box = $("upload-problems");
  try {
    const doc = await api.upload(file.name, await file.text());
    box.hidden = true;
    state.runs.delete(doc.scenario_id);
    state.cache.clear();
    await refreshScenarios();
    await openScenario(doc.scenario_id, { doc });
  } catch (err) {
    const lines = err.problems?.length ? err.problems.map((p) => p.text) : [err.message];
    $("upload-problems-list").innerHTML = lines.map((l) => `<li>${escapeHtml(l)}</li>`).join("");
    box.hidden = false;
  }
}

// ---------------------------------------------------------------------------------------------- frame

function render() {
  const run = state.run;
  if (!run) return;
  const t = clock.time;
  transport.update(clock);
  const pi = run.planIndexAt(t);
  const plan = run.plans[pi];
  if (state.explanations) wantExplanation(plan.time_s);
  const explanation = state.explanations ? state.explanation : null;
  const note = !state.explanations ? "Explanations hidden (press E or the button above to show them)."
    : state.explainError ? `No explanation: ${state.explainError}` : "Explaining…";
  actions.show(explanation, plan, note);
  actions.tick(t);
  actions.setStatus(explanation?.triggered ? decisionText() : "");
  $("explain-status").textContent = state.explanations && state.wantedKey !== state.shownKey ? "updating…" : "";
  const dangerous = targets.render(plan.situations, run.targets, state.acked, state.selected, state.hidden);
  state.planIndex = pi;
  const display = explanation ? run.displayPlan(explanation.plan_index, explanation) : run.displayPlan(pi, null);
  map.draw({ run, time: t, display, dangerous, acked: state.acked, selected: state.selected, hidden: state.hidden, options: { ...state.options, guardRadius: state.limits.cpaM } });
  const index = run.targets.findIndex((s) => s.id === state.selected);
  detail.render(plan.situations.find((s) => s.target_id === state.selected), run.targets[index], index, display);
  const o = state.options;
  $("vector-mode").textContent = `VECTORS ${o.vectorMode === "true" ? "TRUE" : "RELATIVE"} · ${o.vectorMinutes} min · GND STAB`;
}

// ---------------------------------------------------------------------------------------------- controls

function setOption(name, value) {
  state.options[name] = value;
  savePrefs();
  render();
}

function bindControls() {
  $("palette-select").innerHTML = state.config.palettes.order.map((p) => `<option value="${p}">${state.config.palettes.palettes[p].label}</option>`).join("");
  $("palette-select").addEventListener("change", (ev) => applyPalette(ev.target.value));
  const labels = Object.fromEntries(state.config.characteristics.map((c) => [c.id, c.label]));
  $("characteristic-select").innerHTML = `<option value="">suggested for the situation</option>` +
    state.config.characteristics.map((c) => `<option value="${c.id}">${escapeHtml(c.label)}</option>`).join("");
  $("characteristic-select").addEventListener("change", (ev) => {
    state.characteristic = ev.target.value || null;
    render();
  });
  $("toggle-explanations").addEventListener("click", toggleExplanations);
  $("clear-foil").addEventListener("click", resetFoil);
  $("question-form").addEventListener("submit", (ev) => {
    ev.preventDefault();
    const q = $("question-input").value.trim();
    if (q) ask(q);
  });
  $("scenario-select").addEventListener("change", (ev) => openScenario(ev.target.value));
  $("upload-button").addEventListener("click", () => $("upload-input").click());
  $("upload-input").addEventListener("change", (ev) => {
    if (ev.target.files[0]) upload(ev.target.files[0]);
    ev.target.value = "";
  });
  $("upload-problems-close").addEventListener("click", () => { $("upload-problems").hidden = true; });
  $("vector-toggle").addEventListener("click", () => setOption("vectorMode", state.options.vectorMode === "true" ? "relative" : "true"));
  $("vector-time").value = String(state.options.vectorMinutes);
  $("vector-time").addEventListener("change", (ev) => setOption("vectorMinutes", Number(ev.target.value)));
  for (const [id, name] of [["toggle-track", "pastTrack"], ["toggle-guard", "guardRing"], ["toggle-candidates", "candidates"]]) {
    $(id).checked = state.options[name];
    $(id).addEventListener("change", (ev) => setOption(name, ev.target.checked));
  }
  $("zoom-in").addEventListener("click", () => map.zoomBy(1.5));
  $("zoom-out").addEventListener("click", () => map.zoomBy(1 / 1.5));
  $("zoom-fit").addEventListener("click", () => map.fit(state.run.bounds()));
  $("help-list").innerHTML = SHORTCUTS.map(([k, what]) => `<dt>${escapeHtml(k)}</dt><dd>${escapeHtml(what)}</dd>`).join("");
  $("help-button").addEventListener("click", () => $("help-dialog").showModal());
  return labels;
}

function toggleOption(name) {
  setOption(name, !state.options[name]);
  const box = { pastTrack: "toggle-track", guardRing: "toggle-guard" }[name];
  if (box) $(box).checked = state.options[name];
}

async function main() {
  state.config = await api.config();
  const savedPalette = loadPrefs();
  clock = new PlaybackClock(() => render());
  map = new MapView($("map"), {
    scaleBar: $("scale-bar-line"), scaleLabel: $("scale-bar-label"), onCandidate: chooseCandidate,
    onTarget: selectTarget, onViewChange: () => render(),
  });
  const labels = bindControls();
  actions = new ActionPanel($("action-panel"), { onDecision: decide, labels });
  targets = new TargetTable($("target-panel"), {
    onSelect: selectTarget,
    onToggle: toggleTarget,
    onAck: (id) => { state.acked.add(id); render(); },
    onLimits: (limits) => { state.limits = limits; savePrefs(); render(); },
  });
  targets.setLimits(state.limits);
  detail = new TargetDetail($("target-detail"), { onClose: () => selectTarget(null) });
  transport = new Transport($("transport"), clock, {
    run: () => state.run,
    actions: {
      toggleExplanations, nextPalette, help: () => $("help-dialog").showModal(),
      toggleVectorMode: () => setOption("vectorMode", state.options.vectorMode === "true" ? "relative" : "true"),
      togglePastTrack: () => toggleOption("pastTrack"), toggleGuardRing: () => toggleOption("guardRing"),
      fit: () => map.fit(state.run.bounds()),
    },
  });
  study = new Study(document, { study: state.config.study, openTrial, onChange: () => render() });
  applyPalette(savedPalette || "dusk");
  syncExplanations();
  window.__xai = {
    seek: (t) => clock.seek(t),
    state: () => ({
      scenarioId: state.run?.id ?? null, time: clock.time, playing: clock.playing, rate: clock.rate,
      duration: clock.duration, planIndex: state.planIndex, palette: state.palette, explanations: state.explanations,
      ready: state.explanations ? state.wantedKey !== null && state.wantedKey === state.shownKey : true,
      explanation: state.explanation, requested: state.requested, characteristic: state.characteristic,
      options: { ...state.options }, limits: { ...state.limits }, scale: map.scale, center: { ...map.center },
      decisionTimes: state.run?.decisionTimes ?? [], study: study.session,
      selected: state.selected, hidden: [...state.hidden].sort(),
      situations: state.run && state.planIndex >= 0 ? state.run.plans[state.planIndex].situations : [],
    }),
  };
  const requested = new URL(window.location.href).searchParams.get("scenario");
  await refreshScenarios();
  if (!(await study.resume())) await openScenario(requested || state.config.default_scenario);
  document.body.dataset.ready = "true";
}

main().catch((err) => {
  document.body.dataset.ready = "error";
  $("fatal").hidden = false;
  $("fatal").textContent = `The interface could not start: ${err.message}`;
});
