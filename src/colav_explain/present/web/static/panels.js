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
  constructor(root, { onSelect, onAck, onLimits }) {
    this.root = root;
    this.table = root.querySelector("[data-testid=target-table]");
    this.sort = { key: "tcpa_s", dir: 1 };
    this.cpaInput = root.querySelector("[data-testid=cpa-limit]");
    this.tcpaInput = root.querySelector("[data-testid=tcpa-limit]");
    for (const input of [this.cpaInput, this.tcpaInput]) input.addEventListener("change", () => onLimits(this.limits));
    this.table.addEventListener("click", (ev) => {
      const ack = ev.target.closest("[data-ack]");
      if (ack) return onAck(ack.dataset.ack);
      const th = ev.target.closest("th[data-sort]");
      if (th) return this._sortBy(th.dataset.sort);
      const tr = ev.target.closest("tr[data-target]");
      if (tr) onSelect(tr.dataset.target);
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

  /** Rebuild the table when its data, sort, limits, acknowledgements or selection change; returns the dangerous ids. */
  render(situations, targets, acked, selected) {
    const { cpaM, tcpaS } = this.limits;
    const stamp = [situations, acked.size, selected, this.sort.key, this.sort.dir, cpaM, tcpaS];
    if (this._stamp && stamp.every((v, i) => v === this._stamp[i])) return this._danger;
    this._stamp = stamp;
    this._last = [situations, targets, acked, selected];
    const danger = this.dangerous(situations);
    this._danger = danger;
    const { key, dir } = this.sort;
    const rows = [...situations].sort((a, b) => {
      const va = sortValue(a, key);
      const vb = sortValue(b, key);
      const primary = typeof va === "string" ? va.localeCompare(vb) : va - vb;
      return (primary || a.range_m - b.range_m) * (primary ? dir : 1);
    });
    const head = COLUMNS.map(([k, label]) => {
      const mark = k === key ? (dir > 0 ? " ▲" : " ▼") : "";
      return `<th data-sort="${k}" data-testid="sort-${k}" aria-sort="${k === key ? (dir > 0 ? "ascending" : "descending") : "none"}">${label}${mark}</th>`;
    }).join("");
    const body = rows.map((s) => {
      const index = targets.findIndex((t) => t.id === s.target_id);
      const isDanger = danger.has(s.target_id);
      const flag = isDanger ? `<span class="danger-flag" title="dangerous: CPA and TCPA below the limits" data-testid="danger-${escapeHtml(s.target_id)}">⚠</span>${acked.has(s.target_id) ? "" : `<button class="ack" data-ack="${escapeHtml(s.target_id)}" data-testid="ack-${escapeHtml(s.target_id)}" title="Acknowledge the alarm">ACK</button>`}` : "";
      const rule = s.rule ? ` · R${s.rule} ${s.role}` : "";
      return `<tr data-target="${escapeHtml(s.target_id)}" data-testid="target-row-${escapeHtml(s.target_id)}" class="${isDanger ? "danger" : ""}${selected === s.target_id ? " selected" : ""}${s.relevant ? "" : " irrelevant"}">
        <td><span class="chip ${targetClass(index)}"></span>${escapeHtml(s.target_id)}${flag}</td><td>${metres(s.range_m)}</td><td>${bearing(s.bearing_deg)}</td>
        <td>${bearing(s.course_deg)}</td><td>${speed(s.speed_mps)}</td><td>${metres(s.cpa_m)}</td><td>${s.tcpa_s < 0 ? "past" : duration(s.tcpa_s)}</td>
        <td>${escapeHtml(s.situation)}${escapeHtml(rule)}</td></tr>`;
    }).join("");
    this.table.innerHTML = `<thead><tr>${head}</tr></thead><tbody>${body || `<tr><td colspan="8" class="muted">no targets</td></tr>`}</tbody>`;
    return danger;
  }
}
