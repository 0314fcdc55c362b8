"""``colav-explain bench`` through the real CLI: the report's structure and its usage errors (no timed assertions)."""

from __future__ import annotations

import json

import pytest

from colav_explain.bench import Case, time_interleaved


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
