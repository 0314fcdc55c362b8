// Live mode (beside the scenario player): when the server keeps a live picture from NMEA
// (`colav-explain serve --nmea-udp HOST:PORT`), a "Live" button opens a panel that polls /api/live and
// shows the picture and the CAS's explanation ahead. Self-contained: it adds its own elements and styles.

const POLL_MS = 2000;

function element(tag, attrs = {}, text = "") {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, v);
  if (text) el.textContent = text;
  return el;
}

function shipLine(ship) {
  return `${ship.id}: course ${String(Math.round(ship.course_deg)).padStart(3, "0")}°, ${ship.speed_kn.toFixed(1)} kn`;
}

function render(panel, doc) {
  const status = panel.querySelector("[data-testid=live-status]");
  const ships = panel.querySelector("[data-testid=live-ships]");
  const text = panel.querySelector("[data-testid=live-explanation]");
  const skipped = Object.entries(doc.skipped || {}).map(([why, n]) => `${n} ${why}`).join(", ");
  if (doc.status !== "live") {
    status.textContent = `Waiting for a picture: ${doc.message}` + (skipped ? ` (skipped: ${skipped})` : "");
    return;
  }
  status.textContent = `Live picture at ${doc.time_utc.replace("T", " ").slice(0, 19)} UTC · ${doc.sentences} sentences`
    + (skipped ? ` · skipped: ${skipped}` : "");
  ships.replaceChildren(...[doc.own, ...doc.targets].map((s) => element("li", {}, shipLine(s))));
  text.textContent = doc.text;
  panel.dataset.live = "true";
}

async function poll(panel) {
  if (panel.hidden) return;
  try {
    const response = await fetch("/api/live", { cache: "no-store" });
    if (response.ok) render(panel, await response.json());
  } catch (err) {
    panel.querySelector("[data-testid=live-status]").textContent = `Live feed unreachable (${err})`;
  }
}

async function start() {
  let response;
  try {
    response = await fetch("/api/live", { cache: "no-store" });
  } catch {
    return;
  }
  if (!response.ok) return; // no live feed on this server
  const panel = element("section", { "data-testid": "live-panel", "aria-label": "Live picture from NMEA" });
  panel.hidden = true;
  Object.assign(panel.style, {
    position: "fixed", right: "1rem", bottom: "1rem", width: "34rem", maxHeight: "70vh", overflow: "auto",
    padding: "0.8rem 1rem", zIndex: "50", background: "var(--panel, #1d2430)", color: "var(--text, #e8edf3)",
    border: "1px solid var(--border, #445)", borderRadius: "6px", boxShadow: "0 4px 18px rgba(0,0,0,0.4)",
  });
  panel.append(element("h2", {}, "Live picture (NMEA)"), element("p", { "data-testid": "live-status" }, "Connecting…"),
    element("ul", { "data-testid": "live-ships" }),
    Object.assign(element("pre", { "data-testid": "live-explanation" }), { style: "white-space: pre-wrap" }));
  document.body.append(panel);
  const button = element("button", { type: "button", "data-testid": "live-toggle", "aria-pressed": "false" }, "Live");
  button.addEventListener("click", () => {
    panel.hidden = !panel.hidden;
    button.setAttribute("aria-pressed", String(!panel.hidden));
    poll(panel);
  });
  (document.querySelector(".topbar") || document.body).append(button);
  setInterval(() => poll(panel), POLL_MS);
}

start();
