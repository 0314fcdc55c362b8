"""The paper's maneuver characteristics (Table II) as constraints on the candidate set."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

Mask = NDArray[np.bool_]
Constraint = Callable[[NDArray[np.float64], NDArray[np.float64], int], Mask]

_EPS = 1e-9

CONSTRAINTS: dict[str, Constraint] = {
    "reduced-speed": lambda chi, u, fact: u < u[fact] - _EPS,
    "port-turn": lambda chi, u, fact: chi < -_EPS,
    "starboard-turn": lambda chi, u, fact: chi > _EPS,
    "closer-to-route": lambda chi, u, fact: np.abs(chi) < np.abs(chi[fact]) - _EPS,
    "farther-from-route": lambda chi, u, fact: np.abs(chi) > np.abs(chi[fact]) + _EPS,
}
"""Characteristic id → constraint C on (course offsets, speed factors, fact index): U_alt < U*,
χ_alt < 0, χ_alt > 0, |χ_alt| < |χ*|, |χ_alt| > |χ*|."""

CHARACTERISTICS: tuple[str, ...] = tuple(CONSTRAINTS)
"""The valid characteristic ids, in the paper's order."""
