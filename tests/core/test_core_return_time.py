"""The LOS return time that decides whether a run lasts long enough to judge the return to the route (issue 7)."""

from __future__ import annotations

import math

import numpy as np

from colav_explain.pipeline import run_scenario
from colav_explain.seamanship import _cross_track_m, los_return_time_s
from colav_explain.sim.vessels import TELEMETRON


def test_the_closed_form_matches_the_integrated_los_law():
    # de/dt = -U e / sqrt(e^2 + D^2), integrated with small Euler steps (an independent truth)
    for e0, tol, lookahead, u in ((700.0, 50.0, 300.0, 6.25), (1064.0, 100.0, 700.0, 5.24), (120.0, 50.0, 300.0, 8.0)):
        e, t, dt = e0, 0.0, 0.01
        while e > tol:
            e -= u * e / math.hypot(e, lookahead) * dt
            t += dt
        assert abs(los_return_time_s(e0, tol, lookahead, u) - t) < 0.05, (e0, tol)
    assert los_return_time_s(40.0, 50.0, 300.0, 8.0) == 0.0


def test_the_simulated_ship_is_back_within_the_los_time_and_its_turn(scenario_of):
    # the own ship starts 700 m off its route, heading along it: the simulator's LOS brings it back in about the
    # ideal time (to a few per cent: the course is not taken at once), plus at most the turns (3 t_90)
    run = run_scenario(scenario_of((0.0, 700.0, 0.0, 8.0), waypoints_m=((0.0, 0.0), (20_000.0, 0.0)),
                                   duration_s=400.0))
    off = np.array([_cross_track_m(run, j) for j in range(len(run.times_s))])
    back_s = float(run.times_s[int(np.flatnonzero(off < 50.0)[0])])
    ideal = los_return_time_s(700.0, 50.0, TELEMETRON.lookahead_m, 8.0)
    t90 = (math.pi / 2.0) / TELEMETRON.max_turn_rate_rad_s + TELEMETRON.course_time_constant_s
    assert 0.95 * ideal <= back_s <= ideal + 3.0 * t90, (back_s, ideal)
