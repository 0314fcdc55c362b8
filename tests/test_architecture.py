"""The one-way data flow: a layer imports only the layers below it; the core never imports presentation."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "colav_explain"
BASE = {"errors", "units", "geometry", "jit", "values"}
LAYERS = ["scenario", "sim", "planner", "pipeline", "explain", "batch", "present", "cli"]
MODULE_LAYER = {"pipeline": "pipeline", "run_setup": "pipeline", "metrics": "pipeline", "summary": "pipeline",
                "seamanship": "pipeline",
                "bench": "cli", "bench_compare": "cli", "cli": "cli", "__main__": "cli", "__init__": "cli"}
PRESENTATION_LIBS = {"fastapi", "starlette", "uvicorn", "PIL", "matplotlib", "playwright"}


def layer_of(path: Path) -> str:
    rel = path.relative_to(SRC)
    if len(rel.parts) > 1:
        return rel.parts[0]
    return "base" if rel.stem in BASE else MODULE_LAYER[rel.stem]


def imports(path: Path) -> set[str]:
    out = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            out.add(node.module)
    return out


FILES = sorted(SRC.rglob("*.py"))


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(SRC)))
def test_imports_follow_the_layers(path):
    own = layer_of(path)
    rank = -1 if own == "base" else LAYERS.index(own)
    for name in imports(path):
        parts = name.split(".")
        if parts[0] in PRESENTATION_LIBS:
            assert own in ("present", "cli"), f"{path.name} ({own}) imports {name}"
        if parts[0] != "colav_explain" or len(parts) == 1:
            continue
        target = parts[1]
        target_layer = "base" if target in BASE else MODULE_LAYER.get(target, target)
        if own == "base":
            assert target_layer == "base", f"{path.name} imports {name}"
        elif target_layer != "base":
            assert LAYERS.index(target_layer) <= rank, f"{path.name} ({own}) imports {name} ({target_layer})"


def test_every_module_is_assigned_a_layer():
    for path in FILES:
        layer_of(path)
