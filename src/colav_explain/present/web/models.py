"""Request bodies of the JSON API: strict (unknown keys refused), every number range-checked."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field

from colav_explain.present.web.runs import SCENARIO_ID, UPLOAD_NAME
from colav_explain.present.web.study import DEFAULT_TRIALS

ScenarioId = Annotated[str, Field(pattern=SCENARIO_ID, description="library or uploaded scenario id")]
TargetId = Annotated[str, Field(min_length=1, max_length=100)]
TimeS = Annotated[float, Field(ge=0.0, le=1e6, allow_inf_nan=False, description="seconds since the run's start")]
Rating = Annotated[int, Field(ge=0, le=10, description="0 = bad, 5 = neutral, 10 = good")]
FreeText = Annotated[str, Field(max_length=5000)]
Characteristic = Literal["port-turn", "starboard-turn", "reduced-speed", "closer-to-route", "farther-from-route"]


class _Body(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class NominalFoil(_Body):
    """The autopilot's references (no offset)."""

    kind: Literal["nominal"]


class CharacteristicFoil(_Body):
    """The cheapest candidate with a maneuver characteristic (the paper's Table II)."""

    kind: Literal["characteristic"]
    characteristic: Characteristic


class CandidateFoil(_Body):
    """One candidate of the grid: a course offset and a speed factor."""

    kind: Literal["candidate"]
    course_offset_deg: Annotated[float, Field(ge=-180.0, le=180.0, allow_inf_nan=False)]
    speed_factor: Annotated[float, Field(ge=0.0, le=2.0, allow_inf_nan=False)]


class TargetFoil(_Body):
    """The cheapest candidate with a larger, earlier or later CPA to a target, or passing astern/ahead of it."""

    kind: Literal["larger-cpa", "earlier-cpa", "later-cpa", "pass-astern", "pass-ahead"]
    target: TargetId


Foil = Annotated[NominalFoil | CharacteristicFoil | CandidateFoil | TargetFoil, Field(discriminator="kind")]


class ExplainRequest(_Body):
    """Explain the next decision point at or after ``at_time_s``."""

    scenario_id: ScenarioId
    at_time_s: TimeS = 0.0
    foil: Foil | None = Field(None, description="none: the nominal and the suggested characteristic's alternative")
    alternative: Characteristic | None = Field(None, description="characteristic of the alternative (default: "
                                                                  "suggested for the situation)")
    limit_s: Annotated[float, Field(gt=0.0, le=600.0, allow_inf_nan=False)] = 120.0


class AskRequest(_Body):
    """A question in words about the next decision point, e.g. "why not turn to port?"."""

    scenario_id: ScenarioId
    at_time_s: TimeS = 0.0
    question: Annotated[str, Field(min_length=1, max_length=500)]


class ScenarioUpload(_Body):
    """A scenario file's name and text (YAML or JSON, by the name's suffix)."""

    filename: Annotated[str, Field(min_length=1, max_length=205, pattern=UPLOAD_NAME,
                                   description="a bare file name ending in .yaml, .yml or .json")]
    text: Annotated[str, Field(max_length=500_000)]


class DecisionRequest(_Body):
    """The supervisor's answer to a proposed maneuver."""

    scenario_id: ScenarioId
    decision_time_s: TimeS
    decision: Literal["accept", "decline"]
    at_time_s: TimeS | None = Field(None, description="playback time when the answer was given")
    client_id: Annotated[str, Field(pattern=r"^[A-Za-z0-9_-]{1,64}$")] | None = None
    characteristic: Characteristic | None = None
    foil: Foil | None = Field(None, description="the requested foil shown when deciding, if any")
    comment: FreeText | None = None


class SessionRequest(_Body):
    """Start a study session."""

    participant: Annotated[str, Field(min_length=1, max_length=100)]
    trials: Annotated[list[ScenarioId], Field(min_length=1, max_length=20)] = list(DEFAULT_TRIALS)


class TrialRequest(_Body):
    """The decision of a session's next trial."""

    scenario_id: ScenarioId
    decision: Literal["accept", "decline"]
    decision_time_s: TimeS | None = None
    at_time_s: TimeS | None = None
    comment: FreeText | None = None


class QuestionnaireRequest(_Body):
    """The ratings Q1-Q6 and the free-text answers."""

    q1: Rating | None = Field(..., description="null: not answered")
    q2: Rating | None = Field(...)
    q3: Rating | None = Field(...)
    q4: Rating | None = Field(...)
    q5: Rating | None = Field(...)
    q6: Rating | None = Field(...)
    alternatives: FreeText = ""
    timing: FreeText = ""
    comments: FreeText = ""


class ProblemOut(BaseModel):
    """One problem of a request or an uploaded file: where it is and what was expected."""

    source: str
    key_path: str
    message: str
    text: str = Field(description="the line `colav-explain validate` prints")


class ErrorResponse(BaseModel):
    """Every error answer of the API (400, 404, 409, 413, 422, 500, 503)."""

    detail: str
    problems: list[ProblemOut]
