"""A faster ``__init__`` for the frozen, slotted dataclasses that the planner and the simulator make at every step.

A frozen dataclass's generated ``__init__`` stores each field with ``object.__setattr__(self, name, value)`` (its
own ``__setattr__`` refuses), about 0.28 µs a field in CPython 3.11. The slot's descriptor stores it in half that
(``type(self).field.__set__(self, value)``). A plan makes five such values, 46 fields; that is 6 µs of a 0.3 ms plan.
:func:`slot_init` gives a class an ``__init__`` that stores through the descriptors; everything else stays the
dataclass's: the frozen ``__setattr__``, ``fields``, ``replace``, ``repr``, equality, pickling.
"""

from __future__ import annotations

import inspect
from dataclasses import MISSING, fields, is_dataclass
from typing import Any, TypeVar

T = TypeVar("T")


def slot_init(cls: type[T]) -> type[T]:
    """``cls`` with its ``__init__`` storing each field through its slot's descriptor (module docstring).

    ``cls`` must be a frozen dataclass with ``slots=True``, without ``__post_init__``, default factories or
    keyword-only fields (a ``TypeError`` says which). The new ``__init__`` has the dataclass's signature: the same
    parameters and defaults; a field with ``init=False`` gets its default.
    """
    params = getattr(cls, "__dataclass_params__", None)
    if not is_dataclass(cls) or params is None or not params.frozen or "__slots__" not in cls.__dict__:
        raise TypeError(f"slot_init: {cls.__qualname__} is not a frozen dataclass with slots=True")
    if hasattr(cls, "__post_init__"):
        raise TypeError(f"slot_init: {cls.__qualname__} has __post_init__, which this __init__ would not call")
    namespace: dict[str, Any] = {}
    arguments, stores = [], []
    for f in fields(cls):
        if f.default_factory is not MISSING or f.kw_only:
            raise TypeError(f"slot_init: field {cls.__qualname__}.{f.name} has a default factory or is keyword-only")
        if f.default is MISSING and not f.init:
            raise TypeError(f"slot_init: field {cls.__qualname__}.{f.name} is not in __init__ and has no default")
        namespace[f"_set_{f.name}"] = cls.__dict__[f.name].__set__
        if f.default is not MISSING:
            namespace[f"_default_{f.name}"] = f.default
        value = f.name if f.init else f"_default_{f.name}"
        if f.init:
            arguments.append(f.name if f.default is MISSING else f"{f.name}=_default_{f.name}")
        stores.append(f"    _set_{f.name}(self, {value})\n")
    exec(f"def __init__(self, {', '.join(arguments)}):\n{''.join(stores) or '    pass'}\n", namespace)
    init = namespace["__init__"]
    init.__qualname__ = f"{cls.__qualname__}.__init__"
    init.__module__ = cls.__module__
    init.__doc__ = f"Store the fields of a {cls.__name__} through their slots (``values.slot_init``)."
    init.__signature__ = inspect.signature(cls.__init__)
    cls.__init__ = init  # type: ignore[method-assign]
    return cls
