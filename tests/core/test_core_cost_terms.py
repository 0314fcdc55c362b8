"""The seven cost terms (planner/cost.py) and their sum in plan(), against hand values and the prediction."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from colav_explain.planner import cost as costs
from colav_explain.planner.params import SbmpcParams
from colav_explain.planner.sbmpc import NOMINAL_MEMORY, PlannerMemory, plan
from colav_explain.sim.vessels import TELEMETRON

PARAMS = SbmpcParams()
HAZARD_TERMS = ("collision", "colregs", "transition")
RUNS_CHECKED = ["trial-1-head-on", "trial-2-crossing", "crossing-stand-on", "overtaking", "overtaken", "imazu-13"]
L = TELEMETRON.length_m  # targets below are Telemetrons too


def head_on(observation_of):
    # reciprocal courses, target 900 m ahead and 20 m to starboard: CPA 20 m after 56.25 s
    return observation_of((0.0, 0.0, 0.0, 8.0), [("TS1", 900.0, 20.0, 180.0, 8.0)])


def give_way(observation_of):
    # target 990 m away on the starboard bow, crossing right to left; both reach (700, 0) together at 87.5 s
    return observation_of((0.0, 0.0, 0.0, 8.0), [("TS1", 700.0, 700.0, 270.0, 8.0)])


def stand_on(observation_of):
    return observation_of((0.0, 0.0, 0.0, 8.0), [("TS1", 700.0, -700.0, 90.0, 8.0)])


def manoeuvre_terms(offsets, factors, params=PARAMS, last_offset=0.0, last_factor=1.0):
    """The seven terms of these candidates with no target about (``cost.cost_terms`` over empty measures)."""
    offsets, factors = np.asarray(offsets, dtype=float), np.asarray(factors, dtype=float)
    k = len(offsets)
    m = costs.Measures(np.zeros((7, k, 0)), np.zeros((k, 0), np.int64), np.zeros((k, 0), bool), np.zeros((2, k, 0)),
                       np.zeros((2, k, 0), np.int64))
    terms, _ = costs.cost_terms(m, np.zeros(0, dtype=np.int64), offsets, factors, params, last_offset, last_factor)
    return terms


def passing_side(p, k, i):
    """+1 if target i is on own starboard side at candidate k's closest approach (from the predicted tracks)."""
    pr = p.prediction
    dn = p.targets_north_m[i] - pr.north_m[k]
    de = p.targets_east_m[i] - pr.east_m[k]
    j = int(np.argmin(np.hypot(dn, de)))
    # sign of (own velocity x line of sight): positive = target to starboard (NED, clockwise)
    cross = pr.velocity_north_mps[k, j] * de[j] - pr.velocity_east_mps[k, j] * dn[j]
    return 1 if cross > 0 else -1


def min_distance_after_start(p, k, i):
    pr = p.prediction
    dn = p.targets_north_m[i, 1:] - pr.north_m[k, 1:]
    de = p.targets_east_m[i, 1:] - pr.east_m[k, 1:]
    return float(np.hypot(dn, de).min())


# ---------------------------------------------------------------- the manoeuvring terms, as functions


def test_speed_deviation_decreasing_in_p_and_zero_at_nominal():
    p = np.array([0.0, 0.25, 0.5, 0.75, 1.0])
    f = manoeuvre_terms(np.zeros_like(p), p)["speed_deviation"]
    assert np.all(np.diff(f) < 0)
    assert f[-1] == 0.0
    np.testing.assert_allclose(f, PARAMS.k_p * (1.0 - p))  # K_P (1 - P), reference §2.1


def test_course_deviation_increasing_in_magnitude_and_port_costs_more():
    mag = np.radians([0.0, 15.0, 30.0, 45.0, 60.0, 90.0])
    stbd = manoeuvre_terms(mag, np.ones_like(mag))["course_deviation"]
    port = manoeuvre_terms(-mag, np.ones_like(mag))["course_deviation"]
    assert stbd[0] == 0.0 and port[0] == 0.0
    assert np.all(np.diff(stbd) > 0) and np.all(np.diff(port) > 0)
    assert np.all(port[1:] > stbd[1:])
    np.testing.assert_allclose(stbd, PARAMS.k_chi_starboard * mag**2)
    np.testing.assert_allclose(port, PARAMS.k_chi_port * mag**2)


@pytest.mark.parametrize("last", [1.0, 0.5, 0.0])
def test_speed_change_zero_at_last_and_growing_away(last):
    p = np.linspace(0.0, 1.0, 21)
    f = manoeuvre_terms(np.zeros_like(p), p, last_factor=last)["speed_change"]
    i_last = int(np.argmin(np.abs(p - last)))
    assert f[i_last] == 0.0
    assert np.all(np.diff(f[: i_last + 1]) < 0) and np.all(np.diff(f[i_last:]) > 0)
    assert np.all(f >= 0.0)


@pytest.mark.parametrize("last_deg", [0.0, 30.0, -45.0, 90.0])
def test_course_change_zero_at_last_and_growing_away(last_deg):
    offsets = np.radians(np.arange(-90.0, 91.0, 15.0))
    last = math.radians(last_deg)
    f = manoeuvre_terms(offsets, np.ones_like(offsets), last_offset=last)["course_change"]
    # Rule 8(b): a change under min_alteration_rad (30°) also pays switch_cost; the quadratic part grows away
    change = offsets - last
    small = PARAMS.switch_cost * ((change != 0.0) & (np.abs(change) < PARAMS.min_alteration_rad - 1e-12))
    quadratic = f - small
    i_last = int(np.argmin(np.abs(offsets - last)))
    assert f[i_last] == 0.0
    assert np.all(np.diff(quadratic[: i_last + 1]) < 0) and np.all(np.diff(quadratic[i_last:]) > 0)
    # a change to port costs more than the same change to starboard (K_Δχ port 1.2 > starboard 0.9)
    d = math.radians(15.0)
    to_stbd = manoeuvre_terms([last + d], [1.0], last_offset=last)["course_change"][0]
    to_port = manoeuvre_terms([last - d], [1.0], last_offset=last)["course_change"][0]
    assert to_port > to_stbd > 0.0
    assert to_stbd == pytest.approx(PARAMS.k_dchi_starboard * d * d + PARAMS.switch_cost)
    assert to_port == pytest.approx(PARAMS.k_dchi_port * d * d + PARAMS.switch_cost)


# ---------------------------------------------------------------- the hazard terms, in plan()


def test_collision_term_positive_on_collision_course_and_hand_value(observation_of):
    p = plan(head_on(observation_of), NOMINAL_MEMORY, PARAMS)
    assert p.active
    k = p.nominal_index
    safe = PARAMS.d_safe_m + 0.5 * (L + L)
    assert float(p.safe_distance_m[0]) == pytest.approx(safe)
    # Hand computation for the nominal candidate (straight line, both at 8 m/s): d(t) = hypot(900 - 16 t, 20),
    # C = K_coll |v_own - v_i|² = K_coll 16², R = (d_safe,i / d)^q / t^p on the cost samples t > 0.
    t = np.arange(1, PARAMS.n_samples + 1) * PARAMS.sample_step_s
    d = np.hypot(900.0 - 16.0 * t, 20.0)
    risk = np.where(d <= safe, (safe / d) ** PARAMS.q_exponent / t**PARAMS.p_exponent, 0.0)
    expected = float((PARAMS.k_coll * 16.0**2 * risk).max())
    assert expected > 1000.0
    assert float(p.costs["collision"][k]) == pytest.approx(expected, rel=1e-6)


@pytest.mark.parametrize("case", [head_on, give_way, stand_on], ids=["head-on", "give-way", "stand-on"])
def test_collision_term_zero_exactly_when_predicted_track_stays_outside_safety_distance(observation_of, case):
    p = plan(case(observation_of), NOMINAL_MEMORY, PARAMS)
    assert p.active
    safe = float(p.safe_distance_m[0])
    outside = inside = 0
    for k in range(p.n_candidates):
        dmin = min_distance_after_start(p, k, 0)
        if dmin > safe * (1 + 1e-9):
            assert p.costs["collision"][k] == 0.0, k
            outside += 1
        elif dmin < safe * (1 - 1e-9):
            assert p.costs["collision"][k] > 0.0, k
            inside += 1
    assert outside > 0 and inside > 0  # the geometry exercises both branches
    assert p.costs["collision"][p.nominal_index] > 0.0


def test_colregs_head_on_port_turn_costs_kappa_against_starboard_port_to_port_costs_nothing(observation_of):
    # Rule 14(a): a port turn or a starboard-to-starboard passing works against the other ship's starboard turn
    p = plan(head_on(observation_of), NOMINAL_MEMORY, PARAMS)
    assert p.encounter.situation[0] == 1  # head-on
    port_to_port = 0
    for k in range(p.n_candidates):
        chi = float(p.course_offsets_rad[k])
        if chi < 0 and float(p.measures.cpa_m[k, 0]) < PARAMS.d_close_m:
            assert p.costs["colregs"][k] == PARAMS.kappa_against, k
        # a stopped ship (P = 0) has no passing side to speak of; judge the moving candidates
        if chi > 0 and float(p.speed_factors[k]) > 0 and passing_side(p, k, 0) < 0:
            assert p.costs["colregs"][k] == 0.0, k
            port_to_port += 1
    assert port_to_port >= 8
    k30 = p.candidate_index(math.radians(30.0), 1.0)
    assert passing_side(p, k30, 0) == -1 and p.costs["colregs"][k30] == 0.0
    kp30 = p.candidate_index(math.radians(-30.0), 1.0)
    assert p.costs["colregs"][kp30] == PARAMS.kappa_against
    # holding on, the target (20 m to starboard) passes starboard to starboard: a Rule 14 violation
    assert passing_side(p, p.nominal_index, 0) == 1
    assert p.costs["colregs"][p.nominal_index] == PARAMS.kappa_against


def test_colregs_crossing_give_way_port_turn_and_crossing_ahead(observation_of):
    p = plan(give_way(observation_of), NOMINAL_MEMORY, PARAMS)
    assert p.encounter.situation[0] == 4  # crossing-give-way
    for k in range(p.n_candidates):
        if float(p.course_offsets_rad[k]) < 0 and float(p.measures.cpa_m[k, 0]) < PARAMS.d_close_m:
            assert p.costs["colregs"][k] == PARAMS.kappa, k
    # a hard starboard turn passes astern of the target: compliant
    k = p.candidate_index(math.radians(60.0), 1.0)
    assert passing_side(p, k, 0) == -1
    assert p.costs["colregs"][k] == 0.0
    # no candidate that turns to starboard or holds course triggers the port-move transition
    for k in range(p.n_candidates):
        if float(p.course_offsets_rad[k]) >= 0:
            assert p.costs["transition"][k] == 0.0, k


def test_colregs_stand_on_only_port_turns_violate_rule_17c(observation_of):
    p = plan(stand_on(observation_of), NOMINAL_MEMORY, PARAMS)
    assert p.encounter.situation[0] == 5  # crossing-stand-on
    for k in range(p.n_candidates):
        chi = float(p.course_offsets_rad[k])
        if chi >= 0:
            assert p.costs["colregs"][k] == 0.0, k
        elif float(p.measures.cpa_m[k, 0]) < PARAMS.d_close_m:
            assert p.costs["colregs"][k] == PARAMS.kappa_against, k  # 17(c) works against the give-way's action


# ---------------------------------------------------------------- every plan of a run


def _check_plan_sums(p):
    assert set(p.costs) == set(costs.COST_NAMES)
    acc = np.zeros(p.n_candidates)
    for name in costs.COST_NAMES:
        term = p.costs[name]
        assert term.shape == (p.n_candidates,)
        assert np.all(term >= 0.0), name
        assert np.all(np.isfinite(term)), name
        acc = acc + term
    assert np.all(p.total_cost == acc)  # exactly the sum of the seven terms
    assert p.total_cost[p.chosen_index] == p.total_cost.min()
    # exact ties go to the smaller |χ_ca|, then the higher P, then starboard (sbmpc._choose docstring)
    ties = np.flatnonzero(p.total_cost == p.total_cost.min())
    key = min(ties, key=lambda k: (abs(p.course_offsets_rad[k]), -p.speed_factors[k], -p.course_offsets_rad[k]))
    assert p.chosen_index == key
    assert float(p.course_offsets_rad[p.nominal_index]) == 0.0 and float(p.speed_factors[p.nominal_index]) == 1.0
    alone = manoeuvre_terms(p.course_offsets_rad, p.speed_factors, p.params)
    np.testing.assert_array_equal(p.costs["speed_deviation"], alone["speed_deviation"])
    np.testing.assert_array_equal(p.costs["course_deviation"], alone["course_deviation"])
    # the COLREG term is a sum over targets of κ or kappa_against
    n = p.observation.targets.count
    sums = {a * p.params.kappa + b * p.params.kappa_against for a in range(n + 1) for b in range(n + 1 - a)}
    assert set(np.unique(p.costs["colregs"])) <= sums
    assert set(np.unique(p.costs["transition"])) <= {0.0, p.params.kappa_tc}


@pytest.mark.parametrize("scenario_id", RUNS_CHECKED)
def test_every_plan_total_is_exact_sum_and_choice_is_argmin(run_by_id, scenario_id):
    run = run_by_id(scenario_id)
    assert len(run.plans) == math.floor(run.scenario.duration_s / run.params.period_s) + 1
    for p in run.plans:
        _check_plan_sums(p)


@pytest.mark.parametrize("case", [head_on, give_way, stand_on], ids=["head-on", "give-way", "stand-on"])
@pytest.mark.parametrize("memory", [NOMINAL_MEMORY, PlannerMemory(math.radians(30.0), 0.5),
                                    PlannerMemory(math.radians(-15.0), 1.0)], ids=["nominal", "stbd30-half", "port15"])
def test_constructed_plans_sum_and_memory_terms(observation_of, case, memory):
    p = plan(case(observation_of), memory, PARAMS)
    _check_plan_sums(p)
    k_last = p.candidate_index(memory.course_offset_rad, memory.speed_factor)
    assert p.costs["speed_change"][k_last] == 0.0 and p.costs["course_change"][k_last] == 0.0
    # a maneuver in force (memory not nominal, the planner active, last change long ago) adds switch_cost to
    # every other candidate: in course_change when χ_ca differs, else in speed_change
    switch = PARAMS.switch_cost if p.active and (memory.course_offset_rad, memory.speed_factor) != (0.0, 1.0) else 0.0
    other_course = p.course_offsets_rad != memory.course_offset_rad
    other_speed_only = (p.speed_factors != memory.speed_factor) & ~other_course
    np.testing.assert_array_equal(p.costs["speed_change"], PARAMS.k_dp * np.abs(p.speed_factors - memory.speed_factor)
                                  + switch * other_speed_only)
    change = p.course_offsets_rad - memory.course_offset_rad
    weight = np.where(change >= 0.0, PARAMS.k_dchi_starboard, PARAMS.k_dchi_port)
    small = (change != 0.0) & (np.abs(change) < math.radians(30.0) - 1e-12)  # Rule 8(b): under 30°
    np.testing.assert_array_equal(p.costs["course_change"], weight * change**2 + switch * other_course
                                  + PARAMS.switch_cost * small)


@pytest.mark.parametrize(("target", "situation"), [
    (("TS1", 900.0, 0.0, 180.0, 8.0), 1),    # head-on, dead ahead: Rule 14, both shall alter to starboard
    (("TS1", 700.0, 700.0, 270.0, 8.0), 4),  # crossing from starboard, same arrival time: Rule 15/16
], ids=["head-on dead ahead", "give-way crossing"])
def test_holding_on_into_a_collision_is_a_colregs_violation(observation_of, target, situation):
    # The give-way ship that keeps course and speed into a zero-CPA collision neither alters to starboard
    # (Rule 14) nor keeps out of the way (Rules 15, 16): f_CLRG must be κ for the nominal candidate,
    # whatever rounding decides about the "passing side" of a 0 m CPA.
    p = plan(observation_of((0.0, 0.0, 0.0, 8.0), [target]), NOMINAL_MEMORY, PARAMS)
    assert int(p.encounter.situation[0]) == situation
    k = p.nominal_index
    contact_m = 0.5 * (p.observation.own.model.length_m + float(p.observation.targets.length_m[0]))
    assert float(p.measures.cpa_m[k, 0]) < contact_m     # a collision course (sampled every 0.5 s)
    assert p.costs["colregs"][k] == PARAMS.kappa


@settings(max_examples=200, deadline=None)
@given(st.lists(st.sampled_from([0.0, 0.1, 0.7, 3.0, 9.0, 1e16, 1e-3]), max_size=400))
def test_target_sums_keep_numpy_bits(values):
    # the COLREG term sums the targets' weights in numpy's pairwise order: the bits of np.sum, whatever the count
    a = np.array(values, dtype=float)
    assert costs._pairwise_sum(a) == a.sum()
