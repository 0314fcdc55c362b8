"""Planner defaults that follow the own ship (planner/defaults.py), against hand calculations."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from colav_explain.planner.defaults import params_for, turn_time_s
from colav_explain.planner.params import SbmpcParams
from colav_explain.run_setup import build_params
from colav_explain.sim.vessels import FERRY, TELEMETRON


def test_turn_time_is_the_rate_limited_quarter_turn_plus_the_time_constant():
    assert turn_time_s(TELEMETRON) == pytest.approx(90.0 / 10.0 + 3.0)  # 10 °/s, T_χ 3 s
    assert turn_time_s(FERRY) == pytest.approx(90.0 / 1.0 + 20.0)  # 1 °/s, T_χ 20 s


def test_telemetron_at_8_knots_gives_the_class_defaults():
    # d_safe = max(150, 4 x 8.45) = 150; 17(b) = max(45, 12 + 150/8) = 45; 17(a)(ii) = 45 + max(45, 12) = 90;
    # T = 2 (90 + 60) = 300; d_init = 3 x 8 x 300 = 7200
    p = params_for(TELEMETRON, 8.0)
    assert p == SbmpcParams()
    assert (p.d_safe_m, p.d_close_m, p.d_init_m) == (150.0, 300.0, 7200.0)
    assert (p.stand_on_must_act_tcpa_s, p.stand_on_may_act_tcpa_s, p.horizon_s, p.risk_time_s) == (45, 90, 300, 300)


def test_the_ferry_gets_larger_distances_and_earlier_action_points():
    # d_safe = 4 x 100 = 400; t_90 = 110 s; 17(b) = 110 + 400/7 = 167.1 -> 170; 17(a)(ii) = 170 + 110 = 280;
    # T = 2 (280 + 110) = 780; d_init = 3 x 7 x 780 = 16380 -> 16400; samples 780 / 600 = 1.3 s; RK4 step 10 s
    p = params_for(FERRY, 7.0)
    assert (p.d_safe_m, p.d_close_m, p.d_init_m) == (400.0, 800.0, 16400.0)
    assert (p.stand_on_must_act_tcpa_s, p.stand_on_may_act_tcpa_s, p.horizon_s) == (170.0, 280.0, 780.0)
    assert p.sample_step_s == pytest.approx(1.3) and p.prediction_step_s == 10.0 and p.n_samples == 600


def test_build_params_uses_the_vessel_defaults_and_the_overrides_win(scenario_by_id):
    ferry = scenario_by_id("ferry-head-on")
    assert ferry.planner == {}
    assert build_params(ferry) == params_for(FERRY, ferry.own_ship.route.speed_mps)
    overridden = replace(ferry, planner={"d_safe_m": 250.0, "horizon_s": 600.0, "sample_step_s": 1.0})
    p = build_params(overridden)
    assert (p.d_safe_m, p.horizon_s, p.d_init_m) == (250.0, 600.0, 16400.0)


def test_faster_own_ship_assesses_from_farther():
    slow, fast = params_for(TELEMETRON, 5.0), params_for(TELEMETRON, 12.0)
    assert slow.d_init_m < fast.d_init_m
    assert math.isclose(fast.d_init_m, 3 * 12.0 * fast.horizon_s)
