"""Fixtures of the batch tests: a folder of short scenarios, good and bad."""

from __future__ import annotations

from pathlib import Path

import pytest
from batchtools import CROSSING, HEAD_ON, write_scenario


@pytest.fixture(scope="session")
def scenario_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Two good short scenarios, a malformed YAML file and one with a negative speed."""
    folder = tmp_path_factory.mktemp("scenarios")
    write_scenario(folder, "a-head-on", HEAD_ON)
    write_scenario(folder, "b-crossing", CROSSING)
    (folder / "c-broken.yaml").write_text("format_version: 1\nid: [c-broken\n", encoding="utf-8")
    write_scenario(folder, "d-bad-speed", HEAD_ON, target_speed_mps=-3.0)
    return folder
