"""Helpers of the browser tests: poll the page from Python, read and drive ``window.__xai``."""

from __future__ import annotations

import threading
import time
from pathlib import Path
from typing import Any

import uvicorn
from fastapi import FastAPI

from colav_explain.present.web.server import bind_socket


def wait_until(page: Any, expression: str, timeout_s: float = 60.0) -> Any:
    """Poll a JavaScript expression from Python until truthy (works with a faked page clock too).

    The default allows a first run of a scenario on a busy two-core machine (the server runs it on demand).
    """
    deadline = time.monotonic() + timeout_s
    while True:
        value = page.evaluate(expression)
        if value:
            return value
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {expression}")
        time.sleep(0.05)


def xai(page: Any) -> dict[str, Any]:
    """The page's state (``window.__xai.state()``), without the bulky explanation."""
    return page.evaluate("(() => { const s = window.__xai.state(); const e = s.explanation; "
                         "return {...s, explanation: e && {decision_time_s: e.decision_time_s, triggered: e.triggered, "
                         "plan_index: e.plan_index, requested_at_s: e.requested_at_s}}; })()")


def seek_and_wait(page: Any, t: float) -> dict[str, Any]:
    """Seek the shared clock and wait for the explanation of that time."""
    page.evaluate(f"window.__xai.seek({t})")
    wait_until(page, "window.__xai.state().ready")
    return xai(page)


class LiveServer:
    """uvicorn serving an app on a free loopback port, in a thread."""

    def __init__(self, app: FastAPI, db_path: Path) -> None:
        self.app = app
        self.db_path = db_path
        sock = bind_socket("127.0.0.1", 0)
        self.url = f"http://127.0.0.1:{sock.getsockname()[1]}"
        self.server = uvicorn.Server(uvicorn.Config(app, log_level="warning"))
        self.thread = threading.Thread(target=self.server.run, kwargs={"sockets": [sock]}, daemon=True)
        self.thread.start()
        deadline = time.monotonic() + 20
        while not self.server.started:
            if time.monotonic() > deadline:
                raise RuntimeError("uvicorn did not start")
            time.sleep(0.02)

    def stop(self) -> None:
        self.server.should_exit = True
        self.thread.join(timeout=10)
