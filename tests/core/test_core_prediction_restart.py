"""The second rollout restarts each candidate where the first released it: the full rollout's result, bit for bit.

``predict_own(answered, earlier=...)`` integrates a candidate the earlier rollout released at node c only from c on,
from the state kept at the release (``OwnPrediction.release_state``), and copies the candidates it never released.
The truth is the full rollout of every candidate from the ship's state with the larger set of answered targets;
the encounters are the generator's (``scenario.generate``), with a bend put into the route so that the candidates
switch legs, and with the safety distances and the answered sets drawn.
"""

from __future__ import annotations

import math
import pickle

import numpy as np
from hypothesis import event, given, settings
from hypothesis import strategies as st

from colav_explain.planner.params import SbmpcParams
from colav_explain.planner.prediction import OwnPrediction, node_count, predict_own
from colav_explain.scenario.generate import KINDS, encounter_document
from colav_explain.scenario.io import parse_scenario
from colav_explain.sim.guidance import update_leg
from colav_explain.sim.world import initial_world, observe

OFFSETS_DEG = (-90.0, -60.0, -30.0, -15.0, 0.0, 15.0, 30.0, 60.0, 90.0)
FACTORS = (1.0, 0.5, 0.0)
HELD = (np.repeat(OFFSETS_DEG, len(FACTORS)) != 0.0) | (np.tile(FACTORS, len(OFFSETS_DEG)) != 1.0)
"""The candidates that hold an offset (the others keep course and speed: nothing to release)."""


def _encounter(kind: str, seed: int, index: int, vessel: str, bend: tuple[float, float] | None,
               course_change_deg: float) -> tuple:
    """(own state, target arrays) of a generated encounter, its route bent at ``bend`` (a waypoint that far along the
    route and that far to starboard, m) and the own course turned by ``course_change_deg``."""
    doc = encounter_document(kind, seed, index, vessel)
    (n0, e0), (n1, e1) = doc["own_ship"]["route"]["waypoints_m"]
    if bend is not None:
        along, side = bend
        length = math.hypot(n1 - n0, e1 - e0)
        un, ue = (n1 - n0) / length, (e1 - e0) / length
        mid = [n0 + along * un - side * ue, e0 + along * ue + side * un]
        doc["own_ship"]["route"]["waypoints_m"] = [[n0, e0], mid, [n1, e1]]
    doc["own_ship"]["course_deg"] = (doc["own_ship"]["course_deg"] + course_change_deg) % 360.0
    obs = observe(initial_world(parse_scenario(doc, f"{doc['id']}.yaml")))
    own, tg = obs.own, obs.targets
    vn, ve = tg.speed_mps * np.cos(tg.course_rad), tg.speed_mps * np.sin(tg.course_rad)
    return own, tg.north_m, tg.east_m, vn, ve


def _rollouts(case: tuple, safe_m: np.ndarray, first: np.ndarray, more: np.ndarray,
              params: SbmpcParams) -> tuple[OwnPrediction, OwnPrediction, OwnPrediction]:
    """The first rollout (``first`` answered), the restarted second one and the full one (``more`` answered)."""
    own, tn, te, vn, ve = case
    offs = np.radians(np.repeat(OFFSETS_DEG, len(FACTORS)))
    facs = np.tile(FACTORS, len(OFFSETS_DEG))
    args = (own.north_m, own.east_m, own.course_rad, own.speed_mps, own.leg_index, own.route, own.model, offs, facs,
            tn, te, vn, ve, safe_m, params)
    earlier = predict_own(*args, answered=first)
    # the restart reads only the prediction's fields: an unpickled one restarts the same
    again = predict_own(*args, answered=more, earlier=pickle.loads(pickle.dumps(earlier)))
    return earlier, again, predict_own(*args, answered=more)


def _assert_same(again: OwnPrediction, full: OwnPrediction) -> None:
    for name in ("nodes", "return_time_s", "release_state"):
        np.testing.assert_array_equal(getattr(again, name), getattr(full, name), err_msg=name)
    np.testing.assert_array_equal(again.answered, full.answered)


def _release_nodes(pred: OwnPrediction) -> np.ndarray:
    rt = pred.return_time_s
    return np.where(np.isfinite(rt), np.rint(np.where(np.isfinite(rt), rt, 0.0) / pred.step_s), -1).astype(int)


def _switches_after_restart(own, earlier: OwnPrediction, full: OwnPrediction) -> bool:
    """Some candidate restarted at its release node changes leg after it in the full rollout (the leg at each node
    by the simulator's switching, node by node)."""
    for k in np.flatnonzero(_release_nodes(earlier) >= 0):
        leg = own.leg_index
        for c in range(full.nodes.shape[1] - 1):
            new = int(update_leg(own.route, float(full.nodes[0, c, k]), float(full.nodes[1, c, k]), leg))
            if new != leg and c > _release_nodes(earlier)[k]:
                return True
            leg = new
    return False


@st.composite
def encounters(draw: st.DrawFn) -> tuple:
    kind = draw(st.sampled_from(KINDS))
    vessel = draw(st.sampled_from(("telemetron", "ferry")))
    bend = draw(st.none() | st.tuples(st.floats(100.0, 4000.0), st.floats(-1500.0, 1500.0)))
    case = _encounter(kind, draw(st.integers(0, 10_000)), draw(st.integers(1, 50)), vessel, bend,
                      draw(st.floats(-40.0, 40.0)))
    n = case[1].shape[0]
    safe = np.array(draw(st.lists(st.floats(50.0, 900.0), min_size=n, max_size=n)))
    # at least one target answered first (with none, nothing was held: the second rollout is a full one)
    first = np.array(draw(st.lists(st.booleans(), min_size=n, max_size=n)))
    first[draw(st.integers(0, n - 1))] = True
    more = first | np.array(draw(st.lists(st.booleans(), min_size=n, max_size=n)))
    horizon = draw(st.sampled_from((60.0, 150.0, 300.0, 600.0)))
    step = 5.0 if vessel == "telemetron" else 10.0
    return case, safe, first, more, SbmpcParams(horizon_s=horizon, sample_step_s=horizon / 600.0,
                                                prediction_step_s=step)


@settings(max_examples=200, deadline=None)
@given(encounters())
def test_the_restarted_second_rollout_is_the_full_rollout_bit_for_bit(drawn):
    case, safe, first, more, params = drawn
    earlier, again, full = _rollouts(case, safe, first, more, params)
    _assert_same(again, full)
    # holding for more targets releases no candidate earlier, and one never released before is not released now
    assert np.all(full.return_time_s >= earlier.return_time_s)
    never = ~np.isfinite(earlier.return_time_s)
    np.testing.assert_array_equal(full.nodes[:, :, never], earlier.nodes[:, :, never])
    c = _release_nodes(earlier)
    n_nodes = earlier.nodes.shape[1] - 1
    for label, hit in (("released at the first node", (c == 0).any()), ("at the last", (c == n_nodes - 1).any()),
                       ("never", (HELD & (c < 0)).any()),
                       ("a leg switch after a restart", _switches_after_restart(case[0], earlier, full))):
        if hit:
            event(label)


def test_restarts_cover_the_first_node_the_last_node_never_and_leg_switches():
    """Generated encounters in which each kind of restart occurs, all of them the full rollout bit for bit.

    Two targets are added and answered in the first rollout: one astern and opening (passed and clear at once: the
    candidates are released at the first node) and, in every other case, one meeting the own ship 400 m abeam
    just before the horizon's last node (released there); the route bends ahead of the ship in every other case.
    """
    seen = {"first node": False, "last node": False, "never": False, "leg switch": False, "changed": False}
    rng = np.random.default_rng(7)
    for index in range(1, 25):
        kind = KINDS[index % len(KINDS)]
        horizon = (60.0, 150.0, 300.0)[index % 3]
        params = SbmpcParams(horizon_s=horizon, sample_step_s=horizon / 600.0)
        n_nodes = node_count(params.prediction_step_s, params.sample_step_s, params.n_samples)
        bend = (float(rng.uniform(0.2, 0.8)) * 7.0 * horizon, float(rng.uniform(-1000.0, 1000.0))) \
            if index % 2 else None
        own, tn, te, vn, ve = _encounter(kind, 3, index, "telemetron", bend, float(rng.uniform(-30.0, 30.0)))
        n = tn.shape[0]
        cos_c, sin_c = math.cos(own.course_rad), math.sin(own.course_rad)
        meet_s, closing = (n_nodes - 1.5) * params.prediction_step_s, own.speed_mps + 5.0
        ahead = [(-3000.0, 0.0, -5.0)] + ([(closing * meet_s, 400.0, -5.0)] if index % 2 == 0 else [])
        for along, side, speed in ahead:
            tn = np.append(tn, own.north_m + along * cos_c - side * sin_c)
            te = np.append(te, own.east_m + along * sin_c + side * cos_c)
            vn, ve = np.append(vn, speed * cos_c), np.append(ve, speed * sin_c)
        safe = np.append(rng.uniform(100.0, 600.0, n), np.full(len(ahead), 150.0))
        first = np.arange(tn.shape[0]) >= n
        first[0] |= index % 3 == 0
        earlier, again, full = _rollouts((own, tn, te, vn, ve), safe, first, np.ones_like(first), params)
        _assert_same(again, full)
        c = _release_nodes(earlier)
        seen["first node"] |= bool((c == 0).any())
        seen["last node"] |= bool((c == n_nodes - 1).any())
        seen["never"] |= bool((HELD & (c < 0)).any())
        seen["leg switch"] |= _switches_after_restart(own, earlier, full)
        seen["changed"] |= bool((full.nodes != earlier.nodes).any())
    assert all(seen.values()), seen
