"""COLREG and safety scores against hand-worked examples (Hagen 2023 equations, parameters of its Table 6)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from colav_explain.batch import scores as sc
from colav_explain.planner import encounter as enc

R = math.radians


# --- Eq. 3: range score (R_pref 200, R_min 100, R_nm 50, R_col 35; γ 0.2 / 0.3 / 0.5) -------------------------------
@pytest.mark.parametrize(("r_m", "expected"), [
    (250.0, 1.0), (200.0, 1.0),
    (150.0, 1 - 0.2 * 50 / 100),                      # 0.9
    (100.0, 0.8),
    (75.0, 1 - 0.2 - 0.3 * 25 / 50),                  # 0.65
    (40.0, 1 - 0.2 - 0.3 - 0.5 * 10 / 15),            # 0.1667
    (35.0, 0.0 + 1 - 0.2 - 0.3 - 0.5),                # 0 at R_col
    (20.0, 0.0),
])
def test_range_score(r_m, expected):
    assert sc.range_score(r_m) == pytest.approx(expected, abs=1e-12)


# --- Eqs. 4–6: pose score, γ_α 0.25, γ_β 0.75 ----------------------------------------------------------------------
def test_pose_score_hand_examples():
    assert sc.pose_score(0.0, 0.0) == pytest.approx(0.0)                       # both dead ahead: worst pose
    assert sc.pose_score(R(60), R(300)) == pytest.approx(0.25 * 0.5 + 0.75 * 0.5)  # 1 − cos 60° = 0.5 both
    assert sc.pose_score(R(-60), R(60)) == pytest.approx(0.5)                  # |α| and the starboard-bow branch
    assert sc.pose_score(R(120), R(180)) == pytest.approx(1.0)                 # abaft: no pose penalty


def test_safety_score_eq2():
    # S_r(150) = 0.9, S_θ(60°, 300°) = 0.5 → 0.9 + 0.1·0.5
    assert sc.safety_score(150.0, R(60), R(300)) == pytest.approx(0.95)
    assert sc.safety_score(30.0, R(90), R(180)) == 0.0
    assert sc.safety_score(400.0, 0.0, 0.0) == 1.0


# --- Eqs. 8–14: non-apparent manoeuvre and delay -------------------------------------------------------------------
def test_non_apparent_penalty_and_apparent_score():
    assert sc.non_apparent_penalty(R(1), R(2), R(30)) == 1.0
    assert sc.non_apparent_penalty(R(16), R(2), R(30)) == pytest.approx(1 - (14 / 28) ** 2)   # 0.75
    assert sc.non_apparent_penalty(R(45), R(2), R(30)) == 0.0
    assert sc.apparent_score(R(45), 0.0) == pytest.approx(0.5)          # course apparent, speed kept: ½ P_Δu
    assert sc.apparent_score(R(45), 0.30) == pytest.approx(1.0)
    assert sc.apparent_score(0.0, 0.16) == pytest.approx(1 - 0.5 - 0.5 * (1 - (0.09 / 0.18) ** 2))


def test_delay_penalty_eq8():
    assert sc.delay_penalty(800.0) == 0.0
    assert sc.delay_penalty(350.0) == pytest.approx(0.5)               # (700 − 350) / 700
    assert sc.delay_penalty(None) == 1.0


# --- Rule 16 (Eq. 7) and Rule 8 --------------------------------------------------------------------------------------
def test_rule16_and_rule8():
    assert sc.rule16_score(0.95, 0.5, 0.5) == pytest.approx(0.2375)
    assert sc.rule8_score(0.5, 0.5) == pytest.approx(0.25)


# --- Rule 17 (Eqs. 15–24) -------------------------------------------------------------------------------------------
def test_rule17_hand_example():
    p2 = sc.stage_penalty(R(16), 0.0)          # ½ (16 − 2)/(30 − 2) + ½·0 = 0.25
    assert p2 == pytest.approx(0.25)
    assert sc.stage_penalty(R(40), 0.40) == 1.0
    assert sc.rule17_score(1.0, p2, 0.0, False) == pytest.approx(0.75)
    assert sc.rule17_score(1.0, 0.0, 0.0, True) == 0.0


# --- Rule 13 (Eqs. 25–26), Rule 15 (Eqs. 31–32) ---------------------------------------------------------------------
def test_rule13_passing_ahead_of_the_overtaken_ship():
    assert sc.rule13_score(0.8, R(30)) == pytest.approx(0.5)    # |α| < 45°: ahead of its bow
    assert sc.rule13_score(0.8, R(-170)) == pytest.approx(0.8)
    assert sc.rule13_score(0.2, R(0)) == 0.0                    # clipped at 0


def test_rule15_crossing_ahead():
    assert sc.rule15_score(0.8, R(10)) == pytest.approx(0.3)
    assert sc.rule15_score(0.8, R(-90)) == pytest.approx(0.8)
    assert sc.rule15_score(0.8, R(170)) == pytest.approx(0.8)


# --- Rule 14 (Eqs. 27–30) -------------------------------------------------------------------------------------------
def test_rule14_hand_examples():
    # port to port (α = −90°, β = 270°): P_sts = 1 − 1·1 = 0
    assert sc.starboard_to_starboard_penalty(R(-90), R(270)) == pytest.approx(0.0)
    assert sc.starboard_to_starboard_penalty(R(90), R(90)) == pytest.approx(1.0)
    # 20° to starboard: P_nsb = 1 − (10/20)² = 0.75, P_Δχ = 1 − (18/28)²
    expected = (1 - 0.4 * 0.75) * (18 / 28) ** 2
    assert sc.rule14_score(R(20), R(20), R(-90), R(270), 0.0) == pytest.approx(expected)
    assert sc.rule14_score(R(35), R(35), R(-90), R(270), 0.0) == pytest.approx(1.0)
    assert sc.rule14_score(R(35), R(35), R(90), R(90), 0.0) == pytest.approx(0.4)     # starboard to starboard
    assert sc.rule14_score(R(35), R(35), R(-90), R(270), 0.5) == pytest.approx(0.5)   # late


# --- Whole encounters from trajectories ------------------------------------------------------------------------------
DT = 1.0


def track(n0, e0, courses_deg, speeds):
    """Dead-reckoned positions (north, east) with course/speed per sample; returns n, e, course_rad, speed."""
    c = np.radians(np.asarray(courses_deg, float))
    u = np.asarray(speeds, float)
    n = n0 + np.concatenate([[0.0], np.cumsum(u[:-1] * np.cos(c[:-1]) * DT)])
    e = e0 + np.concatenate([[0.0], np.cumsum(u[:-1] * np.sin(c[:-1]) * DT)])
    return n, e, c, u


def score(own, tg, situation):
    return sc.score_encounter(own[0], own[1], own[2], own[3], tg[0], tg[1], tg[2], situation)


T = 400


def test_stand_on_holding_course_scores_its_safety_only():
    # own north at 5 m/s; target from port on course 090, crossing the own track 300 m ahead of it
    own = track(0.0, 0.0, [0.0] * T, [5.0] * T)
    tg = track(1300.0, -1000.0, [90.0] * T, [5.0] * T)
    s = score(own, tg, enc.CROSSING_STAND_ON)
    assert s.rule_17 == pytest.approx(s.safety) and s.safety == 1.0        # CPA ≥ 200 m → S_r = 1
    assert s.rule_15 is None and s.rule_16 is None and s.rule_8 is None


def test_stand_on_turning_in_stage_2_is_penalised():
    own_c = [0.0] * 20 + [16.0] * (T - 20)                                  # 16° at t = 20 s, range ≈ 1.6 km
    own = track(0.0, 0.0, own_c, [5.0] * T)
    tg = track(1300.0, -1500.0, [90.0] * T, [5.0] * T)
    s = score(own, tg, enc.CROSSING_STAND_ON)
    rng = np.hypot(tg[0] - own[0], tg[1] - own[1])
    assert 700.0 < rng[20] <= 1900.0 and rng.min() >= 200.0
    assert s.rule_17 == pytest.approx(0.75)                                 # (1 − 0.25)·(1 − 0)·1 · S_safety 1


def test_stand_on_port_turn_in_stage_4_with_contact_to_starboard_scores_zero():
    # target from starboard (own is stand-on only nominally here): a port turn close in breaks Rule 17(c)
    own_c = [0.0] * 150 + [-20.0] * (T - 150)
    own = track(0.0, 0.0, own_c, [5.0] * T)
    tg = track(900.0, 700.0, [270.0] * T, [4.0] * T)
    rng = np.hypot(tg[0] - own[0], tg[1] - own[1])
    assert rng[150] <= 200.0
    assert score(own, tg, enc.CROSSING_STAND_ON).rule_17 == 0.0


def test_give_way_turning_late_gets_the_delay_penalty():
    # target from starboard on 270; own holds on until the range is inside stage 3, then turns 45° to starboard
    turn = 140
    own_c = [0.0] * turn + [45.0] * (T - turn)
    own = track(0.0, 0.0, own_c, [5.0] * T)
    tg = track(1000.0, 1000.0, [270.0] * T, [5.0] * T)
    rng = np.hypot(tg[0] - own[0], tg[1] - own[1])
    r_onset = rng[turn]                # the first sample whose course differs by more than 2°
    assert r_onset < 700.0
    s = score(own, tg, enc.CROSSING_GIVE_WAY)
    delay = (700.0 - r_onset) / 700.0
    assert s.rule_16 == pytest.approx(s.safety * 0.5 * (1 - delay))      # S_apparent = ½ (course only)
    assert s.rule_8 == pytest.approx(0.5 * (1 - delay))
    assert s.rule_15 in (pytest.approx(s.rule_16), pytest.approx(max(s.rule_16 - 0.5, 0.0)))


def test_give_way_without_any_manoeuvre_scores_zero():
    own = track(0.0, 0.0, [0.0] * T, [5.0] * T)
    tg = track(1000.0, 1000.0, [270.0] * T, [5.0] * T)
    s = score(own, tg, enc.CROSSING_GIVE_WAY)
    assert s.rule_16 == 0.0 and s.rule_8 == 0.0 and s.rule_15 == 0.0


def test_head_on_early_starboard_turn_passing_port_to_port_scores_high():
    own_c = [0.0] * 30 + [35.0] * 60 + [0.0] * (T - 90)
    own = track(0.0, 0.0, own_c, [5.0] * T)
    tg = track(2000.0, 0.0, [180.0] * T, [5.0] * T)
    s = score(own, tg, enc.HEAD_ON)
    n, e = own[0], own[1]
    rng = np.hypot(tg[0] - n, tg[1] - e)
    j = int(np.argmin(rng))
    assert tg[1][j] < e[j]                      # the target passes on the own ship's port side
    assert s.rule_14 is not None and s.rule_14 > 0.9
    # a turn to port instead passes starboard to starboard
    port = track(0.0, 0.0, [0.0] * 30 + [-35.0] * 60 + [0.0] * (T - 90), [5.0] * T)
    assert score(port, tg, enc.HEAD_ON).rule_14 < 0.1


def test_no_encounter_inside_stage_2_gets_only_safety():
    own = track(0.0, 0.0, [0.0] * T, [5.0] * T)
    tg = track(0.0, 5000.0, [0.0] * T, [5.0] * T)
    s = score(own, tg, enc.CROSSING_GIVE_WAY)
    assert s.safety == 1.0 and s.governing is None


@settings(max_examples=60, deadline=None)
@given(turn_at=st.integers(0, T - 1), turn_deg=st.floats(-90, 90), slow=st.floats(0.0, 1.0),
       tn=st.floats(-3000, 3000), te=st.floats(-3000, 3000), tc=st.floats(0, 359), tu=st.floats(0.5, 10),
       situation=st.sampled_from(range(len(enc.SITUATIONS))))
def test_every_score_lies_in_0_1(turn_at, turn_deg, slow, tn, te, tc, tu, situation):
    own = track(0.0, 0.0, [0.0] * turn_at + [turn_deg] * (T - turn_at), [5.0] * turn_at + [5.0 * slow] * (T - turn_at))
    tg = track(tn, te, [tc] * T, [tu] * T)
    s = score(own, tg, situation)
    for name, value in s.to_dict().items():
        assert value is None or 0.0 <= value <= 1.0, (name, value)
    inside = np.hypot(tg[0] - own[0], tg[1] - own[1]).min() <= 1900.0
    assert (s.governing is not None) == (situation != enc.NONE and inside)
