"""Seamanship figures of closed-loop runs, as a navigator would judge them (issue 7's acceptance criteria).

Per target encounter (a target the planner assessed or saw as a hazard at least once): realised clearance
(separation minus the two half lengths) against the planner's required clearance d_safe,i − (L_own + L_i)/2,
hull-rectangle overlap, number of changes of maneuver while the target was in play. Per run: the first
action for give-way roles, the stand-on own ship holding course and speed while Rule 17(a)(i) applies,
never to port for a port-side crosser, head-on passing port to port, changes closer than 15 s, back on route.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from itertools import pairwise

import numpy as np

from colav_explain.pipeline import RunRecord
from colav_explain.planner import encounter as enc
from colav_explain.sim.vessels import VesselModel
from colav_explain.units import wrap_to_pi

MIN_CHANGE_GAP_S = 15.0
"""Two changes of maneuver closer than this count as a zig-zag."""
SETTLE_S = 120.0
"""After the last target is out of play the run must last max(this, 3 t_90, the LOS return time) to judge the return
to the route (:func:`los_return_time_s`)."""


@dataclass(frozen=True, slots=True)
class TargetFigures:
    """One target encounter of a run."""

    target_id: str
    clearance_m: float
    """Smallest separation minus the two half lengths."""
    required_m: float
    """The planner's required clearance d_safe,i − (L_own + L_i) / 2."""
    overlap: bool
    """The hull rectangles overlapped at some time."""
    changes: int
    """Changes of the chosen maneuver while the target was assessed or a hazard."""
    head_on: bool
    """The target was a head-on encounter (Rule 14) when first assessed."""
    passed_port_to_port: bool
    """At the closest approach the target was on the own port side."""


@dataclass(frozen=True, slots=True)
class RunFigures:
    """Seamanship figures of one run (None where a criterion does not apply)."""

    scenario_id: str
    targets: tuple[TargetFigures, ...]
    first_action_ok: bool | None
    """Give-way or head-on roles only: the first maneuver turns to starboard or only slows down."""
    stand_on_ok: bool | None
    """Stand-on targets only: course and speed kept (no change of maneuver) while every target is at 17(a)(i)."""
    port_turns_for_port_crosser: int
    """Plans choosing a port offset with a port-side crosser assessed (Rule 17(c))."""
    quick_changes: int
    """Changes of maneuver less than 15 s after the previous one."""
    back_on_route: bool | None
    """Cross-track error at the end under max(50 m, L_own), for runs that last long enough after the encounter."""


def _corners(n: float, e: float, course: float, length: float, width: float) -> np.ndarray:
    c, s = math.cos(course), math.sin(course)
    along = np.array([c, s]) * length / 2.0
    across = np.array([-s, c]) * width / 2.0
    centre = np.array([n, e])
    return np.array([centre + along + across, centre + along - across, centre - along - across,
                     centre - along + across])


def rectangles_overlap(a: np.ndarray, b: np.ndarray) -> bool:
    """Separating-axis test of two rectangles given by their 4 corners (north, east)."""
    for poly in (a, b):
        for k in range(2):
            edge = poly[k + 1] - poly[k]
            axis = np.array([-edge[1], edge[0]])
            pa, pb = a @ axis, b @ axis
            if pa.max() < pb.min() or pb.max() < pa.min():
                return False
    return True


def route_distance_m(waypoints_m: Sequence[tuple[float, float]], north_m: float, east_m: float) -> float:
    """Distance (m) from a position to the nearest point of a route's polyline."""
    pts = np.array(waypoints_m)
    p = np.array([north_m, east_m])
    best = math.inf
    for a, b in pairwise(pts):
        ab = b - a
        t = float(np.clip(np.dot(p - a, ab) / np.dot(ab, ab), 0.0, 1.0))
        best = min(best, float(np.linalg.norm(p - (a + t * ab))))
    return best


def _cross_track_m(run: RunRecord, j: int) -> float:
    return route_distance_m(run.scenario.own_ship.route.waypoints_m, float(run.own_north_m[j]),
                            float(run.own_east_m[j]))


def settle_time_s(model: VesselModel, lookahead_m: float, speed_mps: float, cross_track_m: float,
                  tolerance_m: float) -> float:
    """How long a run must go on after its last target leaves play for its return to the route to be judged.

    max(``SETTLE_S``, 3 t_90, the LOS return time from ``cross_track_m`` to ``tolerance_m``): a ship released far
    off its route needs the time LOS takes to bring it back, and a run ending sooner is too short to tell.
    """
    t90 = (math.pi / 2.0) / model.max_turn_rate_rad_s + model.course_time_constant_s
    return max(SETTLE_S, 3.0 * t90, los_return_time_s(cross_track_m, tolerance_m, lookahead_m, speed_mps))


def run_figures(run: RunRecord) -> RunFigures:
    """The seamanship figures of one run."""
    plans = run.plans
    own_model = plans[0].observation.own.model
    chosen = [(p.chosen_course_offset_rad, p.chosen_speed_factor) for p in plans]
    change_at = [i for i in range(1, len(plans)) if chosen[i] != chosen[i - 1]]
    if plans and chosen[0] != (0.0, 1.0):
        change_at.insert(0, 0)
    quick = sum(1 for a, b in pairwise(change_at)
                if plans[b].time_s - plans[a].time_s < MIN_CHANGE_GAP_S - 1e-9)
    in_play = np.array([p.assessed | p.hazard_only for p in plans])           # (plans, targets)
    figures = []
    for i, tid in enumerate(run.target_ids):
        if not in_play[:, i].any():
            continue
        spec = run.scenario.targets[i]
        contact = 0.5 * (own_model.length_m + spec.length_m)
        d = np.hypot(run.own_north_m - run.targets_north_m[i], run.own_east_m - run.targets_east_m[i])
        j = int(np.argmin(d))
        overlap = False
        for k in np.flatnonzero(d < math.hypot(own_model.length_m + spec.length_m, own_model.width_m + spec.width_m)):
            a = _corners(run.own_north_m[k], run.own_east_m[k], run.own_course_rad[k], own_model.length_m,
                         own_model.width_m)
            b = _corners(run.targets_north_m[i, k], run.targets_east_m[i, k], run.targets_course_rad[i, k],
                         spec.length_m, spec.width_m)
            overlap = overlap or rectangles_overlap(a, b)
        rows = np.flatnonzero(in_play[:, i])
        changes = sum(1 for c in change_at if rows[0] <= c <= rows[-1] + 1)
        bearing = math.atan2(run.targets_east_m[i, j] - run.own_east_m[j],
                             run.targets_north_m[i, j] - run.own_north_m[j])
        port = float(wrap_to_pi(bearing - run.own_course_rad[j])) < 0.0
        required = float(plans[0].safe_distance_m[i]) - contact
        assessed = np.flatnonzero([p.assessed[i] for p in plans])
        head_on = bool(assessed.size) and int(plans[int(assessed[0])].encounter.situation[i]) == enc.HEAD_ON
        figures.append(TargetFigures(tid, float(d[j]) - contact, required, overlap, changes, head_on, port))
    return RunFigures(run.scenario.id, tuple(figures), _first_action(run), _stand_on(run), _port_turns(run), quick,
                      _back_on_route(run, in_play))


def _first_plan_situations(run: RunRecord) -> set[int]:
    first = next((p for p in run.plans if p.assessed.any()), None)
    return set(first.encounter.situation[first.assessed].tolist()) if first is not None else set()


def _first_action(run: RunRecord) -> bool | None:
    sits = _first_plan_situations(run)
    if not sits or not sits <= {enc.HEAD_ON, enc.CROSSING_GIVE_WAY}:
        return None
    first = next((p for p in run.plans if p.maneuvers), None)
    if first is None:
        return True
    chi, factor = first.chosen_course_offset_rad, first.chosen_speed_factor
    return chi > 0.0 or (chi == 0.0 and factor < 1.0)


def _stand_on(run: RunRecord) -> bool | None:
    sits = _first_plan_situations(run)
    if not sits or not sits <= {enc.CROSSING_STAND_ON, enc.OVERTAKEN}:
        return None
    for p in run.plans:
        # a hazard-only stand-on vessel is stood on for at 17(a)(i) too; a hazard-only give-way one has no stage
        stages = p.stand_on_stage[p.assessed | p.hazard_only]
        kept = (p.chosen_course_offset_rad, p.chosen_speed_factor) == (p.memory_in.course_offset_rad,
                                                                       p.memory_in.speed_factor)
        if stages.size and (stages == enc.STAND_ON_KEEP).all() and not kept:
            return False
    return True


def _port_turns(run: RunRecord) -> int:
    bad = 0
    for p in run.plans:
        e = p.encounter
        port_crosser = (e.situation == enc.CROSSING_STAND_ON) & p.assessed & (e.relative_bearing_rad < 0.0)
        bad += int(bool(port_crosser.any()) and p.chosen_course_offset_rad < 0.0)
    return bad


def los_return_time_s(cross_track_m: float, tolerance_m: float, lookahead_m: float, speed_mps: float) -> float:
    """Time LOS guidance needs to bring a cross-track error down to ``tolerance_m`` on a straight leg.

    With the course taken at once, de/dt = −U e / √(e² + Δ²); integrated in closed form,
    T = [F(e₀) − F(e_tol)] / U with F(e) = √(e² + Δ²) − Δ ln((Δ + √(e² + Δ²)) / e).
    """
    if cross_track_m <= tolerance_m:
        return 0.0

    def f(e: float) -> float:
        r = math.hypot(e, lookahead_m)
        return r - lookahead_m * math.log((lookahead_m + r) / e)

    return (f(cross_track_m) - f(tolerance_m)) / speed_mps


def _back_on_route(run: RunRecord, in_play: np.ndarray) -> bool | None:
    plans = run.plans
    rows = np.flatnonzero(in_play.any(axis=1))
    if rows.size == 0:
        return None
    own = plans[0].observation.own
    model = own.model
    last = plans[int(rows[-1])].time_s
    tolerance = max(50.0, model.length_m)
    off = _cross_track_m(run, min(int(np.searchsorted(run.times_s, last - 1e-9)), len(run.times_s) - 1))
    if run.times_s[-1] - last < settle_time_s(model, own.route.lookahead_m, own.route.speed_mps, off, tolerance):
        return None
    return _cross_track_m(run, len(run.times_s) - 1) < tolerance


@dataclass(frozen=True, slots=True)
class Summary:
    """The acceptance figures over many runs."""

    runs: int
    encounters: int
    collisions: int
    overlaps: int
    clear_share: float
    """Share of target encounters with clearance ≥ the required clearance."""
    worst_ratio: float
    """Smallest clearance / required clearance over all encounters."""
    first_action: tuple[int, int]
    """(good, applicable)."""
    stand_on: tuple[int, int]
    port_turn_runs: int
    head_on_port_to_port: tuple[int, int]
    few_changes: tuple[int, int]
    """Encounters with at most 3 changes of maneuver."""
    quick_change_runs: int
    back_on_route: tuple[int, int]

    def lines(self) -> list[str]:
        """The figures as text lines, with the acceptance thresholds."""
        def frac(pair: tuple[int, int]) -> str:
            good, n = pair
            return f"{good}/{n} ({100.0 * good / n:.1f} %)" if n else "n/a"

        return [
            f"runs: {self.runs}, target encounters: {self.encounters}",
            f"collisions (clearance < 0): {self.collisions}        [accept: 0]",
            f"hull-rectangle overlaps: {self.overlaps}         [accept: 0]",
            f"clearance >= required: {100.0 * self.clear_share:.1f} %   [accept: >= 99 %]",
            f"worst clearance / required: {self.worst_ratio:.2f}   [accept: >= 0.70]",
            f"first action starboard or slower (head-on, give-way): {frac(self.first_action)}   [accept: 100 %]",
            f"stand-on holds course and speed at 17(a)(i): {frac(self.stand_on)}   [accept: 100 %]",
            f"runs with a port turn for a port-side crosser: {self.port_turn_runs}   [accept: 0]",
            f"head-on passes port to port: {frac(self.head_on_port_to_port)}   [accept: 100 %]",
            f"encounters with <= 3 changes of maneuver: {frac(self.few_changes)}   [accept: >= 95 %]",
            f"runs with a change within 15 s of the previous: {self.quick_change_runs}   [accept: 0]",
            f"back on route after the encounter: {frac(self.back_on_route)}   [accept: 100 %]",
        ]


def summarise(figures: list[RunFigures]) -> Summary:
    """Aggregate run figures."""
    tg = [(f.scenario_id, t) for f in figures for t in f.targets]

    def count(values: list[bool | None]) -> tuple[int, int]:
        kept = [v for v in values if v is not None]
        return sum(kept), len(kept)

    ratios = [t.clearance_m / t.required_m for _, t in tg]
    head_on = [t.passed_port_to_port for _, t in tg if t.head_on]
    return Summary(
        runs=len(figures), encounters=len(tg), collisions=sum(t.clearance_m < 0.0 for _, t in tg),
        overlaps=sum(t.overlap for _, t in tg),
        clear_share=float(np.mean([r >= 1.0 - 1e-9 for r in ratios])) if ratios else 1.0,
        worst_ratio=min(ratios, default=1.0), first_action=count([f.first_action_ok for f in figures]),
        stand_on=count([f.stand_on_ok for f in figures]),
        port_turn_runs=sum(f.port_turns_for_port_crosser > 0 for f in figures),
        head_on_port_to_port=(sum(head_on), len(head_on)),
        few_changes=(sum(t.changes <= 3 for _, t in tg), len(tg)),
        quick_change_runs=sum(f.quick_changes > 0 for f in figures),
        back_on_route=count([f.back_on_route for f in figures]))
