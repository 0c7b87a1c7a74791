"""A ball bouncing on a floor (§7.1): above the floor and its area kept by --repair.

The ball is a periodic cubic B-spline (closed: true, 8 CVs), method tcb, keyed at its
apexes (t=0, 24, 48: round, each lower than the one before) and where it lands (t=12,
36: on the floor, squashed). Every key is an ellipse of the same area (squashed by sy
in y, stretched by 1/sy in x: squash and stretch keeps the volume) with its lowest point
on or above the floor. Between the keys neither holds: the inbetweens of a squashed and a
round ellipse are wider and taller than the area allows (up to about 2 % too big), and
the smooth path through apexes of different heights carries the ball through the floor
just before or after it lands. The floor, static, is pinned at both ends (points whose
matrix maps every point onto the end: guaranteed), so that repair moves the ball, not
the floor.

Expected verdicts: floor-left and floor-right guaranteed; ball-above-floor violated and
ball-area violated (the linear criterion: an inequality and an area are not kept by
interpolation). With --repair both are repaired together (the least change of each
frame's ball CVs lifts it out of the floor and gives back its area) and the floor's ends
stay where they are. Compare bouncing-ball.yaml.
"""

from __future__ import annotations

import numpy as np

from inbetween_cli.geom.basis import CurveBasis

from .shapes import Array
from .text import curve_lines, key, scene_text

SNAP = False
BALL_R = 28.0
FLOOR_Y = 290.0
WIDTH = 480.0
RHO = BALL_R / 0.9019  # CV radius of a periodic cubic B-spline octagon of radius BALL_R
#: (t, centre x, bottom y or None for on the floor, squash sy).
BOUNCE: list[tuple[float, float, float | None, float]] = [
    (0, 50, 64, 1.0),
    (10, 140, None, 1.0),
    (12, 156, None, 0.7),
    (14, 172, None, 1.0),
    (24, 250, 200, 1.0),
    (34, 316, None, 1.0),
    (36, 330, None, 0.8),
    (38, 344, None, 1.0),
    (48, 410, 236, 1.0),
]
FIELDS = [
    "inbetween: 1",
    'canvas: {width: 480, height: 320, background: "#f6f1e7"}',
    "timing: {fps: 24, frames: [0, 48], on: 1}",
    "interpolation: {method: tcb, ends: natural}",
]


def ball_cvs(x: float, bottom: float | None, sy: float) -> Array:
    """8 CVs of the ball, to three decimals, its lowest point at ``bottom`` (or just on the floor).

    An ellipse squashed by ``sy`` (area kept), raised by the thousandths rounding took
    below ``bottom``.
    """
    bottom = FLOOR_Y if bottom is None else bottom
    ang = np.radians(np.arange(8) * 45.0 + 22.5)
    cy = bottom - sy * BALL_R
    cvs = np.round(np.c_[x + RHO / sy * np.cos(ang), cy + RHO * sy * np.sin(ang)], 3)
    low = float((CurveBasis("bspline", 3, 8, True).at(np.linspace(0, 8, 8 * 256 + 1)) @ cvs)[:, 1].max())
    lift = float(np.ceil(max(low - bottom, 0.0) * 1000)) / 1000
    out: Array = cvs - np.array([0.0, lift])
    return out


def text() -> str:
    """The scene, after its opening comment."""
    floor = np.array([[0.0, FLOOR_Y], [WIDTH, FLOOR_Y]])
    return scene_text(
        [
            curve_lines(
                "floor",
                ["basis: polyline", 'style: {stroke: "#3a3a3a", width: 4}'],
                [key(0, floor)],
            ),
            curve_lines(
                "ball",
                [
                    "basis: bspline",
                    "degree: 3",
                    "closed: true",
                    'style: {stroke: "#7a1f12", width: 3, fill: tomato}',
                ],
                [key(t, ball_cvs(x, bottom, sy)) for t, x, bottom, sy in BOUNCE],
            ),
        ],
        [
            "{name: floor-left, kind: point, a: {curve: floor, at: start}, b: {curve: floor, at: start}, "
            f"transform: {{matrix: [[0, 0, 0], [0, 0, {FLOOR_Y:g}], [0, 0, 1]]}}}}",
            "{name: floor-right, kind: point, a: {curve: floor, at: end}, b: {curve: floor, at: end}, "
            f"transform: {{matrix: [[0, 0, {WIDTH:g}], [0, 0, {FLOOR_Y:g}], [0, 0, 1]]}}}}",
            "{name: ball-above-floor, kind: above, curve: ball, of: floor}",
            "{name: ball-area, kind: area, curve: ball}",
        ],
        fields=FIELDS,
    )
