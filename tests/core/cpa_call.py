"""The compiled CPA kernel called from a test as the planner calls it (``cost.measure_kernel``), so it is one version.

The arrays have the types the planner's one compiled step hands it: those it takes from Python through
``kernel_array`` (read-only), those it computes itself (the rollout's nodes, the straight-line targets, their
velocities and safety distances, the masks) as ``inner_array`` (writable); every target is measured, and the blocks
it writes are returned.
"""

from __future__ import annotations

import numpy as np

from colav_explain.planner.cpa import cpa_and_hazard
from colav_explain.sim.state import inner_array, kernel_array


def cpa_kernel(nodes, basis, first, step_s, time_s, targets_north_m, targets_east_m, targets_vn_mps, targets_ve_mps,
               targets_course_rad, own_course_rad, safe_distance_m, counted, k_coll, p_exponent, q_exponent,
               speed_floor_mps=0.0, tail_s=0.0, detect=False):
    """``cpa_and_hazard`` of every candidate × target: the (7, k, i) values, the (k, i) side and ahead blocks."""
    n_cand, n_targets = nodes.shape[2], len(targets_north_m)
    out, side, ahead = (np.full((7, n_cand, n_targets), -1.0), np.full((n_cand, n_targets), 7, dtype=np.int64),
                        np.zeros((n_cand, n_targets), dtype=bool))
    cpa_and_hazard(inner_array(nodes), kernel_array(basis), kernel_array(first, np.int64), float(step_s),
                   kernel_array(time_s), inner_array(targets_north_m), inner_array(targets_east_m),
                   inner_array(targets_vn_mps), inner_array(targets_ve_mps), kernel_array(targets_course_rad),
                   float(own_course_rad), inner_array(safe_distance_m), inner_array(counted, np.bool_), float(k_coll),
                   float(p_exponent), float(q_exponent), float(speed_floor_mps), float(tail_s),
                   inner_array(np.ones(n_targets, dtype=bool), np.bool_), bool(detect), out, side, ahead)
    return out, side, ahead
