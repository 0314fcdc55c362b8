"""The pruned CPA/hazard kernel (planner.cpa) against a brute-force pass over every sample, bit for bit.

The kernel evaluates the own ship's Hermite samples only on the node intervals that its lower bounds cannot rule
out. The truth here is the evaluation over all the samples, written out in plain Python floats from the eager
samples (``hermite_samples``), in the order of the kernel's formulas (module docstring of ``planner.cpa``): the
first sample of least d², the tail's closed form, the passing geometry at the CPA, the first sample of largest
C·R within d_safe,i. Generated trajectories (curving, stopped, with zero-length intervals), targets (straight,
stopped, or arbitrary sample tracks), ties of d² (integer lattices), and safety distances at exactly a sample's
distance.
"""

from __future__ import annotations

import math
import pickle

import numpy as np
from cpa_call import cpa_kernel
from hypothesis import given, settings
from hypothesis import strategies as st

from colav_explain.planner.cpa import CPA_M, HAZARD, HAZARD_TIME_S, TAIL_HAZARD, TCPA_S, _own_boxes, _target_boxes
from colav_explain.planner.params import SbmpcParams
from colav_explain.planner.prediction import _hermite_basis, hermite_samples, node_count, predict_own

TWO_PI = 2.0 * np.pi


def power(base, exponent):
    """numpy's shortcuts for a scalar exponent (the kernel's ``_power``)."""
    if exponent == 2.0:
        return base * base
    if exponent == 0.5:
        return math.sqrt(base)
    if exponent == 1.0:
        return base
    return base**exponent


def wrap(angle):
    shifted = angle + np.pi
    return shifted - math.floor(shifted / TWO_PI) * TWO_PI - np.pi


def brute_force(samples, time_s, tn, te, tvn, tve, t_course, own_course, safe, counted, k_coll, p, q, floor, tail_s):
    """The kernel's outputs from every sample, with plain floats and loops."""
    on, oe, ovn, ove = (np.asarray(a).tolist() for a in samples)
    n_cand, n_targets, n_j = len(on), len(tn), len(time_s)
    t = time_s.tolist()
    out = np.zeros((7, n_cand, n_targets))
    side = np.zeros((n_cand, n_targets), dtype=np.int64)
    ahead = np.zeros((n_cand, n_targets), dtype=bool)
    floor2, half_q, last = floor * floor, 0.5 * q, n_j - 1
    for k in range(n_cand):
        for i in range(n_targets):
            d2 = []
            for j in range(n_j):
                dn, de = float(tn[i, j]) - on[k][j], float(te[i, j]) - oe[k][j]
                d2.append(dn * dn + de * de)
            best = min(range(n_j), key=lambda j: (d2[j], j))
            out[0, k, i], out[1, k, i] = math.sqrt(d2[best]), t[best]
            rel_n, rel_e = float(tn[i, best]) - on[k][best], float(te[i, best]) - oe[k][best]
            vn_c, ve_c = ovn[k][best], ove[k][best]
            out[4, k, i] = out[6, k, i] = math.nan
            safe2 = float(safe[i]) * float(safe[i])
            rn, re = float(tn[i, last]) - on[k][last], float(te[i, last]) - oe[k][last]
            wn, we = float(tvn[i]) - ovn[k][last], float(tve[i]) - ove[k][last]
            w2, closing = wn * wn + we * we, -(rn * wn + re * we)
            if tail_s > 0.0 and w2 > 0.0 and closing > 0.0:
                t_tail = min(closing / w2, tail_s)
                cn, ce = rn + wn * t_tail, re + we * t_tail
                tail_d2 = cn * cn + ce * ce
                if tail_d2 < d2[best]:
                    out[0, k, i], out[1, k, i] = math.sqrt(tail_d2), t[last] + t_tail
                    rel_n, rel_e, vn_c, ve_c = cn, ce, ovn[k][last], ove[k][last]
                if counted[i] and tail_d2 <= safe2:
                    ratio = safe2 / (tail_d2 if tail_d2 >= 1.0 else 1.0)
                    value = k_coll * max(w2, floor2) * (power(ratio, half_q) / power(t[last] + t_tail, p))
                    out[5, k, i], out[6, k, i] = value, t[last] + t_tail
            heading = math.atan2(ve_c, vn_c) if math.hypot(vn_c, ve_c) > 0.1 else own_course
            side[k, i] = 1 if wrap(math.atan2(rel_e, rel_n) - heading) >= 0.0 else -1
            ahead[k, i] = (-rel_n * math.cos(t_course[i]) - rel_e * math.sin(t_course[i])) > 1e-6
            out[2, k, i] = wrap(math.atan2(-rel_e, -rel_n) - float(t_course[i]))
            if not counted[i] or d2[best] > safe2:
                continue
            top, top_j = 0.0, 0
            for j in range(1, n_j):
                if d2[j] <= safe2:
                    rvn, rve = ovn[k][j] - float(tvn[i]), ove[k][j] - float(tve[i])
                    ratio = safe2 / (d2[j] if d2[j] >= 1.0 else 1.0)
                    value = k_coll * max(rvn * rvn + rve * rve, floor2) * (power(ratio, half_q) / power(t[j], p))
                    if value > top:
                        top, top_j = value, j
            if top > 0.0:
                out[3, k, i], out[4, k, i] = top, t[top_j]
    return out, side, ahead


def assert_same(got, want):
    for g, w, name in zip(got, want, ("values", "side", "ahead"), strict=True):
        assert g.shape == w.shape and g.tobytes() == w.tobytes(), (name, g, w)


@st.composite
def trajectories(draw):
    """Nodes (4, n_nodes + 1, n_cand), the step and sample spacing, the basis: curving, stopped, repeated nodes."""
    step = draw(st.sampled_from([2.5, 5.0, 10.0]))
    sample = draw(st.sampled_from([0.5, 1.0, 1.3, 2.5, 5.0, 7.0]))
    n_samples = draw(st.integers(4, 90))
    n_nodes = node_count(step, sample, n_samples)
    n_cand = draw(st.integers(1, 4))
    kind = draw(st.sampled_from(["curving", "stopped", "lattice", "repeated"]))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    nodes = np.empty((4, n_nodes + 1, n_cand))
    for k in range(n_cand):
        if kind == "stopped" or (kind == "lattice"):
            p0 = rng.integers(-20, 20, 2).astype(float)
            nodes[0, :, k], nodes[1, :, k], nodes[2:, :, k] = p0[0], p0[1], 0.0
            continue
        speed, course, turn = rng.uniform(0.0, 9.0), rng.uniform(-np.pi, np.pi), rng.uniform(-0.2, 0.2)
        n, e = rng.uniform(-500, 500, 2)
        for c in range(n_nodes + 1):
            hold = kind == "repeated" and rng.random() < 0.4  # a zero-length interval: the ship stops for a step
            vn, ve = (0.0, 0.0) if hold else (speed * math.cos(course), speed * math.sin(course))
            nodes[:, c, k] = n, e, vn, ve
            n, e = n + vn * step, e + ve * step
            course += turn * rng.standard_normal()
    basis, first = _hermite_basis(step, sample, n_nodes, n_samples)
    time_s = np.arange(n_samples + 1) * sample
    return kind, step, nodes, basis, first, time_s


@st.composite
def encounters(draw):
    kind, step, nodes, basis, first, time_s = draw(trajectories())
    n_targets = draw(st.integers(1, 3))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    tn, te = np.empty((n_targets, time_s.size)), np.empty((n_targets, time_s.size))
    tvn, tve = np.empty(n_targets), np.empty(n_targets)
    for i in range(n_targets):
        track = draw(st.sampled_from(["straight", "stopped", "lattice"] if kind == "lattice" else ["straight",
                                                                                                   "stopped"]))
        if track == "lattice":  # arbitrary integer sample positions: many exact ties of d²
            tn[i], te[i] = rng.integers(-6, 7, time_s.size), rng.integers(-6, 7, time_s.size)
            tvn[i], tve[i] = rng.uniform(-3, 3, 2)
            continue
        n0, e0 = rng.uniform(-600, 600, 2)
        vn, ve = (0.0, 0.0) if track == "stopped" else tuple(rng.uniform(-9, 9, 2))
        tn[i], te[i], tvn[i], tve[i] = n0 + vn * time_s, e0 + ve * time_s, vn, ve
    samples = hermite_samples(nodes, basis, first)
    safe = rng.uniform(30.0, 400.0, n_targets)
    if draw(st.booleans()):  # d_safe,i at exactly the distance of some sample (when a double hits it)
        i, k, j = int(rng.integers(n_targets)), int(rng.integers(nodes.shape[2])), int(rng.integers(time_s.size))
        dn, de = tn[i, j] - samples[0, k, j], te[i, j] - samples[1, k, j]
        d2 = dn * dn + de * de
        root = math.sqrt(d2)
        for cand in (root, math.nextafter(root, 0.0), math.nextafter(root, math.inf)):
            if cand * cand == d2:
                safe[i] = cand
    counted = rng.random(n_targets) < 0.8
    course = rng.uniform(-np.pi, np.pi, n_targets)
    return step, nodes, basis, first, time_s, samples, tn, te, tvn, tve, course, safe, counted


@settings(max_examples=300, deadline=None)
@given(encounters(), st.sampled_from([(0.5, 4.0), (1.0, 2.0), (2.0, 1.0), (0.5, 1.0)]),
       st.sampled_from([0.0, 5.0]), st.sampled_from([0.0, 60.0, 300.0]))
def test_pruned_kernel_is_the_brute_force_over_every_sample_bit_for_bit(case, exponents, floor, tail_s):
    step, nodes, basis, first, time_s, samples, tn, te, tvn, tve, course, safe, counted = case
    p, q = exponents
    args = (tn, te, tvn, tve, course, 0.3, safe, counted, 0.5, p, q, floor, tail_s)
    got = cpa_kernel(nodes, basis, first, step, time_s, *args)
    assert_same(got, brute_force(samples, time_s, *args))


@settings(max_examples=200, deadline=None)
@given(encounters(), st.sampled_from([0.0, 120.0]))
def test_detection_stops_each_column_at_its_first_hazard_and_measures_the_rest_in_full(case, tail_s):
    # the planner's first pass over the targets not assessed asks only whether some candidate has a hazard
    step, nodes, basis, first, time_s, _, tn, te, tvn, tve, course, safe, counted = case
    args = (tn, te, tvn, tve, course, 0.3, safe, counted, 0.5, 0.5, 4.0, 1.0, tail_s)
    full = cpa_kernel(nodes, basis, first, step, time_s, *args)
    values, side, ahead = cpa_kernel(nodes, basis, first, step, time_s, *args, detect=True)
    hazard = full[0][HAZARD] > 0.0
    for i in range(hazard.shape[1]):
        stop = int(np.argmax(hazard[:, i])) + 1 if hazard[:, i].any() else hazard.shape[0]
        np.testing.assert_array_equal(values[:, :stop, i], full[0][:, :stop, i])  # measured, as in full
        np.testing.assert_array_equal(side[:stop, i], full[1][:stop, i])
        np.testing.assert_array_equal(ahead[:stop, i], full[2][:stop, i])
        rest = values[:, stop:, i]  # filled, not measured
        assert np.all(rest[[HAZARD, TAIL_HAZARD]] == 0.0) and np.all(np.isnan(rest[[CPA_M, TCPA_S, HAZARD_TIME_S]]))
        assert not side[stop:, i].any() and not ahead[stop:, i].any()
        assert (values[HAZARD, :, i] > 0.0).any() == hazard[:, i].any()


def test_a_tie_across_two_intervals_takes_the_first_sample():
    # own ship stopped at the origin; the target's samples at 4 s and 5 s, on two node intervals (5 s nodes, 1 s
    # samples), are equally far (50 m north, 1 m west and east); the later interval's box is the nearer one (its
    # other samples are 1 nm less north), so it is searched first and the earlier one must still win the tie
    step, sample, n_samples = 5.0, 1.0, 10
    basis, first = _hermite_basis(step, sample, 2, n_samples)
    nodes = np.zeros((4, 3, 1))
    time_s = np.arange(n_samples + 1) * sample
    tn = np.full((1, 11), 50.0)
    te = np.array([[-9.0, -7.0, -5.0, -3.0, -1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]])
    tn[0, 6:], te[0, 6:] = 50.0 - 1e-9, 40.0
    args = (tn, te, np.zeros(1), np.zeros(1), np.zeros(1), 0.0, np.array([100.0]), np.array([True]), 0.5, 0.5,
            4.0, 0.0, 0.0)
    got = cpa_kernel(nodes, basis, first, step, time_s, *args)
    assert_same(got, brute_force(hermite_samples(nodes, basis, first), time_s, *args))
    assert got[0][1, 0, 0] == 4.0  # the tie at 4 s and 5 s resolves to the first


@settings(max_examples=200, deadline=None)
@given(trajectories())
def test_every_sample_lies_in_its_intervals_box(traj):
    # the rigour of the pruning: the Bézier hull box (with its margin) holds every sample the sampling makes
    _, step, nodes, basis, first, _ = traj
    samples = hermite_samples(nodes, basis, first)
    n_intervals = nodes.shape[1] - 1
    box = np.empty((4, n_intervals))
    for k in range(nodes.shape[2]):
        _own_boxes(np.ascontiguousarray(nodes[:, :, k]), step, box)
        for a in range(n_intervals):
            j = slice(first[a], first[a + 1])
            if basis[4, j].size and basis[4, j].max() > 1.0:
                continue  # samples past the end node: the kernel never prunes such an interval
            assert np.all(box[0, a] <= samples[0, k, j]) and np.all(samples[0, k, j] <= box[1, a])
            assert np.all(box[2, a] <= samples[1, k, j]) and np.all(samples[1, k, j] <= box[3, a])
    targets = samples[:2, :, :]  # any tracks: the target boxes are those of the samples
    t_box = _target_boxes(np.ascontiguousarray(targets[0]), np.ascontiguousarray(targets[1]), first, n_intervals)
    for i in range(targets.shape[1]):
        for a in range(n_intervals):
            j = slice(first[a], first[a + 1])
            if first[a + 1] > first[a]:
                assert t_box[i, 0, a] == targets[0, i, j].min() and t_box[i, 1, a] == targets[0, i, j].max()
                assert t_box[i, 2, a] == targets[1, i, j].min() and t_box[i, 3, a] == targets[1, i, j].max()


def eager_samples(nodes, basis, first):
    """The Hermite samples by numpy, interval by interval, in the sampling's order of operations."""
    out = np.empty((4, nodes.shape[2], basis.shape[1]))
    for a in range(nodes.shape[1] - 1):
        j = slice(first[a], first[a + 1])
        h00, h10, h01, h11, w, w0 = (basis[r, j][None, :] for r in range(6))
        x_a, x_b = nodes[:, a, :, None], nodes[:, a + 1, :, None]
        for c in range(2):
            out[c, :, j] = h00 * x_a[c] + h10 * x_a[c + 2] + h01 * x_b[c] + h11 * x_b[c + 2]
            out[c + 2, :, j] = w0 * x_a[c + 2] + w * x_b[c + 2]
    return out


def test_lazy_samples_are_the_eager_hermite_sampling_bit_for_bit():
    from colav_explain.bench import bench_observation
    from colav_explain.planner.sbmpc import candidate_grid

    params = SbmpcParams()
    obs = bench_observation(4)
    own, tg = obs.own, obs.targets
    offs, facs, _ = candidate_grid(params)
    vn, ve = tg.velocity()
    pred = predict_own(own.north_m, own.east_m, own.course_rad, own.speed_mps, 0, own.route, own.model, offs, facs,
                       tg.north_m, tg.east_m, vn, ve, np.full(tg.count, 150.0), params)
    n_nodes = node_count(params.prediction_step_s, params.sample_step_s, params.n_samples)
    assert pred.nodes.shape == (4, n_nodes + 1, offs.size)
    eager = eager_samples(pred.nodes, pred.basis, pred.first_sample)
    names = ("north_m", "east_m", "velocity_north_mps", "velocity_east_mps")
    for c, name in enumerate(names):
        got = getattr(pred, name)
        assert got.shape == (offs.size, params.n_samples + 1) and not got.flags.writeable
        assert got.tobytes() == eager[c].tobytes(), name
        assert getattr(pred, name) is not None and np.shares_memory(getattr(pred, name), got)  # made once
    # a pickle holds the nodes only; its samples are made again, the same
    back = pickle.loads(pickle.dumps(pred))
    assert back._samples is None and back.nodes.tobytes() == pred.nodes.tobytes()
    for name in names:
        assert getattr(back, name).tobytes() == getattr(pred, name).tobytes()
    # the node rows are the samples at the node times (s = 0 of each interval)
    per_node = round(params.prediction_step_s / params.sample_step_s)
    assert pred.north_m[:, ::per_node].tobytes() == np.ascontiguousarray(pred.nodes[0].T).tobytes()


def test_a_plan_leaves_the_samples_unmade():
    from colav_explain.bench import bench_observation
    from colav_explain.planner.sbmpc import NOMINAL_MEMORY, plan

    result = plan(bench_observation(4), NOMINAL_MEMORY, SbmpcParams())
    assert result.prediction._samples is None  # the planner read only the nodes
    assert result.prediction.north_m.shape == (result.course_offsets_rad.size, SbmpcParams().n_samples + 1)


def test_the_side_on_and_beside_the_heading_line_and_at_the_moving_speed_is_the_brute_force():
    # the kernel takes the side from the sign of the cross product where it is clearly not 0 and from the angles
    # otherwise: targets exactly ahead, astern and abeam of the CPA and off the heading line by a few nm (angles),
    # by a mm (cross product); own speeds at, just below and just above the 0.1 m/s where the heading becomes the
    # own course; candidates of 8 + 3 (the copy of the nodes in blocks of 8)
    step, sample, n_samples = 5.0, 1.0, 40
    n_nodes = node_count(step, sample, n_samples)
    basis, first = _hermite_basis(step, sample, n_nodes, n_samples)
    time_s = np.arange(n_samples + 1) * sample
    speeds = [5.0, 0.1, math.nextafter(0.1, 0.0), math.nextafter(0.1, 1.0), 0.0999999, 0.1000001, 0.09, 0.0]
    nodes = np.zeros((4, n_nodes + 1, len(speeds) + 3))
    for k, speed in enumerate([*speeds, 5.0, 3.0, 0.05]):
        course = 0.0 if k < len(speeds) else 0.7 * k
        vn, ve = speed * math.cos(course), speed * math.sin(course)
        t = np.arange(n_nodes + 1) * step
        nodes[0, :, k], nodes[1, :, k], nodes[2, :, k], nodes[3, :, k] = vn * t, ve * t, vn, ve
    offsets = [0.0, 1e-9, -1e-9, 1e-3, -1e-3]
    places = [(1000.0, e) for e in offsets] + [(-300.0, e) for e in offsets] + [(100.0 + e, 500.0) for e in offsets]
    places += [(0.0, 0.0), (100.0, 0.0)]  # on the own ship's track at its CPA (d = 0 m for the stopped ones)
    n_targets = len(places)
    tn = np.array([[n] * (n_samples + 1) for n, _ in places])
    te = np.array([[e] * (n_samples + 1) for _, e in places])
    zeros = np.zeros(n_targets)
    for own_course in (0.0, 0.3, -2.0):
        for tail_s in (0.0, 60.0):
            args = (tn, te, zeros, zeros, np.linspace(-3.0, 3.0, n_targets), own_course, np.full(n_targets, 200.0),
                    np.ones(n_targets, dtype=bool), 0.5, 0.5, 4.0, 0.0, tail_s)
            got = cpa_kernel(nodes, basis, first, step, time_s, *args)
            assert_same(got, brute_force(hermite_samples(nodes, basis, first), time_s, *args))
