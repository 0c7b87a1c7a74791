"""Round and square caps, round and bevel joins for the PNG rasteriser.

aggdraw's pen has no cap or join settings (its ``Pen`` takes a colour, a width and an
opacity; AGG strokes with butt caps and miter joins, limit 4). The other SVG shapes are
built from what it does draw exactly:

* **square cap**: the open subpath is extended by half the width along its end
  tangents, then stroked with butt caps: exactly SVG's square cap.
* **round and bevel joins**: every segment is stroked as its own subpath with butt
  ends, in one path and one pass (AGG's nonzero rule joins them without seams or
  double blending), and the wedge at each joint is filled: a disc of radius
  ``width / 2`` for a round join, the triangle between the joint and the outer ends of
  the two segments' end normals for a bevel.
* **round cap**: a disc of radius ``width / 2`` at each end of an open subpath.

A disc around a point of the curve adds exactly the round cap or join there and
nothing outside SVG's stroke (a point within ``width / 2`` of the end point is within
the butt stroke or in the cap), so the union is SVG's shape. The discs and triangles
are filled in a second pass with the stroke's colour: with an opaque stroke the result
is SVG's; with a translucent one the part of a disc or triangle that overlaps the
stroke is blended twice (a little darker). aggdraw's fill grows every filled shape by
:data:`FILL_GROWTH` pixels (its ``conv_contour``), so discs and the bevel edge are moved
in by that much first.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from . import clip
from .clip import Point, Subpath
from .frame import PathStyle

Array = NDArray[np.float64]

#: How far aggdraw's brush grows a filled shape outward, in pixels: its fill goes
#: through AGG's ``conv_contour`` with width 0.5, an offset of 0.25 (measured: a 20 × 20
#: square covers 419.9 pixels).
FILL_GROWTH = 0.25
#: Largest distance, in pixels, between a disc's polygon and its circle.
DISC_TOLERANCE = 0.01
_TINY = 1e-12


def _segments(pts: Array, kind: str, closed: bool) -> list[Array]:
    """The segments of one subpath: ``(4, 2)`` cubics or ``(2, 2)`` lines, closing one included."""
    if kind == "cubic":
        segs = [pts[i : i + 4] for i in range(0, pts.shape[0] - 3, 3)]
        if closed and np.any(pts[-1] != pts[0]):
            segs.append(np.array([pts[-1], pts[0]]))
        return segs
    segs = [pts[i : i + 2] for i in range(pts.shape[0] - 1)]
    if closed and pts.shape[0] > 1 and np.any(pts[-1] != pts[0]):
        segs.append(np.array([pts[-1], pts[0]]))
    return segs


def _unit(v: Array) -> Array | None:
    n = float(np.hypot(v[0], v[1]))
    return None if n <= _TINY else v / n


def _tangent(seg: Array, end: bool) -> Array | None:
    """Unit tangent at the start (or end) of a segment; ``None`` for a point."""
    if end:
        candidates = [seg[-1] - seg[j] for j in range(seg.shape[0] - 2, -1, -1)]
    else:
        candidates = [seg[j] - seg[0] for j in range(1, seg.shape[0])]
    for c in candidates:
        u = _unit(c)
        if u is not None:
            return u
    return None


def _subpath(seg_list: list[Array], closed: bool) -> Subpath:
    start = seg_list[0][0]
    commands: list[tuple[Point, ...]] = []
    for seg in seg_list:
        commands.append(tuple((float(x), float(y)) for x, y in seg[1:].tolist()))
    return (float(start[0]), float(start[1])), commands, closed


def _disc(c: Array, r: float) -> Subpath:
    """A disc of radius ``r`` (after aggdraw's growth), counter-clockwise in x-y.

    A polygon, not cubic arcs: AGG flattens small arcs coarsely (a disc of radius 5
    loses 9 % of its area). Its sides are within :data:`DISC_TOLERANCE` of the circle
    and its area is the disc's (vertices a little outside the radius).
    """
    n = int(min(512, max(16, math.ceil(math.pi * math.sqrt(max(r, 1e-9) / (2 * DISC_TOLERANCE))))))
    reach = r * math.sqrt(2 * math.pi / (n * math.sin(2 * math.pi / n)))  # polygon area = pi r^2
    angles = 2 * math.pi * np.arange(n) / n
    xs = (float(c[0]) + reach * np.cos(angles)).tolist()
    ys = (float(c[1]) + reach * np.sin(angles)).tolist()
    return (xs[0], ys[0]), [((x, y),) for x, y in zip(xs[1:], ys[1:], strict=True)], True


def _bevel(at: Array, n_in: Array, n_out: Array) -> Subpath | None:
    """The bevel wedge at joint ``at``, counter-clockwise, its outer edge moved in by :data:`FILL_GROWTH`.

    ``n_in`` and ``n_out`` reach from the joint to the outer ends of the two segments'
    butt ends. The wedge is the triangle on those two ends and a point inside both
    strokes (``at - (n_in + n_out) / 2``), so its inner edges lie inside the strokes and
    leave no seam; only the bevel edge is an edge of the drawing.
    """
    m = _unit(n_in + n_out)
    if m is None:
        return None
    a, b, c = at + n_in - FILL_GROWTH * m, at + n_out - FILL_GROWTH * m, at - 0.5 * (n_in + n_out)
    area = 0.5 * float((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
    if abs(area) <= _TINY:
        return None
    if area < 0:
        b, c = c, b
    return (float(a[0]), float(a[1])), [((float(b[0]), float(b[1])),), ((float(c[0]), float(c[1])),)], True


def outline(
    points: Array, kind: str, closed: bool, moves: tuple[int, ...], style: PathStyle
) -> tuple[list[Subpath], list[Subpath]]:
    """A path's stroke with ``style.cap`` and ``style.join``, in what AGG draws.

    Parameters
    ----------
    points : ndarray, shape (m, 2)
        As in :class:`~.frame.FramePath`.
    kind : {"cubic", "line"}
    closed : bool
        Closes the last subpath.
    moves : tuple of int
        Subpath starts after the first.
    style : PathStyle

    Returns
    -------
    strokes : list of Subpath
        To stroke with a butt-capped, miter-joined pen of the style's width.
    extras : list of Subpath
        Discs and triangles to fill with the stroke's colour (counter-clockwise, so
        that one nonzero fill is their union).
    """
    half = 0.5 * style.width
    radius = half - FILL_GROWTH
    strokes: list[Subpath] = []
    extras: list[Subpath] = []
    runs = clip.split(points, moves)
    for i, pts in enumerate(runs):
        shut = closed and i == len(runs) - 1
        segs = [s for s in _segments(pts, kind, shut) if _tangent(s, False) is not None]
        if not segs:  # a single point: SVG draws a dot for round caps, a square for square ones
            if not shut and style.cap == "round" and radius > 0:
                extras.append(_disc(pts[0], radius))
            elif not shut and style.cap == "square":
                x, y = float(pts[0, 0]), float(pts[0, 1])
                strokes.append(((x - half, y), [((x + half, y),)], False))
            continue
        lead: Array | None = None
        tail: Array | None = None
        if not shut and style.cap == "square":
            t0, t1 = _tangent(segs[0], False), _tangent(segs[-1], True)
            assert t0 is not None and t1 is not None
            lead = np.array([segs[0][0] - half * t0, segs[0][0]])
            tail = np.array([segs[-1][-1], segs[-1][-1] + half * t1])
        if style.join == "miter":
            piece = [*([lead] if lead is not None else []), *segs, *([tail] if tail is not None else [])]
            strokes.append(_subpath(piece, shut))
        else:
            for j, seg in enumerate(segs):
                piece = [seg]
                if j == 0 and lead is not None:
                    piece.insert(0, lead)
                if j == len(segs) - 1 and tail is not None:
                    piece.append(tail)
                strokes.append(_subpath(piece, False))
            joints = list(range(1, len(segs))) + ([0] if shut else [])
            for j in joints:
                before, after = segs[j - 1], segs[j]
                at = after[0]
                if style.join == "round":
                    if radius > 0:
                        extras.append(_disc(at, radius))
                    continue
                t_in, t_out = _tangent(before, True), _tangent(after, False)
                assert t_in is not None and t_out is not None
                turn = float(t_in[0] * t_out[1] - t_in[1] * t_out[0])
                if abs(turn) <= 1e-12:
                    continue
                side = -1.0 if turn > 0 else 1.0  # the outer side of the turn
                n_in = side * half * np.array([-t_in[1], t_in[0]])
                n_out = side * half * np.array([-t_out[1], t_out[0]])
                tri = _bevel(at, n_in, n_out)
                if tri is not None:
                    extras.append(tri)
        if not shut and style.cap == "round" and radius > 0:
            extras.append(_disc(segs[0][0], radius))
            extras.append(_disc(segs[-1][-1], radius))
    return strokes, extras
