"""colav-explain: contrastive explanations for an SB-MPC maritime collision-avoidance system.

Data flows one way: scenario → sim → planner → explain → present. The names below are the public API.
"""

from colav_explain.errors import ColavError, InputError, Problem, RequestError, ScenarioError
from colav_explain.pipeline import RunRecord, run_scenario
from colav_explain.planner.params import SbmpcParams
from colav_explain.planner.sbmpc import PlannerMemory, PlanResult, plan
from colav_explain.scenario.library import load as load_scenario

__all__ = [
    "ColavError", "InputError", "PlanResult", "PlannerMemory", "Problem", "RequestError", "RunRecord", "SbmpcParams",
    "ScenarioError", "load_scenario", "plan", "run_scenario",
]
