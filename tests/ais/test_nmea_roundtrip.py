"""Every library scenario → NMEA → scenario again: same positions, speeds and courses to AIS resolution, and the
same first maneuver as the original at AIS resolution.

AIS reports speed in 0.1 kn (8 m/s comes back as 8.025 m/s) and dimensions in whole metres. SB-MPC's collision
cost is an indicator of d < d_safe, so a candidate passing within centimetres of d_safe can flip with that
rounding; the first maneuver is therefore compared with the original scenario whose speeds and dimensions are
those AIS reported (everything else, positions, courses, routes and frames, is the original's).
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from colav_explain.metrics import run_metrics
from colav_explain.pipeline import run_scenario
from colav_explain.present.nmea_export import DEFAULT_ORIGIN, export_nmea
from colav_explain.present.serialize import run_dict
from colav_explain.scenario import library
from colav_explain.scenario.ais import decode_lines
from colav_explain.scenario.geo import GeoFrame
from colav_explain.scenario.io import parse_scenario
from colav_explain.scenario.picture import PictureOptions, build_picture
from colav_explain.units import mps_to_knots

ORIGINAL_FRAME = GeoFrame(DEFAULT_ORIGIN.lat_deg, DEFAULT_ORIGIN.lon_deg)


def to_original_frame(scenario, north, east):
    """A position of the imported scenario in the exported run's frame (through latitude/longitude)."""
    frame = GeoFrame(scenario.origin.lat_deg, scenario.origin.lon_deg)
    lat, lon = frame.to_geo(north, east)
    n, e = ORIGINAL_FRAME.to_ned(lat, lon)
    return float(n), float(e)


def angle_deg(a_rad, b_rad):
    return abs(math.degrees(math.remainder(a_rad - b_rad, 2 * math.pi)))


def imported(scenario_id, original, run):
    lines = export_nmea(run_dict(run, with_plans=False))
    decoded = decode_lines(lines)
    assert not decoded.skipped
    picture = build_picture(decoded.reports, decoded.statics, decoded.route_deg, PictureOptions(
        route_speed_mps=original.own_ship.route.speed_mps, planner=dict(original.planner),
        scenario_id=scenario_id))
    assert not picture.skipped
    return parse_scenario(picture.document, "<round trip>")


@pytest.mark.parametrize("scenario_id", library.list_ids())
def test_round_trip_through_nmea(scenario_id, scenario_by_id, run_by_id):
    original = scenario_by_id(scenario_id)
    run = run_by_id(scenario_id)
    back = imported(scenario_id, original, run)
    own, own0 = back.own_ship, original.own_ship
    assert math.dist(to_original_frame(back, own.north_m, own.east_m), (own0.north_m, own0.east_m)) < 1.0
    assert abs(mps_to_knots(own.speed_mps - own0.speed_mps)) <= 0.1
    assert angle_deg(own.course_rad, own0.course_rad) <= 0.1
    for wa, wb in zip(own.route.waypoints_m, own0.route.waypoints_m, strict=True):
        assert math.dist(to_original_frame(back, *wa), wb) < 1.0
    assert back.own_ship.model == own0.model
    assert len(back.targets) == len(original.targets)
    for target, target0 in zip(back.targets, original.targets, strict=True):
        assert target.id == target0.id
        track = target.track
        assert track is not None and len(track.times_s) >= 2
        for j, t in enumerate(track.times_s):
            i = int(np.argmin(np.abs(run.times_s - t)))
            k = original.targets.index(target0)
            n, e = to_original_frame(back, track.north_m[j], track.east_m[j])
            assert math.dist((n, e), (run.targets_north_m[k, i], run.targets_east_m[k, i])) < 1.0
            assert abs(mps_to_knots(float(track.speed_mps[j]) - run.targets_speed_mps[k, i])) <= 0.1
            assert angle_deg(float(track.course_rad[j]), run.targets_course_rad[k, i]) <= 0.1
        assert abs(target.length_m - target0.length_m) <= 1.0
    at_ais_resolution = replace(
        original, own_ship=replace(own0, speed_mps=own.speed_mps),
        targets=tuple(replace(t0, speed_mps=float(t.track.speed_mps[0]), length_m=t.length_m, width_m=t.width_m)
                      for t0, t in zip(original.targets, back.targets, strict=True)))
    first, first_back = run_metrics(run_scenario(at_ais_resolution)), run_metrics(run_scenario(back))
    assert first_back.first_maneuver_time_s == first.first_maneuver_time_s
    assert first_back.first_maneuver_course_offset_rad == pytest.approx(first.first_maneuver_course_offset_rad)
    assert first_back.first_maneuver_speed_factor == pytest.approx(first.first_maneuver_speed_factor)
