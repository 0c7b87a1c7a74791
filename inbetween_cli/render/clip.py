"""Geometry far outside the canvas, made safe for the PNG rasteriser.

AGG works in 24.8 fixed point: coordinates beyond about ±8.4 million pixels wrap around
and draw garbage, and it flattens a cubic along its whole length, however little of
it is visible, so a curve a hundred million pixels long takes seconds and gigabytes
(or aborts). Paths that reach outside the *safe box* (the canvas grown by
:data:`REACH` times its larger side on every side) are therefore clipped before AGG
sees them:

* a cubic piece that leaves the safe box is halved (de Casteljau) until each piece
  either lies inside the safe box (drawn as a cubic) or misses the canvas grown by
  the stroke's reach (replaced by its chord, which lies in the piece's convex hull,
  so nothing on the canvas changes);
* the fill is the closed outline clipped to the safe box (Sutherland–Hodgman: the
  winding number of every point inside the box is kept, for any outline, even a
  self-intersecting one);
* the stroke is the outline's segments clipped to the safe box (Liang–Barsky),
  split into subpaths where a segment leaves it.

A path with several subpaths (a curve with gaps) is clipped subpath by subpath.
Whatever changes lies outside the canvas. Paths inside the safe box, which is every
path of an ordinary scene, are drawn exactly as given.
"""

from __future__ import annotations

from typing import Union

import numpy as np
from numpy.typing import NDArray

Point = tuple[float, float]
Box = tuple[float, float, float, float]  # x0, y0, x1, y1
Line = tuple[Point, Point]
Cubic = tuple[Point, Point, Point, Point]
Edge = Union[Line, Cubic]
#: One subpath: its start point, then per edge its control points (if any) and end
#: point, and whether it closes.
Subpath = tuple[Point, list[tuple[Point, ...]], bool]

#: The safe box is the canvas grown by this many times its larger side.
REACH = 2.0
#: Halvings of one cubic at most (a piece is then about 1e-12 of the original).
MAX_DEPTH = 40


def safe_box(width: int, height: int) -> Box:
    """The canvas grown by :data:`REACH` times its larger side."""
    pad = REACH * max(width, height)
    return (-pad, -pad, width + pad, height + pad)


def within(points: NDArray[np.float64], box: Box) -> bool:
    """Whether every point lies inside ``box``."""
    if points.size == 0:
        return True
    xs, ys = points[:, 0], points[:, 1]  # 1-D reductions: ten times faster than axis=0 here
    return bool(xs.min() >= box[0] and ys.min() >= box[1] and xs.max() <= box[2] and ys.max() <= box[3])


def _bbox(points: tuple[Point, ...]) -> Box:
    xs, ys = [p[0] for p in points], [p[1] for p in points]
    return (min(xs), min(ys), max(xs), max(ys))


def _inside(inner: Box, outer: Box) -> bool:
    return inner[0] >= outer[0] and inner[1] >= outer[1] and inner[2] <= outer[2] and inner[3] <= outer[3]


def _meets(a: Box, b: Box) -> bool:
    return a[0] <= b[2] and b[0] <= a[2] and a[1] <= b[3] and b[1] <= a[3]


def _mid(a: Point, b: Point) -> Point:
    return (a[0] * 0.5 + b[0] * 0.5, a[1] * 0.5 + b[1] * 0.5)


def _halves(c: Cubic) -> tuple[Cubic, Cubic]:
    p0, p1, p2, p3 = c
    a, b, d = _mid(p0, p1), _mid(p1, p2), _mid(p2, p3)
    e, f = _mid(a, b), _mid(b, d)
    g = _mid(e, f)
    return (p0, a, e, g), (g, f, d, p3)


def split(points: NDArray[np.float64], moves: tuple[int, ...]) -> list[NDArray[np.float64]]:
    """The points of each subpath of a path whose later subpaths start at ``moves``."""
    if not moves:
        return [points]
    return np.split(points, list(moves))


def edges(points: NDArray[np.float64], kind: str, closed: bool) -> list[Edge]:
    """The outline of a path as lines and cubics; closed outlines end where they start."""
    pts = [(float(x), float(y)) for x, y in points.tolist()]
    out: list[Edge] = []
    if kind == "cubic":
        for i in range(0, len(pts) - 3, 3):
            out.append((pts[i], pts[i + 1], pts[i + 2], pts[i + 3]))
    else:
        out += list(zip(pts[:-1], pts[1:], strict=True))
    if closed and pts and pts[-1] != pts[0]:
        out.append((pts[-1], pts[0]))
    return out


def tame(outline: list[Edge], safe: Box, view: Box) -> list[Edge]:
    """Cubics that leave ``safe`` split into pieces inside it, or chords where off ``view``."""
    out: list[Edge] = []
    for edge in outline:
        if len(edge) == 2:
            out.append(edge)
            continue
        stack: list[tuple[Cubic, int]] = [(edge, 0)]
        while stack:
            piece, depth = stack.pop()
            box = _bbox(piece)
            if _inside(box, safe):
                out.append(piece)
            elif not _meets(box, view) or depth >= MAX_DEPTH:
                out.append((piece[0], piece[3]))
            else:
                first, second = _halves(piece)
                stack.append((second, depth + 1))
                stack.append((first, depth + 1))
    return out


def _cross(a: Point, b: Point, axis: int, bound: float) -> Point:
    t = (bound - a[axis]) / (b[axis] - a[axis])
    t = min(max(t, 0.0), 1.0)
    x = a[0] + t * (b[0] - a[0]) if axis == 1 else bound
    y = a[1] + t * (b[1] - a[1]) if axis == 0 else bound
    return (x, y)


def fill_outline(outline: list[Edge], safe: Box) -> Subpath | None:
    """The closed outline clipped to ``safe`` (Sutherland–Hodgman), or ``None`` if empty.

    Cubics must lie inside ``safe`` (see :func:`tame`); they are kept whole.
    """
    if not outline:
        return None
    if outline[-1][-1] != outline[0][0]:
        outline = [*outline, (outline[-1][-1], outline[0][0])]
    # vertices with the control points of the edge that arrives at them
    verts: list[tuple[Point, tuple[Point, ...]]] = [(e[-1], tuple(e[1:-1])) for e in outline]
    for axis, bound, keep_low in (
        (0, safe[0], False),
        (0, safe[2], True),
        (1, safe[1], False),
        (1, safe[3], True),
    ):

        def inside(p: Point, axis: int = axis, bound: float = bound, keep_low: bool = keep_low) -> bool:
            return p[axis] <= bound if keep_low else p[axis] >= bound

        out: list[tuple[Point, tuple[Point, ...]]] = []
        for i, (cur, ctrl) in enumerate(verts):
            prev = verts[i - 1][0]
            if inside(cur):
                if not inside(prev):
                    out.append((_cross(prev, cur, axis, bound), ()))
                    ctrl = ()  # the edge in was a line (cubics are inside)
                out.append((cur, ctrl))
            elif inside(prev):
                out.append((_cross(prev, cur, axis, bound), ()))
        verts = out
        if not verts:
            return None
    start = verts[-1][0]
    return (start, [(*ctrl, p) for p, ctrl in verts], True)


def _clip_line(a: Point, b: Point, box: Box) -> Line | None:
    """Liang–Barsky: the part of segment ``a b`` inside ``box``."""
    t0, t1 = 0.0, 1.0
    dx, dy = b[0] - a[0], b[1] - a[1]
    for p, q in ((-dx, a[0] - box[0]), (dx, box[2] - a[0]), (-dy, a[1] - box[1]), (dy, box[3] - a[1])):
        if p == 0:
            if q < 0:
                return None
            continue
        r = q / p
        if p < 0:
            t0 = max(t0, r)
        else:
            t1 = min(t1, r)
        if t0 > t1:
            return None
    start = a if t0 == 0.0 else (a[0] + t0 * dx, a[1] + t0 * dy)
    end = b if t1 == 1.0 else (a[0] + t1 * dx, a[1] + t1 * dy)
    return (start, end)


def stroke_outline(outline: list[Edge], safe: Box, closed: bool) -> list[Subpath]:
    """The outline's segments clipped to ``safe``, as subpaths (cubics are kept whole)."""
    subpaths: list[tuple[Point, list[tuple[Point, ...]]]] = []
    pen: Point | None = None
    for edge in outline:
        if len(edge) == 4:
            part: tuple[Point, ...] | None = edge
        else:
            part = _clip_line(edge[0], edge[1], safe)
        if part is None:
            pen = None
            continue
        if pen != part[0]:
            subpaths.append((part[0], []))
        subpaths[-1][1].append(tuple(part[1:]))
        pen = part[-1]
    if not subpaths:
        return []
    start = outline[0][0]
    if closed and len(subpaths) == 1 and subpaths[0][0] == start and pen == start:
        return [(start, subpaths[0][1], True)]
    if closed and len(subpaths) > 1 and subpaths[0][0] == start and pen == start:
        last = subpaths.pop()
        subpaths[0] = (last[0], last[1] + subpaths[0][1])  # join across the start point
    return [(s, cmds, False) for s, cmds in subpaths]
