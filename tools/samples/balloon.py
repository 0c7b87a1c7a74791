"""A balloon blown up on its string: an animated surface (thesis §7.5); run `inbetween surfaces` on it.

The balloon is a tensor-product Bézier surface: 7 rows along u (cubic, two segments,
from the knot at the bottom pole to the top pole) of 12 CVs along v (a closed cubic
circle in a horizontal x-z plane; y up, as glTF viewers show it). Three keys, TCB with
bias 0.3 at t=24 on the balloon and on the curves tied to it: deflated, round, then
full and leaning. `inbetween surfaces samples/balloon.yaml -o balloon` writes
frame_NNNN.obj and surfaces.json: the area and enclosed volume per frame (measured:
not linear maps), and three ties. The `string` starts at the knot (a point of the
surface at (u, v) = (0, 0)) and the `equator` ribbon is the iso-line u = 1, both on
the balloon's timing: guaranteed. The `band` is the iso-line u = 0.5 in every key
but interpolated linearly: it holds at the keys and leaves the surface between them
(violated). The 2D frames draw the curves and the balloon's wireframe of iso-lines
(style.wireframe: 3 per segment along u, 2 along v) projected onto x-y: upside down,
as y is up here.

No constraints between curves.
"""

from __future__ import annotations

import numpy as np

from .text import curve_lines, cvs_text, fmt_num, key, scene_text

SNAP = False
KAPPA = 4.0 / 3.0 * np.tan(np.pi / 8)
#: t → (knot x, knot y, radius, height, lean in x of the top)
KEYS = {
    0: (320.0, 120.0, 18.0, 40.0, 0.0),
    24: (320.0, 120.0, 60.0, 130.0, 6.0),
    48: (330.0, 130.0, 78.0, 170.0, 24.0),
}
#: Rows along u: (radius as a fraction of R, height as a fraction of H)
PROFILE = ((0.0, 0.0), (0.45, 0.02), (1.0, 0.25), (1.0, 0.5), (1.0, 0.75), (0.55, 1.0), (0.0, 1.0))
EXTRA = {24: ", bias: 0.3"}


def circle(radius: float) -> np.ndarray:
    """12 CVs of a closed cubic Bézier circle of ``radius`` in the x-z plane, centred at 0."""
    out = []
    for j in range(4):
        a0, a1 = np.pi / 2 * j, np.pi / 2 * (j + 1)
        p0, p1 = np.array([np.cos(a0), 0.0, np.sin(a0)]), np.array([np.cos(a1), 0.0, np.sin(a1)])
        t0, t1 = np.array([-np.sin(a0), 0.0, np.cos(a0)]), np.array([-np.sin(a1), 0.0, np.cos(a1)])
        out += [p0, p0 + KAPPA * t0, p1 - KAPPA * t1]
    return np.array(out) * radius


def grid(x: float, y: float, radius: float, height: float, lean: float) -> np.ndarray:
    """The balloon's 7 × 12 CVs, at three decimals (so the curves tied to it match exactly)."""
    rows = [circle(f * radius) + [x + lean * h, y + h * height, 0.0] for f, h in PROFILE]
    return np.round(np.array(rows), 3)


def band(cvs: np.ndarray) -> np.ndarray:
    """The iso-line u = 0.5: the cubic Bernstein weights at 1/2 of rows 0..3."""
    return np.einsum("r,rcd->cd", np.array([1, 3, 3, 1]) / 8.0, cvs[:4])


def string(cvs: np.ndarray, x: float, y: float) -> np.ndarray:
    """A cubic from the knot (the bottom pole) down to the hand, swinging a little."""
    knot = cvs[0, 0]
    hand = np.array([300.0, y - 110.0, 20.0])
    return np.array([knot, knot + [0.0, -30.0, 0.0], hand + [x - 300.0, 40.0, 0.0], hand])


def grid_lines(cvs: np.ndarray) -> str:
    """A CV grid as one YAML flow list of rows."""
    return "[" + ", ".join(cvs_text(row) for row in cvs) + "]"


def text() -> str:
    """The scene, after its opening comment."""
    grids = {t: grid(*p) for t, p in KEYS.items()}
    strings = [key(t, string(g, KEYS[t][0], KEYS[t][1]), EXTRA.get(t, "")) for t, g in grids.items()]
    equators = [key(t, g[3], EXTRA.get(t, "")) for t, g in grids.items()]
    bands = [key(t, band(g), exact=tuple(range(12))) for t, g in grids.items()]
    curves = [
        curve_lines("string", ['style: {stroke: "#555555", width: 1.5}'], strings),
        curve_lines("equator", ["closed: true", 'style: {stroke: "#c0392b", width: 3}'], equators),
        curve_lines(
            "band",
            ["closed: true", "interpolation: {method: linear}", 'style: {stroke: "#2e86c1", width: 2}'],
            bands,
        ),
    ]
    lines = [
        "surfaces:",
        "  balloon:",
        "    closed: [false, true]",
        '    style: {color: "#e74c3c", width: 0.75, wireframe: [3, 2]}',
        "    keys:",
    ]
    for t, g in grids.items():
        lines.append(f"      - {{t: {fmt_num(t)}, cvs: {grid_lines(g)}{EXTRA.get(t, '')}}}")
    lines += [
        "    constraints:",
        "      - {kind: point, name: string-on-knot, uv: [0, 0], curve: string, at: start}",
        "      - {kind: iso, name: equator-on-balloon, u: 1, curve: equator}",
        "      - {kind: iso, name: band-on-balloon, u: 0.5, curve: band}",
    ]
    return scene_text(curves, []) + "\n".join(lines) + "\n"
