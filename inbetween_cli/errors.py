"""Exception hierarchy. Only :mod:`inbetween_cli.cli` turns these into exit codes."""

from __future__ import annotations

from dataclasses import dataclass


class InbetweenError(Exception):
    """Root of every error the tool raises on purpose."""


@dataclass(frozen=True)
class Problem:
    """One located problem in a scene file.

    ``line`` and ``column`` are 1-based; 0 means "unknown".
    ``path`` is the field path, e.g. ``curves.nose.keys[2].cvs``.
    """

    file: str
    line: int
    column: int
    path: str
    message: str

    def __str__(self) -> str:
        where = f"{self.file}:{self.line}:{self.column}" if self.line else self.file
        return f"{where}: {self.path}: {self.message}" if self.path else f"{where}: {self.message}"


class SceneError(InbetweenError):
    """The scene file cannot be read or is invalid; carries one :class:`Problem` per issue."""

    def __init__(self, problems: list[Problem]) -> None:
        self.problems = list(problems)
        super().__init__("\n".join(str(p) for p in self.problems))


class RenderError(InbetweenError):
    """Output cannot be written (permissions, disk full, foreign files in the way)."""
