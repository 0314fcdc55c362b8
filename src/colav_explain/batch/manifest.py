"""The batch manifest ``DIR/manifest.json``: what ran, with which code and parameters, so a result can be redone."""

from __future__ import annotations

import json
import platform
import subprocess
import sys
from datetime import UTC, datetime
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np

from colav_explain.batch.scores import DEFAULT_SCORE_PARAMS
from colav_explain.batch.tasks import Task
from colav_explain.planner.params import SbmpcParams

MANIFEST = "manifest.json"


def package_version() -> str:
    """The installed colav-explain version (``unknown`` when run from a source tree that is not installed)."""
    try:
        return metadata.version("colav-explain")
    except metadata.PackageNotFoundError:
        return "unknown"


def git_commit() -> str | None:
    """The commit of the source tree this package was imported from, if it is a git checkout (``+dirty`` if edited)."""
    here = Path(__file__).resolve().parent
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=here, capture_output=True, text=True, timeout=10,
                                check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=here,
                               capture_output=True, text=True, timeout=10, check=True).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return commit + ("+dirty" if dirty else "")


def write_manifest(out: Path, settings: dict[str, Any], tasks: list[Task], finished: bool) -> None:
    """Write the manifest (at the start of a batch, and again with ``finished`` at its end)."""
    path = out / MANIFEST
    previous = json.loads(path.read_text(encoding="utf-8")) if path.exists() else {}
    doc = {
        "format": "colav-explain batch manifest", "format_version": 1,
        "package_version": package_version(), "git_commit": git_commit(),
        "python": sys.version.split()[0], "numpy": np.__version__, "platform": platform.platform(),
        "settings": settings,
        "seeds": {"simulation": None, "note": "the closed loop draws no random numbers (a run is a pure function "
                                              "of its scenario file); generated scenarios record their generator "
                                              "seed themselves"},
        "planner_params_default": SbmpcParams().to_dict(),
        "score_params": DEFAULT_SCORE_PARAMS.to_dict(),
        "scenarios": [{"source": t.source, "sha256": t.sha256} for t in tasks],
        "first_started_utc": previous.get("first_started_utc") or datetime.now(UTC).isoformat(timespec="seconds"),
        "finished_utc": datetime.now(UTC).isoformat(timespec="seconds") if finished else None,
    }
    path.write_text(json.dumps(doc, indent=1) + "\n", encoding="utf-8")
