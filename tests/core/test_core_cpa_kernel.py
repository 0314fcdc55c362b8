"""The compiled CPA/hazard kernel (planner.cpa) against brute force in plain Python and the closed-form CPA.

The kernel reads the own ship's integration nodes (here straight tracks, nodes every 5 s) and the Hermite basis;
the brute force reads the samples those make (``hermite_samples``).
"""

from __future__ import annotations

import math

import numpy as np
from cpa_call import cpa_kernel
from hypothesis import given, settings
from hypothesis import strategies as st

from colav_explain.geometry import cpa_tcpa
from colav_explain.planner.cpa import ASPECT_RAD, CPA_M, HAZARD, HAZARD_TIME_S, TCPA_S
from colav_explain.planner.prediction import _hermite_basis, hermite_samples

coord = st.floats(-1500.0, 1500.0, allow_nan=False, allow_infinity=False)
vel = st.floats(-10.0, 10.0, allow_nan=False, allow_infinity=False)
TIME = np.arange(241) * 0.5
STEP_S = 5.0
BASIS, FIRST = _hermite_basis(STEP_S, 0.5, 24, 240)
K_COLL, P, Q = 0.5, 0.5, 4.0


def straight(n, e, vn, ve):
    return n + vn * TIME, e + ve * TIME


def straight_nodes(own):
    """(4, 25, k) nodes of straight own tracks (n, e, vn, ve) every 5 s, and the samples they make."""
    t = np.arange(25) * STEP_S
    nodes = np.array([[(n + vn * t), (e + ve * t), np.full(25, vn), np.full(25, ve)] for n, e, vn, ve in own])
    nodes = np.ascontiguousarray(nodes.transpose(1, 2, 0))
    return nodes, hermite_samples(nodes, BASIS, FIRST)


def kernel(nodes, *args):
    return cpa_kernel(nodes, BASIS, FIRST, STEP_S, TIME, *args)


def python_hazard(own_n, own_e, own_vn, own_ve, tn, te, tvn, tve, safe_m):
    """C R at every sample (0 at j = 0 and outside d_safe), with plain floats and loops (own arrays per sample)."""
    values = [0.0]
    for j in range(1, len(TIME)):
        d = math.hypot(tn[j] - own_n[j], te[j] - own_e[j])
        c = K_COLL * ((own_vn[j] - tvn) ** 2 + (own_ve[j] - tve) ** 2)
        values.append(c * (safe_m / max(d, 1.0)) ** Q / TIME[j] ** P if d <= safe_m else 0.0)
    return values


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(coord, coord, vel, vel), min_size=1, max_size=3),
       st.lists(st.tuples(coord, coord, vel, vel), min_size=1, max_size=4), st.data())
def test_kernel_matches_brute_force_and_closed_form(own, targets, data):
    counted = np.array(data.draw(st.lists(st.booleans(), min_size=len(targets), max_size=len(targets))))
    safe = np.array([data.draw(st.floats(50.0, 400.0)) for _ in targets])
    nodes, (on, oe, ovn, ove) = straight_nodes(own)
    tgt_tracks = [straight(*t) for t in targets]
    tn, te = np.array([t[0] for t in tgt_tracks]), np.array([t[1] for t in tgt_tracks])
    tvn, tve = np.array([t[2] for t in targets]), np.array([t[3] for t in targets])
    t_course = np.array([data.draw(st.floats(-math.pi, math.pi)) for _ in targets])
    own_course = 0.3  # the heading used when the own ship is (nearly) stopped
    values, side, ahead = kernel(nodes, tn, te, tvn, tve, t_course, own_course, safe, counted, K_COLL, P, Q)
    cpa, tcpa, aspect, hazard, hazard_t = (values[row] for row in (CPA_M, TCPA_S, ASPECT_RAD, HAZARD, HAZARD_TIME_S))
    for k, o in enumerate(own):
        for i, t in enumerate(targets):
            d = [math.hypot(tn[i, j] - on[k, j], te[i, j] - oe[k, j]) for j in range(len(TIME))]
            j = int(np.argmin(d))
            assert math.isclose(cpa[k, i], d[j], rel_tol=1e-12, abs_tol=1e-9)
            # the kernel's CPA sample is a closest one (two samples may tie to rounding: either is right)
            jk = int(np.flatnonzero(tcpa[k, i] == TIME)[0])
            assert math.isclose(d[jk], d[j], rel_tol=1e-12, abs_tol=1e-9)
            # passing geometry at that sample, from plain trigonometry
            rel_n, rel_e = tn[i, jk] - on[k, jk], te[i, jk] - oe[k, jk]
            heading = math.atan2(o[3], o[2]) if math.hypot(o[2], o[3]) > 0.1 else own_course
            beta = math.remainder(math.atan2(rel_e, rel_n) - heading, 2.0 * math.pi)
            if 1e-9 < abs(beta) < math.pi - 1e-9:  # off the ties dead ahead and dead astern
                assert side[k, i] == (1 if beta > 0.0 else -1)
            along = -rel_n * math.cos(t_course[i]) - rel_e * math.sin(t_course[i])
            if abs(along - 1e-6) > 1e-9:
                assert bool(ahead[k, i]) == (along > 1e-6)
            expected_aspect = math.atan2(-rel_e, -rel_n) - t_course[i]
            assert -math.pi <= aspect[k, i] < math.pi
            assert math.isclose(math.cos(aspect[k, i]), math.cos(expected_aspect), abs_tol=1e-9)
            assert math.isclose(math.sin(aspect[k, i]), math.sin(expected_aspect), abs_tol=1e-9)
            # within the sampled window the closed form bounds the sampled CPA from below
            d_cf, t_cf = (float(x) for x in cpa_tcpa(t[0] - o[0], t[1] - o[1], t[2] - o[2], t[3] - o[3]))
            assert cpa[k, i] >= d_cf - 1e-4  # 0.1 mm: the closed form loses digits to cancellation near d = 0
            if t_cf <= TIME[-1]:
                rel_speed = math.hypot(t[2] - o[2], t[3] - o[3])
                assert cpa[k, i] <= d_cf + rel_speed * 0.25 + 1e-6
            if counted[i]:
                values = python_hazard(on[k], oe[k], ovn[k], ove[k], tn[i], te[i], t[2], t[3], safe[i])
                top = max(values)
                assert math.isclose(hazard[k, i], top, rel_tol=1e-9, abs_tol=1e-12)
                if top == 0.0:
                    assert math.isnan(hazard_t[k, i])
                else:  # the time of the maximum
                    assert math.isclose(values[round(float(hazard_t[k, i]) / 0.5)], top, rel_tol=1e-9)
            else:
                assert hazard[k, i] == 0.0 and math.isnan(hazard_t[k, i])


def test_hazard_hand_example():
    # own ship still at the origin, target 100 m north closing at 5 m/s, d_safe 200 m: at t = 10 s the target
    # is 50 m off: C = 0.5 * 25, R = (200 / 50)^4 / sqrt(10); the maximum is at the closest sample (t = 20 s, d = 0)
    # where d is clamped to 1 m: C R = 12.5 * 200^4 / sqrt(20)
    nodes, _ = straight_nodes([(0.0, 0.0, 0.0, 0.0)])
    tn, te = np.array([100.0 - 5.0 * TIME]), np.zeros((1, len(TIME)))
    values, _, _ = kernel(nodes, tn, te, np.array([-5.0]), np.array([0.0]), np.array([math.pi]), 0.0,
                          np.array([200.0]), np.array([True]), K_COLL, P, Q)
    cpa, tcpa, hazard, hazard_t = (values[row][0, 0] for row in (CPA_M, TCPA_S, HAZARD, HAZARD_TIME_S))
    assert (cpa, tcpa, hazard_t) == (0.0, 20.0, 20.0)
    assert math.isclose(hazard, 12.5 * 200.0**4 / math.sqrt(20.0), rel_tol=1e-12)
