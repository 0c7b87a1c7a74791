"""SVG path data and basic shapes → cubic Bézier CVs, held to the SVG specification.

svgelements' lexical parser reads the path grammar (numbers, flags, implicit commands);
the builder here gives the commands their meaning by SVG 1.1 §8.3 and F.6 itself, because
svgelements' own ``Path`` reflects a quadratic's control point for an ``S`` after a ``T``
(and a cubic's for a ``T`` after a ``C``), where the specification reflects nothing, and
turns arcs into curves after the transform is applied to the arc, which goes wrong under a
skew. Here lines and quadratics become cubics by exact degree elevation, every cubic is
mapped by the element's transform exactly (Béziers are affine invariant), and arcs are
approximated in the unit-circle frame, with the piece count chosen from the transform so the
error in canvas units is at most ``tol`` (see :func:`arc_cubics`).

All functions are pure: arrays in, arrays out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple, cast

import numpy as np
from numpy.typing import NDArray
from svgelements import SVGLexicalParser

#: Largest distance (canvas px) between an elliptical arc and its cubic approximation.
ARC_TOLERANCE = 0.01

Array = NDArray[np.float64]


class _Pt(NamedTuple):
    x: float
    y: float


@dataclass(frozen=True)
class Arc:
    """An SVG elliptical arc segment (endpoint parametrisation, F.6.3), end in local units."""

    rx: float
    ry: float
    phi: float  # degrees
    large: bool
    sweep: bool
    end: Array


@dataclass
class Subpath:
    """A subpath in the element's user space: start point, segments, closed flag.

    A segment is an ``(3, 2)`` array ``[c1, c2, end]`` (a cubic from the current point)
    or an :class:`Arc`.
    """

    start: Array
    segments: list[Array | Arc] = field(default_factory=list)
    closed: bool = False

    def end(self) -> Array:
        """The current point at the end of the subpath."""
        if not self.segments:
            return self.start
        last = self.segments[-1]
        return last.end if isinstance(last, Arc) else last[2]


def line_cubic(p0: Array, p1: Array) -> Array:
    """Exact degree elevation of a line: ``[c1, c2, end]`` of the same straight segment."""
    return np.array([p0 + (p1 - p0) / 3.0, p0 + 2.0 * (p1 - p0) / 3.0, p1])


def quad_cubic(p0: Array, q: Array, p1: Array) -> Array:
    """Exact degree elevation of a quadratic ``p0, q, p1``: ``[c1, c2, end]``."""
    return np.array([p0 + 2.0 * (q - p0) / 3.0, p1 + 2.0 * (q - p1) / 3.0, p1])


class PathSyntaxError(ValueError):
    """Path data that breaks the grammar; ``subpaths`` holds what came before the error."""

    def __init__(self, message: str, subpaths: list[Subpath]) -> None:
        super().__init__(message)
        self.subpaths = subpaths


class _Builder:
    """Receiver of svgelements' :class:`SVGLexicalParser` calls, with SVG's semantics."""

    def __init__(self) -> None:
        self.subpaths: list[Subpath] = []
        self.open: Subpath | None = None
        self.cur: Array | None = None
        self.initial: Array | None = None
        self.prev: str = ""  # "C" after C/S, "Q" after Q/T, else ""
        self.ctrl: Array | None = None

    @property
    def current_point(self) -> _Pt | None:
        return None if self.cur is None else _Pt(float(self.cur[0]), float(self.cur[1]))

    def start(self) -> None:
        pass

    def end(self) -> None:
        pass

    def _pt(self, value: object) -> Array:
        if value in ("z", "Z"):  # svgelements' inline close (an SVG 2 draft form)
            assert self.initial is not None
            return self.initial.copy()
        if value is None:
            raise ValueError("a number is missing")
        pair = cast("tuple[float, float]", value)  # svgelements hands a point as a pair
        return np.array([float(pair[0]), float(pair[1])])

    def _sub(self) -> Subpath:
        if self.cur is None or self.initial is None:
            raise ValueError("path data must begin with a moveto (M or m)")
        if self.open is None:  # a command after Z starts a subpath at the same initial point
            self.open = Subpath(self.initial.copy())
            self.subpaths.append(self.open)
        return self.open

    def _add(self, seg: Array | Arc, kind: str = "", ctrl: Array | None = None) -> None:
        self._sub().segments.append(seg)
        self.cur = (seg.end if isinstance(seg, Arc) else seg[2]).copy()
        self.prev, self.ctrl = kind, ctrl

    def move(self, coord: object, relative: bool = False) -> None:
        p = self._pt(coord)
        self.open = Subpath(p.copy())
        self.subpaths.append(self.open)
        self.cur, self.initial, self.prev = p, p.copy(), ""

    def line(self, coord: object, relative: bool = False) -> None:
        self._sub()
        assert self.cur is not None
        self._add(line_cubic(self.cur, self._pt(coord)))

    def horizontal(self, value: float | None, relative: bool = False) -> None:
        self._sub()
        assert self.cur is not None
        if value is None:
            raise ValueError("H needs a number")
        x = self.cur[0] + value if relative else float(value)
        self._add(line_cubic(self.cur, np.array([x, self.cur[1]])))

    def vertical(self, value: float | None, relative: bool = False) -> None:
        self._sub()
        assert self.cur is not None
        if value is None:
            raise ValueError("V needs a number")
        y = self.cur[1] + value if relative else float(value)
        self._add(line_cubic(self.cur, np.array([self.cur[0], y])))

    def cubic(self, c1: object, c2: object, end: object, relative: bool = False) -> None:
        self._sub()
        p1, p2, p3 = self._pt(c1), self._pt(c2), self._pt(end)
        self._add(np.array([p1, p2, p3]), "C", p2)

    def smooth_cubic(self, c2: object, end: object, relative: bool = False) -> None:
        self._sub()
        assert self.cur is not None
        # F.6.1/§8.3.6: the reflection of the previous C/S second control point, else the current point
        p1 = 2.0 * self.cur - self.ctrl if self.prev == "C" and self.ctrl is not None else self.cur.copy()
        p2, p3 = self._pt(c2), self._pt(end)
        self._add(np.array([p1, p2, p3]), "C", p2)

    def quad(self, q: object, end: object, relative: bool = False) -> None:
        self._sub()
        assert self.cur is not None
        qq, p1 = self._pt(q), self._pt(end)
        self._add(quad_cubic(self.cur, qq, p1), "Q", qq)

    def smooth_quad(self, end: object, relative: bool = False) -> None:
        self._sub()
        assert self.cur is not None
        # §8.3.7: the reflection of the previous Q/T control point, else the current point
        qq = 2.0 * self.cur - self.ctrl if self.prev == "Q" and self.ctrl is not None else self.cur.copy()
        p1 = self._pt(end)
        self._add(quad_cubic(self.cur, qq, p1), "Q", qq)

    def arc(
        self,
        rx: float | None,
        ry: float | None,
        rotation: float | None,
        large: bool | None,
        sweep: bool | None,
        end: object,
        relative: bool = False,
    ) -> None:
        self._sub()
        if rx is None or ry is None or rotation is None or large is None or sweep is None:
            raise ValueError("A needs rx ry rotation large-arc-flag sweep-flag x y")
        self._add(
            Arc(abs(float(rx)), abs(float(ry)), float(rotation), bool(large), bool(sweep), self._pt(end))
        )

    def closed(self, relative: bool = False) -> None:
        if self.open is None and self.cur is None:
            raise ValueError("path data must begin with a moveto (M or m)")
        sub = self._sub()
        sub.closed = True
        self.open = None
        self.cur = None if self.initial is None else self.initial.copy()
        self.prev = ""


def parse_path(d: str) -> list[Subpath]:
    """Subpaths of SVG path data ``d``, in user space.

    Raises
    ------
    PathSyntaxError
        The data breaks the path grammar; like an SVG renderer, what came before the
        error is kept (in the exception's ``subpaths``).
    """
    builder = _Builder()
    lexer = SVGLexicalParser()
    try:
        lexer.parse(builder, d)
    except (ValueError, TypeError, AssertionError) as err:
        raise PathSyntaxError(
            f"bad path data near character {lexer.pos}: {err or 'syntax error'}", builder.subpaths
        ) from None
    rest = d[lexer.pos :].strip(" \t\r\n\f,")
    if rest:
        raise PathSyntaxError(f"bad path data at character {lexer.pos}: {rest[:20]!r}", builder.subpaths)
    return builder.subpaths


# ---------------------------------------------------------------- arcs


def unit_arc_error(delta: float) -> float:
    """Largest radial error of the standard cubic for a unit-circle arc of angle ``delta``.

    The cubic with handles ``4/3 tan(delta/4)`` lies outside the circle by at most
    ``(2/27) sin^6(delta/4) / cos^2(delta/4)`` (2.7e-4 for a quarter circle), touching it
    at both ends and in the middle.
    """
    q = abs(delta) / 4.0
    return (2.0 / 27.0) * math.sin(q) ** 6 / math.cos(q) ** 2


def arc_center(p0: Array, arc: Arc) -> tuple[Array, float, float, float, float] | None:
    """Centre parametrisation of an arc from ``p0`` (SVG 1.1 F.6.5 and F.6.6).

    Returns ``(centre, rx, ry, theta1, dtheta)`` with radii scaled up when too small
    (F.6.6), or ``None`` when the arc is a straight line (a zero radius) or nothing
    (both ends equal).
    """
    p1 = arc.end
    if np.array_equal(p0, p1):
        return None
    rx, ry = arc.rx, arc.ry
    if rx == 0.0 or ry == 0.0:
        return None
    phi = math.radians(arc.phi % 360.0)
    cos, sin = math.cos(phi), math.sin(phi)
    dx, dy = (p0[0] - p1[0]) / 2.0, (p0[1] - p1[1]) / 2.0
    x1, y1 = cos * dx + sin * dy, -sin * dx + cos * dy
    lam = (x1 / rx) ** 2 + (y1 / ry) ** 2
    if lam > 1.0:
        s = math.sqrt(lam)
        rx, ry = rx * s, ry * s
    num = rx * rx * ry * ry - rx * rx * y1 * y1 - ry * ry * x1 * x1
    den = rx * rx * y1 * y1 + ry * ry * x1 * x1
    coef = math.sqrt(max(0.0, num / den)) if den > 0 else 0.0
    if arc.large == arc.sweep:
        coef = -coef
    cx1, cy1 = coef * rx * y1 / ry, -coef * ry * x1 / rx
    centre = np.array(
        [cos * cx1 - sin * cy1 + (p0[0] + p1[0]) / 2.0, sin * cx1 + cos * cy1 + (p0[1] + p1[1]) / 2.0]
    )
    ux, uy = (x1 - cx1) / rx, (y1 - cy1) / ry
    vx, vy = (-x1 - cx1) / rx, (-y1 - cy1) / ry
    theta1 = math.atan2(uy, ux)
    dtheta = math.atan2(ux * vy - uy * vx, ux * vx + uy * vy)
    if not arc.sweep and dtheta > 0:
        dtheta -= 2.0 * math.pi
    elif arc.sweep and dtheta < 0:
        dtheta += 2.0 * math.pi
    return centre, rx, ry, theta1, dtheta


def arc_cubics(p0: Array, arc: Arc, linear: Array, tol: float = ARC_TOLERANCE) -> Array:
    """An SVG arc as cubics ``(3k, 2)`` (``[c1, c2, end]`` per piece), in user space.

    The arc is the image of a unit-circle arc under ``A = R(phi) diag(rx, ry)`` plus the
    centre; each piece of angle ``delta`` is the standard cubic (handles
    ``4/3 tan(delta/4)``) mapped by ``A``. After the element's transform (linear part
    ``linear``, 2×2), a point of a piece is at most ``sigma · unit_arc_error(delta)`` from
    the exact ellipse, ``sigma`` the largest singular value of ``linear @ A``; pieces are
    at most 90° and as many as needed for that to be ≤ ``tol`` (canvas units). The ends are
    ``p0`` and ``arc.end`` exactly.
    """
    param = arc_center(p0, arc)
    if param is None:
        if np.array_equal(p0, arc.end):
            return np.zeros((0, 2))
        return line_cubic(p0, arc.end)
    centre, rx, ry, theta1, dtheta = param
    phi = math.radians(arc.phi % 360.0)
    rot = np.array([[math.cos(phi), -math.sin(phi)], [math.sin(phi), math.cos(phi)]])
    a = rot @ np.diag([rx, ry])
    sigma = float(np.linalg.norm(np.asarray(linear, dtype=np.float64) @ a, 2))
    n = max(1, math.ceil(abs(dtheta) / (math.pi / 2) - 1e-12))
    while sigma * unit_arc_error(dtheta / n) > tol and n < 1_000_000:
        n = max(n + 1, math.ceil(n * 1.2))
    angles = theta1 + dtheta * np.arange(n + 1) / n
    k = 4.0 / 3.0 * math.tan(dtheta / n / 4.0)
    cos, sin = np.cos(angles), np.sin(angles)
    unit_p = np.stack([cos, sin], axis=1)
    unit_t = np.stack([-sin, cos], axis=1)
    c1 = unit_p[:-1] + k * unit_t[:-1]
    c2 = unit_p[1:] - k * unit_t[1:]
    pts = np.stack([c1, c2, unit_p[1:]], axis=1).reshape(-1, 2) @ a.T + centre
    pts[-1] = arc.end  # exact ends (the first piece starts at p0 by construction)
    return pts


# ---------------------------------------------------------------- to canvas


def apply(matrix: Array, points: Array) -> Array:
    """Points ``(n, 2)`` mapped by the affine ``matrix`` (2×3, SVG's ``[a c e; b d f]``)."""
    return points @ matrix[:, :2].T + matrix[:, 2]


def subpath_cvs(sub: Subpath, matrix: Array, tol: float = ARC_TOLERANCE) -> tuple[Array, bool] | None:
    """Canvas CVs of one subpath: ``(3n+1, 2)`` open or ``(3n, 2)`` closed, and closed.

    A closed subpath whose last segment does not end on its start gets the closing line
    (elevated); one that does (as the tool's own frames write it) gets none. ``None`` for a
    subpath with no segment.

    Raises
    ------
    ValueError
        A coordinate that is not finite, or beyond 1e15 before or after the transform.
    """
    rows = [sub.start[None, :]]
    cur = sub.start
    limit = 1e15
    for seg in sub.segments:
        values = [seg.rx, seg.ry, *seg.end] if isinstance(seg, Arc) else seg.ravel().tolist()
        if not all(math.isfinite(v) and abs(v) < limit for v in values) or not np.all(
            np.abs(sub.start) < limit
        ):
            raise ValueError("coordinates out of range")
        part = arc_cubics(cur, seg, matrix[:, :2], tol) if isinstance(seg, Arc) else seg
        if part.shape[0]:
            rows.append(part)
            cur = part[-1]
    local = np.concatenate(rows)
    if not np.all(np.isfinite(local)) or np.abs(local).max() >= limit:
        raise ValueError("coordinates out of range")
    if local.shape[0] == 1:
        return None
    if sub.closed:
        size = max(1.0, float(np.abs(local).max()))
        if np.abs(local[-1] - local[0]).max() > 1e-12 * size:
            local = np.concatenate([local, line_cubic(local[-1], local[0])])
        local = local[:-1]
    with np.errstate(over="ignore", invalid="ignore"):
        out = apply(matrix, local)
    if not np.all(np.isfinite(out)):
        raise ValueError("coordinates out of range")
    return out, sub.closed


# ---------------------------------------------------------------- basic shapes


def rect_path(x: float, y: float, w: float, h: float, rx: float | None, ry: float | None) -> list[Subpath]:
    """The equivalent path of ``<rect>`` (SVG 2 §10.2), rounded corners as arcs."""
    if w <= 0 or h <= 0:
        return []
    if rx is None and ry is None:
        rx = ry = 0.0
    elif rx is None:
        rx = ry
    elif ry is None:
        ry = rx
    assert rx is not None and ry is not None
    rx, ry = min(max(rx, 0.0), w / 2.0), min(max(ry, 0.0), h / 2.0)
    P = lambda px, py: np.array([px, py], dtype=np.float64)  # noqa: E731
    if rx == 0 or ry == 0:
        corners = [P(x + w, y), P(x + w, y + h), P(x, y + h), P(x, y)]
        sub = Subpath(P(x, y), closed=True)
        cur = sub.start
        for c in corners:
            sub.segments.append(line_cubic(cur, c))
            cur = c
        return [sub]
    sub = Subpath(P(x + rx, y), closed=True)
    cur = sub.start
    plan: list[tuple[str, Array]] = [
        ("L", P(x + w - rx, y)),
        ("A", P(x + w, y + ry)),
        ("L", P(x + w, y + h - ry)),
        ("A", P(x + w - rx, y + h)),
        ("L", P(x + rx, y + h)),
        ("A", P(x, y + h - ry)),
        ("L", P(x, y + ry)),
        ("A", P(x + rx, y)),
    ]
    for kind, end in plan:
        if kind == "L":
            if not np.array_equal(cur, end):  # rx = w/2 leaves no straight side
                sub.segments.append(line_cubic(cur, end))
        else:
            sub.segments.append(Arc(rx, ry, 0.0, False, True, end))
        cur = end
    return [sub]


def ellipse_path(cx: float, cy: float, rx: float, ry: float) -> list[Subpath]:
    """The equivalent path of ``<ellipse>``/``<circle>``: four quarter arcs from (cx+rx, cy)."""
    if rx <= 0 or ry <= 0:
        return []
    pts = [
        np.array(p, dtype=np.float64) for p in ((cx, cy + ry), (cx - rx, cy), (cx, cy - ry), (cx + rx, cy))
    ]
    sub = Subpath(np.array([cx + rx, cy], dtype=np.float64), closed=True)
    sub.segments.extend(Arc(rx, ry, 0.0, False, True, p) for p in pts)
    return [sub]


def poly_path(points: list[float], closed: bool) -> list[Subpath]:
    """``<polyline>`` / ``<polygon>`` (closed) / ``<line>`` from a flat coordinate list."""
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if pts.shape[0] < 2:
        return []
    sub = Subpath(pts[0].copy(), closed=closed)
    for a, b in zip(pts[:-1], pts[1:], strict=True):
        sub.segments.append(line_cubic(a, b))
    return [sub]
