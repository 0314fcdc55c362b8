// Navigator formatting: metres (NM from one mile), knots, three-digit degrees, seconds.
// The same conventions as the explanation engine's vocabulary, so tables and texts agree.

const KNOT_MPS = 1852 / 3600;

export function distance(m) {
  if (m == null || !Number.isFinite(m)) return "–";
  if (m >= 1852) return `${+(m / 1852).toFixed(2)} NM`;
  return `${Math.round(m)} m`;
}

export function metres(m) {
  return m == null || !Number.isFinite(m) ? "–" : `${Math.round(m)} m`;
}

export function speed(mps) {
  return mps == null ? "–" : `${(mps / KNOT_MPS).toFixed(1)} kn`;
}

export function bearing(deg) {
  if (deg == null) return "–";
  const d = ((Math.round(deg) % 360) + 360) % 360;
  return `${String(d).padStart(3, "0")}°`;
}

export function offset(deg) {
  const d = Math.round(deg);
  if (d === 0) return "0°";
  return `${Math.abs(d)}° ${d > 0 ? "stbd" : "port"}`;
}

export function duration(s) {
  if (s == null || !Number.isFinite(s)) return "–";
  const r = Math.round(s);
  if (Math.abs(r) < 120) return `${r} s`;
  const sign = r < 0 ? "-" : "";
  const a = Math.abs(r);
  return `${sign}${Math.floor(a / 60)} min ${String(a % 60).padStart(2, "0")} s`;
}

export function clockTime(s) {
  const a = Math.max(0, s);
  const m = Math.floor(a / 60);
  return `${String(m).padStart(2, "0")}:${(a - 60 * m).toFixed(1).padStart(4, "0")}`;
}

export function escapeHtml(text) {
  return String(text).replace(/[&<>"']/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;" })[c]);
}
