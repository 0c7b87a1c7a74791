"""The real Mickey's nose (Hardock 1989, §7.4): a nose that keeps touching a turning snout.

The snout is a closed cubic Bézier ellipse (4 segments) that turns about its centre
(0°, +40°, -30° at t=0, 24, 48); the nose, a closed cubic Bézier circle, stays in front
of it. In every key the nose touches the snout at its rightmost point, which is at a
different parameter of the snout in each key: no attachment at a fixed parameter can say
that, but contact can (the least distance between the whole curves is 0, wherever the
closest points are). The nose slides in and out with the snout's width; each key is
drawn a hair (0.02 px) into the snout, so that rounding to three decimals cannot part
them. Both curves share keys and TCB.

Expected verdict: nose-touches-snout violated (linear: touching is not kept by
interpolation): interpolated CVs of a turn cut its corners, the snout shrinks between
the keys and the nose parts from it, by up to 12.7 px. With --repair it is repaired:
the least change of each frame's CVs (the nose's and the snout's) brings the nose back
onto the snout (within half the tolerance) and the frames show them touching. Compare
mickey.yaml (the nose attached at the fixed parameter 1.5).
"""

from __future__ import annotations

import numpy as np

from inbetween_cli.constraints.kinds.contact import closest
from inbetween_cli.geom.basis import CurveBasis

from .shapes import Array, oval, rotate
from .text import curve_lines, key, scene_text

SNAP = False
CENTRE = np.array([190.0, 160.0])
RX, RY = 120.0, 86.0
NOSE_R = 26.0
ANGLES = {0: 0.0, 24: 40.0, 48: -30.0}  # key time → the snout's turn in degrees (y down: clockwise)
#: How far each key's nose reaches into the snout, in px (rounding moves a CV by at most 0.0005).
OVERLAP = 0.02
FIELDS = [
    "inbetween: 1",
    'canvas: {width: 400, height: 320, background: "#ffffff"}',
    "timing: {fps: 24, frames: [0, 48], on: 1}",
    "interpolation: {method: tcb, ends: natural}",
]


def placed(snout: Array, y: float) -> Array:
    """The nose circle at height ``y``, moved left until it reaches :data:`OVERLAP` into ``snout``."""
    basis = CurveBasis("bezier", 3, 12, True)
    x = float(snout[:, 0].max()) + NOSE_R + 10.0
    for _ in range(60):
        nose = oval((x, y), NOSE_R, NOSE_R, -135)
        gap, _, _ = closest(basis, snout, basis, nose)
        if gap < 1e-10:
            break
        x -= gap
    out: Array = oval((x - OVERLAP, y), NOSE_R, NOSE_R, -135)
    return out


def text() -> str:
    """The scene, after its opening comment."""
    snouts, noses = [], []
    for t, angle in ANGLES.items():
        snout = np.round(rotate(oval(CENTRE, RX, RY, -135), angle, CENTRE), 3)
        basis = CurveBasis("bezier", 3, 12, True)
        pts = basis.at(np.linspace(0, 4, 4001)) @ snout
        right = pts[int(np.argmax(pts[:, 0]))]  # the snout's rightmost point
        snouts.append(key(t, snout))
        noses.append(key(t, np.round(placed(snout, float(right[1])), 3)))
    return scene_text(
        [
            curve_lines(
                "snout",
                ["basis: bezier", "closed: true", 'style: {stroke: "#222222", width: 3, fill: "#f4d3b0"}'],
                snouts,
            ),
            curve_lines(
                "nose",
                ["basis: bezier", "closed: true", 'style: {stroke: "#111111", width: 2, fill: "#222222"}'],
                noses,
            ),
        ],
        ["{name: nose-touches-snout, kind: contact, a: {curve: nose}, b: {curve: snout}}"],
        fields=FIELDS,
    )
