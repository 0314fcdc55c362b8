"""Own-ship rollouts for every candidate (LOS in the loop, return to path) and straight-line targets.

Each candidate (χ_ca, P) is simulated with the simulator's own vessel model and RK4 step at
``prediction_step_s``, the course command being χ_LOS(x) + χ_ca and the speed command P·U_ref. The
offset is held until every relevant target is passed and clear along that candidate's own prediction: the
range opening and outside d_safe,i, and neither resuming the autopilot's course χ_LOS at U_ref nor sailing the route
itself at U_ref from the ship's foot on its leg would bring it back inside d_safe,i (straight-line CPAs); from then
on the commands return to the autopilot's (χ_ca = 0, P = 1) and LOS brings the track back onto the route (Hagen et
al. 2022). The last two conditions matter when overtaking: alongside a slightly slower vessel the range opens while
it is still ahead, and returning then crossed its bow; and LOS flattens the return onto the route, which an
overtaken vessel sails, so a steep LOS line clear of it was no proof that the return was. Positions are sampled on
the cost grid (``sample_step_s``) by cubic Hermite interpolation between the integration nodes, which uses each node's
position and velocity; the prediction keeps the nodes and makes the samples only when they are read
(:class:`OwnPrediction`): the planner's CPA kernel (``planner.cpa``) evaluates the few it needs itself.
The rollout is one compiled kernel (numba) advancing the candidates in lock-step (:func:`rollout_kernel`); it calls the
simulator's own one-ship kernels (the parts of ``guide_kernel``, and ``rk4_turning``), so prediction and
simulation share code.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from colav_explain.jit import njit
from colav_explain.planner.params import SbmpcParams
from colav_explain.sim.guidance import (
    ANGLE,
    COS,
    SIN,
    START_E,
    START_N,
    RouteGeometry,
    active_leg_kernel,
    cross_track,
    leg_done_kernel,
    los_angle,
    los_direction_from_cross,
)
from colav_explain.sim.state import frozen, inner_array, kernel_array
from colav_explain.sim.vessel_models import VesselModel, model_constants, rk4_turning, small_turns, wrap_free
from colav_explain.values import slot_init

Array = NDArray[np.float64]
SamplingGrid = tuple[Array, Array, NDArray[np.int64], int]
"""A cost grid (:func:`sampling`): sample times (s), Hermite basis, interval starts, node count."""


@slot_init
@dataclass(frozen=True, slots=True, eq=False)
class OwnPrediction:
    """Predicted own-ship motion per candidate: the integration nodes, and the cost grid's samples from them.

    The samples (``north_m``, ``east_m``, ``velocity_north_mps``, ``velocity_east_mps``: read-only arrays of shape
    (n_candidates, n_samples + 1)) are the cubic Hermite interpolation of ``nodes`` with ``basis``
    (:func:`hermite_samples`). They are computed on first use and then kept (``_samples``, the one cached value: a
    pure function of the fields, never part of equality or of a pickle); the planner itself reads only the nodes.
    """

    time_s: Array
    """Sample times relative to the planning time, shape (n_samples + 1,), starting at 0."""
    nodes: Array
    """(4, n_nodes + 1, n_candidates) north, east (m), velocity north, east (m/s) at the integration nodes."""
    basis: Array
    """(6, n_samples + 1) the Hermite basis of every sample on its node interval (:func:`_hermite_basis`)."""
    first_sample: NDArray[np.int64]
    """(n_nodes + 1,) the samples of node interval a are first_sample[a] <= j < first_sample[a + 1]."""
    step_s: float
    """The integration step between the nodes (s)."""
    return_time_s: Array
    """When each candidate's offset is released and the track returns to the route (inf: never)."""
    answered: NDArray[np.bool_]
    """(n_targets,) the targets whose passing released the offsets (the others were not waited for)."""
    release_state: Array
    """(5, n_candidates) course χ (rad), cos χ, sin χ, speed (m/s) and the active route leg (an integer, exact as a
    float) at the node of each candidate's release (zeros and −1: never released); with that node's position the
    rollout's whole state there, from which a rollout for more answered targets restarts (:func:`predict_own`)."""
    _samples: Array | None = field(default=None, init=False, repr=False, compare=False)

    def samples(self) -> Array:
        """(4, n_candidates, n_samples + 1) positions and velocities on the cost grid, read-only (kept once made)."""
        out = self._samples
        if out is None:
            out, = frozen(hermite_samples(self.nodes, self.basis, self.first_sample))
            object.__setattr__(self, "_samples", out)
        return out

    @property
    def north_m(self) -> Array:
        """(n_candidates, n_samples + 1) north position (m) at the samples."""
        return self.samples()[0]

    @property
    def east_m(self) -> Array:
        """(n_candidates, n_samples + 1) east position (m) at the samples."""
        return self.samples()[1]

    @property
    def velocity_north_mps(self) -> Array:
        """(n_candidates, n_samples + 1) north velocity (m/s) at the samples."""
        return self.samples()[2]

    @property
    def velocity_east_mps(self) -> Array:
        """(n_candidates, n_samples + 1) east velocity (m/s) at the samples."""
        return self.samples()[3]

    def __getstate__(self) -> tuple[object, ...]:
        """The fields without the cached samples (a pickle holds the nodes only)."""
        return (self.time_s, self.nodes, self.basis, self.first_sample, self.step_s, self.return_time_s,
                self.answered, self.release_state)

    def __setstate__(self, state: tuple[object, ...]) -> None:
        """Restore the fields of :meth:`__getstate__`; the samples are made again on first use."""
        names = ("time_s", "nodes", "basis", "first_sample", "step_s", "return_time_s", "answered", "release_state")
        for name, value in zip(names, state, strict=True):
            if isinstance(value, np.ndarray):
                frozen(value)  # unpickled arrays are fresh and writable; the fields are read-only
            object.__setattr__(self, name, value)
        object.__setattr__(self, "_samples", None)


_LANES = 8
"""The RK4 pass over the candidates runs on a multiple of this many lanes (whole AVX vectors, no scalar tail)."""


def node_count(step_s: float, sample_s: float, n_samples: int) -> int:
    """Integration steps needed to cover ``n_samples`` cost samples."""
    return math.ceil(n_samples * sample_s / step_s - 1e-9)


@njit(cache=True, inline="always", error_model="numpy")
def _holding(north_m: float, east_m: float, vn_mps: float, ve_mps: float, legs: Array, lookahead_m: float, leg: int,
             cross_m: float, speed_ref_mps: float, targets_north_m: Array, targets_east_m: Array,
             targets_vn_mps: Array, targets_ve_mps: Array, safe2_m2: Array, first: int) -> int:
    """A target that still holds the offset at this node, or −1 if the offset may be released.

    A target holds it unless it is passed and clear of a ship here at (vn, ve) and resuming the route (U_ref along
    the LOS direction, from the cross-track error ``cross_m`` on ``leg``) keeps the straight-line CPA outside
    d_safe,i (``safe2_m2`` its square), and so does the route itself: U_ref along the leg from the ship's foot on it
    (its position less the cross-track error along the leg's normal), the distance now or at that line's CPA. The
    targets are the answered ones at their positions at this node's time; they are
    tried from ``first`` on (the one that held the offset at the node before is likely to hold it still), and the
    LOS direction is computed only when a target is passed and clear: the answer is the same in any order.
    """
    n_targets = targets_north_m.shape[0]
    back_vn, back_ve, have_back = 0.0, 0.0, False
    for j in range(n_targets):
        i = first + j
        i = i - n_targets if i >= n_targets else i
        pn, pe = targets_north_m[i] - north_m, targets_east_m[i] - east_m
        opening = pn * (targets_vn_mps[i] - vn_mps) + pe * (targets_ve_mps[i] - ve_mps)
        if not (opening > 0.0 and pn * pn + pe * pe > safe2_m2[i]):
            return i
        # resuming the route: the straight-line CPA from here must stay outside d_safe,i
        if not have_back:
            back_cos, back_sin = los_direction_from_cross(legs, lookahead_m, leg, cross_m)
            back_vn, back_ve, have_back = speed_ref_mps * back_cos, speed_ref_mps * back_sin, True
        wn, we = targets_vn_mps[i] - back_vn, targets_ve_mps[i] - back_ve
        closing, w2 = -(pn * wn + pe * we), wn * wn + we * we
        if closing > 0.0 and w2 > 0.0:
            tc = closing / w2
            if (pn + wn * tc) ** 2 + (pe + we * tc) ** 2 <= safe2_m2[i]:
                return i
        if on_route_distance2(north_m, east_m, legs, leg, cross_m, speed_ref_mps, targets_north_m[i],
                              targets_east_m[i], targets_vn_mps[i], targets_ve_mps[i], np.inf) <= safe2_m2[i]:
            return i
    return -1


@njit(cache=True, inline="always", error_model="numpy")
def on_route_distance2(north_m: float, east_m: float, legs: Array, leg: int, cross_m: float, speed_ref_mps: float,
                       target_north_m: float, target_east_m: float, target_vn_mps: float, target_ve_mps: float,
                       limit_s: float) -> float:
    """Least squared distance (m²) of a straight-line target from a ship sailing its route, within ``limit_s``.

    The ship sails ``leg`` at U_ref (``speed_ref_mps``) from its foot on the leg: its position (``north_m``,
    ``east_m``) less the cross-track error ``cross_m`` along the leg's normal. LOS flattens a return onto the
    route, so this is where a ship released from its offsets ends up, whatever line LOS starts it on.
    """
    ca, sa = legs[leg, COS], legs[leg, SIN]
    rn, re = target_north_m - (north_m + cross_m * sa), target_east_m - (east_m - cross_m * ca)
    un, ue = target_vn_mps - speed_ref_mps * ca, target_ve_mps - speed_ref_mps * sa
    closing, u2 = -(rn * un + re * ue), un * un + ue * ue
    tc = min(closing / u2, limit_s) if closing > 0.0 and u2 > 0.0 else 0.0
    return (rn + un * tc) ** 2 + (re + ue * tc) ** 2


@lru_cache(maxsize=16)
def _sampling(step_s: float, sample_s: float, n_samples: int) -> SamplingGrid:
    """The sample times (s), the Hermite basis and interval starts (:func:`_hermite_basis`) and the node count.

    Read-only arrays, shared by every prediction on this grid (cached: a pure function of the three numbers).
    """
    n_nodes = node_count(step_s, sample_s, n_samples)
    basis, first = _hermite_basis(step_s, sample_s, n_nodes, n_samples)
    time_s: Array = np.asarray(np.arange(n_samples + 1) * sample_s, dtype=np.float64)
    frozen(time_s, basis, first)
    return time_s, basis, first, n_nodes


@njit(cache=True, error_model="numpy")
def _hermite_basis(step_s: float, sample_s: float, n_nodes: int, n_samples: int) -> tuple[Array, NDArray[np.int64]]:
    """Cubic Hermite basis (6, n_samples + 1) of every sample on its node interval, and the interval starts.

    Rows h00, h10·h, h01, h11·h (positions), s and 1 − s (velocities, linear); the samples of interval a are
    first[a] <= j < first[a + 1] (contiguous, so that the sampling loop vectorises).
    """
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
    return basis, first


@njit(cache=True, inline="always", error_model="numpy")
def hermite_point(h00: float, h10: float, h01: float, h11: float, x_a: float, v_a: float, x_b: float,
                  v_b: float) -> float:
    """One coordinate of a sample from its basis values (``_hermite_basis`` rows 0-3) and the interval's ends."""
    return h00 * x_a + h10 * v_a + h01 * x_b + h11 * v_b


@njit(cache=True, inline="always", error_model="numpy")
def hermite_rate(w: float, w0: float, v_a: float, v_b: float) -> float:
    """One rate (velocity, linear between the nodes) of a sample from its basis rows 4, 5 (s, 1 − s)."""
    return w0 * v_a + w * v_b


@njit(cache=True, error_model="numpy")
def hermite_samples(nodes: Array, basis: Array, first: NDArray[np.int64]) -> Array:
    """(4, n_candidates, n_samples + 1) positions and velocities on the cost grid from the (4, n_nodes + 1, n) nodes."""
    n_cand, n_intervals = nodes.shape[2], max(nodes.shape[1] - 2, 0) + 1
    out = np.empty((4, n_cand, basis.shape[1]))
    b0, b1, b2, b3, b4, b5 = basis[0], basis[1], basis[2], basis[3], basis[4], basis[5]
    for k in range(n_cand):
        o0, o1, o2, o3 = out[0, k], out[1, k], out[2, k], out[3, k]
        for a in range(n_intervals):
            n_a, e_a, vn_a, ve_a = nodes[0, a, k], nodes[1, a, k], nodes[2, a, k], nodes[3, a, k]
            n_b, e_b, vn_b, ve_b = nodes[0, a + 1, k], nodes[1, a + 1, k], nodes[2, a + 1, k], nodes[3, a + 1, k]
            # unsigned sample indices: no negative-index wrap-around, so that LLVM vectorises the loop
            for j in range(np.uint64(first[a]), np.uint64(first[a + 1])):
                h00, h10, h01, h11, w, w0 = b0[j], b1[j], b2[j], b3[j], b4[j], b5[j]
                o0[j] = hermite_point(h00, h10, h01, h11, n_a, vn_a, n_b, vn_b)
                o1[j] = hermite_point(h00, h10, h01, h11, e_a, ve_a, e_b, ve_b)
                o2[j] = hermite_rate(w, w0, vn_a, vn_b)
                o3[j] = hermite_rate(w, w0, ve_a, ve_b)
    return out


@njit(cache=True, inline="always", error_model="numpy")
def _advance(n: int, north: Array, east: Array, course: Array, cos_course: Array, sin_course: Array, speed: Array,
             course_cmd: Array, speed_cmd: Array, constants: tuple[float, float, float, float, float], step_s: float,
             large_turns: bool) -> None:
    """One RK4 step of the first ``n`` lanes, in place (:func:`rk4_turning`).

    Without ``large_turns`` the step has no call and no branch, and LLVM vectorises this loop.
    """
    for k in range(n):
        north[k], east[k], course[k], cos_course[k], sin_course[k], speed[k] = rk4_turning(
            north[k], east[k], course[k], cos_course[k], sin_course[k], speed[k], course_cmd[k], speed_cmd[k],
            constants, step_s, large_turns)


@njit(cache=True, inline="always")
def _load_leg(lane_legs: Array, i: int, legs: Array, leg: int) -> None:
    """Rollout i's copy of its active leg's start north, east (m), angle α (rad), cos α and sin α."""
    lane_legs[0, i], lane_legs[1, i], lane_legs[2, i] = legs[leg, START_N], legs[leg, START_E], legs[leg, ANGLE]
    lane_legs[3, i], lane_legs[4, i] = legs[leg, COS], legs[leg, SIN]


@njit(cache=True, inline="always")
def _store_node(nodes: Array, c: int, k: int, north_m: float, east_m: float, speed_mps: float, cos_course: float,
                sin_course: float) -> None:
    """Node c of candidate k: position and velocity (U cos χ, U sin χ)."""
    nodes[0, c, k], nodes[1, c, k] = north_m, east_m
    nodes[2, c, k], nodes[3, c, k] = speed_mps * cos_course, speed_mps * sin_course


@njit(cache=True, inline="always", error_model="numpy")
def _roll(nodes: Array, release: Array, lane: NDArray[np.int64], begin: NDArray[np.int64], start: Array, legs: Array,
          lookahead_m: float,
          acceptance_radius_m: float, speed_ref_mps: float, constants: tuple[float, float, float, float, float],
          course_offsets_rad: Array, speed_factors: Array, targets_north_m: Array, targets_east_m: Array,
          targets_vn_mps: Array, targets_ve_mps: Array, safe_distance_m: Array, answered: NDArray[np.bool_],
          step_s: float) -> None:
    """Roll out candidates ``lane`` from node ``begin`` on (ascending) into their columns of the outputs, in place.

    Rollout i is candidate lane[i]; from node begin[i] on, from the state ``start[:, i]`` (north, east (m), χ (rad),
    cos χ, sin χ, U (m/s), the active leg), it writes that candidate's nodes (``nodes``, (4, n_nodes + 1,
    n_candidates)) and, at its release, the return time (s) and the state there without the position (``release``,
    (6, n_candidates)), with the offsets ``course_offsets_rad[i]``, ``speed_factors[i]``;
    only the ``answered`` targets hold them. The rollouts advance in lock-step; at each node, in passes over those
    begun: the leg switching; the cross-track errors and LOS courses (a vectorised pass: each rollout's active leg is
    copied out of the leg table when it changes, ``guidance.atan_kernel`` has no call); the node; the release test
    of those still held (the targets' positions at the node computed once); the course command; then one RK4 step
    of all of them (:func:`_advance`, vectorised when no turn can exceed ``SMALL_TURN_RAD``). Each rollout depends
    on its own start only, not on the others.
    """
    n_run, n_nodes = lane.shape[0], nodes.shape[1] - 1
    if n_run == 0:
        return
    # the RK4 pass runs over whole vectors of lanes (the lanes past those begun are advanced too, their results
    # dropped: a rollout's lane is loaded from its start when it begins)
    n_lanes = -(-n_run // _LANES) * _LANES
    answered_at = np.flatnonzero(answered)
    n_answered = answered_at.shape[0]
    # the answered targets: their velocities, d_safe,i², and their positions at the node in progress
    tvn, tve = targets_vn_mps[answered_at], targets_ve_mps[answered_at]
    safe2 = safe_distance_m[answered_at] * safe_distance_m[answered_at]
    tn, te = np.empty(n_answered), np.empty(n_answered)
    north, east, course, cos_course, sin_course, speed = (np.empty(n_lanes), np.empty(n_lanes), np.empty(n_lanes),
                                                          np.empty(n_lanes), np.empty(n_lanes), np.empty(n_lanes))
    course_cmd, speed_cmd = np.empty(n_lanes), np.empty(n_lanes)
    for i in range(n_lanes):  # every lane from a start (those past n_run repeat the last)
        j = min(i, n_run - 1)
        north[i], east[i], course[i], cos_course[i], sin_course[i], speed[i] = \
            start[0, j], start[1, j], start[2, j], start[3, j], start[4, j], start[5, j]
        course_cmd[i], speed_cmd[i] = course[i], speed[i]
    active_leg, cross, course_ref = np.empty(n_run, dtype=np.int64), np.empty(n_lanes), np.empty(n_lanes)
    lane_legs = np.zeros((5, n_lanes))  # each rollout's active leg (``_load_leg``; zeros until it begins)
    offset = np.empty(n_run)
    # the rollouts still held, in order (a shrinking list), and the target that held each at the last node
    held, holding = np.empty(n_run, dtype=np.int64), np.zeros(n_run, dtype=np.int64)
    n_held, n_begun = 0, 0
    small = small_turns(constants, step_s)
    one_leg = legs.shape[0] == 1
    for c in range(begin[0], n_nodes):
        while n_begun < n_run and begin[n_begun] <= c:
            i = n_begun
            north[i], east[i], course[i], cos_course[i], sin_course[i], speed[i] = \
                start[0, i], start[1, i], start[2, i], start[3, i], start[4, i], start[5, i]
            active_leg[i], offset[i], speed_cmd[i] = int(start[6, i]), course_offsets_rad[i], \
                speed_ref_mps * speed_factors[i]
            _load_leg(lane_legs, i, legs, active_leg[i])
            if n_answered > 0 and (offset[i] != 0.0 or speed_factors[i] != 1.0):
                held[n_held] = i
                n_held += 1
            n_begun += 1
        t = c * step_s
        if not one_leg:
            for i in range(n_begun):  # the switch is rare: the loop only tests, and stores only on a switch
                if leg_done_kernel(legs, acceptance_radius_m, north[i], east[i], active_leg[i]):
                    active_leg[i] = active_leg_kernel(legs, acceptance_radius_m, north[i], east[i], active_leg[i] + 1)
                    _load_leg(lane_legs, i, legs, active_leg[i])
        # the cross-track errors and LOS courses: no call, no gather (the pass reads no leg table), so that LLVM
        # vectorises the loop (unsigned indices: no negative-index wrap-around); over whole vectors of lanes, as the
        # RK4 pass (those past the rollouts begun, on zero legs, dropped): a vector loop leaves the rest of its count
        # to a scalar copy, which took most of the pass's time with 39 rollouts (7 of them)
        n_step = min(-(-n_begun // _LANES) * _LANES, n_lanes)
        for i in range(np.uint64(n_step)):
            cross[i] = cross_track(north[i] - lane_legs[0, i], east[i] - lane_legs[1, i], lane_legs[3, i],
                                   lane_legs[4, i])
            course_ref[i] = los_angle(lane_legs[2, i], lookahead_m, cross[i])
        for i in range(n_begun):
            _store_node(nodes, c, lane[i], north[i], east[i], speed[i], cos_course[i], sin_course[i])
        if n_held > 0:
            node_vn, node_ve = nodes[2, c], nodes[3, c]
            for j in range(n_answered):
                tn[j] = targets_north_m[answered_at[j]] + tvn[j] * t
                te[j] = targets_east_m[answered_at[j]] + tve[j] * t
            still = 0
            for j in range(n_held):
                i = held[j]
                k = lane[i]
                holding[i] = _holding(north[i], east[i], node_vn[k], node_ve[k], legs, lookahead_m, active_leg[i],
                                      cross[i], speed_ref_mps, tn, te, tvn, tve, safe2, holding[i])
                if holding[i] < 0:
                    offset[i], speed_cmd[i] = 0.0, speed_ref_mps
                    release[0, k], release[1, k], release[2, k], release[3, k], release[4, k], release[5, k] = \
                        t, course[i], cos_course[i], sin_course[i], speed[i], active_leg[i]
                else:
                    held[still] = i
                    still += 1
            n_held = still
        wrapping = 0
        for i in range(n_begun):
            course_cmd[i] = course_ref[i] + offset[i]
            wrapping += not wrap_free(course[i], course_cmd[i])
        if small and wrapping == 0:
            _advance(n_step, north, east, course, cos_course, sin_course, speed, course_cmd, speed_cmd, constants,
                     step_s, False)
        else:
            _advance(n_step, north, east, course, cos_course, sin_course, speed, course_cmd, speed_cmd, constants,
                     step_s, True)
    for i in range(n_run):
        _store_node(nodes, n_nodes, lane[i], north[i], east[i], speed[i], cos_course[i], sin_course[i])


@njit(cache=True, error_model="numpy")
def rollout_kernel(north_m: float, east_m: float, course_rad: float, speed_mps: float, leg: int, n_nodes: int,
                   earlier_nodes: Array, earlier_release: Array, legs: Array, lookahead_m: float,
                   acceptance_radius_m: float, speed_ref_mps: float,
                   constants: tuple[float, float, float, float, float], course_offsets_rad: Array,
                   speed_factors: Array, targets_north_m: Array, targets_east_m: Array, targets_vn_mps: Array,
                   targets_ve_mps: Array, safe_distance_m: Array, answered: NDArray[np.bool_],
                   step_s: float) -> tuple[Array, Array]:
    """Every candidate's rollout (:func:`_roll`): the nodes and the releases.

    The nodes are (4, n_nodes + 1, n_candidates): north, east, v_north, v_east; the releases (6, n_candidates) the
    return time (s), then the state at the release node (:attr:`OwnPrediction.release_state`): inf, then zeros and −1
    for a candidate never released (one block: each array a compiled call returns costs its boxing).

    Without an earlier rollout (``earlier_nodes`` of no candidate) every candidate starts at node 0 from the ship's
    state. With one, for more answered targets (its nodes and its releases block): a candidate it
    released at node c is rolled out again from its state there, held (it was held up to that node and its nodes up
    to it are the earlier ones, see :func:`predict_own`); the others are copied. One kernel for both, so that the
    rollout is compiled once.
    """
    n_cand = course_offsets_rad.shape[0]
    if earlier_nodes.shape[2] == 0:
        nodes, release = np.empty((4, n_nodes + 1, n_cand)), np.zeros((6, n_cand))
        lane, begin, n_run = np.arange(n_cand), np.zeros(n_cand, dtype=np.int64), n_cand
        start = np.empty((7, n_cand))
        for k in range(n_cand):
            release[0, k], release[5, k] = np.inf, -1.0
            start[0, k], start[1, k], start[2, k], start[3, k], start[4, k], start[5, k], start[6, k] = \
                north_m, east_m, course_rad, np.cos(course_rad), np.sin(course_rad), speed_mps, leg
    else:
        nodes, release = earlier_nodes.copy(), earlier_release.copy()
        released = np.flatnonzero(np.isfinite(release[0]))
        at = np.rint(release[0][released] / step_s).astype(np.int64)  # the node c of a return time c·h
        order = np.argsort(at, kind="mergesort")
        lane, begin = released[order], at[order]
        n_run = lane.shape[0]
        start = np.empty((7, n_run))
        for i in range(n_run):
            k, c = lane[i], begin[i]
            start[0, i], start[1, i] = nodes[0, c, k], nodes[1, c, k]
            for r in range(5):
                start[2 + r, i] = release[1 + r, k]
            release[0, k], release[1, k], release[2, k], release[3, k], release[4, k], release[5, k] = \
                np.inf, 0.0, 0.0, 0.0, 0.0, -1.0
    offsets, factors = np.empty(n_run), np.empty(n_run)
    for i in range(n_run):
        offsets[i], factors[i] = course_offsets_rad[lane[i]], speed_factors[lane[i]]
    _roll(nodes, release, lane, begin, start, legs, lookahead_m, acceptance_radius_m, speed_ref_mps, constants,
          offsets, factors, targets_north_m, targets_east_m, targets_vn_mps, targets_ve_mps, safe_distance_m,
          answered, step_s)
    return nodes, release


def predict_own(north_m: float, east_m: float, course_rad: float, speed_mps: float, leg: int,
                route: RouteGeometry, model: VesselModel, course_offsets_rad: Array, speed_factors: Array,
                targets_north_m: Array, targets_east_m: Array, targets_vn_mps: Array, targets_ve_mps: Array,
                safe_distance_m: Array, params: SbmpcParams, answered: NDArray[np.bool_] | None = None,
                earlier: OwnPrediction | None = None) -> OwnPrediction:
    """Roll out every candidate over the horizon (see module docstring).

    The ``answered`` targets (default: all that are given) hold the offsets until they are passed.

    ``earlier`` is a prediction of the same candidates from the same state and targets: when its answered targets
    are a non-empty subset of these, each candidate it released is rolled out again only from the node of its
    release, from the state it had there (:attr:`OwnPrediction.release_state`), and the others are copied. Holding
    the offsets for more targets can only release a candidate later (a target that holds it for the earlier set
    holds it here too), so up to that node the candidate was held in both rollouts and its nodes are the earlier
    ones; a candidate it never released is held throughout all the same. The result is the full rollout's, bit for
    bit (each candidate's rollout is independent of the others).

    The planner rolls out inside its one compiled step (``sbmpc._plan_kernel``); this is the same kernel called from
    Python, with the arrays of the types that step hands it (``sim.state.inner_array`` for those it computes
    itself), so that the rollout is compiled once.
    """
    h = params.prediction_step_s
    grid = sampling(params)
    legs, lookahead_m, acceptance_m = route.kernel_args()
    answered = inner_array(np.ones(len(targets_north_m), dtype=np.bool_) if answered is None else answered, np.bool_)
    earlier_nodes, earlier_release = inner_array(np.empty((4, 0, 0))), inner_array(np.empty((6, 0)))
    if earlier is not None and earlier.answered.any() and not (earlier.answered & ~answered).any():
        earlier_nodes = inner_array(earlier.nodes)
        earlier_release = inner_array(np.vstack((earlier.return_time_s, earlier.release_state)))
    nodes, release = rollout_kernel(
        float(north_m), float(east_m), float(course_rad), float(speed_mps), int(leg), grid[3], earlier_nodes,
        earlier_release, kernel_array(legs), lookahead_m, acceptance_m, float(route.speed_mps), model_constants(model),
        kernel_array(course_offsets_rad), kernel_array(speed_factors), kernel_array(targets_north_m),
        kernel_array(targets_east_m), inner_array(targets_vn_mps), inner_array(targets_ve_mps),
        inner_array(safe_distance_m), answered, float(h))
    return prediction(grid, float(h), nodes, release, answered)


def sampling(params: SbmpcParams) -> SamplingGrid:
    """The cost grid of ``params``: sample times (s), Hermite basis, interval starts, node count (:func:`_sampling`)."""
    return _sampling(float(params.prediction_step_s), float(params.sample_step_s), int(params.n_samples))


def prediction(grid: SamplingGrid, step_s: float, nodes: Array, release: Array,
               answered: NDArray[np.bool_]) -> OwnPrediction:
    """The :class:`OwnPrediction` of a rollout's outputs (:func:`rollout_kernel`'s nodes and releases), read-only.

    ``grid`` the cost grid it was sampled for (:func:`sampling`), ``step_s`` its integration step, ``answered`` the
    targets that held the offsets. The arrays are the rollout's own, frozen in place.
    """
    time_s, basis, first, _ = grid
    frozen(nodes, release, answered)
    return OwnPrediction(time_s, nodes, basis, first, step_s, release[0], answered, release[1:])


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
