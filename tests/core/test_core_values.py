"""``values.slot_init``: the faster ``__init__`` keeps every behaviour of the dataclass's own."""

from __future__ import annotations

import copy
import inspect
import pickle
from dataclasses import FrozenInstanceError, dataclass, field, fields, replace

import numpy as np
import pytest

from colav_explain.planner.cost import Measures
from colav_explain.planner.encounter import Encounter
from colav_explain.planner.prediction import OwnPrediction
from colav_explain.planner.sbmpc import PlannerMemory, PlanResult
from colav_explain.sim.state import Observation, OwnShipState, TargetStates
from colav_explain.values import slot_init

DECORATED = (PlannerMemory, PlanResult, OwnPrediction, Measures, Encounter, OwnShipState, TargetStates, Observation)


@dataclass(frozen=True, slots=True)
class Plain:
    a: int
    b: tuple[int, ...] = ()
    c: float = 1.5
    hidden: int | None = field(default=None, init=False, repr=False, compare=False)


Fast = slot_init(dataclass(frozen=True, slots=True)(type("Fast", (), {
    "__annotations__": {"a": "int", "b": "tuple[int, ...]", "c": "float", "hidden": "int | None"},
    "b": (), "c": 1.5, "hidden": field(default=None, init=False, repr=False, compare=False)})))


def test_same_fields_defaults_and_errors_as_the_dataclass_init():
    assert [f.name for f in fields(Fast)] == [f.name for f in fields(Plain)]
    assert str(inspect.signature(Fast)) == str(inspect.signature(Plain))
    for args, kwargs in (((1,), {}), ((1, (2, 3)), {}), ((1,), {"c": 2.0}), ((), {"a": 4, "b": (5,), "c": -1.0})):
        fast, plain = Fast(*args, **kwargs), Plain(*args, **kwargs)
        assert [getattr(fast, f.name) for f in fields(Fast)] == [getattr(plain, f.name) for f in fields(Plain)]
        assert fast.hidden is None
        assert repr(fast).replace("Fast", "Plain") == repr(plain)
    for args, kwargs in (((), {}), ((1, 2, 3, 4), {}), ((1,), {"hidden": 2}), ((1,), {"d": 0})):
        with pytest.raises(TypeError):
            Plain(*args, **kwargs)
        with pytest.raises(TypeError):
            Fast(*args, **kwargs)


def test_the_value_stays_frozen_comparable_replaceable_and_picklable():
    x = Fast(1, (2,))
    with pytest.raises(FrozenInstanceError):
        x.a = 2  # type: ignore[misc]
    assert x == Fast(1, (2,)) and x != Fast(1, (3,)) and hash(x) == hash(Fast(1, (2,)))
    assert replace(x, c=3.0) == Fast(1, (2,), 3.0)
    assert pickle.loads(pickle.dumps(x)) == x and copy.deepcopy(x) == x


@pytest.mark.parametrize("cls", DECORATED, ids=lambda c: c.__name__)
def test_the_project_classes_keep_their_dataclass_signature(cls):
    params = inspect.signature(cls).parameters
    assert list(params) == [f.name for f in fields(cls) if f.init]
    assert cls.__init__.__qualname__ == f"{cls.__qualname__}.__init__"
    defaults = {f.name: f.default for f in fields(cls) if f.init}
    for name, p in params.items():
        assert p.default is inspect.Parameter.empty or p.default == defaults[name]


def test_an_init_false_field_gets_its_default_on_the_prediction():
    nodes = np.zeros((4, 2, 1))
    pred = OwnPrediction(np.zeros(2), nodes, np.zeros((6, 2)), np.zeros(2, np.int64), 5.0, np.full(1, np.inf),
                         np.zeros(0, bool), np.zeros((5, 1)))
    assert pred._samples is None and pred.nodes is nodes


@pytest.mark.parametrize("bad", [
    dataclass(frozen=False, slots=True)(type("Mutable", (), {"__annotations__": {"a": "int"}})),
    dataclass(frozen=True)(type("NoSlots", (), {"__annotations__": {"a": "int"}})),
    dataclass(frozen=True, slots=True)(type("Factory", (), {"__annotations__": {"a": "list[int]"},
                                                           "a": field(default_factory=list)})),
    dataclass(frozen=True, slots=True)(type("Post", (), {"__annotations__": {"a": "int"},
                                                        "__post_init__": lambda self: None})),
    type("NotADataclass", (), {}),
], ids=lambda c: c.__name__)
def test_a_class_it_cannot_serve_is_refused_by_name(bad):
    with pytest.raises(TypeError, match=bad.__name__):
        slot_init(bad)
