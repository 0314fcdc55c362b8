"""Each compiled kernel has one version: whatever arrays a caller hands the planner, the kernels see one type.

numba compiles a kernel once per combination of argument types, and a writable array is another type than a
read-only one (so are another dtype and layout). A caller's writable, float32 or non-contiguous arrays must not
compile the planner again (about a minute of CPU for the rollout): the public functions convert them
(``sim.state.kernel_array``). The truth is numba's own list of each dispatcher's compiled signatures.
"""

from __future__ import annotations

import dataclasses
import json
import os
import pickle
import subprocess
import sys
from pathlib import Path

import numpy as np
from numba.core.registry import CPUDispatcher

from colav_explain.bench import bench_observation
from colav_explain.planner import cost as costs
from colav_explain.planner.encounter import classify
from colav_explain.planner.params import SbmpcParams
from colav_explain.planner.prediction import predict_own
from colav_explain.planner.sbmpc import NOMINAL_MEMORY, plan
from colav_explain.sim.state import Observation, TargetStates, kernel_array

PARAMS = SbmpcParams()
HERE = Path(__file__).resolve().parent
SMALL_CALLEES = {"_rules", "_terms_kernel", "_block_sum"}
"""Small kernels that two compiled callers call with different argument types (a version each, ~1 s to compile)."""


def compiled_signatures() -> dict[str, int]:
    """How many versions each kernel of the package has compiled or loaded in this process."""
    out = {}
    for name, module in list(sys.modules.items()):
        if name.startswith("colav_explain."):
            for attr, value in vars(module).items():
                if isinstance(value, CPUDispatcher):
                    out[f"{name}.{attr}"] = len(value.signatures)
    return out


def unlike(a: np.ndarray, how: str) -> np.ndarray:
    """The values of ``a`` as a caller might hold them: a writable copy, another dtype, or a strided view."""
    if how == "writable":
        return np.array(a)
    if how == "dtype":  # the same values: big-endian floats, 32-bit integers, bytes for flags
        return a.astype({"f": ">f8", "i": np.int32, "b": np.uint8}[a.dtype.kind])
    wide = np.empty((*a.shape, 2), dtype=a.dtype)
    wide[..., 0] = a
    return wide[..., 0]


def calls(observation: Observation, how: str | None) -> list[object]:
    """Every public entry into the kernels with ``observation``'s arrays made ``unlike`` (None: as they are)."""
    def x(a: np.ndarray) -> np.ndarray:
        return a if how is None else unlike(a, how)

    tg = observation.targets
    if how is not None:
        tg = TargetStates(tg.ids, *(x(getattr(tg, f.name)) for f in dataclasses.fields(tg) if f.name != "ids"))
    result = plan(Observation(observation.time_s, observation.own, tg), NOMINAL_MEMORY, PARAMS)
    own = observation.own
    vn, ve = tg.speed_mps * np.cos(tg.course_rad), tg.speed_mps * np.sin(tg.course_rad)
    answered = np.zeros(tg.count, dtype=bool)
    answered[0] = True
    args = (own.north_m, own.east_m, own.course_rad, own.speed_mps, own.leg_index, own.route, own.model,
            x(result.course_offsets_rad), x(result.speed_factors), tg.north_m, tg.east_m, x(vn), x(ve),
            x(result.safe_distance_m), PARAMS)
    first = predict_own(*args, answered=x(answered))
    again = predict_own(*args, answered=x(np.ones(tg.count, dtype=bool)), earlier=pickle.loads(pickle.dumps(first)))
    encounter = classify(own.north_m, own.east_m, own.course_rad, own.speed_mps, tg.north_m, tg.east_m,
                         tg.course_rad, tg.speed_mps, PARAMS)
    m = result.measures
    if how is not None:
        m = dataclasses.replace(m, **{f.name: x(getattr(m, f.name)) for f in dataclasses.fields(m)})
    terms, total = costs.cost_terms(m, x(result.encounter.situation), x(result.course_offsets_rad),
                                    x(result.speed_factors), PARAMS)
    weights = costs.violation_weights(m, x(result.encounter.situation), PARAMS)
    return [result.total_cost, result.chosen_index, result.prediction.nodes, first.nodes, again.nodes,
            again.north_m, encounter.situation, encounter.cpa_m, total, terms["colregs"], weights]


def test_callers_arrays_of_any_kind_run_the_kernels_compiled_once():
    observation = bench_observation(10)  # hazard-only targets too: both rollouts, the per-column measures
    reference = calls(observation, None)
    before = compiled_signatures()
    for how in ("writable", "dtype", "strided"):
        got = calls(observation, how)
        for want, value in zip(reference, got, strict=True):
            np.testing.assert_array_equal(value, want)
        assert compiled_signatures() == before, how


def test_kernel_array_views_without_copying_or_writing():
    a = np.arange(6.0)
    view = kernel_array(a)
    assert not view.flags.writeable and np.shares_memory(view, a) and a.flags.writeable
    frozen = view
    assert kernel_array(frozen) is frozen
    converted = kernel_array(np.arange(4, dtype=np.float32))  # a read-only copy
    assert converted.dtype == np.float64 and not converted.flags.writeable
    strided = kernel_array(np.arange(10.0)[::2])
    assert strided.flags.c_contiguous and list(strided) == [0.0, 2.0, 4.0, 6.0, 8.0]


_FRESH = """
import json
from colav_explain.bench import bench_observation
from test_core_kernel_types import calls, compiled_signatures
for n in (1, 4, 10):  # every target assessed; hazard-only targets (both rollouts, the per-column measures)
    calls(bench_observation(n), None)
print(json.dumps(compiled_signatures()))
"""


def test_a_fresh_process_runs_one_version_of_each_kernel_plan_calls():
    """In a fresh process (no other test's calls), the planner's paths need one version of each kernel."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(HERE), os.environ.get("PYTHONPATH", "")])}
    done = subprocess.run([sys.executable, "-c", _FRESH], env=env, capture_output=True, text=True, check=True)
    counts = json.loads(done.stdout)
    assert counts["colav_explain.planner.sbmpc._plan_kernel"] == 1  # every plan, whoever built its arrays
    # predict_own from Python and both rollouts of a plan inside it: one version (the kernels only the plan's compiled
    # step calls are linked into it, and count no version of their own when it comes from the on-disk cache)
    assert counts["colav_explain.planner.prediction.rollout_kernel"] == 1
    several = {name for name, n in counts.items() if n > 1}
    assert {name.rsplit(".", 1)[1] for name in several} <= SMALL_CALLEES, several
