// The page talks to the server through this JSON API only (see /openapi.json).

export class ApiError extends Error {
  constructor(status, body) {
    super(body?.detail || `HTTP ${status}`);
    this.status = status;
    this.problems = body?.problems || [];
  }
}

async function request(method, path, body) {
  const init = { method, headers: { Accept: "application/json" } };
  if (body !== undefined) {
    init.headers["Content-Type"] = "application/json";
    init.body = JSON.stringify(body);
  }
  const response = await fetch(path, init);
  const data = await response.json().catch(() => null);
  if (!response.ok) throw new ApiError(response.status, data);
  return data;
}

export const api = {
  config: () => request("GET", "/api/config"),
  words: () => request("GET", "/api/words"),
  scenarios: () => request("GET", "/api/scenarios"),
  run: (id) => request("GET", `/api/scenarios/${encodeURIComponent(id)}`),
  upload: (filename, text) => request("POST", "/api/runs", { filename, text }),
  explain: (body) => request("POST", "/api/explain", body),
  ask: (body) => request("POST", "/api/ask", body),
  decide: (body) => request("POST", "/api/decisions", body),
  decisions: (scenarioId, clientId) =>
    request("GET", `/api/decisions?scenario_id=${encodeURIComponent(scenarioId)}&client_id=${encodeURIComponent(clientId)}`),
  startSession: (participant, trials) => request("POST", "/api/study/sessions", { participant, trials }),
  session: (id) => request("GET", `/api/study/sessions/${id}`),
  addTrial: (id, body) => request("POST", `/api/study/sessions/${id}/trials`, body),
  questionnaire: (id, body) => request("POST", `/api/study/sessions/${id}/questionnaire`, body),
};
