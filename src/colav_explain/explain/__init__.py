"""The contrastive explanation engine (paper §2.3 and §3): a typed Explanation (fact, foils, F_exp, f_exp, MSX).

The names below come from :mod:`.api`, imported on first use (PEP 562): a module that needs only part of the
engine (the run document reads :mod:`.views`) does not import all of it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from colav_explain.explain.api import Explanation, ask_run, explain, explain_plan, explain_run

__all__ = ["Explanation", "ask_run", "explain", "explain_plan", "explain_run"]


def __getattr__(name: str) -> Any:
    """A name of :data:`__all__`, from :mod:`.api`."""
    if name not in __all__:
        raise AttributeError(f"module 'colav_explain.explain' has no attribute {name!r}")
    from colav_explain.explain import api

    return getattr(api, name)
