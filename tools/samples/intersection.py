"""An intersection (thesis §4.8): the two S-shaped sails of a windmill cross at right angles.

The sails cross at the hub at 90° (intersection: a point and an angle of 90°). Each
sail is an open two-segment cubic Bézier through the hub at parameter 1. The sails
turn together by 30° per key (t=0, 24, 48) about the hub: both tangents at the
crossing turn by the same angle and keep their lengths, so the angle keeps its
restricted form. Both sails share keys and TCB (the sails shorten a little between
keys: interpolated CVs, not a rotation; they still cross at 90°).

Expected verdict: sails-cross guaranteed. Drawn to three decimals, then snapped with
`inbetween snap`.
"""

from __future__ import annotations

import numpy as np

from .shapes import Array
from .text import curve_lines, key, scene_text

SNAP = True
HUB = np.array([320.0, 190.0])
TURN = {0: 0.0, 24: 30.0, 48: 60.0}


def sail(direction: float) -> Array:
    """7 CVs of an S-shaped sail through :data:`HUB` along ``direction`` degrees."""
    a = np.radians(direction)
    e, f = np.array([np.cos(a), np.sin(a)]), np.array([-np.sin(a), np.cos(a)])
    local = [(-150, 18), (-105, 34), (-50, 0), (0, 0), (50, 0), (105, -34), (150, -18)]
    return np.array([HUB + x * e + y * f for x, y in local])


def text() -> str:
    """The scene, after its opening comment."""
    tower = np.array([[300, 200], [340, 200], [372, 455], [268, 455]], dtype=np.float64)
    sail_style = 'style: {stroke: "#5d4037", width: 7}'
    return scene_text(
        [
            curve_lines(
                "tower",
                ["basis: polyline", "closed: true", 'style: {stroke: "#6d4c41", width: 3, fill: "#d7b98e"}'],
                [key(0, tower)],
            ),
            curve_lines("sail_a", ["basis: bezier", sail_style], [key(t, sail(a)) for t, a in TURN.items()]),
            curve_lines(
                "sail_b", ["basis: bezier", sail_style], [key(t, sail(a + 90)) for t, a in TURN.items()]
            ),
        ],
        [
            "{name: sails-cross, kind: intersection, a: {curve: sail_a, at: 1}, "
            "b: {curve: sail_b, at: 1}, degrees: 90}"
        ],
    )
