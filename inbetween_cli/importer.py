"""``inbetween import``: key drawings (SVG) → a scene, or new keys in an existing scene.

:func:`import_drawings` makes every curve's keys correspond
(:func:`~.geom.correspond.correspond`: exact refinement, closed curves aligned in start
and direction), :func:`scene_text` writes a plain, deterministic scene from them and
:func:`merge_into` replaces the keys of the imported curves in an existing scene's text,
keeping every other character as written.

Rules, in the user's words (also in ``docs/import.md``):

- Numbers are written with at most :data:`DECIMALS` decimals (trailing zeros dropped):
  a CV moves by at most ``0.5e-6·√2`` px, so the drawing stays within its 0.01 px bound.
- The canvas is whole pixels: a fractional drawing size is rounded up (with a note).
  ``timing.frames`` runs from the first key time rounded down to the last rounded up.
- Style: ``fill-opacity`` and ``stroke-opacity`` are folded into the colours
  (``#rrggbbaa``); the element's ``opacity`` too when it paints only one of fill and
  stroke (the same picture). When it paints both, it becomes the style's ``opacity``,
  which multiplies the stroke's and the fill's alpha separately: an approximation
  where the stroke overlaps the fill (SVG composites the element as a whole, so the
  drawing's fill does not show through its stroke, and the scene's does), and a
  warning says so, once per curve. The curve's style is its first key's; a later key
  carries ``style:`` with the fields that differ from it.
- ``--into``: the ``keys`` of every imported curve are replaced (the whole value, so
  comments inside it go); a new key keeps the ``tension``, ``continuity``, ``bias``,
  ``ease_in`` and ``ease_out`` of the old key at the same ``t``. The curve's own
  ``style`` stays as written; a key whose drawing differs from it carries ``style:``.
  Curves of the scene that the drawing does not have are kept; curves of the drawing
  that the scene does not have are added at the end of ``curves:``. A curve with
  ``timing_of`` takes its key times from the other curve, so its new keys carry only
  ``cvs`` (and ``style``), in that curve's key order; the drawing's key times must be
  that curve's (after the merge: the drawing's, when that curve is imported too), else
  the curve is refused by name.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from numpy.typing import NDArray

from .drawing import Curve, DrawingError, Drawings, Style
from .errors import InbetweenError, Problem
from .geom.correspond import KeyChange, correspond
from .scene.colors import parse_color

Array = NDArray[np.float64]

#: Decimals of the written numbers (CVs, widths): 1e-6 px. Far inside the 0.01 px bound,
#: and fine enough that a G1 join the drawing has (a tangent ratio) still holds at the
#: checker's default relative tolerance 1e-6 after rounding (1e-4 does not).
DECIMALS = 6
#: Key fields kept from the old key at the same time by ``--into``.
KEPT_KEY_FIELDS = ("tension", "continuity", "bias", "ease_in", "ease_out")
#: The scene's style fields, in the order they are written, with their defaults in an
#: imported scene (``stroke``, ``width`` and ``fill`` are always written).
STYLE_DEFAULTS: dict[str, Any] = {"cap": "butt", "join": "miter", "opacity": 1.0}
#: The style defaults of the scene format, for comparing with a scene's curve style.
SCENE_STYLE_DEFAULTS: dict[str, Any] = {"stroke": "#000000", "width": 1.0, "fill": None, **STYLE_DEFAULTS}
SCHEMA_URL_LESS = "scene.schema.json"
_REPO = Path(__file__).resolve().parent.parent


class SceneEditError(InbetweenError):
    """The drawings cannot be put into the scene (a curve of another kind, an unreadable scene)."""


# ----------------------------------------------------------------------- the imported curves


@dataclass(frozen=True, eq=False)
class ImportedCurve:
    """One curve's keys, made to correspond.

    Attributes
    ----------
    name : str
    closed : bool
    times : tuple of float
        Key times, increasing.
    keys : tuple of ndarray, each shape (n, 2)
        Refined cubic Bézier CVs (the same ``n`` for every key), canvas px, y down.
    styles : tuple of dict
        Each key's style as scene fields (see :func:`scene_style`).
    changes : tuple of KeyChange
        What :func:`~.geom.correspond.correspond` did to each key.
    """

    name: str
    closed: bool
    times: tuple[float, ...]
    keys: tuple[Array, ...]
    styles: tuple[dict[str, Any], ...]
    changes: tuple[KeyChange, ...]

    def summary(self) -> str:
        """``nose: 3 keys (t=0, 12, 24): segments 3, 5, 4 -> 5; key t=24 starts at u=2, reversed``."""
        times = ", ".join(fmt_number(t) for t in self.times)
        before = ", ".join(str(c.segments_before) for c in self.changes)
        n = len(self.times)
        line = f"{self.name}: {n} key{'s' if n != 1 else ''} (t={times}): segments {before} -> {self.changes[0].segments_after}"
        notes = []
        for t, change in zip(self.times, self.changes, strict=True):
            what = []
            if self.closed and change.start != 0.0:
                what.append(f"starts at u={fmt_number(change.start)}")
            if change.reversed:
                what.append("reversed")
            if what:
                notes.append(f"key t={fmt_number(t)} {', '.join(what)}")
        return line + ("; " + "; ".join(notes) if notes else "")


@dataclass(frozen=True, eq=False)
class Imported:
    """Drawings made into scene curves.

    ``width``/``height`` are the canvas in whole pixels; ``notes`` are things said about
    the conversion (a rounded canvas, a fill dropped), printed as warnings with the
    reader's.
    """

    drawings: Drawings
    curves: dict[str, ImportedCurve]
    width: int
    height: int
    notes: list[str] = field(default_factory=list)

    @property
    def times(self) -> list[float]:
        """Key times, increasing."""
        return [k.time for k in self.drawings.keys]


def fmt_number(value: float, decimals: int = DECIMALS) -> str:
    """A number as written: at most ``decimals`` decimals, no trailing zeros, no ``-0``.

    >>> fmt_number(12.0), fmt_number(0.12345678), fmt_number(-1e-7), fmt_number(2.5)
    ('12', '0.123457', '0', '2.5')
    """
    text = f"{value:.{decimals}f}"
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def _time_text(t: float) -> str:
    """A key time exactly as read (label times are short decimals)."""
    text = repr(float(t))
    return text[:-2] if text.endswith(".0") else text


def _hex(color: str, alpha: float) -> str:
    """``'#rrggbb'`` with ``alpha`` folded in as ``aa`` (dropped when opaque)."""
    a = round(min(max(alpha, 0.0), 1.0) * 255)
    return color if a == 255 else f"{color}{a:02x}"


def opacity_approximated(style: Style, closed: bool) -> bool:
    """Whether :func:`scene_style` keeps the element's ``opacity`` as the style's.

    True when the element paints both its stroke and (a closed curve) its fill with an
    ``opacity`` below 1: SVG composites stroke and fill, then applies the opacity; the
    scene's ``opacity`` multiplies each paint's alpha, so where the stroke overlaps the
    fill the two pictures differ (see the module docstring).
    """
    painted = style.stroke != "none" and style.width > 0 and style.fill != "none" and closed
    return style.opacity != 1.0 and painted


def scene_style(style: Style, closed: bool) -> dict[str, Any]:
    """A drawing's style as scene ``style`` fields (see the module docstring).

    ``stroke`` and ``fill`` are ``'#rrggbb'``, ``'#rrggbbaa'`` or ``None``; ``cap``,
    ``join`` and ``opacity`` appear only when not ``butt``, ``miter``, ``1``. The
    element's ``opacity`` is folded into the colours when it paints one of them only,
    else kept as ``opacity`` (:func:`opacity_approximated`).
    """
    stroke = None if style.stroke == "none" else style.stroke
    fill = None if style.fill == "none" or not closed else style.fill
    stroke_alpha, fill_alpha = style.stroke_opacity, style.fill_opacity
    opacity = style.opacity
    if opacity != 1.0 and not opacity_approximated(style, closed):
        stroke_alpha *= opacity
        fill_alpha *= opacity
        opacity = 1.0
    out: dict[str, Any] = {
        "stroke": None if stroke is None else _hex(stroke, stroke_alpha),
        "width": float(style.width),
        "fill": None if fill is None else _hex(fill, fill_alpha),
    }
    for name, value in (("cap", style.cap), ("join", style.join), ("opacity", float(opacity))):
        if value != STYLE_DEFAULTS[name]:
            out[name] = value
    return out


def _same(name: str, a: Any, b: Any) -> bool:
    if name in ("stroke", "fill"):
        ca = None if a is None else parse_color(str(a))
        cb = None if b is None else parse_color(str(b))
        return ca == cb
    if name in ("width", "opacity"):
        return fmt_number(float(a)) == fmt_number(float(b))
    return bool(a == b)


def style_difference(style: dict[str, Any], base: dict[str, Any]) -> dict[str, Any]:
    """The fields of ``style`` that differ from ``base`` (missing fields take the defaults)."""
    out = {}
    for name in SCENE_STYLE_DEFAULTS:
        mine = style.get(name, SCENE_STYLE_DEFAULTS[name])
        theirs = base.get(name, SCENE_STYLE_DEFAULTS[name])
        if not _same(name, mine, theirs):
            out[name] = mine
    return out


def _curve_error(key_source: str, curve: Curve, message: str) -> DrawingError:
    file = key_source.split(" layer ", 1)[0]
    return DrawingError([Problem(file, curve.line, 0, curve.element, message)])


def import_drawings(drawings: Drawings) -> Imported:
    """Make every curve's keys correspond; the canvas in whole pixels.

    Raises
    ------
    DrawingError
        A curve closed in one key and open in another.
    """
    notes: list[str] = []
    curves: dict[str, ImportedCurve] = {}
    for name in drawings.names:
        drawn = [k.curves[name] for k in drawings.keys]
        closed = drawn[0].closed
        for key, curve in zip(drawings.keys, drawn, strict=True):
            if curve.closed != closed:
                first = drawings.keys[0]
                raise _curve_error(
                    key.source,
                    curve,
                    f"curve {name!r} is {'open' if not curve.closed else 'closed'} in {key.source} but "
                    f"{'closed' if closed else 'open'} in {first.source}; a curve is closed (ends with Z) "
                    "in every key or in none",
                )
        if not closed:
            for key, curve in zip(drawings.keys, drawn, strict=True):
                if curve.style.fill != "none":
                    notes.append(
                        f"{key.source}: {curve.element}: {name!r} is an open subpath with a fill; "
                        "the scene fills closed curves only, so the fill is dropped"
                    )
        for key, curve in zip(drawings.keys, drawn, strict=True):
            if opacity_approximated(curve.style, closed):
                notes.append(
                    f"{key.source}: {curve.element}: {name!r} paints both fill and stroke with "
                    f"opacity {fmt_number(curve.style.opacity, 3)}; SVG composites them first, the scene's "
                    "opacity makes each translucent on its own, so where the stroke overlaps the fill "
                    "the fill shows through it (fold the opacity into the colours to choose)"
                )
                break  # once per curve
        try:
            result = correspond([c.cvs for c in drawn], basis="bezier", degree=3, closed=closed)
        except ValueError as err:
            raise _curve_error(
                drawings.keys[0].source, drawn[0], f"curve {name!r}: keys cannot be made to correspond: {err}"
            ) from None
        curves[name] = ImportedCurve(
            name,
            closed,
            tuple(k.time for k in drawings.keys),
            result.keys,
            tuple(scene_style(c.style, closed) for c in drawn),
            result.changes,
        )
    width = math.ceil(drawings.width - 1e-6)
    height = math.ceil(drawings.height - 1e-6)
    if (width, height) != (drawings.width, drawings.height):
        notes.append(
            f"canvas {drawings.width:g}×{drawings.height:g} px is rounded up to {width}×{height} "
            "(the scene's canvas is whole pixels; the drawing is not moved)"
        )
    return Imported(drawings, curves, width, height, notes)


# ----------------------------------------------------------------------- writing YAML / JSON


def _q(text: str) -> str:
    return json.dumps(text)


def _style_flow(style: dict[str, Any], as_json: bool) -> str:
    parts = []
    for name, value in style.items():
        if value is None:
            text = '"none"' if as_json else "none"
        elif isinstance(value, str):
            text = _q(value)
        else:
            text = fmt_number(float(value))
        parts.append(f"{_q(name) if as_json else name}: {text}")
    return "{" + ", ".join(parts) + "}"


def _cvs_flow(cvs: Array) -> str:
    return "[" + ", ".join("[" + ", ".join(fmt_number(float(v)) for v in cv) + "]" for cv in cvs) + "]"


def _key_flow(
    t: float | None, cvs: Array, style: dict[str, Any] | None, kept: dict[str, Any], as_json: bool
) -> str:
    """One key as a flow mapping; without ``t`` (``None``) for a curve with ``timing_of``."""

    def name(n: str) -> str:
        return _q(n) if as_json else n

    parts = [] if t is None else [f"{name('t')}: {_time_text(t)}"]
    parts.append(f"{name('cvs')}: {_cvs_flow(cvs)}")
    for field_name in KEPT_KEY_FIELDS:
        if field_name in kept:
            parts.append(f"{name(field_name)}: {fmt_number(float(kept[field_name]), 12)}")
    if style:
        parts.append(f"{name('style')}: {_style_flow(style, as_json)}")
    return "{" + ", ".join(parts) + "}"


def _key_lines(
    curve: ImportedCurve,
    base: dict[str, Any],
    old: dict[float, dict[str, Any]],
    as_json: bool,
    timed: bool = True,
) -> list[str]:
    """The keys of ``curve`` as flow mappings; with ``timed`` false, ``cvs`` and ``style`` only.

    A curve with ``timing_of`` takes its key times, T/C/B and easing from the other
    curve, so its keys write none of them (``timed=False``).
    """
    lines = []
    for t, cvs, style in zip(curve.times, curve.keys, curve.styles, strict=True):
        diff = style_difference(style, base)
        if not timed:
            lines.append(_key_flow(None, cvs, diff, {}, as_json))
            continue
        kept = {f: v for f, v in old.get(t, {}).items() if f in KEPT_KEY_FIELDS}
        lines.append(_key_flow(t, cvs, diff, kept, as_json))
    return lines


def _timing_times(scene: Any, name: str, imported: Imported) -> tuple[str, tuple[float, ...]]:
    """The curve whose timing ``name`` takes (``timing_of``), and its key times after the merge.

    The times are the drawing's when that curve, or a curve further along its
    ``timing_of`` chain, is imported too (its keys are replaced by the drawing's); else the
    scene's (the loader already gave ``name``'s keys those times).
    """
    curve = scene.curves[name]
    source = curve.timing_of
    other: str | None = source
    seen = {name}
    while other is not None and other not in seen and other in scene.curves:
        if other in imported.curves:
            return source, tuple(imported.times)
        seen.add(other)
        other = scene.curves[other].timing_of
    return source, tuple(float(k.t) for k in curve.keys)


def _curve_block(curve: ImportedCurve, indent: str) -> list[str]:
    """A new curve in block YAML, its name line first, every line indented by ``indent``."""
    base = curve.styles[0]
    lines = [
        f"{indent}{curve.name}:",
        f"{indent}  basis: bezier",
        f"{indent}  degree: 3",
        f"{indent}  closed: {'true' if curve.closed else 'false'}",
        f"{indent}  style: {_style_flow(base, False)}",
        f"{indent}  keys:",
    ]
    lines += [f"{indent}    - {k}" for k in _key_lines(curve, base, {}, False)]
    return lines


def _curve_json(curve: ImportedCurve) -> str:
    base = curve.styles[0]
    keys = ", ".join(_key_lines(curve, base, {}, True))
    return (
        f'{json.dumps(curve.name)}: {{"basis": "bezier", "degree": 3, "closed": '
        f'{"true" if curve.closed else "false"}, "style": {_style_flow(base, True)}, "keys": [{keys}]}}'
    )


def schema_reference(output: str | os.PathLike[str]) -> str:
    """The ``$schema`` of a written scene.

    Relative to this repository's ``schemas/`` when the output is inside it, else the
    schema's own name, ``scene.schema.json`` (``inbetween schema`` writes it).
    """
    schema = _REPO / "schemas" / "scene.schema.json"
    out = Path(os.path.abspath(output))
    if schema.is_file() and out.is_relative_to(_REPO):
        return Path(os.path.relpath(schema, out.parent)).as_posix()
    return SCHEMA_URL_LESS


def describe_sources(drawings: Drawings, files: Sequence[str | os.PathLike[str]]) -> list[str]:
    """Where each key came from, with file names only (no folders: deterministic)."""
    out = []
    for key in drawings.keys:
        source = key.source
        for f in files:
            if source == str(f) or source.startswith(f"{f} layer "):
                source = Path(f).name + source[len(str(f)) :]
                break
        out.append(f"t={_time_text(key.time)}: {source}")
    return out


def scene_text(imported: Imported, files: Sequence[str | os.PathLike[str]], fps: float, schema: str) -> str:
    """A new scene, YAML, byte-identical for the same drawings and arguments."""
    drawings = imported.drawings
    times = imported.times
    lines = [
        f"# yaml-language-server: $schema={schema}",
        "# Imported by `inbetween import` from "
        + ", ".join(sorted(dict.fromkeys(Path(f).name for f in files)))
        + "; keys:",
    ]
    lines += [f"#   {s}" for s in describe_sources(drawings, files)]
    lines += [
        "# Re-import a redrawn key without losing what was added here:",
        "#   inbetween import DRAWING.svg --into THIS.yaml --in-place",
        "inbetween: 1",
        f"canvas: {{width: {imported.width}, height: {imported.height}, background: {json.dumps(drawings.background)}}}",
        "timing:",
        f"  fps: {fmt_number(fps, 6)}",
        f"  frames: [{math.floor(times[0])}, {math.ceil(times[-1])}]",
        "curves:",
    ]
    for curve in imported.curves.values():
        lines += _curve_block(curve, "  ")
    lines.append("constraints: []")
    return "\n".join(lines) + "\n"


# ----------------------------------------------------------------------- --into


Path_ = tuple[str | int, ...]


@dataclass
class _Extents:
    """Character spans of every node of a YAML (or JSON) text, by field path."""

    nodes: dict[Path_, tuple[int, int]] = field(default_factory=dict)
    keys: dict[Path_, int] = field(default_factory=dict)
    flow: dict[Path_, bool] = field(default_factory=dict)


def _extents(text: str) -> _Extents:
    """Spans of every node, from PyYAML's parser events (no objects are constructed).

    A scalar spans its text; a flow collection its brackets; a block collection runs
    from its first child to the end of its last.
    """
    out = _Extents()
    # frames: [path, is_map, next key or index, expecting key, start, flow, last end]
    stack: list[list[Any]] = []

    def child_path() -> Path_:
        top = stack[-1]
        return tuple(top[0]) + (top[2],)

    def close_child(end: int) -> None:
        if not stack:
            return
        top = stack[-1]
        top[6] = max(top[6], end)
        if top[1]:
            top[3] = True
        else:
            top[2] += 1

    for ev in yaml.parse(text, Loader=yaml.SafeLoader):
        assert ev.start_mark is not None and ev.end_mark is not None  # the parser marks every event
        if isinstance(ev, (yaml.ScalarEvent, yaml.AliasEvent)):
            start, end = ev.start_mark.index, ev.end_mark.index
            if stack and stack[-1][1] and stack[-1][3]:
                top = stack[-1]
                top[2] = ev.value if isinstance(ev, yaml.ScalarEvent) else None
                top[3] = False
                out.keys[tuple(top[0]) + (top[2],)] = start
                continue
            path = child_path() if stack else ()
            out.nodes[path] = (start, end)
            close_child(end)
        elif isinstance(ev, (yaml.MappingStartEvent, yaml.SequenceStartEvent)):
            if stack and stack[-1][1] and stack[-1][3]:
                raise ValueError("complex mapping keys are not supported")
            path = child_path() if stack else ()
            is_map = isinstance(ev, yaml.MappingStartEvent)
            stack.append(
                [path, is_map, None if is_map else 0, True, ev.start_mark.index, bool(ev.flow_style), 0]
            )
        elif isinstance(ev, (yaml.MappingEndEvent, yaml.SequenceEndEvent)):
            path, _, _, _, start, flow, last = stack.pop()
            end = ev.end_mark.index if flow else max(last, start)
            out.nodes[tuple(path)] = (start, end)
            out.flow[tuple(path)] = flow
            close_child(end)
    return out


def _column(text: str, index: int) -> int:
    return index - (text.rfind("\n", 0, index) + 1)


def merge_into(text: str, scene: Any, file: str, imported: Imported) -> tuple[str, list[str]]:
    """Replace the imported curves' keys in a scene's text, and add new curves.

    ``text`` is the scene file ``file``, already validated into ``scene``. Returns the
    new text, in which every character outside the edited values is kept, and notes
    to print (keys dropped, curves added, keys outside the scene's frames).

    Raises
    ------
    SceneEditError
        A curve of the scene that is not an open or closed cubic Bézier like the drawing's,
        or a text this editor cannot place edits in.
    """
    as_json = file.lower().endswith(".json")
    try:
        ext = _extents(text)
    except (yaml.YAMLError, ValueError) as err:
        raise SceneEditError(f"{file}: cannot edit this file in place: {err}") from None
    notes: list[str] = []
    edits: list[tuple[int, int, str]] = []
    problems: list[Problem] = []
    from .scene.model import Style as SceneStyle

    new_curves = []
    for name, curve in imported.curves.items():
        old = scene.curves.get(name)
        if old is None:
            new_curves.append(curve)
            continue
        where = ("curves", name)
        if old.basis != "bezier" or old.spline_degree != 3 or old.closed != curve.closed:
            kind = f"{'a closed' if old.closed else 'an open'} {old.basis} of degree {old.spline_degree}"
            line, column = _line_col(text, ext.keys.get(where, 0))
            problems.append(
                Problem(
                    file,
                    line,
                    column,
                    ".".join(map(str, where)),
                    f"is {kind}; the drawing's {name!r} is {'a closed' if curve.closed else 'an open'} "
                    "cubic Bézier: rename one of them, or make the scene's curve match",
                )
            )
            continue
        timed = old.timing_of is None
        if not timed:
            source, wanted = _timing_times(scene, name, imported)
            if tuple(curve.times) != wanted:
                line, column = _line_col(text, ext.keys.get(where + ("timing_of",), ext.keys.get(where, 0)))
                problems.append(
                    Problem(
                        file,
                        line,
                        column,
                        f"curves.{name}.timing_of",
                        f"{name!r} takes its key times from {source!r} (timing_of), "
                        f"t={', '.join(_time_text(t) for t in wanted)}, but the drawing has it at "
                        f"t={', '.join(_time_text(t) for t in curve.times)}: draw it at the same times, "
                        "or remove timing_of",
                    )
                )
                continue
        span = ext.nodes.get(where + ("keys",))
        if span is None:
            raise SceneEditError(f"{file}: no position for curves.{name}.keys")
        style_model = old.style if isinstance(old.style, SceneStyle) else SceneStyle()
        base = {k: getattr(style_model, k) for k in SCENE_STYLE_DEFAULTS if hasattr(style_model, k)}
        previous = {
            k.t: {f: getattr(k, f) for f in KEPT_KEY_FIELDS if getattr(k, f) != 0.0} for k in old.keys
        }
        dropped = [k.t for k in old.keys if k.t not in curve.times]
        if dropped:
            notes.append(
                f"{name}: keys at t={', '.join(_time_text(t) for t in dropped)} are not in the drawing and are replaced"
            )
        lines = _key_lines(curve, base, previous, as_json, timed)
        start, end = span
        if ext.flow[where + ("keys",)]:
            new = "[" + ", ".join(lines) + "]"
        else:
            pad = "\n" + " " * _column(text, start)
            new = pad.join("- " + k for k in lines)
        edits.append((start, end, new))
    if problems:
        raise DrawingError(problems)
    if new_curves:
        span = ext.nodes.get(("curves",))
        if span is None:
            raise SceneEditError(f"{file}: no position for curves")
        start, end = span
        if ext.flow[("curves",)]:
            close = text.rindex("}", start, end)
            at = len(text[:close].rstrip())
            new = "".join(", " + _curve_json(c) for c in new_curves)
            edits.append((at, at, new))
        else:
            first = next(iter(scene.curves))
            indent = " " * _column(text, ext.keys[("curves", first)])
            newline = text.find("\n", end)
            at = len(text) if newline < 0 else newline
            block = [line for c in new_curves for line in _curve_block(c, indent)]
            edits.append((at, at, "\n" + "\n".join(block)))
        notes.append(
            f"added curve{'s' if len(new_curves) != 1 else ''} {', '.join(c.name for c in new_curves)}"
        )
    lo, hi = scene.timing.frames
    outside = [t for t in imported.times if t < lo or t > hi]
    if outside:
        notes.append(
            f"keys at t={', '.join(_time_text(t) for t in outside)} are outside the scene's frames {lo}..{hi}; "
            "timing is kept as written"
        )
    out = text
    for start, end, new in sorted(edits, reverse=True):
        out = out[:start] + new + out[end:]
    return out, notes


def _line_col(text: str, index: int) -> tuple[int, int]:
    line = text.count("\n", 0, index) + 1
    return line, _column(text, index) + 1
