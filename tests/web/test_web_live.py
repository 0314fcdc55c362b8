"""Live mode: NMEA over UDP on loopback → a planned, explained picture, in the API and on the page."""

from __future__ import annotations

import socket
import subprocess
import sys
import threading
import time
from itertools import groupby

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from webtools import wait_until

from colav_explain.pipeline import run_scenario
from colav_explain.present.nmea_export import export_nmea
from colav_explain.present.serialize import run_dict
from colav_explain.present.web.live import LiveFeed
from colav_explain.scenario import library

REPO_ARGS = ["-m", "colav_explain"]


def trial_1_datagrams(until_s=30):
    """The exported NMEA of trial 1's first ``until_s`` seconds, one datagram per report time."""
    lines = export_nmea(run_dict(run_scenario(library.load("trial-1-head-on")), with_plans=False))
    start = int(lines[0].split("c:")[1].split(",")[0])
    grouped = groupby(lines, key=lambda x: int(x.split("c:")[1].split(",")[0]))
    return [("\r\n".join(g) + "\r\n").encode() for t, g in grouped if t - start <= until_s]


DATAGRAMS = trial_1_datagrams()


def test_a_fed_picture_is_planned_and_explained_ahead():
    live = LiveFeed()
    live.update()
    assert live.state()["status"] == "waiting"
    for datagram in DATAGRAMS:
        live.feed_datagram(datagram)
    live.update()
    state = live.state()
    assert state["status"] == "live", state
    assert [t["id"] for t in state["targets"]] == ["TS1"]
    assert state["own"]["course_deg"] == 0.0 and state["time_utc"].startswith("2025-01-01T00:00:30")
    e = state["explanation"]
    assert e["triggered"] and e["decision_time_s"] > 0
    assert "starboard" in state["text"] and "TS1" in state["text"]


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.one_of(st.binary(max_size=200), st.sampled_from(DATAGRAMS[:6])), max_size=10),
       st.data())
def test_fuzzed_datagrams_never_stop_the_live_feed(datagrams, data):
    live = LiveFeed()
    for d in datagrams:
        if d and data.draw(st.booleans()):
            i = data.draw(st.integers(0, len(d) - 1))
            d = d[:i] + bytes([d[i] ^ 0x10]) + d[i + 1:]
        live.feed_datagram(d)
    live.update()
    assert live.state()["status"] in ("waiting", "live")


def test_a_non_loopback_feed_needs_explicit_permission(cli):
    done = cli("serve", "--nmea-udp", "192.0.2.7:10110")
    assert done.returncode == 2 and "loopback only" in done.stderr


def free_port(kind):
    with socket.socket(socket.AF_INET, kind) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.browser
def test_the_page_shows_the_live_explanation(browser, tmp_path):
    http_port, udp_port = free_port(socket.SOCK_STREAM), free_port(socket.SOCK_DGRAM)
    server = subprocess.Popen([sys.executable, *REPO_ARGS, "serve", "--port", str(http_port), "--db",
                               str(tmp_path / "db.sqlite3"), "--nmea-udp", f"127.0.0.1:{udp_port}",
                               "--live-period", "1"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        for _ in range(2):
            line = server.stdout.readline()
            assert "colav-explain:" in line, server.stderr.read() if server.poll() is not None else line

        def replay():  # bounded: the first 30 s of trial 1, then the sender stops
            with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as tx:
                for datagram in DATAGRAMS:
                    tx.sendto(datagram, ("127.0.0.1", udp_port))
                    time.sleep(0.02)

        sender = threading.Thread(target=replay)
        sender.start()
        sender.join(timeout=30)
        context = browser.new_context(viewport={"width": 1400, "height": 860})
        page = context.new_page()
        errors = []
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(f"http://127.0.0.1:{http_port}/")
        page.get_by_test_id("live-toggle").click()
        wait_until(page, "document.querySelector('[data-testid=live-panel]').dataset.live === 'true'", 120)
        text = page.get_by_test_id("live-explanation").inner_text()
        assert "starboard" in text and "TS1" in text
        assert "2025-01-01 00:00:30 UTC" in page.get_by_test_id("live-status").inner_text()
        assert "TS1: course 180°" in page.get_by_test_id("live-ships").inner_text()
        context.close()
        assert not errors, errors
    finally:
        server.terminate()
        server.wait(timeout=20)
