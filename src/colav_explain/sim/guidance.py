"""Lookahead-based LOS guidance (Breivik & Fossen 2008) along straight route legs.

For the active leg from waypoint i with leg angle α, the cross-track error is
e = −(N − N_i) sin α + (E − E_i) cos α and the course reference χ_d = α + atan(−e / Δ).
The leg switches to the next one when the along-track distance passes (leg length − R_a): the ship
is within the acceptance radius R_a of the next waypoint or has passed its normal. After the last
waypoint the last leg is extended. The public functions are vectorised over ships (arrays of leg indices)
and run the compiled one-ship kernels ``leg_kernel``, ``los_kernel`` and ``guide_kernel`` (numba). ``guide_kernel`` is
``active_leg_kernel`` then ``los_kernel``, and ``los_kernel`` is ``los_course_kernel`` of the cross-track error: the
planner's rollout calls those parts directly (the cross-track error shared with ``los_direction_from_cross``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from colav_explain.jit import njit

Array = NDArray[np.float64]
RouteArrays = tuple[Array, float, float]
"""A route as the kernels take it (:meth:`RouteGeometry.kernel_args`): the (n_legs, 6) leg table, Δ and R_a."""
START_N, START_E, ANGLE, LENGTH, COS, SIN = range(6)
"""Columns of the leg table :attr:`RouteGeometry.legs`."""


@dataclass(frozen=True, slots=True, eq=False)
class RouteGeometry:
    """Precomputed leg geometry of a route (read-only arrays, one entry per leg)."""

    legs: Array
    """(n_legs, 6) leg table, one row per leg: start N, start E (m), α (rad), length (m), cos α, sin α (the
    layout the compiled kernels read; one array, so that a kernel call passes one reference)."""
    speed_mps: float
    lookahead_m: float
    acceptance_radius_m: float

    @staticmethod
    def from_waypoints(waypoints_m: tuple[tuple[float, float], ...], speed_mps: float, lookahead_m: float,
                       acceptance_radius_m: float) -> RouteGeometry:
        """Build the legs of a route from its waypoints."""
        wp = np.asarray(waypoints_m, dtype=float)
        d = np.diff(wp, axis=0)
        angle = np.arctan2(d[:, 1], d[:, 0])
        legs = np.ascontiguousarray(np.stack((wp[:-1, 0], wp[:-1, 1], angle, np.hypot(d[:, 0], d[:, 1]),
                                              np.cos(angle), np.sin(angle)), axis=1))
        legs.setflags(write=False)
        return RouteGeometry(legs, speed_mps=speed_mps, lookahead_m=lookahead_m,
                             acceptance_radius_m=acceptance_radius_m)

    def kernel_args(self) -> RouteArrays:
        """The route as the compiled kernels take it: (leg table, Δ, R_a)."""
        return self.legs, float(self.lookahead_m), float(self.acceptance_radius_m)

    @property
    def start_north_m(self) -> Array:
        """North of each leg's start waypoint (m)."""
        return self.legs[:, START_N]

    @property
    def start_east_m(self) -> Array:
        """East of each leg's start waypoint (m)."""
        return self.legs[:, START_E]

    @property
    def angle_rad(self) -> Array:
        """Leg angle α (rad)."""
        return self.legs[:, ANGLE]

    @property
    def length_m(self) -> Array:
        """Leg length (m)."""
        return self.legs[:, LENGTH]

    @property
    def n_legs(self) -> int:
        """Number of legs (waypoints − 1)."""
        return int(self.legs.shape[0])


_ATAN_P = (-8.750608600031904122785e-1, -1.615753718733365076637e1, -7.500855792314704667340e1,
           -1.228866684490136173410e2, -6.485021904942025371773e1)
_ATAN_Q = (2.485846490142306297962e1, 1.650270098316988542046e2, 4.328810604912902668951e2,
           4.853903996359136964868e2, 1.945506571482613964425e2)
"""Cephes ``atan`` (S. L. Moshier, Cephes Math Library 2.8, atan.c): atan t = t + t z P(z) / Q(z), z = t², for
|t| <= 0.66; Q's leading coefficient is 1."""
_TAN_3PI_8 = 2.41421356237309504880
_PI_2_LOW = 6.123233995736765886130e-17
"""π/2 − fl(π/2): the low part added back after the range reduction (half of it for π/4)."""


@njit(cache=True, inline="always", error_model="numpy")
def atan_kernel(x: float) -> float:
    """Atan x (rad) by Cephes' range reduction and rational function (``_ATAN_P``, ``_ATAN_Q``), without a branch.

    |x| > tan(3π/8): π/2 + atan(−1/|x|); |x| > 0.66: π/4 + atan((|x| − 1)/(|x| + 1)); else atan |x|; then the sign
    of x (so atan(−0) = −0).
    Selects instead of branches and no C library call, so that a loop of these vectorises (the LOS course of every
    rollout at every node). Within 1 ulp of the C library's ``atan`` (``tests/core/test_core_atan.py``), and the
    same on every machine (no libm variant chosen at run time).
    """
    a = abs(x)
    big, mid = a > _TAN_3PI_8, a > 0.66
    t = -1.0 / (a if big else 1.0) if big else ((a - 1.0) / (a + 1.0) if mid else a)
    base = 0.5 * np.pi if big else (0.25 * np.pi if mid else 0.0)
    low = _PI_2_LOW if big else (0.5 * _PI_2_LOW if mid else 0.0)
    z = t * t
    p, q = _ATAN_P, _ATAN_Q
    num = (((p[0] * z + p[1]) * z + p[2]) * z + p[3]) * z + p[4]
    den = ((((z + q[0]) * z + q[1]) * z + q[2]) * z + q[3]) * z + q[4]
    return math.copysign(base + ((t * (z * num / den) + t) + low), x)


# The one-ship kernels are inlined into their callers (numba ``inline="always"``): a call that passes an array
# costs reference counting, which at ~10⁴ calls per plan outweighed the arithmetic.
@njit(cache=True, inline="always")
def cross_track(dn_m: float, de_m: float, cos_leg: float, sin_leg: float) -> float:
    """Cross-track error e (m) of a ship (dn, de) (m) from its leg's start, on a leg of direction (cos α, sin α)."""
    return -dn_m * sin_leg + de_m * cos_leg


@njit(cache=True, inline="always")
def leg_kernel(legs: Array, leg: int, north_m: float, east_m: float) -> tuple[float, float]:
    """Along-track distance and cross-track error (m) of one ship on leg ``leg``."""
    dn, de = north_m - legs[leg, START_N], east_m - legs[leg, START_E]
    ca, sa = legs[leg, COS], legs[leg, SIN]
    return dn * ca + de * sa, cross_track(dn, de, ca, sa)


@njit(cache=True, inline="always")
def los_angle(leg_angle_rad: float, lookahead_m: float, cross_m: float) -> float:
    """LOS course reference χ_d = α + atan(−e / Δ) (rad) from the leg angle α and the cross-track error e (m)."""
    return leg_angle_rad - atan_kernel(cross_m / lookahead_m)


@njit(cache=True, inline="always")
def los_course_kernel(legs: Array, lookahead_m: float, leg: int, cross_m: float) -> float:
    """LOS course reference χ_d = α + atan(−e / Δ) (rad) on leg ``leg`` from the cross-track error e (m)."""
    return los_angle(legs[leg, ANGLE], lookahead_m, cross_m)


@njit(cache=True, inline="always")
def los_kernel(legs: Array, lookahead_m: float, north_m: float, east_m: float, leg: int) -> float:
    """LOS course reference χ_d = α + atan(−e / Δ) (rad) of one ship on leg ``leg``."""
    return los_course_kernel(legs, lookahead_m, leg, leg_kernel(legs, leg, north_m, east_m)[1])


@njit(cache=True, inline="always", error_model="numpy")
def los_direction_from_cross(legs: Array, lookahead_m: float, leg: int, cross_m: float) -> tuple[float, float]:
    """The direction (cos χ_d, sin χ_d) of the LOS course reference from the cross-track error e (m).

    With x = e / Δ, χ_d = α − atan x, cos(atan x) = 1 / √(1 + x²) and sin(atan x) = x / √(1 + x²), so
    cos χ_d = (cos α + x sin α) / √(1 + x²) and sin χ_d = (sin α − x cos α) / √(1 + x²).
    """
    x = cross_m / lookahead_m
    ca, sa = legs[leg, COS], legs[leg, SIN]
    scale = 1.0 / np.sqrt(1.0 + x * x)
    return (ca + x * sa) * scale, (sa - x * ca) * scale


@njit(cache=True, inline="always")
def leg_done_kernel(legs: Array, acceptance_radius_m: float, north_m: float, east_m: float, leg: int) -> bool:
    """Whether a ship on leg ``leg`` switches to the next one: not the last leg, along-track >= length − R_a."""
    return (leg < legs.shape[0] - 1
            and leg_kernel(legs, leg, north_m, east_m)[0] >= legs[leg, LENGTH] - acceptance_radius_m)


@njit(cache=True, inline="always")
def active_leg_kernel(legs: Array, acceptance_radius_m: float, north_m: float, east_m: float, leg: int) -> int:
    """The active leg after waypoint switching (may advance several legs at once) of one ship on leg ``leg``."""
    while leg_done_kernel(legs, acceptance_radius_m, north_m, east_m, leg):
        leg += 1
    return leg


@njit(cache=True, inline="always")
def guide_kernel(legs: Array, lookahead_m: float, acceptance_radius_m: float, north_m: float, east_m: float,
                 leg: int) -> tuple[float, int]:
    """LOS course reference (rad) and active leg of one ship; the route from :meth:`RouteGeometry.kernel_args`."""
    leg = active_leg_kernel(legs, acceptance_radius_m, north_m, east_m, leg)
    return los_kernel(legs, lookahead_m, north_m, east_m, leg), leg


@njit(cache=True)
def _legs_many(legs: Array, north_m: Array, east_m: Array, leg: NDArray[np.int64]) -> tuple[Array, Array]:
    along, cross = np.empty(north_m.shape[0]), np.empty(north_m.shape[0])
    for k in range(north_m.shape[0]):
        along[k], cross[k] = leg_kernel(legs, leg[k], north_m[k], east_m[k])
    return along, cross


@njit(cache=True)
def _los_many(legs: Array, lookahead_m: float, north_m: Array, east_m: Array, leg: NDArray[np.int64]) -> Array:
    course = np.empty(north_m.shape[0])
    for k in range(north_m.shape[0]):
        course[k] = los_kernel(legs, lookahead_m, north_m[k], east_m[k], leg[k])
    return course


@njit(cache=True)
def _guide_many(legs: Array, lookahead_m: float, acceptance_radius_m: float, north_m: Array, east_m: Array,
                leg: NDArray[np.int64]) -> tuple[Array, NDArray[np.int64]]:
    course, legs_out = np.empty(north_m.shape[0]), np.empty(north_m.shape[0], dtype=np.int64)
    for k in range(north_m.shape[0]):
        course[k], legs_out[k] = guide_kernel(legs, lookahead_m, acceptance_radius_m, north_m[k], east_m[k], leg[k])
    return course, legs_out


def _flat(north_m: Array | float, east_m: Array | float,
          leg: NDArray[np.int64] | int) -> tuple[tuple[int, ...], Array, Array, NDArray[np.int64]]:
    n, e, g = np.broadcast_arrays(np.asarray(north_m, dtype=np.float64), np.asarray(east_m, dtype=np.float64),
                                  np.asarray(leg, dtype=np.int64))
    return n.shape, np.ascontiguousarray(n).reshape(-1), np.ascontiguousarray(e).reshape(-1), \
        np.ascontiguousarray(g).reshape(-1)


def leg_coordinates(route: RouteGeometry, north_m: Array | float, east_m: Array | float,
                    leg: NDArray[np.int64] | int) -> tuple[Array, Array]:
    """Along-track distance and cross-track error (m, positive = starboard of the leg) on a leg."""
    shape, n, e, g = _flat(north_m, east_m, leg)
    along, cross = _legs_many(route.legs, n, e, g)
    return along.reshape(shape), cross.reshape(shape)


def guide(route: RouteGeometry, north_m: Array | float, east_m: Array | float,
          leg: NDArray[np.int64] | int) -> tuple[Array, NDArray[np.int64]] | tuple[float, int]:
    """LOS course reference (rad) and the active leg after waypoint switching, in one pass.

    Scalars in, (float, int) out (the simulator's path); arrays of any matching shape in, arrays out.
    """
    if isinstance(north_m, float | int) and isinstance(east_m, float | int) and isinstance(leg, int):
        return guide_kernel(*route.kernel_args(), float(north_m), float(east_m), leg)
    shape, n, e, g = _flat(north_m, east_m, leg)
    course, legs = _guide_many(*route.kernel_args(), n, e, g)
    return course.reshape(shape), legs.reshape(shape)


def update_leg(route: RouteGeometry, north_m: Array | float, east_m: Array | float,
               leg: NDArray[np.int64] | int) -> NDArray[np.int64] | int:
    """Active leg index after waypoint switching (may advance several legs at once)."""
    return guide(route, north_m, east_m, leg)[1]


def los_course(route: RouteGeometry, north_m: Array | float, east_m: Array | float,
               leg: NDArray[np.int64] | int) -> Array:
    """LOS course reference χ_d = α + atan(−e / Δ) (rad) on the given leg (no waypoint switching)."""
    shape, n, e, g = _flat(north_m, east_m, leg)
    return _los_many(route.legs, route.lookahead_m, n, e, g).reshape(shape)
