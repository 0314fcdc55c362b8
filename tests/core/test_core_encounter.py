"""COLREG situation classification (planner/encounter.classify) against canonical geometries.

Own ship at the origin on course 000 at 8 m/s. A target is given by its relative bearing (positive to
starboard), range, course and speed; the expected situation is read off COLREG rules 13-17 by hand.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from colav_explain.planner import encounter as enc
from colav_explain.planner.params import SbmpcParams

PARAMS = SbmpcParams()
OWN_SPEED = 8.0


def classify_one(rel_bearing_deg, range_m, course_deg, speed_mps, own_course_deg=0.0, own_speed=OWN_SPEED):
    b = math.radians(own_course_deg + rel_bearing_deg)
    e = enc.classify(0.0, 0.0, math.radians(own_course_deg), own_speed, np.array([range_m * math.cos(b)]),
                     np.array([range_m * math.sin(b)]), np.array([math.radians(course_deg)]),
                     np.array([float(speed_mps)]), PARAMS)
    return e, enc.SITUATIONS[int(e.situation[0])]


CANONICAL = [
    # (name, rel bearing°, range m, target course°, target speed, expected)
    ("head-on dead ahead, reciprocal", 0.0, 2000.0, 180.0, 8.0, "head-on"),
    ("head-on fine on the starboard bow", 3.0, 2000.0, 178.0, 8.0, "head-on"),
    ("head-on fine on the port bow", -3.0, 2000.0, 182.0, 6.0, "head-on"),
    ("crossing from starboard, right to left", 45.0, 1500.0, 270.0, 8.0, "crossing-give-way"),
    ("crossing from starboard beam", 90.0, 1500.0, 225.0, 8.0, "crossing-give-way"),
    ("crossing from port, left to right", -45.0, 1500.0, 90.0, 8.0, "crossing-stand-on"),
    ("crossing from port beam", -90.0, 1500.0, 135.0, 8.0, "crossing-stand-on"),
    ("overtaking a slower ship dead ahead", 0.0, 600.0, 0.0, 4.0, "overtaking"),
    ("overtaking a slower ship fine on the port bow", -10.0, 600.0, 0.0, 4.0, "overtaking"),
    ("overtaken by a faster ship dead astern", 180.0, 600.0, 0.0, 12.0, "overtaken"),
    ("overtaken by a faster ship on the starboard quarter", 150.0, 600.0, 0.0, 12.0, "overtaken"),
    ("overtaken by a faster ship on the port quarter", -150.0, 600.0, 10.0, 12.0, "overtaken"),
    ("faster ship ahead on the same course: opening", 0.0, 600.0, 0.0, 12.0, "none"),
    ("reciprocal ship astern: passed", 180.0, 600.0, 180.0, 8.0, "none"),
    ("crossing ship that has passed ahead", 60.0, 1500.0, 90.0, 10.0, "none"),
    ("stationary ship dead ahead", 0.0, 1000.0, 0.0, 0.0, "none"),
    ("drifting ship dead ahead (below moving speed)", 0.0, 1000.0, 180.0, 0.2, "none"),
]


@pytest.mark.parametrize(("rel", "rng", "course", "speed", "expected"), [c[1:] for c in CANONICAL],
                         ids=[c[0] for c in CANONICAL])
def test_canonical_situations(rel, rng, course, speed, expected):
    _, got = classify_one(rel, rng, course, speed)
    assert got == expected


@pytest.mark.parametrize("own_course_deg", [0.0, 37.0, 181.0, -90.0])
@pytest.mark.parametrize(("rel", "rng", "course", "speed", "expected"), [c[1:] for c in CANONICAL],
                         ids=[c[0] for c in CANONICAL])
def test_situations_do_not_depend_on_own_course(own_course_deg, rel, rng, course, speed, expected):
    _, got = classify_one(rel, rng, course + own_course_deg, speed, own_course_deg=own_course_deg)
    assert got == expected


def test_own_ship_stationary_means_no_situation():
    _, got = classify_one(0.0, 1000.0, 180.0, 8.0, own_speed=0.0)
    assert got == "none"


THRESHOLDS = [
    # head-on sector: target within 22.5° of right ahead on a reciprocal course
    ("reciprocal at 22.4° starboard", 22.4, 1500.0, 180.0, 8.0, "head-on"),
    ("reciprocal at 22.6° starboard", 22.6, 1500.0, 180.0, 8.0, "crossing-give-way"),
    ("reciprocal at 22.4° port", -22.4, 1500.0, 180.0, 8.0, "head-on"),
    ("reciprocal at 22.6° port", -22.6, 1500.0, 180.0, 8.0, "crossing-stand-on"),
    # head-on courses: reciprocal within 22.5°
    ("dead ahead, course 202.4", 0.0, 1500.0, 202.4, 8.0, "head-on"),
    ("dead ahead, course 157.6", 0.0, 1500.0, 157.6, 8.0, "head-on"),
    ("dead ahead, course 202.6 (heading to own port)", 0.0, 1500.0, 202.6, 8.0, "crossing-give-way"),
    # abaft the beam, own ship overtaken: faster target more than 112.5° from own bow
    ("faster ship 112.6° starboard", 112.6, 400.0, 0.0, 12.0, "overtaken"),
    ("faster ship 112.4° starboard", 112.4, 400.0, 0.0, 12.0, "crossing-give-way"),
    ("faster ship 112.6° port", -112.6, 400.0, 0.0, 12.0, "overtaken"),
    ("faster ship 112.4° port", -112.4, 400.0, 0.0, 12.0, "crossing-stand-on"),
    # abaft the target's beam, own ship overtaking: own ship more than 112.5° from the target's bow.
    # Target on course 000 at 4 m/s seen at -67.4° means own ship bears 112.6° from the target's bow.
    ("own ship 112.6° from a slower target's bow", -67.4, 400.0, 0.0, 4.0, "overtaking"),
    ("own ship 112.4° from a slower target's bow", -67.6, 400.0, 0.0, 4.0, "crossing-stand-on"),
    ("own ship 112.6° from a slower target's bow (stbd)", 67.4, 400.0, 0.0, 4.0, "overtaking"),
    ("own ship 112.4° from a slower target's bow (stbd)", 67.6, 400.0, 0.0, 4.0, "crossing-give-way"),
]


@pytest.mark.parametrize(("rel", "rng", "course", "speed", "expected"), [c[1:] for c in THRESHOLDS],
                         ids=[c[0] for c in THRESHOLDS])
def test_threshold_bearings(rel, rng, course, speed, expected):
    _, got = classify_one(rel, rng, course, speed)
    assert got == expected


def test_thresholds_are_the_documented_angles():
    assert math.degrees(PARAMS.head_on_angle_rad) == pytest.approx(22.5)
    assert math.degrees(PARAMS.overtaking_angle_rad) == pytest.approx(112.5)


def test_geometry_fields():
    e, _ = classify_one(30.0, 1000.0, 270.0, 8.0)
    assert float(e.range_m[0]) == pytest.approx(1000.0)
    assert float(e.relative_bearing_rad[0]) == pytest.approx(math.radians(30.0))
    assert float(e.bearing_rad[0]) == pytest.approx(math.radians(30.0))
    # own ship seen from the target (course 270) bears 210° true: 300° relative = -60° (target's port side)
    assert float(e.aspect_rad[0]) == pytest.approx(math.radians(-60.0))
    e, _ = classify_one(0.0, 1600.0, 180.0, 8.0)
    assert float(e.cpa_m[0]) == pytest.approx(0.0, abs=1e-9)
    assert float(e.tcpa_s[0]) == pytest.approx(100.0)


def test_roles_and_rules_tables():
    role = dict(zip(enc.SITUATIONS, enc.ROLES, strict=True))
    rule = dict(zip(enc.SITUATIONS, enc.RULES, strict=True))
    assert role["crossing-give-way"] == "give-way" and rule["crossing-give-way"] == 15
    assert role["crossing-stand-on"] == "stand-on" and rule["crossing-stand-on"] == 17
    assert role["overtaking"] == "give-way" and rule["overtaking"] == 13
    assert role["overtaken"] == "stand-on" and rule["overtaken"] == 13
    assert rule["head-on"] == 14 and role["head-on"] == "give-way"


def test_vectorised_over_targets():
    rows = [c[1:] for c in CANONICAL]
    b = np.radians([r[0] for r in rows])
    rng = np.array([r[1] for r in rows])
    e = enc.classify(0.0, 0.0, 0.0, OWN_SPEED, rng * np.cos(b), rng * np.sin(b), np.radians([r[2] for r in rows]),
                     np.array([float(r[3]) for r in rows]), PARAMS)
    assert [enc.SITUATIONS[int(s)] for s in e.situation] == [r[4] for r in rows]
