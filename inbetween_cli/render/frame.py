"""A neutral description of one frame: paths with styles, no library types.

Coordinates are canvas units with y growing downward (as in SVG); one unit is one
PNG pixel.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

RGBA = tuple[int, int, int, int]


@dataclass(frozen=True)
class PathStyle:
    """Stroke and fill; ``None`` means not drawn. Colours are ``(r, g, b, a)`` bytes."""

    stroke: RGBA | None
    width: float
    fill: RGBA | None


@dataclass(frozen=True)
class FramePath:
    """One curve of a frame.

    Attributes
    ----------
    id : str
        The curve's name.
    kind : {"cubic", "line"}
        ``cubic``: ``points`` is the start point followed by three points per cubic
        Bézier segment (SVG ``M`` then ``C``); ``line``: the start point followed by
        one point per line segment (``M`` then ``L``).
    points : ndarray, shape (m, 2)
    closed : bool
        Close the path (SVG ``Z``).
    style : PathStyle
    """

    id: str
    kind: str
    points: NDArray[np.float64]
    closed: bool
    style: PathStyle


@dataclass(frozen=True)
class Marker:
    """A point drawn on top of the frame (constraint overlay): green when ``ok``."""

    x: float
    y: float
    ok: bool
    label: str = ""


@dataclass(frozen=True)
class Frame:
    """Everything a writer needs to draw one frame."""

    number: int
    width: int
    height: int
    background: RGBA | None
    paths: tuple[FramePath, ...]
    markers: tuple[Marker, ...] = ()
