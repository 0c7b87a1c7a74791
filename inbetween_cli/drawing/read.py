"""Read SVG drawings (Inkscape layers or one file per key) into :class:`Drawings`.

Rules (the user's words are in the package docstring): a single file with top-level
Inkscape layers gives one key per layer, hidden layers included, sub-layers belonging to
their top-level layer; several files give one key each. Curves are named by
``inkscape:label``, else ``id``; each subpath is a curve (``name``, ``name-2``, ...).
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import cast

import numpy as np
from svgelements import Matrix

from ..limits import Limits
from .model import Curve, DrawingError, Drawings, Key, Style
from .paths import (
    ARC_TOLERANCE,
    PathSyntaxError,
    Subpath,
    ellipse_path,
    parse_path,
    poly_path,
    rect_path,
    subpath_cvs,
)
from .style import Cascade, declarations, parse_color, parse_fraction, parse_length, parse_numbers
from .times import time_from_filename, time_from_label
from .xmlsafe import INKSCAPE_NS, SODIPODI_NS, SVG_NS, XLINK_NS, Node, read_tree

#: Canvas coordinates and widths beyond this (px) are refused as hostile or broken.
MAX_COORDINATE = 1e9

_SCENE_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_.-]*")
_TRANSFORM = re.compile(
    r"\s*(?:(?:matrix|translate|scale|rotate|skewX|skewY)\s*\(\s*[-+0-9.eE,\s]*\)\s*,?\s*)*", re.IGNORECASE
)
_SHAPES = ("path", "rect", "circle", "ellipse", "line", "polyline", "polygon")
_GROUPS = ("g", "a", "switch")
#: Not drawn themselves (definitions, metadata): skipped without a word.
_SILENT = frozenset(
    "defs metadata title desc symbol marker clipPath mask pattern linearGradient radialGradient "
    "filter script cursor view animate animateTransform animateMotion set".split()
)
#: Drawn, but not importable: skipped with a warning.
_SKIPPED = {
    "text": "text cannot be imported",
    "flowRoot": "text cannot be imported",
    "image": "images cannot be imported",
    "use": "clones (<use>) cannot be imported; unlink the clone first",
    "foreignObject": "foreign content cannot be imported",
    "svg": "nested <svg> cannot be imported",
    "style": "style sheets are not applied; only attributes and style= are read",
}

Matrix23 = np.ndarray


def _label(node: Node) -> str | None:
    return node.get(f"{{{INKSCAPE_NS}}}label")


def _is_layer(node: Node) -> bool:
    return node.local == "g" and node.get(f"{{{INKSCAPE_NS}}}groupmode") == "layer"


def _compose(outer: Matrix23, inner: Matrix23) -> Matrix23:
    full = np.vstack([outer, [0.0, 0.0, 1.0]]) @ np.vstack([inner, [0.0, 0.0, 1.0]])
    return full[:2]


def _from_svgelements(m: Matrix) -> Matrix23:
    return np.array([[m.a, m.c, m.e], [m.b, m.d, m.f]], dtype=np.float64)


@dataclass
class _Doc:
    """One parsed SVG file: its tree, canvas, root transform and element index."""

    name: str
    root: Node
    width: float
    height: float
    matrix: Matrix23
    background: str | None
    ids: dict[str, Node]
    warnings: list[str]

    def warn(self, node: Node, message: str) -> None:
        self.warnings.append(f"{self.name}:{node.line}:{node.column}: {node.describe()}: {message}")

    def error(self, node: Node, message: str) -> DrawingError:
        return DrawingError.at(self.name, message, node.line, node.column, node.describe())


@dataclass
class _KeyBuild:
    """Curves of one key as they are found."""

    doc: _Doc
    source: str
    curves: dict[str, Curve] = field(default_factory=dict)
    unnamed: dict[str, int] = field(default_factory=dict)


def _open(path: Path, limits: Limits, warnings: list[str]) -> _Doc:
    name = str(path)
    root = read_tree(path, limits.file_size, limits.depth, limits.values)
    if root.local != "svg" or root.namespace not in (SVG_NS, ""):
        raise DrawingError.at(
            name, f"not an SVG file: the root element is <{root.local}>, not <svg>", root.line, root.column
        )
    ids: dict[str, Node] = {}
    stack = [root]
    while stack:
        node = stack.pop()
        ident = node.get("id")
        if ident is not None:
            ids.setdefault(ident, node)
        stack.extend(reversed(node.children))
    doc = _Doc(name, root, 0.0, 0.0, np.eye(2, 3), None, ids, warnings)
    for node in _iter(root):
        if node.local == "style" and node.namespace in (SVG_NS, ""):
            doc.warn(node, _SKIPPED["style"])
    box = None
    if root.get("viewBox") is not None:
        numbers = parse_numbers(root.get("viewBox") or "")
        if numbers is None or len(numbers) != 4 or numbers[2] <= 0 or numbers[3] <= 0:
            raise doc.error(
                root,
                f"viewBox {root.get('viewBox')!r} is not four numbers min-x min-y width height (width, height > 0)",
            )
        box = numbers
    size = []
    for attr, index in (("width", 2), ("height", 3)):
        text = root.get(attr)
        value = None
        if text is not None and text.strip() not in ("", "auto"):
            value = parse_length(text, box[index] if box else math.nan)
            if value is None or not math.isfinite(value) or value <= 0:
                raise doc.error(
                    root, f"{attr} {text!r} is not a positive length (units: px, mm, cm, in, pt, pc)"
                )
        elif box is not None:
            value = box[index]
        if value is None:
            raise doc.error(root, "the canvas size is unknown: give the <svg> width and height, or a viewBox")
        if value > MAX_COORDINATE:
            raise doc.error(root, f"{attr} {text!r} is too large")
        size.append(value)
    doc.width, doc.height = size
    if box is not None:
        doc.matrix = _viewbox_matrix(doc.width, doc.height, box, root.get("preserveAspectRatio") or "")
    if root.get("transform") is not None:
        doc.warn(root, "a transform on the root <svg> is ignored")
    for child in root.children:
        if child.tag == f"{{{SODIPODI_NS}}}namedview" and child.get("pagecolor"):
            color = parse_color(child.get("pagecolor") or "")
            if color is None or color[0] == "none":
                doc.warn(child, f"pagecolor {child.get('pagecolor')!r} is not a colour; white is used")
            else:
                doc.background = color[0]
    return doc


def _viewbox_matrix(width: float, height: float, box: list[float], aspect: str) -> Matrix23:
    """The viewport transform of SVG 1.1 §7.8 (``preserveAspectRatio``, default ``xMidYMid meet``)."""
    vx, vy, vw, vh = box
    sx, sy = width / vw, height / vh
    words = aspect.replace("defer", "").split()
    align = words[0] if words else "xMidYMid"
    if align != "none":
        scale = max(sx, sy) if len(words) > 1 and words[1] == "slice" else min(sx, sy)
        sx = sy = scale
    tx, ty = -vx * sx, -vy * sy
    if "xMid" in align:
        tx += (width - vw * sx) / 2.0
    elif "xMax" in align:
        tx += width - vw * sx
    if "YMid" in align:
        ty += (height - vh * sy) / 2.0
    elif "YMax" in align:
        ty += height - vh * sy
    return np.array([[sx, 0.0, tx], [0.0, sy, ty]])


def _iter(node: Node) -> list[Node]:
    out, stack = [], [node]
    while stack:
        item = stack.pop()
        out.append(item)
        stack.extend(reversed(item.children))
    return out


def _transform(doc: _Doc, node: Node) -> Matrix23 | None:
    text = node.get("transform")
    if text is None or not text.strip():
        return None
    if not _TRANSFORM.fullmatch(text):
        doc.warn(node, f"transform {text!r} is not a transform list; it is ignored")
        return None
    matrix = _from_svgelements(Matrix(text))
    if not np.all(np.isfinite(matrix)) or np.abs(matrix).max() > MAX_COORDINATE:
        raise doc.error(node, f"transform {text!r} has numbers out of range")
    return matrix


def _length(doc: _Doc, node: Node, attr: str, reference: float, default: float | None = 0.0) -> float | None:
    text = node.get(attr)
    if text is None or text.strip() in ("", "auto"):
        return default
    value = parse_length(text, reference)
    if value is None:
        raise doc.error(node, f"{attr}={text!r} is not a length")
    if abs(value) > MAX_COORDINATE:
        raise doc.error(node, f"{attr}={text!r} is too large")
    return value


def _viewport(doc: _Doc) -> tuple[float, float]:
    """Width and height of the user space the root establishes (for percentages)."""
    det = abs(np.linalg.det(doc.matrix[:, :2]))
    scale = math.sqrt(det) if det > 0 else 1.0
    return doc.width / scale, doc.height / scale


def _shape_subpaths(doc: _Doc, node: Node) -> list[Subpath]:
    vw, vh = _viewport(doc)
    diag = math.sqrt((vw * vw + vh * vh) / 2.0)
    tag = node.local
    if tag == "path":
        d = node.get("d")
        if d is None or not d.strip():
            return []
        try:
            return parse_path(d)
        except PathSyntaxError as err:
            doc.warn(node, f"{err}; the path is kept up to the error")
            return err.subpaths
    if tag == "rect":
        x, y = _length(doc, node, "x", vw), _length(doc, node, "y", vh)
        w, h = _length(doc, node, "width", vw), _length(doc, node, "height", vh)
        rx, ry = _length(doc, node, "rx", vw, None), _length(doc, node, "ry", vh, None)
        assert x is not None and y is not None and w is not None and h is not None
        return rect_path(x, y, w, h, rx, ry)
    if tag == "circle":
        cx, cy, r = _length(doc, node, "cx", vw), _length(doc, node, "cy", vh), _length(doc, node, "r", diag)
        assert cx is not None and cy is not None and r is not None
        return ellipse_path(cx, cy, r, r)
    if tag == "ellipse":
        cx, cy = _length(doc, node, "cx", vw), _length(doc, node, "cy", vh)
        rx, ry = _length(doc, node, "rx", vw, None), _length(doc, node, "ry", vh, None)
        assert cx is not None and cy is not None
        rx = ry if rx is None else rx
        ry = rx if ry is None else ry
        return ellipse_path(cx, cy, rx or 0.0, ry or 0.0)
    if tag == "line":
        coords = [_length(doc, node, a, r) for a, r in (("x1", vw), ("y1", vh), ("x2", vw), ("y2", vh))]
        return poly_path([c or 0.0 for c in coords], closed=False)
    # polyline, polygon
    numbers = parse_numbers(node.get("points") or "")
    if numbers is None:
        doc.warn(node, "points= is not a list of numbers; skipped")
        return []
    if len(numbers) % 2:
        doc.warn(node, "points= has an odd count of numbers; the last one is ignored")
        numbers = numbers[:-1]
    return poly_path(numbers, closed=tag == "polygon")


def _first_stop(doc: _Doc, gradient: Node) -> tuple[str, float] | None:
    seen: set[int] = set()
    node: Node | None = gradient
    while node is not None and id(node) not in seen:
        seen.add(id(node))
        for child in node.children:
            if child.local == "stop":
                declared = declarations(child.attrib)
                declared.update(
                    {k: v for k, v in _style_items(child).items() if k in ("stop-color", "stop-opacity")}
                )
                color = parse_color(declared.get("stop-color", child.get("stop-color", "black")) or "black")
                opacity = parse_fraction(declared.get("stop-opacity", child.get("stop-opacity", "1")) or "1")
                if color is None:
                    return None
                return color[0], color[1] * (1.0 if opacity is None else opacity)
        href = node.get(f"{{{XLINK_NS}}}href") or node.get("href")
        node = doc.ids.get(href[1:]) if href and href.startswith("#") else None
    return None


def _style_items(node: Node) -> dict[str, str]:
    out = {k: v.strip() for k, v in node.attrib.items()}
    for item in node.attrib.get("style", "").split(";"):
        name, sep, value = item.partition(":")
        if sep:
            out[name.strip().lower()] = value.strip()
    return out


def _paint(doc: _Doc, node: Node, prop: str, value: str, current: str) -> tuple[str, float]:
    """A fill or stroke as ``('#rrggbb' | 'none', alpha)``, gradients as their first stop."""
    text = value.strip()
    if text.lower() == "currentcolor":
        text = current
    match = re.fullmatch(r"url\(\s*['\"]?#([^)'\"]*)['\"]?\s*\)\s*(.*)", text, re.IGNORECASE)
    if match:
        target = doc.ids.get(match.group(1))
        fallback = match.group(2).strip()
        if target is not None and target.local in ("linearGradient", "radialGradient"):
            stop = _first_stop(doc, target)
            if stop is not None:
                doc.warn(
                    node, f"{prop} gradient #{match.group(1)} replaced by its first stop colour {stop[0]}"
                )
                return stop
        kind = "pattern" if target is not None and target.local == "pattern" else "paint server"
        fb = parse_color(fallback) if fallback else None
        if fb is None:
            fb = ("none", 0.0)
        doc.warn(node, f"{prop} {kind} #{match.group(1)} cannot be imported; {fb[0]} is used")
        return fb
    color = parse_color(text)
    if color is None:
        doc.warn(node, f"{prop} {value!r} is not a colour; none is used")
        return "none", 0.0
    return color


def _style(doc: _Doc, node: Node, cascade: Cascade, matrix: Matrix23) -> Style:
    values = cascade.values
    current = parse_color(values["color"])
    current_text = values["color"] if current is not None else "black"
    fill, fill_alpha = _paint(doc, node, "fill", values["fill"], current_text)
    stroke, stroke_alpha = _paint(doc, node, "stroke", values["stroke"], current_text)
    fill_opacity = parse_fraction(values["fill-opacity"])
    stroke_opacity = parse_fraction(values["stroke-opacity"])
    vw, vh = _viewport(doc)
    width = parse_length(values["stroke-width"], math.sqrt((vw * vw + vh * vh) / 2.0))
    if width is None or width < 0:
        doc.warn(node, f"stroke-width {values['stroke-width']!r} is not a length; 1 is used")
        width = 1.0
    width *= math.sqrt(abs(float(np.linalg.det(matrix[:, :2]))))
    if width > MAX_COORDINATE:
        raise doc.error(node, f"stroke-width {values['stroke-width']!r} is too large")
    cap = values["stroke-linecap"].strip().lower()
    if cap not in ("butt", "round", "square"):
        doc.warn(node, f"stroke-linecap {cap!r} is not butt, round or square; butt is used")
        cap = "butt"
    join = values["stroke-linejoin"].strip().lower()
    if join in ("miter-clip", "arcs"):
        join = "miter"
    if join not in ("miter", "round", "bevel"):
        doc.warn(node, f"stroke-linejoin {join!r} is not miter, round or bevel; miter is used")
        join = "miter"
    if values["stroke-dasharray"].strip().lower() not in ("none", ""):
        doc.warn(node, "stroke-dasharray cannot be imported; the stroke is solid")
    if any(
        values[m].strip().lower() not in ("none", "") for m in ("marker-start", "marker-mid", "marker-end")
    ):
        doc.warn(node, "markers cannot be imported; skipped")
    return Style(
        stroke=stroke,
        fill=fill,
        width=width,
        opacity=cascade.opacity,
        fill_opacity=(1.0 if fill_opacity is None else fill_opacity) * fill_alpha if fill != "none" else 1.0,
        stroke_opacity=(1.0 if stroke_opacity is None else stroke_opacity) * stroke_alpha
        if stroke != "none"
        else 1.0,
        cap=cap,
        join=join,
    )


def _own_effects(doc: _Doc, node: Node, declared: dict[str, str]) -> None:
    for prop, what in (("clip-path", "clip paths"), ("mask", "masks"), ("filter", "filters")):
        if declared.get(prop, "none").strip().lower() not in ("none", ""):
            doc.warn(node, f"{prop}: {what} cannot be imported; ignored")


def _is_background(doc: _Doc, node: Node, matrix: Matrix23, cascade: Cascade) -> bool:
    """The full-canvas, unnamed, unstroked ``<rect>`` the tool's own frames start with."""
    if node.local != "rect" or node.get("id") is not None or _label(node) is not None:
        return False
    if cascade.values["stroke"].strip().lower() != "none":
        return False
    subs = _shape_subpaths(doc, node)
    if len(subs) != 1:
        return False
    result = subpath_cvs(subs[0], matrix)
    if result is None:
        return False
    cvs = result[0]
    lo, hi = cvs.min(axis=0), cvs.max(axis=0)
    return bool(np.allclose(lo, 0.0, atol=1e-6) and np.allclose(hi, [doc.width, doc.height], atol=1e-6))


def _curve_name(build: _KeyBuild, node: Node) -> str:
    base = _label(node) or node.get("id")
    doc = build.doc
    if not base:
        count = build.unnamed.get(node.local, 0) + 1
        build.unnamed[node.local] = count
        name = f"{node.local}{count}"
        doc.warn(node, f"has no inkscape:label or id; named {name!r} by its order in the key")
        return name
    if not _SCENE_NAME.fullmatch(base):
        name = re.sub(r"[^A-Za-z0-9_.-]", "_", base.strip())
        if not _SCENE_NAME.fullmatch(name):
            name = "_" + name
        doc.warn(
            node,
            f"name {base!r} becomes {name!r} (names are letters, digits, _ . -, not starting with a digit, . or -)",
        )
        return name
    return base


def _add_shape(
    build: _KeyBuild, node: Node, matrix: Matrix23, cascade: Cascade, limits: Limits, tol: float
) -> None:
    doc = build.doc
    subs = _shape_subpaths(doc, node)
    style = _style(doc, node, cascade, matrix)
    name = _curve_name(build, node)
    index = 0
    for sub in subs:
        try:
            result = subpath_cvs(sub, matrix, tol)
        except ValueError:
            raise doc.error(
                node, f"coordinates out of range (beyond ±{MAX_COORDINATE:g} px on the canvas)"
            ) from None
        if result is None:
            continue
        cvs, closed = result
        if not np.all(np.isfinite(cvs)) or np.abs(cvs).max() > MAX_COORDINATE:
            raise doc.error(node, f"coordinates out of range (beyond ±{MAX_COORDINATE:g} px on the canvas)")
        if cvs.shape[0] > limits.cvs:
            raise doc.error(node, f"more than {limits.cvs} CVs (raise with --limit cvs=N)")
        index += 1
        curve_name = name if index == 1 else f"{name}-{index}"
        if curve_name in build.curves:
            other = build.curves[curve_name]
            raise doc.error(
                node,
                f"curve name {curve_name!r} is used twice in {build.source} (also by {other.element} at line {other.line}); "
                "give each element its own inkscape:label or id",
            )
        build.curves[curve_name] = Curve(
            curve_name, np.ascontiguousarray(cvs), closed, style, node.describe(), node.line
        )
    if index == 0:
        doc.warn(node, "draws nothing (no segment); skipped")


def _walk(
    build: _KeyBuild,
    node: Node,
    matrix: Matrix23,
    cascade: Cascade,
    limits: Limits,
    tol: float,
    allow_background: bool = False,
) -> bool:
    """Collect the curves under ``node`` (its children); returns whether a background was taken."""
    doc = build.doc
    took_background = False
    for child in node.children:
        if child.namespace not in (SVG_NS, ""):
            continue
        tag = child.local
        if tag in _SILENT:
            continue
        if tag == "style":
            continue  # warned once per file
        if tag in _SKIPPED:
            doc.warn(child, _SKIPPED[tag] + "; skipped")
            continue
        if tag not in _GROUPS and tag not in _SHAPES:
            doc.warn(child, f"<{tag}> is not an SVG drawing element; skipped")
            continue
        declared = declarations(child.attrib)
        layer = _is_layer(child)
        if declared.get("display", "").strip().lower() == "none" and not layer:
            doc.warn(child, "is hidden (display:none); skipped")
            continue
        sub_cascade = cascade.child(declared)
        own = _transform(doc, child)
        sub_matrix = matrix if own is None else _compose(matrix, own)
        _own_effects(doc, child, declared)
        if tag in _GROUPS:
            if tag == "switch":
                doc.warn(child, "<switch> is read as a group (every child is imported)")
            _walk(build, child, sub_matrix, sub_cascade, limits, tol)
            allow_background = False
            continue
        if sub_cascade.values["visibility"].strip().lower() in ("hidden", "collapse"):
            doc.warn(child, "is hidden (visibility:hidden); skipped")
            continue
        if "constraint" in (child.get("class") or "").split() and tag == "circle":
            doc.warn(child, "a constraint marker of a rendered frame; skipped")
            continue
        if (
            allow_background
            and doc.background is None
            and _is_background(doc, child, sub_matrix, sub_cascade)
        ):
            fill, _alpha = _paint(doc, child, "fill", sub_cascade.values["fill"], "black")
            doc.background = fill if fill != "none" else None
            took_background = True
            allow_background = False
            continue
        allow_background = False
        _add_shape(build, child, sub_matrix, sub_cascade, limits, tol)
    return took_background


def _numbers(at: Sequence[float] | None) -> list[float] | None:
    if at is None:
        return None
    out = [float(t) for t in at]
    for t in out:
        if not math.isfinite(t):
            raise DrawingError.at("--at", f"time {t!r} is not a finite number")
    return out


def read_drawings(
    paths: Sequence[Path | str],
    at: Sequence[float] | None = None,
    limits: Limits | None = None,
    tol: float = ARC_TOLERANCE,
) -> Drawings:
    """Read key drawings from SVG files.

    Parameters
    ----------
    paths : sequence of Path
        One SVG file with one top-level Inkscape layer per key, or several files with one
        key each (in the order given).
    at : sequence of float, optional
        Key times in document (layer) order or file order; else from layer labels (``12``,
        ``t=12``, ``frame 12``) or the last number in each file name (``ball_012.svg``).
    limits : Limits, optional
        ``file_size``, ``depth``, ``values`` (elements) and ``cvs`` are enforced.
    tol : float
        Largest distance in canvas px between an elliptical arc and its cubics.

    Returns
    -------
    Drawings
        Keys in time order, each with the same curve names.

    Raises
    ------
    DrawingError
        Unreadable, hostile or non-SVG file, no canvas size, nothing drawable, a key
        without a time, times repeated, ``at`` of the wrong length, a curve name used twice
        in a key or missing from a key.
    """
    limits = limits or Limits()
    files = [Path(p) for p in paths]
    if not files:
        raise DrawingError.at("import", "no SVG file given")
    times = _numbers(at)
    warnings: list[str] = []
    docs = [_open(p, limits, warnings) for p in files]
    builds: list[_KeyBuild] = []
    key_times: list[float | None] = []
    identity = Cascade()
    if len(docs) == 1:
        doc = docs[0]
        layers = [c for c in doc.root.children if _is_layer(c)]
        if layers:
            for child in doc.root.children:
                if (
                    not _is_layer(child)
                    and child.namespace in (SVG_NS, "")
                    and (child.local in _SHAPES or child.local in _GROUPS)
                ):
                    doc.warn(child, "is outside every layer (each top-level layer is a key); skipped")
            for layer in layers:
                label = _label(layer) or layer.get("id") or f"layer {len(builds) + 1}"
                build = _KeyBuild(doc, f"{doc.name} layer {label!r}")
                declared = declarations(layer.attrib)
                own = _transform(doc, layer)
                matrix = doc.matrix if own is None else _compose(doc.matrix, own)
                _own_effects(doc, layer, declared)
                _walk(build, layer, matrix, identity.child(declared), limits, tol)
                builds.append(build)
                key_times.append(time_from_label(label) if _label(layer) else None)
                if times is None and key_times[-1] is None:
                    raise doc.error(
                        layer,
                        f"layer {label!r} names no key time; label it 12, t=12 or frame 12, or give --at",
                    )
        else:
            build = _KeyBuild(doc, doc.name)
            _walk(build, doc.root, doc.matrix, identity, limits, tol, allow_background=True)
            builds.append(build)
            key_times.append(time_from_filename(files[0]))
            if key_times[-1] is None:
                key_times[-1] = 0.0
    else:
        for path, doc in zip(files, docs, strict=True):
            build = _KeyBuild(doc, doc.name)
            _walk(build, doc.root, doc.matrix, identity, limits, tol, allow_background=True)
            builds.append(build)
            key_times.append(time_from_filename(path))
            if times is None and key_times[-1] is None:
                raise DrawingError.at(
                    doc.name,
                    "the file name has no number to give the key time (ball_012.svg is t=12); give --at",
                )
        first = docs[0]
        for doc in docs[1:]:
            if (doc.width, doc.height) != (first.width, first.height):
                warnings.append(
                    f"{doc.name}: canvas {doc.width:g}×{doc.height:g} differs from {first.name}'s "
                    f"{first.width:g}×{first.height:g}; the first is used"
                )
    if times is not None:
        if len(times) != len(builds):
            what = "layers" if len(docs) == 1 and len(builds) > 1 or _has_layers(docs) else "files"
            raise DrawingError.at(
                "--at",
                f"gives {len(times)} times for {len(builds)} keys ({what}: {', '.join(b.source for b in builds)})",
            )
        key_times = list(times)
    for build in builds:
        if not build.curves:
            raise DrawingError.at(
                build.doc.name,
                f"{build.source} has no drawable element (path, rect, circle, ellipse, line, polyline, polygon)",
            )
    seen: dict[float, str] = {}
    for build, t in zip(builds, key_times, strict=True):
        assert t is not None
        if t in seen:
            raise DrawingError.at(
                build.doc.name, f"{build.source} has time {t:g}, as {seen[t]} does; key times must differ"
            )
        seen[t] = build.source
    _check_names(builds)
    known = cast("list[float]", key_times)  # each checked not None above
    order = sorted(range(len(builds)), key=lambda i: known[i])
    names = list(builds[order[0]].curves)
    keys = [Key(float(known[i]), builds[i].source, {n: builds[i].curves[n] for n in names}) for i in order]
    first = docs[0]
    return Drawings(first.width, first.height, first.background or "#ffffff", keys, warnings)


def _has_layers(docs: list[_Doc]) -> bool:
    return any(_is_layer(c) for d in docs for c in d.root.children)


def _check_names(builds: list[_KeyBuild]) -> None:
    from ..errors import Problem

    every: dict[str, _KeyBuild] = {}
    for build in builds:
        for name in build.curves:
            every.setdefault(name, build)
    problems = []
    for build in builds:
        for name, origin in every.items():
            if name not in build.curves:
                curve = origin.curves[name]
                problems.append(
                    Problem(
                        build.doc.name,
                        0,
                        0,
                        build.source,
                        f"curve {name!r} ({curve.element} in {origin.source}) is missing from this key; "
                        "curves are matched by inkscape:label, else id",
                    )
                )
    if problems:
        raise DrawingError(problems)
