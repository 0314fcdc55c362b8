// The right-hand panels: the action table with its explanation boxes (top) and the target table
// (bottom), both rebuilt only when their data change; the countdown follows the clock.

import { bearing, countdown, distance, duration, escapeHtml, maneuverLabel, rateOfTurn, speed } from "./format.js";
import { targetClass } from "./map.js";

function swatch(role) {
  return `<svg class="swatch line-${role}" width="34" height="10" aria-hidden="true"><line x1="2" y1="5" x2="32" y2="5"/><circle cx="9" cy="5" r="2"/><circle cx="25" cy="5" r="2"/></svg>`;
}

/** "Proposed", "Nominal", "Alternative (port turn)": the explanation text's labels (`words.foil_roles`). */
function roleLabel(entry, labels, roles) {
  const label = escapeHtml(roles[entry.role] || entry.role);
  if (entry.role !== "alternative") return label;
  return `${label}<span class="characteristic">${escapeHtml(labels[entry.characteristic] || entry.characteristic)}</span>`;
}

/** Course (°) and speed (m/s) of a plan's candidate: the autopilot references plus its offsets. */
export function candidateOrder(plan, candidate) {
  return { courseDeg: (plan.course_ref_deg + candidate.course_offset_deg + 360) % 360, speedMps: plan.speed_ref_mps * candidate.speed_factor };
}

/**
 * The decision head (always shown, explanations or not): the alarm indicator, the own ship's
 * heading, COG, SOG and rate of turn, the maneuver in force, the next decision point's countdown
 * and Accept / Decline (Decline asks why before it is stored).
 */
export class DecisionHead {
  constructor(root, { onDecision, onAck }) {
    this.root = root;
    const q = (id) => root.querySelector(`[data-testid=${id}]`);
    this.el = {
      alarm: q("alarm-indicator"), hdg: q("own-hdg"), cog: q("own-cog"), sog: q("own-sog"), rot: q("own-rot"),
      inForce: q("in-force"), countdown: q("decision-countdown"), box: q("decision-box"), status: q("decision-status"),
      accept: q("decision-accept"), decline: q("decision-decline"), reason: q("decline-reason"), reasonText: q("decline-reason-text"),
    };
    const after = (fn) => (ev) => {
      ev.currentTarget.blur(); // a button never keeps focus: Space and Enter stay transport keys
      fn();
    };
    this.el.accept.addEventListener("click", after(() => onDecision("accept", null)));
    this.el.decline.addEventListener("click", after(() => this._askWhy()));
    q("decline-confirm").addEventListener("click", after(() => {
      const why = this.el.reasonText.value.trim();
      this.el.reason.hidden = true;
      onDecision("decline", why || null);
    }));
    q("decline-cancel").addEventListener("click", after(() => { this.el.reason.hidden = true; }));
    this.el.alarm.addEventListener("click", (ev) => {
      const ack = ev.target.closest("[data-ack]");
      if (ack) onAck(ack.dataset.ack);
    });
    this._stamp = null;
  }

  _askWhy() {
    this.el.reason.hidden = false;
    this.el.reasonText.value = "";
    this.el.reasonText.focus();
  }

  /** Every frame: own-ship data, countdown; the rest when `stamp` changes. */
  render({ stamp, time, nav, inForce, inForceWords, dp, decided, alarms, acked, unit }) {
    this.el.hdg.textContent = bearing(nav.headingDeg);
    this.el.cog.textContent = bearing(nav.cogDeg);
    this.el.sog.textContent = speed(nav.sogMps);
    this.el.rot.textContent = rateOfTurn(nav.rotDegPerMin);
    const holding = inForce.chosen_index !== inForce.nominal_index;
    this.el.countdown.textContent = dp === undefined
      ? `none ahead: the CAS ${holding ? "holds its maneuver" : "follows the autopilot"}`
      : `t = ${dp} s · ${countdown(dp - time)}`;
    if (stamp === this._stamp) return;
    this._stamp = stamp;
    this.el.inForce.textContent = `${inForceWords} (since t = ${inForce.time_s} s)`;
    this.el.box.hidden = dp === undefined;
    this.el.accept.disabled = this.el.decline.disabled = Boolean(decided);
    if (decided) this.el.reason.hidden = true;
    this.el.status.textContent = decided
      ? `${decided.decision === "accept" ? "Accepted" : "Declined"} at t = ${Number(decided.at_time_s).toFixed(1)} s.`
      : dp === undefined ? "" : "Awaiting your decision.";
    this.el.alarm.hidden = alarms.length === 0;
    this.el.alarm.innerHTML = alarms.length === 0 ? "" : `<strong>⚠ CPA/TCPA alarm</strong> ${alarms.map((s) =>
      `<span class="alarm-item">${escapeHtml(s.target_id)}: CPA ${escapeHtml(distance(s.cpa_m, unit))} in ${escapeHtml(duration(s.tcpa_s))}${acked.has(s.target_id) ? " (acknowledged)"
        : ` <button type="button" class="ack" data-ack="${escapeHtml(s.target_id)}" data-testid="alarm-ack-${escapeHtml(s.target_id)}">ACK</button>`}</span>`).join(" ")}`;
  }

  setStatus(text) {
    this.el.status.textContent = text;
  }
}

/** The action table: the decision point's maneuvers worded from the heading, each foil's box under its row. */
export class ActionPanel {
  constructor(root, { labels, roles }) {
    this.root = root;
    this.labels = labels;
    this.roles = roles;
    this.body = root.querySelector("[data-testid=action-body]");
    this._stamp = null;
  }

  /**
   * `rows`: [{entry (role, course_deg, speed_mps, speed_factor, available, text)}], worded from
   * `headingDeg` (the own ship's heading at the decision point); `note` when nothing is explained.
   */
  render({ stamp, rows, headingDeg, note }) {
    if (stamp === this._stamp) return;
    this._stamp = stamp;
    const html = rows.map((entry) => this._row(entry, headingDeg));
    if (note) html.push(`<tr><td colspan="4"><div class="note" data-testid="explanation-note">${escapeHtml(note)}</div></td></tr>`);
    this.body.innerHTML = html.join("");
  }

  _row(entry, headingDeg) {
    const role = entry.role;
    const available = entry.available !== false;
    const words = available ? maneuverLabel({ role, headingDeg, courseDeg: entry.course_deg, speedFactor: entry.speed_factor, speedMps: entry.speed_mps }) : "";
    const cells = available
      ? `<td data-testid="maneuver-${role}">${escapeHtml(words)}</td><td class="num">${bearing(entry.course_deg)}</td><td class="num">${speed(entry.speed_mps)}</td>`
      : `<td colspan="3" class="muted">no candidate has this characteristic</td>`;
    const head = `<tr class="action-row row-${role}" data-testid="action-${role}"><th scope="row">${swatch(role)} ${roleLabel(entry, this.labels, this.roles)}</th>${cells}</tr>`;
    if (!entry.text) return head;
    return `${head}<tr class="explanation-row"><td colspan="4"><div class="explanation tint-${role}" data-testid="explanation-${role}">${escapeHtml(entry.text)}</div></td></tr>`;
  }
}

const COLUMNS = [
  ["id", "ID", "target and its colour"], ["range_m", "Rng", "range"], ["bearing_deg", "Brg", "true bearing"],
  ["course_deg", "COG", "course over ground"], ["speed_mps", "SOG", "speed over ground"],
  ["cpa_m", "CPA", "ARPA CPA: both ships holding course and speed"], ["tcpa_s", "TCPA", "time to that CPA"],
  ["cas_cpa_m", "CPA CAS", "CPA along the CAS's proposed maneuver at the next decision point"],
];

function sortValue(row, key) {
  if (key === "id") return row.target_id;
  if (key === "situation") return row.situation;
  if ((key === "cpa_m" || key === "tcpa_s") && row.tcpa_s < 0) return Infinity; // past CPA: last
  if (key === "cas_cpa_m") return row.cas_cpa_m ?? Infinity;
  return row[key];
}

export class TargetTable {
  constructor(root, { onSelect, onAck, onLimits, onToggle }) {
    this.root = root;
    this.table = root.querySelector("[data-testid=target-table]");
    this.sort = { key: "tcpa_s", dir: 1 };
    this.cpaInput = root.querySelector("[data-testid=cpa-limit]");
    this.tcpaInput = root.querySelector("[data-testid=tcpa-limit]");
    for (const input of [this.cpaInput, this.tcpaInput]) input.addEventListener("change", () => onLimits(this.limits));
    this.table.addEventListener("click", (ev) => {
      const toggle = ev.target.closest("[data-toggle]");
      if (toggle) return onToggle(toggle.dataset.toggle);
      const ack = ev.target.closest("[data-ack]");
      if (ack) return onAck(ack.dataset.ack);
      const th = ev.target.closest("th[data-sort]");
      if (th) return this._sortBy(th.dataset.sort);
      const tr = ev.target.closest("tr[data-target], tr[data-situation-of]");
      if (tr) onSelect(tr.dataset.target ?? tr.dataset.situationOf);
    });
    this.table.addEventListener("keydown", (ev) => {
      if (ev.key !== "Enter" && ev.key !== " ") return;
      if (ev.target.matches?.("tr[data-target]")) {
        ev.preventDefault();
        ev.stopPropagation(); // not the Space play/pause shortcut
        onSelect(ev.target.dataset.target);
      } else if (ev.target.matches?.("th[data-sort]")) {
        ev.preventDefault();
        ev.stopPropagation();
        this._sortBy(ev.target.dataset.sort);
      }
    });
    this._last = null;
    this._stamp = null;
  }

  get limits() {
    return { cpaM: Number(this.cpaInput.value) || 0, tcpaS: Number(this.tcpaInput.value) || 0 };
  }

  setLimits({ cpaM, tcpaS }) {
    this.cpaInput.value = cpaM;
    this.tcpaInput.value = tcpaS;
  }

  _sortBy(key) {
    this.sort = { key, dir: this.sort.key === key ? -this.sort.dir : 1 };
    this._stamp = null;
    if (this._last) this.render(this._last);
  }

  /**
   * Rebuild the table when `stamp` changes. `rows`: the plan in force's situations, each with
   * `cas_cpa_m` (along the proposed maneuver) and `note` (why it is shown as it is, or null).
   */
  render(frame) {
    const { stamp, rows: situations, targets, acked, selected, hidden, dangerous, unit } = frame;
    if (stamp === this._stamp) return;
    this._stamp = stamp;
    this._last = frame;
    const focused = this.table.contains(document.activeElement) ? document.activeElement.dataset.testid : null;
    const { key, dir } = this.sort;
    const rows = [...situations].sort((a, b) => {
      const va = sortValue(a, key);
      const vb = sortValue(b, key);
      const primary = typeof va === "string" ? va.localeCompare(vb) : va - vb;
      return (primary || a.range_m - b.range_m) * (primary ? dir : 1);
    });
    const head = `<th class="toggle-cell" title="Show the target's prediction, vector and past track"><span aria-hidden="true">◉</span><span class="sr-only">shown</span></th>` + COLUMNS.map(([k, label, title]) => {
      const mark = k === key ? (dir > 0 ? " ▲" : " ▼") : "";
      return `<th data-sort="${k}" data-testid="sort-${k}" tabindex="0" title="${escapeHtml(title)}" aria-sort="${k === key ? (dir > 0 ? "ascending" : "descending") : "none"}">${label}${mark}</th>`;
    }).join("");
    const body = rows.map((s) => {
      const id = escapeHtml(s.target_id);
      const shown = !hidden.has(s.target_id);
      const toggle = `<input type="checkbox" class="layer-toggle" data-toggle="${id}" data-testid="target-toggle-${id}"${shown ? " checked" : ""}
        title="Show ${id}'s prediction, vector and past track" aria-label="Show ${id}'s prediction, vector and past track">`;
      const index = targets.findIndex((t) => t.id === s.target_id);
      const isDanger = dangerous.has(s.target_id);
      const flag = isDanger ? `<span class="danger-flag" title="dangerous: CPA and TCPA below the limits" data-testid="danger-${id}">⚠</span>${acked.has(s.target_id) ? "" : `<button type="button" class="ack" data-ack="${id}" data-testid="ack-${id}" title="Acknowledge the alarm">ACK</button>`}` : "";
      const hazard = s.hazard_only ? `<span class="hazard-flag" title="a hazard the CAS has not assessed yet" data-testid="hazard-${id}">◆</span>` : "";
      const isSelected = selected === s.target_id;
      const note = s.note ? `<span class="row-note" data-testid="target-note-${id}">${escapeHtml(s.note)}</span>` : "";
      const situation = s.words ? `<span data-testid="target-words-${id}">${escapeHtml(s.words)}</span>` : "";
      const cls = [isDanger && "danger", isSelected && "selected", !s.assessed && !s.hazard_only && "irrelevant", s.hazard_only && "unassessed-hazard", !shown && "layers-hidden"].filter(Boolean).join(" ");
      return `<tr data-target="${id}" data-testid="target-row-${id}" tabindex="0" aria-selected="${isSelected}" class="${cls}">
        <td class="toggle-cell">${toggle}</td><td class="id-cell"><span class="chip ${targetClass(index)}"></span>${id}${hazard}${flag}</td><td>${distance(s.range_m, unit)}</td><td>${bearing(s.bearing_deg)}</td>
        <td>${bearing(s.course_deg)}</td><td>${speed(s.speed_mps)}</td><td data-testid="target-cpa-${id}">${distance(s.cpa_m, unit)}</td><td>${s.tcpa_s < 0 ? "past" : duration(s.tcpa_s)}</td>
        <td data-testid="target-cas-cpa-${id}">${distance(s.cas_cpa_m, unit)}</td></tr>
        <tr class="situation-row ${cls}" data-situation-of="${id}"><td></td><td colspan="${COLUMNS.length}" class="situation-cell" data-testid="target-situation-${id}">${situation}${note}</td></tr>`;
    }).join("");
    this.table.innerHTML = `<thead><tr>${head}</tr></thead><tbody>${body || `<tr><td colspan="${COLUMNS.length + 1}" class="muted">no targets</td></tr>`}</tbody>`;
    if (focused) this.table.querySelector(`[data-testid="${CSS.escape(focused)}"]`)?.focus();
  }
}

const LINE_LABELS = { fact: "proposed (fact)", nominal: "nominal", alternative: "alternative", requested: "requested" };

function dataRow(label, value, testid) {
  return `<dt>${escapeHtml(label)}</dt><dd data-testid="${testid}">${escapeHtml(value)}</dd>`;
}

/**
 * The selected target's data area (ARPA "selected target"): its state as perceived at the plan in
 * force and its CPA with each displayed trajectory (fact, nominal, alternative, requested).
 */
export class TargetDetail {
  constructor(root, { words, onClose }) {
    this.root = root;
    this.words = words;
    this.root.addEventListener("click", (ev) => {
      if (ev.target.closest("[data-testid=target-detail-close]")) onClose();
    });
    this._key = null;
  }

  /** `situation` from the plan in force, `display` the map's displayed plan (its lines carry measures). */
  render(situation, target, index, display, unit = "nm") {
    if (!situation) {
      if (this._key !== null) {
        this._key = null;
        this.root.hidden = true;
        this.root.replaceChildren();
      }
      return;
    }
    const lines = display.lines.map((l) => [l.role, l.characteristic, l.measures?.targets?.find((m) => m.id === situation.target_id)]);
    const key = JSON.stringify([situation, display.time, lines, target?.length_m, unit]);
    if (key === this._key) return;
    this._key = key;
    const id = escapeHtml(situation.target_id);
    const s = situation;
    const words = this.words;
    const rule = s.rule ? `Rule ${s.rule}` : "–";
    const measures = lines.filter(([, , m]) => m).map(([role, characteristic, m]) => {
      const label = `CPA ${LINE_LABELS[role] || role}${role === "alternative" && characteristic ? ` (${characteristic})` : ""}`;
      const tcpa = m.tcpa_s < 0 ? "past" : `in ${duration(m.tcpa_s)}`;
      return dataRow(label, `${distance(m.cpa_m, unit)} · ${tcpa}`, `target-detail-cpa-${role}`);
    }).join("");
    this.root.innerHTML = `
      <h3><span class="chip ${targetClass(index)}"></span><span data-testid="target-detail-id">${id}</span>
        <span class="muted">selected target${target ? ` · length ${Math.round(target.length_m)} m` : ""}</span>
        <button type="button" class="close" data-testid="target-detail-close" title="Deselect ${id}" aria-label="Deselect ${id}">×</button></h3>
      <dl class="detail-grid">
        ${dataRow("Range", distance(s.range_m, unit), "target-detail-range")}
        ${dataRow("Bearing", bearing(s.bearing_deg), "target-detail-bearing")}
        ${dataRow("COG", bearing(s.course_deg), "target-detail-cog")}
        ${dataRow("SOG", speed(s.speed_mps), "target-detail-sog")}
        ${dataRow("CPA", distance(s.cpa_m, unit), "target-detail-cpa")}
        ${dataRow("TCPA", s.tcpa_s < 0 ? "past" : duration(s.tcpa_s), "target-detail-tcpa")}
        ${dataRow("Situation", s.assessed ? words.situations[s.situation] : `${words.not_assessed} (${words.situations[s.situation]} by geometry)`, "target-detail-situation")}
        ${dataRow("Rule", rule, "target-detail-rule")}
        ${dataRow("Own role", words.roles[s.role] || "–", "target-detail-role")}
      </dl>
      ${measures ? `<p class="muted detail-note">Along the trajectories of the plan at t = ${escapeHtml(display.time)} s:</p><dl class="detail-grid wide">${measures}</dl>` : ""}`;
    this.root.hidden = false;
  }
}
