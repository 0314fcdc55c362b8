"""colav-explain: contrastive explanations for an SB-MPC maritime collision-avoidance system.

Data flows one way: scenario → sim → planner → explain → present. The names below are the public API. They
are imported on first use (PEP 562), so that importing any part of the package (the command line, the error
types, the scenario reader) does not import the planner and its compiled kernels (numba) unless it needs them.
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING, Any

from colav_explain.errors import ColavError, InputError, Problem, RequestError, ScenarioError

if TYPE_CHECKING:
    from colav_explain.pipeline import RunRecord, run_scenario
    from colav_explain.planner.params import SbmpcParams
    from colav_explain.planner.sbmpc import PlannerMemory, PlanResult, plan
    from colav_explain.scenario.library import load as load_scenario

_LAZY = {"RunRecord": "pipeline", "run_scenario": "pipeline", "SbmpcParams": "planner.params",
         "PlannerMemory": "planner.sbmpc", "PlanResult": "planner.sbmpc", "plan": "planner.sbmpc",
         "load_scenario": "scenario.library:load"}
"""Public name → the module that defines it (``module:name`` where it is named otherwise there)."""

__all__ = [
    "ColavError", "InputError", "PlanResult", "PlannerMemory", "Problem", "RequestError", "RunRecord", "SbmpcParams",
    "ScenarioError", "load_scenario", "plan", "run_scenario",
]


def __getattr__(name: str) -> Any:
    """Import a public name of :data:`_LAZY` on first use (and keep it, so that this runs once per name)."""
    if name not in _LAZY:
        raise AttributeError(f"module 'colav_explain' has no attribute {name!r}")
    module, _, attribute = _LAZY[name].partition(":")
    value = getattr(import_module(f"colav_explain.{module}"), attribute or name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    """The module's names with the public ones not imported yet."""
    return sorted(set(globals()) | set(__all__))
