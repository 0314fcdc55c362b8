"""Own-ship rollouts for every candidate (LOS in the loop, return to path) and straight-line targets.

Each candidate (χ_ca, P) is simulated with the simulator's own vessel model and RK4 step at
``prediction_step_s``, the course command being χ_LOS(x) + χ_ca and the speed command P·U_ref. The
offset is held until every relevant target is passed along that candidate's own prediction (range
opening and outside d_safe,i); from then on the commands return to the autopilot's (χ_ca = 0, P = 1)
and LOS brings the track back onto the route (Hagen et al. 2022). The rollout is vectorised over
candidates; positions are sampled on the cost grid (``sample_step_s``) by cubic Hermite interpolation
between the integration nodes, which uses each node's position and velocity.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from colav_explain.planner.params import SbmpcParams
from colav_explain.sim.guidance import RouteGeometry, guide
from colav_explain.sim.vessel_models import VesselModel, rk4_step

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


def node_count(step_s: float, sample_s: float, n_samples: int) -> int:
    """Integration steps needed to cover ``n_samples`` cost samples."""
    return math.ceil(n_samples * sample_s / step_s - 1e-9)


@lru_cache(maxsize=16)
def _hermite_basis(step_s: float, sample_s: float, n_samples: int) -> tuple[NDArray[np.int64], Array, Array,
                                                                                Array, Array, Array]:
    t = np.arange(n_samples + 1, dtype=np.float64) * np.float64(sample_s)
    idx = np.minimum((t / step_s).astype(np.int64), max(node_count(step_s, sample_s, n_samples) - 1, 0))
    s: Array = np.asarray(t / step_s - idx, dtype=np.float64)
    s2, s3 = s * s, s * s * s
    weights: tuple[Array, ...] = (2 * s3 - 3 * s2 + 1, (s3 - 2 * s2 + s) * step_s, -2 * s3 + 3 * s2,
                                   (s3 - s2) * step_s, s)
    for a in (idx, *weights):
        a.setflags(write=False)
    h00, h10, h01, h11, frac = weights
    return idx, h00, h10, h01, h11, frac


def predict_own(north_m: float, east_m: float, course_rad: float, speed_mps: float, leg: int,
                route: RouteGeometry, model: VesselModel, course_offsets_rad: Array, speed_factors: Array,
                targets_north_m: Array, targets_east_m: Array, targets_vn_mps: Array, targets_ve_mps: Array,
                safe_distance_m: Array, params: SbmpcParams) -> OwnPrediction:
    """Roll out every candidate over the horizon (see module docstring). Targets: only the relevant ones."""
    n_cand = course_offsets_rad.shape[0]
    h = params.prediction_step_s
    n_nodes = node_count(h, params.sample_step_s, params.n_samples)
    north = np.full(n_cand, float(north_m))
    east = np.full(n_cand, float(east_m))
    course = np.full(n_cand, float(course_rad))
    speed = np.full(n_cand, float(speed_mps))
    legs = np.full(n_cand, int(leg), dtype=np.int64)
    offset = np.array(course_offsets_rad, dtype=float)
    factor = np.array(speed_factors, dtype=float)
    held = (offset != 0.0) | (factor != 1.0)
    return_time = np.full(n_cand, np.inf)
    nodes_n, nodes_e = np.empty((n_nodes + 1, n_cand)), np.empty((n_nodes + 1, n_cand))
    nodes_vn, nodes_ve = np.empty((n_nodes + 1, n_cand)), np.empty((n_nodes + 1, n_cand))
    safe2 = np.square(safe_distance_m)
    has_targets = targets_north_m.shape[0] > 0
    for c in range(n_nodes + 1):
        vn, ve = speed * np.cos(course), speed * np.sin(course)
        nodes_n[c], nodes_e[c], nodes_vn[c], nodes_ve[c] = north, east, vn, ve
        if c == n_nodes:
            break
        if has_targets and held.any():
            t = c * h
            pn = (targets_north_m + targets_vn_mps * t)[None, :] - north[:, None]
            pe = (targets_east_m + targets_ve_mps * t)[None, :] - east[:, None]
            opening = pn * (targets_vn_mps[None, :] - vn[:, None]) + pe * (targets_ve_mps[None, :] - ve[:, None])
            passed = ((opening > 0.0) & (pn * pn + pe * pe > safe2[None, :])).all(axis=1) & held
            if passed.any():
                held &= ~passed
                return_time[passed] = t
                offset[passed], factor[passed] = 0.0, 1.0
        course_ref, legs = guide(route, north, east, legs)
        course_cmd = course_ref + offset
        north, east, course, speed = rk4_step(north, east, course, speed, course_cmd, route.speed_mps * factor,
                                              model, h)
    idx, h00, h10, h01, h11, frac = _hermite_basis(h, params.sample_step_s, params.n_samples)
    nxt = idx + 1
    pos_n = (h00[:, None] * nodes_n[idx] + h10[:, None] * nodes_vn[idx] + h01[:, None] * nodes_n[nxt]
             + h11[:, None] * nodes_vn[nxt])
    pos_e = (h00[:, None] * nodes_e[idx] + h10[:, None] * nodes_ve[idx] + h01[:, None] * nodes_e[nxt]
             + h11[:, None] * nodes_ve[nxt])
    w = frac[:, None]
    vel_n = (1.0 - w) * nodes_vn[idx] + w * nodes_vn[nxt]
    vel_e = (1.0 - w) * nodes_ve[idx] + w * nodes_ve[nxt]
    time_s: Array = np.asarray(np.arange(params.n_samples + 1) * params.sample_step_s, dtype=np.float64)
    out: tuple[Array, ...] = (time_s, pos_n.T.copy(), pos_e.T.copy(), vel_n.T.copy(), vel_e.T.copy(), return_time)
    for a in out:
        a.setflags(write=False)
    return OwnPrediction(*out)


def predict_targets(north_m: Array, east_m: Array, vn_mps: Array, ve_mps: Array,
                    time_s: Array) -> tuple[Array, Array]:
    """Straight-line target positions, arrays of shape (n_targets, n_samples + 1)."""
    return (north_m[:, None] + vn_mps[:, None] * time_s[None, :],
            east_m[:, None] + ve_mps[:, None] * time_s[None, :])
