"""Planner defaults that follow the own ship: safety and assessment distances, horizon, Rule 17 points.

One documented rule (``docs/planner.md``, "Defaults from the vessel"), from the own ship's length L,
planned speed U, course time constant T_χ and turn-rate limit r_max:

- t_90 = (π/2) / r_max + T_χ, the time to complete a 90° alteration;
- d_safe = max(150 m, 4 L): Fujii and Tanaka's (1971) open-sea domain reaches 4 L ahead of a ship; 150 m is
  the floor tuned for the 8 m Telemetron at 8 m/s;
- Rule 17(b) (must act): the target enters d_safe,i within max(45 s, t_90 + d_safe / U), the time the own ship
  needs to turn away and open d_safe on its own;
- Rule 17(a)(ii) (may act): that time ≤ 17(b) point + max(45 s, t_90), one more alteration's time;
- horizon T = 2 (17(a)(ii) point + max(60 s, t_90)): a give-way vessel has at least the second term to act
  before the stand-on own ship may, and the prediction covers the passing and the return to the route;
  600 cost samples; RK4 step 5 s for T_χ ≤ 5 s, else 10 s (stable for T_χ);
- Rule 7 risk of collision (COLREG assessment): the straight-line track enters d_close,i = d_safe,i + d_safe
  (d_close = 2 d_safe) within T (``risk_time_s`` = T), so every target whose straight-line track is a hazard
  within the horizon is assessed before it is one; d_init = 3 U T, an outer bound that covers targets up to
  twice the own speed.

Times are rounded up to 5 s (the horizon to 30 s), distances to 50 m.
"""

from __future__ import annotations

import math

from colav_explain.planner.params import SbmpcParams
from colav_explain.scenario import limits as lim
from colav_explain.sim.vessels import VesselModel

N_SAMPLES = 600
"""Cost samples over the horizon (the sample step is horizon / 600)."""


def _up(value: float, step: float) -> float:
    return float(math.ceil(value / step - 1e-9) * step)


def turn_time_s(model: VesselModel) -> float:
    """t_90: time for the vessel model to complete a 90° alteration (rate-limited turn plus T_χ)."""
    return (math.pi / 2.0) / model.max_turn_rate_rad_s + model.course_time_constant_s


def params_for(model: VesselModel, speed_mps: float) -> SbmpcParams:
    """Default planner parameters for an own ship of this model at this planned speed (see module docstring)."""
    speed = max(float(speed_mps), 1.0)
    t90 = turn_time_s(model)
    d_safe = max(150.0, _up(4.0 * model.length_m, 50.0))
    must = _up(max(45.0, t90 + d_safe / speed), 5.0)
    may = _up(must + max(45.0, t90), 5.0)
    horizon = min(_up(2.0 * (may + max(60.0, t90)), 30.0), lim.MAX_HORIZON_S)  # slow ships: within the bound
    return SbmpcParams(
        d_safe_m=d_safe, d_close_m=2.0 * d_safe, d_init_m=min(_up(3.0 * speed * horizon, 50.0), lim.MAX_DISTANCE_M),
        risk_time_s=horizon,
        stand_on_must_act_tcpa_s=min(must, horizon), stand_on_may_act_tcpa_s=min(may, horizon), horizon_s=horizon,
        sample_step_s=horizon / N_SAMPLES, prediction_step_s=5.0 if model.course_time_constant_s <= 5.0 else 10.0)
