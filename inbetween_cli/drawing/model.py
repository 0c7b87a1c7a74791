"""The neutral description of SVG drawings: frozen dataclasses of plain numpy arrays."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..errors import Problem, SceneError


class DrawingError(SceneError):
    """An SVG drawing cannot be imported; one :class:`~inbetween_cli.errors.Problem` per issue.

    ``Problem.file`` is the SVG file, ``line``/``column`` locate the element (0: unknown) and
    ``path`` names it (``<path id="nose">``, or a layer).
    """

    @classmethod
    def at(cls, file: str, message: str, line: int = 0, column: int = 0, where: str = "") -> DrawingError:
        """One-problem error."""
        return cls([Problem(file, line, column, where, message)])


@dataclass(frozen=True)
class Style:
    """How a curve is painted, as SVG computes it for the element.

    Colours are ``'#rrggbb'`` or ``'none'``; a colour's own alpha is folded into the
    matching ``*_opacity``. ``width`` is the stroke width in canvas units (scaled by the
    element's transforms as SVG renders it: width × sqrt(|det|) of the linear part).
    ``opacity`` is the product of the element's and its groups' ``opacity``.
    """

    stroke: str = "none"
    fill: str = "#000000"
    width: float = 1.0
    opacity: float = 1.0
    fill_opacity: float = 1.0
    stroke_opacity: float = 1.0
    cap: str = "butt"
    join: str = "miter"


@dataclass(frozen=True, eq=False)
class Curve:
    """One subpath of one element, as cubic Bézier CVs in canvas coordinates (y down).

    Attributes
    ----------
    name : str
        ``inkscape:label``, else ``id``; subpaths after the first get ``-2``, ``-3``, ...
    cvs : ndarray, shape (3n+1, 2) if open, (3n, 2) if closed
        Open: ``n`` cubics chained, CV ``3i`` to ``3i+3``. Closed: the last cubic ends on
        CV 0 (the scene format's closed Bézier, ``d·n`` CVs).
    closed : bool
        The subpath ended with ``Z`` (or is a closed shape).
    style : Style
    element : str
        The element it came from (``<path id="p1">``), for messages.
    line : int
        1-based line of the element in its file.
    """

    name: str
    cvs: NDArray[np.float64]
    closed: bool
    style: Style
    element: str = ""
    line: int = 0

    @property
    def segments(self) -> int:
        """Number of cubic segments."""
        n = self.cvs.shape[0]
        return n // 3 if self.closed else (n - 1) // 3


@dataclass(frozen=True, eq=False)
class Key:
    """One key drawing: its time, where it came from, and its curves by name (document order)."""

    time: float
    source: str
    curves: dict[str, Curve]


@dataclass(frozen=True, eq=False)
class Drawings:
    """Key drawings read from SVG files, keys in time order.

    ``width``/``height`` are the canvas size in px (96 per inch) from the first file;
    ``background`` is Inkscape's page colour or ``'#ffffff'``; ``warnings`` each name the
    file and the element that could not be imported as drawn.
    """

    width: float
    height: float
    background: str
    keys: list[Key]
    warnings: list[str] = field(default_factory=list)

    @property
    def names(self) -> list[str]:
        """Curve names, in the first key's document order."""
        return list(self.keys[0].curves) if self.keys else []
