// Navigator formatting: distances in NM and cables (metres as an option), knots, three-digit degrees,
// seconds, and maneuvers worded from the own ship's heading. Pure functions (unit-tested in the browser).

const KNOT_MPS = 1852 / 3600;
export const NM_M = 1852;
export const CABLE_M = 185.2;
/** Distance units offered by the page: "nm" (NM from one mile, cables below) or "m" (metres). */
export const DISTANCE_UNITS = ["nm", "m"];

/** A distance for display: NM/cables by default (IEC 62288 practice), metres with unit "m". */
export function distance(m, unit = "nm") {
  if (m == null || !Number.isFinite(m)) return "–";
  if (unit === "m") return `${Math.round(m)} m`;
  if (m >= NM_M) return `${(m / NM_M).toFixed(2)} NM`;
  return `${(m / CABLE_M).toFixed(1)} cbl`;
}

export function metres(m) {
  return m == null || !Number.isFinite(m) ? "–" : `${Math.round(m)} m`;
}

export function speed(mps) {
  return mps == null || !Number.isFinite(mps) ? "–" : `${(mps / KNOT_MPS).toFixed(1)} kn`;
}

export function bearing(deg) {
  if (deg == null || !Number.isFinite(deg)) return "–";
  const d = ((Math.round(deg) % 360) + 360) % 360;
  return `${String(d).padStart(3, "0")}°`;
}

export function offset(deg) {
  const d = Math.round(deg);
  if (d === 0) return "0°";
  return `${Math.abs(d)}° ${d > 0 ? "stbd" : "port"}`;
}

/** Signed turn (degrees, + starboard) from `headingDeg` to `courseDeg`, in (-180, 180]. */
export function turnDeg(headingDeg, courseDeg) {
  const d = (((courseDeg - headingDeg) % 360) + 360) % 360;
  return d > 180 ? d - 360 : d;
}

/** Rate of turn for display: "5.0°/min stbd", "0°/min". */
export function rateOfTurn(degPerMin) {
  if (degPerMin == null || !Number.isFinite(degPerMin)) return "–";
  if (Math.abs(degPerMin) < 0.05) return "0°/min";
  return `${Math.abs(degPerMin).toFixed(1)}°/min ${degPerMin > 0 ? "stbd" : "port"}`;
}

/**
 * A maneuver worded from the own ship's heading: "starboard 45° → 045°", "hold heading 045°",
 * the nominal "follow route → 327°" (with its turn, "follow route: port 48° → 327°") unless it holds
 * the heading; a speed change appended ("…, slow to 7.8 kn", "stop"). Turns under 1° hold the heading.
 */
export function maneuverLabel({ role, headingDeg, courseDeg, speedFactor = 1, speedMps = null }) {
  const turn = Math.round(turnDeg(headingDeg, courseDeg));
  const course = bearing(courseDeg);
  let words;
  if (turn === 0) words = `hold heading ${course}`;
  else words = `${turn > 0 ? "starboard" : "port"} ${Math.abs(turn)}° → ${course}`;
  if (role === "nominal") words = turn === 0 ? `follow route, hold heading ${course}` : `follow route: ${words}`;
  if (speedFactor <= 0) return `${words}, stop`;
  if (speedFactor < 1) return `${words}, slow to ${speedMps == null ? `×${speedFactor}` : speed(speedMps)}`;
  return words;
}

export function duration(s) {
  if (s == null || !Number.isFinite(s)) return "–";
  const r = Math.round(s);
  if (Math.abs(r) < 120) return `${r} s`;
  const sign = r < 0 ? "-" : "";
  const a = Math.abs(r);
  return `${sign}${Math.floor(a / 60)} min ${String(a % 60).padStart(2, "0")} s`;
}

/** "in 20 s", "now" (within half a second), "5 s ago": counted from the playback clock. */
export function countdown(leadS) {
  if (leadS > 0.5) return `in ${duration(leadS)}`;
  if (leadS > -0.5) return "now";
  return `${duration(-leadS)} ago`;
}

export function clockTime(s) {
  const a = Math.max(0, s);
  const m = Math.floor(a / 60);
  return `${String(m).padStart(2, "0")}:${(a - 60 * m).toFixed(1).padStart(4, "0")}`;
}

export function escapeHtml(text) {
  return String(text).replace(/[&<>"']/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;" })[c]);
}

/** Rule 17(a)(i) holds towards the target, but the CAS costed it set aside (it acts for another vessel). */
function setAside(situation) {
  return situation.stand_on_stage === "17(a)(i)" && situation.costed_stand_on_stage !== "17(a)(i)";
}

/**
 * A target's situation in the words of the explanation text, from the server's wording table
 * (`words`, GET /api/words): "crossing from port, own ship stands on, Rule 17(a)(i) (the stand-on vessel
 * keeps her course and speed)", with the Rule 17(a)(i) set-aside said; null for a target not assessed.
 */
export function situationWords(situation, words) {
  return situation.assessed ? dutyWords(situation, words) : null;
}

/** The situation, role and Rule clause of a target, whether assessed or not. */
function dutyWords(situation, words) {
  const role = situation.situation === "head-on" ? "" : words.roles[situation.role]; // in a head-on both give way
  let rule = situation.clause ? `, Rule ${situation.clause} (${words.clauses[situation.clause]})` : "";
  if (setAside(situation)) rule += `, ${words.free_to_act}`;
  return `${words.situations[situation.situation]}${role ? `, ${role}` : ""}${rule}`;
}

/**
 * Why a target not assessed is shown as it is (null when assessed): the server's reason
 * (`unassessed_reason`, worded as in the explanation text), the own ship's Rule 17(a)(i) duty when it stands
 * on for the target already, and, when some candidate passes it inside its safety distance, the CPA along the
 * proposed maneuver (`factCpaM`).
 */
export function targetNote(situation, factCpaM, words, unit = "nm") {
  if (situation.assessed) return null;
  const duty = situation.stand_on_stage === "17(a)(i)" ? `, ${dutyWords(situation, words)}` : "";
  const note = `${words.not_assessed} (${situation.unassessed_reason})${duty}`;
  if (!situation.hazard_only || factCpaM == null) return note;
  return `${note} — passes ${distance(factCpaM, unit)} on the proposed maneuver`;
}
