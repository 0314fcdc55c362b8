"""Vessel models as pure functions: a first-order course and speed response with rate limits.

State (north_m, east_m, course_rad, speed_mps); command (course_cmd_rad, speed_cmd_mps):

    dN/dt = U cos χ,   dE/dt = U sin χ,
    dχ/dt = sat(wrap(χ_d − χ) / T_χ, ±r_max),
    dU/dt = sat((sat(U_d, 0, U_max) − U) / T_U, ±a_max).

``rates`` and ``rk4_step`` accept scalars or arrays of any (matching) shape and never modify their inputs.
Both run the compiled one-ship kernels ``rates_kernel`` and ``rk4_kernel`` (numba). ``rk4_kernel`` is
``rk4_turning`` from cos χ and sin χ of the state; the planner's rollout calls ``rk4_turning`` directly, carrying
(cos χ, sin χ) from step to step: the simulator and the prediction integrate with the same code.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from colav_explain.jit import njit
from colav_explain.sim.vessels import VesselModel, model_constants

Array = NDArray[np.float64]
_TWO_PI = 2.0 * np.pi


@njit(cache=True, inline="always")
def _clip(value: float, low: float, high: float) -> float:
    """min(max(value, low), high) with numpy's minimum/maximum choice of operand."""
    value = value if value >= low else low
    return value if value <= high else high


@njit(cache=True, inline="always", error_model="numpy")
def wrap_kernel(angle_rad: float) -> float:
    """(angle + π) mod 2π − π, as ``units.wrap_to_pi``, without a branch (so that loops over ships vectorise).

    With s = angle + π the result is s − ⌊s / 2π⌋·2π − π: for s in [0, 2π) that is s − π, and for s in
    [−2π, 0) or [2π, 4π) it is s ± 2π, the same operations as the modulo's there, so the results are numpy's bit
    for bit for |angle| < 3π (the only angles wrapped: differences of two courses within ±3π/2).
    """
    shifted = angle_rad + np.pi
    return shifted - np.floor(shifted / _TWO_PI) * _TWO_PI - np.pi


@njit(cache=True, inline="always", error_model="numpy")
def _wrap_once(angle_rad: float) -> float:
    """:func:`wrap_kernel` for |angle| < 3π with two selects instead of a division (the same operations there)."""
    shifted = angle_rad + np.pi
    shifted = shifted - _TWO_PI if shifted >= _TWO_PI else shifted
    shifted = shifted + _TWO_PI if shifted < 0.0 else shifted
    return shifted - np.pi


@njit(cache=True, inline="always", error_model="numpy")
def _rates_from_error(course_error_rad: float, speed_mps: float, speed_cmd_mps: float,
                      constants: tuple[float, float, float, float, float]) -> tuple[float, float]:
    """Course rate (rad/s) and acceleration (m/s²) given the wrapped course error χ_d − χ."""
    t_course, t_speed, r_max, a_max, u_max = constants
    target = _clip(speed_cmd_mps, 0.0, u_max)
    return (_clip(course_error_rad * (1.0 / t_course), -r_max, r_max),
            _clip((target - speed_mps) * (1.0 / t_speed), -a_max, a_max))


@njit(cache=True, inline="always", error_model="numpy")
def rates_kernel(course_rad: float, speed_mps: float, course_cmd_rad: float, speed_cmd_mps: float,
                 constants: tuple[float, float, float, float, float]) -> tuple[float, float]:
    """Course rate (rad/s) and acceleration (m/s²) for one ship; ``constants`` from :func:`model_constants`."""
    return _rates_from_error(wrap_kernel(course_cmd_rad - course_rad), speed_mps, speed_cmd_mps, constants)


SMALL_TURN_RAD = 1.0
"""Largest |δ| for which :func:`turn_kernel` rotates by its Taylor polynomials; beyond, it calls the C library."""
_SIN_TAYLOR = tuple((-1.0) ** m / math.factorial(2 * m + 1) for m in range(9))
"""(-1)^m / (2m + 1)!, m = 0…8: sin δ to the δ¹⁷ term. The series alternates with falling terms for |δ| ≤ 1, so the
truncation error is at most the first term left out, |δ|¹⁹ / 19! ≤ 8.3e-18."""
_COS_TAYLOR = tuple((-1.0) ** m / math.factorial(2 * m) for m in range(10))
"""(-1)^m / (2m)!, m = 0…9: cos δ to the δ¹⁸ term; truncation error at most |δ|²⁰ / 20! ≤ 4.2e-19 for |δ| ≤ 1."""


@njit(cache=True, inline="always", error_model="numpy")
def turn_kernel(cos_rad: float, sin_rad: float, turn_rad: float, large: bool) -> tuple[float, float]:
    """cos(χ + δ) and sin(χ + δ) from cos χ, sin χ and the turn δ (rad), without evaluating cos χ or sin χ.

    For |δ| ≤ :data:`SMALL_TURN_RAD` cos δ and sin δ are Taylor polynomials (Horner in δ², within ~2 ulp of the C
    library's); larger turns call the C library if ``large`` (pass False only when |δ| ≤ SMALL_TURN_RAD is
    certain: the kernel is then free of calls and branches). A rollout carries (cos χ, sin χ) this way.
    """
    if not large or abs(turn_rad) <= SMALL_TURN_RAD:
        # Estrin's scheme in y = δ²: pairs, then pairs of pairs (a shorter chain of dependent operations than
        # Horner's, the same operation count)
        y = turn_rad * turn_rad
        y2 = y * y
        y4 = y2 * y2
        s, c = _SIN_TAYLOR, _COS_TAYLOR
        sin_d = turn_rad * ((s[0] + s[1] * y) + y2 * (s[2] + s[3] * y)
                            + y4 * ((s[4] + s[5] * y) + y2 * (s[6] + s[7] * y) + y4 * s[8]))
        cos_d = ((c[0] + c[1] * y) + y2 * (c[2] + c[3] * y)
                 + y4 * ((c[4] + c[5] * y) + y2 * (c[6] + c[7] * y) + y4 * (c[8] + c[9] * y)))
    else:
        cos_d, sin_d = np.cos(turn_rad), np.sin(turn_rad)
    return cos_rad * cos_d - sin_rad * sin_d, sin_rad * cos_d + cos_rad * sin_d


@njit(cache=True, inline="always")
def small_turns(constants: tuple[float, float, float, float, float], dt_s: float) -> bool:
    """No turn of an RK4 step of ``dt_s`` can exceed :data:`SMALL_TURN_RAD` (r_max·dt_s ≤ SMALL_TURN_RAD)."""
    return constants[2] * dt_s <= SMALL_TURN_RAD


NEAR_COMMAND_RAD = 3.0 * math.pi - 0.5
"""Largest |χ_d − χ| for which the RK4 step wraps χ_d − χ by one select (:func:`rk4_turning`); then χ_d − χ + π
lies within [−2π, 4π) with a margin of 0.5 rad for its rounding."""


@njit(cache=True, inline="always")
def wrap_free(course_rad: float, course_cmd_rad: float) -> bool:
    """Whether every angle an RK4 step from χ = ``course_rad`` towards χ_d wraps stays within ±3π.

    That is |χ| <= π and |χ_d − χ| <= :data:`NEAR_COMMAND_RAD`; with :func:`small_turns` the step may then take
    ``large_turns=False`` (:func:`rk4_turning`).
    """
    return abs(course_rad) <= np.pi and abs(course_cmd_rad - course_rad) <= NEAR_COMMAND_RAD


@njit(cache=True)
def rk4_kernel(north_m: float, east_m: float, course_rad: float, speed_mps: float, course_cmd_rad: float,
               speed_cmd_mps: float, constants: tuple[float, float, float, float, float],
               dt_s: float) -> tuple[float, float, float, float]:
    """One RK4 step for one ship (see :func:`rk4_step`): :func:`rk4_turning` from cos χ and sin χ of the state."""
    north, east, course, _, _, speed = rk4_turning(north_m, east_m, course_rad, np.cos(course_rad),
                                                   np.sin(course_rad), speed_mps, course_cmd_rad, speed_cmd_mps,
                                                   constants, dt_s, True)
    return north, east, course, speed


@njit(cache=True, inline="always", error_model="numpy")
def rk4_turning(north_m: float, east_m: float, course_rad: float, cos_course: float, sin_course: float,
                speed_mps: float, course_cmd_rad: float, speed_cmd_mps: float,
                constants: tuple[float, float, float, float, float], dt_s: float,
                large_turns: bool) -> tuple[float, float, float, float, float, float]:
    """One RK4 step given cos χ and sin χ at the start: (north_m, east_m, course_rad, cos, sin, speed_mps) after it.

    The stage courses are χ + δ with δ the stage's turn, their direction cosines rotated from the start's
    (:func:`turn_kernel`), and so is the returned (cos, sin) of the new course: a rollout carries them from step
    to step instead of evaluating cos and sin of every stage. The simulator and the planner's rollouts both use it.
    Every turn δ is at most r_max·dt_s (the rates are clipped to ±r_max and the step's turn is their weighted
    mean), so ``large_turns`` may be False when :func:`small_turns` holds, |χ| <= π (a wrapped course, as every
    step returns) and |χ_d − χ| <= :data:`NEAR_COMMAND_RAD` (:func:`wrap_free`): every angle to wrap then lies
    within ±3π, where one ±2π select is :func:`wrap_kernel` bit for bit, and the step is free of calls, branches
    and divisions, so that a loop of steps over ships vectorises. Both variants give the same numbers there.
    """
    half = 0.5 * dt_s
    c1, u1 = course_rad, speed_mps
    # the stage course errors wrap(χ_d − χ − δ) as wrap(e1 − δ), e1 = wrap(χ_d − χ): with |δ| <= 1 (not
    # large_turns) e1 − δ lies within ±3π and one ±2π is all the wrapping it can need; so does χ_d − χ itself
    # (not large_turns: |χ_d − χ| <= NEAR_COMMAND_RAD)
    e1 = wrap_kernel(course_cmd_rad - c1) if large_turns else _wrap_once(course_cmd_rad - c1)
    r1, a1 = _rates_from_error(e1, u1, speed_cmd_mps, constants)
    d2, u2 = half * r1, u1 + half * a1
    r2, a2 = _rates_from_error(wrap_kernel(e1 - d2) if large_turns else _wrap_once(e1 - d2), u2, speed_cmd_mps,
                               constants)
    d3, u3 = half * r2, u1 + half * a2
    r3, a3 = _rates_from_error(wrap_kernel(e1 - d3) if large_turns else _wrap_once(e1 - d3), u3, speed_cmd_mps,
                               constants)
    d4, u4 = dt_s * r3, u1 + dt_s * a3
    r4, a4 = _rates_from_error(wrap_kernel(e1 - d4) if large_turns else _wrap_once(e1 - d4), u4, speed_cmd_mps,
                               constants)
    cos2, sin2 = turn_kernel(cos_course, sin_course, d2, large_turns)
    cos3, sin3 = turn_kernel(cos_course, sin_course, d3, large_turns)
    cos4, sin4 = turn_kernel(cos_course, sin_course, d4, large_turns)
    sixth = dt_s / 6.0
    vn = u1 * cos_course + 2.0 * u2 * cos2 + 2.0 * u3 * cos3 + u4 * cos4
    ve = u1 * sin_course + 2.0 * u2 * sin2 + 2.0 * u3 * sin3 + u4 * sin4
    turn = sixth * (r1 + 2.0 * r2 + 2.0 * r3 + r4)
    cos_new, sin_new = turn_kernel(cos_course, sin_course, turn, large_turns)
    speed = u1 + sixth * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
    # with |χ| <= π and |turn| <= 1 (not large_turns) χ + turn lies within ±3π: one ±2π select wraps it
    course = wrap_kernel(c1 + turn) if large_turns else _wrap_once(c1 + turn)
    return north_m + sixth * vn, east_m + sixth * ve, course, cos_new, sin_new, speed if speed >= 0.0 else 0.0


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
