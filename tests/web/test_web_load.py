"""A live uvicorn server under a bounded burst of concurrent explanation requests, and its latency."""

from __future__ import annotations

import statistics
import time
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import httpx
import pytest
from webtools import LiveServer

from colav_explain.explain.api import explain_run
from colav_explain.present.explanation_json import explanation_dict
from colav_explain.present.web import server

TRIAL_1 = "trial-1-head-on"
FOILS: list[dict[str, Any] | None] = [None, {"kind": "nominal"},
                                      {"kind": "characteristic", "characteristic": "starboard-turn"},
                                      {"kind": "candidate", "course_offset_deg": -45, "speed_factor": 0.5}]


def _summary(doc: dict[str, Any]) -> tuple[Any, ...]:
    """What must agree between the server's answer and the engine's: decision point, candidates, texts."""
    return (doc["decision_time_s"], doc["plan_index"], doc["triggered"], doc["fact"]["candidate_index"],
            tuple((f["role"], f["candidate_index"], f["text"]) for f in doc["foils"]), doc["text"])


def test_concurrent_burst_of_explanations_all_correct(live: LiveServer) -> None:
    run = live.app.state.runs.get(TRIAL_1).run
    bodies = [{"scenario_id": TRIAL_1, "at_time_s": 5.0 * (i % 30), "foil": FOILS[i % len(FOILS)]}
              for i in range(40)]
    expected = {i: _summary(explanation_dict(explain_run(run, b["at_time_s"], b["foil"])))
                for i, b in enumerate(bodies)}

    def ask(i: int) -> tuple[int, int, dict[str, Any]]:
        with httpx.Client(base_url=live.url, timeout=30.0) as c:
            r = c.post("/api/explain", json=bodies[i])
            return i, r.status_code, r.json()

    with ThreadPoolExecutor(max_workers=10) as pool:
        results = list(pool.map(ask, range(len(bodies)), timeout=120))
    assert [status for _, status, _ in results] == [200] * len(bodies)
    for i, _, doc in results:
        assert _summary(doc) == expected[i], bodies[i]


def test_crash_in_one_request_leaves_the_live_server_serving(live: LiveServer, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(server, "explain_run", lambda *a, **k: 1 / 0)
    with httpx.Client(base_url=live.url, timeout=30.0) as c:
        assert c.post("/api/explain", json={"scenario_id": TRIAL_1}).status_code == 500
        monkeypatch.undo()
        assert c.post("/api/explain", json={"scenario_id": TRIAL_1}).status_code == 200
        assert c.get("/api/scenarios").status_code == 200


def test_fifty_sequential_explanations_all_answered(live: LiveServer, capsys: pytest.CaptureFixture[str]) -> None:
    # The latency is printed for the record, not asserted: speed goals are checked by benchmarks on a quiet
    # machine, never by timed assertions in tests.
    latencies, texts = [], set()
    with httpx.Client(base_url=live.url, timeout=30.0) as c:
        c.post("/api/explain", json={"scenario_id": TRIAL_1})
        for i in range(50):
            body = {"scenario_id": TRIAL_1, "at_time_s": 5.0 * (i % 80)}
            start = time.perf_counter()
            response = c.post("/api/explain", json=body)
            latencies.append(time.perf_counter() - start)
            assert response.status_code == 200, response.text
            texts.add(response.json()["text"])
    median_ms = statistics.median(latencies) * 1000
    with capsys.disabled():
        print(f"\nmedian explanation latency over 50 requests: {median_ms:.1f} ms "
              f"(p90 {statistics.quantiles(latencies, n=10)[-1] * 1000:.1f} ms)")
    assert len(texts) > 1  # answers depend on the requested time, so none came from a stale cache entry
