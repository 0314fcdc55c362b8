// The precomputed run document, fetched once: positions interpolated between samples (never
// extrapolated), discrete facts (plans, situations) taken from the plan in force. The exported
// functions are pure (unit-tested in the browser test run).

const EPS = 1e-9;
/** A decision point stays the one to decide for this long after its time (s), shown as "now". */
export const NOW_GRACE_S = 0.25;

export function lerp(a, b, f) {
  return a + (b - a) * f;
}

/** Interpolate between two headings (degrees) the short way round; result in [0, 360). */
export function lerpAngle(a, b, f) {
  const d = ((((b - a) % 360) + 540) % 360) - 180;
  return (((a + d * f) % 360) + 360) % 360;
}

/** Linear interpolation of a polyline {north_m, east_m} sampled at `times` (seconds), at time `t`; beyond the
 * last sample, straight on along the last segment (the planner's tail: a CPA may lie past the horizon). */
export function pointAt(track, times, t) {
  const n = times.length;
  if (t <= times[0] || n < 2) return [track.north_m[0], track.east_m[0]];
  let i = Math.floor((t - times[0]) / (times[1] - times[0]));
  i = Math.min(Math.max(i, 0), n - 2);
  const f = (t - times[i]) / (times[i + 1] - times[i]);
  return [lerp(track.north_m[i], track.north_m[i + 1], f), lerp(track.east_m[i], track.east_m[i + 1], f)];
}

/** Index of the plan in force at `t` (the last plan with time_s <= t; the first before it). */
export function planIndexAt(plans, t) {
  let lo = 0;
  let hi = plans.length - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (plans[mid].time_s <= t + EPS) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

function maneuverOf(plan) {
  const c = plan.candidates[plan.chosen_index];
  return plan.chosen_index === plan.nominal_index ? "nominal" : `${c.course_offset_deg}|${c.speed_factor}`;
}

/**
 * Decision points: the plans at which the CAS starts a maneuver or changes to another one (a new
 * course offset or speed factor), one per change; a plan that keeps the maneuver in force is none.
 */
export function decisionPoints(plans) {
  const out = [];
  plans.forEach((p, i) => {
    const m = maneuverOf(p);
    if (m !== "nominal" && (i === 0 || maneuverOf(plans[i - 1]) !== m)) out.push(p.time_s);
  });
  return out;
}

/** The decision point to decide at `t`: the first not more than NOW_GRACE_S behind (undefined: none). */
export function pendingDecision(times, t) {
  return times.find((d) => d >= t - NOW_GRACE_S);
}

/** A target the CAS must keep clear of: assessed under COLREG, or a hazard on some candidate's prediction. */
export function cpaRelevant(situation) {
  return Boolean(situation.assessed || situation.hazard_only);
}
export class RunModel {
  constructor(doc) {
    this.doc = doc;
    this.id = doc.scenario_id;
    this.title = doc.title;
    this.dt = doc.time_step_s;
    this.times = doc.times_s;
    this.duration = this.times[this.times.length - 1];
    this.period = doc.params.period_s;
    this.plans = doc.plans;
    this.targets = doc.targets;
    this.decisionTimes = decisionPoints(this.plans);
    const own = doc.own_ship;
    this.safety = new Map(this.targets.map((s) => [s.id, doc.params.d_safe_m + 0.5 * (own.length_m + s.length_m)]));
  }

  planIndexAt(t) {
    return planIndexAt(this.plans, t);
  }

  /** The CAS's safety distance d_safe + (L_own + L_i)/2 to a target (m). */
  safetyDistance(id) {
    return this.safety.get(id);
  }

  /** Own ship's navigation data at `t`: heading (°), COG (°) and SOG (m/s) from the track, ROT (°/min). */
  ownNav(t) {
    const o = this.doc.own_ship;
    const n = this.times.length;
    const i = Math.min(Math.max(Math.floor(t / this.dt + EPS), 0), n - 2);
    const here = this.own(t);
    const dn = o.north_m[i + 1] - o.north_m[i];
    const de = o.east_m[i + 1] - o.east_m[i];
    const moving = Math.hypot(dn, de) > 1e-6;
    const cog = moving ? ((Math.atan2(de, dn) * 180) / Math.PI + 360) % 360 : here.course;
    const turn = ((((o.course_deg[i + 1] - o.course_deg[i]) % 360) + 540) % 360) - 180;
    return { headingDeg: here.course, cogDeg: cog, sogMps: Math.hypot(dn, de) / this.dt, rotDegPerMin: (turn / this.dt) * 60 };
  }

  _state(ship, t, length, width) {
    const f = Math.min(Math.max(t / this.dt, 0), this.times.length - 1);
    const i = Math.min(Math.floor(f), this.times.length - 2);
    const g = f - i;
    return {
      north: lerp(ship.north_m[i], ship.north_m[i + 1], g),
      east: lerp(ship.east_m[i], ship.east_m[i + 1], g),
      course: lerpAngle(ship.course_deg[i], ship.course_deg[i + 1], g),
      speed: lerp(ship.speed_mps[i], ship.speed_mps[i + 1], g),
      length,
      width,
    };
  }

  own(t) {
    const o = this.doc.own_ship;
    return this._state(o, t, o.length_m, o.width_m);
  }

  target(i, t) {
    const s = this.targets[i];
    return { id: s.id, index: i, ...this._state(s, t, s.length_m, s.width_m) };
  }

  /** Equally time-spaced past positions of a ship series (own ship: `null`), newest last. */
  pastTrack(targetIndex, t, spacingS, count) {
    const ship = targetIndex === null ? this.doc.own_ship : this.targets[targetIndex];
    const out = [];
    const newest = Math.floor((t - EPS) / spacingS) * spacingS;
    for (let k = count - 1; k >= 0; k -= 1) {
      const tk = newest - k * spacingS;
      if (tk < 0) continue;
      const i = Math.round(tk / this.dt);
      out.push([ship.north_m[i], ship.east_m[i]]);
    }
    return out;
  }

  /** The decision point to decide at `t` (undefined when no maneuver change lies ahead). */
  pendingDecision(t) {
    return pendingDecision(this.decisionTimes, t);
  }

  nextDecision(t) {
    return this.decisionTimes.find((d) => d > t + EPS);
  }

  previousDecision(t) {
    return [...this.decisionTimes].reverse().find((d) => d < t - EPS);
  }

  /** Bounding box (north/east min/max) of every ship's whole track. */
  bounds() {
    const ns = [...this.doc.own_ship.north_m];
    const es = [...this.doc.own_ship.east_m];
    for (const s of this.targets) {
      ns.push(...s.north_m);
      es.push(...s.east_m);
    }
    return { minN: Math.min(...ns), maxN: Math.max(...ns), minE: Math.min(...es), maxE: Math.max(...es) };
  }

  /**
   * What the map and tables show for a plan: its trajectories (from an explanation when given, else
   * the plan's proposed and nominal candidates), target predictions and CPA points of every
   * CPA-relevant target (assessed or a hazard) on every line.
   */
  displayPlan(planIndex, explanation) {
    const plan = this.plans[planIndex];
    let lines;
    if (explanation) {
      lines = [explanation.fact, ...explanation.foils].map((e) => ({ ...e, index: e.candidate_index }));
    } else {
      lines = [{ role: "fact", ...plan.candidates[plan.chosen_index] }];
      if (plan.nominal_index !== plan.chosen_index) lines.push({ role: "nominal", ...plan.candidates[plan.nominal_index] });
    }
    const times = plan.prediction_time_s;
    const relevant = new Set(plan.situations.filter(cpaRelevant).map((s) => s.target_id));
    const cpas = [];
    for (const line of lines) {
      for (const m of line.measures.targets) {
        const pred = plan.targets_prediction.find((p) => p.id === m.id);
        if (!pred || !relevant.has(m.id) || !(m.tcpa_s >= 0)) continue;
        cpas.push({ role: line.role, targetId: m.id, cpa: m.cpa_m, own: pointAt(line.trajectory, times, m.tcpa_s), target: pointAt(pred, times, m.tcpa_s) });
      }
    }
    return { index: planIndex, plan, time: plan.time_s, lines, cpas };
  }
}

/** The maneuver in force at plan `index`: the plan it started at (its time is "since"). */
export function inForceSince(plans, index) {
  let i = index;
  const m = maneuverOf(plans[index]);
  while (i > 0 && maneuverOf(plans[i - 1]) === m) i -= 1;
  return plans[i];
}

/** Targets breaking both ARPA limits: CPA < cpaM and 0 <= TCPA < tcpaS (as perceived at the plan). */
export function dangerousTargets(situations, { cpaM, tcpaS }) {
  return new Set(situations.filter((s) => s.cpa_m < cpaM && s.tcpa_s >= 0 && s.tcpa_s < tcpaS).map((s) => s.target_id));
}
