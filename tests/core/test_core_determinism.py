"""Determinism: the same scenario gives byte-identical run documents, in-process and through the real CLI."""

from __future__ import annotations

import json
import math

from colav_explain.pipeline import run_scenario
from colav_explain.planner.cost import COST_NAMES
from colav_explain.present.serialize import dumps, run_dict


def test_same_scenario_twice_gives_byte_identical_json(scenario_by_id, run_by_id):
    a = dumps(run_dict(run_by_id("trial-1-head-on")))
    b = dumps(run_dict(run_scenario(scenario_by_id("trial-1-head-on"))))
    assert a == b
    assert len(a) > 10_000


def test_run_document_is_strict_json_and_keeps_the_exact_sum(run_by_id):
    text = dumps(run_dict(run_by_id("trial-2-crossing")))
    doc = json.loads(text, parse_constant=lambda c: (_ for _ in ()).throw(ValueError(c)))  # no NaN/Infinity
    assert doc["scenario_id"] == "trial-2-crossing"
    assert len(doc["plans"]) == len(run_by_id("trial-2-crossing").plans)
    for plan in doc["plans"]:
        totals = [c["total_cost"] for c in plan["candidates"]]
        assert plan["candidates"][plan["chosen_index"]]["total_cost"] == min(totals)
        for c in plan["candidates"]:
            acc = 0.0
            for name in COST_NAMES:
                acc = acc + c["costs"][name]
            assert c["total_cost"] == acc  # floats survive JSON exactly, so the sum is still exact
    m = doc["metrics"]["min_separation_m"]["TS1"]
    assert math.isfinite(m) and m > 0


def test_cli_run_json_twice_gives_identical_files(cli, tmp_path, run_by_id):
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    r1 = cli("run", "trial-1-head-on", "--json", str(a))
    r2 = cli("run", "trial-1-head-on", "--json", str(b))
    assert r1.returncode == 0, r1.stderr
    assert r2.returncode == 0, r2.stderr
    assert a.read_bytes() == b.read_bytes()
    assert r1.stdout == r2.stdout
    assert "trial-1-head-on" in r1.stdout and "minimum separation" in r1.stdout
    # and the file is the in-process document (plus a final newline)
    assert a.read_text(encoding="utf-8") == dumps(run_dict(run_by_id("trial-1-head-on"))) + "\n"

