"""What a scenario's run is set up with: its planner parameters, checked against what the run may cost.

Kept apart from :mod:`.pipeline` (the closed loop) so that validating a scenario imports no compiled kernel.
"""

from __future__ import annotations

import math

from colav_explain.errors import Problem, ScenarioError
from colav_explain.planner.defaults import params_for
from colav_explain.planner.params import SbmpcParams
from colav_explain.scenario.limits import RunSize, cost_problems
from colav_explain.scenario.model import Scenario
from colav_explain.sim.vessels import get_model


def build_params(scenario: Scenario) -> SbmpcParams:
    """Planner defaults for the own ship (``defaults.params_for``) with the scenario's ``planner`` overrides.

    Also checks what only the simulation knows (the vessel model id) and the run's estimated time and
    memory (``scenario.limits``), so that a scenario this accepts runs, within the stated budget.
    """
    model = get_model(scenario.own_ship.model, scenario.source)
    params = params_for(model, scenario.own_ship.route.speed_mps).replace(scenario.planner, scenario.source)
    ratio = params.period_s / scenario.time_step_s
    if abs(ratio - round(ratio)) > 1e-9:
        raise ScenarioError(Problem(scenario.source, "time_step_s",
                                    f"expected a time step that divides the planner period "
                                    f"({params.period_s:g} s), got {scenario.time_step_s:g} s"))
    problems = cost_problems(run_size(scenario, params), scenario.source)
    if problems:
        raise ScenarioError(problems)
    return params


def run_size(scenario: Scenario, params: SbmpcParams) -> RunSize:
    """The sizes that set the cost of running ``scenario`` with ``params``."""
    return RunSize(plans=int(scenario.duration_s // params.period_s) + 1,
                   candidates=len(params.course_offsets_rad) * len(params.speed_factors),
                   samples=params.n_samples, rollout_steps=math.ceil(params.horizon_s / params.prediction_step_s),
                   targets=len(scenario.targets), steps=round(scenario.duration_s / scenario.time_step_s))
