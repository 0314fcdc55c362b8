"""Fuzz corpus (issue 10): every validate/run/explain call ends with exit 0 or 2 within 30 s CPU and 1 GB.

The corpus holds one or more files of every defect class found by fuzzing (D1-D4, D7, D9), the maximal
files the bounds allow, and hypothesis-generated mutations of library scenarios. Every file that
validates must also run and be explained.
"""

from __future__ import annotations

import copy
import json
import math
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
import yaml
from bounded import assert_bounded, run_cli
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from colav_explain.run_setup import build_params, run_size
from colav_explain.scenario import limits
from colav_explain.scenario.io import parse_scenario
from colav_explain.scenario.library import library_dir
from variants import BASE_ID, base_doc, doc_with, maximal_docs, set_key, with_targets

YAML_HEAD = "format_version: 1\nid: {id}\ntitle: t\nduration_s: 100\ntime_step_s: 0.5\n"


def _raw(text: str) -> Callable[[str], str]:
    return lambda name: text.replace("{id}", name)


def _alias_bomb(levels: int) -> str:
    lines = ['a0: &a0 ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]']
    lines += [f"a{i}: &a{i} [" + ",".join([f"*a{i - 1}"] * 9) + "]" for i in range(1, levels + 1)]
    return "\n".join(lines) + "\n"


# Documents (dicts, written as YAML and JSON) -------------------------------------------------------
DOCS: dict[str, Callable[[dict[str, Any]], None]] = {
    "d1-subnormal-time-step": set_key("time_step_s", 5e-324),
    "d1-huge-int-horizon": set_key("planner", {"horizon_s": 10**400}),
    "d1-big-int-duration": set_key("duration_s", 10**80),
    "d3-position-1e200": set_key("targets.0.position_m", [1e200, 30.0]),
    "d3-position-1e308": set_key("own_ship.position_m", [1e308, -1e308]),
    "d3-speed-1e300": set_key("targets.0.speed_mps", 1e300),
    "d3-huge-weight": set_key("planner", {"k_coll": 1e300, "kappa": 1e308}),
    "d3-huge-exponent": set_key("planner", {"q_exponent": 1e6}),
    "d4-duration-1e6": set_key("duration_s", 1e6),
    "d4-duration-1e308": set_key("duration_s", 1e308),
    "d4-time-step-1e-9": set_key("time_step_s", 1e-9),
    "d4-horizon-36000": set_key("planner", {"horizon_s": 36000.0}),
    "d4-sample-step-1e-4": set_key("planner", {"sample_step_s": 1e-4}),
    "d4-3000-offsets": set_key("planner", {"course_offsets_rad": [0.0] + [1e-4 * i for i in range(1, 3000)]}),
    "d4-1000-targets": with_targets(1000),
    "d5-horizon-3000": set_key("planner", {"horizon_s": 3000.0}),
    "d5-181-offsets": set_key("planner", {"course_offsets_rad": [math.radians(v) for v in range(-90, 91)]}),
    "d5-cost-over-budget": set_key("duration_s", 7200.0),
    "d7-version-string": set_key("format_version", "1"),
    "d7-version-float": set_key("format_version", 1.0),
    "d7-version-bool": set_key("format_version", True),
    "nan-speed": set_key("own_ship.speed_mps", float("nan")),
    "inf-duration": set_key("duration_s", float("inf")),
    "long-description": set_key("description", "x" * 200_000),
    "deep-planner-value": set_key("planner", {"horizon_s": [[[[[[[[[[[[[[[[[[[[1.0]]]]]]]]]]]]]]]]]]]]}),
}

# Raw texts -----------------------------------------------------------------------------------------
RAW: dict[str, tuple[str, Callable[[str], str]]] = {
    "d1-nesting-1000-yaml": (".yaml", _raw(YAML_HEAD + "planner: {x: " + "[" * 1000 + "]" * 1000 + "}\n")),
    "d1-nesting-1000-json": (".json", _raw('{"format_version": 1, "id": "{id}", "planner": ' + "[" * 1000
                                           + "]" * 1000 + "}")),
    "d1-nesting-100000-json": (".json", _raw("[" * 100_000 + "]" * 100_000)),
    "d1-int-5000-digits-yaml": (".yaml", _raw(YAML_HEAD.replace("duration_s: 100", "duration_s: " + "9" * 5000))),
    "d1-int-5000-digits-json": (".json", _raw('{"duration_s": ' + "9" * 5000 + "}")),
    "d1-horizon-10e400-yaml": (".yaml", _raw(YAML_HEAD + "planner: {horizon_s: 1" + "0" * 400 + "}\n")),
    "d2-alias-bomb-9": (".yaml", _raw(_alias_bomb(9))),
    "d2-alias-bomb-7-in-planner": (".yaml", _raw(YAML_HEAD + "planner:\n" + "".join(
        "  " + line + "\n" for line in _alias_bomb(7).splitlines()))),
    "yaml-merge-key": (".yaml", _raw("base: &b {x: 1}\nother:\n  <<: *b\n")),
    "yaml-timestamp": (".yaml", _raw(YAML_HEAD + "description: 2001-12-14t21:59:43.10-05:00\nextra: 2002-12-14\n")),
    "yaml-int-keys": (".yaml", _raw(YAML_HEAD + "planner: {1: 2, yes: 3}\n")),
    "yaml-binary": (".yaml", _raw(YAML_HEAD + "title: !!binary aGVsbG8=\n")),
    "yaml-python-tag": (".yaml", _raw(YAML_HEAD + "title: !!python/object/apply:os.system ['true']\n")),
    "yaml-two-documents": (".yaml", _raw(YAML_HEAD + "---\nformat_version: 1\n")),
    "yaml-top-level-list": (".yaml", _raw("- 1\n- 2\n")),
    "yaml-empty": (".yaml", _raw("")),
    "json-nan-constants": (".json", _raw('{"format_version": 1, "duration_s": NaN, "time_step_s": -Infinity}')),
    "json-huge-exponent": (".json", _raw('{"format_version": 1, "duration_s": 1e999999}')),
    "json-subnormal": (".json", _raw('{"format_version": 1, "duration_s": 4.9e-324}')),
    "not-utf8": (".yaml", lambda name: "format_version: 1\ntitle: \udcff\n"),
}


def _write_corpus(folder: Path) -> list[Path]:
    paths = []
    for name, change in DOCS.items():
        doc = doc_with(name, change)
        for suffix in (".yaml", ".json"):
            path = folder / f"{name}{suffix}"
            if suffix == ".yaml":
                path.write_text(yaml.safe_dump(doc), encoding="utf-8")
            else:
                path.write_text(json.dumps(doc), encoding="utf-8")
            paths.append(path)
    for name, (suffix, make) in RAW.items():
        path = folder / f"{name}{suffix}"
        path.write_bytes(make(name).encode("utf-8", errors="surrogateescape"))
        paths.append(path)
    fifo = folder / "d9-fifo.yaml"
    os.mkfifo(fifo)
    (folder / "d9-dev-zero.yaml").symlink_to("/dev/zero")
    (folder / "d9-folder.yaml").mkdir()
    big = folder / "d9-too-large.yaml"
    big.write_text(yaml.safe_dump(base_doc()) + "#" * (limits.MAX_FILE_BYTES + 10) + "\n", encoding="utf-8")
    return [*paths, fifo, folder / "d9-dev-zero.yaml", folder / "d9-folder.yaml", big]


def test_the_fuzz_corpus_ends_in_exit_0_or_2_within_the_bounds(tmp_path: Path) -> None:
    files = _write_corpus(tmp_path)
    batch = run_cli("validate", *(p.name for p in files), cwd=tmp_path)
    assert_bounded(batch)
    assert batch.returncode == 2, batch.describe()
    ok = {line.split(":")[0] for line in batch.stdout.splitlines() if line.endswith(": ok")}
    assert ok == set(), ok  # every file of the corpus is a defect class: none may pass
    # run and explain read files exactly as validate does (one loader); a sample of every class's files
    # checks that they too end in exit 2 with the file named (one call per file would take minutes)
    for i, path in enumerate(files[::4] + files[-4:]):
        outcome = run_cli("run" if i % 2 == 0 else "explain", path.name, cwd=tmp_path)
        assert_bounded(outcome, allowed=(2,))
        assert outcome.stderr.startswith("error: ") and path.name in outcome.stderr, outcome.describe()


def test_error_messages_quote_only_a_prefix_of_a_value(tmp_path: Path) -> None:
    doc = doc_with("long-title", set_key("title", "T" * 4000))
    doc["own_ship"]["model"] = "m" * 3000
    (tmp_path / "long-title.yaml").write_text(yaml.safe_dump(doc), encoding="utf-8")
    outcome = run_cli("validate", "long-title.yaml", cwd=tmp_path)
    assert_bounded(outcome, allowed=(2,))
    assert "title" in outcome.stderr and "model" in outcome.stderr
    assert "T" * 100 not in outcome.stderr and "m" * 100 not in outcome.stderr


# The largest files the bounds accept ---------------------------------------------------------------
MAXIMAL = maximal_docs()


@pytest.mark.parametrize("name", list(MAXIMAL))
def test_the_largest_accepted_files_run_and_explain_within_the_bounds(tmp_path: Path, name: str,
                                                                       capsys: pytest.CaptureFixture[str]) -> None:
    doc = MAXIMAL[name]
    size = run_size(parse_scenario(doc, f"{name}.yaml"), build_params(parse_scenario(doc, f"{name}.yaml")))
    assert size.cost_units > 0.5 * limits.MAX_COST_UNITS or size.memory_bytes > 0.5 * limits.MAX_RUN_BYTES
    (tmp_path / f"{name}.yaml").write_text(yaml.safe_dump(doc), encoding="utf-8")
    for command in ("run", "explain"):
        outcome = run_cli(command, f"{name}.yaml", cwd=tmp_path)
        assert_bounded(outcome, allowed=(0,))
        with capsys.disabled():
            print(f"\n{command} {name} (duration {doc['duration_s']:g} s, {size.cost_units:.3g} units, "
                  f"estimated {size.memory_bytes / 1e6:.0f} MB): {outcome.cpu_s:.1f} s CPU, "
                  f"{outcome.max_rss_bytes / 1e6:.0f} MB peak")


# Hypothesis mutations of library scenarios ---------------------------------------------------------
LIBRARY_IDS = sorted(p.stem for p in library_dir().glob("*.yaml"))
ODD_VALUES = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-(10**30), max_value=10**30),
    st.sampled_from([1e308, -1e308, 5e-324, 1e200, 36000.0, 1e-9, 0, -1, 10**400, 3000, "1", True, None, [], {}]),
    st.text(max_size=30),
    st.lists(st.floats(min_value=-1e7, max_value=1e7), max_size=5),
)


def _leaves(node: Any, path: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    if isinstance(node, dict):
        return [path] + [p for k, v in node.items() for p in _leaves(v, (*path, k))]
    if isinstance(node, list):
        return [path] + [p for i, v in enumerate(node) for p in _leaves(v, (*path, i))]
    return [path]


@st.composite
def mutated(draw: st.DrawFn) -> tuple[dict[str, Any], str]:
    scenario_id = draw(st.sampled_from(LIBRARY_IDS))
    doc = yaml.safe_load((library_dir() / f"{scenario_id}.yaml").read_text(encoding="utf-8"))
    doc = copy.deepcopy(doc)
    for _ in range(draw(st.integers(1, 3))):
        paths = [p for p in _leaves(doc) if p]
        path = draw(st.sampled_from(paths))
        parent: Any = doc
        for part in path[:-1]:
            parent = parent[part]
        action = draw(st.sampled_from(["replace", "replace", "delete", "scale", "repeat"]))
        value = parent[path[-1]]
        if action == "delete":
            del parent[path[-1]]
        elif action == "scale" and isinstance(value, int | float) and not isinstance(value, bool):
            parent[path[-1]] = value * draw(st.sampled_from([1e-9, 1e-3, 10.0, 1e3, 1e9, -1.0]))
        elif action == "repeat" and isinstance(value, list) and value:
            parent[path[-1]] = value * draw(st.sampled_from([2, 10, 100]))
        else:
            parent[path[-1]] = draw(ODD_VALUES)
    return doc, draw(st.sampled_from([".yaml", ".json"]))


@settings(max_examples=12, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(case=mutated())
def test_mutated_library_files_end_in_exit_0_or_2_and_validated_ones_run(tmp_path: Path,
                                                                          case: tuple[dict[str, Any], str]) -> None:
    doc, suffix = case
    name = str(doc.get("id")) if isinstance(doc, dict) and isinstance(doc.get("id"), str) else "mutant"
    name = name if name.replace("-", "").isalnum() else "mutant"
    path = tmp_path / f"{name}{suffix}"
    text = yaml.safe_dump(doc) if suffix == ".yaml" else json.dumps(doc)
    path.write_text(text, encoding="utf-8")
    checked = run_cli("validate", path.name, cwd=tmp_path)
    assert_bounded(checked)
    if checked.returncode == 0:
        for command in ("run", "explain"):
            assert_bounded(run_cli(command, path.name, cwd=tmp_path), allowed=(0,))
    else:
        assert_bounded(run_cli("run", path.name, cwd=tmp_path), allowed=(2,))


def test_the_look_ahead_of_an_explanation_is_bounded(tmp_path: Path) -> None:
    outcome = run_cli("explain", BASE_ID, "--limit", "1e12", cwd=tmp_path)
    assert_bounded(outcome, allowed=(2,))
    assert "limit_s" in outcome.stderr and "600" in outcome.stderr, outcome.describe()
