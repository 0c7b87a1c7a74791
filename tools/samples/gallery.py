"""A gallery of every spatial basis, one per cell of a 3 × 3 grid.

Together they use all six interpolation methods (read left to right, top to bottom):
  bolt    bezier degree 1 (a polyline written as Bézier)   step: flickers every 6 frames
  rope    bezier degree 2, open                            linear: flaps through straight
  blob    bezier degree 5, closed (drawn flattened)         catmull-rom: morphs and loops
  blade   bspline, default clamped knots                    natural, zero-velocity ends
  worm    bspline, knots: uniform (ends not interpolated)   tcb with tension and bias
  fin     bspline, explicit knot vector (triple knot: tip)  clamped: holds without overshoot
  flower  bspline, closed: true (periodic)                  linear with ease_in/ease_out
  stars   polyline, closed, translucent #rrggbbaa fills     catmull-rom, keys at t = 7.5 n
  spring  polyline, open, 3D CVs [x, y, z] (drawn in x-y)   natural
Curves have different key times from each other.

No constraints.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .shapes import Array
from .text import Key, curve_lines, key, scene_text

SNAP = False
CELL_W, CELL_H = 320, 180
FIELDS = [
    "inbetween: 1",
    'canvas: {width: 960, height: 540, background: "#fbfaf6"}',
    "timing: {fps: 24, frames: [0, 48], on: 1}",
    "interpolation: {method: catmull-rom, ends: natural}",
]


def cell(col: int, row: int, points: Array) -> Array:
    """Move cell-local points (x, y[, z]) into cell ``(col, row)`` of the 3 × 3 grid."""
    out = np.array(points, dtype=np.float64)
    out[:, 0] += col * CELL_W
    out[:, 1] += row * CELL_H
    return out


def keys(items: Sequence[tuple[float, Array, str]]) -> list[Key]:
    """Keys with the CVs rounded to thousandths."""
    return [key(t, np.round(cvs, 3), extra) for t, cvs, extra in items]


def zigzag(seed: int) -> Array:
    """A jagged 7-point bolt across cell 1."""
    rng = np.random.default_rng(seed)
    x = np.linspace(50, 270, 7) + rng.uniform(-10, 10, 7) * [0, 1, 1, 1, 1, 1, 0]
    y = np.where(np.arange(7) % 2 == 0, 60.0, 120.0) + rng.uniform(-22, 22, 7)
    return cell(0, 0, np.c_[x, y])


def wave(sign: float) -> Array:
    """A quadratic-Bézier rope: joints on the centre line, controls alternately up/down."""
    x = np.linspace(40, 280, 9)
    y = 90 + sign * np.array([0, -55, 0, 55, 0, -55, 0, 55, 0])
    return cell(1, 0, np.c_[x, y])


def blob(radii: Sequence[float], turn: float) -> Array:
    """A closed degree-5 Bézier (2 segments): joints halfway between their neighbours (G1)."""
    ang = np.radians(np.arange(8) * 45.0 + 22.5 + turn)
    ring = np.c_[np.cos(ang), np.sin(ang)] * np.asarray(radii)[:, None] * [1.25, 1.0]
    free = ring + [160, 90]
    top, bottom = free[:4], free[4:]
    joint0 = (free[7] + free[0]) / 2
    joint5 = (free[3] + free[4]) / 2
    return cell(2, 0, np.vstack([joint0, top, joint5, bottom]))


def blade(sway: float) -> Array:
    """A clamped cubic B-spline blade of grass rooted at the bottom of cell 4."""
    h = np.linspace(0, 1, 6)
    x = 160 + sway * h**1.6
    y = 172 - 150 * h + 12 * (abs(sway) / 70) * h**2
    return cell(0, 1, np.c_[x, y])


def worm(phase: float, shift: float) -> Array:
    """A uniform-knot cubic B-spline: a travelling wave along 10 CVs."""
    i = np.arange(10)
    x = np.linspace(40, 250, 10) + shift
    y = 90 + 34 * np.sin(phase - 0.9 * i)
    return cell(1, 1, np.c_[x, y])


def fin(peak_x: float, peak_y: float) -> Array:
    """A shark fin: 9 CVs, knots [0,0,0,0,1,2,2,2,3,4,4,4,4]; the triple knot is the tip."""
    pts = np.array(
        [[-110, 150], [-80, 150], [-55, 146], [-28, 112], [0, 0], [8, 60], [28, 132], [62, 150], [96, 150]],
        dtype=np.float64,
    )
    pts[4, 1] = peak_y
    pts[:, 0] += peak_x
    return cell(2, 1, pts)


def flower(turn: float) -> Array:
    """A periodic cubic B-spline with 10 CVs on alternating radii."""
    ang = np.radians(np.arange(10) * 36.0 - 90.0 + turn)
    rad = np.where(np.arange(10) % 2 == 0, 86.0, 34.0)
    return cell(0, 2, np.c_[160 + rad * np.cos(ang), 90 + rad * np.sin(ang)])


def star(cx: float, turn: float, points: int = 5) -> Array:
    """A closed-polyline star."""
    ang = np.radians(np.arange(2 * points) * 180.0 / points - 90.0 + turn)
    rad = np.where(np.arange(2 * points) % 2 == 0, 70.0, 30.0)
    return cell(1, 2, np.c_[cx + rad * np.cos(ang), 90 + rad * np.sin(ang)])


def spring(length: float, turn: float) -> Array:
    """A helix as a 3D open polyline [x, y, z]: 5 coils hanging from the top of cell 9."""
    theta = np.linspace(0, 10 * np.pi, 61)
    a = theta + np.radians(turn)
    x = 160 + 28 * np.cos(a)
    z = 28 * np.sin(a)
    y = 16 + length * theta / theta[-1]
    return cell(2, 2, np.c_[x, y, z])


def text() -> str:
    """The scene, after its opening comment."""
    # a frame and the cell borders as one path (some edges are traced twice)
    grid = [[0, 0], [960, 0], [960, 540], [0, 540], [0, 180], [960, 180], [960, 360], [0, 360], [0, 540]]
    grid += [[320, 540], [320, 0], [640, 0], [640, 540]]
    shapes = [
        [62, 62, 62, 62, 62, 62, 62, 62],
        [96, 36, 96, 36, 96, 36, 96, 36],
        [78, 78, 24, 78, 78, 78, 24, 78],
        [62, 62, 62, 62, 62, 62, 62, 62],
    ]
    tcb = ["", ", tension: 0.3", ", tension: -0.2, bias: 0.3", ", tension: 0.3", ""]
    curves = [
        curve_lines(
            "grid",
            ["basis: polyline", 'style: {stroke: "#e4e1d8", width: 2}'],
            keys([(0, np.array(grid, dtype=np.float64), "")]),
            comment="the cell borders: one open polyline with a single key (static)",
        ),
        curve_lines(
            "bolt",
            [
                "basis: bezier",
                "degree: 1",
                'style: {stroke: "#e0a000", width: 4}',
                "interpolation: {method: step}",
            ],
            keys([(t, zigzag(k), "") for k, t in enumerate(range(0, 48, 6))] + [(48, zigzag(0), "")]),
            comment="step: each key is held until the next",
        ),
        curve_lines(
            "rope",
            [
                "basis: bezier",
                "degree: 2",
                "style: {stroke: steelblue, width: 4}",
                "interpolation: {method: linear}",
            ],
            keys([(0, wave(1), ""), (24, wave(-1), ""), (48, wave(1), "")]),
            comment="linear: straight lines in time, so the rope is straight half-way between keys",
        ),
        curve_lines(
            "blob",
            [
                "basis: bezier",
                "degree: 5",
                "closed: true",
                'style: {stroke: "#6a2c70", width: 3, fill: orchid}',
            ],
            keys(
                [
                    (t, blob(r, a), "")
                    for t, r, a in zip([0, 16, 32, 48], shapes, [0, 0, 22.5, 0], strict=True)
                ]
            ),
            comment="a degree-5 Bézier: no exact cubic form, so each frame is flattened to lines",
        ),
        curve_lines(
            "blade",
            [
                "basis: bspline",
                "style: {stroke: seagreen, width: 6}",
                "interpolation: {method: natural, ends: zero-velocity}",
            ],
            keys(
                [
                    (0, blade(0), ""),
                    (10, blade(70), ""),
                    (22, blade(-20), ""),
                    (34, blade(-70), ""),
                    (48, blade(0), ""),
                ]
            ),
            comment="natural cubic spline through all keys, starting and ending at rest",
        ),
        curve_lines(
            "worm",
            [
                "basis: bspline",
                "knots: uniform",
                'style: {stroke: "#b5487a", width: 12}',
                "interpolation: {method: tcb}",
            ],
            keys([(12 * k, worm(np.pi / 2 * k, 5 * k), tcb[k]) for k in range(5)]),
            comment="uniform knots: the curve starts and ends between its first and last CVs",
        ),
        curve_lines(
            "fin",
            [
                "basis: bspline",
                "knots: [0, 0, 0, 0, 1, 2, 2, 2, 3, 4, 4, 4, 4]",
                'style: {stroke: "#3d5a73", width: 4}',
                "interpolation: {method: clamped}",
            ],
            keys(
                [
                    (0, fin(130, 40), ""),
                    (14, fin(196, 30), ""),
                    (30, fin(196, 30), ""),
                    (48, fin(130, 40), ""),
                ]
            ),
            comment="clamped: non-overshooting tangents, so the equal keys at t=14 and t=30 are a true\n"
            "hold and the fin never swims past either end (nonlinear in the data)",
        ),
        curve_lines(
            "flower",
            [
                "basis: bspline",
                "closed: true",
                "style: {stroke: royalblue, width: 3, fill: lightskyblue}",
                "interpolation: {method: linear}",
            ],
            keys(
                [
                    (0, flower(0), ", ease_out: 0.8"),
                    (24, flower(36), ", ease_in: 0.8, ease_out: 0.8"),
                    (48, flower(72), ", ease_in: 0.8"),
                ]
            ),
            comment="linear between a star and the same star turned by 36°: round half-way; the eases\n"
            "make it linger at the keys",
        ),
        curve_lines(
            "star_a",
            ["basis: polyline", "closed: true", 'style: {stroke: "#c25400", width: 2, fill: "#ff8c0080"}'],
            keys([(7.5 * k, star(130, 12 * k), "") for k in range(7)] + [(48, star(130, 76.8), "")]),
            comment="turns clockwise; keys every 7.5 frames",
        ),
        curve_lines(
            "star_b",
            ["basis: polyline", "closed: true", 'style: {stroke: "#1d5fa8", width: 2, fill: "#1e90ff80"}'],
            keys([(12 * k, star(190, -18 * k), "") for k in range(5)]),
            comment="turns the other way; keys every 12 frames",
        ),
        curve_lines(
            "spring",
            ["basis: polyline", 'style: {stroke: "#555555", width: 2}', "interpolation: {method: natural}"],
            keys([(12 * k, spring(ln, 45 * k), "") for k, ln in enumerate([100, 150, 110, 150, 100])]),
            comment="3D CVs: the helix turns about its axis (z is carried, the drawing is the x-y view)",
        ),
    ]
    return scene_text(curves, [], fields=FIELDS)
