"""``colav-explain bench --baseline SRC``: this checkout's planner against another's, in alternating fresh processes.

The machine is shared and its speed changes between processes by tens of percent, so two checkouts compare only
as ratios of neighbouring processes. Two untimed processes (one per checkout) first fill each one's numba cache;
then each of ``pairs`` pairs runs one process of the baseline and one of this checkout, the order alternating from
pair to pair. A process times the bench's planner cases (39 candidates, 600 samples; 1 and 4 targets:
``bench.bench_observation``, which the baseline must have too) as CPU time per call of its thread, the median over
``rounds`` rounds of ``calls`` calls, and prints them as JSON. The figure of a case is the median over the pairs of
this checkout's time over the baseline's, with its quartiles; below 1 this checkout is faster.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
from typing import Any

from colav_explain.bench import PACKAGE_ROOT, subprocess_times
from colav_explain.errors import InputError

CASES = ((1, "plan(), 1 target (head-on)"), (4, "plan(), 4 targets"))
"""Target count and name of each case a process times."""

_CHILD = """
import json, statistics, sys, time
from colav_explain.bench import bench_observation
from colav_explain.planner.params import SbmpcParams
from colav_explain.planner.sbmpc import NOMINAL_MEMORY, plan
rounds, calls = int(sys.argv[1]), int(sys.argv[2])
params, out = SbmpcParams(), []
for n in [int(a) for a in sys.argv[3:]]:
    observation = bench_observation(n)
    for _ in range(3):
        plan(observation, NOMINAL_MEMORY, params)
    per_call = []
    for _ in range(rounds):
        c0 = time.thread_time()
        for _ in range(calls):
            plan(observation, NOMINAL_MEMORY, params)
        per_call.append((time.thread_time() - c0) / calls)
    out.append(1000.0 * statistics.median(per_call))
print(json.dumps(out))
"""
"""Run by a fresh interpreter: argv rounds, calls per round, then the target counts; prints each case's median
CPU time per call (ms)."""


def baseline_root(src: str) -> str:
    """The absolute directory holding the baseline's ``colav_explain`` package, or an :class:`InputError`."""
    root = os.path.abspath(src)
    if not os.path.isfile(os.path.join(root, "colav_explain", "bench.py")):
        raise InputError(f"bench: --baseline {src}: expected a directory holding a colav_explain package with "
                         "bench.py (a checkout's src/, e.g. from `git worktree add /tmp/base main`)")
    return root


def _process(root: str, rounds: int, calls: int) -> list[float]:
    """One fresh process of the checkout at ``root``: each case's median CPU time per call (ms)."""
    try:
        _, _, stdout = subprocess_times(["-c", _CHILD, str(rounds), str(calls), *(str(n) for n, _ in CASES)], None,
                                        root)
    except subprocess.CalledProcessError as e:
        last = (e.stderr or "").strip().splitlines()[-1:] or ["no message"]
        raise InputError(f"bench: the planner process of the checkout in {root} failed: {last[0]}") from None
    return [float(x) for x in json.loads(stdout)]


def compare(baseline_src: str, pairs: int = 10, rounds: int = 15, calls: int = 20) -> dict[str, Any]:
    """Time this checkout against the one at ``baseline_src`` (module docstring); a JSON-ready report."""
    base, here = baseline_root(baseline_src), PACKAGE_ROOT
    for root in (base, here):  # untimed: each checkout's kernels compiled or loaded into its cache
        _process(root, 1, 1)
    samples: dict[str, list[list[float]]] = {"baseline": [], "current": []}
    order = []
    for k in range(pairs):
        sides = ("baseline", "current") if k % 2 == 0 else ("current", "baseline")
        order.append(list(sides))
        for side in sides:
            samples[side].append(_process(base if side == "baseline" else here, rounds, calls))
    cases = []
    for c, (_, name) in enumerate(CASES):
        b, h = [s[c] for s in samples["baseline"]], [s[c] for s in samples["current"]]
        ratios = [x / y for x, y in zip(h, b, strict=True)]
        quartiles = statistics.quantiles(ratios, n=4, method="inclusive") if len(ratios) > 1 else [ratios[0]] * 3
        cases.append({"name": name, "baseline_cpu_ms": b, "current_cpu_ms": h,
                      "ratio_median": statistics.median(ratios), "ratio_quartiles": [quartiles[0], quartiles[2]]})
    return {"baseline": base, "current": here, "pairs": pairs, "rounds": rounds, "calls": calls, "order": order,
            "cases": cases}


def format_comparison(report: dict[str, Any]) -> str:
    """The comparison as plain text: one line per case."""
    lines = [f"this checkout ({report['current']}) against the baseline ({report['baseline']}): {report['pairs']} "
             f"pairs of fresh processes, alternating; CPU time per call, ms (median of {report['rounds']} rounds of "
             f"{report['calls']} calls per process)"]
    for c in report["cases"]:
        lo, hi = c["ratio_quartiles"]
        lines.append(f"  {c['name']}: baseline {statistics.median(c['baseline_cpu_ms']):.3g}, this checkout "
                     f"{statistics.median(c['current_cpu_ms']):.3g}; ratio (this / baseline, per pair) median "
                     f"{c['ratio_median']:.3f} [quartiles {lo:.3f}, {hi:.3f}]")
    return "\n".join(lines)
