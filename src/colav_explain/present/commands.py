"""What ``colav-explain explain`` and ``colav-explain ask`` print and write (text and document)."""

from __future__ import annotations

from typing import Any

from colav_explain.errors import Problem, RequestError
from colav_explain.explain.ahead import DEFAULT_LIMIT_S
from colav_explain.explain.api import ask_run, explain_run
from colav_explain.explain.foils import characteristic_spec, parse_candidate_text
from colav_explain.pipeline import run_scenario
from colav_explain.present.explanation_json import explanation_dict
from colav_explain.scenario.library import load


def explain_command(scenario: str, at_time_s: float = 0.0, alternative: str | None = None, foil: str | None = None,
                    horizon_s: float = DEFAULT_LIMIT_S) -> tuple[str, dict[str, Any]]:
    """What ``colav-explain explain`` prints and writes."""
    if alternative is not None:
        characteristic_spec(alternative, "--alternative")
    spec = parse_candidate_text(foil) if foil is not None else None
    run = run_scenario(load(scenario))
    doc = explanation_dict(explain_run(run, at_time_s, spec, horizon_s, alternative=alternative))
    return doc["text"], doc


def ask_command(scenario: str, question: str, at_time_s: float = 0.0) -> tuple[str, dict[str, Any]]:
    """What ``colav-explain ask`` prints and writes."""
    if not question.strip():
        raise RequestError(Problem("<question>", "", "expected a question, e.g. \"why not turn to port?\""))
    run = run_scenario(load(scenario))
    doc = explanation_dict(ask_run(run, question, at_time_s))
    return doc["text"], doc
