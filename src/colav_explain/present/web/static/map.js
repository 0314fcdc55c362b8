// The map view: an SVG chart in the local NED frame (metres), north-up or head-up, no tiles.
// What is drawn is a registry of layers (LAYERS, bottom to top): a static layer is redrawn only when
// the frame's stamp (store version, plan, view) changes, a dynamic one every clock frame. A new layer
// is one entry. Labels are placed by a simple collision avoidance (LabelPlacer).

import { CABLE_M, NM_M, bearing, distance } from "./format.js";

const SVGNS = "http://www.w3.org/2000/svg";
const MIN_LENGTH_PX = 18;
const MIN_WIDTH_PX = 7;
const HEADING_LINE_PX = 70;
const LINE_ORDER = ["candidate", "nominal", "requested", "alternative", "fact"];
const TARGET_CLASSES = 5;
const CHAR_PX = 6.6;
const LABEL_OFFSETS = [[8, -6], [-8, -6], [8, 14], [-8, 14], [8, 30], [-8, 30], [8, -22], [-8, -22], [22, 4], [-22, 4]];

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

/** The longest round length (1, 2, 2.5 or 5 times a power of ten of NM, cables or metres) not above maxM. */
export function niceLength(maxM, unit = "nm") {
  const base = unit === "nm" ? (maxM >= NM_M ? NM_M : CABLE_M) : 1;
  const p = 10 ** Math.floor(Math.log10(maxM / base));
  return base * ([5, 2.5, 2, 1].map((k) => k * p).find((v) => v <= maxM / base) || p);
}

/** Greedy label placement: each label takes the first offset whose box overlaps no placed box. */
export class LabelPlacer {
  constructor() {
    this.boxes = [];
  }

  block(x, y, w, h) {
    this.boxes.push([x, y, x + w, y + h]);
  }

  _free(b) {
    return !this.boxes.some((o) => b[0] < o[2] && b[2] > o[0] && b[1] < o[3] && b[3] > o[1]);
  }

  /** Where to draw `text` near (x, y): {x, y, anchor}; its box is kept as an obstacle. */
  place(x, y, text, offsets = LABEL_OFFSETS) {
    const w = text.length * CHAR_PX;
    const h = 13;
    let pick = null;
    for (const [dx, dy] of offsets) {
      const left = dx >= 0 ? x + dx : x + dx - w;
      const box = [left, y + dy - h + 2, left + w, y + dy + 2];
      if (this._free(box)) {
        pick = { x: x + dx, y: y + dy, anchor: dx >= 0 ? "start" : "end", box };
        break;
      }
    }
    if (!pick) {
      const [dx, dy] = offsets[0];
      pick = { x: x + dx, y: y + dy, anchor: dx >= 0 ? "start" : "end", box: [x + dx, y + dy - h + 2, x + dx + w, y + dy + 2] };
    }
    this.boxes.push(pick.box);
    return pick;
  }
}

/** The layers, bottom to top. `dynamic`: redrawn every clock frame; else when the stamp changes. */
export const LAYERS = [
  { name: "rings", dynamic: true, draw: (v, f, g) => v._drawRings(f, g) },
  { name: "route", draw: (v, f, g) => v._drawRoute(f, g) },
  { name: "candidates", draw: (v, f, g) => v._drawCandidates(f, g) },
  { name: "predictions", draw: (v, f, g) => v._drawPredictions(f, g) },
  { name: "trajectories", draw: (v, f, g) => v._drawTrajectories(f, g) },
  { name: "cpa", draw: (v, f, g) => v._drawCpas(f, g) },
  { name: "ghosts", draw: (v, f, g) => v._drawGhosts(f, g) },
  { name: "track", dynamic: true, draw: (v, f, g) => v._drawTracks(f, g) },
  { name: "guard", dynamic: true, draw: (v, f, g) => v._drawGuard(f, g) },
  { name: "vrm-ebl", dynamic: true, draw: (v, f, g) => v._drawVrmEbl(f, g) },
  { name: "vectors", dynamic: true, draw: (v, f, g) => v._drawVectors(f, g) },
  { name: "ships", dynamic: true, draw: (v, f, g) => v._drawShips(f, g) },
];

export class MapView {
  constructor(svg, { scaleBar, scaleLabel, northArrow, onCandidate, onTarget, onViewChange }) {
    this.svg = svg;
    this.scaleBar = scaleBar;
    this.scaleLabel = scaleLabel;
    this.northArrow = northArrow;
    this.onCandidate = onCandidate;
    this.onTarget = onTarget;
    this.onViewChange = onViewChange;
    this.scale = 0.25;
    this.center = { n: 0, e: 0 };
    this.rotationDeg = 0;
    this.unit = "nm";
    this.viewVersion = 0;
    this.layers = Object.fromEntries(LAYERS.map((l) => [l.name, svgEl("g", { class: `layer-${l.name}`, "data-layer": l.name }, svg)]));
    this._stamp = null;
    this._staticBoxes = [];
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
    const dx = (e - this.center.e) * this.scale;
    const dy = (n - this.center.n) * this.scale;
    const th = (this.rotationDeg * Math.PI) / 180;
    return [w / 2 + dx * Math.cos(th) - dy * Math.sin(th), h / 2 - (dy * Math.cos(th) + dx * Math.sin(th))];
  }

  /** World offset (north, east, metres) of a screen offset (px). */
  _unproject(sx, sy) {
    const th = (this.rotationDeg * Math.PI) / 180;
    const up = -sy;
    return { e: (sx * Math.cos(th) + up * Math.sin(th)) / this.scale, n: (-sx * Math.sin(th) + up * Math.cos(th)) / this.scale };
  }

  /** Show the bounds whole; the view keeps fitting them on resize until the user pans or zooms. */
  fit(b, marginPx = 40) {
    this._fitted = b;
    const { w, h } = this.size;
    const spanN = Math.max(b.maxN - b.minN, 50);
    const spanE = Math.max(b.maxE - b.minE, 50);
    const upright = Math.abs(Math.sin((this.rotationDeg * Math.PI) / 180)) < 0.5;
    const [sn, se] = upright ? [spanN, spanE] : [spanE, spanN];
    this.scale = Math.min((w - 2 * marginPx) / se, (h - 2 * marginPx) / sn);
    this.center = { n: (b.minN + b.maxN) / 2, e: (b.minE + b.maxE) / 2 };
    this._viewChanged();
  }

  zoomBy(factor, atX = null, atY = null) {
    this._fitted = null;
    const { w, h } = this.size;
    const x = (atX ?? w / 2) - w / 2;
    const y = (atY ?? h / 2) - h / 2;
    const before = this._unproject(x, y);
    const at = { n: this.center.n + before.n, e: this.center.e + before.e };
    this.scale = Math.min(Math.max(this.scale * factor, 0.005), 200);
    const after = this._unproject(x, y);
    this.center = { n: at.n - after.n, e: at.e - after.e };
    this._viewChanged();
  }

  /** North-up (0) or head-up (the own ship's heading, degrees): the map turns by -rotation. */
  setRotation(deg) {
    const r = Math.round(deg);
    if (r === this.rotationDeg) return;
    this.rotationDeg = r;
    if (this.northArrow) this.northArrow.style.transform = `rotate(${-r}deg)`;
    this.viewVersion += 1;
  }

  setUnit(unit) {
    if (unit === this.unit) return;
    this.unit = unit;
    this.viewVersion += 1;
    this._updateScaleBar();
  }

  _viewChanged() {
    this.viewVersion += 1;
    this._updateScaleBar();
    this.onViewChange();
  }

  _updateScaleBar() {
    const metres = niceLength(120 / this.scale, this.unit);
    this.scaleBar.style.width = `${metres * this.scale}px`;
    this.scaleLabel.textContent = distance(metres, this.unit);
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
        const moved = this._unproject(dx, dy);
        this.center = { e: d.center.e - moved.e, n: d.center.n - moved.n };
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
    const c = ((ship.course - this.rotationDeg) * Math.PI) / 180;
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
   * Redraw for one clock frame; `frame` = {run, time, stamp, display, options, dangerous, acked,
   * selected, hidden, relevant, ownNav}. Static layers are redrawn when `stamp` or the view changes.
   */
  draw(frame) {
    frame.hidden = frame.hidden || new Set();
    if (frame.options.orientation === "head-up") this.setRotation(frame.ownNav.headingDeg);
    else this.setRotation(0);
    this.setUnit(frame.options.unit);
    const stamp = `${frame.stamp}|${this.viewVersion}`;
    if (stamp !== this._stamp) {
      this._stamp = stamp;
      frame.labels = new LabelPlacer();
      for (const layer of LAYERS.filter((l) => !l.dynamic)) this._drawLayer(layer, frame);
      this._staticBoxes = frame.labels.boxes;
    }
    frame.labels = new LabelPlacer();
    frame.labels.boxes = [...this._staticBoxes];
    for (const layer of LAYERS.filter((l) => l.dynamic)) this._drawLayer(layer, frame);
  }

  _drawLayer(layer, frame) {
    const g = this.layers[layer.name];
    g.replaceChildren();
    layer.draw(this, frame, g);
  }

  _drawRoute({ run }, g) {
    const route = run.doc.own_ship.route.waypoints_m;
    svgEl("polyline", { class: "route", points: route.map(([n, e]) => this.project(n, e).join(",")).join(" ") }, g);
    route.forEach(([n, e]) => {
      const [x, y] = this.project(n, e);
      svgEl("circle", { class: "waypoint", cx: x, cy: y, r: 4 }, g);
    });
  }

  _drawCandidates({ display, options }, g) {
    if (!options.candidates) return;
    const shown = new Set(display.lines.map((l) => l.index));
    for (const c of display.plan.candidates) {
      if (shown.has(c.index)) continue;
      const cg = svgEl("g", { class: `candidate${c.speed_factor < 1 ? " reduced" : ""}` }, g);
      const points = this._points(c.trajectory);
      svgEl("polyline", { points, class: "candidate-line" }, cg);
      const hit = svgEl("polyline", { points, class: "candidate-hit", "data-testid": `candidate-${c.index}`, "data-course-offset": c.course_offset_deg, "data-speed-factor": c.speed_factor }, cg);
      svgEl("title", {}, hit, `candidate ${c.course_offset_deg > 0 ? "+" : ""}${c.course_offset_deg}° from the autopilot, speed ×${c.speed_factor}: click to compare`);
      hit.addEventListener("click", () => {
        if (!this._dragged) this.onCandidate(c);
      });
    }
  }

  _drawPredictions({ run, display, hidden }, g) {
    display.plan.targets_prediction.forEach((p) => {
      if (hidden.has(p.id)) return;
      const i = run.targets.findIndex((s) => s.id === p.id);
      this._dots(p, `prediction ${targetClass(i)}`, g, 1.8).setAttribute("data-testid", `prediction-${p.id}`);
    });
  }

  _drawTrajectories({ display }, g) {
    const lines = [...display.lines].sort((a, b) => LINE_ORDER.indexOf(a.role) - LINE_ORDER.indexOf(b.role));
    for (const line of lines) {
      const lg = svgEl("g", { class: `trajectory line-${line.role}`, "data-testid": `trajectory-${line.role}` }, g);
      svgEl("polyline", { points: this._points(line.trajectory) }, lg);
      this._dots(line.trajectory, "dots", lg, line.role === "fact" ? 2.6 : 2.2);
    }
  }

  _drawCpas({ display, labels, options }, g) {
    const marks = display.cpas.map((c) => ({ c, own: this.project(...c.own), tgt: this.project(...c.target) }));
    for (const { own: [x, y] } of marks) labels.block(x - 5, y - 5, 10, 10);
    const order = ["fact", "alternative", "requested", "nominal"];
    marks.sort((a, b) => order.indexOf(a.c.role) - order.indexOf(b.c.role));
    for (const { c, own: [ox, oy], tgt: [tx, ty] } of marks) {
      const cg = svgEl("g", { class: `cpa line-${c.role}`, "data-testid": `cpa-${c.role}-${c.targetId}` }, g);
      svgEl("line", { x1: ox, y1: oy, x2: tx, y2: ty, class: "cpa-link" }, cg);
      svgEl("rect", { x: ox - 4, y: oy - 4, width: 8, height: 8, class: "cpa-mark" }, cg);
      svgEl("rect", { x: tx - 3, y: ty - 3, width: 6, height: 6, class: "cpa-mark target" }, cg);
      const label = `${c.targetId} ${distance(c.cpa, options.unit)}`;
      const at = labels.place(ox, oy, label);
      svgEl("text", { x: at.x.toFixed(1), y: at.y.toFixed(1), "text-anchor": at.anchor, class: "cpa-label" }, cg, label);
    }
  }

  _drawGhosts({ run, display, hidden, labels }, g) {
    const first = display.lines[0].trajectory;
    const [x, y] = this.project(first.north_m[0], first.east_m[0]);
    svgEl("circle", { class: "ghost own", cx: x, cy: y, r: 6, "data-testid": "decision-ghost" }, g);
    const text = `decision point t = ${display.time} s`;
    const at = labels.place(x, y, text, [[10, 4], [-10, 4], [10, 20], [-10, 20], [10, -12], [-10, -12]]);
    svgEl("text", { class: "ghost-label", x: at.x, y: at.y, "text-anchor": at.anchor }, g, text);
    display.plan.targets_prediction.forEach((p) => {
      if (hidden.has(p.id)) return;
      const i = run.targets.findIndex((s) => s.id === p.id);
      const [tx, ty] = this.project(p.north_m[0], p.east_m[0]);
      svgEl("circle", { class: `ghost ${targetClass(i)}`, cx: tx, cy: ty, r: 5 }, g);
    });
  }

  _drawRings({ run, time, options }, g) {
    if (!options.rings) return;
    const own = run.own(time);
    const [x, y] = this.project(own.north, own.east);
    const { w, h } = this.size;
    const step = niceLength(Math.min(w, h) / 6 / this.scale, options.unit);
    for (let k = 1; k <= 4; k += 1) {
      svgEl("circle", { cx: x, cy: y, r: k * step * this.scale, class: "range-ring" }, g);
      svgEl("text", { x: x + 3, y: y + k * step * this.scale - 3, class: "ring-label" }, g, distance(k * step, options.unit)); // astern: clear of the tracks ahead
    }
    g.setAttribute("data-ring-m", String(step));
  }

  _drawTracks({ run, time, options, hidden }, g) {
    if (!options.pastTrack) return;
    this._dots(this._asTrack(run.pastTrack(null, time, 10, 12)), "past own", g, 1.6);
    run.targets.forEach((s, i) => {
      if (!hidden.has(s.id)) this._dots(this._asTrack(run.pastTrack(i, time, 10, 12)), `past ${targetClass(i)}`, g, 1.6);
    });
  }

  _drawGuard({ run, time, options }, g) {
    if (!options.guardRing) return;
    const own = run.own(time);
    const [x, y] = this.project(own.north, own.east);
    svgEl("circle", { cx: x, cy: y, r: options.guardRadius * this.scale, class: "guard-ring", "data-testid": "guard-ring" }, g);
  }

  _drawVrmEbl({ run, time, options }, g) {
    const own = run.own(time);
    const [x, y] = this.project(own.north, own.east);
    if (options.vrmM > 0) {
      svgEl("circle", { cx: x, cy: y, r: options.vrmM * this.scale, class: "vrm", "data-testid": "vrm" }, g);
      svgEl("text", { x: x + options.vrmM * this.scale * 0.71 + 4, y: y + options.vrmM * this.scale * 0.71 + 12, class: "vrm-label" }, g, `VRM ${distance(options.vrmM, options.unit)}`);
    }
    if (options.eblDeg !== null && Number.isFinite(options.eblDeg)) {
      const { w, h } = this.size;
      const far = (Math.hypot(w, h) / this.scale) * 1.2;
      const b = (options.eblDeg * Math.PI) / 180;
      const [x1, y1] = this.project(own.north + far * Math.cos(b), own.east + far * Math.sin(b));
      svgEl("line", { x1: x, y1: y, x2: x1, y2: y1, class: "ebl", "data-testid": "ebl" }, g);
      const r = 90;
      const [lx, ly] = this.project(own.north + (r / this.scale) * Math.cos(b), own.east + (r / this.scale) * Math.sin(b));
      svgEl("text", { x: lx + 5, y: ly - 5, class: "ebl-label" }, g, `EBL ${bearing(options.eblDeg)}`);
    }
  }

  _vector(g, ship, vn, ve, minutes, cls) {
    const [x0, y0] = this.project(ship.north, ship.east);
    const [x1, y1] = this.project(ship.north + vn * minutes * 60, ship.east + ve * minutes * 60);
    svgEl("line", { x1: x0, y1: y0, x2: x1, y2: y1, class: `vector ${cls}` }, g);
    svgEl("circle", { cx: x1, cy: y1, r: 1.8, class: `vector-end ${cls}` }, g);
  }

  _drawVectors({ run, time, options, hidden, ownNav }, g) {
    const own = run.own(time);
    const rad = (d) => (d * Math.PI) / 180;
    const ownV = [ownNav.sogMps * Math.cos(rad(ownNav.cogDeg)), ownNav.sogMps * Math.sin(rad(ownNav.cogDeg))];
    const [x0, y0] = this.project(own.north, own.east);
    const hd = rad(own.course - this.rotationDeg);
    svgEl("line", { x1: x0, y1: y0, x2: x0 + HEADING_LINE_PX * Math.sin(hd), y2: y0 - HEADING_LINE_PX * Math.cos(hd), class: "heading-line", "data-testid": "heading-line" }, g);
    if (options.vectorMode === "true") this._vector(g, own, ...ownV, options.vectorMinutes, "own");
    run.targets.forEach((_, i) => {
      const s = run.target(i, time);
      if (hidden.has(s.id)) return;
      const v = [s.speed * Math.cos(rad(s.course)), s.speed * Math.sin(rad(s.course))];
      const rel = options.vectorMode === "relative";
      this._vector(g, s, rel ? v[0] - ownV[0] : v[0], rel ? v[1] - ownV[1] : v[1], options.vectorMinutes, `${targetClass(i)} ${options.vectorMode}`);
    });
  }

  _drawShips({ run, time, dangerous, acked, selected, hidden, labels }, g) {
    svgEl("polygon", { points: this._hull(run.own(time)), class: "ship own", "data-testid": "ship-own" }, g);
    const ships = run.targets.map((_, i) => run.target(i, time));
    ships.sort((a, b) => Number(dangerous.has(a.id)) - Number(dangerous.has(b.id))); // alarms on top
    for (const s of ships) {
      const [x, y] = this.project(s.north, s.east);
      labels.block(x - 9, y - 9, 18, 18);
    }
    for (const s of ships) {
      const danger = dangerous.has(s.id);
      const [x, y] = this.project(s.north, s.east);
      if (danger) svgEl("circle", { cx: x, cy: y, r: 15, class: "alarm-ring", "data-testid": `alarm-ring-${s.id}` }, g);
      const cls = `ship ${targetClass(s.index)}${danger ? " danger" : ""}${danger && !acked.has(s.id) ? " flash" : ""}${hidden.has(s.id) ? " dimmed" : ""}${selected === s.id ? " selected" : ""}`;
      const hull = svgEl("polygon", { points: this._hull(s), class: cls, "data-testid": `ship-${s.id}` }, g);
      hull.addEventListener("pointerdown", () => this.onTarget(s.id)); // the hull is redrawn every frame: no click
      const at = labels.place(x, y, s.id, [[11, -9], [-11, -9], [11, 18], [-11, 18], [14, 4], [-14, 4]]);
      svgEl("text", { x: at.x.toFixed(1), y: at.y.toFixed(1), "text-anchor": at.anchor, class: `ship-label ${targetClass(s.index)}${hidden.has(s.id) ? " dimmed" : ""}`, "data-testid": `ship-label-${s.id}` }, g, s.id);
      if (selected === s.id) this._selectionMarks(g, x, y, s.id, Math.max(14, 0.6 * Math.max(s.length * this.scale, MIN_LENGTH_PX)));
    }
  }

  _asTrack(points) {
    return { north_m: points.map((p) => p[0]), east_m: points.map((p) => p[1]) };
  }

  /** IMO "selected target": square corner marks around the symbol. */
  _selectionMarks(g, x, y, id, r) {
    const k = 5;
    const d = [[-1, -1], [1, -1], [1, 1], [-1, 1]]
      .map(([sx, sy]) => `M${x + sx * r},${y + sy * r + -sy * k} L${x + sx * r},${y + sy * r} L${x + sx * r + -sx * k},${y + sy * r}`)
      .join(" ");
    svgEl("path", { d, class: "selected-marks", "data-testid": `selected-marks-${id}` }, g);
  }
}
