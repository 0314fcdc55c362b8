"""Per-measure significance thresholds: differences below them are never given as reasons."""

from __future__ import annotations

from dataclasses import dataclass

from colav_explain.units import KNOT_MPS


@dataclass(frozen=True, slots=True)
class Thresholds:
    """Smallest differences worth telling a navigator (after XPlanning's per-attribute thresholds)."""

    cpa_m: float = 10.0
    """CPA distance to the deciding target."""
    cpa_relative: float = 0.05
    """... or this fraction of the larger CPA, whichever is larger."""
    course_deg: float = 2.0
    """Course offset or course change."""
    speed_mps: float = 0.25 * KNOT_MPS
    """Speed offset or speed change."""
    cost: float = 1e-6
    """Any cost difference smaller than this is a tie."""
    tcpa_s: float = 5.0
    """Time of CPA (for earlier/later CPA foils)."""

    def cpa_significant(self, a_m: float, b_m: float) -> bool:
        """Whether two CPA distances differ by a navigator-relevant amount."""
        return abs(a_m - b_m) >= max(self.cpa_m, self.cpa_relative * max(a_m, b_m))


DEFAULT_THRESHOLDS = Thresholds()
"""The thresholds used unless the caller gives others."""
