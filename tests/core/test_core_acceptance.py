"""Closed-loop acceptance over every library scenario: safe separation, no collision, COLREG-sensible manoeuvres.

Parametrised over ``library.list_ids()`` at collection time, so a scenario added to ``scenarios/`` is
tested without editing this file. Independent truths: distances from the recorded trajectories
(recomputed here, not taken from metrics alone), rules 14, 15 and 17(c) of COLREG.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from colav_explain.metrics import run_metrics
from colav_explain.planner import encounter as enc
from colav_explain.scenario import library

MIN_SEPARATION_M = 50.0
IDS = library.list_ids()


def test_library_is_not_empty():
    assert "trial-1-head-on" in IDS
    assert len(IDS) >= 1


@pytest.mark.parametrize("scenario_id", IDS)
def test_minimum_separation_and_no_collision(run_by_id, scenario_id):
    run = run_by_id(scenario_id)
    m = run_metrics(run)
    assert not m.collision
    for i, t in enumerate(m.targets):
        d = np.hypot(run.own_north_m - run.targets_north_m[i], run.own_east_m - run.targets_east_m[i])
        assert t.min_separation_m == pytest.approx(float(d.min()), abs=1e-9)
        assert t.min_separation_m >= MIN_SEPARATION_M, f"{scenario_id} {t.target_id}: {t.min_separation_m:.1f} m"
        assert not t.collision
    # the run covers the whole scenario
    assert run.times_s[-1] == pytest.approx(run.scenario.duration_s)


@pytest.mark.parametrize("scenario_id", IDS)
def test_first_manoeuvre_for_a_give_way_situation_is_starboard_or_slow_down(run_by_id, scenario_id):
    # Rules 14 and 15: with a head-on or a crossing-from-starboard target (and no stand-on target) in the
    # first plan, the first manoeuvre turns to starboard or only reduces speed, never to port.
    run = run_by_id(scenario_id)
    situations = set(run.plans[0].encounter.situation.tolist())
    applies = bool(situations & {enc.HEAD_ON, enc.CROSSING_GIVE_WAY}) and enc.CROSSING_STAND_ON not in situations
    m = run_metrics(run)
    if not applies or m.first_maneuver_time_s is None:
        return
    chi, factor = m.first_maneuver_course_offset_rad, m.first_maneuver_speed_factor
    assert chi > 0.0 or (chi == 0.0 and factor < 1.0), (
        f"{scenario_id}: first manoeuvre at t = {m.first_maneuver_time_s} s is {math.degrees(chi):+.0f}°, P = {factor}")


@pytest.mark.parametrize("scenario_id", IDS)
def test_no_port_turn_while_standing_on_for_a_port_side_crosser(run_by_id, scenario_id):
    # Rule 17(c): a stand-on vessel that acts for a crossing vessel on her port side shall not alter course
    # to port for it.
    run = run_by_id(scenario_id)
    bad = []
    for p in run.plans:
        e = p.encounter
        port_crosser = (e.situation == enc.CROSSING_STAND_ON) & p.assessed & (e.relative_bearing_rad < 0.0)
        if port_crosser.any() and p.chosen_course_offset_rad < 0.0:
            bad.append((p.time_s, round(math.degrees(p.chosen_course_offset_rad))))
    assert not bad, f"{scenario_id}: {len(bad)} port turns with a port-side crosser, first (t, χ°): {bad[:5]}"
