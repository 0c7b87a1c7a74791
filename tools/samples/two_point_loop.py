"""A two-point loop (thesis §4.8): a mug's handle meets the mug twice, at right angles.

The handle starts on the mug's body at parameter 1.2 and ends on it at 1.8 (the
right side, segment 1), leaving and meeting it at right angles (two-point-loop: two
points and two 90° angles). The mug is lifted, tilted by -20° to pour and set down
tilted +10° (keys at t=0, 24, 48): a rigid motion of both curves, which keeps the
angles' restricted form. Handle and body share keys and TCB.

Expected verdict: handle-on-mug guaranteed. Drawn to three decimals, then snapped
with `inbetween snap`.
"""

from __future__ import annotations

import numpy as np

from .shapes import on_curve, oval, rotate
from .text import curve_lines, key, scene_text

SNAP = True
AT = (1.2, 1.8)
MUG = {0: ((230.0, 290.0), 0.0), 24: ((330.0, 230.0), -20.0), 48: ((420.0, 290.0), 10.0)}
#: The mug body: a closed cubic Bézier, top edge, right side, round bottom, left side.
BODY = np.array(
    [
        [-70, -85],
        [-23, -85],
        [23, -85],
        [70, -85],
        [70, -28],
        [70, 28],
        [70, 85],
        [50, 102],
        [-50, 102],
        [-70, 85],
        [-70, 28],
        [-70, -28],
    ],
    dtype=np.float64,
)


def text() -> str:
    """The scene, after its opening comment."""
    top, bottom = on_curve(BODY, AT[0], True), on_curve(BODY, AT[1], True)
    handle = np.array([top, top + [95, 0], bottom + [95, 0], bottom])
    coffee = oval((0, -85), 62, 9, -135)
    bodies, handles, coffees = [], [], []
    for t, (centre, tilt) in MUG.items():
        c = np.asarray(centre)
        bodies.append(key(t, rotate(BODY + c, tilt, c)))
        handles.append(key(t, rotate(handle + c, tilt, c)))
        coffees.append(key(t, rotate(coffee + c, tilt, c)))
    ink = "#37474f"
    return scene_text(
        [
            curve_lines("handle", ["basis: bezier", f'style: {{stroke: "{ink}", width: 9}}'], handles),
            curve_lines(
                "mug",
                ["basis: bezier", "closed: true", f'style: {{stroke: "{ink}", width: 4, fill: "#e8eef2"}}'],
                bodies,
            ),
            curve_lines(
                "coffee",
                ["basis: bezier", "closed: true", f'style: {{stroke: "{ink}", width: 2, fill: "#6f4e37"}}'],
                coffees,
            ),
        ],
        ["{name: handle-on-mug, kind: two-point-loop, curve: handle, on: mug, at: [1.2, 1.8], degrees: 90}"],
    )
