// The precomputed run document, fetched once: positions interpolated between samples (never
// extrapolated), discrete facts (plans, situations) taken from the plan in force.

const EPS = 1e-9;

function lerp(a, b, f) {
  return a + (b - a) * f;
}

function lerpAngle(a, b, f) {
  const d = ((((b - a) % 360) + 540) % 360) - 180;
  return (a + d * f + 360) % 360;
}

/** Linear interpolation of a polyline {north_m, east_m} sampled at `times` (seconds), at time `t`. */
export function pointAt(track, times, t) {
  const n = times.length;
  if (t <= times[0]) return [track.north_m[0], track.east_m[0]];
  if (t >= times[n - 1]) return [track.north_m[n - 1], track.east_m[n - 1]];
  let i = Math.floor((t - times[0]) / (times[1] - times[0]));
  i = Math.min(Math.max(i, 0), n - 2);
  const f = (t - times[i]) / (times[i + 1] - times[i]);
  return [lerp(track.north_m[i], track.north_m[i + 1], f), lerp(track.east_m[i], track.east_m[i + 1], f)];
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
    this.decisionTimes = this.plans
      .filter((p, i) => p.chosen_index !== p.nominal_index && (i === 0 || this.plans[i - 1].chosen_index === this.plans[i - 1].nominal_index))
      .map((p) => p.time_s);
  }

  planIndexAt(t) {
    let lo = 0;
    let hi = this.plans.length - 1;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (this.plans[mid].time_s <= t + EPS) lo = mid;
      else hi = mid - 1;
    }
    return lo;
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
   * the plan's proposed and nominal candidates), target predictions and CPA points.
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
    const relevant = new Set(plan.situations.filter((s) => s.assessed).map((s) => s.target_id));
    const cpas = [];
    for (const line of lines) {
      for (const m of line.measures.targets) {
        const pred = plan.targets_prediction.find((p) => p.id === m.id);
        if (!pred || !relevant.has(m.id) || !(m.tcpa_s > 0) || m.tcpa_s > times[times.length - 1]) continue;
        cpas.push({ role: line.role, targetId: m.id, cpa: m.cpa_m, own: pointAt(line.trajectory, times, m.tcpa_s), target: pointAt(pred, times, m.tcpa_s) });
      }
    }
    return { index: planIndex, plan, time: plan.time_s, lines, cpas };
  }
}
