"""What the planner observes: the own ship (with its route and model) and the targets, at one time."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import DTypeLike, NDArray

from colav_explain.geometry import velocity
from colav_explain.sim.guidance import RouteGeometry
from colav_explain.sim.vessels import VesselModel
from colav_explain.values import slot_init

Array = NDArray[np.float64]


def readonly(values: object, dtype: type = float) -> NDArray:
    """A read-only numpy copy of ``values``."""
    out: NDArray = np.array(values, dtype=dtype)
    frozen(out)
    return out


def frozen(*arrays: NDArray) -> tuple[NDArray, ...]:
    """The arrays, made read-only in place (fresh kernel outputs: freeze each block once, then take views).

    ``setflags(False)``, the flag given by position: parsing ``write=False`` cost 0.3 µs more per array than the
    flag itself (0.49 against 0.19 µs), and a plan freezes 18 arrays. numpy's method takes ``write`` first by
    position (``ndarray.setflags(write=None, align=None, uic=None)``); its type stubs list the flags as keywords only.
    """
    for a in arrays:
        a.setflags(False)  # type: ignore[call-arg]
    return arrays


def kernel_array(values: object, dtype: DTypeLike = np.float64) -> NDArray:
    """``values`` as the one array type the compiled kernels take: read-only, C-contiguous, ``dtype``, at least 1-D.

    ``values`` itself when it is such an array already, else a read-only view of it (or of its converted copy); it is
    never modified. numba compiles a kernel once per combination of argument types, and a writable array is another
    type than a read-only one (as is another dtype or layout): every call from Python passes its arrays through
    this, so that each kernel is compiled once (the rollout takes about a minute) and cached once.
    """
    out: NDArray = np.ascontiguousarray(values, dtype=dtype)
    if out.flags.writeable:
        out = out.view()
        out.flags.writeable = False
    return out


def inner_array(values: object, dtype: DTypeLike = np.float64) -> NDArray:
    """A writable, C-contiguous copy of ``values`` (``dtype``, at least 1-D): the type of an array a kernel made.

    For a call from Python into a kernel that the planner's one compiled step (``planner.sbmpc._plan_kernel``) also
    calls with arrays it computed itself: passed as this type, the kernel is compiled once for both callers (see
    :func:`kernel_array`). A copy: ``values`` is never modified.
    """
    return np.array(values, dtype=dtype, order="C", ndmin=1)


@slot_init
@dataclass(frozen=True, slots=True)
class OwnShipState:
    """Own-ship state as observed by the planner."""

    north_m: float
    east_m: float
    course_rad: float
    speed_mps: float
    leg_index: int
    """Active route leg of the LOS autopilot."""
    route: RouteGeometry
    model: VesselModel


@slot_init
@dataclass(frozen=True, slots=True, eq=False)
class TargetStates:
    """Target vessels as observed (perfect knowledge, as in the paper): arrays of shape (n_targets,)."""

    ids: tuple[str, ...]
    north_m: Array
    east_m: Array
    course_rad: Array
    speed_mps: Array
    length_m: Array
    width_m: Array

    @staticmethod
    def build(ids: tuple[str, ...], north_m: object, east_m: object, course_rad: object, speed_mps: object,
              length_m: object, width_m: object) -> TargetStates:
        """Build with read-only copies of every array."""
        return TargetStates(tuple(ids), readonly(north_m), readonly(east_m), readonly(course_rad),
                            readonly(speed_mps), readonly(length_m), readonly(width_m))

    def moved(self, north_m: Array, east_m: Array, course_rad: Array | None = None,
              speed_mps: Array | None = None) -> TargetStates:
        """The same targets at new positions (and courses, speeds), sharing the unchanged arrays.

        The new arrays are taken over and made read-only: the caller hands them over and keeps no reference.
        """
        frozen(*(a for a in (north_m, east_m, course_rad, speed_mps) if a is not None))
        return TargetStates(self.ids, north_m, east_m, self.course_rad if course_rad is None else course_rad,
                            self.speed_mps if speed_mps is None else speed_mps, self.length_m, self.width_m)

    @property
    def count(self) -> int:
        """Number of targets."""
        return len(self.ids)

    def velocity(self) -> tuple[Array, Array]:
        """Velocity components (north, east) in m/s."""
        return velocity(self.course_rad, self.speed_mps)


@slot_init
@dataclass(frozen=True, slots=True)
class Observation:
    """Everything the planner sees at one planning time."""

    time_s: float
    own: OwnShipState
    targets: TargetStates
