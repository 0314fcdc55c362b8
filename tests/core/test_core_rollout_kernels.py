"""The rollout's trigonometry-free kernels against the C library, and the rollout against a plain stepping loop.

The own-ship rollout carries (cos χ, sin χ) from step to step, rotating it by Taylor polynomials of each stage's
turn (``turn_kernel``), takes the LOS direction from the leg's cos/sin by algebra (``los_direction_from_cross``), and
wraps angles without a division branch (``wrap_kernel``): each is checked here against the C library's cos, sin
and atan (Python's ``math``) and numpy's modulo, over generated angles and rates. Tolerances: one rotation
cos χ cos δ − sin χ sin δ rounds three times (≤ 1.5 ulp of 1 ≈ 3.3e-16) on top of the polynomials' ≤ 1 ulp, so
4.5e-16 per rotation; a carried direction drifts by at most that per step, so 600 steps stay within 3e-13.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from colav_explain.planner.params import SbmpcParams
from colav_explain.planner.prediction import _holding, node_count, predict_own
from colav_explain.sim.guidance import (
    RouteGeometry,
    active_leg_kernel,
    guide_kernel,
    leg_done_kernel,
    leg_kernel,
    los_direction_from_cross,
    los_kernel,
)
from colav_explain.sim.vessel_models import (
    NEAR_COMMAND_RAD,
    SMALL_TURN_RAD,
    _wrap_once,
    rk4_kernel,
    rk4_turning,
    small_turns,
    turn_kernel,
    wrap_free,
    wrap_kernel,
)
from colav_explain.sim.vessels import FERRY, TELEMETRON, model_constants
from colav_explain.units import wrap_to_pi

ROTATION_TOL = 4.5e-16
PARAMS = SbmpcParams()
angle = st.floats(-math.pi, math.pi)
small_turn = st.floats(-SMALL_TURN_RAD, SMALL_TURN_RAD)


@settings(max_examples=400, deadline=None)
@given(course=angle, turn=small_turn)
def test_taylor_rotation_matches_the_c_library(course, turn):
    cos_new, sin_new = turn_kernel(math.cos(course), math.sin(course), turn, False)
    assert abs(cos_new - math.cos(course + turn)) <= ROTATION_TOL + 1.2e-16  # + the rounding of course + turn
    assert abs(sin_new - math.sin(course + turn)) <= ROTATION_TOL + 1.2e-16
    # from χ = 0 the rotation is cos δ, sin δ themselves: sin δ to a relative 2 ulp, cos δ to 1 ulp
    cos_d, sin_d = turn_kernel(1.0, 0.0, turn, False)
    assert abs(cos_d - math.cos(turn)) <= 2.3e-16
    assert abs(sin_d - math.sin(turn)) <= 4.5e-16 * abs(turn) + 1e-300


@settings(max_examples=200, deadline=None)
@given(course=angle, turn=st.floats(-20.0, 20.0))
def test_large_turns_call_the_c_library_and_small_ones_the_polynomials(course, turn):
    c, s = math.cos(course), math.sin(course)
    cos_new, sin_new = turn_kernel(c, s, turn, True)
    if abs(turn) > SMALL_TURN_RAD:  # exactly the C library's cos δ, sin δ, rotated
        cd, sd = math.cos(turn), math.sin(turn)
        assert (cos_new, sin_new) == (c * cd - s * sd, s * cd + c * sd)
    else:
        assert (cos_new, sin_new) == turn_kernel(c, s, turn, False)


@settings(max_examples=300, deadline=None)
@given(north=st.floats(-5000.0, 5000.0), east=st.floats(-5000.0, 5000.0), leg_deg=st.floats(-180.0, 180.0),
       lookahead=st.floats(20.0, 2000.0))
def test_los_direction_by_algebra_matches_cos_sin_of_alpha_minus_atan(north, east, leg_deg, lookahead):
    a = math.radians(leg_deg)
    route = RouteGeometry.from_waypoints(((10.0, -20.0), (10.0 + 8000.0 * math.cos(a), -20.0 + 8000.0 * math.sin(a))),
                                         7.0, lookahead, 30.0)
    course = los_kernel(route.legs, lookahead, north, east, 0)
    cos_d, sin_d = los_direction_from_cross(route.legs, lookahead, 0, leg_kernel(route.legs, 0, north, east)[1])
    assert abs(cos_d - math.cos(course)) <= 1e-15
    assert abs(sin_d - math.sin(course)) <= 1e-15
    assert abs(math.hypot(cos_d, sin_d) - 1.0) <= 1e-15


@settings(max_examples=400, deadline=None)
@given(a=st.floats(-3.0 * math.pi, 3.0 * math.pi, exclude_max=True))
def test_branch_free_wrap_is_numpys_modulo_bit_for_bit(a):
    expected = float(wrap_to_pi(a))
    assert wrap_kernel(a) == expected
    assert _wrap_once(a) == expected
    assert -math.pi <= wrap_kernel(a) < math.pi


def test_wrap_at_the_edges_of_its_range():
    for a in (-3.0 * math.pi, -math.pi, -0.0, 0.0, math.pi, np.nextafter(math.pi, 0.0), 2.0 * math.pi,
              np.nextafter(3.0 * math.pi, 0.0), -np.nextafter(3.0 * math.pi, 0.0), 1e-300, -1e-300):
        assert wrap_kernel(a) == float(wrap_to_pi(a)) == _wrap_once(a), a
    # beyond ±3π the branch-free wrap still lands in range, within an ulp of numpy's exact modulo
    for a in (10.0, -10.0, 100.0, -1234.5):
        assert -math.pi <= wrap_kernel(a) < math.pi
        assert abs(wrap_kernel(a) - float(wrap_to_pi(a))) <= 4.0 * np.spacing(abs(a))


commands = st.lists(st.tuples(st.floats(-2.0 * math.pi, 2.0 * math.pi), st.floats(-2.0, 20.0)), min_size=1,
                    max_size=12)


@settings(max_examples=60, deadline=None)
@given(course=angle, speed=st.floats(0.0, 17.0), cmds=commands, model=st.sampled_from([TELEMETRON, FERRY]),
       dt=st.sampled_from([0.5, 5.0, 10.0]))
def test_the_carried_direction_stays_the_c_librarys_cos_sin_of_the_course(course, speed, cmds, model, dt):
    # 600 steps, the command changed every 50: the carried (cos, sin) against libm cos/sin of the course itself
    constants = model_constants(model)
    n, e, c, cc, sc, u = 0.0, 0.0, course, math.cos(course), math.sin(course), speed
    for i in range(600):
        cmd, ucmd = cmds[(i // 50) % len(cmds)]
        step = rk4_turning(n, e, c, cc, sc, u, cmd, ucmd, constants, dt, True)
        if small_turns(constants, dt) and wrap_free(c, cmd):  # the vectorised rollout's variant: the same numbers
            assert rk4_turning(n, e, c, cc, sc, u, cmd, ucmd, constants, dt, False) == step
        n, e, c, cc, sc, u = step
        assert abs(cc - math.cos(c)) <= 3e-13 and abs(sc - math.sin(c)) <= 3e-13
    # and the simulator's step (libm cos/sin of the state's course) is the same step
    assert rk4_kernel(n, e, c, u, cmds[0][0], cmds[0][1], constants, dt) == \
        tuple(x for i, x in enumerate(rk4_turning(n, e, c, math.cos(c), math.sin(c), u, cmds[0][0], cmds[0][1],
                                                  constants, dt, True)) if i not in (3, 4))


@settings(max_examples=400, deadline=None)
@given(course=angle, error=st.floats(-NEAR_COMMAND_RAD, NEAR_COMMAND_RAD), speed=st.floats(0.0, 17.0),
       speed_cmd=st.floats(-2.0, 20.0), model=st.sampled_from([TELEMETRON, FERRY]), dt=st.sampled_from([0.5, 5.0]))
def test_the_vectorised_step_is_the_general_one_bit_for_bit_wherever_its_angles_need_one_wrap(course, error, speed,
                                                                                              speed_cmd, model, dt):
    # the call-free variant wraps χ_d − χ and χ + turn by one ±2π select: within wrap_free's bounds (|χ| <= π,
    # |χ_d − χ| <= 3π − 0.5, to their very edges) it is the general step, which wraps by the modulo, bit for bit
    constants = model_constants(model)
    assert small_turns(constants, dt)
    for c in (course, math.pi, -math.pi):
        cmd = c + error
        if not wrap_free(c, cmd):  # the sum rounded past the bound
            continue
        args = (10.0, -20.0, c, math.cos(c), math.sin(c), speed, cmd, speed_cmd, constants, dt)
        assert rk4_turning(*args, False) == rk4_turning(*args, True)


def test_wrap_free_bounds_the_angles_the_vectorised_step_wraps():
    assert wrap_free(math.pi, math.pi + NEAR_COMMAND_RAD) and wrap_free(-math.pi, -math.pi - NEAR_COMMAND_RAD)
    assert not wrap_free(np.nextafter(math.pi, 4.0), 0.0)  # an unwrapped course
    assert not wrap_free(0.0, np.nextafter(NEAR_COMMAND_RAD, 10.0))
    # the bound keeps χ_d − χ + π inside [−2π, 4π), where one select wraps as the modulo does
    assert -2.0 * math.pi < -NEAR_COMMAND_RAD + math.pi and NEAR_COMMAND_RAD + math.pi < 4.0 * math.pi - 0.4


@settings(max_examples=300, deadline=None)
@given(north=st.floats(-3000.0, 6000.0), east=st.floats(-3000.0, 3000.0), leg=st.integers(0, 2))
def test_leg_switching_by_test_then_switch_is_the_guide_kernels(north, east, leg):
    # the rollout tests the active leg once (leg_done_kernel) and switches only then (active_leg_kernel from the
    # next leg): the same leg as guide_kernel's loop, and active_leg_kernel is the leg guide_kernel returns
    route = RouteGeometry.from_waypoints(((0.0, 0.0), (1500.0, 300.0), (3000.0, -900.0), (3100.0, -950.0)), 7.0,
                                         300.0, 150.0)
    legs, lookahead, radius = route.kernel_args()
    course, expected = guide_kernel(legs, lookahead, radius, north, east, leg)
    switched = active_leg_kernel(legs, radius, north, east, leg + 1) if leg_done_kernel(legs, radius, north, east,
                                                                                         leg) else leg
    assert switched == expected == active_leg_kernel(legs, radius, north, east, leg)
    assert course == los_kernel(legs, lookahead, north, east, expected)


def _released_by_definition(north, east, vn, ve, back_vn, back_ve, on_route, route_vn, route_ve, targets):
    """Every target passed and clear (range opening, outside d_safe), resuming keeps the CPA outside d_safe, and so
    does sailing the route itself: from ``on_route`` (the ship's foot on the leg) at (route_vn, route_ve), now and at
    the CPA."""
    for tn, te, tvn, tve, safe in targets:
        pn, pe = tn - north, te - east
        if not (pn * (tvn - vn) + pe * (tve - ve) > 0.0 and pn * pn + pe * pe > safe * safe):
            return False
        wn, we = tvn - back_vn, tve - back_ve
        closing = -(pn * wn + pe * we)
        if closing > 0.0 and wn * wn + we * we > 0.0:
            tc = closing / (wn * wn + we * we)
            if (pn + wn * tc) ** 2 + (pe + we * tc) ** 2 <= safe * safe:
                return False
        rn, re = tn - on_route[0], te - on_route[1]
        un, ue = tvn - route_vn, tve - route_ve
        closing = -(rn * un + re * ue)
        tc = closing / (un * un + ue * ue) if closing > 0.0 and un * un + ue * ue > 0.0 else 0.0
        if (rn + un * tc) ** 2 + (re + ue * tc) ** 2 <= safe * safe:
            return False
    return True


target = st.tuples(st.floats(-2000.0, 2000.0), st.floats(-2000.0, 2000.0), st.floats(-8.0, 8.0),
                   st.floats(-8.0, 8.0), st.floats(50.0, 600.0))


@settings(max_examples=400, deadline=None)
@given(north=st.floats(-1000.0, 1000.0), east=st.floats(-1000.0, 1000.0), vn=st.floats(-8.0, 8.0),
       ve=st.floats(-8.0, 8.0), targets=st.lists(target, min_size=1, max_size=6))
def test_the_release_test_answers_the_definition_from_any_first_target(north, east, vn, ve, targets):
    # _holding tries the targets from the one that held the offset last; the answer (released or not) is the
    # definition's whatever the first, and a target it names does hold the offset on its own
    # the direction to resume along is the LOS direction from the cross-track error (tested above against the C
    # library); what is checked here is the release logic; the ship's foot on the leg is its along-track distance
    # along the leg's direction from the leg's start (the origin), the kernel's the position less the cross-track
    # error along the leg's normal
    route = RouteGeometry.from_waypoints(((0.0, 0.0), (3000.0, 1000.0)), 7.0, 300.0, 150.0)
    legs, lookahead, _ = route.kernel_args()
    angle = math.atan2(1000.0, 3000.0)
    along = north * math.cos(angle) + east * math.sin(angle)
    on_route = (along * math.cos(angle), along * math.sin(angle))
    cross = -north * math.sin(angle) + east * math.cos(angle)
    back_cos, back_sin = los_direction_from_cross(legs, lookahead, 0, cross)
    resume = (7.0 * back_cos, 7.0 * back_sin, on_route, 7.0 * math.cos(angle), 7.0 * math.sin(angle))
    tn, te, tvn, tve, safe = (np.array(column, dtype=np.float64) for column in zip(*targets, strict=True))
    expected = _released_by_definition(north, east, vn, ve, *resume, targets)
    for first in range(len(targets)):
        held_by = _holding(north, east, vn, ve, legs, lookahead, 0, cross, 7.0, tn, te, tvn, tve, safe * safe, first)
        assert (held_by < 0) == expected
        if held_by >= 0:
            assert not _released_by_definition(north, east, vn, ve, *resume, [targets[held_by]])


def test_an_overtaker_abeam_is_not_released_onto_the_route_ahead_of_the_overtaken_vessel():
    # the own ship, 1 000 m to port of its route at 9 m/s parallel to it, has drawn 100 m ahead of the 6 m/s vessel it
    # overtakes on the route: the range opens, and the LOS line back to the route at 7 m/s (at 73° to it) would
    # cross the vessel's track well ahead of it (CPA 426 m, outside d_safe = 200 m); but the return flattens onto
    # the route, and sailing the route from the ship's foot on it runs 100 m ahead of the vessel's bow: the vessel
    # holds the offset until that foot is d_safe ahead of it (250 m ahead: released)
    route = RouteGeometry.from_waypoints(((0.0, 0.0), (5000.0, 0.0)), 7.0, 300.0, 150.0)
    legs, lookahead, _ = route.kernel_args()
    tvn, tve, safe2 = np.array([6.0]), np.array([0.0]), np.array([200.0 ** 2])
    back_cos, back_sin = los_direction_from_cross(legs, lookahead, 0, -1000.0)
    for ahead_m, held in ((100.0, 0), (250.0, -1)):
        tn, te = np.array([1000.0 - ahead_m]), np.array([0.0])
        vessel = [(tn[0], 0.0, 6.0, 0.0, 200.0)]
        # passed and clear, and the LOS line clear: the same route check made from the ship's own position (1 000 m
        # off the vessel's track) releases; from its foot on the route only the farther vessel is clear
        assert _released_by_definition(1000.0, -1000.0, 9.0, 0.0, 7.0 * back_cos, 7.0 * back_sin, (1000.0, -1000.0),
                                       7.0, 0.0, vessel)
        assert _released_by_definition(1000.0, -1000.0, 9.0, 0.0, 7.0 * back_cos, 7.0 * back_sin, (1000.0, 0.0), 7.0,
                                       0.0, vessel) == (held < 0)
        assert _holding(1000.0, -1000.0, 9.0, 0.0, legs, lookahead, 0, -1000.0, 7.0, tn, te, tvn, tve, safe2, 0) == held


def _stepped_nodes(route, model, course_rad, offset, factor, params):
    """The rollout's nodes by a plain loop of the simulator's kernels: LOS, then rk4_kernel (libm cos/sin)."""
    constants = model_constants(model)
    n, e, c, u, leg = 0.0, 0.0, course_rad, route.speed_mps, 0
    rows = []
    for _ in range(node_count(params.prediction_step_s, params.sample_step_s, params.n_samples) + 1):
        rows.append((n, e, u * math.cos(c), u * math.sin(c)))
        ref, leg = guide_kernel(*route.kernel_args(), n, e, leg)
        n, e, c, u = rk4_kernel(n, e, c, u, ref + offset, route.speed_mps * factor, constants,
                                params.prediction_step_s)
    return np.array(rows)


@pytest.mark.parametrize(("model", "step_s", "course_rad"), [(TELEMETRON, 5.0, 0.3), (TELEMETRON, 10.0, 0.3),
                                                            (FERRY, 10.0, 0.3), (TELEMETRON, 5.0, 0.3 + 2.0 * math.pi)])
def test_lock_step_rollout_is_a_plain_loop_of_the_simulators_kernels(model, step_s, course_rad):
    # no target: every offset is held for the whole horizon; a dog-leg route makes LOS switch legs and turn.
    # Telemetron at 10 s (r_max·dt = 1.75 rad) takes the rollout's general path, the others the vectorised one,
    # but for a first step from an unwrapped course (0.3 + 2π: not wrap_free), which takes the general one.
    params = SbmpcParams(prediction_step_s=step_s)
    assert small_turns(model_constants(model), step_s) == (step_s * model.max_turn_rate_rad_s <= SMALL_TURN_RAD)
    route = RouteGeometry.from_waypoints(((0.0, 0.0), (1500.0, 300.0), (3000.0, -900.0)), 7.0, model.lookahead_m,
                                         model.acceptance_radius_m)
    offs = np.radians(np.tile([-90.0, -45.0, -15.0, 0.0, 15.0, 45.0, 90.0], 2))
    facs = np.repeat([1.0, 0.5], 7)
    none = np.zeros(0)
    pred = predict_own(0.0, 0.0, course_rad, 7.0, 0, route, model, offs, facs, none, none, none, none, none, params)
    per_node = round(step_s / params.sample_step_s)
    for k, (off, fac) in enumerate(zip(offs, facs, strict=True)):
        nodes = _stepped_nodes(route, model, course_rad, off, fac, params)
        at_nodes = slice(0, None, per_node)
        got = np.stack((pred.north_m[k, at_nodes], pred.east_m[k, at_nodes], pred.velocity_north_mps[k, at_nodes],
                        pred.velocity_east_mps[k, at_nodes]), axis=1)
        np.testing.assert_allclose(got, nodes[:got.shape[0]], rtol=0, atol=1e-9)
    assert np.all(np.isinf(pred.return_time_s))


def test_rollout_is_deterministic_bit_for_bit():
    from colav_explain.bench import bench_observation
    from colav_explain.planner.sbmpc import candidate_grid

    obs = bench_observation(4)
    own, tg = obs.own, obs.targets
    offs, facs, _ = candidate_grid(PARAMS)
    vn, ve = tg.velocity()
    args = (own.north_m, own.east_m, own.course_rad, own.speed_mps, 0, own.route, own.model, offs, facs, tg.north_m,
            tg.east_m, vn, ve, np.full(tg.count, 150.0), PARAMS)
    a, b = predict_own(*args), predict_own(*args)
    for name in ("north_m", "east_m", "velocity_north_mps", "velocity_east_mps", "return_time_s"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    assert np.isfinite(a.return_time_s).any()  # the release of held offsets was exercised

