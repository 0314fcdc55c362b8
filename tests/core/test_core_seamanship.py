"""Issue 7's acceptance criteria on a fixed generated sample: every kind, both own-ship models, defaults only.

The full figures (300+ encounters and the library) come from ``python scripts/seamanship.py --count 300``;
this is the same computation on 42 encounters (seed 2026: 5 Telemetron and 2 ferry encounters per kind).
"""

from __future__ import annotations

import pytest

from colav_explain.pipeline import run_scenario
from colav_explain.scenario.generate import KINDS, generate
from colav_explain.scenario.io import parse_scenario
from colav_explain.seamanship import Summary, run_figures, summarise

SEED = 2026
SAMPLE = {"telemetron": 5, "ferry": 2}


@pytest.fixture(scope="module")
def summary() -> Summary:
    figures = []
    for vessel, count in SAMPLE.items():
        for kind in KINDS:
            for doc in generate(kind, count, SEED, vessel):
                figures.append(run_figures(run_scenario(parse_scenario(doc, f"{doc['id']}.yaml"))))
    return summarise(figures)


def test_sample_covers_every_kind_and_both_models(summary):
    assert summary.runs == len(KINDS) * sum(SAMPLE.values())
    assert summary.encounters >= summary.runs


def test_no_collision_no_hull_overlap_and_seventy_percent_clearance(summary):
    assert summary.collisions == 0 and summary.overlaps == 0
    assert summary.worst_ratio >= 0.70, "\n".join(summary.lines())


def test_clearance_reaches_the_safety_distance_in_99_percent(summary):
    assert summary.clear_share >= 0.99, "\n".join(summary.lines())


def test_colreg_roles(summary):
    good, n = summary.first_action
    assert n > 0 and good == n, "\n".join(summary.lines())  # Rules 14, 15: starboard or slower
    good, n = summary.stand_on
    assert n > 0 and good == n, "\n".join(summary.lines())  # Rule 17(a)(i)
    assert summary.port_turn_runs == 0  # Rule 17(c)
    good, n = summary.head_on_port_to_port
    assert n > 0 and good == n, "\n".join(summary.lines())  # Rule 14


def test_one_substantial_action_no_zig_zag(summary):
    good, n = summary.few_changes
    assert good >= 0.95 * n, "\n".join(summary.lines())
    assert summary.quick_change_runs == 0, "\n".join(summary.lines())


def test_back_on_route(summary):
    good, n = summary.back_on_route
    assert n > 0 and good == n, "\n".join(summary.lines())
