// The right-hand panels: the action table with its explanation boxes (top) and the target table
// (bottom), both rebuilt only when their data change; the countdown follows the clock.

import { bearing, duration, escapeHtml, metres, offset, speed } from "./format.js";
import { targetClass } from "./map.js";

const ROLE_LABELS = { fact: "Proposed", nominal: "Nominal", requested: "Requested" };

function swatch(role) {
  return `<svg class="swatch line-${role}" width="34" height="10" aria-hidden="true"><line x1="2" y1="5" x2="32" y2="5"/><circle cx="9" cy="5" r="2"/><circle cx="25" cy="5" r="2"/></svg>`;
}

function maneuverWords(entry) {
  if (entry.maneuver) return entry.maneuver;
  const turn = Math.round(entry.course_offset_deg) === 0 ? "hold course" : offset(entry.course_offset_deg);
  return entry.speed_factor >= 1 ? turn : `${turn}, speed ×${entry.speed_factor}`;
}

function roleLabel(entry, labels) {
  if (entry.role !== "alternative") return escapeHtml(ROLE_LABELS[entry.role] || entry.role);
  return `Alternative<span class="characteristic">${escapeHtml(labels[entry.characteristic] || entry.characteristic)}</span>`;
}

export class ActionPanel {
  constructor(root, { onDecision, labels }) {
    this.root = root;
    this.labels = labels;
    this.countdown = root.querySelector("[data-testid=decision-countdown]");
    this.body = root.querySelector("[data-testid=action-body]");
    this.decisionBox = root.querySelector("[data-testid=decision-box]");
    this.status = root.querySelector("[data-testid=decision-status]");
    root.querySelector("[data-testid=decision-accept]").addEventListener("click", () => onDecision("accept"));
    root.querySelector("[data-testid=decision-decline]").addEventListener("click", () => onDecision("decline"));
    this._key = null;
    this._decisionTime = null;
    this._triggered = false;
  }

  /** Show an explanation (or, with `explanation` null, the plan in force and why nothing is explained). */
  show(explanation, plan, note) {
    const key = explanation ? JSON.stringify([explanation.requested_at_s, explanation.decision_time_s, explanation.text]) : `plan:${plan.time_s}:${note}`;
    if (key === this._key) return;
    this._key = key;
    this._triggered = Boolean(explanation?.triggered);
    this._decisionTime = explanation ? explanation.decision_time_s : null;
    const rows = [];
    if (explanation) {
      rows.push(this._row(explanation.fact, null));
      for (const foil of [...explanation.foils, ...(explanation.unavailable || [])]) rows.push(this._row(foil, foil.text));
    } else {
      const fact = plan.candidates[plan.chosen_index];
      const nominal = plan.candidates[plan.nominal_index];
      rows.push(this._row({ role: "fact", ...fact, course_deg: plan.course_ref_deg + fact.course_offset_deg, speed_mps: plan.speed_ref_mps * fact.speed_factor }, null));
      rows.push(this._row({ role: "nominal", ...nominal, course_deg: plan.course_ref_deg, speed_mps: plan.speed_ref_mps * nominal.speed_factor }, null));
      rows.push(`<tr><td colspan="4"><div class="note" data-testid="explanation-note">${escapeHtml(note)}</div></td></tr>`);
    }
    this.body.innerHTML = rows.join("");
    this.decisionBox.hidden = !this._triggered;
  }

  _row(entry, text) {
    const role = entry.role;
    const available = entry.available !== false;
    const cells = available
      ? `<td>${escapeHtml(maneuverWords(entry))}</td><td class="num">${bearing(entry.course_deg)}</td><td class="num">${speed(entry.speed_mps)}</td>`
      : `<td colspan="3" class="muted">no candidate has this characteristic</td>`;
    const head = `<tr class="action-row row-${role}" data-testid="action-${role}"><th scope="row">${swatch(role)} ${roleLabel(entry, this.labels)}</th>${cells}</tr>`;
    if (text === null) return head;
    return `${head}<tr class="explanation-row"><td colspan="4"><div class="explanation tint-${role}" data-testid="explanation-${role}">${escapeHtml(text)}</div></td></tr>`;
  }

  /** The countdown to the decision point, every frame. */
  tick(time) {
    if (this._decisionTime === null) {
      this.countdown.textContent = "Plan in force";
      return;
    }
    if (!this._triggered) {
      this.countdown.textContent = "No avoidance maneuver ahead: following the autopilot";
      return;
    }
    const lead = this._decisionTime - time;
    const when = lead > 0.5 ? `in ${duration(lead)}` : lead > -0.5 ? "now" : `${duration(-lead)} ago`;
    this.countdown.textContent = `Decision point t = ${this._decisionTime} s · ${when}`;
  }

  setStatus(text) {
    this.status.textContent = text;
  }
}

const COLUMNS = [
  ["id", "ID"], ["range_m", "Rng"], ["bearing_deg", "Brg"], ["course_deg", "COG"], ["speed_mps", "SOG"],
  ["cpa_m", "CPA"], ["tcpa_s", "TCPA"], ["situation", "Situation · rule"],
];

function sortValue(row, key) {
  if (key === "id") return row.target_id;
  if (key === "situation") return row.situation;
  if ((key === "cpa_m" || key === "tcpa_s") && row.tcpa_s < 0) return Infinity; // past CPA: last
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
      const tr = ev.target.closest("tr[data-target]");
      if (tr) onSelect(tr.dataset.target);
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
    this._danger = new Set();
  }

  get limits() {
    return { cpaM: Number(this.cpaInput.value) || 0, tcpaS: Number(this.tcpaInput.value) || 0 };
  }

  setLimits({ cpaM, tcpaS }) {
    this.cpaInput.value = cpaM;
    this.tcpaInput.value = tcpaS;
  }

  /** Targets breaking both limits (ARPA CPA/TCPA alarm). */
  dangerous(situations) {
    const { cpaM, tcpaS } = this.limits;
    return new Set(situations.filter((s) => s.cpa_m < cpaM && s.tcpa_s >= 0 && s.tcpa_s < tcpaS).map((s) => s.target_id));
  }

  _sortBy(key) {
    this.sort = { key, dir: this.sort.key === key ? -this.sort.dir : 1 };
    if (this._last) this.render(...this._last);
  }

  /**
   * Rebuild the table when its data, sort, limits, acknowledgements, selection or layer toggles change;
   * returns the dangerous ids. `hidden`: ids whose prediction, vector and past track are hidden.
   */
  render(situations, targets, acked, selected, hidden = new Set()) {
    const { cpaM, tcpaS } = this.limits;
    const stamp = [situations, acked.size, selected, this.sort.key, this.sort.dir, cpaM, tcpaS, [...hidden].sort().join(",")];
    if (this._stamp && stamp.every((v, i) => v === this._stamp[i])) return this._danger;
    this._stamp = stamp;
    this._last = [situations, targets, acked, selected, hidden];
    const focused = this.table.contains(document.activeElement) ? document.activeElement.dataset.testid : null;
    const danger = this.dangerous(situations);
    this._danger = danger;
    const { key, dir } = this.sort;
    const rows = [...situations].sort((a, b) => {
      const va = sortValue(a, key);
      const vb = sortValue(b, key);
      const primary = typeof va === "string" ? va.localeCompare(vb) : va - vb;
      return (primary || a.range_m - b.range_m) * (primary ? dir : 1);
    });
    const head = `<th class="toggle-cell" title="Show the target's prediction, vector and past track"><span aria-hidden="true">◉</span><span class="sr-only">shown</span></th>` + COLUMNS.map(([k, label]) => {
      const mark = k === key ? (dir > 0 ? " ▲" : " ▼") : "";
      return `<th data-sort="${k}" data-testid="sort-${k}" tabindex="0" aria-sort="${k === key ? (dir > 0 ? "ascending" : "descending") : "none"}">${label}${mark}</th>`;
    }).join("");
    const body = rows.map((s) => {
      const id = escapeHtml(s.target_id);
      const shown = !hidden.has(s.target_id);
      const toggle = `<input type="checkbox" class="layer-toggle" data-toggle="${id}" data-testid="target-toggle-${id}"${shown ? " checked" : ""}
        title="Show ${id}'s prediction, vector and past track" aria-label="Show ${id}'s prediction, vector and past track">`;
      const index = targets.findIndex((t) => t.id === s.target_id);
      const isDanger = danger.has(s.target_id);
      const flag = isDanger ? `<span class="danger-flag" title="dangerous: CPA and TCPA below the limits" data-testid="danger-${escapeHtml(s.target_id)}">⚠</span>${acked.has(s.target_id) ? "" : `<button class="ack" data-ack="${escapeHtml(s.target_id)}" data-testid="ack-${escapeHtml(s.target_id)}" title="Acknowledge the alarm">ACK</button>`}` : "";
      const rule = s.rule ? ` · R${s.rule} ${s.role}` : "";
      const isSelected = selected === s.target_id;
      return `<tr data-target="${id}" data-testid="target-row-${id}" tabindex="0" aria-selected="${isSelected}" class="${isDanger ? "danger" : ""}${isSelected ? " selected" : ""}${s.assessed ? "" : " irrelevant"}${shown ? "" : " layers-hidden"}">
        <td class="toggle-cell">${toggle}</td><td><span class="chip ${targetClass(index)}"></span>${escapeHtml(s.target_id)}${flag}</td><td>${metres(s.range_m)}</td><td>${bearing(s.bearing_deg)}</td>
        <td>${bearing(s.course_deg)}</td><td>${speed(s.speed_mps)}</td><td>${metres(s.cpa_m)}</td><td>${s.tcpa_s < 0 ? "past" : duration(s.tcpa_s)}</td>
        <td>${escapeHtml(s.situation)}${escapeHtml(rule)}</td></tr>`;
    }).join("");
    this.table.innerHTML = `<thead><tr>${head}</tr></thead><tbody>${body || `<tr><td colspan="9" class="muted">no targets</td></tr>`}</tbody>`;
    if (focused) this.table.querySelector(`[data-testid="${focused}"]`)?.focus();
    return danger;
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
  constructor(root, { onClose }) {
    this.root = root;
    this.root.addEventListener("click", (ev) => {
      if (ev.target.closest("[data-testid=target-detail-close]")) onClose();
    });
    this._key = null;
  }

  /** `situation` from the plan in force, `display` the map's displayed plan (its lines carry measures). */
  render(situation, target, index, display) {
    if (!situation) {
      if (this._key !== null) {
        this._key = null;
        this.root.hidden = true;
        this.root.replaceChildren();
      }
      return;
    }
    const lines = display.lines.map((l) => [l.role, l.characteristic, l.measures?.targets?.find((m) => m.id === situation.target_id)]);
    const key = JSON.stringify([situation, display.time, lines, target?.length_m]);
    if (key === this._key) return;
    this._key = key;
    const id = escapeHtml(situation.target_id);
    const s = situation;
    const rule = s.rule ? `Rule ${s.rule}` : "–";
    const measures = lines.filter(([, , m]) => m).map(([role, characteristic, m]) => {
      const label = `CPA ${LINE_LABELS[role] || role}${role === "alternative" && characteristic ? ` (${characteristic})` : ""}`;
      const tcpa = m.tcpa_s < 0 ? "past" : `in ${duration(m.tcpa_s)}`;
      return dataRow(label, `${metres(m.cpa_m)} · ${tcpa}`, `target-detail-cpa-${role}`);
    }).join("");
    this.root.innerHTML = `
      <h3><span class="chip ${targetClass(index)}"></span><span data-testid="target-detail-id">${id}</span>
        <span class="muted">selected target${target ? ` · length ${Math.round(target.length_m)} m` : ""}</span>
        <button type="button" class="close" data-testid="target-detail-close" title="Deselect ${id}" aria-label="Deselect ${id}">×</button></h3>
      <dl class="detail-grid">
        ${dataRow("Range", metres(s.range_m), "target-detail-range")}
        ${dataRow("Bearing", bearing(s.bearing_deg), "target-detail-bearing")}
        ${dataRow("COG", bearing(s.course_deg), "target-detail-cog")}
        ${dataRow("SOG", speed(s.speed_mps), "target-detail-sog")}
        ${dataRow("CPA", metres(s.cpa_m), "target-detail-cpa")}
        ${dataRow("TCPA", s.tcpa_s < 0 ? "past" : duration(s.tcpa_s), "target-detail-tcpa")}
        ${dataRow("Situation", s.situation, "target-detail-situation")}
        ${dataRow("Rule", rule, "target-detail-rule")}
        ${dataRow("Own role", s.role || "none", "target-detail-role")}
      </dl>
      ${measures ? `<p class="muted detail-note">Along the trajectories of the plan at t = ${escapeHtml(display.time)} s:</p><dl class="detail-grid wide">${measures}</dl>` : ""}`;
    this.root.hidden = false;
  }
}
