"""Scene constraints → primitive parts (thesis §4, THEORY.md §3).

Composite kinds expand into the primitives they are made of:

============== ==========================================================
attach         point + tangent (eq. 4.5, Mickey's nose)
fillet         joiner start: point + tangent on ``a``; joiner end: point +
               tangent on ``b``; optional angle between ``a`` and ``b``
t-junction     point (``b``, the branch, on ``a``, the stem); optional angle
intersection   point; optional crossing angle
two-point-loop curve start on ``on`` at ``at[0]``, curve end at ``at[1]``;
               optional angles at both ends
join           joiner start on ``a``, joiner end on ``b``; optional angles
============== ==========================================================

Each part's ``a`` side is the side ``inbetween snap`` moves.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from math import radians, sqrt
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..geom.basis import CurveBasis
from ..scene.model import CurveRef, Scene, SegmentParam
from ..scene.rules import curve_basis, resolve_param

Array = NDArray[np.float64]

#: Relative tolerance of derivative (tangent) equalities: far below what the eye
#: sees, far above the ~1e-15 round-off of the guaranteed case.
DERIVATIVE_TOLERANCE = 1e-6
#: Tolerance of angles, in radians.
ANGLE_TOLERANCE = 1e-6
#: Relative tolerance of areas: keys drawn at 3 decimals of a pixel on a 100 px
#: shape already differ by ~2e-5.
AREA_TOLERANCE = 1e-4
#: Default point tolerance as a fraction of the canvas diagonal.
POINT_TOLERANCE_FRACTION = 1e-6

UNITS = {
    "point": "scene units",
    "derivative": "relative",
    "angle": "radians",
    "distance": "scene units",
    "area": "relative",
    "inside": "scene units",
    "outside": "scene units",
}


def _param_text(at: object) -> str:
    if isinstance(at, SegmentParam):
        return f"segment {at.segment} u={at.u:g}"
    if isinstance(at, (int, float)):
        return f"{float(at):g}"
    return str(at)


@dataclass(frozen=True)
class Where:
    """A point on a curve, fixed or moving in time.

    Attributes
    ----------
    curve : str
    text : str
        As a user would say it: ``nose at start``.
    seg, local : int, float
        Fixed parameter (ignored when ``moving``).
    moving : tuple of (time, u) pairs, optional
        Global parameter ``u`` at key times; linear in time between them, held
        outside (thesis App. B, eq. B.1).
    """

    curve: str
    text: str
    seg: int = 0
    local: float = 0.0
    moving: tuple[tuple[float, float], ...] | None = None

    def params(self, basis: CurveBasis, t: Array) -> tuple[NDArray[np.int64], Array]:
        """``(segment, local)`` at each time ``t``; shape (m,) each."""
        t = np.asarray(t, dtype=np.float64)
        if self.moving is None:
            return np.full(t.shape[0], self.seg, dtype=np.int64), np.full(t.shape[0], self.local)
        times = np.array([p[0] for p in self.moving])
        us = np.array([p[1] for p in self.moving])
        return basis.locate(np.interp(t, times, us))

    def rows(self, basis: CurveBasis, t: Array, order: int = 0) -> Array:
        """Basis rows at each time; shape (m, n)."""
        seg, local = self.params(basis, t)
        return basis.matrix(seg, local, order)


def _primed(w: Where) -> str:
    """``nose' at start``: the derivative of a curve at a point, for labels."""
    return w.text.replace(" at ", "' at ", 1)


@dataclass(frozen=True)
class Part:
    """A primitive constraint.

    ``point``/``derivative``: ``a^(k) = σ M b^(k) + τ`` (``k = order``; ``σ`` inferred
    from the first key when ``None``; ``M`` identity and ``τ`` zero unless a transform
    is given). ``angle``: angle between ``a'`` and ``b'`` is ``degrees``. ``distance``:
    ``|a - b| = value``. ``area``: ``curve`` encloses ``value``. ``inside``/
    ``outside``: ``curve`` lies inside/outside ``of``.
    """

    kind: str
    label: str
    tolerance: float
    a: Where | None = None
    b: Where | None = None
    order: int = 0
    scale: float | None = None
    matrix: tuple[tuple[float, ...], ...] | None = None
    offset: tuple[float, ...] | None = None
    degrees: float | None = None
    value: float | None = None
    curve: str | None = None
    of: str | None = None

    @property
    def unit(self) -> str:
        """Unit of the residual and tolerance."""
        return UNITS[self.kind]

    @property
    def curves(self) -> tuple[str, ...]:
        """Curves involved, without repeats."""
        names = [w.curve for w in (self.a, self.b) if w is not None]
        names += [n for n in (self.curve, self.of) if n is not None]
        return tuple(dict.fromkeys(names))

    @property
    def moving(self) -> bool:
        """Whether a parameter changes between keys."""
        return any(w is not None and w.moving is not None for w in (self.a, self.b))


@dataclass(frozen=True)
class ConstraintSpec:
    """A constraint of the scene and its primitive parts."""

    index: int
    name: str
    kind: str
    parts: tuple[Part, ...] = field(default=())


def point_tolerance(scene: Scene) -> float:
    """Scene-level point tolerance: ``tolerance:`` or 1e-6 × the canvas diagonal."""
    if scene.tolerance is not None:
        return float(scene.tolerance)
    return POINT_TOLERANCE_FRACTION * sqrt(scene.canvas.width**2 + scene.canvas.height**2)


class _Builder:
    def __init__(self, scene: Scene) -> None:
        self.scene = scene
        self.point_tol = point_tolerance(scene)
        self.bases = {name: curve_basis(c) for name, c in scene.curves.items()}

    def where(self, ref: CurveRef) -> Where:
        basis = self.bases[ref.curve]
        if isinstance(ref.at, dict):
            moving = []
            for time, at in sorted(ref.at.items()):
                seg, local = resolve_param(at, basis.segments)
                moving.append((float(time), seg + local))
            if len({u for _, u in moving}) == 1:  # the same parameter at every time: fixed
                seg, local = basis.locate(np.array([moving[0][1]]))
                return Where(ref.curve, f"{ref.curve} at {moving[0][1]:g}", int(seg[0]), float(local[0]))
            shown = ", ".join(f"{u:g} at t={t:g}" for t, u in moving)
            return Where(ref.curve, f"{ref.curve} at ({shown})", moving=tuple(moving))
        seg, local = resolve_param(ref.at, basis.segments)
        return Where(ref.curve, f"{ref.curve} at {_param_text(ref.at)}", seg, local)

    def end(self, curve: str, which: str) -> Where:
        segs = self.bases[curve].segments
        seg, local = (0, 0.0) if which == "start" else (segs - 1, 1.0)
        return Where(curve, f"{curve} at {which}", seg, local)

    def on(self, curve: str, at: object) -> Where:
        seg, local = resolve_param(at, self.bases[curve].segments)
        return Where(curve, f"{curve} at {_param_text(at)}", seg, local)

    def tol(self, kind: str, override: float | None, primary: str) -> float:
        if override is not None and UNITS[kind] == UNITS[primary]:
            return float(override)
        return {
            "point": self.point_tol,
            "distance": self.point_tol,
            "inside": self.point_tol,
            "outside": self.point_tol,
            "derivative": DERIVATIVE_TOLERANCE,
            "angle": ANGLE_TOLERANCE,
            "area": AREA_TOLERANCE,
        }[kind]

    def point(
        self, a: Where, b: Where, override: float | None, primary: str = "point", transform: Any = None
    ) -> Part:
        matrix = offset = None
        scale = 1.0
        if transform is not None:
            dim = len(self.scene.curves[a.curve].keys[0].cvs[0])
            matrix, offset = _transform(transform, dim)
        label = f"point: {a.text} = {b.text}" + (" (transformed)" if transform is not None else "")
        return Part("point", label, self.tol("point", override, primary), a, b, 0, scale, matrix, offset)

    def derivative(
        self, a: Where, b: Where, order: int, scale: float | None, override: float | None, primary: str
    ) -> Part:
        what = "tangent" if order == 1 else f"derivative {order}"
        sigma = "σ" if scale is None else f"{scale:g}"
        label = f"{what}: {_primed(a)} = {sigma} · {_primed(b)}"
        return Part("derivative", label, self.tol("derivative", override, primary), a, b, order, scale)

    def angle(self, a: Where, b: Where, degrees: float, override: float | None, primary: str) -> Part:
        label = f"angle: between {_primed(a)} and {_primed(b)} = {degrees:g}°"
        return Part("angle", label, self.tol("angle", override, primary), a, b, 1, degrees=degrees)

    def expand(self, index: int, c: Any) -> ConstraintSpec:
        kind = c.kind
        name = c.name or f"{kind}-{index}"
        tol = c.tolerance
        parts: list[Part] = []
        if kind == "point":
            parts.append(self.point(self.where(c.a), self.where(c.b), tol, "point", c.transform))
        elif kind in ("tangent", "derivative"):
            order = getattr(c, "order", 1)
            parts.append(self.derivative(self.where(c.a), self.where(c.b), order, c.scale, tol, "derivative"))
        elif kind == "attach":
            a, b = self.where(c.a), self.where(c.b)
            parts += [self.point(a, b, tol), self.derivative(a, b, 1, c.scale, tol, "point")]
        elif kind == "angle":
            parts.append(self.angle(self.where(c.a), self.where(c.b), c.degrees, tol, "angle"))
        elif kind == "distance":
            a, b = self.where(c.a), self.where(c.b)
            shown = "δ" if c.value is None else f"{c.value:g}"
            parts.append(
                Part(
                    "distance",
                    f"distance: |{a.text} - {b.text}| = {shown}",
                    self.tol("distance", tol, "distance"),
                    a,
                    b,
                    value=c.value,
                )
            )
        elif kind == "area":
            shown = "A₀" if c.value is None else f"{c.value:g}"
            parts.append(
                Part(
                    "area",
                    f"area: {c.curve} encloses {shown}",
                    self.tol("area", tol, "area"),
                    value=c.value,
                    curve=c.curve,
                )
            )
        elif kind in ("inside", "outside"):
            parts.append(
                Part(
                    kind,
                    f"{kind}: {c.curve} {kind} {c.of}",
                    self.tol(kind, tol, kind),
                    curve=c.curve,
                    of=c.of,
                )
            )
        elif kind == "fillet":
            a, b = self.where(c.a), self.where(c.b)
            start, end = self.end(c.joiner, "start"), self.end(c.joiner, "end")
            parts += [
                self.point(start, a, tol),
                self.derivative(start, a, 1, None, tol, "point"),
                self.point(end, b, tol),
                self.derivative(end, b, 1, None, tol, "point"),
            ]
            if c.degrees is not None:
                parts.append(self.angle(a, b, c.degrees, tol, "point"))
        elif kind in ("t-junction", "intersection"):
            a, b = self.where(c.a), self.where(c.b)
            if kind == "t-junction":  # the branch (b) is the side that moves onto the stem
                a, b = b, a
            parts.append(self.point(a, b, tol))
            if c.degrees is not None:
                parts.append(self.angle(a, b, c.degrees, tol, "point"))
        elif kind == "two-point-loop":
            start, end = self.end(c.curve, "start"), self.end(c.curve, "end")
            p0, p1 = self.on(c.on, c.at[0]), self.on(c.on, c.at[1])
            parts += [self.point(start, p0, tol), self.point(end, p1, tol)]
            if c.degrees is not None:
                parts += [
                    self.angle(start, p0, c.degrees, tol, "point"),
                    self.angle(end, p1, c.degrees, tol, "point"),
                ]
        elif kind == "join":
            a, b = self.where(c.a), self.where(c.b)
            start, end = self.end(c.joiner, "start"), self.end(c.joiner, "end")
            parts += [self.point(start, a, tol), self.point(end, b, tol)]
            if c.degrees is not None:
                parts += [
                    self.angle(start, a, c.degrees, tol, "point"),
                    self.angle(end, b, c.degrees, tol, "point"),
                ]
        else:  # pragma: no cover - the model admits no other kind
            raise ValueError(kind)
        return ConstraintSpec(index, name, kind, tuple(parts))


def _transform(transform: Any, dim: int) -> tuple[tuple[tuple[float, ...], ...], tuple[float, ...]]:
    """``(M, τ)`` of a :class:`~inbetween_cli.scene.model.Transform` for ``dim``-D CVs."""
    matrix = getattr(transform, "matrix", None)
    if matrix is not None:
        m = np.array(matrix, dtype=np.float64)
        lin, off = m[:dim, :dim], m[:dim, dim]
    else:
        angle = radians(float(transform.rotate))
        c, s = np.cos(angle), np.sin(angle)
        lin = np.eye(dim) * float(transform.scale)
        lin[:2, :2] = float(transform.scale) * np.array([[c, -s], [s, c]])
        translate = transform.translate or [0.0] * dim
        off = np.array(translate, dtype=np.float64)
    return tuple(tuple(float(v) for v in row) for row in lin), tuple(float(v) for v in off)


def expand(scene: Scene) -> tuple[ConstraintSpec, ...]:
    """Every constraint of a validated scene, expanded into parts."""
    builder = _Builder(scene)
    return tuple(builder.expand(i, c) for i, c in enumerate(scene.constraints))
