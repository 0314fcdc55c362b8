"""First-order vessel model (sim/vessel_models.py) against hand-calculated motion."""

from __future__ import annotations

import math

import numpy as np
import pytest

from colav_explain.errors import ScenarioError
from colav_explain.sim.vessel_models import rates, rk4_step
from colav_explain.sim.vessels import FERRY, MODELS, TELEMETRON, get_model

MODEL_LIST = [TELEMETRON, FERRY]


def integrate(state, cmd, model, dt_s, n_steps):
    n, e, c, u = state
    history = [(n, e, c, u)]
    for _ in range(n_steps):
        n, e, c, u = rk4_step(n, e, c, u, cmd[0], cmd[1], model, dt_s)
        history.append((float(n), float(e), float(c), float(u)))
    return np.array(history)


@pytest.mark.parametrize("dt_s", [0.5, 5.0, 60.0])
def test_steady_motion_due_east_moves_600_m_in_60_s(dt_s):
    # 10 m/s on course 090 with the command equal to the state: no turn, no acceleration.
    hist = integrate((0.0, 0.0, math.pi / 2, 10.0), (math.pi / 2, 10.0), TELEMETRON, dt_s, round(60.0 / dt_s))
    north, east, course, speed = hist[-1]
    assert east == pytest.approx(600.0, abs=1e-9)
    assert north == pytest.approx(0.0, abs=1e-9)
    assert course == pytest.approx(math.pi / 2, abs=1e-12)
    assert speed == pytest.approx(10.0, abs=1e-12)


@pytest.mark.parametrize("course_deg", [0.0, 45.0, 135.0, -100.0, 179.0])
def test_steady_motion_any_course_is_a_straight_line(course_deg):
    c = math.radians(course_deg)
    hist = integrate((100.0, -50.0, c, 7.0), (c, 7.0), TELEMETRON, 0.5, 200)
    north, east, _, _ = hist[-1]
    assert north == pytest.approx(100.0 + 700.0 * math.cos(c), abs=1e-8)
    assert east == pytest.approx(-50.0 + 700.0 * math.sin(c), abs=1e-8)


@pytest.mark.parametrize("model", MODEL_LIST, ids=lambda m: m.id)
def test_unsaturated_speed_response_is_first_order(model):
    # Command small enough that |U_d - U| / T_U stays below a_max for the whole response.
    u0 = 4.0
    step_mps = 0.5 * model.max_acceleration_mps2 * model.speed_time_constant_s
    u_cmd = u0 + step_mps
    assert step_mps / model.speed_time_constant_s < model.max_acceleration_mps2
    dt = 0.1
    t_end = 3.0 * model.speed_time_constant_s
    hist = integrate((0.0, 0.0, 0.0, u0), (0.0, u_cmd), model, dt, round(t_end / dt))
    times = np.arange(hist.shape[0]) * dt
    expected = u0 + step_mps * (1.0 - np.exp(-times / model.speed_time_constant_s))
    np.testing.assert_allclose(hist[:, 3], expected, atol=1e-6)
    # hand values: one time constant gives 63.2 % of the step, three give 95.0 %
    i1 = round(model.speed_time_constant_s / dt)
    assert hist[i1, 3] == pytest.approx(u0 + 0.6321205588 * step_mps, abs=1e-6)
    assert hist[-1, 3] == pytest.approx(u0 + 0.9502129316 * step_mps, abs=1e-6)
    # the distance run is the integral of U: u_cmd t - step T (1 - exp(-t/T))
    T = model.speed_time_constant_s
    assert hist[-1, 0] == pytest.approx(u_cmd * t_end - step_mps * T * (1 - math.exp(-t_end / T)), abs=1e-4)


def test_saturated_acceleration_is_exactly_a_max():
    # Telemetron from rest to 15 m/s: 15 / T_U = 3 m/s² > a_max = 1 m/s², saturated until U = 10 m/s.
    hist = integrate((0.0, 0.0, 0.0, 0.0), (0.0, 15.0), TELEMETRON, 0.5, 10)
    np.testing.assert_allclose(hist[:, 3], np.arange(11) * 0.5 * TELEMETRON.max_acceleration_mps2, atol=1e-12)
    assert hist[-1, 0] == pytest.approx(0.5 * 1.0 * 5.0**2, abs=1e-9)  # ½ a t²


def test_speed_command_saturates_at_u_max_and_zero():
    hist = integrate((0.0, 0.0, 0.0, 16.0), (0.0, 40.0), TELEMETRON, 0.5, 400)
    assert hist[-1, 3] == pytest.approx(TELEMETRON.max_speed_mps, abs=1e-6)
    assert hist[:, 3].max() <= TELEMETRON.max_speed_mps + 1e-9
    hist = integrate((0.0, 0.0, 0.0, 3.0), (0.0, -5.0), TELEMETRON, 0.5, 200)
    assert hist[-1, 3] == pytest.approx(0.0, abs=1e-6)
    assert hist[:, 3].min() >= 0.0


@pytest.mark.parametrize("model", MODEL_LIST, ids=lambda m: m.id)
@pytest.mark.parametrize("side", [1.0, -1.0])
def test_turn_rate_saturates_at_r_max_for_a_90_degree_command(model, side):
    # The rate limit binds while |error| / T_χ > r_max, i.e. until |error| = r_max T_χ.
    r_max, T = model.max_turn_rate_rad_s, model.course_time_constant_s
    saturated_s = (math.pi / 2 - r_max * T) / r_max
    assert saturated_s > 2.0
    dt = 0.5
    n = int(saturated_s / dt) - 1
    hist = integrate((0.0, 0.0, 0.0, 5.0), (side * math.pi / 2, 5.0), model, dt, n)
    np.testing.assert_allclose(np.diff(hist[:, 2]), side * r_max * dt, rtol=0, atol=1e-12)
    # once the error is inside r_max T_χ the turn slows down, and it settles on the command without overshoot
    hist = integrate((0.0, 0.0, 0.0, 5.0), (side * math.pi / 2, 5.0), model, dt, round(30 * T / dt) + 400)
    rates_ = np.diff(hist[:, 2]) / dt
    assert np.all(np.abs(rates_) <= r_max + 1e-12)
    assert hist[-1, 2] == pytest.approx(side * math.pi / 2, abs=1e-6)
    assert np.all(side * hist[:, 2] <= math.pi / 2 + 1e-12)


def test_turn_rate_limit_units_telemetron_10_deg_per_s():
    # 90° command for 5 s from course 000: exactly 50° at 10°/s (still saturated, error 40° > 30°).
    hist = integrate((0.0, 0.0, 0.0, 8.0), (math.pi / 2, 8.0), TELEMETRON, 0.5, 10)
    assert math.degrees(hist[-1, 2]) == pytest.approx(50.0, abs=1e-9)


def test_turn_takes_the_short_way_across_north_and_south():
    # course 179°, command -179°: turn 2° to starboard through 180°, not 358° to port
    course_rate, _ = rates(math.radians(179.0), 5.0, math.radians(-179.0), 5.0, TELEMETRON)
    assert float(course_rate) > 0.0
    hist = integrate((0.0, 0.0, math.radians(179.0), 5.0), (math.radians(-179.0), 5.0), TELEMETRON, 0.5, 120)
    assert hist[-1, 2] == pytest.approx(math.radians(-179.0), abs=1e-6)
    assert np.all((hist[:, 2] >= -math.pi) & (hist[:, 2] < math.pi))
    course_rate, _ = rates(math.radians(-1.0), 5.0, math.radians(1.0), 5.0, TELEMETRON)
    assert float(course_rate) == pytest.approx(math.radians(2.0) / TELEMETRON.course_time_constant_s)


def test_inputs_are_never_mutated_and_arrays_are_vectorised():
    north = np.array([0.0, 10.0, -5.0])
    east = np.array([0.0, 1.0, 2.0])
    course = np.array([0.0, math.pi / 2, 3.0])
    speed = np.array([5.0, 20.0, 0.0])  # 20 m/s > U_max: must not be clipped in place (colav-simulator bug)
    cmd_c = np.array([math.pi / 2, -1.0, -3.0])
    cmd_u = np.array([8.0, 30.0, -2.0])
    before = [a.copy() for a in (north, east, course, speed, cmd_c, cmd_u)]
    out = rk4_step(north, east, course, speed, cmd_c, cmd_u, TELEMETRON, 0.5)
    for a, b in zip((north, east, course, speed, cmd_c, cmd_u), before, strict=True):
        np.testing.assert_array_equal(a, b)
    assert all(o.shape == (3,) for o in out)
    # vectorised result equals element-by-element scalar calls
    for i in range(3):
        single = rk4_step(north[i], east[i], course[i], speed[i], cmd_c[i], cmd_u[i], TELEMETRON, 0.5)
        for o, s in zip(out, single, strict=True):
            assert float(o[i]) == pytest.approx(float(s), abs=1e-12)
    # read-only inputs work too (any write would raise)
    for a in (north, east, course, speed, cmd_c, cmd_u):
        a.setflags(write=False)
    rk4_step(north, east, course, speed, cmd_c, cmd_u, TELEMETRON, 0.5)
    rates(course, speed, cmd_c, cmd_u, TELEMETRON)


def test_model_library_and_unknown_model():
    assert get_model("telemetron") is TELEMETRON
    assert set(MODELS) >= {"telemetron", "ferry"}
    with pytest.raises(ScenarioError) as err:
        get_model("submarine", "x.yaml")
    text = str(err.value)
    assert "x.yaml" in text and "own_ship.model" in text and "telemetron" in text
