// The supervisor interface (paper Figure 4): wires the clock, the map, the panels, the questions,
// decisions, study mode and uploads to the JSON API. One decision per decision point: the panel
// shows the maneuver in force, the next decision point's countdown and its explanation ahead of time
// (requested once per decision point and foil choice, cached by explain.js).

import { api } from "./api.js";
import { PlaybackClock } from "./clock.js";
import { Explainer } from "./explain.js";
import { escapeHtml, maneuverLabel, situationWords, targetNote } from "./format.js";
import { MapView } from "./map.js";
import { ActionPanel, DecisionHead, TargetDetail, TargetTable, candidateOrder } from "./panels.js";
import { RunModel, dangerousTargets, inForceSince, planIndexAt } from "./run.js";
import { Store } from "./store.js";
import { Study } from "./study.js";
import { SHORTCUTS, Transport } from "./transport.js";

const PREFS_KEY = "colav.prefs";
const CLIENT_KEY = "colav.client";
const HIDDEN_KEY = "colav.hiddenTargets";
const STUDY_LEAD_S = 60;
const $ = (id) => document.querySelector(`[data-testid=${id}]`);

const store = new Store({
  config: null,
  words: null,
  run: null,
  runs: new Map(),
  explanations: true,
  characteristic: null,
  characteristicFromAnswer: false,
  requested: null,
  answer: null,
  decisions: new Map(),
  acked: new Set(),
  selected: null,
  hidden: new Set(),
  planIndex: -1,
  palette: "dusk",
  options: {
    vectorMode: "true", vectorMinutes: 1, pastTrack: true, guardRing: false, candidates: true, rings: true,
    orientation: "north-up", unit: "nm", vrmM: 0, eblDeg: null,
  },
  limits: { cpaM: 160, tcpaS: 120 },
  limitsSet: false,
  panelDecision: null,
});
const state = store.state;

let clock, map, head, actions, targets, detail, transport, study, explainer;

function clientId() {
  let id = localStorage.getItem(CLIENT_KEY);
  if (!id) {
    id = Array.from(crypto.getRandomValues(new Uint8Array(12)), (b) => b.toString(16).padStart(2, "0")).join("");
    localStorage.setItem(CLIENT_KEY, id);
  }
  return id;
}

function savePrefs() {
  const { palette, options, limits, limitsSet, explanations } = state;
  localStorage.setItem(PREFS_KEY, JSON.stringify({ palette, options, limits: limitsSet ? limits : null, explanations }));
}

function loadPrefs() {
  let prefs = {};
  try {
    prefs = JSON.parse(localStorage.getItem(PREFS_KEY) || "{}") || {};
  } catch {
    prefs = {};
  }
  Object.assign(state.options, prefs.options || {});
  if (prefs.limits) Object.assign(state.limits, prefs.limits);
  state.limitsSet = Boolean(prefs.limits);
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
  store.touch();
  render();
}

function selectTarget(id) {
  store.set({ selected: id === null || state.selected === id ? null : id });
  render();
}

// ---------------------------------------------------------------------------------------------- palette

function applyPalette(name) {
  const table = state.config.palettes.palettes[name];
  if (!table) return;
  store.set({ palette: name });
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

/** The explanation request of a decision point; with a requested foil the alternative is kept in the table. */
function requestBody(dp) {
  const alternative = state.characteristic ?? (state.requested ? explainer.current?.suggested_characteristic ?? null : null);
  return { scenario_id: state.run.id, at_time_s: dp, foil: state.requested, alternative };
}

function resetFoil() {
  const patch = { requested: null, answer: null };
  if (state.characteristicFromAnswer) Object.assign(patch, { characteristic: null, characteristicFromAnswer: false });
  store.set(patch);
  $("characteristic-select").value = state.characteristic || "";
  showAnswer();
  render();
}

function chooseCandidate(candidate) {
  store.set({ requested: { kind: "candidate", course_offset_deg: candidate.course_offset_deg, speed_factor: candidate.speed_factor }, answer: null });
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
  const dp = run.pendingDecision(clock.time) ?? run.plans[run.planIndexAt(clock.time)].time_s;
  $("question-error").textContent = "";
  let answer;
  try {
    answer = await api.ask({ scenario_id: run.id, at_time_s: dp, question });
  } catch (err) {
    $("question-error").innerHTML = escapeHtml(err.message).replace(/\n/g, "<br>");
    return;
  }
  const requested = [...answer.foils, ...(answer.unavailable || [])].find((f) => f.role === "requested");
  const alternative = answer.foils.find((f) => f.role === "alternative");
  const patch = { requested: requested ? requested.request : null, answer };
  if (!requested && alternative) Object.assign(patch, { characteristic: alternative.characteristic, characteristicFromAnswer: true });
  store.set(patch);
  $("characteristic-select").value = state.characteristic || "";
  const body = requestBody(dp);
  const sameFoils = (body.alternative ?? null) === (requested ? null : alternative?.characteristic ?? null);
  if (sameFoils) explainer.remember(body, answer);
  explainer.reset();
  if (!state.explanations) toggleExplanations();
  showAnswer();
  render();
}

function toggleExplanations() {
  store.set({ explanations: !state.explanations });
  syncExplanations();
}

function syncExplanations() {
  const button = $("toggle-explanations");
  button.setAttribute("aria-pressed", String(state.explanations));
  button.textContent = state.explanations ? "Explanations: shown" : "Explanations: hidden";
  document.body.classList.toggle("explanations-hidden", !state.explanations);
  explainer.reset();
  savePrefs();
  render();
}

// ---------------------------------------------------------------------------------------------- decisions

/** Accept or decline the pending decision point: one decision per decision point (the server agrees). */
async function decide(decision, comment) {
  const run = state.run;
  const dp = run.pendingDecision(clock.time);
  if (dp === undefined || state.decisions.has(dp)) return;
  try {
    if (study.active) {
      if (study.trialScenario !== run.id) return;
      const at = clock.time;
      state.decisions.set(dp, { decision, at_time_s: at });
      store.touch();
      await study.record(decision, dp, at, comment);
      return;
    }
    const record = await api.decide({
      scenario_id: run.id, decision_time_s: dp, decision, at_time_s: clock.time,
      client_id: clientId(), characteristic: state.characteristic, foil: state.requested, comment,
    });
    state.decisions.set(dp, record);
    store.touch();
  } catch (err) {
    if (err.status === 409 && err.problems?.length) await loadDecisions(run.id);
    else {
      state.decisions.delete(dp);
      store.touch();
    }
    head.setStatus(`Not stored: ${err.message}`);
    return;
  }
  render();
}

async function loadDecisions(id) {
  try {
    const { decisions } = await api.decisions(id, clientId());
    for (const d of decisions) state.decisions.set(d.decision_time_s, d);
  } catch {
    /* decisions are shown when they can be read */
  }
  store.touch();
}

// ---------------------------------------------------------------------------------------------- scenarios

async function refreshScenarios(selected) {
  const { scenarios } = await api.scenarios();
  $("scenario-select").innerHTML = scenarios
    .map((s) => `<option value="${escapeHtml(s.id)}">${escapeHtml(s.id)}${s.origin === "upload" ? " (uploaded)" : ""}</option>`)
    .join("");
  if (selected) $("scenario-select").value = selected;
  return scenarios.map((s) => s.id);
}

async function openScenario(id, { doc = null, startAt = null } = {}) {
  if (!state.runs.has(id)) state.runs.set(id, new RunModel(doc || (await api.run(id))));
  const run = state.runs.get(id);
  store.set({ run, requested: null, answer: null, planIndex: -1, selected: null, decisions: new Map() });
  if (!state.limitsSet) {
    const safest = Math.max(...run.targets.map((s) => run.safetyDistance(s.id)), run.doc.params.d_safe_m);
    state.limits = { ...state.limits, cpaM: Math.ceil(safest / 10) * 10 };
    targets.setLimits(state.limits);
  }
  explainer.reset();
  state.acked.clear();
  loadHidden(id);
  showAnswer();
  $("scenario-select").value = id;
  $("scenario-title").textContent = run.title;
  const url = new URL(window.location.href);
  url.searchParams.set("scenario", id);
  history.replaceState(null, "", url);
  map.fit(run.bounds());
  clock.reset(run.duration, startAt ?? 0);
  await loadDecisions(id);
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
    explainer.clear();
    await refreshScenarios();
    await openScenario(doc.scenario_id, { doc });
  } catch (err) {
    const lines = err.problems?.length ? err.problems.map((p) => p.text) : [err.message];
    $("upload-problems-list").innerHTML = lines.map((l) => `<li>${escapeHtml(l)}</li>`).join("");
    box.hidden = false;
  }
}

// ---------------------------------------------------------------------------------------------- frame

function inForceWords(run, pi, nav) {
  const plan = run.plans[pi];
  if (plan.chosen_index === plan.nominal_index) {
    return maneuverLabel({ role: "nominal", headingDeg: nav.headingDeg, courseDeg: plan.course_ref_deg, speedFactor: 1 });
  }
  const since = inForceSince(run.plans, pi);
  const order = candidateOrder(since, since.candidates[since.chosen_index]);
  return maneuverLabel({ role: "fact", headingDeg: run.ownNav(since.time_s).headingDeg, courseDeg: order.courseDeg,
    speedFactor: since.candidates[since.chosen_index].speed_factor, speedMps: order.speedMps });
}

/** The action table's rows: the explanation's fact and foils, or the decision point plan's proposed and nominal. */
function actionRows(explanation, display) {
  if (explanation) {
    return [{ ...explanation.fact, role: "fact", text: null }, ...explanation.foils, ...(explanation.unavailable || [])];
  }
  const plan = display.plan;
  return [plan.chosen_index, plan.nominal_index].filter((k, i, all) => all.indexOf(k) === i).map((k, i) => {
    const c = plan.candidates[k];
    const o = candidateOrder(plan, c);
    return { role: i === 0 ? "fact" : "nominal", course_deg: o.courseDeg, speed_mps: o.speedMps, speed_factor: c.speed_factor };
  });
}

function render() {
  const run = state.run;
  if (!run) return;
  const t = clock.time;
  transport.update(clock);
  const pi = run.planIndexAt(t);
  const plan = run.plans[pi];
  const dp = run.pendingDecision(t);
  if (state.explanations && dp !== undefined) explainer.want(requestBody(dp));
  const current = explainer.current;
  const explanation = state.explanations && dp !== undefined && explainer.ready && current?.decision_time_s === dp ? current : null;
  const dpIndex = dp === undefined ? pi : planIndexAt(run.plans, dp);
  const display = explanation ? run.displayPlan(explanation.plan_index, explanation) : run.displayPlan(dpIndex, null);
  const stamp = `${store.version}|${pi}|${dp}|${explanation ? explainer.shown : "-"}`;
  const nav = run.ownNav(t);
  const unit = state.options.unit;
  const dangerous = dangerousTargets(plan.situations, state.limits);
  state.planIndex = pi;
  state.panelDecision = dp === undefined ? null : dp;
  head.render({
    stamp, time: t, nav, inForce: inForceSince(run.plans, pi), inForceWords: inForceWords(run, pi, nav), dp,
    decided: dp === undefined ? null : state.decisions.get(dp), alarms: plan.situations.filter((s) => dangerous.has(s.target_id)),
    acked: state.acked, unit,
  });
  const holding = plan.chosen_index !== plan.nominal_index; // a maneuver in force is held, not the autopilot
  const note = dp === undefined ? `No decision point ahead: the CAS ${holding ? "holds its maneuver" : "follows the autopilot"}.`
    : !state.explanations ? "Explanations hidden (press E or the button above to show them); the decision stays open."
      : explainer.error ? `No explanation: ${explainer.error}` : explanation ? null : "Explaining…";
  actions.render({ stamp, rows: actionRows(explanation, display), headingDeg: run.ownNav(dp ?? t).headingDeg, note });
  $("explain-status").textContent = state.explanations && dp !== undefined && !explainer.ready ? "updating…" : "";
  const fact = display.lines.find((l) => l.role === "fact");
  const rows = plan.situations.map((s) => {
    const cas = fact.measures.targets.find((m) => m.id === s.target_id)?.cpa_m ?? null;
    return { ...s, cas_cpa_m: cas, words: situationWords(s, state.words), note: targetNote(s, cas, state.words, unit) };
  });
  targets.render({ stamp, rows, targets: run.targets, acked: state.acked, selected: state.selected, hidden: state.hidden, dangerous, unit });
  map.draw({
    run, time: t, stamp, display, dangerous, acked: state.acked, selected: state.selected, hidden: state.hidden, ownNav: nav,
    options: { ...state.options, guardRadius: state.limits.cpaM },
  });
  const index = run.targets.findIndex((s) => s.id === state.selected);
  detail.render(plan.situations.find((s) => s.target_id === state.selected), run.targets[index], index, display, unit);
  const o = state.options;
  $("vector-mode").textContent = `VECTORS ${o.vectorMode === "true" ? "TRUE" : "RELATIVE"} · ${o.vectorMinutes} min · GND STAB · ${o.orientation === "head-up" ? "HEAD UP" : "NORTH UP"}`;
  const locked = study.active;
  $("scenario-select").disabled = locked;
  $("upload-button").disabled = locked;
}

// ---------------------------------------------------------------------------------------------- controls

function setOption(name, value) {
  state.options[name] = value;
  store.touch();
  savePrefs();
  render();
}

function syncUnitInputs() {
  const u = state.options.unit;
  const per = u === "nm" ? 185.2 : 1;
  $("unit-select").value = u;
  $("vrm-unit").textContent = u === "nm" ? "cbl" : "m";
  $("vrm-input").value = state.options.vrmM > 0 ? String(+(state.options.vrmM / per).toFixed(1)) : "";
  $("vrm-input").step = u === "nm" ? "0.1" : "10";
  $("ebl-input").value = state.options.eblDeg === null ? "" : String(state.options.eblDeg);
}

function setUnit(unit) {
  setOption("unit", unit);
  syncUnitInputs();
}

function bindControls() {
  $("palette-select").innerHTML = state.config.palettes.order.map((p) => `<option value="${p}">${state.config.palettes.palettes[p].label}</option>`).join("");
  $("palette-select").addEventListener("change", (ev) => applyPalette(ev.target.value));
  const labels = Object.fromEntries(state.config.characteristics.map((c) => [c.id, c.label]));
  $("characteristic-select").innerHTML = `<option value="">suggested for the situation</option>` +
    state.config.characteristics.map((c) => `<option value="${c.id}">${escapeHtml(c.label)}</option>`).join("");
  $("characteristic-select").addEventListener("change", (ev) => {
    store.set({ characteristic: ev.target.value || null, characteristicFromAnswer: false });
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
  $("vector-toggle").addEventListener("click", toggleVectorMode);
  $("orientation-toggle").addEventListener("click", toggleOrientation);
  $("vector-time").value = String(state.options.vectorMinutes);
  $("vector-time").addEventListener("change", (ev) => setOption("vectorMinutes", Number(ev.target.value)));
  for (const [id, name] of [["toggle-track", "pastTrack"], ["toggle-guard", "guardRing"], ["toggle-candidates", "candidates"], ["toggle-rings", "rings"]]) {
    $(id).checked = state.options[name];
    $(id).addEventListener("change", (ev) => setOption(name, ev.target.checked));
  }
  $("unit-select").addEventListener("change", (ev) => setUnit(ev.target.value));
  $("vrm-input").addEventListener("input", (ev) => {
    const v = Number(ev.target.value);
    setOption("vrmM", ev.target.value === "" || !(v > 0) ? 0 : v * (state.options.unit === "nm" ? 185.2 : 1));
  });
  $("ebl-input").addEventListener("input", (ev) => {
    const v = Number(ev.target.value);
    setOption("eblDeg", ev.target.value === "" || !Number.isFinite(v) ? null : ((v % 360) + 360) % 360);
  });
  syncUnitInputs();
  $("zoom-in").addEventListener("click", () => map.zoomBy(1.5));
  $("zoom-out").addEventListener("click", () => map.zoomBy(1 / 1.5));
  $("zoom-fit").addEventListener("click", () => map.fit(state.run.bounds()));
  $("help-list").innerHTML = SHORTCUTS.map(([k, what]) => `<dt>${escapeHtml(k)}</dt><dd>${escapeHtml(what)}</dd>`).join("");
  $("help-button").addEventListener("click", () => $("help-dialog").showModal());
  document.querySelector("header").addEventListener("click", (ev) => ev.target.closest("button")?.blur());
  for (const select of document.querySelectorAll("header select, .map-pane select, .foil-controls select")) {
    select.addEventListener("change", () => select.blur()); // the arrows stay transport keys
  }
  document.querySelector(".map-pane").addEventListener("click", (ev) => ev.target.closest("button")?.blur());
  return labels;
}

function toggleVectorMode() {
  setOption("vectorMode", state.options.vectorMode === "true" ? "relative" : "true");
}

function toggleOrientation() {
  setOption("orientation", state.options.orientation === "head-up" ? "north-up" : "head-up");
  map.fit(state.run.bounds());
}

function toggleOption(name) {
  setOption(name, !state.options[name]);
  const box = { pastTrack: "toggle-track", guardRing: "toggle-guard" }[name];
  if (box) $(box).checked = state.options[name];
}

function acknowledge(id) {
  state.acked.add(id);
  store.touch();
  render();
}

async function main() {
  [state.config, state.words] = await Promise.all([api.config(), api.words()]);
  const savedPalette = loadPrefs();
  clock = new PlaybackClock(() => render());
  explainer = new Explainer((body) => api.explain(body), () => {
    store.touch();
    render();
  });
  map = new MapView($("map"), {
    scaleBar: $("scale-bar-line"), scaleLabel: $("scale-bar-label"), northArrow: $("north-arrow"), onCandidate: chooseCandidate,
    onTarget: selectTarget, onViewChange: () => render(),
  });
  const labels = bindControls();
  head = new DecisionHead($("decision-head"), { onDecision: decide, onAck: acknowledge });
  actions = new ActionPanel($("action-panel"), { labels, roles: state.words.foil_roles });
  targets = new TargetTable($("target-panel"), {
    onSelect: selectTarget,
    onToggle: toggleTarget,
    onAck: acknowledge,
    onLimits: (limits) => {
      store.set({ limits, limitsSet: true });
      savePrefs();
      render();
    },
  });
  targets.setLimits(state.limits);
  detail = new TargetDetail($("target-detail"), { words: state.words, onClose: () => selectTarget(null) });
  transport = new Transport($("transport"), clock, {
    run: () => state.run,
    actions: {
      toggleExplanations, nextPalette, help: () => $("help-dialog").showModal(), toggleVectorMode, toggleOrientation,
      togglePastTrack: () => toggleOption("pastTrack"), toggleGuardRing: () => toggleOption("guardRing"),
      toggleUnit: () => setUnit(state.options.unit === "nm" ? "m" : "nm"), fit: () => map.fit(state.run.bounds()),
    },
  });
  study = new Study(document, { study: state.config.study, openTrial, onChange: () => { store.touch(); render(); } });
  applyPalette(savedPalette || "dusk");
  syncExplanations();
  window.__xai = {
    seek: (t) => clock.seek(t),
    state: () => ({
      scenarioId: state.run?.id ?? null, time: clock.time, playing: clock.playing, rate: clock.rate,
      duration: clock.duration, planIndex: state.planIndex, palette: state.palette, explanations: state.explanations,
      ready: state.explanations && state.panelDecision !== null ? explainer.ready : true,
      explanation: explainer.current, requested: state.requested, characteristic: state.characteristic,
      options: { ...state.options }, limits: { ...state.limits }, scale: map.scale, center: { ...map.center },
      rotation: map.rotationDeg, decisionTimes: state.run?.decisionTimes ?? [], study: study.session,
      selected: state.selected, hidden: [...state.hidden].sort(), panelDecision: state.panelDecision, version: store.version,
      situations: state.run && state.planIndex >= 0 ? state.run.plans[state.planIndex].situations : [],
    }),
  };
  const requested = new URL(window.location.href).searchParams.get("scenario");
  const known = await refreshScenarios();
  if (!(await study.resume())) {
    if (requested && !known.includes(requested)) {
      $("fatal").hidden = false;
      $("fatal").textContent = `No scenario "${requested}"; opened ${state.config.default_scenario} instead.`;
      await openScenario(state.config.default_scenario);
    } else {
      await openScenario(requested || state.config.default_scenario);
    }
  }
  document.body.dataset.ready = "true";
}

main().catch((err) => {
  document.body.dataset.ready = "error";
  $("fatal").hidden = false;
  $("fatal").textContent = `The interface could not start: ${err.message}`;
});
