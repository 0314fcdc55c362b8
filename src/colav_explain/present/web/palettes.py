"""The day, dusk and night colour tables (``static/palettes.json``), shared by the page and the renderer."""

from __future__ import annotations

import json
from functools import cache
from pathlib import Path
from typing import Any

STATIC_DIR = Path(__file__).resolve().parent / "static"
"""The page's files, served by the app under ``/static``."""


@cache
def palettes() -> dict[str, Any]:
    """The palette document: ``{"order": [...], "palettes": {name: {token: colour}}}``."""
    return json.loads((STATIC_DIR / "palettes.json").read_text(encoding="utf-8"))


def palette(name: str) -> dict[str, Any]:
    """One palette's colour tokens (``KeyError`` for an unknown name)."""
    return palettes()["palettes"][name]
