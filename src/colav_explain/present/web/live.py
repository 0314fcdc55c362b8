"""Live mode: a picture kept from NMEA arriving over UDP, planned every period and explained ahead.

A :class:`LiveFeed` decodes every datagram (``scenario/ais.py``; bad lines are counted, never raised), and every
planner period builds the picture at the own ship's latest report (``scenario/picture.py``: targets
dead-reckoned from their last reports, as a CAS sees them), runs the closed loop over a short horizon and explains
the next decision point. ``GET /api/live`` returns the latest result. Nothing a sender can put in a datagram stops
the feed or the server.
"""

from __future__ import annotations

import socket
import threading
import time
from collections.abc import Callable
from datetime import UTC, datetime
from typing import Any

from fastapi import FastAPI
from fastapi.responses import Response

from colav_explain.errors import InputError, Problem
from colav_explain.explain.api import explain_run
from colav_explain.pipeline import run_scenario
from colav_explain.present.explanation_json import explanation_dict
from colav_explain.present.explanation_text import explanation_text
from colav_explain.present.serialize import dumps
from colav_explain.scenario.ais import Decoded, feed
from colav_explain.scenario.io import parse_scenario
from colav_explain.scenario.picture import PictureOptions, build_picture
from colav_explain.units import course_deg_0_360, mps_to_knots

LOOPBACK = {"127.0.0.1", "localhost", "::1"}
KEEP_S = 600.0
"""Reports older than this (before the newest) are dropped from the picture."""


class LiveFeed:
    """The live picture: decoded NMEA in, the latest planned and explained picture out (thread-safe)."""

    def __init__(self, own_mmsi: int | None = None, horizon_s: float = 150.0, limit_s: float = 120.0,
                 clock: Callable[[], float] = time.time) -> None:
        self.own_mmsi, self.horizon_s, self.limit_s, self.clock = own_mmsi, horizon_s, limit_s, clock
        self._lock = threading.Lock()
        self._decoded = Decoded()
        self._received = 0
        self._planned = -1
        self._state: dict[str, Any] = {"status": "waiting", "message": "no NMEA received yet", "sentences": 0}

    def feed_datagram(self, data: bytes) -> None:
        """Decode one datagram (any number of lines); reports without a tag-block time get the arrival time."""
        now = self.clock()
        with self._lock:
            for line in data.splitlines():
                feed(self._decoded, line, now)
            self._received += 1

    def state(self) -> dict[str, Any]:
        """The latest live document (``docs/interface.md``)."""
        with self._lock:
            return dict(self._state)

    def _snapshot(self) -> tuple[Decoded, int] | None:
        with self._lock:
            if self._received == self._planned:
                return None
            d = self._decoded
            if d.reports:
                newest = max(r.time_s for r in d.reports)
                d.reports = [r for r in d.reports if r.time_s >= newest - KEEP_S]
            copy = Decoded(list(d.reports), dict(d.statics), list(d.route_deg), d.skipped.copy(), d.sentences)
            return copy, self._received

    def update(self) -> None:
        """One planning cycle: picture at the own ship's latest report → run → explanation ahead."""
        snapshot = self._snapshot()
        if snapshot is None:
            return
        decoded, version = snapshot
        base = {"sentences": decoded.sentences, "skipped": dict(decoded.skipped)}
        try:
            state = {**base, **self._plan(decoded)}
        except InputError as exc:
            state = {**base, "status": "waiting", "message": "; ".join(p.message for p in exc.problems)}
        except Exception as exc:  # the live server must outlive any picture it is sent
            state = {**base, "status": "error", "message": f"cannot plan this picture ({type(exc).__name__})"}
        with self._lock:
            self._state, self._planned = state, version

    def _plan(self, decoded: Decoded) -> dict[str, Any]:
        if not decoded.reports:
            raise InputError(Problem("<live>", "", "no usable position report yet"))
        own = [r for r in decoded.reports if (r.mmsi == self.own_mmsi if self.own_mmsi is not None else r.own)]
        if not own:
            raise InputError(Problem("<live>", "", "no report of the own ship yet (AIVDO or --nmea-own-mmsi)"))
        at = max(r.time_s for r in own)
        picture = build_picture(decoded.reports, decoded.statics, decoded.route_deg, PictureOptions(
            own_mmsi=own[0].mmsi, at_unix_s=at, duration_s=self.horizon_s, scenario_id="live",
            title="Live picture"))
        scenario = parse_scenario(picture.document, "<live>")
        run = run_scenario(scenario)
        explanation = explain_run(run, 0.0, limit_s=self.limit_s)
        doc = picture.document

        def ship(entry: dict[str, Any], i: int | None) -> dict[str, Any]:
            course = run.own_course_rad[0] if i is None else run.targets_course_rad[i, 0]
            speed = run.own_speed_mps[0] if i is None else run.targets_speed_mps[i, 0]
            return {"id": entry.get("id", "own ship"), "course_deg": round(course_deg_0_360(float(course)), 1),
                    "speed_kn": round(mps_to_knots(float(speed)), 1)}

        return {"status": "live", "message": "", "time_utc": datetime.fromtimestamp(at, UTC).isoformat(),
                "origin": doc["origin"], "own": ship(doc["own_ship"], None),
                "targets": [ship(t, i) for i, t in enumerate(doc["targets"])],
                "skipped": {**dict(decoded.skipped), **dict(picture.skipped)}, "notes": picture.notes,
                "explanation": explanation_dict(explanation), "text": explanation_text(explanation)}

    def run(self, stop: threading.Event, period_s: float) -> None:
        """Plan every ``period_s`` until ``stop`` is set."""
        while not stop.wait(period_s):
            self.update()


def listen_udp(live: LiveFeed, host: str, port: int, stop: threading.Event) -> socket.socket:
    """Bind a UDP socket and feed every datagram to ``live`` in a daemon thread; returns the bound socket."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_DGRAM)
    try:
        sock.bind((host, port))
    except OSError as exc:
        sock.close()
        raise InputError(Problem(f"--nmea-udp {host}:{port}", "", f"cannot listen here: {exc.strerror}")) from None
    sock.settimeout(0.5)

    def receive() -> None:
        while not stop.is_set():
            try:
                data = sock.recv(65_535)
            except TimeoutError:
                continue
            except OSError:
                return
            live.feed_datagram(data)

    threading.Thread(target=receive, daemon=True, name="nmea-udp").start()
    return sock


def parse_address(text: str, allow_remote: bool) -> tuple[str, int]:
    """``HOST:PORT`` for ``--nmea-udp``; only loopback hosts unless ``allow_remote``."""
    host, sep, port = text.rpartition(":")
    host = host.strip("[]")
    if not sep or not host or not port.isdigit() or not 0 <= int(port) <= 65_535:
        raise InputError(Problem("--nmea-udp", "", f"expected HOST:PORT such as 127.0.0.1:10110, got {text!r}"))
    if host not in LOOPBACK and not allow_remote:
        raise InputError(Problem("--nmea-udp", "", f"{host} is not a loopback address; the live feed listens on "
                                                   "loopback only unless --nmea-allow-remote is given"))
    return host, int(port)


def install_live(app: FastAPI, live: LiveFeed) -> None:
    """Add ``GET /api/live`` (the latest live document) to the app."""
    app.state.live = live

    @app.get("/api/live", summary="The live picture from NMEA: own ship, targets and the explanation ahead")
    def live_state() -> Response:
        return Response(dumps(live.state()), media_type="application/json", headers={"Cache-Control": "no-cache"})
