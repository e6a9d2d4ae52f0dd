"""Errors shared by the core, the CLI and the editor."""
from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass


@dataclass(frozen=True)
class Problem:
    """One problem with an input: where (a JSON location such as
    ``speed.points[3]``, or ``""`` for the whole document) and what."""

    location: str
    message: str

    def format(self, source: str | None = None) -> str:
        parts = [p for p in (source, self.location) if p]
        return ": ".join(parts + [self.message])


class SceneError(ValueError):
    """A scene (file or dict) was refused.  ``problems`` lists every problem
    found; ``str(err)`` is one line per problem, each naming the source file
    (when known) and the JSON location."""

    def __init__(self, problems: str | Iterable[Problem], source: str | None = None):
        if isinstance(problems, str):
            problems = [Problem("", problems)]
        self.problems: list[Problem] = list(problems)
        self.source = source
        super().__init__("\n".join(p.format(source) for p in self.problems))


class UsageError(ValueError):
    """A bad command-line option (exit status 2)."""
