// Study mode (paper section IV): a sequence of trials with one decision each, then the Q1-Q6
// questionnaire with free-text answers. Every answer is stored by the server at once; the session id
// and an unsent questionnaire draft are kept in localStorage, so a reload resumes where it stopped.

import { api } from "./api.js";
import { escapeHtml } from "./format.js";

const SESSION_KEY = "colav.study.session";
const DRAFT_KEY = "colav.study.draft";

function $(root, id) {
  return root.querySelector(`[data-testid=${id}]`);
}

export class Study {
  constructor(root, { study, openTrial, onChange }) {
    this.spec = study;
    this.openTrial = openTrial;
    this.onChange = onChange;
    this.session = null;
    this.el = {
      dialog: $(root, "study-dialog"), participant: $(root, "study-participant"), begin: $(root, "study-begin"),
      banner: $(root, "study-banner"), bannerText: $(root, "study-banner-text"), quit: $(root, "study-quit"),
      form: $(root, "questionnaire"), fields: $(root, "questionnaire-fields"), submit: $(root, "questionnaire-submit"),
      done: $(root, "questionnaire-done"), error: $(root, "study-error"),
    };
    this._buildQuestionnaire();
    $(root, "study-start").addEventListener("click", () => this.el.dialog.showModal());
    $(root, "study-cancel").addEventListener("click", () => this.el.dialog.close());
    this.el.begin.addEventListener("click", (ev) => {
      ev.preventDefault();
      this.begin(this.el.participant.value.trim());
    });
    this.el.quit.addEventListener("click", () => this._end());
    this.el.submit.addEventListener("click", (ev) => {
      ev.preventDefault();
      this.submit();
    });
    this.el.fields.addEventListener("input", (ev) => {
      if (ev.target.type === "range") this._mark(ev.target, true);
      localStorage.setItem(DRAFT_KEY, JSON.stringify(this._answers()));
    });
  }

  get active() {
    return this.session !== null && this.session.next_trial !== null;
  }

  get trialScenario() {
    return this.active ? this.session.trials[this.session.next_trial] : null;
  }

  _buildQuestionnaire() {
    const { questions, free_text: free, scale } = this.spec;
    const sliders = Object.entries(questions).map(([k, q]) => `
      <label class="question"><span>${k.toUpperCase()}) ${escapeHtml(q)}</span>
        <span class="slider"><span class="end">${scale.min}</span><input type="range" name="${k}" min="${scale.min}" max="${scale.max}" step="1" value="${scale.neutral}" data-testid="${k}" data-answered="false" aria-valuetext="not answered"><output data-testid="${k}-value">not answered</output><span class="end">${scale.max}</span></span>
      </label>`);
    const texts = Object.entries(free).map(([k, q]) => `
      <label class="question"><span>${escapeHtml(q)}</span><textarea name="${k}" rows="2" maxlength="5000" data-testid="free-${k}"></textarea></label>`);
    this.el.fields.innerHTML = [...sliders, ...texts].join("");
  }

  /** A rating counts as answered once moved; until then it is sent as null ("not answered"). */
  _mark(input, answered) {
    input.dataset.answered = String(answered);
    input.nextElementSibling.textContent = answered ? input.value : "not answered";
    input.setAttribute("aria-valuetext", answered ? input.value : "not answered");
  }

  _answers() {
    const out = {};
    for (const input of this.el.fields.querySelectorAll("input, textarea")) {
      out[input.name] = input.type === "range" ? (input.dataset.answered === "true" ? Number(input.value) : null) : input.value;
    }
    return out;
  }

  _restoreDraft() {
    const draft = JSON.parse(localStorage.getItem(DRAFT_KEY) || "{}");
    for (const input of this.el.fields.querySelectorAll("input, textarea")) {
      if (draft[input.name] === undefined || draft[input.name] === null) continue;
      input.value = draft[input.name];
      if (input.type === "range") this._mark(input, true);
    }
  }

  /** Resume a session left by a reload (if any). */
  async resume() {
    const id = localStorage.getItem(SESSION_KEY);
    if (!id) return false;
    try {
      this.session = await api.session(id);
    } catch {
      localStorage.removeItem(SESSION_KEY);
      return false;
    }
    await this._advance();
    return true;
  }

  async begin(participant) {
    if (!participant) {
      this.el.error.textContent = "Enter a participant id.";
      return;
    }
    try {
      this.session = await api.startSession(participant, this.spec.trials);
    } catch (err) {
      this.el.error.textContent = err.message;
      return;
    }
    localStorage.setItem(SESSION_KEY, this.session.session_id);
    localStorage.removeItem(DRAFT_KEY);
    this.el.dialog.close();
    await this._advance();
  }

  /** Record the current trial's decision and move on. */
  async record(decision, decisionTime, atTime, comment = null) {
    this.session = await api.addTrial(this.session.session_id, {
      scenario_id: this.trialScenario, decision, decision_time_s: decisionTime, at_time_s: atTime, comment,
    });
    await this._advance();
  }

  async _advance() {
    const s = this.session;
    if (s.complete) {
      this._end();
      return;
    }
    this.el.banner.hidden = false;
    if (s.next_trial !== null) {
      this.el.bannerText.textContent = `Study · ${s.participant} · trial ${s.next_trial + 1} of ${s.trials.length}: watch the scenario, then accept or decline the proposed maneuver.`;
      await this.openTrial(s.trials[s.next_trial]);
    } else {
      this.el.bannerText.textContent = `Study · ${s.participant} · questionnaire`;
      this._restoreDraft();
      this.el.done.hidden = true;
      this.el.submit.hidden = false;
      if (!this.el.form.open) this.el.form.showModal();
    }
    this.onChange();
  }

  async submit() {
    try {
      this.session = await api.questionnaire(this.session.session_id, this._answers());
    } catch (err) {
      this.el.done.hidden = false;
      this.el.done.textContent = err.message;
      return;
    }
    localStorage.removeItem(DRAFT_KEY);
    this.el.submit.hidden = true;
    this.el.done.hidden = false;
    this.el.done.innerHTML = `Thank you. Your answers are stored. <button type="button" data-testid="questionnaire-close">Close</button>`;
    $(this.el.done, "questionnaire-close").addEventListener("click", () => this.el.form.close());
    this._end();
  }

  _end() {
    localStorage.removeItem(SESSION_KEY);
    this.session = null;
    this.el.banner.hidden = true;
    this.onChange();
  }
}
