"""Golden explanations of the paper's four trials (JSON and text), reviewed by hand for seamanship.

Regenerate after an intended change with ``COLAV_EXPLAIN_UPDATE_GOLDEN=1 pytest tests/explain/test_golden.py``
and read the diff of ``tests/golden/*.txt`` before committing it.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import pytest

from colav_explain.explain.api import explain_run
from colav_explain.pipeline import run_scenario
from colav_explain.present.explanation_json import explanation_dict
from colav_explain.scenario.library import load

GOLDEN = Path(__file__).resolve().parents[1] / "golden"
TRIALS = ("trial-1-head-on", "trial-2-crossing", "trial-3-two-head-on", "trial-4-crossing-give-way-and-stand-on")
UPDATE = bool(os.environ.get("COLAV_EXPLAIN_UPDATE_GOLDEN"))


def assert_same(actual: object, expected: object, path: str = "$") -> None:
    """Exact for strings, booleans and structure; floats to a relative 1e-9."""
    if isinstance(expected, float) or isinstance(actual, float):
        assert isinstance(actual, int | float) and math.isclose(actual, expected, rel_tol=1e-9, abs_tol=1e-9), path
    elif isinstance(expected, dict):
        assert isinstance(actual, dict) and actual.keys() == expected.keys(), path
        for key in expected:
            assert_same(actual[key], expected[key], f"{path}.{key}")
    elif isinstance(expected, list):
        assert isinstance(actual, list) and len(actual) == len(expected), path
        for i, (a, b) in enumerate(zip(actual, expected, strict=True)):
            assert_same(a, b, f"{path}[{i}]")
    else:
        assert actual == expected, path


@pytest.mark.parametrize("sid", TRIALS)
def test_trial_explanations_match_the_reviewed_golden_files(sid):
    doc = json.loads(json.dumps(explanation_dict(explain_run(run_scenario(load(sid)), at_time_s=0.0))))
    text = doc["text"]
    json_path, text_path = GOLDEN / f"{sid}.json", GOLDEN / f"{sid}.txt"
    if UPDATE:
        json_path.write_text(json.dumps(doc, indent=1) + "\n", encoding="utf-8")
        text_path.write_text(text + "\n", encoding="utf-8")
    assert text + "\n" == text_path.read_text(encoding="utf-8")
    assert_same(doc, json.loads(json_path.read_text(encoding="utf-8")))
