"""CPA along each candidate's prediction and the hazard max_t C·R, per candidate × target (one compiled kernel).

For candidate k and target i over the samples j of the cost grid: d²_kij = |p_i(t_j) − p_k(t_j)|²; the CPA
is the first sample of least d²; the hazard is max over j ≥ 1 with d_kij ≤ d_safe,i of
C R = K_coll max(|v_k(t_j) − v_i|, U_floor)² · (d_safe,i² / max(d²_kij, 1 m²))^(q/2) / t_j^p (``cost`` names the terms),
for the targets that ``counted`` selects; its time is the first sample of that maximum. The passing geometry at
the CPA (side, ahead of the target's beam, aspect) comes out of the same pass.

Beyond the horizon (``tail_s`` > 0) both ships go on in straight lines with their last velocities for at most
``tail_s``: when that brings them closer than any sample, the CPA is the closed-form one on that tail, and the
tail hazard is C R at it (returned apart, so the planner decides which targets it counts for). A candidate
that only postpones the closest approach past the horizon then no longer looks clear.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from colav_explain.jit import njit
from colav_explain.planner.prediction import hermite_point, hermite_rate
from colav_explain.sim.vessel_models import wrap_kernel

Array = NDArray[np.float64]

CPA_M, TCPA_S, ASPECT_RAD, HAZARD, HAZARD_TIME_S, TAIL_HAZARD, TAIL_TIME_S = range(7)
"""Rows of the (7, k, i) values block of :func:`cpa_and_hazard`."""


@njit(cache=True, inline="always")
def _power(base: float, exponent: float) -> float:
    """Power with numpy's shortcuts for a scalar exponent (square, sqrt, ...), so that values match numpy's."""
    if exponent == 2.0:
        return base * base
    if exponent == 0.5:
        return np.sqrt(base)
    if exponent == 1.0:
        return base
    if exponent == -1.0:
        return 1.0 / base
    if exponent == 0.0:
        return 1.0
    return base**exponent


_MARGIN_ABS_M = 1e-9
_MARGIN_REL = 1e-9
"""A box is widened by 1 nm + 1e-9 of its largest coordinate; a sample rounds by ~1e-15 of the values it sums."""
_BOUND_SHRINK = 1.0 - 1e-12
"""The squared gap is shrunk by this factor: the rounding of its own square and sum can never lift it above a d²."""
_BLOCK = 8
"""Candidates whose nodes are copied together: one cache line of each (row, node) of the (4, nodes, k) block."""


@njit(cache=True, error_model="numpy")
def _own_boxes(own: Array, step_s: float, box: Array) -> None:
    """One candidate's box per node interval into ``box`` (4, n_intervals): lowest, highest north, east.

    ``own`` (4, n_nodes + 1) is its nodes. The box of the Bézier control points, each side moved out by the margin:
    the Hermite terms of a sample are at most a few times the control points' coordinates (h |v| / 3 is the
    distance of p_a to p_a + h v / 3), so the margin bounds its rounding.
    """
    third = step_s / 3.0
    for c in range(2):  # north, east
        # unsigned indices: no negative-index wrap-around, so that LLVM vectorises the loop
        for a in range(np.uint64(box.shape[1])):
            b = a + np.uint64(1)
            x_a, x_b = own[c, a], own[c, b]
            x1, x2 = x_a + third * own[c + 2, a], x_b - third * own[c + 2, b]
            lo = min(min(x_a, x1), min(x2, x_b))
            hi = max(max(x_a, x1), max(x2, x_b))
            margin = _MARGIN_ABS_M + _MARGIN_REL * max(hi, -lo)
            box[2 * c, a], box[2 * c + 1, a] = lo - margin, hi + margin


@njit(cache=True, error_model="numpy")
def _target_boxes(targets_north_m: Array, targets_east_m: Array, first: NDArray[np.int64], n_intervals: int) -> Array:
    """(n_targets, 4, n_intervals) the box of each target's samples on each node interval (inf, −inf: none)."""
    n_targets = targets_north_m.shape[0]
    box = np.empty((n_targets, 4, n_intervals))
    for i in range(n_targets):
        tn, te = targets_north_m[i], targets_east_m[i]
        for a in range(n_intervals):
            lo_n, hi_n, lo_e, hi_e = np.inf, -np.inf, np.inf, -np.inf
            for j in range(np.uint64(first[a]), np.uint64(first[a + 1])):
                lo_n, hi_n = min(lo_n, tn[j]), max(hi_n, tn[j])
                lo_e, hi_e = min(lo_e, te[j]), max(hi_e, te[j])
            box[i, 0, a], box[i, 1, a], box[i, 2, a], box[i, 3, a] = lo_n, hi_n, lo_e, hi_e
    return box


@njit(cache=True, error_model="numpy", inline="always")
def _hazard_loop(tn: Array, te: Array, own: tuple[Array, Array, Array, Array], time_power: Array, lo: int, hi: int,
                 pair: tuple[float, float, float, float, float], half_q: float,
                 sample_d2: Array, sample_value: Array) -> None:
    """Each sample's d² and C·R (0 beyond d_safe,i) from ``lo`` to ``hi``: one loop without a branch, vectorised."""
    own_n, own_e, own_vn, own_ve = own
    tvn, tve, safe2, floor2, k_coll = pair
    for j in range(np.uint64(lo), np.uint64(hi)):
        dn, de = tn[j] - own_n[j], te[j] - own_e[j]
        d2 = dn * dn + de * de
        rvn, rve = own_vn[j] - tvn, own_ve[j] - tve
        ratio = safe2 / (d2 if d2 >= 1.0 else 1.0)
        rel2 = max(rvn * rvn + rve * rve, floor2)
        value = k_coll * rel2 * (_power(ratio, half_q) / time_power[j])
        sample_d2[j], sample_value[j] = d2, (value if d2 <= safe2 else 0.0)


@njit(cache=True, error_model="numpy", inline="always")
def _hazard_run(tn: Array, te: Array, own: tuple[Array, Array, Array, Array], time_power: Array, lo: int, hi: int,
                pair: tuple[float, float, float, float, float], half_q: float,
                sample_d2: Array, sample_value: Array) -> None:
    """``_hazard_loop`` (and C·R 0 at the first sample), for the default q = 4 with the square taken out of the loop.

    Inlined with that constant exponent, the loop has no pow, which LLVM would otherwise evaluate at every sample (it
    speculates the call to vectorise the branches); other exponents evaluate pow at every sample of the run (one
    more inlined copy per constant would cost compile time for the rare exponent studies).
    """
    if half_q == 2.0:  # the default q = 4
        _hazard_loop(tn, te, own, time_power, lo, hi, pair, 2.0, sample_d2, sample_value)
    else:
        _hazard_loop(tn, te, own, time_power, lo, hi, pair, half_q, sample_d2, sample_value)
    if lo == 0:
        sample_value[0] = 0.0


@njit(cache=True, inline="always")
def _unmeasured(out: Array, side: NDArray[np.int64], ahead: NDArray[np.bool_], k: int, i: int) -> None:
    """The filler of an entry ``detect`` does not measure: CPA, times and aspect nan, hazards 0, side 0, not ahead."""
    for r in range(7):
        out[r, k, i] = 0.0 if r in (HAZARD, TAIL_HAZARD) else np.nan
    side[k, i], ahead[k, i] = 0, False


@njit(cache=True, error_model="numpy")
def cpa_and_hazard(nodes: Array, basis: Array, first: NDArray[np.int64], step_s: float, time_s: Array,
                   targets_north_m: Array, targets_east_m: Array, targets_vn_mps: Array, targets_ve_mps: Array,
                   targets_course_rad: Array, own_course_rad: float, safe_distance_m: Array,
                   counted: NDArray[np.bool_], k_coll: float, p_exponent: float, q_exponent: float,
                   speed_floor_mps: float, tail_s: float, measured: NDArray[np.bool_], detect: bool, out: Array,
                   side: NDArray[np.int64], ahead: NDArray[np.bool_]) -> None:
    """CPA, passing geometry and hazard of every candidate (k) × target (i).

    Writes the (7, k, i) values block ``out``, its rows named by the constants above: the CPA distance (m) and time
    (s); the own ship's bearing from the target's course at the CPA (rad); the hazard C·R over the samples (0
    where none) and its time (s, nan where none); the tail hazard and its time (0 and nan without a tail). Then
    the (k, i) ``side`` the target passes on at the CPA (+1 starboard, −1 port, relative to the own ship's heading
    there, ``own_course_rad`` when it is nearly stopped) and whether the own ship is then ``ahead`` of the target's
    beam (1 µm margin: frame-independent ties). The own ship is given by its prediction's ``nodes``
    (4, n_nodes + 1, n_candidates) ``step_s`` apart, ``basis`` and ``first`` (``OwnPrediction``), the targets'
    positions at the samples (n_targets, n_samples + 1), the rest per target. The relative speed in C is at least
    ``speed_floor_mps`` (a close pass while overtaking is no safer). Every result is that of the same evaluation
    over all the samples (module docstring). ``measured`` selects the targets evaluated, whose columns are written;
    the others' are left as they are (each target's columns depend on that target alone).

    ``detect``: only whether each target has a hazard (C·R > 0 within the horizon) for some candidate is asked, so a
    target's column stops at the first candidate with one; the later candidates' entries of that column are filled
    (CPA, times and aspect nan, hazards 0, side 0, not ahead), not measured. The planner's first pass over the
    targets not assessed: a hazard there holds the maneuver, and then every column is measured again in full on a
    second rollout; with none, no column stopped and every value is the full evaluation's.
    """
    floor2 = speed_floor_mps * speed_floor_mps
    n_cand, n_targets, n_j = nodes.shape[2], targets_north_m.shape[0], time_s.shape[0]
    n_intervals = max(nodes.shape[1] - 2, 0) + 1
    t_cos, t_sin = np.cos(targets_course_rad), np.sin(targets_course_rad)
    own_cos, own_sin = np.cos(own_course_rad), np.sin(own_course_rad)
    last = n_j - 1
    last_a = n_intervals - 1
    while first[last_a] > last:
        last_a -= 1
    half_q = 0.5 * q_exponent
    b0, b1, b2, b3, s_row, rest_row = basis[0], basis[1], basis[2], basis[3], basis[4], basis[5]
    time_power = np.empty(n_j)  # t_j^p, the same for every candidate and target
    for j in range(n_j):
        time_power[j] = _power(time_s[j], p_exponent)
    beyond = np.zeros(n_intervals, dtype=np.bool_)  # samples past the interval's end node (s > 1): never pruned
    for a in range(n_intervals):
        beyond[a] = first[a + 1] > first[a] and basis[4, first[a + 1] - 1] > 1.0
    target_box = _target_boxes(targets_north_m, targets_east_m, first, n_intervals)
    n_nodes = nodes.shape[1]
    block = np.empty((_BLOCK, 4, n_nodes))  # the nodes of _BLOCK candidates, each contiguous
    own_box = np.empty((4, n_intervals))
    own_n, own_e, own_vn, own_ve = np.empty(n_j), np.empty(n_j), np.empty(n_j), np.empty(n_j)
    sample_d2, sample_value = np.empty(n_j), np.empty(n_j)
    done = np.empty(n_intervals, dtype=np.bool_)
    bound = np.empty(n_intervals)
    bound_bits = bound.view(np.int64)  # bounds ≥ 0: their bit patterns order as the values do (minima vectorise)
    visit = np.empty(n_intervals + 2, dtype=np.int64)
    found = np.zeros(n_targets, dtype=np.bool_)  # ``detect``: the targets with a hazard at an earlier candidate
    n_open = 0  # the targets measured and not found
    for i in range(n_targets):
        n_open += measured[i]
    for k in range(n_cand):
        if n_open == 0:  # (``detect``: every target measured has its hazard; the rest of the columns is filled)
            for i in range(n_targets):
                if measured[i]:
                    _unmeasured(out, side, ahead, k, i)
            continue
        if k % _BLOCK == 0:  # the next _BLOCK candidates' nodes (the last one repeated past the end): one cache line
            for b in range(_BLOCK):  # (and page) of each row × node of ``nodes``. A candidate at a time: its stores
                kk = min(k + b, n_cand - 1)  # are contiguous, and the reads after the first candidate's hit the lines
                for q in range(4):  # that one brought in
                    for c in range(np.uint64(n_nodes)):  # unsigned: no negative-index wrap-around
                        block[b, q, c] = nodes[q, c, kk]
        own = block[k % _BLOCK]
        _own_boxes(own, step_s, own_box)
        done[:] = False
        for i in range(n_targets):
            if not measured[i]:
                continue
            if found[i]:
                _unmeasured(out, side, ahead, k, i)
                continue
            tvn, tve = targets_vn_mps[i], targets_ve_mps[i]
            tn, te = targets_north_m[i], targets_east_m[i]
            least = np.int64(0x7FFFFFFFFFFFFFFF)
            for a in range(n_intervals):
                gap_n = max(max(target_box[i, 0, a] - own_box[1, a], own_box[0, a] - target_box[i, 1, a]), 0.0)
                gap_e = max(max(target_box[i, 2, a] - own_box[3, a], own_box[2, a] - target_box[i, 3, a]), 0.0)
                bound[a] = 0.0 if beyond[a] else (gap_n * gap_n + gap_e * gap_e) * _BOUND_SHRINK
                least = min(least, bound_bits[a])
            start = n_intervals - 1
            for a in range(n_intervals):  # the first of least bound
                start = min(start, a if bound_bits[a] == least else n_intervals)
            safe2 = safe_distance_m[i] * safe_distance_m[i]
            best_d2, best_j, top, top_j = np.inf, np.int64(n_j), 0.0, np.int64(0)
            # the intervals are visited in two rounds, each a list made without branches. When the target counts and
            # the least bound is within d_safe,i (the hazard): first every interval whose bound is within d_safe,i,
            # in runs of consecutive ones, every sample's d² and C·R (0 beyond d_safe,i) in one loop LLVM vectorises,
            # then the first least d² and the first largest C·R; with a sample within d_safe,i its least d² is the
            # CPA (every other interval's bound is beyond d_safe,i). Else the CPA: first the interval of least bound,
            # then every other interval whose bound does not exceed the least d² found (ties: a d² equal to the best
            # replaces it only from an earlier sample). The second round also makes the last sample (tail, passing
            # geometry) and the first (the CPA when no d² compares: not a number). A sample's position and velocity
            # are made once per candidate (``done``), here only, with the sampling's expressions.
            hazard = counted[i] and bound[start] <= safe2
            for rnd in range(2):
                n_visit = 0
                if rnd == 0 and hazard:
                    for c in range(n_intervals):
                        visit[n_visit] = c
                        n_visit += bound[c] <= safe2
                elif rnd == 0:
                    visit[0], n_visit = start, 1
                elif not (hazard and best_d2 <= safe2):
                    searched = safe2 if hazard else -1.0  # the bounds of the intervals searched in the first round
                    for c in range(n_intervals):
                        visit[n_visit] = c
                        n_visit += (bound[c] <= best_d2) & (bound[c] > searched) & (c != start)
                n_search = n_visit
                if rnd == 1:
                    visit[n_visit], visit[n_visit + 1] = last_a, 0
                    n_visit += 2 if best_d2 == np.inf else 1
                for p in range(n_visit):
                    c = visit[p]
                    if not done[c]:
                        done[c] = True
                        n_a, e_a, vn_a, ve_a = own[0, c], own[1, c], own[2, c], own[3, c]
                        n_b, e_b, vn_b, ve_b = own[0, c + 1], own[1, c + 1], own[2, c + 1], own[3, c + 1]
                        for j in range(np.uint64(first[c]), np.uint64(first[c + 1])):
                            h00, h10, h01, h11, w, w0 = b0[j], b1[j], b2[j], b3[j], s_row[j], rest_row[j]
                            own_n[j] = hermite_point(h00, h10, h01, h11, n_a, vn_a, n_b, vn_b)
                            own_e[j] = hermite_point(h00, h10, h01, h11, e_a, ve_a, e_b, ve_b)
                            own_vn[j], own_ve[j] = hermite_rate(w, w0, vn_a, vn_b), hermite_rate(w, w0, ve_a, ve_b)
                p = 0
                while rnd == 0 and hazard and p < n_search:
                    q = p + 1
                    while q < n_search and visit[q] == visit[q - 1] + 1:
                        q += 1
                    lo, hi = first[visit[p]], first[visit[q - 1] + 1]
                    _hazard_run(tn, te, (own_n, own_e, own_vn, own_ve), time_power, lo, hi,
                                (tvn, tve, safe2, floor2, k_coll), half_q, sample_d2, sample_value)
                    for j in range(np.uint64(lo), np.uint64(hi)):
                        if sample_d2[j] < best_d2:
                            best_d2, best_j = sample_d2[j], np.int64(j)
                        if sample_value[j] > top:
                            top, top_j = sample_value[j], np.int64(j)
                    p = q
                for p in range(0 if rnd == 0 and hazard else n_search):
                    a = visit[p]
                    if bound[a] > best_d2:
                        continue
                    for j in range(np.uint64(first[a]), np.uint64(first[a + 1])):
                        dn, de = tn[j] - own_n[j], te[j] - own_e[j]
                        d2 = dn * dn + de * de
                        if d2 < best_d2 or (d2 == best_d2 and np.int64(j) < best_j):
                            best_d2, best_j = d2, np.int64(j)
            if best_j == n_j:  # no sample compares (not a number; every interval was searched): the first
                best_j = np.int64(0)
            # the CPA, the tail and the passing geometry
            vn_c, ve_c = own_vn[best_j], own_ve[best_j]
            out[0, k, i], out[1, k, i] = np.sqrt(best_d2), time_s[best_j]
            rel_n, rel_e = tn[best_j] - own_n[best_j], te[best_j] - own_e[best_j]
            out[3, k, i], out[4, k, i], out[5, k, i], out[6, k, i] = 0.0, np.nan, 0.0, np.nan
            last_vn, last_ve = own_vn[last], own_ve[last]
            rn, re = tn[last] - own_n[last], te[last] - own_e[last]
            wn, we = tvn - last_vn, tve - last_ve
            w2, closing = wn * wn + we * we, -(rn * wn + re * we)
            if tail_s > 0.0 and w2 > 0.0 and closing > 0.0:
                t_tail = min(closing / w2, tail_s)
                cn, ce = rn + wn * t_tail, re + we * t_tail
                tail_d2 = cn * cn + ce * ce
                if tail_d2 < best_d2:
                    out[0, k, i], out[1, k, i] = np.sqrt(tail_d2), time_s[last] + t_tail
                    rel_n, rel_e, vn_c, ve_c = cn, ce, last_vn, last_ve
                if counted[i] and tail_d2 <= safe2:
                    ratio = safe2 / (tail_d2 if tail_d2 >= 1.0 else 1.0)
                    value = k_coll * max(w2, floor2) * (_power(ratio, half_q)
                                                        / _power(time_s[last] + t_tail, p_exponent))
                    out[5, k, i], out[6, k, i] = value, time_s[last] + t_tail
            # passing geometry at the CPA; the side is the sign of the bearing's angle from the heading, which is that
            # of its sine (the cross product) wherever that is clearly not 0 (the angles are exact to ~1e-15)
            speed2 = vn_c * vn_c + ve_c * ve_c
            moving = speed2 > 0.0100001 or (not speed2 < 0.0099999 and np.hypot(vn_c, ve_c) > 0.1)
            h_n, h_e = (vn_c, ve_c) if moving else (own_cos, own_sin)
            cross, rel2 = h_n * rel_e - h_e * rel_n, rel_n * rel_n + rel_e * rel_e
            if rel2 > 1e-100 and cross * cross > 1e-20 * (rel2 * (h_n * h_n + h_e * h_e)):
                side[k, i] = 1 if cross > 0.0 else -1
            else:
                heading = np.arctan2(ve_c, vn_c) if moving else own_course_rad
                side[k, i] = 1 if wrap_kernel(np.arctan2(rel_e, rel_n) - heading) >= 0.0 else -1
            ahead[k, i] = (-rel_n * t_cos[i] - rel_e * t_sin[i]) > 1e-6
            out[2, k, i] = wrap_kernel(np.arctan2(-rel_e, -rel_n) - targets_course_rad[i])
            if top > 0.0:
                out[3, k, i], out[4, k, i] = top, time_s[top_j]
                if detect:
                    found[i], n_open = True, n_open - 1
