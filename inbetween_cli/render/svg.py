"""Frame → SVG text (svgwrite), deterministic: same frame, same bytes.

Each curve is one ``<path id="NAME">`` with absolute commands ``M``, ``C``, ``L``,
``Z``; numbers are rounded to 3 decimals with trailing zeros dropped (``ntos`` in
fontTools' SVG pen does the same).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .frame import RGBA, Frame, FramePath


def fmt_numbers(values: NDArray[np.float64]) -> list[str]:
    """Format numbers with at most 3 decimals, no trailing zeros, no ``-0``."""
    rounded = np.round(np.asarray(values, dtype=np.float64), 3) + 0.0  # + 0.0 turns -0 into 0
    out = []
    for v in rounded.tolist():
        text = f"{v:.3f}".rstrip("0").rstrip(".")
        out.append("0" if text == "-0" else text)
    return out


def path_data(path: FramePath) -> str:
    """SVG path data of one :class:`FramePath`, e.g. ``M0 0C1 1 2 2 3 3Z``."""
    nums = fmt_numbers(path.points.reshape(-1))
    pairs = [f"{nums[2 * i]} {nums[2 * i + 1]}" for i in range(len(nums) // 2)]
    parts = ["M" + pairs[0]]
    if path.kind == "cubic":
        parts += ["C" + " ".join(pairs[i : i + 3]) for i in range(1, len(pairs), 3)]
    else:
        parts += ["L" + p for p in pairs[1:]]
    if path.closed:
        parts.append("Z")
    return "".join(parts)


def _paint(color: RGBA | None) -> tuple[str, str | None]:
    if color is None:
        return "none", None
    r, g, b, a = color
    return f"#{r:02x}{g:02x}{b:02x}", (None if a == 255 else fmt_numbers(np.array([a / 255]))[0])


def to_svg(frame: Frame) -> str:
    """SVG document text of ``frame``."""
    import svgwrite  # imported here: only rendering needs it

    drawing = svgwrite.Drawing(size=(frame.width, frame.height), profile="full", debug=False)
    drawing.viewbox(0, 0, frame.width, frame.height)
    if frame.background is not None:
        fill, opacity = _paint(frame.background)
        rect = drawing.rect(insert=(0, 0), size=(frame.width, frame.height), fill=fill)
        if opacity is not None:
            rect["fill-opacity"] = opacity
        drawing.add(rect)
    for path in frame.paths:
        style = path.style
        element = drawing.path(d=path_data(path), id=path.id)
        fill, fill_opacity = _paint(style.fill)
        stroke, stroke_opacity = _paint(style.stroke)
        element["fill"] = fill
        if fill_opacity is not None:
            element["fill-opacity"] = fill_opacity
        element["stroke"] = stroke
        if style.stroke is not None:
            element["stroke-width"] = fmt_numbers(np.array([style.width]))[0]
            if stroke_opacity is not None:
                element["stroke-opacity"] = stroke_opacity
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
    return drawing.tostring() + "\n"
