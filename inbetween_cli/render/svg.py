"""Frame → SVG text (svgwrite), deterministic: same frame, same bytes.

Each curve is one ``<path id="NAME">`` with absolute commands ``M``, ``C``, ``L``,
``Z`` (a further ``M`` starts each piece after a gap in the curve); numbers are rounded to 3 decimals with trailing zeros dropped (``ntos`` in
fontTools' SVG pen does the same).
"""

from __future__ import annotations

import re
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from .frame import RGBA, Frame, FramePath, PathStyle

if TYPE_CHECKING:  # imported where used, so that importing this module does not load it
    import svgwrite
    import svgwrite.container

# Every number is first written with exactly 3 decimals; these cut the trailing zeros
# (".000", then "00" or "0" after the kept digits) and the sign of a rounded zero.
# Replacements are empty strings, so each pass runs entirely in the regex engine.
_CUTS = (
    re.compile(r"\.000(?![0-9])"),
    re.compile(r"(?<=\.[0-9])00(?![0-9])"),
    re.compile(r"(?<=\.[0-9]{2})0(?![0-9])"),
)
_MINUS_ZERO = re.compile(r"-(?=0(?![.0-9]))")


def _trim(text: str) -> str:
    """Cut trailing zeros of ``%.3f`` numbers in ``text`` and turn ``-0`` into ``0``."""
    for cut in _CUTS:
        text = cut.sub("", text)
    return _MINUS_ZERO.sub("", text)


def fmt_numbers(values: NDArray[np.float64]) -> list[str]:
    """Format numbers with at most 3 decimals, no trailing zeros, no ``-0``."""
    return [_trim(f"{v:.3f}") for v in np.asarray(values, dtype=np.float64).reshape(-1).tolist()]


@lru_cache(maxsize=256)
def _template(kind: str, points: int, closed: bool, moves: tuple[int, ...] = ()) -> str:
    """``%``-template of the path data for ``points`` points (``%.3f`` per number).

    A subpath (``M``, then ``C`` or ``L`` commands) starts at point 0 and at each of
    ``moves`` (see :class:`~.frame.FramePath`).
    """
    pair = "%.3f %.3f"
    bounds = (0, *moves, points)
    out = []
    for start, stop in zip(bounds[:-1], bounds[1:], strict=True):
        if kind == "cubic":
            body = "".join("C" + " ".join([pair] * 3) for _ in range((stop - start - 1) // 3))
        else:
            body = "".join("L" + pair for _ in range(stop - start - 1))
        out.append("M" + pair + body)
    return "".join(out) + ("Z" if closed else "")


def _raw_data(path: FramePath) -> str:
    template = _template(path.kind, path.points.shape[0], path.closed, path.moves)
    return template % tuple(path.points.reshape(-1).tolist())


def path_data(path: FramePath) -> str:
    """SVG path data of one :class:`FramePath`, e.g. ``M0 0C1 1 2 2 3 3Z``.

    One ``%``-format of the whole path with 3 decimals, then trailing zeros are cut
    (:func:`_trim`): the same text as :func:`fmt_numbers` gives number by number.
    """
    return _trim(_raw_data(path))


@lru_cache(maxsize=4096)
def _style_attributes(style: PathStyle) -> tuple[tuple[str, str], ...]:
    """Paint attributes of a style (cached: styles repeat on every frame).

    The style's ``opacity`` multiplies the alpha of the stroke and of the fill
    separately, as the scene format defines it and as PNG draws it: it is written into
    ``stroke-opacity`` and ``fill-opacity``, never as the element's ``opacity`` (which
    would composite stroke and fill first, so a stroke would hide its own fill).
    """
    fill, fill_opacity = _paint(style.fill, style.opacity)
    stroke, stroke_opacity = _paint(style.stroke, style.opacity)
    out = [("fill", fill), ("stroke", stroke)]
    if fill_opacity is not None:
        out.append(("fill-opacity", fill_opacity))
    if style.stroke is not None:
        out.append(("stroke-width", fmt_numbers(np.array([style.width]))[0]))
        if stroke_opacity is not None:
            out.append(("stroke-opacity", stroke_opacity))
        if style.cap != "butt":  # SVG's defaults are not written: older frames keep their bytes
            out.append(("stroke-linecap", style.cap))
        if style.join != "miter":
            out.append(("stroke-linejoin", style.join))
    return tuple(out)


def _attributes(path: FramePath, data: str | None = None) -> dict[str, str]:
    """The ``<path>`` attributes of a curve."""
    out = {"d": path_data(path) if data is None else data, "id": path.id}
    out.update(_style_attributes(path.style))
    return out


def _paint(color: RGBA | None, opacity: float = 1.0) -> tuple[str, str | None]:
    """``(#rrggbb, opacity text or None when opaque)`` of a colour, its alpha times ``opacity``."""
    if color is None:
        return "none", None
    r, g, b, a = color
    if a == 255 and opacity == 1.0:
        return f"#{r:02x}{g:02x}{b:02x}", None
    return f"#{r:02x}{g:02x}{b:02x}", fmt_numbers(np.array([a / 255 * opacity]))[0]


def to_svg_reference(frame: Frame) -> str:
    """SVG document text of ``frame``, every element built by svgwrite.

    :func:`to_svg` writes the same bytes faster; tests hold them equal.
    """
    import svgwrite  # imported here: only rendering needs it

    drawing = _drawing(frame.width, frame.height, frame.background)
    for path in frame.paths:
        attrs = _attributes(path)
        element = drawing.path(d=attrs.pop("d"), id=attrs.pop("id"))
        for name, value in attrs.items():
            element[name] = value
        drawing.add(element)
    for marker in frame.markers:
        color = "#00a000" if marker.ok else "#e00000"
        x, y = fmt_numbers(np.array([marker.x, marker.y]))
        dot = drawing.circle(center=(x, y), r=4, fill="none", stroke=color)
        dot["stroke-width"] = "2"
        dot["class"] = "constraint " + ("ok" if marker.ok else "fail")
        if marker.label:
            dot.set_desc(title=marker.label)
        drawing.add(dot)
    if frame.overlay or frame.glyphs or frame.labels:
        drawing.add(_overlay_group(drawing, frame))
    del svgwrite
    return drawing.tostring() + "\n"


def _overlay_group(drawing: svgwrite.Drawing, frame: Frame) -> svgwrite.container.Group:
    """``<g class="overlay">``: the overlay's paths, glyphs and labels (see :class:`~.frame.Frame`).

    Overlay paths carry their name as ``class`` (names repeat, ids may not); each
    glyph is a ``<g class="glyph SHAPE">`` with a ``<title>``; labels are ``<text>`` in a
    generic ``sans-serif`` font, outlined by their halo (``paint-order="stroke"``).
    """
    from .glyphs import marker_paths

    group = drawing.g(class_="overlay")
    for path in frame.overlay:
        attrs = _attributes(path)
        element = drawing.path(d=attrs.pop("d"), class_=attrs.pop("id"))
        for name, value in attrs.items():
            element[name] = value
        group.add(element)
    for marker in frame.glyphs:
        glyph = drawing.g(class_=f"glyph {marker.shape}")
        if marker.title:
            glyph.set_desc(title=marker.title)
        for path in marker_paths(marker):
            attrs = _attributes(path)
            attrs.pop("id")
            element = drawing.path(d=attrs.pop("d"))
            for name, value in attrs.items():
                element[name] = value
            glyph.add(element)
        group.add(glyph)
    for label in frame.labels:
        x, y, size = fmt_numbers(np.array([label.x, label.y, label.size]))
        text = drawing.text(label.text, insert=(x, y))
        text["font-family"] = "sans-serif"
        text["font-size"] = size
        fill, opacity = _paint(label.colour)
        text["fill"] = fill
        if opacity is not None:
            text["fill-opacity"] = opacity
        if label.anchor != "start":
            text["text-anchor"] = label.anchor
        if label.halo is not None:
            text["stroke"] = _paint(label.halo)[0]
            text["stroke-width"] = fmt_numbers(np.array([max(2.0, label.size / 5)]))[0]
            text["stroke-linejoin"] = "round"
            text["paint-order"] = "stroke"
        group.add(text)
    return group


def _drawing(width: int, height: int, background: RGBA | None) -> svgwrite.Drawing:
    """An svgwrite drawing with the canvas and its background, no curves yet."""
    import svgwrite

    drawing = svgwrite.Drawing(size=(width, height), profile="full", debug=False)
    drawing.viewbox(0, 0, width, height)
    if background is not None:
        fill, opacity = _paint(background)
        rect = drawing.rect(insert=(0, 0), size=(width, height), fill=fill)
        if opacity is not None:
            rect["fill-opacity"] = opacity
        drawing.add(rect)
    return drawing


@lru_cache(maxsize=16)
def _head(width: int, height: int, background: RGBA | None) -> str:
    """The document svgwrite writes for an empty frame, without its closing tag."""
    text = _drawing(width, height, background).tostring()
    assert text.endswith("</svg>")
    return text[: -len("</svg>")]


#: Text of ``f / 1000`` after the integer part, trailing zeros cut: "", ".001", ..., ".5".
_FRACTIONS = [""] + [f".{i:03d}".rstrip("0") for i in range(1, 1000)]
_FRACTION_OBJECTS = np.array(_FRACTIONS, dtype=object)


def _thousandths(values: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """``values`` rounded to thousandths (scaled by 1000), and where that is ``%.3f``'s rounding.

    ``%.3f`` rounds the exact binary value; ``rint(v · 1000)`` agrees except where the
    scaled value lies within a few ulps of a half (the product may have rounded the
    other way), and for non-finite or huge values: those are marked inexact.
    """
    scaled = values * 1000.0
    with np.errstate(invalid="ignore"):
        near_half = np.abs(scaled - np.floor(scaled) - 0.5) <= 4 * np.abs(np.spacing(scaled))
        exact = ~near_half & (np.abs(scaled) < 1e15)  # False for NaN and infinities too
    return np.rint(np.where(exact, scaled, 0.0)), exact


def fast_numbers(values: NDArray[np.float64]) -> list[str]:
    """:func:`fmt_numbers`, the same text, vectorized.

    Numbers are rounded to thousandths with numpy (:func:`_thousandths`) and written
    from their integer part and a table of the 1000 fractions; the few that numpy
    cannot round as ``%.3f`` does are written by ``%.3f``.
    """
    v = np.asarray(values, dtype=np.float64).reshape(-1)
    q, exact = _thousandths(v)
    whole, frac = np.divmod(np.abs(q).astype(np.int64), 1000)
    fractions = _FRACTIONS
    out = [
        ("-" if neg else "") + str(w) + fractions[f]
        for neg, w, f in zip((q < 0).tolist(), whole.tolist(), frac.tolist(), strict=True)
    ]
    if not exact.all():
        for j in np.flatnonzero(~exact).tolist():
            out[j] = _trim(f"{v[j]:.3f}")
    return out


def _number_fields(values: NDArray[np.float64]) -> list[object] | None:
    """``(prefix, signed integer part, fraction)`` of each number, flat, for ``%s%d%s``.

    The prefix is ``"-"`` only between -1 and 0 exclusive, where the integer part
    ``0`` has no sign. ``None`` when a number needs ``%.3f`` (see :func:`_thousandths`).
    """
    q, exact = _thousandths(values)
    if not exact.all():
        return None
    negative = q < 0
    whole, frac = np.divmod(np.abs(q).astype(np.int64), 1000)
    fields = np.empty((values.shape[0], 3), dtype=object)
    fields[:, 0] = np.where(negative & (whole == 0), "-", "")
    fields[:, 1] = np.where(negative, -whole, whole)
    fields[:, 2] = _FRACTION_OBJECTS[frac]
    return fields.reshape(-1).tolist()


@lru_cache(maxsize=64)
def _frame_template(shapes: tuple[tuple[str, int, bool, tuple[int, ...]], ...], number: str) -> str:
    """Template of every path's data of a frame, one line per path, ``number`` per number."""
    return "\n".join(_template(*shape) for shape in shapes).replace("%.3f", number)


@lru_cache(maxsize=4096)
def _element_tail(path_id: str, style: PathStyle) -> str:
    """The attributes of a ``<path>`` after ``d`` (sorted, as svgwrite writes them)."""
    attrs = {"id": path_id, **dict(_style_attributes(style))}
    return " ".join(f'{k}="{attrs[k]}"' for k in sorted(attrs)) + " />"


def to_svg(frame: Frame) -> str:
    """SVG document text of ``frame``.

    svgwrite builds the document (root, view box, background) once per canvas; each
    curve's ``<path>`` is then written directly, attributes in the sorted order
    svgwrite uses (``d`` sorts first), which is ten times faster than building an
    element per curve. All numbers of the frame are rounded at once with numpy and
    written by one ``%`` into a template cached per frame layout (:func:`_number_fields`).
    Frames with overlay markers go through :func:`to_svg_reference`.
    """
    if frame.markers or frame.overlay or frame.glyphs or frame.labels:
        return to_svg_reference(frame)
    parts = [_head(frame.width, frame.height, frame.background)]
    if frame.paths:
        shapes = tuple((p.kind, p.points.shape[0], p.closed, p.moves) for p in frame.paths)
        values = np.concatenate([p.points.reshape(-1) for p in frame.paths]).astype(np.float64)
        fields = _number_fields(values)
        if fields is not None:
            text = _frame_template(shapes, "%s%d%s") % tuple(fields)
        else:
            text = _frame_template(shapes, "%s") % tuple(fast_numbers(values))
        datas = text.split("\n")
        for path, data in zip(frame.paths, datas, strict=True):
            parts.append('<path d="' + data + '" ' + _element_tail(path.id, path.style))
    parts.append("</svg>\n")
    return "".join(parts)
