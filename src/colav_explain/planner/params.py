"""SB-MPC parameters: one frozen object, unit-suffixed fields, defaults with their sources.

Weights follow I. B. Hagen's 2016 SB-MPC code (the tuning closest to Johansen et al. 2016), the
transitional weight and side-dependent course weights follow Tengesdal's PSB-MPC library (citing
Hagen et al. 2018). See ``docs/planner.md`` for the table and the reasons for each change.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, fields
from typing import Any

from colav_explain.errors import Problem, ScenarioError, quote
from colav_explain.scenario import limits as lim


def _deg_range(start: int, stop: int, step: int) -> tuple[float, ...]:
    return tuple(math.radians(v) for v in range(start, stop + 1, step))


@dataclass(frozen=True, slots=True)
class SbmpcParams:
    """Parameters of :func:`colav_explain.planner.sbmpc.plan`. Immutable; the planner never writes to them."""

    course_offsets_rad: tuple[float, ...] = _deg_range(-90, 90, 15)
    """Candidate course offsets χ_ca added to the autopilot course reference (13: −90°…+90° in 15°)."""
    speed_factors: tuple[float, ...] = (1.0, 0.5, 0.0)
    """Candidate speed factors P multiplying the autopilot speed reference."""
    period_s: float = 5.0
    """Re-planning period; the own ship tracks the chosen behaviour this long (paper, §2.4)."""
    horizon_s: float = 300.0
    """Prediction horizon T."""
    sample_step_s: float = 0.5
    """Cost sampling step Δt (T / Δt = 600 samples)."""
    prediction_step_s: float = 5.0
    """Integration step of the own-ship rollouts (RK4, LOS in the loop); sampled by cubic Hermite."""
    d_init_m: float = 7200.0
    """COLREG assessment range: a target farther than this is not COLREG-assessed (it may still be a hazard)."""
    d_close_m: float = 300.0
    """Rule 7 risk of collision: the straight-line track entering d_close,i = d_safe,i + d_close − d_safe."""
    d_safe_m: float = 150.0
    """Safety distance between hull ends; d_safe,i = max(d_safe, target_domain_lengths L_i) + (L_own + L_i) / 2."""
    target_domain_lengths: float = 1.6
    """A target's own domain abeam, in its lengths (Fujii and Tanaka 1971: 1.6 L); raises d_safe,i for big ships."""
    risk_time_s: float = 300.0
    """Rule 7 risk of collision: a target is COLREG-assessed once its straight-line track enters d_close,i
    within this time."""
    k_coll: float = 0.5
    """K_coll in C = K_coll |v_own − v_i|² (Hagen 2016: 0.5)."""
    p_exponent: float = 0.5
    """p in R = (d_safe,i / d)^q / t^p (Johansen 2016: 1; 0.5 acts earlier in multi-vessel encounters)."""
    q_exponent: float = 4.0
    """q in R = (d_safe,i / d)^q / t^p."""
    kappa: float = 3.0
    """κ, the COLREG violation weight per target (Hagen 2016: 3)."""
    kappa_against: float = 9.0
    """The COLREG weight per target of a turn against the other vessel's expected action: a port turn or a
    starboard-to-starboard passing in a head-on (Rule 14(a)), a port turn of the stand-on vessel for a vessel on
    her port side (Rule 17(c)); 3 κ, so that breaking one such rule costs more than two ordinary ones."""
    kappa_tc: float = 20.0
    """κ_TC, the transitional cost weight (Tengesdal's PSB-MPC, after Hagen et al. 2018: 20)."""
    k_p: float = 4.0
    """K_P in f_Uref = K_P (1 − P) (Hagen 2016: 2.5, Autosea: 10.5; 4 keeps turns preferred to slowing)."""
    k_chi_starboard: float = 1.3
    """K_χ for starboard offsets in f_χref = K_χ χ²."""
    k_chi_port: float = 1.6
    """K_χ for port offsets (a port turn is penalised more, PSB-MPC)."""
    k_dp: float = 2.0
    """K_ΔP in f_ΔU = K_ΔP |P − P_last|."""
    k_dchi_starboard: float = 0.9
    """K_Δχ for a change to starboard in f_Δχ = K_Δχ (χ − χ_last)²."""
    k_dchi_port: float = 1.2
    """K_Δχ for a change to port."""
    head_on_angle_rad: float = math.radians(22.5)
    """φ_HO: courses within this of reciprocal, target within it of right ahead, make a head-on."""
    overtaking_angle_rad: float = math.radians(112.5)
    """A ship seen more than this from the other's bow is abaft its beam (Rule 13: 22.5° abaft)."""
    side_deadband_rad: float = math.radians(10.0)
    """A target this close to right ahead (or astern) is on neither side for the transitional cost."""
    moving_speed_mps: float = 0.25
    """Below this a ship counts as stationary (no head-on, crossing or overtaking)."""
    stand_on_may_act_tcpa_s: float = 90.0
    """Rule 17(a)(ii): a stand-on own ship may act alone once the straight-line TCPA is this short."""
    stand_on_must_act_tcpa_s: float = 45.0
    """Rule 17(b): below this straight-line TCPA the stand-on own ship must act."""
    switch_cost: float = 2.0
    """Rules 8 and 16: added to the change terms of any candidate other than the maneuver in force (hysteresis)."""
    min_alteration_rad: float = math.radians(30.0)
    """Rule 8(b): a course alteration smaller than this (but not zero) pays ``switch_cost`` in course_change."""
    hold_s: float = 15.0
    """Within this time of the last change of maneuver, leaving the one in force costs ``recent_switch_cost``."""
    recent_switch_cost: float = 50.0
    """The switching cost within ``hold_s`` of the last change (no alteration hard on the heels of another)."""

    def __post_init__(self) -> None:
        problems = [*_range_problems(self)]
        offsets, factors = self.course_offsets_rad, self.speed_factors
        if not offsets or any(not math.isfinite(v) or abs(v) > math.pi / 2 + 1e-9 for v in offsets):
            problems.append(("course_offsets_rad", "expected a non-empty list of offsets within ±π/2 rad"))
        elif 0.0 not in offsets:
            problems.append(("course_offsets_rad", "expected 0.0 among the offsets (the nominal candidate)"))
        if not factors or any(not math.isfinite(v) or not 0.0 <= v <= 1.0 for v in factors):
            problems.append(("speed_factors", "expected a non-empty list of factors in [0, 1]"))
        elif 1.0 not in factors:
            problems.append(("speed_factors", "expected 1.0 among the factors (the nominal candidate)"))
        if len(set(offsets)) != len(offsets) or len(set(factors)) != len(factors):
            problems.append(("course_offsets_rad", "expected distinct offsets and distinct speed factors"))
        for name, most in (("course_offsets_rad", lim.MAX_COURSE_OFFSETS), ("speed_factors", lim.MAX_SPEED_FACTORS)):
            if len(getattr(self, name)) > most:
                problems.append((name, f"expected at most {most} values, got {len(getattr(self, name))}"))
        if not problems and self.sample_step_s > self.prediction_step_s + 1e-12:
            problems.append(("sample_step_s", "expected sample_step_s <= prediction_step_s"))
        ratio = self.horizon_s / self.sample_step_s if not problems else 0.0
        if abs(ratio - round(ratio)) > 1e-9:
            problems.append(("sample_step_s", f"expected a sample step that divides horizon_s ({self.horizon_s:g} s)"))
        elif ratio > lim.MAX_SAMPLES:
            problems.append(("sample_step_s", f"horizon_s / sample_step_s gives {ratio:.0f} samples; expected at "
                                              f"most {lim.MAX_SAMPLES}"))
        if not problems and self.horizon_s / self.prediction_step_s > lim.MAX_ROLLOUT_STEPS:
            problems.append(("prediction_step_s", f"horizon_s / prediction_step_s gives "
                                                  f"{self.horizon_s / self.prediction_step_s:.0f} rollout steps; "
                                                  f"expected at most {lim.MAX_ROLLOUT_STEPS}"))
        if problems:
            raise ScenarioError([Problem("<params>", f"planner.{n}", m) for n, m in problems])

    @property
    def n_samples(self) -> int:
        """Number of cost samples over the horizon."""
        return round(self.horizon_s / self.sample_step_s)

    def to_dict(self) -> dict[str, Any]:
        """All fields as plain JSON-ready values (tuples become lists)."""
        return {f.name: list(v) if isinstance(v := getattr(self, f.name), tuple) else v for f in fields(self)}

    def replace(self, overrides: dict[str, Any], source: str = "<params>") -> SbmpcParams:
        """A copy with fields overridden by name; unknown names and wrong types raise ``ScenarioError``."""
        names = {f.name: f for f in fields(self)}
        problems: list[Problem] = []
        clean: dict[str, Any] = {}
        for key, value in overrides.items():
            if key not in names:
                problems.append(Problem(source, f"planner.{key}", "unknown planner parameter; expected one of "
                                                                  + ", ".join(names)))
                continue
            if isinstance(getattr(self, key), tuple):
                if not isinstance(value, list | tuple) or not all(_is_number(v) for v in value):
                    problems.append(Problem(source, f"planner.{key}", "expected a list of numbers"))
                    continue
                clean[key] = tuple(float(v) for v in value)
            elif not _is_number(value):
                problems.append(Problem(source, f"planner.{key}", f"expected a number, got {quote(value)}"))
            else:
                clean[key] = float(value)
        if problems:
            raise ScenarioError(problems)
        try:
            return dataclasses.replace(self, **clean)
        except ScenarioError as exc:
            raise ScenarioError([Problem(source, p.key_path, p.message) for p in exc.problems]) from None


_M, _A, _S = lim.MAX_DISTANCE_M, lim.MAX_ANGLE_RAD, lim.MAX_SPEED_MPS
_RANGES: dict[str, tuple[float, float, bool]] = {
    "period_s": (lim.MIN_PERIOD_S, lim.MAX_PERIOD_S, True), "horizon_s": (0.0, lim.MAX_HORIZON_S, False),
    "sample_step_s": (lim.MIN_SAMPLE_STEP_S, lim.MAX_PERIOD_S, True),
    "prediction_step_s": (lim.MIN_PREDICTION_STEP_S, lim.MAX_PERIOD_S, True),
    "d_init_m": (0.0, _M, False), "d_close_m": (0.0, _M, False), "d_safe_m": (0.0, _M, False),
    "head_on_angle_rad": (0.0, _A, False), "overtaking_angle_rad": (0.0, _A, False),
    "side_deadband_rad": (0.0, _A, False), "q_exponent": (0.0, lim.MAX_EXPONENT, False),
    "p_exponent": (0.0, lim.MAX_EXPONENT, True), "moving_speed_mps": (0.0, _S, True),
    "stand_on_may_act_tcpa_s": (0.0, lim.MAX_HORIZON_S, False),
    "stand_on_must_act_tcpa_s": (0.0, lim.MAX_HORIZON_S, False),
    "risk_time_s": (0.0, lim.MAX_HORIZON_S, False), "hold_s": (0.0, lim.MAX_HORIZON_S, True),
    "min_alteration_rad": (0.0, _A, True), "target_domain_lengths": (0.0, lim.MAX_EXPONENT, True),
    **{name: (0.0, lim.MAX_WEIGHT, True) for name in ("k_coll", "kappa", "kappa_against", "kappa_tc", "k_p",
                                                       "k_chi_starboard", "k_chi_port", "k_dp", "k_dchi_starboard",
                                                       "k_dchi_port", "switch_cost", "recent_switch_cost")},
}
"""Allowed range of each scalar parameter: (low, high, low included); the reasons are in ``scenario.limits``."""


def _range_problems(params: SbmpcParams) -> list[tuple[str, str]]:
    problems = []
    for name, (low, high, closed) in _RANGES.items():
        value = getattr(params, name)
        ok = isinstance(value, int | float) and math.isfinite(value) and (value >= low if closed else value > low)
        if not (ok and value <= high):
            kind = (("a non-negative" if closed else "a positive") + " number" if low == 0.0
                    else f"a number of at least {low:g}")
            problems.append((name, f"expected {kind} of at most {high:g}, got {quote(value)}"))
    return problems


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)
