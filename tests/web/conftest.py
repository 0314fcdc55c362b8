"""Fixtures of the web tests: an app on a temporary database, a live uvicorn server, Debian's chromium."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest
from fastapi import FastAPI
from webtools import LiveServer, wait_until

from colav_explain.present.web.server import create_app

REPO = Path(__file__).resolve().parents[2]
CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]
TRIAL_1 = "trial-1-head-on"


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line("filterwarnings", "ignore:Using `httpx` with `starlette.testclient`:UserWarning")


@pytest.fixture(scope="session")
def app(tmp_path_factory: pytest.TempPathFactory) -> FastAPI:
    """One app for the API tests (runs are computed once per app)."""
    return create_app(db_path=tmp_path_factory.mktemp("api") / "store.sqlite3")


@pytest.fixture(scope="session")
def client_for() -> Callable[[FastAPI], Any]:
    """Make a TestClient that returns 500 responses instead of raising the server's exceptions.

    Imported here, after ``pytest_configure``, so that its deprecation notice about httpx is filtered.
    """
    from fastapi.testclient import TestClient

    return lambda app: TestClient(app, raise_server_exceptions=False, base_url="http://127.0.0.1")


@pytest.fixture(scope="session")
def client(app: FastAPI, client_for: Callable[[FastAPI], Any]) -> Any:
    """The TestClient of the shared API-test app."""
    return client_for(app)


@pytest.fixture(scope="session")
def live(tmp_path_factory: pytest.TempPathFactory) -> Iterator[LiveServer]:
    """A live server on its own temporary database, shared by the load and browser tests."""
    db = tmp_path_factory.mktemp("live") / "store.sqlite3"
    server = LiveServer(create_app(db_path=db), db)
    yield server
    server.stop()


@pytest.fixture(scope="session")
def browser() -> Iterator[Any]:
    """Debian's chromium driven by Playwright (never a downloaded browser)."""
    if not CHROMIUM.exists():
        pytest.skip("Debian's chromium is not installed (/usr/bin/chromium)")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=str(CHROMIUM), headless=True, args=CHROMIUM_ARGS)
        yield b
        b.close()


@pytest.fixture
def page(browser: Any, live: LiveServer) -> Iterator[Any]:
    """A fresh browser context (empty localStorage) with a page; page errors fail the test."""
    context = browser.new_context(viewport={"width": 1400, "height": 860})
    page = context.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.set_default_timeout(15_000)
    yield page
    context.close()
    assert not errors, errors


@pytest.fixture
def open_page(page: Any, live: LiveServer) -> Callable[..., Any]:
    """Open the interface (optionally on a scenario) and wait until it is ready."""

    def go(scenario: str | None = None, install_clock: bool = False) -> Any:
        if install_clock:
            page.clock.install()
        page.goto(live.url + (f"/?scenario={scenario}" if scenario else "/"))
        wait_until(page, "document.body.dataset.ready === 'true'")
        return page

    return go
