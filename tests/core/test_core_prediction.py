"""The planner's own-ship prediction against the closed-loop simulation that actually sails it.

Tolerance: the prediction integrates the same vessel model and LOS law with RK4 at prediction_step_s
(5 s), holding each step's LOS course command over the step, while the simulation re-evaluates LOS
every 0.5 s. The two agree exactly on a straight leg and differ only while the course changes: the
held command lags the simulated one by up to one 5 s step during a turn at r_max (10°/s for the
Telemetron), which displaces the track by a few metres (≈ 6-9 m measured for 30-60° offsets). 15 m,
1/10 of d_safe (150 m), keeps the scored track within a small fraction of the safety distance of
the sailed one. The gap grows with the size of the initial turn (≈ 0.15-0.2 m per degree: LOS swings
the command by up to U/Δ ≈ 3°/s while the ship turns, and a 5 s hold lags it by up to ≈ 15°); for
commanded turns beyond 60° (up to 143° here, measured gap up to ≈ 26 m; ≈ 12 m with a 2.5 s step)
the tolerance is d_safe / 5 = 30 m.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from colav_explain.planner.params import SbmpcParams
from colav_explain.planner.prediction import predict_own
from colav_explain.sim.guidance import leg_coordinates, los_course
from colav_explain.sim.world import initial_world, step

TOL_M = 15.0
TOL_EXTREME_M = 30.0
PARAMS = SbmpcParams()


def run_positions_at(run, t0_s, times_rel_s):
    idx = np.round((t0_s + np.asarray(times_rel_s)) / run.scenario.time_step_s).astype(int)
    assert np.allclose(run.times_s[idx], t0_s + np.asarray(times_rel_s))
    return run.own_north_m[idx], run.own_east_m[idx]


def first_manoeuvre_index(run):
    return next(i for i, p in enumerate(run.plans) if p.chosen_index != p.nominal_index)


def test_nominal_prediction_at_t0_matches_the_run_until_the_first_manoeuvre(run_by_id):
    run = run_by_id("trial-1-head-on")
    p0 = run.plans[0]
    assert p0.time_s == 0.0
    t_first = run.plans[first_manoeuvre_index(run)].time_s
    horizon = min(100.0, t_first)
    assert horizon >= 60.0  # the comparison covers a real stretch of the run
    pr = p0.prediction
    m = pr.time_s <= horizon
    n, e = run_positions_at(run, 0.0, pr.time_s[m])
    k = p0.nominal_index
    err = np.hypot(pr.north_m[k, m] - n, pr.east_m[k, m] - e)
    assert err.max() < TOL_M
    # until the first manoeuvre the run follows the autopilot, and so does every plan's choice
    assert all(p.chosen_index == p.nominal_index for p in run.plans if p.time_s < t_first)


@pytest.mark.parametrize("scenario_id", ["trial-2-crossing", "crossing-stand-on"])
def test_chosen_prediction_at_first_manoeuvre_matches_the_run_while_held(run_by_id, scenario_id):
    run = run_by_id(scenario_id)
    i = first_manoeuvre_index(run)
    first = run.plans[i]
    k = first.chosen_index
    held = 0.0  # how long the run keeps this very behaviour
    for p in run.plans[i:]:
        if (p.chosen_course_offset_rad, p.chosen_speed_factor) != (first.chosen_course_offset_rad,
                                                                  first.chosen_speed_factor):
            break
        held += p.params.period_s
    pr = first.prediction
    horizon = min(held, float(pr.return_time_s[k]), 60.0, run.scenario.duration_s - first.time_s)
    assert horizon >= 20.0
    m = pr.time_s <= horizon
    n, e = run_positions_at(run, first.time_s, pr.time_s[m])
    err = np.hypot(pr.north_m[k, m] - n, pr.east_m[k, m] - e)
    assert err.max() < TOL_M
    # the prediction starts exactly at the observed state
    assert pr.north_m[k, 0] == first.observation.own.north_m and pr.east_m[k, 0] == first.observation.own.east_m


CANDIDATES = [(float(c), 1.0) for c in range(-90, 91, 15)] + [(0.0, 0.5), (30.0, 0.5), (-45.0, 0.5), (15.0, 0.0)]


@pytest.mark.parametrize("start_offset_m", [0.0, 200.0, -200.0])
def test_held_offsets_prediction_matches_simulation_with_los_in_the_loop(scenario_of, start_offset_m):
    # No targets: the offsets are held over the whole horizon; the own ship starts on or off the route.
    sc = scenario_of((0.0, start_offset_m, 0.0, 8.0), waypoints_m=((0.0, 0.0), (10_000.0, 0.0)))
    w0 = initial_world(sc)
    offs = np.radians([c[0] for c in CANDIDATES])
    facs = np.array([c[1] for c in CANDIDATES])
    empty = np.empty(0)
    pred = predict_own(w0.own.north_m, w0.own.east_m, w0.own.course_rad, w0.own.speed_mps, w0.own.leg_index,
                       w0.own.route, w0.own.model, offs, facs, empty, empty, empty, empty, empty, PARAMS)
    assert pred.north_m.shape == (len(CANDIDATES), PARAMS.n_samples + 1)
    assert np.all(np.isinf(pred.return_time_s))
    n_steps = round(PARAMS.horizon_s / sc.time_step_s)
    stride = round(PARAMS.sample_step_s / sc.time_step_s)
    for k, (chi, factor) in enumerate(zip(offs, facs, strict=True)):
        world, pos = w0, [(w0.own.north_m, w0.own.east_m)]
        for _ in range(n_steps):
            world = step(world, float(chi), float(factor), sc.time_step_s)
            pos.append((world.own.north_m, world.own.east_m))
        sim = np.array(pos)[::stride]
        err = np.hypot(pred.north_m[k] - sim[:, 0], pred.east_m[k] - sim[:, 1])
        label = (math.degrees(chi), float(factor))
        turn = abs(math.remainder(float(los_course(w0.own.route, w0.own.north_m, w0.own.east_m, 0)) + chi
                                  - w0.own.course_rad, 2 * math.pi))
        tol = TOL_M if turn <= math.radians(60.0) + 1e-9 else TOL_EXTREME_M
        assert err.max() < tol, (label, math.degrees(turn), err.max())


def test_prediction_returns_to_the_route_after_the_targets_are_passed(run_by_id):
    run = run_by_id("trial-2-crossing")
    # the first action now comes a full horizon ahead; take the first plan of the held maneuver whose horizon
    # covers the passing and the return
    first = next(p for p in run.plans[first_manoeuvre_index(run):]
                 if p.maneuvers and p.prediction.return_time_s[p.chosen_index] < 0.4 * PARAMS.horizon_s)
    k = first.chosen_index
    pr = first.prediction
    t_ret = float(pr.return_time_s[k])
    assert math.isfinite(t_ret) and 0.0 < t_ret < PARAMS.horizon_s
    route = first.observation.own.route
    _, cross = leg_coordinates(route, pr.north_m[k], pr.east_m[k], 0)
    j_ret = int(np.searchsorted(pr.time_s, t_ret))
    # away from the route while the offset is held, back on it by the end of the horizon
    assert abs(float(cross[j_ret])) > 50.0
    assert abs(float(cross[-1])) < 5.0
    # the nominal candidate (the autopilot) never moves farther from the route than where it starts
    nominal_cross = np.abs(leg_coordinates(route, pr.north_m[first.nominal_index], pr.east_m[first.nominal_index],
                                           0)[1])
    assert nominal_cross.max() < nominal_cross[0] + 1.0 and nominal_cross[-1] < 5.0


def test_target_prediction_is_a_straight_line(run_by_id):
    run = run_by_id("trial-2-crossing")
    p = run.plans[-1]
    tg = p.observation.targets
    t = p.prediction.time_s
    vn, ve = tg.speed_mps * np.cos(tg.course_rad), tg.speed_mps * np.sin(tg.course_rad)
    np.testing.assert_allclose(p.targets_north_m, tg.north_m[:, None] + vn[:, None] * t[None, :], atol=1e-9)
    np.testing.assert_allclose(p.targets_east_m, tg.east_m[:, None] + ve[:, None] * t[None, :], atol=1e-9)
    # and the targets in the run do move in that straight line
    i = 0
    n_t = run.targets_north_m[i]
    s = run.scenario.targets[i]
    np.testing.assert_allclose(n_t, s.north_m + s.speed_mps * math.cos(s.course_rad) * run.times_s, atol=1e-6)


@pytest.mark.parametrize("seed", [14, 22, 24, 29, 36, 38, 39, 0, 2])
def test_a_rollout_repeated_for_more_targets_is_the_full_rollout_bit_for_bit(seed):
    # predict_own(earlier=...) re-runs only the candidates the first rollout released, each from its release node
    # (the first seeds, on a 120 s horizon, release at most half of them, the last two more); the truth is the
    # rollout of every candidate with the larger set of answered targets (test_core_prediction_restart.py: more)
    from colav_explain.sim.guidance import RouteGeometry
    from colav_explain.sim.vessels import TELEMETRON

    rng = np.random.default_rng(seed)
    route = RouteGeometry.from_waypoints(((0.0, 0.0), (4000.0, float(rng.uniform(-2000, 2000))), (9000.0, 0.0)),
                                         7.0, TELEMETRON.lookahead_m, TELEMETRON.acceptance_radius_m)
    offs = np.radians(np.tile([-60.0, -30.0, 0.0, 15.0, 30.0, 60.0, 90.0], 3))
    facs = np.repeat([1.0, 0.5, 0.0], 7)
    n = 4
    tn, te = rng.uniform(-200, 1500, n), rng.uniform(-1200, 1200, n)
    tvn, tve = rng.uniform(-7, 7, n), rng.uniform(-7, 7, n)
    safe = rng.uniform(80, 250, n)
    first = np.array([True, False, True, False])
    more = np.array([True, True, True, False])
    args = (0.0, 0.0, float(rng.uniform(-0.5, 0.5)), 7.0, 0, route, TELEMETRON, offs, facs, tn, te, tvn, tve, safe,
            SbmpcParams(horizon_s=120.0))
    earlier = predict_own(*args, answered=first)
    released = int(np.isfinite(earlier.return_time_s).sum())
    assert released > 0 and (seed in (0, 2) or 2 * released <= len(offs))  # the path under test is taken
    again = predict_own(*args, answered=more, earlier=earlier)
    full = predict_own(*args, answered=more)
    for name in ("north_m", "east_m", "velocity_north_mps", "velocity_east_mps", "return_time_s"):
        np.testing.assert_array_equal(getattr(again, name), getattr(full, name), err_msg=name)
    # waiting for more targets releases no candidate earlier, and the candidates it did not release are unchanged
    assert np.all(full.return_time_s >= earlier.return_time_s)
    kept = ~np.isfinite(earlier.return_time_s)
    np.testing.assert_array_equal(full.north_m[kept], earlier.north_m[kept])
    # a subset with no target cannot be reused (nothing was ever released): the full rollout again
    none = predict_own(*args, answered=np.zeros(n, dtype=bool))
    np.testing.assert_array_equal(predict_own(*args, answered=more, earlier=none).north_m, full.north_m)
