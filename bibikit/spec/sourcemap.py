"""Where each node of a spec was written: model path → file, line, column.

pydantic forgets where its input came from, so the codecs record a location for every key,
attribute and element they read; errors and runtime messages map a model path back here.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from bibikit.spec.diagnostics import Diagnostic, Location

PathKey = tuple[str | int, ...]


def dotted(path: Sequence[str | int]) -> str:
    """``("bibi", "brain", "populations", 0, "size")`` → ``bibi.brain.populations[0].size``."""
    text = ""
    for part in path:
        if isinstance(part, int):
            text += f"[{part}]"
        else:
            text += f".{part}" if text else str(part)
    return text


class SourceMap:
    """Locations by model path; lookups fall back to the nearest recorded ancestor."""

    def __init__(self) -> None:
        self._where: dict[PathKey, Location] = {}

    def add(self, path: PathKey, where: Location) -> None:
        """Record where ``path`` was written (the first record wins)."""
        self._where.setdefault(tuple(path), where)

    def set(self, path: PathKey, where: Location) -> None:
        """Record where ``path`` was written, replacing an earlier record (overrides)."""
        self._where[tuple(path)] = where

    def update(self, other: SourceMap, prefix: PathKey = ()) -> None:
        """Merge another map, its paths put under ``prefix``."""
        for path, where in other._where.items():
            self._where.setdefault(prefix + path, where)

    def exact(self, path: PathKey) -> Location | None:
        """The location of exactly ``path``, if recorded."""
        return self._where.get(tuple(path))

    def locate(self, path: PathKey, default: Location) -> Location:
        """The location of ``path`` or of its nearest recorded ancestor."""
        path = tuple(path)
        while path:
            if path in self._where:
                return self._where[path]
            path = path[:-1]
        return self._where.get((), default)


@dataclass
class Parsed:
    """Plain data a codec read from one file, where each node was, and the problems found."""

    data: Any
    where: SourceMap
    problems: list[Diagnostic] = field(default_factory=list)
