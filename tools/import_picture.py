"""Make docs/import.md's picture, ``docs/images/import-correspondence.png``.

Two keys of one closed curve: a circle drawn as 4 cubics starting at the right,
clockwise (on screen), and a squarish blob drawn as 6 cubics starting at the lower
left, the other way round. Each panel shows both keys (grey, with their CVs), and the
inbetween at the middle time (t = 1/2, linear in the CVs) in red:

- left, *index matching*: key 0 refined naively (its first two segments split in
  half, 4 + 2 = 6) and CV ``i`` paired with CV ``i``: the inbetween twists;
- right, :func:`inbetween_cli.geom.correspond.correspond`: exact refinement where the
  other key has joints, start and direction aligned: the inbetween stays a blob.

Run from the repository root::

    .venv/bin/python tools/import_picture.py
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from inbetween_cli.geom.basis import CurveBasis
from inbetween_cli.geom.correspond import correspond
from inbetween_cli.geom.refine import bezier_refine_matrix

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "docs" / "images" / "import-correspondence.png"
PANEL, PAD, SCALE = 300, 10, 2  # drawn at 2× then halved: smooth lines without a library


def circle(
    n: int, start: float, radius: tuple[float, float], ccw: bool, centre: tuple[float, float]
) -> np.ndarray:
    """A closed cubic Bézier ellipse of ``n`` segments from angle ``start`` (degrees, y down)."""
    k = 4.0 / 3.0 * math.tan(math.pi / (2 * n))
    sign = -1.0 if ccw else 1.0
    cvs = []
    for i in range(n):
        a0 = math.radians(start) + sign * 2 * math.pi * i / n
        a1 = a0 + sign * 2 * math.pi / n
        p0 = np.array([radius[0] * math.cos(a0), radius[1] * math.sin(a0)])
        p3 = np.array([radius[0] * math.cos(a1), radius[1] * math.sin(a1)])
        d0 = sign * np.array([-radius[0] * math.sin(a0), radius[1] * math.cos(a0)])
        d1 = sign * np.array([-radius[0] * math.sin(a1), radius[1] * math.cos(a1)])
        cvs += [p0, p0 + k * d0, p3 - k * d1]
    return np.array(cvs) + np.array(centre)


def naive(key: np.ndarray, segments: int) -> np.ndarray:
    """Split the first segments in half until the key has ``segments``: no alignment."""
    extra = segments - key.shape[0] // 3
    return bezier_refine_matrix(3, key.shape[0], True, {i: [0.5] for i in range(extra)}) @ key


def draw_panel(draw: ImageDraw.ImageDraw, x0: float, keys: list[np.ndarray], title: str) -> None:
    """Both keys in grey with their CVs (the start filled), the inbetween at t = 1/2 in red."""

    def xy(p: np.ndarray) -> tuple[float, float]:
        return (SCALE * (x0 + p[0]), SCALE * (PAD + 24 + p[1]))

    def curve(cvs: np.ndarray, colour: str, width: int) -> None:
        basis = CurveBasis("bezier", 3, cvs.shape[0], True, None)
        pts = basis.at(np.linspace(0.0, basis.segments, 400)) @ cvs
        draw.line([xy(p) for p in pts] + [xy(pts[0])], fill=colour, width=width * SCALE)

    for key, colour in zip(keys, ("#9a9a9a", "#9a9a9a"), strict=True):
        curve(key, colour, 2)
        for i, p in enumerate(key):
            r = (5 if i == 0 else 3) * SCALE
            x, y = xy(p)
            fill = "#222222" if i == 0 else ("#9a9a9a" if i % 3 == 0 else "#ffffff")
            draw.ellipse([x - r, y - r, x + r, y + r], fill=fill, outline="#555555", width=SCALE)
    curve(0.5 * keys[0] + 0.5 * keys[1], "#d0342c", 3)
    draw.text((SCALE * (x0 + 8), SCALE * PAD), title, fill="#222222", font_size=13 * SCALE)


def main() -> None:
    """Draw the two panels and write the PNG."""
    key0 = circle(4, 0.0, (95.0, 95.0), ccw=False, centre=(150.0, 130.0))
    key1 = circle(6, 150.0, (120.0, 75.0), ccw=True, centre=(150.0, 130.0))
    result = correspond([key0, key1], basis="bezier", degree=3, closed=True)
    image = Image.new("RGB", (SCALE * (2 * PANEL + 3 * PAD), SCALE * (PANEL - 20)), "#ffffff")
    draw = ImageDraw.Draw(image)
    draw_panel(draw, PAD, [naive(key0, 6), key1], "index matching: the inbetween twists")
    draw_panel(draw, 2 * PAD + PANEL, list(result.keys), "correspond: refined, start and direction aligned")
    image = image.resize((image.width // SCALE, image.height // SCALE), Image.Resampling.LANCZOS)
    OUT.parent.mkdir(parents=True, exist_ok=True)
    image.save(OUT, optimize=True)
    print(f"wrote {OUT.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
