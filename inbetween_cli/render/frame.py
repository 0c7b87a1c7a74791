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
    """Stroke and fill; ``None`` means not drawn. Colours are ``(r, g, b, a)`` bytes.

    ``cap`` (butt, round, square) and ``join`` (miter, round, bevel) shape the stroke as
    SVG's ``stroke-linecap`` and ``stroke-linejoin``; ``opacity`` in ``[0, 1]`` multiplies
    the alpha of both colours.
    """

    stroke: RGBA | None
    width: float
    fill: RGBA | None
    cap: str = "butt"
    join: str = "miter"
    opacity: float = 1.0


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
        Close the path (SVG ``Z``, which closes its last subpath).
    style : PathStyle
    moves : tuple of int
        Indices into ``points`` where a new subpath starts (SVG ``M``): the curve has
        a gap there (:attr:`~inbetween_cli.geom.basis.CurveBasis.gaps`). Each subpath
        is laid out as the whole path is described above. Empty for a connected
        curve, which is every closed one. A fill fills every subpath, each closed by
        its chord, under the nonzero rule over all of them (SVG's default).
    """

    id: str
    kind: str
    points: NDArray[np.float64]
    closed: bool
    style: PathStyle
    moves: tuple[int, ...] = ()


@dataclass(frozen=True)
class Marker:
    """A point drawn on top of the frame (constraint overlay): green when ``ok``."""

    x: float
    y: float
    ok: bool
    label: str = ""


@dataclass(frozen=True)
class FrameMarker:
    """A glyph drawn over the frame (review overlay), centred on ``(x, y)`` (an arrow starts there).

    Attributes
    ----------
    x, y : float
    shape : {"tick", "cross", "circle", "dot", "diamond", "arrow"}
        ``arrow`` points along ``angle``.
    colour : RGBA
    size : float
        Width of the glyph's box (an arrow's length), canvas units.
    width : float
        Stroke width of its lines.
    title : str
        What it marks, for a reader of the SVG (``<title>``); not drawn.
    angle : float
        Direction of an ``arrow``, radians from +x (y down, as the canvas).
    """

    x: float
    y: float
    shape: str
    colour: RGBA
    size: float = 10.0
    width: float = 2.0
    title: str = ""
    angle: float = 0.0


@dataclass(frozen=True)
class FrameLabel:
    """Text drawn over the frame (review overlay).

    ``(x, y)`` is the start of its baseline (``anchor="start"``), its middle
    (``"middle"``) or its end (``"end"``); ``size`` the font size in canvas units;
    ``halo`` a colour outlining the letters so they read over any drawing, or ``None``.
    """

    x: float
    y: float
    text: str
    colour: RGBA
    size: float = 12.0
    anchor: str = "start"
    halo: RGBA | None = (255, 255, 255, 255)


@dataclass(frozen=True)
class Frame:
    """Everything a writer needs to draw one frame.

    ``overlay`` (paths drawn over the curves: tints, gap lines, a legend's box),
    ``glyphs`` and ``labels`` are the review overlay (:mod:`.overlay`), drawn in that
    order after ``paths`` and ``markers``; ordinary frames have none.
    """

    number: int
    width: int
    height: int
    background: RGBA | None
    paths: tuple[FramePath, ...]
    markers: tuple[Marker, ...] = ()
    overlay: tuple[FramePath, ...] = ()
    glyphs: tuple[FrameMarker, ...] = ()
    labels: tuple[FrameLabel, ...] = ()
