"""PyYAML's safe loader, bounded: aliases refused, nesting depth limited, long integers refused before parsing.

An alias (``*name``) lets a kilobyte of YAML expand to gigabytes, so none is accepted; anchors alone
are harmless. The composer is recursive, so the depth is checked before Python's recursion limit.
"""

from __future__ import annotations

from typing import Any

import yaml
from yaml.composer import ComposerError
from yaml.constructor import ConstructorError

from colav_explain.scenario.limits import MAX_NESTING_DEPTH, MAX_NUMBER_CHARS


class _BoundedLoader(yaml.SafeLoader):
    """The safe loader with no aliases and at most ``MAX_NESTING_DEPTH`` levels."""

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self._depth = 0

    def compose_node(self, parent: yaml.Node | None, index: Any) -> yaml.Node | None:
        """Compose one node, refusing aliases and nodes nested too deeply."""
        if self.check_event(yaml.AliasEvent):
            mark = self.peek_event().start_mark
            raise ComposerError(None, None, "YAML aliases (*name) are not accepted; write the value out", mark)
        self._depth += 1
        try:
            if self._depth > MAX_NESTING_DEPTH:
                mark = self.peek_event().start_mark
                raise ComposerError(None, None, f"nested deeper than {MAX_NESTING_DEPTH} levels", mark)
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


def _bounded_int(loader: yaml.SafeLoader, node: yaml.ScalarNode) -> Any:
    text = str(node.value)
    if len(text) > MAX_NUMBER_CHARS:
        raise ConstructorError(None, None, f"an integer of {len(text)} characters; expected at most "
                                           f"{MAX_NUMBER_CHARS}", node.start_mark)
    return loader.construct_yaml_int(node)


_BoundedLoader.add_constructor("tag:yaml.org,2002:int", _bounded_int)


def load_yaml(text: str) -> Any:
    """The one YAML document in ``text`` (``yaml.YAMLError`` when malformed, aliased or too deep)."""
    loader = _BoundedLoader(text)
    try:
        return loader.get_single_data()
    finally:
        loader.dispose()
