"""A bouncing ball: launched from the floor, three bounces, then a roll to rest.

- ball: a periodic cubic B-spline (closed: true), 8 CVs, method tcb. Each touch-down
  is three keys about a frame apart (touch, squash, leave; some at non-integer
  times); touch and leave keys have continuity -1, a corner in the trajectory: the
  bounce. Every key is an axis-aligned ellipse and the method is linear, so every
  inbetween is one too. The first apex eases in and out (hang time), the last key
  eases in fully (comes to rest).
- shadow: a closed quadratic Bézier with a translucent #rrggbbaa fill, method
  natural with zero-velocity ends, keyed only at apexes and touch-downs.
- burst: a closed polyline impact star, #rrggbbaa fill, method step (pops on and off).
- floor: an open polyline with a single key (static).

No constraints.
"""

from __future__ import annotations

import numpy as np

from .shapes import Array
from .text import curve_lines, key, scene_text

SNAP = False
BALL_R = 36.0
FLOOR_Y = 420.0
RHO = BALL_R / 0.9019  # CV radius of a periodic cubic B-spline octagon of radius BALL_R
#: Touch and leave keys have continuity -1: a corner in every CV's trajectory, the
#: bounce (Kochanek & Bartels 1984 use the same trick).
CORNER = ", continuity: -1"
#: (t, centre x, bottom y or None for on the floor, squash sy, extra key fields).
BOUNCE: list[tuple[float, float, float | None, float, str]] = [
    (0, 56, None, 1.0, ""),
    (9, 130, 150, 1.0, ", ease_in: 0.3, ease_out: 0.3"),
    (20, 212, None, 1.0, CORNER),
    (21, 220, None, 0.7, ""),
    (22, 228, None, 1.0, CORNER),
    (30.5, 300, 262, 1.0, ""),
    (39, 374, None, 1.0, CORNER),
    (40, 381, None, 0.8, ""),
    (41, 388, None, 1.0, CORNER),
    (47, 436, 342, 1.0, ""),
    (53, 484, None, 1.0, CORNER),
    (53.75, 489, None, 0.9, ""),
    (54.5, 494, None, 1.0, CORNER),
    (70, 566, None, 1.0, ", ease_in: 1"),
]
#: (t, x, shown): the impact star's keys.
BURSTS = [
    (0, 220, False),
    (21, 220, True),
    (24, 381, False),
    (40, 381, True),
    (43, 489, False),
    (53.75, 489, True),
    (56, 566, False),
]
FIELDS = [
    "inbetween: 1",
    'canvas: {width: 640, height: 480, background: "#f6f1e7"}',
    "timing: {fps: 24, frames: [0, 70], on: 1}",
    "interpolation: {method: tcb, ends: natural}",
]


def ball_cvs(x: float, bottom: float | None, sy: float) -> Array:
    """8 CVs of the ball: a periodic cubic B-spline circle squashed by ``sy`` (area kept)."""
    bottom = FLOOR_Y if bottom is None else bottom
    ang = np.radians(np.arange(8) * 45.0 + 22.5)
    cy = bottom - sy * BALL_R
    out: Array = np.c_[x + RHO / sy * np.cos(ang), cy + RHO * sy * np.sin(ang)]
    return out


def shadow_cvs(x: float, bottom: float | None) -> Array:
    """8 CVs of a closed quadratic Bézier ellipse under the ball (joints, then corners)."""
    height = FLOOR_Y - (FLOOR_Y if bottom is None else bottom)
    a = BALL_R * (1.25 - height / 540)
    b = 7.0 - height / 90
    ring = [(1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1)]
    return np.array([[x + a * u, FLOOR_Y + 4 + b * v] for u, v in ring])


def burst_cvs(x: float, on: bool) -> Array:
    """A closed polyline: a flattened 9-point impact star, or all CVs on one floor point."""
    if not on:
        return np.tile([x, FLOOR_Y], (18, 1)).astype(np.float64)
    ang = np.radians(np.arange(18) * 20.0 - 90.0)
    rad = np.where(np.arange(18) % 2 == 0, 1.0, 0.6)
    out: Array = np.c_[x + 64 * rad * np.cos(ang), FLOOR_Y - 6 + 34 * rad * np.sin(ang)]
    return out


def text() -> str:
    """The scene, after its opening comment."""
    shadow = []
    for i, (t, x, bottom, _, _) in enumerate(BOUNCE):
        touch = i + 1 < len(BOUNCE) and BOUNCE[i + 1][3] < 1.0
        if bottom is not None or touch or i in (0, len(BOUNCE) - 1):
            shadow.append(key(t, np.round(shadow_cvs(x, bottom), 3)))
    return scene_text(
        [
            curve_lines(
                "shadow",
                [
                    "basis: bezier",
                    "degree: 2",
                    "closed: true",
                    'style: {stroke: none, fill: "#00000040"}',
                    "interpolation: {method: natural, ends: zero-velocity}",
                ],
                shadow,
                comment="keyed at the apexes and touch-downs only: other key times than the ball's",
            ),
            curve_lines(
                "burst",
                [
                    "basis: polyline",
                    "closed: true",
                    'style: {stroke: "#e07b00", width: 2, fill: "#ffd70099"}',
                    "interpolation: {method: step}",
                ],
                [key(t, np.round(burst_cvs(x, on), 3)) for t, x, on in BURSTS],
                comment="an impact star, shown for a few frames at each squash (step holds each key;\n"
                "hidden as all CVs on one point of the floor, which is drawn over it)",
            ),
            curve_lines(
                "floor",
                ["basis: polyline", 'style: {stroke: "#3a3a3a", width: 4}'],
                [key(0, np.array([[10, 420], [630, 420]]))],
            ),
            curve_lines(
                "ball",
                [
                    "basis: bspline",
                    "degree: 3",
                    "closed: true",
                    'style: {stroke: "#7a1f12", width: 3, fill: tomato}',
                ],
                [key(t, np.round(ball_cvs(x, bottom, sy), 3), extra) for t, x, bottom, sy, extra in BOUNCE],
            ),
        ],
        [],
        fields=FIELDS,
    )
