"""The OpenAPI document is honest: Schemathesis, every check, bounded examples, against a live uvicorn server."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from webtools import LiveServer

from colav_explain.present.web.server import create_app

CONFIG = Path(__file__).with_name("schemathesis.toml")
ST = Path(sys.executable).with_name("st")


def test_every_operation_honours_the_declared_contract(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    server = LiveServer(create_app(db_path=tmp_path / "db.sqlite3"), tmp_path / "db.sqlite3")
    try:
        result = subprocess.run(
            [str(ST), "--config-file", str(CONFIG), "run", f"{server.url}/openapi.json", "--checks", "all",
             "--max-examples", "3", "--workers", "1", "--seed", "10", "--request-timeout", "120",
             "--suppress-health-check", "all", "--no-color", "--output-truncate", "true"],
            capture_output=True, text=True, timeout=900, cwd=tmp_path, check=False)
    finally:
        server.stop()
    cases = [line.strip() for line in result.stdout.splitlines() if " generated, " in line]
    with capsys.disabled():
        print(f"\nschemathesis --checks all: {cases[-1] if cases else result.stdout[-300:]}")
    assert result.returncode == 0, result.stdout[-6000:] + result.stderr[-2000:]
