"""The user study of the paper (section IV): its trials, its questionnaire and the CSV export."""

from __future__ import annotations

import csv
import io
from typing import Any

from colav_explain.present.web.store import FREE_TEXT_KEYS, QUESTION_KEYS

DEFAULT_TRIALS = ("trial-1-head-on", "trial-2-crossing", "trial-3-two-head-on",
                  "trial-4-crossing-give-way-and-stand-on")
"""The four trials, in the paper's order."""

QUESTIONS = dict(zip(QUESTION_KEYS, (
    "How useful are contrastive explanations in the supervision of a CAS?",
    "How useful are contrastive explanations in understanding the system's reasoning?",
    "How useful is it to have an alternative maneuver (in addition to the original route) to compare "
    "with the proposed maneuver from the CAS?",
    "How sufficient is the information provided in the explanations in making your decision?",
    "How do contrastive explanations affect your ability to react quickly to a scenario?",
    "What is your overall preference towards contrastive explanations?",
), strict=True))
"""The six rating questions (0 = bad, 5 = neutral, 10 = good)."""

FREE_TEXT = dict(zip(FREE_TEXT_KEYS, (
    "Which alternatives would you like to compare the proposed maneuver with, and why?",
    "When should contrastive explanations be provided?",
    "Other comments or suggestions.",
), strict=True))
"""The free-text questions of the semi-structured interview."""


NOT_ANSWERED = "not answered"
"""How the CSV shows a rating the participant left unanswered (stored as NULL)."""


def questionnaire() -> dict[str, Any]:
    """The questionnaire as the page shows it."""
    return {"scale": {"min": 0, "max": 10, "neutral": 5}, "questions": QUESTIONS, "free_text": FREE_TEXT}


def export_csv(sessions: list[dict[str, Any]]) -> str:
    """One row per session: participant, each trial's decision and reason, the ratings and the free-text answers."""
    n_trials = max((len(s["trials"]) for s in sessions), default=len(DEFAULT_TRIALS))
    trial_cols = [f"trial_{i + 1}_{field}" for i in range(n_trials)
                  for field in ("scenario_id", "decision", "decision_time_s", "at_time_s", "comment")]
    header = ["session_id", "participant", "created_at", *trial_cols, "questionnaire_at",
              *QUESTION_KEYS, *FREE_TEXT_KEYS]
    out = io.StringIO()
    writer = csv.DictWriter(out, fieldnames=header, lineterminator="\n")
    writer.writeheader()
    for s in sessions:
        row: dict[str, Any] = {"session_id": s["session_id"], "participant": s["participant"],
                               "created_at": s["created_at"]}
        for r in s["results"]:
            for field in ("scenario_id", "decision", "decision_time_s", "at_time_s", "comment"):
                row[f"trial_{r['position'] + 1}_{field}"] = r[field]
        answers = s["questionnaire"] or {}
        row["questionnaire_at"] = answers.get("created_at")
        row.update({k: answers.get(k) for k in FREE_TEXT_KEYS})
        row.update({k: (NOT_ANSWERED if answers and answers.get(k) is None else answers.get(k)) for k in QUESTION_KEYS})
        writer.writerow(row)
    return out.getvalue()
