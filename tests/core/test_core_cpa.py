"""Closed-form CPA/TCPA (geometry.cpa_tcpa) against a brute-force rollout of the relative motion."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from colav_explain.geometry import bearing_rad, cpa_tcpa, relative_bearing_rad, velocity

coord = st.floats(-5000.0, 5000.0, allow_nan=False, allow_infinity=False)
vel = st.floats(-20.0, 20.0, allow_nan=False, allow_infinity=False)
N_GRID = 200_001


def brute_force(pn, pe, vn, ve, t_max):
    """Minimum of |p + v t| over a dense grid of t in [0, t_max], and its time."""
    t = np.linspace(0.0, t_max, N_GRID)
    d = np.hypot(pn + vn * t, pe + ve * t)
    j = int(np.argmin(d))
    return float(d[j]), float(t[j]), t_max / (N_GRID - 1)


@settings(max_examples=150, deadline=None)
@given(pn=coord, pe=coord, vn=vel, ve=vel)
def test_cpa_matches_dense_rollout(pn, pe, vn, ve):
    speed = math.hypot(vn, ve)
    d_cf, t_cf = (float(x) for x in cpa_tcpa(pn, pe, vn, ve))
    rng = math.hypot(pn, pe)
    if vn * vn + ve * ve <= 1e-12:  # the implementation's "not moving" (|v| <= 1 µm/s, exactly at 1e-6 too)
        assert t_cf == 0.0
        assert d_cf == pytest.approx(rng, abs=1e-9)
        return
    # Any CPA lies within |p| / |v| (the time to cover the whole range at the relative speed).
    t_max = rng / speed + 10.0
    d_bf, t_bf, dt = brute_force(pn, pe, vn, ve, t_max)
    # |p + v t| is |v|-Lipschitz in t, so the grid minimum is within |v| dt / 2 of the true minimum.
    tol = speed * dt / 2.0 + 1e-9 * (1.0 + rng)
    assert d_cf <= d_bf + 1e-9 * (1.0 + rng)
    assert d_cf >= d_bf - tol
    assert t_cf >= 0.0
    # the closed form is self-consistent: d_cpa = |p + v t_cpa|
    assert d_cf == pytest.approx(math.hypot(pn + vn * t_cf, pe + ve * t_cf), abs=1e-9 * (1.0 + rng))
    # and t_cpa is where the distance is smallest: d(t_bf)^2 = d_cpa^2 + |v|^2 (t_bf - t_cpa)^2 bounds |t_bf - t_cpa|
    bound = math.sqrt(max(2.0 * d_cf * tol + tol * tol, 0.0)) / speed + dt + 1e-6
    assert abs(t_bf - t_cf) <= bound


@settings(max_examples=100, deadline=None)
@given(pn=coord, pe=coord, vn=vel, ve=vel)
def test_opening_range_gives_tcpa_zero_and_current_range(pn, pe, vn, ve):
    if pn * vn + pe * ve < 0.0:  # make the range open (or stay constant)
        vn, ve = -vn, -ve
    d, t = cpa_tcpa(pn, pe, vn, ve)
    assert float(t) == 0.0
    assert float(d) == pytest.approx(math.hypot(pn, pe), rel=1e-12, abs=1e-12)


def test_hand_examples():
    # head-on at 16 m/s closing speed from 1600 m, 30 m abeam: CPA 30 m after 100 s
    d, t = cpa_tcpa(1600.0, 30.0, -16.0, 0.0)
    assert (float(d), float(t)) == pytest.approx((30.0, 100.0))
    # crossing at right angles, both 8 m/s, both 2400 m from the crossing point: collision at 300 s
    d, t = cpa_tcpa(2400.0, 2400.0, -8.0, -8.0)
    assert float(d) == pytest.approx(0.0, abs=1e-9)
    assert float(t) == pytest.approx(300.0)
    # equal velocities: the range never changes
    d, t = cpa_tcpa(300.0, -400.0, 0.0, 0.0)
    assert (float(d), float(t)) == (500.0, 0.0)


def test_vectorised_equals_scalar():
    rng = np.random.default_rng(7)
    p = rng.uniform(-3000, 3000, size=(2, 50))
    v = rng.uniform(-15, 15, size=(2, 50))
    d, t = cpa_tcpa(p[0], p[1], v[0], v[1])
    for i in range(50):
        di, ti = cpa_tcpa(p[0, i], p[1, i], v[0, i], v[1, i])
        assert float(d[i]) == float(di) and float(t[i]) == float(ti)


def test_bearing_and_velocity_conventions():
    # NED: course clockwise from north, bearings clockwise from north, relative bearing positive to starboard
    assert float(bearing_rad(0.0, 0.0, 0.0, 100.0)) == pytest.approx(math.pi / 2)   # due east
    assert float(bearing_rad(0.0, 0.0, -100.0, 0.0)) == pytest.approx(-math.pi)     # due south, in [-π, π)
    assert float(relative_bearing_rad(math.radians(90.0), math.radians(135.0))) == pytest.approx(math.radians(45.0))
    assert float(relative_bearing_rad(math.radians(350.0), math.radians(10.0))) == pytest.approx(math.radians(20.0))
    vn, ve = velocity(math.radians(90.0), 10.0)
    assert (float(vn), float(ve)) == pytest.approx((0.0, 10.0), abs=1e-12)
