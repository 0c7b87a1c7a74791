"""A fillet (thesis §4.8): a quarter-pipe ramp whose corner arc grows and shrinks.

The joiner `corner` (one cubic Bézier quarter arc) starts at the end of the wall and
ends at the start of the floor, tangent to both (fillet: two points and two tangents,
tangent scales inferred from the first key), and the wall and floor meet at 90°
(angle part). Between the keys (t=0, 24, 48) the arc's radius grows from 40 to 120
and shrinks to 70 while the ramp slides right and back: not a rigid motion, but the
wall's and floor's end tangents scale with the radius, so the tangent scales stay
constant and the angle part keeps its restricted form (same rotation, same magnitude
ratio at every key). All three curves share keys and TCB.

Expected verdict: ramp-fillet guaranteed. Drawn to three decimals, then snapped with
`inbetween snap`.
"""

from __future__ import annotations

import numpy as np

from .shapes import KAPPA
from .text import Key, curve_lines, key, scene_text

SNAP = True
FILLET = {0: (40.0, 0.0), 24: (120.0, 60.0), 48: (70.0, 25.0)}  # radius, slide
CORNER = np.array([170.0, 410.0])  # the (virtual) corner of the ramp
SCALE = 0.5  # corner'(0) = SCALE · wall'(1)


def text() -> str:
    """The scene, after its opening comment."""
    curves: dict[str, list[Key]] = {"wall": [], "corner": [], "floor": []}
    for t, (r, slide) in FILLET.items():
        k, s = KAPPA * r, SCALE
        wall = np.array([[0, -330], [0, 0], [0, -r - k / s], [0, -r]], dtype=np.float64)
        wall[1] = (wall[0] + wall[2]) / 2
        corner = np.array([[0, -r], [0, -r + k], [r - k, 0], [r, 0]], dtype=np.float64)
        floor = np.array([[r, 0], [r + k / s, 0], [0, 0], [380, 0]], dtype=np.float64)
        floor[2] = (floor[1] + floor[3]) / 2
        for name, cvs in (("wall", wall), ("corner", corner), ("floor", floor)):
            curves[name].append(key(t, cvs + CORNER + [slide, 0]))
    dark = 'style: {stroke: "#3b4252", width: 8}'
    return scene_text(
        [
            curve_lines("wall", ["basis: bezier", dark], curves["wall"]),
            curve_lines("floor", ["basis: bezier", dark], curves["floor"]),
            curve_lines(
                "corner", ["basis: bezier", 'style: {stroke: "#e07b00", width: 8}'], curves["corner"]
            ),
        ],
        [
            "{name: ramp-fillet, kind: fillet, joiner: corner, a: {curve: wall, at: end}, "
            "b: {curve: floor, at: start}, degrees: 90}"
        ],
    )
