"""``colav-explain bench`` through the real CLI: the report's structure and its usage errors (no timed assertions)."""

from __future__ import annotations

import json

import pytest


def test_bench_json_has_every_case_with_cpu_and_wall_spreads(cli):
    done = cli("bench", "--repeats", "1", "--cold-repeats", "0", "--json", "-")
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout)
    assert report["setup"]["candidates"] == 39 and report["setup"]["samples"] == 600
    names = [c["name"] for c in report["cases"]]
    assert names[:3] == ["plan(), 1 target (head-on)", "plan(), 4 targets", "plan(), 1005 candidates x 10 targets"]
    assert any(n.startswith("whole run of trial-4") for n in names)
    assert any(n.startswith("one explanation of trial-4") for n in names)
    for case in report["cases"]:
        for clock in ("cpu_ms", "wall_ms"):
            spread = case[clock]
            assert 0.0 < spread["p10"] <= spread["median"] <= spread["p90"]
    assert report["cold_start"] is None


@pytest.mark.parametrize("args", [("--repeats", "0"), ("--cold-repeats", "-1"), ("--repeats", "many")])
def test_bench_rejects_bad_counts_with_exit_code_2(cli, args):
    done = cli("bench", *args)
    assert done.returncode == 2
    assert "Traceback" not in done.stderr and "repeats" in done.stderr
