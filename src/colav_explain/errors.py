"""Typed errors. Every user mistake becomes one of these, never a traceback."""

from __future__ import annotations

from dataclasses import dataclass


class ColavError(Exception):
    """Base class of every error the package raises on purpose."""


@dataclass(frozen=True)
class Problem:
    """One problem found in an input: where it is and what was expected."""

    source: str
    """File name (or ``<request>``) the problem is in."""
    key_path: str
    """Key path inside the document, e.g. ``targets[1].speed_mps`` (empty for the whole document)."""
    message: str
    """What was wrong and what was expected."""

    def __str__(self) -> str:
        where = f"{self.source}: {self.key_path}" if self.key_path else self.source
        return f"{where}: {self.message}"


class InputError(ColavError):
    """Bad user input (a file, a value or a request); exit code 2 at the CLI."""

    def __init__(self, problems: list[Problem] | Problem | str) -> None:
        if isinstance(problems, str):
            problems = [Problem("<input>", "", problems)]
        elif isinstance(problems, Problem):
            problems = [problems]
        self.problems: tuple[Problem, ...] = tuple(problems)
        super().__init__("\n".join(str(p) for p in self.problems))


class ScenarioError(InputError):
    """A scenario file or scenario id that cannot be used."""


class RequestError(InputError):
    """An explanation or API request that cannot be answered (unknown foil, time outside the run...)."""


QUOTE_CHARS = 40
"""Longest part of a value quoted in an error message."""


def quote(value: object) -> str:
    """``repr(value)`` cut to at most :data:`QUOTE_CHARS` characters (``…`` marks a cut), for error messages."""
    if isinstance(value, dict | list | tuple) and len(value) > 8:
        return f"a {type(value).__name__} of {len(value)} items"
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 128:
        return f"an integer of about {int(value.bit_length() * 0.30103)} digits"
    text = repr(value)
    return text if len(text) <= QUOTE_CHARS else text[:QUOTE_CHARS - 1] + "…"
