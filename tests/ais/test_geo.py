"""Geographic scenarios: pyproj's azimuthal equidistant frame against the WGS 84 geodesic, and degree keys."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from pyproj import Geod

from colav_explain.errors import ScenarioError
from colav_explain.pipeline import run_scenario
from colav_explain.present.serialize import run_dict
from colav_explain.scenario.geo import GeoFrame
from colav_explain.scenario.io import parse_scenario

GEOD = Geod(ellps="WGS84")
FRAME = GeoFrame(63.44, 10.40)


@pytest.mark.parametrize(("lat", "lon"), [(63.50, 10.40), (63.44, 10.60), (63.30, 10.25), (63.41, 10.48)])
def test_range_and_bearing_from_the_origin_are_geodesic(lat, lon):
    north, east = FRAME.to_ned(lat, lon)
    azimuth_deg, _, distance_m = GEOD.inv(FRAME.lon_deg, FRAME.lat_deg, lon, lat)
    assert math.hypot(north, east) == pytest.approx(distance_m, abs=1e-3)
    assert math.degrees(math.atan2(east, north)) == pytest.approx(azimuth_deg, abs=1e-6)


def test_to_geo_inverts_to_ned():
    north = np.array([-12_000.0, 0.0, 350.5, 9_000.0])
    east = np.array([4_000.0, 0.0, -7_500.25, 11_000.0])
    lat, lon = FRAME.to_geo(north, east)
    n2, e2 = FRAME.to_ned(lat, lon)
    np.testing.assert_allclose(n2, north, atol=1e-6)
    np.testing.assert_allclose(e2, east, atol=1e-6)


def test_convergence_is_longitude_difference_times_sine_of_latitude():
    # the textbook first-order meridian convergence γ ≈ Δλ·sin φ (negative east of the origin, north hemisphere)
    gamma = FRAME.convergence_rad(63.44, 10.60)
    assert math.degrees(gamma) == pytest.approx(-0.2 * math.sin(math.radians(63.44)), rel=2e-3)
    assert FRAME.convergence_rad(63.44, 10.40) == pytest.approx(0.0, abs=1e-9)


def geo_document(**overrides):
    doc = {
        "format_version": 1, "id": "geo", "title": "geo", "duration_s": 60, "time_step_s": 0.5,
        "origin": {"lat_deg": 63.44, "lon_deg": 10.40},
        "own_ship": {"model": "telemetron", "position_deg": [63.44, 10.40], "course_deg": 0.0, "speed_mps": 8.0,
                     "route": {"waypoints_deg": [[63.44, 10.40], [63.49, 10.40]], "speed_mps": 8.0}},
        "targets": [{"id": "TS1", "position_deg": [63.46, 10.60], "course_deg": 180.0, "speed_mps": 8.0}],
    }
    doc.update(overrides)
    return doc


def test_degree_positions_become_ned_metres_and_true_courses_grid_courses():
    s = parse_scenario(geo_document(), "<test>")
    assert (s.own_ship.north_m, s.own_ship.east_m) == pytest.approx((0.0, 0.0), abs=1e-6)
    assert s.own_ship.route.waypoints_m[1][0] == pytest.approx(GEOD.inv(10.40, 63.44, 10.40, 63.49)[2], abs=1e-3)
    tn, te = FRAME.to_ned(63.46, 10.60)
    assert (s.targets[0].north_m, s.targets[0].east_m) == pytest.approx((float(tn), float(te)), abs=1e-6)
    # true south at a point east of the origin is grid 180° + γ, with γ < 0 there
    gamma = FRAME.convergence_rad(63.46, 10.60)
    assert gamma < 0
    assert math.remainder(s.targets[0].course_rad - (math.pi + gamma), 2 * math.pi) == pytest.approx(0.0, abs=1e-9)
    assert s.origin is not None and s.origin.lat_deg == 63.44


@pytest.mark.parametrize(("change", "key_path"), [
    ({"origin": None}, "own_ship.position_deg"),
    ({"own_ship": {"model": "telemetron", "position_deg": [63.44, 10.40], "position_m": [0.0, 0.0],
                   "course_deg": 0.0, "speed_mps": 8.0,
                   "route": {"waypoints_m": [[0.0, 0.0], [5000.0, 0.0]], "speed_mps": 8.0}}}, "own_ship.position_m"),
    ({"origin": {"lat_deg": 95.0, "lon_deg": 10.0}}, "origin.lat_deg"),
])
def test_bad_degree_keys_name_the_key(change, key_path):
    doc = geo_document(**change)
    if doc["origin"] is None:
        del doc["origin"]
    with pytest.raises(ScenarioError) as err:
        parse_scenario(doc, "<test>")
    assert key_path in [p.key_path for p in err.value.problems]


def test_a_geographic_copy_of_trial_1_decides_the_same(scenario_by_id, run_by_id, tmp_path):
    original = scenario_by_id("trial-1-head-on")
    doc = yaml.safe_load(Path(original.source).read_text(encoding="utf-8"))
    own, target = doc["own_ship"], doc["targets"][0]

    def degrees(point):
        lat, lon = FRAME.to_geo(*point)
        return [float(lat), float(lon)]

    def true_course(course_deg, point):
        return math.degrees(FRAME.true_course_rad(math.radians(course_deg), *point))

    doc["origin"] = {"lat_deg": FRAME.lat_deg, "lon_deg": FRAME.lon_deg}
    own["course_deg"] = true_course(own["course_deg"], own["position_m"])
    own["position_deg"] = degrees(own.pop("position_m"))
    own["route"]["waypoints_deg"] = [degrees(w) for w in own["route"].pop("waypoints_m")]
    target["course_deg"] = true_course(target["course_deg"], target["position_m"])
    target["position_deg"] = degrees(target.pop("position_m"))
    geo = parse_scenario(doc, "<test>")
    assert math.remainder(geo.targets[0].course_rad - original.targets[0].course_rad, 2 * math.pi) == pytest.approx(
        0.0, abs=1e-9)
    run, reference = run_scenario(geo), run_by_id("trial-1-head-on")
    np.testing.assert_allclose(run.own_north_m, reference.own_north_m, atol=1e-4)
    document = run_dict(run)
    assert document["origin"] == {"lat_deg": FRAME.lat_deg, "lon_deg": FRAME.lon_deg}
    lat, lon = FRAME.to_geo(reference.targets_north_m[0], reference.targets_east_m[0])
    np.testing.assert_allclose(document["targets"][0]["lat_deg"], lat, atol=2e-7)
    np.testing.assert_allclose(document["targets"][0]["lon_deg"], lon, atol=2e-7)
    np.testing.assert_allclose(document["own_ship"]["lon_deg"][-1], FRAME.to_geo(run.own_north_m[-1],
                                                                                  run.own_east_m[-1])[1], atol=2e-7)
    assert "origin" not in run_dict(reference)
