"""Own-ship rollouts for every candidate (LOS in the loop, return to path) and straight-line targets.

Each candidate (χ_ca, P) is simulated with the simulator's own vessel model and RK4 step at
``prediction_step_s``, the course command being χ_LOS(x) + χ_ca and the speed command P·U_ref. The
offset is held until every relevant target is passed and clear along that candidate's own prediction: the
range opening and outside d_safe,i, and resuming the autopilot's course χ_LOS at U_ref would not bring it back
inside d_safe,i (straight-line CPA); from then on the commands return to the autopilot's (χ_ca = 0, P = 1)
and LOS brings the track back onto the route (Hagen et al. 2022). The second condition matters when
overtaking: alongside a slightly slower vessel the range opens while it is still ahead, and returning then
crossed its bow. Positions are sampled on the cost grid
(``sample_step_s``) by cubic Hermite interpolation between the integration nodes, which uses each node's
position and velocity. The rollout is one compiled kernel (numba) looping over candidates; it calls the
simulator's own one-ship kernels (``guide_kernel``, ``rk4_from_velocity``), so prediction and simulation share code.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit
from numpy.typing import NDArray

from colav_explain.planner.params import SbmpcParams
from colav_explain.sim.guidance import RouteGeometry, guide_kernel
from colav_explain.sim.vessel_models import VesselModel, model_constants, rk4_from_velocity

Array = NDArray[np.float64]


@dataclass(frozen=True, slots=True, eq=False)
class OwnPrediction:
    """Predicted own-ship motion per candidate on the cost grid: arrays of shape (n_candidates, n_samples + 1)."""

    time_s: Array
    """Sample times relative to the planning time, shape (n_samples + 1,), starting at 0."""
    north_m: Array
    east_m: Array
    velocity_north_mps: Array
    velocity_east_mps: Array
    return_time_s: Array
    """When each candidate's offset is released and the track returns to the route (inf: never)."""
    answered: NDArray[np.bool_]
    """(n_targets,) the targets whose passing released the offsets (the others were not waited for)."""


def node_count(step_s: float, sample_s: float, n_samples: int) -> int:
    """Integration steps needed to cover ``n_samples`` cost samples."""
    return math.ceil(n_samples * sample_s / step_s - 1e-9)


@njit(cache=True)
def _rollout(north_m: float, east_m: float, course_rad: float, speed_mps: float, leg: int,
             legs: Array, lookahead_m: float, acceptance_radius_m: float, speed_ref_mps: float,
             constants: tuple[float, float, float, float, float], course_offsets_rad: Array, speed_factors: Array,
             targets_north_m: Array, targets_east_m: Array, targets_vn_mps: Array, targets_ve_mps: Array,
             safe_distance_m: Array, answered: NDArray[np.bool_], step_s: float, sample_s: float, n_nodes: int,
             n_samples: int) -> tuple[Array, Array]:
    """Positions and velocities (4, n_candidates, n_samples + 1) and return times; see :func:`predict_own`.

    Only the ``answered`` targets hold the offsets.
    """
    n_cand, n_targets = course_offsets_rad.shape[0], targets_north_m.shape[0]
    any_answered = False
    for i in range(n_targets):
        any_answered = any_answered or answered[i]
    safe2 = safe_distance_m * safe_distance_m
    # cubic Hermite basis of every sample on its node interval [idx, idx + 1]; the samples of interval c are
    # first[c] <= j < first[c + 1] (contiguous: the sampling loop below vectorises)
    basis = np.empty((6, n_samples + 1))
    first = np.zeros(n_nodes + 1, dtype=np.int64)
    last_interval = max(n_nodes - 1, 0)
    for j in range(n_samples + 1):
        t = j * sample_s
        idx = min(int(t / step_s), last_interval)
        s = t / step_s - idx
        s2, s3 = s * s, s * s * s
        basis[0, j], basis[1, j] = 2 * s3 - 3 * s2 + 1, (s3 - 2 * s2 + s) * step_s
        basis[2, j], basis[3, j], basis[4, j], basis[5, j] = -2 * s3 + 3 * s2, (s3 - s2) * step_s, s, 1.0 - s
        first[idx + 1] += 1
    for c in range(n_nodes):
        first[c + 1] += first[c]
    nodes = np.empty((4, n_nodes + 1))
    out = np.empty((4, n_cand, n_samples + 1))
    return_time = np.full(n_cand, np.inf)
    for k in range(n_cand):
        north, east, course, speed, active_leg = north_m, east_m, course_rad, speed_mps, leg
        offset, factor = course_offsets_rad[k], speed_factors[k]
        held = offset != 0.0 or factor != 1.0
        for c in range(n_nodes + 1):
            vn, ve = speed * np.cos(course), speed * np.sin(course)
            nodes[0, c], nodes[1, c], nodes[2, c], nodes[3, c] = north, east, vn, ve
            if c == n_nodes:
                break
            course_ref, active_leg = guide_kernel(legs, lookahead_m, acceptance_radius_m, north, east, active_leg)
            if held and any_answered:
                t = c * step_s
                back_vn, back_ve = speed_ref_mps * np.cos(course_ref), speed_ref_mps * np.sin(course_ref)
                passed = True
                for i in range(n_targets):
                    if not answered[i]:
                        continue
                    pn = (targets_north_m[i] + targets_vn_mps[i] * t) - north
                    pe = (targets_east_m[i] + targets_ve_mps[i] * t) - east
                    opening = pn * (targets_vn_mps[i] - vn) + pe * (targets_ve_mps[i] - ve)
                    if not (opening > 0.0 and pn * pn + pe * pe > safe2[i]):
                        passed = False
                        break
                    # resuming the route: the straight-line CPA from here must stay outside d_safe,i
                    wn, we = targets_vn_mps[i] - back_vn, targets_ve_mps[i] - back_ve
                    closing, w2 = -(pn * wn + pe * we), wn * wn + we * we
                    if closing > 0.0 and w2 > 0.0:
                        tc = closing / w2
                        if (pn + wn * tc) ** 2 + (pe + we * tc) ** 2 <= safe2[i]:
                            passed = False
                            break
                if passed:
                    held, return_time[k], offset, factor = False, t, 0.0, 1.0
            north, east, course, speed = rk4_from_velocity(north, east, course, speed, vn, ve, course_ref + offset,
                                                           speed_ref_mps * factor, constants, step_s)
        for a in range(last_interval + 1):
            n_a, e_a, vn_a, ve_a = nodes[0, a], nodes[1, a], nodes[2, a], nodes[3, a]
            n_b, e_b, vn_b, ve_b = nodes[0, a + 1], nodes[1, a + 1], nodes[2, a + 1], nodes[3, a + 1]
            for j in range(first[a], first[a + 1]):
                h00, h10, h01, h11, w, w0 = basis[0, j], basis[1, j], basis[2, j], basis[3, j], basis[4, j], basis[5, j]
                out[0, k, j] = h00 * n_a + h10 * vn_a + h01 * n_b + h11 * vn_b
                out[1, k, j] = h00 * e_a + h10 * ve_a + h01 * e_b + h11 * ve_b
                out[2, k, j] = w0 * vn_a + w * vn_b
                out[3, k, j] = w0 * ve_a + w * ve_b
    return out, return_time


def predict_own(north_m: float, east_m: float, course_rad: float, speed_mps: float, leg: int,
                route: RouteGeometry, model: VesselModel, course_offsets_rad: Array, speed_factors: Array,
                targets_north_m: Array, targets_east_m: Array, targets_vn_mps: Array, targets_ve_mps: Array,
                safe_distance_m: Array, params: SbmpcParams, answered: NDArray[np.bool_] | None = None,
                earlier: OwnPrediction | None = None) -> OwnPrediction:
    """Roll out every candidate over the horizon (see module docstring).

    The ``answered`` targets (default: all that are given) hold the offsets until they are passed.

    ``earlier`` is a prediction of the same candidates from the same state: when its answered targets are a
    non-empty subset of these, only the candidates it released are rolled out again (when they are at most half of
    them; else all are). Holding the offsets for
    more targets can only release them later, so a candidate it never released is held all the same; the
    result is the full rollout's, bit for bit (each candidate's rollout is independent of the others).
    """
    h = params.prediction_step_s
    n_nodes = node_count(h, params.sample_step_s, params.n_samples)
    answered = np.ones(len(targets_north_m), dtype=np.bool_) if answered is None else \
        np.ascontiguousarray(answered, dtype=np.bool_)
    def f64(a: Array) -> Array:
        return np.ascontiguousarray(a, dtype=np.float64)

    offsets, factors = f64(course_offsets_rad), f64(speed_factors)
    again = None
    if earlier is not None and earlier.answered.any() and not (earlier.answered & ~answered).any():
        again = np.flatnonzero(np.isfinite(earlier.return_time_s))
        if 2 * again.size > offsets.shape[0]:  # copying the others back in costs more than rolling them out
            again = None
        else:
            offsets, factors = offsets[again], factors[again]
    rolled, return_time = _rollout(
        float(north_m), float(east_m), float(course_rad), float(speed_mps), int(leg), *route.kernel_args(),
        float(route.speed_mps), model_constants(model), offsets, factors, f64(targets_north_m), f64(targets_east_m),
        f64(targets_vn_mps), f64(targets_ve_mps), f64(safe_distance_m), answered, float(h),
        float(params.sample_step_s), n_nodes, int(params.n_samples))
    if earlier is not None and again is not None:
        merged = np.array((earlier.north_m, earlier.east_m, earlier.velocity_north_mps, earlier.velocity_east_mps))
        merged[:, again] = rolled
        merged_return = earlier.return_time_s.copy()
        merged_return[again] = return_time
        rolled, return_time = merged, merged_return
    time_s: Array = np.asarray(np.arange(params.n_samples + 1) * params.sample_step_s, dtype=np.float64)
    answered = answered.copy()
    for a in (time_s, rolled, return_time, answered):
        a.setflags(write=False)
    return OwnPrediction(time_s, rolled[0], rolled[1], rolled[2], rolled[3], return_time, answered)


@njit(cache=True)
def predict_targets(north_m: Array, east_m: Array, vn_mps: Array, ve_mps: Array,
                    time_s: Array) -> tuple[Array, Array]:
    """Straight-line target positions, arrays of shape (n_targets, n_samples + 1)."""
    out = np.empty((2, north_m.shape[0], time_s.shape[0]))
    for i in range(north_m.shape[0]):
        for j in range(time_s.shape[0]):
            out[0, i, j] = north_m[i] + vn_mps[i] * time_s[j]
            out[1, i, j] = east_m[i] + ve_mps[i] * time_s[j]
    return out[0], out[1]
