"""Every term's trade-off phrase, in both directions and with the fact's or the foil's value zero, by hand.

Each measure is written out as the explanation engine makes it (SI units); the expected words are what an
officer of the watch should read for those numbers: what the number is, from which reference, in which
direction, and no zero change stated as a value.
"""

from __future__ import annotations

import math

import pytest

from colav_explain.explain.contrast import TermContrast
from colav_explain.present.explanation_text import cost, reason
from colav_explain.units import KNOT_MPS

KN = KNOT_MPS
REF = 16.0 * KN
FOIL = "the alternative"


def _swapped(m: dict) -> dict:
    """The same measure with fact and foil exchanged (the other direction)."""
    out = dict(m)
    for a, b in (("fact_m", "foil_m"), ("fact_tcpa_s", "foil_tcpa_s"), ("fact", "foil"), ("fact_clause", "foil_clause"),
                 ("fact_mps", "foil_mps"), ("fact_rad", "foil_rad")):
        if a in m:
            out[a], out[b] = m[b], m[a]
    return out


def _words(name: str, m: dict) -> tuple[str, str]:
    """(the reason when the fact is better, the cost when the fact is worse with the values exchanged)."""
    return (reason(TermContrast(name, 1.0, 2.0, True, m), FOIL),
            cost(TermContrast(name, 2.0, 1.0, True, _swapped(m)), FOIL))


CASES = [
    ("colregs", {"kind": "colregs", "target": "TS1", "rule": 14, "situation": "head-on", "fact": None,
                 "foil": "a turn to port", "fact_clause": None, "foil_clause": "14"},
     "compliance with Rule 14 (both alter course to starboard) towards TS1, which the alternative breaks by a turn "
     "to port",
     "breaking Rule 14 (both alter course to starboard) towards TS1 by a turn to port, which the alternative keeps"),
    ("colregs", {"kind": "colregs", "target": "TS2", "rule": 17, "situation": "crossing-stand-on",
                 "fact": "manoeuvring while the stand-on vessel", "foil": "a turn to port", "fact_clause": "17(a)(i)",
                 "foil_clause": "17(c)"},
     "a lighter COLREG breach towards TS2: breaking Rule 17(a)(i) (the stand-on vessel keeps her course and speed) "
     "by manoeuvring while the stand-on vessel where the alternative breaks Rule 17(c) (the stand-on vessel does not "
     "alter course to port for a vessel on her port side) by a turn to port",
     "breaking Rule 17(c) (the stand-on vessel does not alter course to port for a vessel on her port side) towards "
     "TS2 by a turn to port where the alternative breaks only Rule 17(a)(i) (the stand-on vessel keeps her course "
     "and speed) by manoeuvring while the stand-on vessel"),
    ("transition", {"kind": "transition", "target": "TS1", "rule": 15, "situation": "crossing-give-way", "fact": None,
                    "foil": "port move in a starboard crossing"},
     "no move to port with TS1 crossing from starboard, which the alternative makes",
     "a move to port with TS1 crossing from starboard"),
    ("speed_deviation", {"kind": "speed_offset", "ref_mps": REF, "own_mps": REF, "fact_mps": 0.0, "foil_mps": -REF / 2},
     "a speed nearer the route's 16.0 kn: keeping 16.0 kn where the alternative slows to 8.0 kn",
     "a speed farther below the route's 16.0 kn: slowing to 8.0 kn where the alternative keeps 16.0 kn"),
    ("speed_deviation", {"kind": "speed_offset", "ref_mps": REF, "own_mps": REF / 2, "fact_mps": -REF / 4,
                         "foil_mps": -REF},
     "a speed nearer the route's 16.0 kn: increasing to 12.0 kn where the alternative stops",
     "a speed farther below the route's 16.0 kn: stopping where the alternative increases to 12.0 kn"),
    ("course_deviation", {"kind": "course_offset", "autopilot_course_rad": math.radians(10.0), "fact_rad": 0.0,
                          "foil_rad": math.radians(-30.0)},
     "a course nearer the autopilot's course 010°: following it where the alternative steers 340°, 30° to port of it",
     "a course farther from the autopilot's course 010°: steering 340°, 30° to port of it, where the alternative "
     "follows it"),
    ("course_deviation", {"kind": "course_offset", "autopilot_course_rad": math.radians(350.0),
                          "fact_rad": math.radians(45.0), "foil_rad": math.radians(-30.0)},
     # a starboard offset the CAS weighs less although it is larger (K_chi port > starboard)
     "a course off the autopilot's course 350° that the CAS weighs less (it weighs an alteration to port more than "
     "one to starboard): steering 035°, 45° to starboard of it, where the alternative steers 320°, 30° to port of it",
     "a course off the autopilot's course 350° that the CAS weighs more (it weighs an alteration to port more than "
     "one to starboard): steering 320°, 30° to port of it, where the alternative steers 035°, 45° to starboard of it"),
    ("speed_change", {"kind": "speed_change", "reference": "in_force", "ref_mps": REF, "in_force_mps": REF,
                      "fact_mps": 0.0, "foil_mps": -10.6 * KN},
     "a smaller change of the speed in force, 16.0 kn: keeping it where the alternative slows by 10.6 kn, to 5.4 kn",
     "a larger change of the speed in force, 16.0 kn: slowing by 10.6 kn, to 5.4 kn, where the alternative keeps it"),
    ("speed_change", {"kind": "speed_change", "reference": "in_force", "ref_mps": REF, "in_force_mps": REF / 2,
                      "fact_mps": REF / 4, "foil_mps": -REF / 2},
     "a smaller change of the speed in force, 8.0 kn: increasing speed by 4.0 kn, to 12.0 kn, where the alternative "
     "stops",
     "a larger change of the speed in force, 8.0 kn: stopping where the alternative increases speed by 4.0 kn, "
     "to 12.0 kn"),
    ("course_change", {"kind": "course_change", "reference": "in_force", "autopilot_course_rad": 0.0,
                       "in_force_rad": math.radians(45.0), "fact_rad": math.radians(-45.0), "foil_rad": 0.0},
     # the return to the route is the larger change here, but the maneuver in force is left all the same
     "a change of the course in force, 045°, that the CAS weighs less: returning to the route, 45° to port, to 000°, "
     "where the alternative keeps it",
     "a change of the course in force, 045°, that the CAS weighs more: keeping it where the alternative returns to "
     "the route, 45° to port, to 000°"),
    ("course_change", {"kind": "course_change", "reference": "in_force", "autopilot_course_rad": 0.0,
                       "in_force_rad": 0.0, "fact_rad": math.radians(15.0), "foil_rad": math.radians(-45.0)},
     "a smaller change of the course in force, 000°: altering 15° to starboard, to 015°, where the alternative "
     "alters 45° to port, to 315°",
     "a larger change of the course in force, 000°: altering 45° to port, to 315°, where the alternative alters "
     "15° to starboard, to 015°"),
    ("course_change", {"kind": "course_change", "reference": "autopilot", "autopilot_course_rad": math.radians(90.0),
                       "in_force_rad": 0.0, "fact_rad": 0.0, "foil_rad": math.radians(30.0)},
     "a smaller change of course, from the autopilot's 090°: keeping it where the alternative alters 30° to "
     "starboard, to 120°",
     "a larger change of course, from the autopilot's 090°: altering 30° to starboard, to 120°, where the "
     "alternative keeps it"),
]


@pytest.mark.parametrize(("name", "measure", "better", "worse"), CASES)
def test_each_trade_off_says_what_its_number_is_in_both_directions(name, measure, better, worse):
    assert _words(name, measure) == (better, worse)


def test_the_collision_phrases_give_both_predicted_passes():
    m = {"kind": "cpa", "target": "TS1", "fact_m": 270.0, "foil_m": 30.0, "fact_tcpa_s": 321.0, "foil_tcpa_s": 0.0}
    assert reason(TermContrast("collision", 1.0, 2.0, True, m), FOIL) == (
        "a lower collision risk with TS1 (predicted CPA 270 m in 5 min 21 s instead of 30 m)")
    assert cost(TermContrast("collision", 2.0, 1.0, True, _swapped(m)), FOIL) == (
        "passing TS1 closer: predicted CPA 30 m instead of 270 m in 5 min 21 s")
    later = {"kind": "cpa", "target": "TS2", "fact_m": 260.0, "foil_m": 295.0, "fact_tcpa_s": 86.0, "foil_tcpa_s": 58.0}
    assert reason(TermContrast("collision", 1.0, 2.0, True, later), FOIL) == (
        "a lower collision risk with TS2 (predicted CPA 260 m in 86 s instead of 295 m in 58 s, a closer pass that "
        "the CAS weighs less for being later)")
