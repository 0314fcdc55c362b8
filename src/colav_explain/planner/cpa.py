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
from numba import njit
from numpy.typing import NDArray

from colav_explain.sim.vessel_models import wrap_kernel

Array = NDArray[np.float64]

CPA_M, TCPA_S, ASPECT_RAD, HAZARD, HAZARD_TIME_S, TAIL_HAZARD, TAIL_TIME_S = range(7)
"""Rows of the (7, k, i) values block of :func:`cpa_and_hazard`."""


@njit(cache=True)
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


@njit(cache=True)
def cpa_and_hazard(own_north_m: Array, own_east_m: Array, own_vn_mps: Array, own_ve_mps: Array, time_s: Array,
                   targets_north_m: Array, targets_east_m: Array, targets_vn_mps: Array, targets_ve_mps: Array,
                   targets_course_rad: Array, own_course_rad: float, safe_distance_m: Array,
                   counted: NDArray[np.bool_], k_coll: float, p_exponent: float, q_exponent: float,
                   speed_floor_mps: float = 0.0,
                   tail_s: float = 0.0) -> tuple[Array, NDArray[np.int64], NDArray[np.bool_]]:
    """CPA, passing geometry and hazard of every candidate (k) × target (i).

    Returns the (7, k, i) values block, its rows named by the constants above: the CPA distance (m) and time
    (s); the own ship's bearing from the target's course at the CPA (rad); the hazard C·R over the samples (0
    where none) and its time (s, nan where none); the tail hazard and its time (0 and nan without a tail). Then
    the (k, i) side the target passes on at the CPA (+1 starboard, −1 port, relative to the own ship's heading
    there, ``own_course_rad`` when it is nearly stopped) and whether the own ship is then ahead of the target's
    beam (1 µm margin: frame-independent ties). Own arrays are (n_candidates, n_samples + 1),
    target positions (n_targets, n_samples + 1), the rest per target. The relative speed in C is at least
    ``speed_floor_mps`` (a close pass while overtaking is no safer).
    """
    floor2 = speed_floor_mps * speed_floor_mps
    n_cand, n_targets, n_j = own_north_m.shape[0], targets_north_m.shape[0], time_s.shape[0]
    out = np.zeros((7, n_cand, n_targets))
    side = np.empty((n_cand, n_targets), dtype=np.int64)
    ahead = np.empty((n_cand, n_targets), dtype=np.bool_)
    t_cos, t_sin = np.cos(targets_course_rad), np.sin(targets_course_rad)
    last = n_j - 1
    d2 = np.empty(n_j)
    d2_bits = d2.view(np.int64)  # d² ≥ 0: its bit patterns order as the values do, and integer minima vectorise
    half_q = 0.5 * q_exponent
    time_power = np.empty(n_j)  # t_j^p, the same for every candidate and target
    for j in range(n_j):
        time_power[j] = _power(time_s[j], p_exponent)
    for k in range(n_cand):
        own_n, own_e, own_vn, own_ve = own_north_m[k], own_east_m[k], own_vn_mps[k], own_ve_mps[k]
        for i in range(n_targets):
            tn, te = targets_north_m[i], targets_east_m[i]
            for j in range(n_j):
                dn, de = tn[j] - own_n[j], te[j] - own_e[j]
                d2[j] = dn * dn + de * de
            least = d2_bits[0]
            for j in range(n_j):
                least = min(least, d2_bits[j])
            best = 0
            while d2_bits[best] != least:
                best += 1
            out[0, k, i], out[1, k, i] = np.sqrt(d2[best]), time_s[best]
            rel_n, rel_e, vn_c, ve_c = tn[best] - own_n[best], te[best] - own_e[best], own_vn[best], own_ve[best]
            out[4, k, i], out[6, k, i] = np.nan, np.nan
            safe2 = safe_distance_m[i] * safe_distance_m[i]
            rn, re = tn[last] - own_n[last], te[last] - own_e[last]
            wn, we = targets_vn_mps[i] - own_vn[last], targets_ve_mps[i] - own_ve[last]
            w2, closing = wn * wn + we * we, -(rn * wn + re * we)
            if tail_s > 0.0 and w2 > 0.0 and closing > 0.0:
                t_tail = min(closing / w2, tail_s)
                cn, ce = rn + wn * t_tail, re + we * t_tail
                tail_d2 = cn * cn + ce * ce
                if tail_d2 < d2[best]:
                    out[0, k, i], out[1, k, i] = np.sqrt(tail_d2), time_s[last] + t_tail
                    rel_n, rel_e, vn_c, ve_c = cn, ce, own_vn[last], own_ve[last]
                if counted[i] and tail_d2 <= safe2:
                    ratio = safe2 / (tail_d2 if tail_d2 >= 1.0 else 1.0)
                    value = k_coll * max(w2, floor2) * (_power(ratio, half_q)
                                                        / _power(time_s[last] + t_tail, p_exponent))
                    out[5, k, i], out[6, k, i] = value, time_s[last] + t_tail
            # passing geometry at the CPA
            heading = np.arctan2(ve_c, vn_c) if np.hypot(vn_c, ve_c) > 0.1 else own_course_rad
            side[k, i] = 1 if wrap_kernel(np.arctan2(rel_e, rel_n) - heading) >= 0.0 else -1
            ahead[k, i] = (-rel_n * t_cos[i] - rel_e * t_sin[i]) > 1e-6
            out[2, k, i] = wrap_kernel(np.arctan2(-rel_e, -rel_n) - targets_course_rad[i])
            if not counted[i] or d2[best] > safe2:
                continue
            top, top_j = 0.0, 0
            for j in range(1, n_j):
                if d2[j] <= safe2:
                    rvn, rve = own_vn[j] - targets_vn_mps[i], own_ve[j] - targets_ve_mps[i]
                    ratio = safe2 / (d2[j] if d2[j] >= 1.0 else 1.0)
                    rel2 = max(rvn * rvn + rve * rve, floor2)
                    value = k_coll * rel2 * (_power(ratio, half_q) / time_power[j])
                    if value > top:
                        top, top_j = value, j
            if top > 0.0:
                out[3, k, i], out[4, k, i] = top, time_s[top_j]
    return out, side, ahead
