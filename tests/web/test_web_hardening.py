"""Issue 10 on a live server: Host allowlist (DNS rebinding), cheap requests while a maximal upload runs,
the worker queue and limits, the run cache's byte bound, and no acknowledged answer lost under ``kill -9``."""

from __future__ import annotations

import json
import os
import re
import signal
import statistics
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import httpx
import pytest
import yaml
from webtools import LiveServer

from colav_explain.present.web.hosts import LOOPBACK_HOSTS, allowed_hosts, host_name
from colav_explain.present.web.runs import RunCache
from colav_explain.present.web.server import create_app
from colav_explain.present.web.store import Store
from colav_explain.present.web.workers import JobLimitError, OverloadError, WorkerPool
from colav_explain.scenario.library import library_dir
from variants import maximal_docs

REPO = Path(__file__).resolve().parents[2]
TRIAL_1 = "trial-1-head-on"


# --- Host allowlist ------------------------------------------------------------------------------
@pytest.mark.parametrize("host", ["evil.example", "evil.example:8765", "127.0.0.1.evil.example", "",
                                  "localhost.evil.example", "[::2]"])
@pytest.mark.parametrize("path", ["/api/study/export.csv", "/api/config", "/", "/openapi.json"])
def test_a_foreign_host_header_is_refused(live: LiveServer, host: str, path: str) -> None:
    r = httpx.get(live.url + path, headers={"Host": host}, timeout=30.0)
    assert r.status_code == 400, r.text
    assert r.json()["problems"][0]["key_path"] == "Host"


def test_a_rebound_page_cannot_post_a_decision(live: LiveServer) -> None:
    body = {"scenario_id": TRIAL_1, "decision_time_s": 95.0, "decision": "accept", "client_id": "rebind"}
    r = httpx.post(live.url + "/api/decisions", json=body, headers={"Host": "evil.example:80"}, timeout=30.0)
    assert r.status_code == 400
    assert not live.app.state.store.decisions(client_id="rebind")


@pytest.mark.parametrize("host", ["127.0.0.1", "localhost", "LOCALHOST", "[::1]"])
def test_loopback_hosts_are_answered_with_or_without_port(live: LiveServer, host: str) -> None:
    port = live.url.rsplit(":", 1)[1]
    for value in (host, f"{host}:{port}"):
        assert httpx.get(live.url + "/api/config", headers={"Host": value}, timeout=30.0).status_code == 200


def test_allowed_hosts_add_the_bound_address_and_the_configured_names() -> None:
    assert allowed_hosts("127.0.0.1") == LOOPBACK_HOSTS
    assert allowed_hosts("192.168.1.20", ["Bridge.local"]) == LOOPBACK_HOSTS | {"192.168.1.20", "bridge.local"}
    assert allowed_hosts("0.0.0.0") == LOOPBACK_HOSTS  # a wildcard names no host; --allow-host does
    assert allowed_hosts("[fd00::5]") == LOOPBACK_HOSTS | {"fd00::5"}
    assert [host_name(h) for h in ("[::1]:80", "LocalHost:8765", "a.b", "[::1")] == ["::1", "localhost", "a.b", ""]


def test_serve_answers_only_its_hosts(tmp_path: Path) -> None:
    with _served(tmp_path / "db.sqlite3", "--allow-host", "bridge.local") as url:
        assert httpx.get(url + "/api/config", headers={"Host": "bridge.local:1"}, timeout=30.0).status_code == 200
        assert httpx.get(url + "/api/config", headers={"Host": "evil.example"}, timeout=30.0).status_code == 400


# --- expensive work in limited workers -----------------------------------------------------------
def _quantile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(q * (len(ordered) - 1)))]


def _cheap_latencies(url: str, count: int, stop: threading.Event | None = None) -> tuple[list[float], int]:
    """Latencies (s) of up to ``count`` GET /api/config sent until ``stop`` is set; how many were answered before."""
    out, before_stop = [], 0
    with httpx.Client(base_url=url, timeout=30.0) as c:
        for _ in range(count):
            if stop is not None and stop.is_set():
                break
            start = time.perf_counter()
            assert c.get("/api/config").status_code == 200
            out.append(time.perf_counter() - start)
            before_stop += stop is None or not stop.is_set()
            time.sleep(0.02)
    return out, before_stop


def test_cheap_requests_are_not_stalled_while_a_maximal_upload_runs(tmp_path: Path,
                                                                    capsys: pytest.CaptureFixture[str]) -> None:
    doc = maximal_docs()["max-plans"]
    server = LiveServer(create_app(db_path=tmp_path / "db.sqlite3"), tmp_path / "db.sqlite3")
    try:
        baseline, _ = _cheap_latencies(server.url, 100)
        done = threading.Event()
        statuses: list[int] = []

        def upload() -> None:
            with httpx.Client(base_url=server.url, timeout=600.0) as c:
                r = c.post("/api/runs", json={"filename": "max-plans.yaml", "text": yaml.safe_dump(doc)})
                statuses.append(r.status_code)
            done.set()

        thread = threading.Thread(target=upload)
        thread.start()
        time.sleep(0.2)  # the upload is in its worker
        loaded, answered_during = _cheap_latencies(server.url, 200, stop=done)  # sent before the upload is done
        thread.join(timeout=600)
    finally:
        server.stop()
    p99_base, p99_loaded = _quantile(baseline, 0.99), _quantile(loaded, 0.99)
    with capsys.disabled():
        print(f"\nGET /api/config p99: {p99_base * 1000:.1f} ms alone, {p99_loaded * 1000:.1f} ms over "
              f"{len(loaded)} requests while a maximal upload ran (median {statistics.median(loaded) * 1000:.1f} ms)")
    assert statuses == [201]
    # not stalled: the cheap requests were answered while the run was still going on (a server that ran it in its
    # event loop would answer the first only after the run, and this count would be 0 or 1). Counted, not timed:
    # the latencies printed above depend on the machine's load, so they are reported, not asserted.
    assert answered_during >= 20, (answered_during, len(loaded))


def test_a_full_worker_queue_answers_503_at_once() -> None:
    pool = WorkerPool(max_running=1, max_waiting=0)
    started = threading.Event()
    results: list[Any] = []

    def occupy() -> None:
        started.set()
        results.append(pool.run(time.sleep, 3.0))

    thread = threading.Thread(target=occupy)
    thread.start()
    started.wait()
    time.sleep(0.5)
    with pytest.raises(OverloadError, match="busy"):
        pool.run(time.sleep, 0.0)
    thread.join()
    assert results == [None]


def test_a_job_over_its_time_or_memory_limit_is_stopped() -> None:
    with pytest.raises(JobLimitError, match="limit"):
        WorkerPool(time_limit_s=1.0, wall_limit_s=60.0).run(_spin)
    with pytest.raises(JobLimitError, match="GB"):
        WorkerPool(memory_bytes=200_000_000).run(bytearray, 1_000_000_000)


def _spin() -> None:
    while True:
        pass


def test_the_run_cache_is_bounded_in_bytes(tmp_path: Path) -> None:
    # a bound below one run's size keeps only the newest run (one is always kept: it is being answered)
    cache = RunCache(library_dir(), Store(tmp_path / "db.sqlite3"), WorkerPool(), max_runs=10, max_bytes=1)
    first = cache.get(TRIAL_1)
    assert first.nbytes > 1_000_000 and cache.nbytes == first.nbytes
    second = cache.get("trial-2-crossing")
    assert cache.nbytes == second.nbytes  # the first was dropped
    assert cache.get(TRIAL_1) is not first  # ... and is computed again


# --- kill -9 -------------------------------------------------------------------------------------
@contextmanager
def _served(db: Path, *extra: str) -> Iterator[str]:
    """``colav-explain serve`` in a subprocess on a free port; its URL; terminated on exit."""
    served = _Served(db, *extra)
    try:
        yield served.url
    finally:
        served.proc.terminate()
        served.proc.wait(timeout=30)


class _Served:
    def __init__(self, db: Path, *extra: str) -> None:
        env = {**os.environ, "PYTHONUNBUFFERED": "1"}
        self.proc = subprocess.Popen([sys.executable, "-m", "colav_explain", "serve", "--port", "0", "--db", str(db),
                                      *extra], cwd=REPO, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                     text=True, start_new_session=True)
        assert self.proc.stdout is not None
        line = self.proc.stdout.readline()
        match = re.search(r"http://\S+:(\d+)", line)
        assert match, line
        self.url = f"http://127.0.0.1:{match.group(1)}"
        deadline = time.monotonic() + 60  # the address is printed before uvicorn starts accepting
        while True:
            try:
                httpx.get(self.url + "/api/config", timeout=5.0)
                break
            except httpx.TransportError:
                assert time.monotonic() < deadline, "serve did not start"
                time.sleep(0.1)


def _answer_until_killed(url: str, acknowledged: list[dict[str, Any]], sessions: list[str],
                         stop: threading.Event) -> None:
    with httpx.Client(base_url=url, timeout=30.0) as c:
        i = 0
        while not stop.is_set():
            try:
                if i % 3 == 0:
                    r = c.post("/api/study/sessions", json={"participant": f"p{i}", "trials": [TRIAL_1]})
                    if r.status_code == 201:
                        sid = r.json()["session_id"]
                        sessions.append(sid)
                        r = c.post(f"/api/study/sessions/{sid}/trials",
                                   json={"scenario_id": TRIAL_1, "decision": "accept", "comment": f"c{i}"})
                        if r.status_code == 201:
                            acknowledged.append({"session": sid, "comment": f"c{i}"})
                else:
                    body = {"scenario_id": TRIAL_1, "decision_time_s": float(i), "decision": "decline",
                            "client_id": "kill9", "comment": f"d{i}"}
                    r = c.post("/api/decisions", json=body)
                    if r.status_code == 201:
                        acknowledged.append({"decision": r.json()["id"], "comment": f"d{i}"})
            except httpx.TransportError:
                return
            i += 1


def test_no_acknowledged_answer_is_lost_under_kill_9(tmp_path: Path) -> None:
    db = tmp_path / "study.sqlite3"
    for round_ in range(2):
        served = _Served(db)
        acknowledged: list[dict[str, Any]] = []
        sessions: list[str] = []
        stop = threading.Event()
        workers = [threading.Thread(target=_answer_until_killed, args=(served.url, acknowledged, sessions, stop))
                   for _ in range(3)]
        for w in workers:
            w.start()
        deadline = time.monotonic() + 60
        while len(acknowledged) < 30 * (round_ + 1) and time.monotonic() < deadline:
            time.sleep(0.05)
        os.killpg(served.proc.pid, signal.SIGKILL)  # mid-answers: requests are in flight
        served.proc.wait(timeout=30)
        stop.set()
        for w in workers:
            w.join(timeout=60)
        assert len(acknowledged) >= 30, len(acknowledged)
        with _served(db) as url, httpx.Client(base_url=url, timeout=30.0) as c:
            stored = {d["id"]: d["comment"] for d in c.get("/api/decisions", params={"client_id": "kill9"}).json()[
                "decisions"]}
            for ack in acknowledged:
                if "decision" in ack:
                    assert stored.get(ack["decision"]) == ack["comment"], ack
                else:
                    results = c.get(f"/api/study/sessions/{ack['session']}").json()["results"]
                    assert [r["comment"] for r in results] == [ack["comment"]], ack
            assert json.loads(c.get("/api/config").text)["default_scenario"] == TRIAL_1
