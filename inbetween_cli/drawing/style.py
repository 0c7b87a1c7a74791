"""SVG style properties: presentation attributes, ``style=``, inheritance, colours and lengths."""

from __future__ import annotations

import colorsys
import math
import re
from dataclasses import dataclass, field

from ..scene.colors import CSS_NAMES

#: Inherited properties the import reads, with their initial values.
INHERITED: dict[str, str] = {
    "fill": "black",
    "stroke": "none",
    "stroke-width": "1",
    "fill-opacity": "1",
    "stroke-opacity": "1",
    "stroke-linecap": "butt",
    "stroke-linejoin": "miter",
    "color": "black",
    "visibility": "visible",
    "stroke-dasharray": "none",
    "marker-start": "none",
    "marker-mid": "none",
    "marker-end": "none",
}
#: Properties that are not inherited but matter here.
OWN = ("opacity", "display", "clip-path", "mask", "filter")
PROPERTIES = frozenset(INHERITED) | frozenset(OWN) | {"marker"}

_PX = {
    "": 1.0,
    "px": 1.0,
    "in": 96.0,
    "cm": 96.0 / 2.54,
    "mm": 96.0 / 25.4,
    "pt": 96.0 / 72.0,
    "pc": 16.0,
    "q": 96.0 / 101.6,
}


def declarations(attrib: dict[str, str]) -> dict[str, str]:
    """The element's declared properties: presentation attributes, then ``style=`` over them."""
    out = {k: v.strip() for k, v in attrib.items() if k in PROPERTIES}
    for item in attrib.get("style", "").split(";"):
        name, sep, value = item.partition(":")
        name = name.strip().lower()
        if sep and name in PROPERTIES:
            out[name] = value.replace("!important", "").strip()
    if "marker" in out:  # shorthand
        for m in ("marker-start", "marker-mid", "marker-end"):
            out.setdefault(m, out["marker"])
    return out


@dataclass
class Cascade:
    """Computed values passed down the tree: inherited properties and the opacity product."""

    values: dict[str, str] = field(default_factory=lambda: dict(INHERITED))
    opacity: float = 1.0

    def child(self, declared: dict[str, str]) -> Cascade:
        """The cascade for a child element with these declarations."""
        values = dict(self.values)
        for name in INHERITED:
            if name in declared and declared[name] != "inherit":
                values[name] = declared[name]
        opacity = self.opacity
        if "opacity" in declared:
            own = parse_fraction(declared["opacity"])
            if own is not None:
                opacity *= own
        return Cascade(values, opacity)


def parse_fraction(text: str) -> float | None:
    """An opacity: a number or a percentage, clamped to [0, 1]; ``None`` if not one."""
    text = text.strip()
    try:
        value = float(text[:-1]) / 100.0 if text.endswith("%") else float(text)
    except ValueError:
        return None
    if not math.isfinite(value):
        return None
    return min(1.0, max(0.0, value))


_HEX = re.compile(r"#([0-9a-f]{3,4}|[0-9a-f]{6}|[0-9a-f]{8})")
_NUM = r"\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:e[-+]?\d+)?%?)\s*"
_FUNC = re.compile(
    r"(rgba?|hsla?)\(" + _NUM + r"[,\s]" + _NUM + r"[,\s]" + _NUM + r"(?:[,/]" + _NUM + r")?\)"
)


def _channel(text: str) -> float:
    """An rgb() channel 0..255 (number or percentage), clamped."""
    value = float(text[:-1]) * 2.55 if text.endswith("%") else float(text)
    return min(255.0, max(0.0, value))


def parse_color(text: str) -> tuple[str, float] | None:
    """A CSS/SVG colour as ``('#rrggbb', alpha)``, ``('none', 0)`` for none/transparent.

    Accepted: ``#rgb``, ``#rgba``, ``#rrggbb``, ``#rrggbbaa``, ``rgb()``/``rgba()`` (numbers
    or percentages), ``hsl()``/``hsla()``, the CSS names. ``None`` if not a colour.
    """
    value = re.sub(r"\s*icc-color\(.*\)\s*$", "", text.strip().lower())
    if value in ("none", "transparent"):
        return "none", 0.0
    value = CSS_NAMES.get(value, value)
    match = _HEX.fullmatch(value)
    if match:
        digits = match.group(1)
        if len(digits) <= 4:
            digits = "".join(c * 2 for c in digits)
        alpha = int(digits[6:8], 16) / 255.0 if len(digits) == 8 else 1.0
        return "#" + digits[:6], alpha
    match = _FUNC.fullmatch(value)
    if not match:
        return None
    kind, a, b, c, alpha_text = match.groups()
    parsed = 1.0 if alpha_text is None else parse_fraction(alpha_text)
    if parsed is None:
        return None
    alpha = parsed
    try:
        if kind.startswith("rgb"):
            r, g, bl = (round(_channel(v)) for v in (a, b, c))
        else:
            hue = (float(a) / 360.0) % 1.0
            sat = min(1.0, max(0.0, float(b.rstrip("%")) / 100.0))
            light = min(1.0, max(0.0, float(c.rstrip("%")) / 100.0))
            r, g, bl = (round(v * 255) for v in colorsys.hls_to_rgb(hue, light, sat))
    except ValueError:
        return None
    return f"#{r:02x}{g:02x}{bl:02x}", alpha


_LENGTH = re.compile(r"([-+]?(?:\d+\.?\d*|\.\d+)(?:e[-+]?\d+)?)(px|in|cm|mm|pt|pc|q|em|ex|%)?")


def parse_length(text: str, reference: float, font_size: float = 16.0) -> float | None:
    """A length in px (96 per inch); percentages of ``reference``; ``None`` if not a length."""
    match = _LENGTH.fullmatch(text.strip().lower())
    if not match:
        return None
    amount, units = float(match.group(1)), match.group(2) or ""
    if not math.isfinite(amount):
        return None
    if units == "%":
        return amount / 100.0 * reference
    if units == "em":
        return amount * font_size
    if units == "ex":
        return amount * font_size / 2.0
    return amount * _PX[units]


def parse_numbers(text: str) -> list[float] | None:
    """A list of numbers separated by commas and/or whitespace (``points=``); ``None`` if bad."""
    parts = [p for p in re.split(r"[\s,]+|(?<=[0-9.])(?=-)", text.strip()) if p]
    try:
        out = [float(p) for p in parts]
    except ValueError:
        return None
    return out if all(math.isfinite(v) for v in out) else None
