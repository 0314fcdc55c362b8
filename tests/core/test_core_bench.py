"""``colav-explain bench`` through the real CLI: the report's structure and its usage errors (no timed assertions)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from colav_explain.bench import Case, time_interleaved
from colav_explain.bench_compare import compare, format_comparison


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


def test_the_cases_calls_are_interleaved_in_rounds_and_each_gets_its_repeats():
    calls: list[str] = []
    cases = [Case(name, lambda name=name: calls.append(name), repeats, warmup)
             for name, repeats, warmup in (("a", 50, 3), ("b", 10, 1), ("c", 5, 0), ("d", 50, 0))]
    timings = time_interleaved(cases)
    warm, timed = calls[:4], calls[4:]
    assert warm == ["a", "a", "a", "b"]
    assert [t.repeats for t in timings] == [50, 10, 5, 50] and [t.name for t in timings] == ["a", "b", "c", "d"]
    assert {n: timed.count(n) for n in "abcd"} == {"a": 50, "b": 10, "c": 5, "d": 50}
    # spread over the rounds: each tenth of the timed calls holds a tenth of "b"'s and of "a"'s
    tenth = len(timed) // 10
    for k in range(10):
        part = timed[k * tenth:(k + 1) * tenth]
        assert 4 <= part.count("a") <= 6 and part.count("b") in (0, 1, 2)
    assert timed.index("c") < len(timed) // 5 and max(i for i, n in enumerate(timed) if n == "c") > len(timed) * 4 // 5


SRC = str(Path(__file__).resolve().parents[2] / "src")


def test_a_baseline_comparison_alternates_fresh_processes_and_reports_ratios_per_pair():
    report = compare(SRC, pairs=3, rounds=2, calls=2)  # this checkout against itself: the report's arithmetic
    assert report["baseline"] == report["current"] == SRC and report["pairs"] == 3
    assert report["order"] == [["baseline", "current"], ["current", "baseline"], ["baseline", "current"]]
    assert [c["name"] for c in report["cases"]] == ["plan(), 1 target (head-on)", "plan(), 4 targets"]
    for case in report["cases"]:
        base, here = case["baseline_cpu_ms"], case["current_cpu_ms"]
        assert len(base) == len(here) == 3 and min(base + here) > 0.0
        ratios = sorted(h / b for h, b in zip(here, base, strict=True))
        assert case["ratio_median"] == ratios[1]
        low, high = case["ratio_quartiles"]
        assert ratios[0] <= low <= case["ratio_median"] <= high <= ratios[2]
    text = format_comparison(report)
    assert text.count("ratio (this / baseline, per pair) median") == 2 and "3 pairs" in text


def test_a_baseline_that_is_no_checkout_or_fails_is_a_usage_error(cli, tmp_path):
    done = cli("bench", "--baseline", str(tmp_path))
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert f"--baseline {tmp_path}: expected a directory holding a colav_explain package" in done.stderr
    package = tmp_path / "colav_explain"
    package.mkdir()
    (package / "__init__.py").write_text("raise SystemExit('this baseline is broken')\n")
    (package / "bench.py").write_text("")
    done = cli("bench", "--baseline", str(tmp_path), "--pairs", "1")
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert f"the planner process of the checkout in {tmp_path} failed: this baseline is broken" in done.stderr
    done = cli("bench", "--baseline", SRC, "--pairs", "0")
    assert done.returncode == 2 and "--pairs >= 1" in done.stderr
