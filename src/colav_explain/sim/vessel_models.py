"""Vessel models as pure functions: a first-order course and speed response with rate limits.

State (north_m, east_m, course_rad, speed_mps); command (course_cmd_rad, speed_cmd_mps):

    dN/dt = U cos χ,   dE/dt = U sin χ,
    dχ/dt = sat(wrap(χ_d − χ) / T_χ, ±r_max),
    dU/dt = sat((sat(U_d, 0, U_max) − U) / T_U, ±a_max).

``rates`` and ``rk4_step`` accept scalars or arrays of any (matching) shape and never modify their inputs.
Both run the compiled one-ship kernels ``rates_kernel`` and ``rk4_kernel`` (numba), which the planner's
rollout calls directly: the simulator and the prediction integrate with the same code.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numpy.typing import NDArray

from colav_explain.sim.vessels import VesselModel, model_constants

Array = NDArray[np.float64]
_TWO_PI = 2.0 * np.pi


@njit(cache=True)
def _clip(value: float, low: float, high: float) -> float:
    """min(max(value, low), high) with numpy's minimum/maximum choice of operand."""
    value = value if value >= low else low
    return value if value <= high else high


@njit(cache=True)
def wrap_kernel(angle_rad: float) -> float:
    """(angle + π) mod 2π − π, as ``units.wrap_to_pi``, skipping the modulo when the angle is already in range."""
    shifted = angle_rad + np.pi
    if 0.0 <= shifted < _TWO_PI:
        return shifted - np.pi
    return shifted % _TWO_PI - np.pi


@njit(cache=True)
def rates_kernel(course_rad: float, speed_mps: float, course_cmd_rad: float, speed_cmd_mps: float,
                 constants: tuple[float, float, float, float, float]) -> tuple[float, float]:
    """Course rate (rad/s) and acceleration (m/s²) for one ship; ``constants`` from :func:`model_constants`."""
    t_course, t_speed, r_max, a_max, u_max = constants
    error = wrap_kernel(course_cmd_rad - course_rad)
    target = _clip(speed_cmd_mps, 0.0, u_max)
    return (_clip(error * (1.0 / t_course), -r_max, r_max),
            _clip((target - speed_mps) * (1.0 / t_speed), -a_max, a_max))


@njit(cache=True)
def rk4_kernel(north_m: float, east_m: float, course_rad: float, speed_mps: float, course_cmd_rad: float,
               speed_cmd_mps: float, constants: tuple[float, float, float, float, float],
               dt_s: float) -> tuple[float, float, float, float]:
    """One RK4 step for one ship (see :func:`rk4_step`); the simulator and the planner's rollouts both use it."""
    return rk4_from_velocity(north_m, east_m, course_rad, speed_mps, speed_mps * np.cos(course_rad),
                             speed_mps * np.sin(course_rad), course_cmd_rad, speed_cmd_mps, constants, dt_s)


@njit(cache=True)
def rk4_from_velocity(north_m: float, east_m: float, course_rad: float, speed_mps: float, vn_mps: float,
                      ve_mps: float, course_cmd_rad: float, speed_cmd_mps: float,
                      constants: tuple[float, float, float, float, float],
                      dt_s: float) -> tuple[float, float, float, float]:
    """:func:`rk4_kernel` given the velocity (U cos χ, U sin χ) at the start, which a rollout has at hand."""
    half = 0.5 * dt_s
    c1, u1 = course_rad, speed_mps
    r1, a1 = rates_kernel(c1, u1, course_cmd_rad, speed_cmd_mps, constants)
    c2, u2 = c1 + half * r1, u1 + half * a1
    r2, a2 = rates_kernel(c2, u2, course_cmd_rad, speed_cmd_mps, constants)
    c3, u3 = c1 + half * r2, u1 + half * a2
    r3, a3 = rates_kernel(c3, u3, course_cmd_rad, speed_cmd_mps, constants)
    c4, u4 = c1 + dt_s * r3, u1 + dt_s * a3
    r4, a4 = rates_kernel(c4, u4, course_cmd_rad, speed_cmd_mps, constants)
    sixth = dt_s / 6.0
    vn = vn_mps + 2.0 * u2 * np.cos(c2) + 2.0 * u3 * np.cos(c3) + u4 * np.cos(c4)
    ve = ve_mps + 2.0 * u2 * np.sin(c2) + 2.0 * u3 * np.sin(c3) + u4 * np.sin(c4)
    course = wrap_kernel(c1 + sixth * (r1 + 2.0 * r2 + 2.0 * r3 + r4))
    speed = u1 + sixth * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
    return north_m + sixth * vn, east_m + sixth * ve, course, speed if speed >= 0.0 else 0.0


@njit(cache=True)
def _rates_many(course: Array, speed: Array, course_cmd: Array, speed_cmd: Array,
                constants: tuple[float, float, float, float, float]) -> tuple[Array, Array]:
    rate, accel = np.empty(course.shape[0]), np.empty(course.shape[0])
    for k in range(course.shape[0]):
        rate[k], accel[k] = rates_kernel(course[k], speed[k], course_cmd[k], speed_cmd[k], constants)
    return rate, accel


@njit(cache=True)
def _rk4_many(north: Array, east: Array, course: Array, speed: Array, course_cmd: Array, speed_cmd: Array,
              constants: tuple[float, float, float, float, float], dt_s: float) -> tuple[Array, Array, Array, Array]:
    out = np.empty((4, north.shape[0]))
    for k in range(north.shape[0]):
        out[0, k], out[1, k], out[2, k], out[3, k] = rk4_kernel(north[k], east[k], course[k], speed[k],
                                                                course_cmd[k], speed_cmd[k], constants, dt_s)
    return out[0], out[1], out[2], out[3]


def _flat(*values: Array | float) -> tuple[tuple[int, ...], list[Array]]:
    """Broadcast to one shape; return the shape and contiguous float64 1-D copies."""
    arrays = np.broadcast_arrays(*(np.asarray(v, dtype=np.float64) for v in values))
    return arrays[0].shape, [np.ascontiguousarray(a).reshape(-1) for a in arrays]


def rates(course_rad: Array | float, speed_mps: Array | float, course_cmd_rad: Array | float,
          speed_cmd_mps: Array | float, model: VesselModel) -> tuple[Array, Array]:
    """Course rate (rad/s) and acceleration (m/s²) of the first-order model."""
    shape, (c, u, cc, uc) = _flat(course_rad, speed_mps, course_cmd_rad, speed_cmd_mps)
    out = _rates_many(c, u, cc, uc, model_constants(model))
    return out[0].reshape(shape), out[1].reshape(shape)


def rk4_step(north_m: Array | float, east_m: Array | float, course_rad: Array | float, speed_mps: Array | float,
             course_cmd_rad: Array | float, speed_cmd_mps: Array | float, model: VesselModel,
             dt_s: float) -> tuple[Array, Array, Array, Array] | tuple[float, float, float, float]:
    """Advance the state by one classical Runge-Kutta 4 step with the command held over the step.

    Returns new (north_m, east_m, course_rad, speed_mps); the course is wrapped to [-π, π), the speed
    kept ≥ 0. Scalars in, floats out (the simulator's path); arrays of any matching shape in, arrays out.
    """
    constants = model_constants(model)
    if (isinstance(north_m, float | int) and isinstance(east_m, float | int) and isinstance(course_rad, float | int)
            and isinstance(speed_mps, float | int) and isinstance(course_cmd_rad, float | int)
            and isinstance(speed_cmd_mps, float | int)):
        return rk4_kernel(float(north_m), float(east_m), float(course_rad), float(speed_mps), float(course_cmd_rad),
                          float(speed_cmd_mps), constants, float(dt_s))
    shape, (n, e, c, u, cc, uc) = _flat(north_m, east_m, course_rad, speed_mps, course_cmd_rad, speed_cmd_mps)
    out = _rk4_many(n, e, c, u, cc, uc, constants, float(dt_s))
    return out[0].reshape(shape), out[1].reshape(shape), out[2].reshape(shape), out[3].reshape(shape)
