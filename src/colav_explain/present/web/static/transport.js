// The transport bar and the keyboard shortcuts, both acting on the one playback clock.

import { RATES } from "./clock.js";
import { clockTime } from "./format.js";

export const SHORTCUTS = [
  ["Space", "play / pause"],
  ["← / →", "step one planner period (5 s)"],
  ["Shift + ← / →", "step one time step"],
  ["[ / ]  or  PgUp / PgDn", "previous / next decision point"],
  ["Home / End", "rewind / go to the end"],
  ["+ / -", "faster / slower"],
  ["E", "show / hide explanations"],
  ["V", "true / relative vectors"],
  ["T", "past track"],
  ["G", "guard ring"],
  ["P", "next palette"],
  ["F", "fit the map"],
  ["H", "north-up / head-up"],
  ["U", "NM and cables / metres"],
  ["?", "this help"],
];

function $(root, id) {
  return root.querySelector(`[data-testid=${id}]`);
}

/** True for the elements where keys type text (the shortcuts are ignored there). */
export function isTextInput(el) {
  if (!el?.matches) return false;
  return el.isContentEditable || el.matches("textarea, input:not([type]), input[type=text], input[type=number], input[type=search]");
}

export class Transport {
  constructor(root, clock, { run, actions }) {
    this.clock = clock;
    this.run = run;
    this.actions = actions;
    this.el = {
      play: $(root, "play"), scrub: $(root, "scrub"), time: $(root, "time"), speed: $(root, "speed"),
    };
    this.el.speed.innerHTML = RATES.map((r) => `<option value="${r}">${r}×</option>`).join("");
    this.el.speed.value = "1";
    const period = () => this.run()?.period ?? 5;
    const dt = () => this.run()?.dt ?? 0.5;
    const on = (id, fn) => $(root, id).addEventListener("click", fn);
    on("rewind", () => this.rewind());
    on("step-back", () => clock.step(-period()));
    on("play", () => clock.toggle());
    on("step-forward", () => clock.step(period()));
    on("prev-decision", () => this.jumpDecision(-1));
    on("next-decision", () => this.jumpDecision(1));
    this.el.scrub.addEventListener("input", () => {
      const t = Number(this.el.scrub.value);
      clock.pause();
      clock.seek(t);
    });
    this.el.scrub.addEventListener("change", () => this.el.scrub.blur());
    this.el.speed.addEventListener("change", () => {
      clock.setRate(Number(this.el.speed.value));
      this.el.speed.blur();
    });
    root.addEventListener("click", (ev) => ev.target.closest("button")?.blur()); // buttons never keep focus
    this.keys = {
      " ": () => clock.toggle(),
      ArrowLeft: (ev) => clock.step(-(ev.shiftKey ? dt() : period())),
      ArrowRight: (ev) => clock.step(ev.shiftKey ? dt() : period()),
      Home: () => this.rewind(),
      End: () => clock.step(Infinity),
      "[": () => this.jumpDecision(-1),
      PageUp: () => this.jumpDecision(-1),
      "]": () => this.jumpDecision(1),
      PageDown: () => this.jumpDecision(1),
      "+": () => clock.faster(1),
      "=": () => clock.faster(1),
      "-": () => clock.faster(-1),
      e: actions.toggleExplanations,
      v: actions.toggleVectorMode,
      t: actions.togglePastTrack,
      g: actions.toggleGuardRing,
      p: actions.nextPalette,
      f: actions.fit,
      h: actions.toggleOrientation,
      u: actions.toggleUnit,
      "?": actions.help,
    };
    window.addEventListener("keydown", (ev) => this._key(ev), { capture: true });
  }

  /** Transport keys act wherever focus is, except while typing in a text field (or Space on a checkbox). */
  _key(ev) {
    const t = ev.target;
    if (ev.ctrlKey || ev.metaKey || ev.altKey || t.closest?.("dialog")) return;
    if (isTextInput(t)) return;
    if (ev.key === " " && t.matches?.("input[type=checkbox]")) return;
    const fn = this.keys[ev.key.length === 1 ? ev.key.toLowerCase() : ev.key];
    if (!fn) return;
    ev.preventDefault();
    ev.stopPropagation();
    fn(ev);
  }

  rewind() {
    this.clock.pause();
    this.clock.seek(0);
  }

  jumpDecision(direction) {
    const run = this.run();
    if (!run) return;
    const t = direction > 0 ? run.nextDecision(this.clock.time) : run.previousDecision(this.clock.time);
    if (t !== undefined) this.clock.step(t - this.clock.time);
  }

  /** Reflect the clock in the bar (every frame). */
  update(clock) {
    this.el.play.textContent = clock.playing ? "❚❚ Pause" : "▶ Play";
    this.el.play.setAttribute("aria-pressed", String(clock.playing));
    this.el.scrub.max = String(clock.duration);
    if (document.activeElement !== this.el.scrub || clock.playing) this.el.scrub.value = String(clock.time);
    this.el.time.textContent = `t = ${clock.time.toFixed(1)} s (${clockTime(clock.time)}) / ${clock.duration} s`;
    this.el.speed.value = String(clock.rate);
  }
}
