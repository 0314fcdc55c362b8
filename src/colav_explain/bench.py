"""``colav-explain bench``: planner, closed-loop and explanation timings, and the cold start of a fresh process.

Every case reports CPU time of the calling thread (``time.thread_time``) and wall time (``time.perf_counter``)
per call: median, 10th and 90th percentile over the repeats, the cases' calls interleaved in rounds
(:func:`time_interleaved`). The planner cases mirror the reference timing of
colav-simulator's Python SB-MPC (``shared/reference/sbmpc.md`` §12): own ship at the origin heading north at
7 m/s; (a) one head-on target at (900, 0) m with velocity (−7, 0) m/s; (b) four targets; our horizon is 600
samples (300 s at 0.5 s), ten times the reference's 60. A dense decision space (201 course offsets × 5 speed
factors against 10 targets) shows what the compiled kernels make practical. The cold start runs fresh Python
processes (median, p10 and p90 over ``--cold-repeats`` of each): the first plan with the compiled kernels cached
(warm, after untimed processes that fill the cache) and with an empty numba cache (a new temporary
``NUMBA_CACHE_DIR``, so every kernel compiles), and ``colav-explain run trial-1-head-on`` as from a shell, then
its steps one by one (imports by package, numba's set-up, kernel loads, the run, interpreter start and exit).
"""

from __future__ import annotations

import json
import math
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from typing import Any

import numba
import numpy
from numba.core.dispatcher import Dispatcher

from colav_explain.explain.api import explain_run
from colav_explain.pipeline import run_scenario
from colav_explain.planner.params import SbmpcParams
from colav_explain.planner.sbmpc import NOMINAL_MEMORY, plan
from colav_explain.scenario.library import load
from colav_explain.sim.guidance import RouteGeometry
from colav_explain.sim.state import Observation, OwnShipState, TargetStates
from colav_explain.sim.vessels import TELEMETRON

_CASE_A = [(900.0, 0.0, -7.0, 0.0)]
_CASE_B = [(900.0, 20.0, -6.0, 0.0), (500.0, 500.0, 0.0, -6.0), (300.0, -10.0, 2.0, 0.0), (600.0, -600.0, 0.0, 6.0)]
_DENSE_TARGETS = [(r * math.cos(b), r * math.sin(b), -6.0 * math.cos(b), -6.0 * math.sin(b))
                  for r, b in ((400.0 + 90.0 * i, math.radians(-80.0 + 17.0 * i)) for i in range(10))]
"""Ten targets on bearings −80°…+73° at 400–1210 m, each heading at the own ship's start point at 6 m/s."""
_DENSE_PARAMS = SbmpcParams(course_offsets_rad=tuple(math.radians(tenths / 10.0) for tenths in range(-900, 901, 9)),
                            speed_factors=(1.0, 0.75, 0.5, 0.25, 0.0))
"""1 005 candidates: course offsets −90°…+90° in 0.9° steps × five speed factors."""

_FIRST_PLAN = """
import json, time
w0, c0 = time.perf_counter(), time.process_time()
import numba
wn, cn = time.perf_counter(), time.process_time()
from colav_explain.planner.params import SbmpcParams
from colav_explain.planner.sbmpc import NOMINAL_MEMORY, plan
w1, c1 = time.perf_counter(), time.process_time()
from colav_explain.bench import bench_observation, kernel_cache_use
observation, params = bench_observation(1), SbmpcParams()
w2, c2 = time.perf_counter(), time.process_time()
plan(observation, NOMINAL_MEMORY, params)
w3, c3 = time.perf_counter(), time.process_time()
loaded, compiled = kernel_cache_use()
print(json.dumps({"numba_import_wall_s": wn - w0, "numba_import_cpu_s": cn - c0, "import_wall_s": w1 - w0,
                  "import_cpu_s": c1 - c0, "first_plan_wall_s": w3 - w2, "first_plan_cpu_s": c3 - c2,
                  "kernels_loaded": loaded, "kernels_compiled": compiled}))
"""
"""Run by a fresh interpreter: the time to import numba, then the planner (numba included), then its first plan
(the bench's own imports and the observation are set up outside the timed spans), and how many kernels that plan
loaded from the on-disk cache or compiled."""
_RUN_TRIAL_1 = ["-m", "colav_explain", "run", "trial-1-head-on"]
"""``colav-explain run trial-1-head-on`` as a shell would start it."""
_RUN_PARTS = """
import json, time
marks = [(time.perf_counter(), time.process_time())]
def mark():
    marks.append((time.perf_counter(), time.process_time()))
from colav_explain.cli import start_as_program
start_as_program()
import numpy
mark()
import pydantic, yaml
mark()
import numba
mark()
from colav_explain.pipeline import initial_state, run_scenario
from colav_explain.scenario.library import load
from colav_explain.summary import run_summary
mark()
scenario = load("trial-1-head-on")
mark()
initial_state(scenario)
mark()
run = run_scenario(scenario)
mark()
run_scenario(scenario)
mark()
text = run_summary(run)
mark()
from colav_explain.bench import kernel_cache_use
loaded, compiled = kernel_cache_use()
parts = ("import_numpy", "import_pydantic_yaml", "import_numba", "import_package", "load_scenario", "kernel_setup",
         "run", "run_again", "summary")
out = {"in_process_wall_s": marks[-1][0] - marks[0][0], "in_process_cpu_s": marks[-1][1] - marks[0][1]}
for name, (w0, c0), (w1, c1) in zip(parts, marks, marks[1:]):
    out[f"{name}_wall_s"], out[f"{name}_cpu_s"] = w1 - w0, c1 - c0
print(json.dumps({**out, "kernels_loaded": loaded, "kernels_compiled": compiled}))
"""
"""Run by a fresh interpreter with the command's process settings: the steps of ``run trial-1-head-on`` one by one
(imports by package, reading the scenario, numba's set-up on the first cached kernel, the run with the loads of the
other kernels, the same run again with every kernel loaded, the summary), each timed."""


@dataclass(frozen=True, slots=True)
class Timing:
    """One benchmark case: per-call CPU and wall times in milliseconds over ``repeats`` calls."""

    name: str
    repeats: int
    cpu_ms: tuple[float, float, float]
    """(median, p10, p90) of CPU time."""
    wall_ms: tuple[float, float, float]
    """(median, p10, p90) of wall time."""

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON types."""
        return {"name": self.name, "repeats": self.repeats,
                "cpu_ms": dict(zip(("median", "p10", "p90"), self.cpu_ms, strict=True)),
                "wall_ms": dict(zip(("median", "p10", "p90"), self.wall_ms, strict=True))}


def bench_observation(n_targets: int) -> Observation:
    """The bench's own ship on a straight route north with 1 (head-on), 4 or 10 (dense case) targets."""
    targets = {1: _CASE_A, 4: _CASE_B, 10: _DENSE_TARGETS}[n_targets]
    route = RouteGeometry.from_waypoints(((0.0, 0.0), (10000.0, 0.0)), 7.0, TELEMETRON.lookahead_m,
                                         TELEMETRON.acceptance_radius_m)
    own = OwnShipState(0.0, 0.0, 0.0, 7.0, 0, route, TELEMETRON)
    ts = TargetStates.build(tuple(f"TS{i + 1}" for i in range(len(targets))), [t[0] for t in targets],
                            [t[1] for t in targets], [math.atan2(t[3], t[2]) for t in targets],
                            [math.hypot(t[2], t[3]) for t in targets], [10.0] * len(targets), [3.0] * len(targets))
    return Observation(0.0, own, ts)


def _spread(values_s: list[float], scale: float = 1000.0) -> tuple[float, float, float]:
    """(median, p10, p90), in milliseconds by default (``scale=1``: seconds)."""
    ms = sorted(scale * v for v in values_s)
    if len(ms) == 1:
        return ms[0], ms[0], ms[0]
    deciles = statistics.quantiles(ms, n=10, method="inclusive")
    return statistics.median(ms), deciles[0], deciles[-1]


def kernel_cache_use() -> tuple[int, int]:
    """How many kernel signatures this process has so far loaded from numba's on-disk cache, and compiled."""
    kernels = {id(v): v for name, module in list(sys.modules.items()) if name.startswith("colav_explain.")
               for v in vars(module).values() if isinstance(v, Dispatcher)}
    return (sum(sum(k.stats.cache_hits.values()) for k in kernels.values()),
            sum(sum(k.stats.cache_misses.values()) for k in kernels.values()))


@dataclass(frozen=True, slots=True)
class Case:
    """A benchmark case before it is timed: ``repeats`` timed calls of ``fn`` after ``warmup`` untimed ones."""

    name: str
    fn: Callable[[], object]
    repeats: int
    warmup: int = 3


def time_interleaved(cases: list[Case]) -> list[Timing]:
    """Time the cases' calls in rounds, each case's calls spread evenly over the rounds, after every warm-up.

    The machine is shared and its speed changes within a minute: interleaved, a slow spell falls on every case
    alike instead of on the one whose block of calls it met, so the figures of one run compare with each other.
    Round r of R (R the largest ``repeats``) times ⌊(r + 1) n / R⌋ − ⌊r n / R⌋ calls of a case of n repeats: every
    case gets exactly its n calls.
    """
    for case in cases:
        for _ in range(case.warmup):
            case.fn()
    rounds = max(case.repeats for case in cases)
    samples: list[tuple[list[float], list[float]]] = [([], []) for _ in cases]
    for r in range(rounds):
        for case, (cpu, wall) in zip(cases, samples, strict=True):
            for _ in range((r + 1) * case.repeats // rounds - r * case.repeats // rounds):
                c0, w0 = time.thread_time(), time.perf_counter()
                case.fn()
                c1, w1 = time.thread_time(), time.perf_counter()
                cpu.append(c1 - c0)
                wall.append(w1 - w0)
    return [Timing(case.name, case.repeats, _spread(cpu), _spread(wall))
            for case, (cpu, wall) in zip(cases, samples, strict=True)]


PACKAGE_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
"""The directory holding this ``colav_explain`` package (a checkout's ``src/``)."""


def subprocess_times(args: list[str], cache_dir: str | None,
                     package_root: str | None = None) -> tuple[float, float, str]:
    """Run a fresh interpreter with a package on its path; its wall and CPU time (s) and standard output.

    The package is this one, or the one in ``package_root`` (the directory holding ``colav_explain``). As a shell
    starts it: Python's bytecode cache on even where ``PYTHONDONTWRITEBYTECODE`` is set here (with it, every process
    would compile each of the package's modules from source again, ~0.3 s).
    """
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    package_root = package_root or PACKAGE_ROOT
    env["PYTHONPATH"] = os.pathsep.join(p for p in (package_root, env.get("PYTHONPATH")) if p)
    if cache_dir is not None:
        env["NUMBA_CACHE_DIR"] = cache_dir
    before, start = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter()
    done = subprocess.run([sys.executable, *args], env=env, capture_output=True, text=True, check=True)
    wall, after = time.perf_counter() - start, resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime
    return wall, cpu, done.stdout


def _figures(samples: list[dict[str, float]]) -> dict[str, Any]:
    """Each timed figure of fresh processes as (median, p10, p90) in seconds; the kernel counts per process."""
    out: dict[str, Any] = {"repeats": len(samples)}
    for key in samples[0]:
        values = [s[key] for s in samples]
        out[key] = values if key.startswith("kernels_") else dict(
            zip(("median", "p10", "p90"), _spread(values, scale=1.0), strict=True))
    return out


def cold_start(repeats: int) -> dict[str, Any]:
    """Fresh processes, ``repeats`` of each: first plan (warm and empty kernel cache), ``run trial-1-head-on``.

    Two untimed processes (a first plan and the run) fill the cache first, so that the warm figures load every
    kernel even right after a source change; each empty-cache process gets its own new ``NUMBA_CACHE_DIR``.
    The kernel counts of each process say which it was.
    """
    subprocess_times(["-c", _FIRST_PLAN], None)
    subprocess_times(_RUN_TRIAL_1, None)
    out: dict[str, Any] = {}
    for label, empty in (("warm_cache", False), ("empty_cache", True)):
        samples = []
        for _ in range(repeats):
            with tempfile.TemporaryDirectory(prefix="colav-numba-") as tmp:
                wall, cpu, stdout = subprocess_times(["-c", _FIRST_PLAN], tmp if empty else None)
            samples.append({"process_wall_s": wall, "process_cpu_s": cpu, **json.loads(stdout)})
        out[label] = _figures(samples)
    runs = [subprocess_times(_RUN_TRIAL_1, None)[:2] for _ in range(repeats)]
    out["run_trial_1"] = _figures([{"process_wall_s": wall, "process_cpu_s": cpu} for wall, cpu in runs])
    samples = []
    for _ in range(repeats):
        wall, cpu, stdout = subprocess_times(["-c", _RUN_PARTS], None)
        parts = json.loads(stdout)
        samples.append({"start_and_exit_wall_s": wall - parts["in_process_wall_s"],
                        "start_and_exit_cpu_s": cpu - parts["in_process_cpu_s"], **parts})
    out["run_trial_1_parts"] = _figures(samples)
    return out


def run_benchmarks(repeats: int = 50, cold_repeats: int = 3) -> dict[str, Any]:
    """Run every benchmark; a JSON-ready report (see :func:`format_report`)."""
    params = SbmpcParams()
    load_before = os.getloadavg()[0]
    cases = [Case(f"plan(), {name}", partial(plan, bench_observation(n), NOMINAL_MEMORY, params), repeats)
             for n, name in ((1, "1 target (head-on)"), (4, "4 targets"))]
    dense = bench_observation(10)
    n_dense = len(_DENSE_PARAMS.course_offsets_rad) * len(_DENSE_PARAMS.speed_factors)
    cases.append(Case(f"plan(), {n_dense} candidates x 10 targets", partial(plan, dense, NOMINAL_MEMORY, _DENSE_PARAMS),
                      max(repeats // 5, 3), warmup=1))
    scenario = load("trial-4-crossing-give-way-and-stand-on")
    small = max(repeats // 10, 3)
    run = run_scenario(scenario)
    cases.append(Case(f"whole run of {scenario.id} ({scenario.duration_s:g} s, {len(run.plans)} plans)",
                      lambda: run_scenario(scenario), small, warmup=1))
    point = explain_run(run, at_time_s=0.0)
    cases.append(Case(f"one explanation of {scenario.id} from t = 0 (look-ahead to t = {point.decision_time_s:g} s, "
                      "both foils)", lambda: explain_run(run, at_time_s=0.0), small, warmup=1))
    timings = time_interleaved(cases)
    return {
        "setup": {"candidates": len(params.course_offsets_rad) * len(params.speed_factors),
                  "samples": params.n_samples, "sample_step_s": params.sample_step_s,
                  "prediction_step_s": params.prediction_step_s, "python": sys.version.split()[0],
                  "numpy": numpy.__version__, "numba": numba.__version__, "cpus": os.cpu_count()},
        "cases": [t.to_dict() for t in timings],
        "cold_start": cold_start(cold_repeats) if cold_repeats > 0 else None,
        "load_average_1min": {"start": load_before, "end": os.getloadavg()[0]},
    }


def format_report(report: dict[str, Any]) -> str:
    """The report as plain text: one line per case, CPU time first."""
    s = report["setup"]
    lines = [f"planner: {s['candidates']} candidates, {s['samples']}-sample horizon at {s['sample_step_s']:g} s, "
             f"rollouts integrated every {s['prediction_step_s']:g} s (Python {s['python']}, numpy {s['numpy']}, "
             f"numba {s['numba']}, {s['cpus']} CPUs)",
             f"load average (1 min) {report['load_average_1min']['start']:.1f} at the start and "
             f"{report['load_average_1min']['end']:.1f} at the end, on {s['cpus']} CPUs",
             "per call, ms: CPU time (this thread) median [p10, p90] | wall time median [p10, p90]"]
    for c in report["cases"]:
        cpu, wall = c["cpu_ms"], c["wall_ms"]
        lines.append(f"  {c['name']}: CPU {cpu['median']:.3g} [{cpu['p10']:.3g}, {cpu['p90']:.3g}] | "
                     f"wall {wall['median']:.3g} [{wall['p10']:.3g}, {wall['p90']:.3g}]  (n = {c['repeats']})")
    cold = report["cold_start"]
    if cold is not None:
        lines.append("cold start of fresh processes, s: median [p10, p90] of wall time (CPU time median)")
        for label in ("warm_cache", "empty_cache"):
            x = cold[label]
            lines.append(f"  {label.replace('_', ' ')} (n = {x['repeats']}): first plan {_secs(x, 'first_plan')}; "
                         f"import numba {_secs(x, 'numba_import')}, the planner with numba {_secs(x, 'import')}; "
                         f"whole process {_secs(x, 'process')}; kernels per process loaded from the cache "
                         f"{_counts(x['kernels_loaded'])}, compiled {_counts(x['kernels_compiled'])}")
        x = cold["run_trial_1"]
        lines.append(f"  colav-explain run trial-1-head-on, whole process, warm cache (n = {x['repeats']}): "
                     f"{_secs(x, 'process')}")
        x = cold["run_trial_1_parts"]
        lines.append(f"  its steps one by one (n = {x['repeats']}): import numpy {_secs(x, 'import_numpy')}, pydantic "
                     f"and yaml {_secs(x, 'import_pydantic_yaml')}, numba {_secs(x, 'import_numba')}, the package "
                     f"{_secs(x, 'import_package')}; read the scenario {_secs(x, 'load_scenario')}; numba's set-up on "
                     f"the first cached kernel {_secs(x, 'kernel_setup')}; the run {_secs(x, 'run')} (loading "
                     f"{_counts(x['kernels_loaded'])} kernels in all), the same run again {_secs(x, 'run_again')}; "
                     f"summary {_secs(x, 'summary')}; interpreter start and exit {_secs(x, 'start_and_exit')}")
    return "\n".join(lines)


def _secs(figures: dict[str, Any], name: str) -> str:
    """``median [p10, p90] (CPU median)`` of one cold-start figure, in seconds."""
    wall, cpu = figures[f"{name}_wall_s"], figures[f"{name}_cpu_s"]
    return f"{wall['median']:.3f} [{wall['p10']:.3f}, {wall['p90']:.3f}] ({cpu['median']:.3f})"


def _counts(values: list[int]) -> str:
    """One count, or its range over the processes."""
    return str(values[0]) if min(values) == max(values) else f"{min(values)}–{max(values)}"
