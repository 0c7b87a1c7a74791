"""The review overlay: what each constraint part does at a frame, drawn over a copy of it.

:func:`plan_overlay` gathers, once per job, each primitive part with its residual at
every output frame (from the checker's results) and what it inferred from the keys
(σ, A₀); :meth:`Overlay.annotate` turns a clean :class:`~.frame.Frame` into its review
frame, adding neutral overlay elements (:class:`~.frame.FrameMarker`,
:class:`~.frame.FrameLabel`, overlay paths) that the SVG and PNG writers draw:

- ``point`` (and ``distance``): both ends, ``a`` under a tick or a cross and ``b`` as
  a ring; beyond its tolerance, the gap ``a``–``b`` as a line and its length in
  pixels (one canvas unit is one pixel) in the label;
- ``derivative`` (tangent) and ``angle``: both directions as short arrows from ``a``'s
  point (``a′`` dark, ``b′`` sky blue, ``b′`` scaled by σ so that equal means
  parallel), and the angle between them in degrees;
- ``area``, ``inside``, ``outside``, ``above``, ``below``: the curve tinted, and its value: the area as a
  percentage of A₀, the penetration depth in pixels;
- a moving parameter: a diamond at the current parameter on its curve, ``u=…``.

Within tolerance is a blue tick, beyond an orange cross (Okabe–Ito colours, which
colour-blind viewers tell apart; the shapes differ too). Parts whose glyphs fall
within :data:`MERGE` glyph sizes of each other share one glyph (a cross if any is
beyond) and one label (``nose-on-head: 19.4 px, 3.1°``); labels that would overlap
are moved apart. A legend sits in the corner where the scene's key drawings leave
the most room. Everything is a function of the scene and the frame: the same bytes
whichever frames, shard or worker draws it.

Each kind says which of these it draws (:attr:`~..constraints.kinds.base.Part.glyph`):
``ends``, ``directions``, ``tint`` or ``closest`` (contact: both closest points, and
the gap between them); a new kind picks one without a change here.

The checker's results are read through the small accessors below (``_name`` ...), so
a renamed attribute is a one-line change here.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from math import atan2, degrees
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..constraints.check import ConstraintResult, PartResult
from ..constraints.evaluate import Evaluator
from ..constraints.kinds import Part
from ..constraints.kinds.base import PairPart, mapped
from ..constraints.kinds.contact import ContactPart, closest
from ..constraints.where import Where
from ..geom import shapes
from ..timeline import Rig
from .frame import RGBA, Frame, FrameLabel, FrameMarker, FramePath, PathStyle

Array = NDArray[np.float64]

#: Within tolerance (Okabe–Ito blue) and beyond it (Okabe–Ito vermillion).
OK: RGBA = (0, 114, 178, 255)
FAIL: RGBA = (213, 94, 0, 255)
#: The ``a`` and ``b`` directions, the ``b`` end and a moving parameter.
A_DIRECTION: RGBA = (34, 34, 34, 255)
B_DIRECTION: RGBA = (86, 180, 233, 255)
B_END: RGBA = (34, 34, 34, 255)
MOVING: RGBA = (204, 121, 167, 255)
#: Alpha of a tinted curve's stroke.
TINT_ALPHA = 110
#: Glyphs closer than this many glyph sizes share one glyph and one label.
MERGE = 1.0


# --- reading the checker's results (one line each, should an attribute be renamed) -------


def _name(result: ConstraintResult) -> str:
    return result.name


def _parts(result: ConstraintResult) -> tuple[PartResult, ...]:
    return tuple(result.parts)


def _label(part: PartResult) -> str:
    return part.label


def _tolerance(part: PartResult) -> float:
    return float(part.tolerance)


def _residuals(part: PartResult) -> Array:
    """Residual at each output frame of the job; shape (F,)."""
    return np.asarray(part.frame_residuals, dtype=np.float64)


# --- the plan --------------------------------------------------------------------------


@dataclass(frozen=True)
class OverlayPart:
    """One primitive part as the overlay draws it.

    Attributes
    ----------
    constraint : str
        The scene constraint's name.
    label : str
        The part's label (``point: nose at start = head at 1.5``).
    part : Part
        The primitive part (its kind, sides, curves).
    params : object
        What it inferred from the keys (σ, A₀, ...).
    tolerance : float
    residuals : ndarray, shape (F,)
        At each output frame of the job.
    """

    constraint: str
    label: str
    part: Part[Any]
    params: Any
    tolerance: float
    residuals: Array


@dataclass(frozen=True)
class Overlay:
    """Everything :meth:`annotate` needs, for the frames of one job (picklable)."""

    parts: tuple[OverlayPart, ...]
    size: float
    legend: tuple[str, ...]
    corner: str
    frames: NDArray[np.int64] = field(default_factory=lambda: np.zeros(0, dtype=np.int64))

    def annotate(self, frame: Frame, index: int, time: float, rig: Rig) -> Frame:
        """The review frame of ``frame``, the job's frame number ``index``, drawing time ``time``."""
        return annotate(self, frame, index, time, rig)


def font_size(width: int, height: int) -> float:
    """Label size for a canvas: a fortieth of its smaller side, within 9..28 units."""
    return float(min(28, max(9, round(min(width, height) / 40))))


def plan_overlay(
    parts: list[Part[Any]] | tuple[Part[Any], ...],
    results: list[ConstraintResult],
    rig: Rig,
    frames: NDArray[np.int64],
    times: Array,
    canvas: tuple[int, int],
) -> Overlay:
    """The overlay of a job: ``parts`` (every primitive part, in the checker's order) and its results.

    Parameters
    ----------
    parts : sequence of Part
        The parts of every constraint, in order (``expand(scene)``'s).
    results : list of ConstraintResult
        The checker's results over the job's ``frames`` (same order).
    rig : Rig
    frames, times : ndarray, shape (F,)
        The job's frame numbers and drawing times.
    canvas : (int, int)
        Width and height.
    """
    measured = [(_name(r), p) for r in results for p in _parts(r)]
    if len(measured) != len(parts) or any(
        _label(p) != q.label for (_, p), q in zip(measured, parts, strict=False)
    ):
        raise ValueError("constraint results do not match the scene's parts")
    ev = Evaluator(rig, frames[:1], times[:1], samples=0) if len(parts) else None
    out = []
    for (name, result), part in zip(measured, parts, strict=True):
        assert ev is not None
        out.append(
            OverlayPart(name, _label(result), part, part.params(ev), _tolerance(result), _residuals(result))
        )
    size = font_size(*canvas)
    legend = _legend_entries(out)
    return Overlay(
        tuple(out), size, legend, _corner(rig, canvas, _legend_box(legend, size)), np.asarray(frames)
    )


# --- one frame ----------------------------------------------------------------------------


@dataclass
class _Item:
    """One thing a part says at a point: its glyph's place and its label text."""

    x: float
    y: float
    ok: bool
    constraint: str
    text: str
    title: str
    #: Whether it has a tick or cross of its own (a moving parameter has its diamond).
    glyph: bool = True


@dataclass
class _Drawn:
    """What a frame's overlay collects before layout."""

    tints: list[FramePath] = field(default_factory=list)
    lines: list[FramePath] = field(default_factory=list)
    glyphs: list[FrameMarker] = field(default_factory=list)
    items: list[_Item] = field(default_factory=list)


def _ok(residual: float, tolerance: float) -> bool:
    return bool(residual <= tolerance)  # NaN is beyond


def _side(rig: Rig, cvs: dict[str, Array], where: Where, order: int, t: float) -> Array:
    """Point (order 0) or derivative of ``where`` at time ``t``; shape (dim,)."""
    row = where.rows(rig.curves[where.curve].basis, np.array([t]), order)[0]
    return np.asarray(row @ cvs[where.curve][0], dtype=np.float64)


def _u(where: Where, t: float) -> float:
    """The global parameter of a moving point at time ``t``."""
    assert where.moving is not None
    return float(np.interp(t, [p[0] for p in where.moving], [p[1] for p in where.moving]))


def _line(name: str, a: Array, b: Array, colour: RGBA, width: float) -> FramePath:
    pts = np.array([[a[0], a[1]], [b[0], b[1]]], dtype=np.float64)
    return FramePath(name, "line", pts, False, PathStyle(colour, width, None, "round", "round"))


def _finite(*points: Array) -> bool:
    return all(bool(np.all(np.isfinite(p[:2]))) for p in points)


def _pair(
    op: OverlayPart, rig: Rig, cvs: dict[str, Array], r: float, t: float, size: float, out: _Drawn
) -> None:
    """Points, gap, directions and moving parameters of a part between ``a`` and ``b``."""
    part = op.part
    assert isinstance(part, PairPart)
    ok = _ok(r, op.tolerance)
    pa = _side(rig, cvs, part.a, 0, t)
    pb = _side(rig, cvs, part.b, 0, t)
    kind = part.kind
    if kind == "point":
        target = mapped(getattr(part, "matrix", None), pb[None, :])[0]
        offset = getattr(part, "offset", None)
        if offset is not None:
            target = target + np.array(offset)
    else:
        target = pb
    if not _finite(pa, target):
        return
    text = ""
    if part.glyph == "ends":
        if part.b.moving is None and not np.allclose(pa[:2], target[:2], atol=size / 4):
            out.glyphs.append(
                FrameMarker(
                    float(target[0]), float(target[1]), "circle", B_END, size * 0.7, 1.5, f"b: {part.b.text}"
                )
            )
        if kind == "distance":
            out.lines.append(_line("distance", pa, pb, B_END, 1.0))
            gap = float(np.linalg.norm(pa[:2] - pb[:2]))
            text = "" if ok else f"|a−b| {gap:.1f} px ({r:.1f} px off)"
        elif not ok:
            out.lines.append(_line("gap", pa, target, FAIL, 2.0))
            text = f"{r:.1f} px"
    else:  # derivative (tangent) or angle: both directions from a's point
        order = part.order
        da = _side(rig, cvs, part.a, order, t)[:2]
        db = _side(rig, cvs, part.b, order, t)[:2]
        if kind == "derivative":
            matrix = getattr(part, "matrix", None)
            db = mapped(matrix, _side(rig, cvs, part.b, order, t)[None, :])[0][:2]
            db = db * float(getattr(op.params, "sigma", 1.0))
        length = 3.0 * size
        for d, colour, who in ((da, A_DIRECTION, "a"), (db, B_DIRECTION, "b")):
            if _finite(d) and float(np.linalg.norm(d)) > 0:
                angle = atan2(float(d[1]), float(d[0]))
                title = f"{who}′ direction: {(part.a if who == 'a' else part.b).text}"
                out.glyphs.append(
                    FrameMarker(float(pa[0]), float(pa[1]), "arrow", colour, length, 2.0, title, angle)
                )
        between = float(shapes.unsigned_angle(da[None, :], db[None, :])[0])
        shown = "–" if np.isnan(between) else f"{degrees(between):.1f}°"
        text = shown if kind == "derivative" else f"{shown} (want {float(getattr(part, 'degrees', 0.0)):g}°)"
    out.items.append(
        _Item(float(pa[0]), float(pa[1]), ok, op.constraint, text, f"{op.constraint}: {op.label}")
    )
    for where, point in ((part.a, pa), (part.b, pb)):
        if where.moving is not None and _finite(point):
            out.glyphs.append(
                FrameMarker(
                    float(point[0]),
                    float(point[1]),
                    "diamond",
                    MOVING,
                    size * 0.9,
                    2.0,
                    f"moving: {where.text}",
                )
            )
            out.items.append(
                _Item(
                    float(point[0]),
                    float(point[1]),
                    True,
                    op.constraint,
                    f"u={_u(where, t):.2f}",
                    f"{op.constraint}: {op.label}",
                    False,
                )
            )


def _curve_path(frame: Frame, curve: str) -> FramePath | None:
    for path in frame.paths:
        if path.id == curve:
            return path
    return None


def _top(path: FramePath) -> Array:
    """The highest on-curve point of a path (least y)."""
    pts = path.points[::3] if path.kind == "cubic" else path.points
    return np.asarray(pts[int(np.argmin(pts[:, 1]))], dtype=np.float64)


def _whole(op: OverlayPart, frame: Frame, rig: Rig, cvs: dict[str, Array], r: float, out: _Drawn) -> None:
    """A part on whole curves (area, inside, outside, ...): the curve tinted and its value."""
    part = op.part
    curve = str(getattr(part, "curve", part.curves[0]))
    path = _curve_path(frame, curve)
    if path is None or path.points.shape[0] == 0 or not np.all(np.isfinite(path.points)):
        return
    ok = _ok(r, op.tolerance)
    colour = OK if ok else FAIL
    width = max(path.style.width + 6.0, 6.0)
    # butt caps and miter joins: round ones overlap, darkening a translucent stroke at every joint
    style = PathStyle((colour[0], colour[1], colour[2], TINT_ALPHA), width, None)
    out.tints.append(dataclasses.replace(path, id=f"tint {part.kind}", style=style))
    if part.kind == "area":
        reference = float(getattr(op.params, "value", 0.0))
        area = float(abs(shapes.signed_area(rig.curves[curve].basis, cvs[curve])[0]))
        text = f"area {100 * area / reference:.2f}% of A₀" if reference > 0 else f"area {area:.1f} px²"
    elif part.kind in ("inside", "outside", "above", "below"):
        text = f"{part.kind}: depth {r:.1f} px"
    else:
        text = f"{part.kind}: {r:.3g} {part.unit}"
    marker = part.marker  # a part on a stretch (coincide) is labelled there, else at the top
    x, y = _top(path) if marker is None else _side(rig, cvs, marker, 0, 0.0)[:2]
    out.items.append(_Item(float(x), float(y), ok, op.constraint, text, f"{op.constraint}: {op.label}"))


def _contact(op: OverlayPart, rig: Rig, cvs: dict[str, Array], r: float, size: float, out: _Drawn) -> None:
    """Contact: the two closest points marked, the gap between them, and its length (or the angle)."""
    part = op.part
    assert isinstance(part, ContactPart)
    ra, rb = rig.curves[part.a], rig.curves[part.b]
    _, u, v = closest(ra.basis, cvs[part.a][0], rb.basis, cvs[part.b][0])
    pa = ra.basis.at(np.array([u]))[0] @ cvs[part.a][0]
    pb = rb.basis.at(np.array([v]))[0] @ cvs[part.b][0]
    if not _finite(pa, pb):
        return
    ok = _ok(r, op.tolerance)
    for point, who in ((pa, part.a), (pb, part.b)):
        out.glyphs.append(
            FrameMarker(
                float(point[0]), float(point[1]), "circle", B_END, size * 0.7, 1.5, f"closest on {who}"
            )
        )
    if part.tangent:
        text = "" if ok else f"tangents {r:.1f}° apart"
    else:
        if not ok:
            out.lines.append(_line("gap", pa, pb, FAIL, 2.0))
        text = "" if ok else f"gap {r:.1f} px"
    out.items.append(
        _Item(float(pa[0]), float(pa[1]), ok, op.constraint, text, f"{op.constraint}: {op.label}")
    )


def annotate(overlay: Overlay, frame: Frame, index: int, time: float, rig: Rig) -> Frame:
    """``frame`` with the overlay of the job's frame number ``index`` (drawing time ``time``)."""
    size = overlay.size
    out = _Drawn()
    cvs = rig.cvs(np.array([time], dtype=np.float64)) if overlay.parts else {}
    for op in overlay.parts:
        r = float(op.residuals[index])
        glyph = op.part.glyph
        if glyph in ("ends", "directions"):
            _pair(op, rig, cvs, r, time, size, out)
        elif glyph == "closest":
            _contact(op, rig, cvs, r, size, out)
        else:
            _whole(op, frame, rig, cvs, r, out)
    clusters = _cluster(out.items, size)
    glyphs = []
    for c in clusters:
        judged = [i for i in c if i.glyph]
        if judged:
            ok = all(i.ok for i in judged)
            title = "; ".join(dict.fromkeys(i.title for i in judged))
            glyphs.append(
                FrameMarker(
                    judged[0].x, judged[0].y, "tick" if ok else "cross", OK if ok else FAIL, size, 2.5, title
                )
            )
    box = _legend_box(overlay.legend, size)
    legend_paths, legend_glyphs, legend_labels, taken = _legend(overlay, frame.width, frame.height, box)
    labels = _layout(clusters, size, frame.width, frame.height, [taken])
    return dataclasses.replace(
        frame,
        overlay=(*frame.overlay, *out.tints, *out.lines, *legend_paths),
        glyphs=(*frame.glyphs, *out.glyphs, *glyphs, *legend_glyphs),
        labels=(*frame.labels, *labels, *legend_labels),
    )


# --- combining and placing -------------------------------------------------------------------


def _cluster(items: list[_Item], size: float) -> list[list[_Item]]:
    """Items whose points lie within :data:`MERGE` glyph sizes of a cluster's first, together (in order)."""
    clusters: list[list[_Item]] = []
    reach = MERGE * size
    for item in items:
        for c in clusters:
            if abs(c[0].x - item.x) <= reach and abs(c[0].y - item.y) <= reach:
                c.append(item)
                break
        else:
            clusters.append([item])
    return clusters


def cluster_text(items: list[_Item]) -> str:
    """One label for a cluster: ``name: v1, v2; other: v3`` (repeats dropped); ``""`` when none has a value."""
    by: dict[str, list[str]] = {}
    for i in items:
        texts = by.setdefault(i.constraint, [])
        if i.text and i.text not in texts:
            texts.append(i.text)
    return "; ".join(f"{name}: {', '.join(texts)}" for name, texts in by.items() if texts)


#: Estimated advance of a character of a sans-serif font, in font sizes.
CHAR = 0.56
Box = tuple[float, float, float, float]


def _text_box(x: float, y: float, text: str, size: float, anchor: str) -> Box:
    """Estimated ``(x0, y0, x1, y1)`` of a label whose baseline starts (ends) at ``(x, y)``."""
    w = CHAR * size * len(text)
    x0 = x if anchor == "start" else x - w
    return (x0, y - size, x0 + w, y + 0.3 * size)


def _overlaps(a: Box, b: Box) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def _layout(
    clusters: list[list[_Item]], size: float, width: int, height: int, taken: list[Box]
) -> list[FrameLabel]:
    """Labels beside their glyphs, moved up or down (a line at a time) off labels placed before."""
    labels = []
    placed = list(taken)
    step = 1.3 * size
    for c in clusters:
        text = cluster_text(c)
        if not text:
            continue
        judged = [i.ok for i in c if i.glyph]
        colour = MOVING if not judged else OK if all(judged) else FAIL
        x, y = c[0].x + 0.8 * size, c[0].y - 0.6 * size
        anchor = "start"
        if x + CHAR * size * len(text) > width - 2 and c[0].x - 0.8 * size - CHAR * size * len(text) >= 2:
            x, anchor = c[0].x - 0.8 * size, "end"
        y = min(max(y, size + 2), height - 0.3 * size - 2)
        choice = y
        for k in range(24):
            shift = (k + 1) // 2 * step * (1 if k % 2 else -1) if k else 0.0
            candidate = y + shift
            if not size + 2 <= candidate <= height - 2:
                continue
            if not any(_overlaps(_text_box(x, candidate, text, size, anchor), b) for b in placed):
                choice = candidate
                break
        placed.append(_text_box(x, choice, text, size, anchor))
        labels.append(FrameLabel(x, choice, text, colour, size, anchor))
    return labels


# --- the legend ------------------------------------------------------------------------------

_ENTRIES = {
    "tick": "within tolerance",
    "cross": "beyond tolerance",
    "gap": "gap a–b, in px",
    "end": "b end",
    "directions": "directions a′, b′",
    "tint": "tinted: area, inside, outside",
    "moving": "moving parameter u",
}


def _legend_entries(parts: list[OverlayPart]) -> tuple[str, ...]:
    """The legend's rows: tick and cross, and what the scene's parts draw."""
    glyphs = {op.part.glyph for op in parts}
    rows = ["tick", "cross"]
    if "ends" in glyphs:
        rows += ["gap", "end"]
    if "directions" in glyphs:
        rows.append("directions")
    if glyphs & {"tint", "closest"}:  # as before, contact shows the tint row too (it tints nothing)
        rows.append("tint")
    if any(isinstance(op.part, PairPart) and op.part.moving for op in parts):
        rows.append("moving")
    return tuple(rows)


def _legend_box(rows: tuple[str, ...], size: float) -> tuple[float, float]:
    """Width and height of the legend."""
    text = max(len(_ENTRIES[r]) for r in rows)
    return (3.2 * size + CHAR * size * text + 0.6 * size, 1.5 * size * len(rows) + 0.8 * size)


CORNERS = ("top-left", "top-right", "bottom-left", "bottom-right")


def _origin(corner: str, width: int, height: int, box: tuple[float, float]) -> tuple[float, float]:
    margin = 4.0
    x = margin if corner.endswith("left") else width - margin - box[0]
    y = margin if corner.startswith("top") else height - margin - box[1]
    return x, y


def _corner(rig: Rig, canvas: tuple[int, int], box: tuple[float, float]) -> str:
    """The corner whose legend box covers the fewest CVs of the scene's keys (top-left first on ties)."""
    pts = [c.keys[..., :2].reshape(-1, 2) for c in rig.curves.values()]
    every = np.concatenate(pts) if pts else np.zeros((0, 2))
    best, count = CORNERS[0], None
    for corner in CORNERS:
        x, y = _origin(corner, canvas[0], canvas[1], box)
        inside = int(
            np.count_nonzero(
                (every[:, 0] >= x)
                & (every[:, 0] <= x + box[0])
                & (every[:, 1] >= y)
                & (every[:, 1] <= y + box[1])
            )
        )
        if count is None or inside < count:
            best, count = corner, inside
    return best


def _legend(
    overlay: Overlay, width: int, height: int, box: tuple[float, float]
) -> tuple[list[FramePath], list[FrameMarker], list[FrameLabel], Box]:
    """The legend's box, swatches, glyphs and labels, and the box it takes."""
    size = overlay.size
    x0, y0 = _origin(overlay.corner, width, height, box)
    frame_pts = np.array(
        [[x0, y0], [x0 + box[0], y0], [x0 + box[0], y0 + box[1]], [x0, y0 + box[1]], [x0, y0]]
    )
    paths = [
        FramePath(
            "legend", "line", frame_pts, True, PathStyle((120, 120, 120, 255), 1.0, (255, 255, 255, 220))
        )
    ]
    glyphs: list[FrameMarker] = []
    labels: list[FrameLabel] = []
    for k, row in enumerate(overlay.legend):
        cy = y0 + 0.4 * size + 1.5 * size * (k + 0.5)
        gx = x0 + 1.4 * size
        if row == "tick":
            glyphs.append(FrameMarker(gx, cy, "tick", OK, size, 2.5))
        elif row == "cross":
            glyphs.append(FrameMarker(gx, cy, "cross", FAIL, size, 2.5))
        elif row == "gap":
            paths.append(_line("legend gap", np.array([gx - size, cy]), np.array([gx + size, cy]), FAIL, 2.0))
        elif row == "end":
            glyphs.append(FrameMarker(gx, cy, "circle", B_END, size * 0.7, 1.5))
        elif row == "directions":
            glyphs.append(
                FrameMarker(gx - size, cy + 0.25 * size, "arrow", A_DIRECTION, 1.8 * size, 2.0, angle=-0.35)
            )
            glyphs.append(
                FrameMarker(gx - size, cy + 0.25 * size, "arrow", B_DIRECTION, 1.8 * size, 2.0, angle=0.35)
            )
        elif row == "tint":
            tint = (OK[0], OK[1], OK[2], TINT_ALPHA)
            swatch = np.array([[gx - size, cy], [gx + size, cy]])
            paths.append(FramePath("legend tint", "line", swatch, False, PathStyle(tint, 0.6 * size, None)))
        elif row == "moving":
            glyphs.append(FrameMarker(gx, cy, "diamond", MOVING, size * 0.9, 2.0))
        labels.append(
            FrameLabel(
                x0 + 2.8 * size, cy + 0.35 * size, _ENTRIES[row], (34, 34, 34, 255), size, "start", None
            )
        )
    return paths, glyphs, labels, (x0, y0, x0 + box[0], y0 + box[1])
