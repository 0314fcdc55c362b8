"""Targets on a recorded track or a route: the simulator moves them, the planner sees only position and velocity."""

from __future__ import annotations

import math

import numpy as np
import pytest

from colav_explain.errors import ScenarioError
from colav_explain.pipeline import run_scenario
from colav_explain.scenario.io import parse_scenario

# A target turning from south-west to west, reported every 20 s with AIS-like course and speed.
TRACK_TIMES = [-10.0, 10.0, 30.0, 50.0, 70.0, 90.0, 110.0]
TRACK_POINTS = [[2400.0, 900.0], [2300.0, 800.0], [2220.0, 680.0], [2170.0, 540.0], [2150.0, 400.0],
                [2150.0, 260.0], [2150.0, 120.0]]
TRACK_COURSES = [225.0, 230.0, 240.0, 255.0, 265.0, 270.0, 270.0]
TRACK_SPEEDS = [7.0, 7.2, 7.4, 7.3, 7.0, 7.0, 7.0]


def document(targets, duration_s=150.0):
    return {"format_version": 1, "id": "motion", "title": "motion", "duration_s": duration_s, "time_step_s": 0.5,
            "own_ship": {"model": "telemetron", "position_m": [0.0, 0.0], "course_deg": 0.0, "speed_mps": 8.0,
                         "route": {"waypoints_m": [[0.0, 0.0], [6000.0, 0.0]], "speed_mps": 8.0}},
            "targets": targets}


def track_target(reported=True):
    points = []
    for i, t in enumerate(TRACK_TIMES):
        p = {"time_s": t, "position_m": TRACK_POINTS[i]}
        if reported:
            p |= {"course_deg": TRACK_COURSES[i], "speed_mps": TRACK_SPEEDS[i]}
        points.append(p)
    return {"id": "TRK", "track": points, "length_m": 30.0, "width_m": 8.0}


def expected_track_state(t, reported):
    """Independent interpolation with np.interp (the end: dead reckoning on the last velocity)."""
    times = np.array(TRACK_TIMES)
    north, east = np.array(TRACK_POINTS).T
    if reported:
        vn_pts = np.array(TRACK_SPEEDS) * np.cos(np.radians(TRACK_COURSES))
        ve_pts = np.array(TRACK_SPEEDS) * np.sin(np.radians(TRACK_COURSES))
        vn, ve = np.interp(t, times, vn_pts), np.interp(t, times, ve_pts)
    else:
        i = min(int(np.searchsorted(times, t, side="right")) - 1, len(times) - 2)
        vn = (north[i + 1] - north[i]) / (times[i + 1] - times[i])
        ve = (east[i + 1] - east[i]) / (times[i + 1] - times[i])
    if t > times[-1]:
        return north[-1] + vn * (t - times[-1]), east[-1] + ve * (t - times[-1]), vn, ve
    return np.interp(t, times, north), np.interp(t, times, east), vn, ve


@pytest.mark.parametrize("reported", [True, False])
def test_planner_inputs_at_each_period_are_the_tracks_interpolated_state(reported):
    run = run_scenario(parse_scenario(document([track_target(reported)]), "<test>"))
    assert len(run.plans) == 31
    for plan in run.plans:
        seen = plan.observation.targets
        n, e, vn, ve = expected_track_state(plan.time_s, reported)
        assert (seen.north_m[0], seen.east_m[0]) == pytest.approx((n, e), abs=1e-9)
        svn, sve = seen.velocity()
        assert (svn[0], sve[0]) == pytest.approx((vn, ve), abs=1e-9)
        # and the planner predicts a straight line from that state
        horizon = plan.prediction.time_s
        np.testing.assert_allclose(plan.targets_north_m[0], n + vn * horizon, atol=1e-6)
        np.testing.assert_allclose(plan.targets_east_m[0], e + ve * horizon, atol=1e-6)


def test_a_route_target_sails_each_leg_at_its_speed():
    route = {"id": "RTE", "route": {"waypoints_m": [[0.0, 2000.0], [1000.0, 2000.0], [1000.0, 1000.0]],
                                    "speeds_mps": [5.0, 4.0]}}
    run = run_scenario(parse_scenario(document([route], duration_s=600.0), "<test>"))
    by_time = {round(float(t), 3): i for i, t in enumerate(run.times_s)}
    # hand calculation: leg 1 is 1000 m at 5 m/s (200 s), leg 2 is 1000 m at 4 m/s (250 s), then straight on
    for t, n, e, course_deg, speed in [(0.0, 0.0, 2000.0, 0.0, 5.0), (100.0, 500.0, 2000.0, 0.0, 5.0),
                                       (250.0, 1000.0, 1800.0, 270.0, 4.0), (450.0, 1000.0, 1000.0, 270.0, 4.0),
                                       (500.0, 1000.0, 800.0, 270.0, 4.0)]:
        i = by_time[t]
        assert run.targets_north_m[0, i] == pytest.approx(n, abs=1e-6)
        assert run.targets_east_m[0, i] == pytest.approx(e, abs=1e-6)
        assert math.degrees(run.targets_course_rad[0, i]) % 360.0 == pytest.approx(course_deg, abs=1e-9)
        assert run.targets_speed_mps[0, i] == pytest.approx(speed)


@pytest.mark.parametrize(("target", "key_path"), [
    ({"id": "A", "track": [{"time_s": 5.0, "position_m": [900.0, 900.0]},
                           {"time_s": 15.0, "position_m": [950.0, 900.0]}]}, "targets[0].track[0].time_s"),
    ({"id": "A", "track": [{"time_s": 0.0, "position_m": [900.0, 900.0]},
                           {"time_s": 0.0, "position_m": [950.0, 900.0]}]}, "targets[0].track[1].time_s"),
    ({"id": "A", "track": [{"time_s": 0.0, "position_m": [900.0, 900.0], "course_deg": 0.0, "speed_mps": 5.0},
                           {"time_s": 10.0, "position_m": [950.0, 900.0]}]}, "targets[0].track"),
    ({"id": "A", "position_m": [900.0, 900.0], "track": [{"time_s": 0.0, "position_m": [900.0, 900.0]},
                                                         {"time_s": 10.0, "position_m": [950.0, 900.0]}]},
     "targets[0].position_m"),
    ({"id": "A", "route": {"waypoints_m": [[900.0, 900.0], [950.0, 900.0]], "speeds_mps": [5.0, 5.0]}},
     "targets[0].route.speeds_mps"),
    ({"id": "A", "position_m": [900.0, 900.0], "speed_mps": 5.0}, "targets[0].course_deg"),
])
def test_bad_motions_are_reported_with_their_key_path(target, key_path):
    with pytest.raises(ScenarioError) as err:
        parse_scenario(document([target]), "<test>")
    assert key_path in [p.key_path for p in err.value.problems]


def test_a_track_scenario_file_validates_and_runs_from_the_cli(cli, tmp_path):
    import yaml

    path = tmp_path / "motion.yaml"
    path.write_text(yaml.safe_dump(document([track_target()])), encoding="utf-8")
    assert cli("validate", str(path)).returncode == 0
    out = cli("run", str(path))
    assert out.returncode == 0, out.stderr
    assert "TRK" in out.stdout
