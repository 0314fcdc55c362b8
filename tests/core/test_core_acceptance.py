"""Closed-loop acceptance over every library scenario, as a navigator judges it (issue 7's criteria).

Parametrised over ``library.list_ids()`` at collection time, so a scenario added to ``scenarios/`` is
tested without editing this file. Every case asserts every criterion that applies to it: the safety
criteria and Rules 8/16/17(c) always; the first action (Rules 14, 15) when every target it first assesses is
head-on or crossing from starboard; standing on (Rule 17(a)(i)) when it stands on for every one; port-to-port when a
target is met head-on; the return to the route when the run lasts long enough after the encounter.
Independent truths: distances and hull rectangles from the recorded trajectories, COLREG rules 8, 14–17.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from colav_explain.metrics import run_metrics
from colav_explain.planner import encounter as enc
from colav_explain.scenario import library
from colav_explain.seamanship import run_figures

IDS = library.list_ids()


def test_library_is_not_empty():
    assert "trial-1-head-on" in IDS and "crossing-give-way-target" in IDS


@pytest.mark.parametrize("scenario_id", IDS)
def test_seamanship(run_by_id, scenario_id):
    run = run_by_id(scenario_id)
    f = run_figures(run)
    m = run_metrics(run)
    assert run.times_s[-1] == pytest.approx(run.scenario.duration_s)
    # safety: no collision, no hull overlap, the clearance at least 70 % of the required one
    assert not m.collision
    assert f.targets, f"{scenario_id}: no target was ever in play"
    for t in f.targets:
        i = run.target_ids.index(t.target_id)
        d = np.hypot(run.own_north_m - run.targets_north_m[i], run.own_east_m - run.targets_east_m[i])
        half = 0.5 * (run.plans[0].observation.own.model.length_m + run.scenario.targets[i].length_m)
        assert t.clearance_m == pytest.approx(float(d.min()) - half, abs=1e-9)
        assert not t.overlap
        assert t.clearance_m >= 0.7 * t.required_m, f"{scenario_id} {t.target_id}: {t.clearance_m:.0f} m"
        if t.head_on:  # Rule 14: port to port
            assert t.passed_port_to_port, f"{scenario_id} {t.target_id}: head-on passed starboard to starboard"
    # Rule 17(c): never to port for a port-side crosser; Rules 8 and 16: no change hard on the heels of another
    assert f.port_turns_for_port_crosser == 0
    assert f.quick_changes == 0
    first = next(p for p in run.plans if p.assessed.any())
    sits = set(first.encounter.situation[first.assessed].tolist())
    roles = {enc.ROLES[int(s)] for s in sits}
    if sits <= {enc.HEAD_ON, enc.CROSSING_GIVE_WAY}:  # Rules 14, 15: starboard or a reduction of speed
        chi = m.first_maneuver_course_offset_rad or 0.0
        assert f.first_action_ok, f"{scenario_id}: first action {math.degrees(chi):+.0f}°"
    else:
        assert f.first_action_ok is None
    if roles == {"stand-on"}:  # Rule 17(a)(i): course and speed kept until the action point
        assert f.stand_on_ok
    else:
        assert f.stand_on_ok is None
    # back on the route once every target is passed (None: the run ends too soon after the encounter to judge)
    assert f.back_on_route is not False, f"{scenario_id}: not back on the route at the end"
