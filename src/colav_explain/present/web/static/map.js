// The map view: an SVG chart in the local NED frame (north up, east right, metres), no tiles.
// Static layers (route, trajectories, predictions, CPA points) are rebuilt only when the view or the
// displayed plan changes; ships, vectors, past tracks and the guard ring follow the clock.

import { distance } from "./format.js";

const SVGNS = "http://www.w3.org/2000/svg";
const MIN_LENGTH_PX = 18;
const MIN_WIDTH_PX = 7;
const LINE_ORDER = ["candidate", "nominal", "requested", "alternative", "fact"];
const TARGET_CLASSES = 5;
const CPA_LABEL = { fact: [7, -6, "start"], alternative: [-7, -6, "end"], nominal: [7, 15, "start"], requested: [-7, 15, "end"] };

export function svgEl(tag, attrs = {}, parent = null, text = null) {
  const node = document.createElementNS(SVGNS, tag);
  for (const [k, v] of Object.entries(attrs)) if (v !== undefined && v !== null) node.setAttribute(k, v);
  if (text !== null) node.textContent = text;
  if (parent) parent.appendChild(node);
  return node;
}

export function targetClass(index) {
  return `tgt-${index % TARGET_CLASSES}`;
}

/** The longest round length (1, 2 or 5 times a power of ten, in NM from a mile up) not above maxM. */
function niceLength(maxM) {
  const unit = maxM >= 1852 ? 1852 : 1;
  const p = 10 ** Math.floor(Math.log10(maxM / unit));
  return unit * ([5, 2, 1].map((k) => k * p).find((v) => v <= maxM / unit) || p);
}

export class MapView {
  constructor(svg, { scaleBar, scaleLabel, onCandidate, onTarget, onViewChange }) {
    this.svg = svg;
    this.scaleBar = scaleBar;
    this.scaleLabel = scaleLabel;
    this.onCandidate = onCandidate;
    this.onTarget = onTarget;
    this.onViewChange = onViewChange;
    this.scale = 0.25;
    this.center = { n: 0, e: 0 };
    this.layers = {};
    for (const name of ["route", "candidates", "predictions", "trajectories", "cpa", "ghosts", "track", "guard", "vectors", "ships"]) {
      this.layers[name] = svgEl("g", { class: `layer-${name}`, "data-layer": name }, svg);
    }
    this._staticKey = null;
    this._drag = null;
    this._dragged = false;
    this._fitted = null;
    this._installPanZoom();
    new ResizeObserver(() => (this._fitted ? this.fit(this._fitted) : this._viewChanged())).observe(svg);
  }

  get size() {
    const r = this.svg.getBoundingClientRect();
    return { w: r.width || 800, h: r.height || 600 };
  }

  project(n, e) {
    const { w, h } = this.size;
    return [w / 2 + (e - this.center.e) * this.scale, h / 2 - (n - this.center.n) * this.scale];
  }

  /** Show the bounds whole; the view keeps fitting them on resize until the user pans or zooms. */
  fit(b, marginPx = 40) {
    this._fitted = b;
    const { w, h } = this.size;
    const spanN = Math.max(b.maxN - b.minN, 50);
    const spanE = Math.max(b.maxE - b.minE, 50);
    this.scale = Math.min((w - 2 * marginPx) / spanE, (h - 2 * marginPx) / spanN);
    this.center = { n: (b.minN + b.maxN) / 2, e: (b.minE + b.maxE) / 2 };
    this._viewChanged();
  }

  zoomBy(factor, atX = null, atY = null) {
    this._fitted = null;
    const { w, h } = this.size;
    const x = atX ?? w / 2;
    const y = atY ?? h / 2;
    const before = { e: this.center.e + (x - w / 2) / this.scale, n: this.center.n - (y - h / 2) / this.scale };
    this.scale = Math.min(Math.max(this.scale * factor, 0.005), 200);
    this.center = { e: before.e - (x - w / 2) / this.scale, n: before.n + (y - h / 2) / this.scale };
    this._viewChanged();
  }

  _viewChanged() {
    this._staticKey = null;
    this._updateScaleBar();
    this.onViewChange();
  }

  _updateScaleBar() {
    const metres = niceLength(120 / this.scale);
    this.scaleBar.style.width = `${metres * this.scale}px`;
    this.scaleLabel.textContent = distance(metres);
  }

  _installPanZoom() {
    this.svg.addEventListener("pointerdown", (ev) => {
      this._drag = { x: ev.clientX, y: ev.clientY, center: { ...this.center }, id: ev.pointerId, active: false };
      this._dragged = false;
    });
    this.svg.addEventListener("pointermove", (ev) => {
      const d = this._drag;
      if (!d) return;
      const dx = ev.clientX - d.x;
      const dy = ev.clientY - d.y;
      if (!d.active && Math.hypot(dx, dy) > 4) {
        d.active = true;
        this._dragged = true;
        this.svg.setPointerCapture(d.id);
        this.svg.classList.add("dragging");
      }
      if (d.active) {
        this._fitted = null;
        this.center = { e: d.center.e - dx / this.scale, n: d.center.n + dy / this.scale };
        this._viewChanged();
      }
    });
    const end = () => {
      this._drag = null;
      this.svg.classList.remove("dragging");
    };
    this.svg.addEventListener("pointerup", end);
    this.svg.addEventListener("pointercancel", end);
    this.svg.addEventListener("wheel", (ev) => {
      ev.preventDefault();
      const r = this.svg.getBoundingClientRect();
      this.zoomBy(Math.exp(-ev.deltaY * 0.0015), ev.clientX - r.left, ev.clientY - r.top);
    }, { passive: false });
  }

  _points(track) {
    return track.north_m.map((n, i) => this.project(n, track.east_m[i]).map((v) => v.toFixed(1)).join(",")).join(" ");
  }

  _dots(track, cls, parent, r) {
    const g = svgEl("g", { class: cls }, parent);
    track.north_m.forEach((n, i) => {
      const [x, y] = this.project(n, track.east_m[i]);
      svgEl("circle", { cx: x.toFixed(1), cy: y.toFixed(1), r }, g);
    });
    return g;
  }

  /** A ship-shaped polygon at true size, or at the minimum symbol size when that is smaller. */
  _hull(ship) {
    const trueLength = ship.length * this.scale;
    const atTrueSize = trueLength >= MIN_LENGTH_PX;
    const lengthPx = atTrueSize ? trueLength : MIN_LENGTH_PX;
    const widthPx = atTrueSize ? ship.width * this.scale : Math.max((MIN_LENGTH_PX * ship.width) / ship.length, MIN_WIDTH_PX);
    const [x0, y0] = this.project(ship.north, ship.east);
    const c = (ship.course * Math.PI) / 180;
    const shape = [[0.5, 0], [0.2, 0.5], [-0.5, 0.5], [-0.5, -0.5], [0.2, -0.5]];
    return shape
      .map(([f, s]) => {
        const fwd = f * lengthPx;
        const stb = s * widthPx;
        return `${(x0 + fwd * Math.sin(c) + stb * Math.cos(c)).toFixed(1)},${(y0 - fwd * Math.cos(c) + stb * Math.sin(c)).toFixed(1)}`;
      })
      .join(" ");
  }

  /**
   * Redraw for one clock frame; `frame` = {run, time, display, options, dangerous, acked, selected, hidden}
   * (`hidden`: target ids whose prediction, vector and past track are not drawn; the symbol is dimmed).
   */
  draw(frame) {
    frame.hidden = frame.hidden || new Set();
    const key = `${frame.run.id}|${frame.display.index}|${frame.display.lines.map((l) => `${l.role}:${l.index}`).join(",")}|${frame.options.candidates}|${[...frame.hidden].sort().join(",")}`;
    if (key !== this._staticKey) {
      this._drawStatic(frame);
      this._staticKey = key;
    }
    this._drawDynamic(frame);
  }

  _drawStatic({ run, display, options, hidden }) {
    for (const name of ["route", "candidates", "predictions", "trajectories", "cpa", "ghosts"]) this.layers[name].replaceChildren();
    const route = run.doc.own_ship.route.waypoints_m;
    svgEl("polyline", { class: "route", points: route.map(([n, e]) => this.project(n, e).join(",")).join(" ") }, this.layers.route);
    route.forEach(([n, e]) => {
      const [x, y] = this.project(n, e);
      svgEl("circle", { class: "waypoint", cx: x, cy: y, r: 4 }, this.layers.route);
    });
    const plan = display.plan;
    if (options.candidates) this._drawCandidates(plan, display);
    plan.targets_prediction.forEach((p) => {
      if (hidden.has(p.id)) return;
      const i = run.targets.findIndex((s) => s.id === p.id);
      this._dots(p, `prediction ${targetClass(i)}`, this.layers.predictions, 1.8).setAttribute("data-testid", `prediction-${p.id}`);
    });
    const lines = [...display.lines].sort((a, b) => LINE_ORDER.indexOf(a.role) - LINE_ORDER.indexOf(b.role));
    for (const line of lines) {
      const g = svgEl("g", { class: `trajectory line-${line.role}`, "data-testid": `trajectory-${line.role}` }, this.layers.trajectories);
      svgEl("polyline", { points: this._points(line.trajectory) }, g);
      this._dots(line.trajectory, "dots", g, line.role === "fact" ? 2.6 : 2.2);
    }
    for (const c of display.cpas) {
      const [ox, oy] = this.project(...c.own);
      const [tx, ty] = this.project(...c.target);
      const g = svgEl("g", { class: `cpa line-${c.role}`, "data-testid": `cpa-${c.role}-${c.targetId}` }, this.layers.cpa);
      svgEl("line", { x1: ox, y1: oy, x2: tx, y2: ty, class: "cpa-link" }, g);
      svgEl("rect", { x: ox - 4, y: oy - 4, width: 8, height: 8, class: "cpa-mark" }, g);
      svgEl("rect", { x: tx - 3, y: ty - 3, width: 6, height: 6, class: "cpa-mark target" }, g);
      const [dx, dy, anchor] = CPA_LABEL[c.role] || CPA_LABEL.fact;
      svgEl("text", { x: ox + dx, y: oy + dy, "text-anchor": anchor, class: "cpa-label" }, g, `CPA ${distance(c.cpa)}`);
    }
    this._drawGhosts(run, display, hidden);
  }

  _drawCandidates(plan, display) {
    const shown = new Set(display.lines.map((l) => l.index));
    for (const c of plan.candidates) {
      if (shown.has(c.index)) continue;
      const g = svgEl("g", { class: "candidate" }, this.layers.candidates);
      const points = this._points(c.trajectory);
      svgEl("polyline", { points, class: "candidate-line" }, g);
      const hit = svgEl("polyline", { points, class: "candidate-hit", "data-testid": `candidate-${c.index}`, "data-course-offset": c.course_offset_deg, "data-speed-factor": c.speed_factor }, g);
      svgEl("title", {}, hit, `candidate ${c.course_offset_deg > 0 ? "+" : ""}${c.course_offset_deg}°, speed ×${c.speed_factor}: click to compare`);
      hit.addEventListener("click", () => {
        if (!this._dragged) this.onCandidate(c);
      });
    }
  }

  _drawGhosts(run, display, hidden) {
    const first = display.lines[0].trajectory;
    const [x, y] = this.project(first.north_m[0], first.east_m[0]);
    svgEl("circle", { class: "ghost own", cx: x, cy: y, r: 6 }, this.layers.ghosts);
    svgEl("text", { class: "ghost-label", x: x + 9, y: y + 4 }, this.layers.ghosts, `decision point t = ${display.time} s`);
    display.plan.targets_prediction.forEach((p) => {
      if (hidden.has(p.id)) return;
      const i = run.targets.findIndex((s) => s.id === p.id);
      const [tx, ty] = this.project(p.north_m[0], p.east_m[0]);
      svgEl("circle", { class: `ghost ${targetClass(i)}`, cx: tx, cy: ty, r: 5 }, this.layers.ghosts);
    });
  }

  _vector(ship, vn, ve, minutes, cls) {
    const [x0, y0] = this.project(ship.north, ship.east);
    const [x1, y1] = this.project(ship.north + vn * minutes * 60, ship.east + ve * minutes * 60);
    svgEl("line", { x1: x0, y1: y0, x2: x1, y2: y1, class: `vector ${cls}` }, this.layers.vectors);
    svgEl("circle", { cx: x1, cy: y1, r: 1.8, class: `vector-end ${cls}` }, this.layers.vectors);
  }

  _drawDynamic({ run, time, options, dangerous, acked, selected, hidden }) {
    for (const name of ["track", "guard", "vectors", "ships"]) this.layers[name].replaceChildren();
    const own = run.own(time);
    const ownV = [own.speed * Math.cos((own.course * Math.PI) / 180), own.speed * Math.sin((own.course * Math.PI) / 180)];
    const ships = run.targets.map((_, i) => run.target(i, time));
    const layered = ships.filter((s) => !hidden.has(s.id));
    if (options.pastTrack) {
      this._dots(this._asTrack(run.pastTrack(null, time, 10, 12)), "past own", this.layers.track, 1.6);
      layered.forEach((s) => this._dots(this._asTrack(run.pastTrack(s.index, time, 10, 12)), `past ${targetClass(s.index)}`, this.layers.track, 1.6));
    }
    if (options.guardRing) {
      const [x, y] = this.project(own.north, own.east);
      svgEl("circle", { cx: x, cy: y, r: options.guardRadius * this.scale, class: "guard-ring", "data-testid": "guard-ring" }, this.layers.guard);
    }
    if (options.vectorMode === "true") this._vector(own, ...ownV, options.vectorMinutes, "own");
    for (const s of layered) {
      const v = [s.speed * Math.cos((s.course * Math.PI) / 180), s.speed * Math.sin((s.course * Math.PI) / 180)];
      const rel = options.vectorMode === "relative";
      this._vector(s, rel ? v[0] - ownV[0] : v[0], rel ? v[1] - ownV[1] : v[1], options.vectorMinutes, `${targetClass(s.index)} ${options.vectorMode}`);
    }
    svgEl("polygon", { points: this._hull(own), class: "ship own", "data-testid": "ship-own" }, this.layers.ships);
    for (const s of ships) {
      const danger = dangerous.has(s.id);
      const cls = `ship ${targetClass(s.index)}${danger ? " danger" : ""}${danger && !acked.has(s.id) ? " flash" : ""}${hidden.has(s.id) ? " dimmed" : ""}${selected === s.id ? " selected" : ""}`;
      const hull = svgEl("polygon", { points: this._hull(s), class: cls, "data-testid": `ship-${s.id}` }, this.layers.ships);
      hull.addEventListener("pointerdown", () => this.onTarget(s.id)); // the hull is redrawn every frame: no click
      const [x, y] = this.project(s.north, s.east);
      svgEl("text", { x: x + 11, y: y - 9, class: `ship-label ${targetClass(s.index)}${hidden.has(s.id) ? " dimmed" : ""}` }, this.layers.ships, s.id);
      if (selected === s.id) this._selectionMarks(x, y, s.id, Math.max(14, 0.6 * Math.max(s.length * this.scale, MIN_LENGTH_PX)));
    }
  }

  _asTrack(points) {
    return { north_m: points.map((p) => p[0]), east_m: points.map((p) => p[1]) };
  }

  /** IMO "selected target": square corner marks around the symbol. */
  _selectionMarks(x, y, id, r) {
    const k = 5;
    const d = [[-1, -1], [1, -1], [1, 1], [-1, 1]]
      .map(([sx, sy]) => `M${x + sx * r},${y + sy * r + -sy * k} L${x + sx * r},${y + sy * r} L${x + sx * r + -sx * k},${y + sy * r}`)
      .join(" ");
    svgEl("path", { d, class: "selected-marks", "data-testid": `selected-marks-${id}` }, this.layers.ships);
  }
}
