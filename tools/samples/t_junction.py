"""A T-junction (thesis §4.8): a branch grows out of a plant's stem at right angles.

The branch starts on the stem at stem parameter 0.9, at 90° (t-junction: a point and
an angle of 90°). The stem bends in the wind (keys at t=0, 24, 48; not a rigid
motion); the branch's root and first tangent CV follow the stem's point and tangent
at 0.9 (its root tangent is the stem's tangent turned by 90°, scaled by the same
factor in every key: the angle's restricted form), while its tip flutters freely.
Both curves share keys and TCB.

Expected verdict: branch-on-stem guaranteed. Drawn to three decimals, then snapped
with `inbetween snap` (it moves the branch onto the stem).
"""

from __future__ import annotations

import numpy as np

from .shapes import Array, on_curve
from .text import curve_lines, key, scene_text

SNAP = True
AT = 0.9
BASE = np.array([300.0, 455.0])
SWAY = {0: 0.0, 24: 70.0, 48: -45.0}  # the stem top's sideways sway
TIP = {0: (0.0, 0.0), 24: (-14.0, 22.0), 48: (10.0, -18.0)}  # the branch tip's flutter


def stem_cvs(sway: float) -> Array:
    """7 CVs of a two-segment stem rising from :data:`BASE`, bent by ``sway``."""
    h = np.linspace(0.0, 1.0, 7)
    x = sway * h**2 - 12 * np.sin(np.pi * h)
    y = -360 * h + 10 * (abs(sway) / 70) * h**2
    cvs: Array = BASE + np.c_[x, y]
    cvs[3] = (cvs[2] + cvs[4]) / 2  # a smooth joint
    return cvs


def text() -> str:
    """The scene, after its opening comment."""
    d0 = on_curve(stem_cvs(0.0), AT, order=1)
    reach = 45.0 / np.linalg.norm(d0)
    stems, branches = [], []
    for t, sway in SWAY.items():
        stem = stem_cvs(sway)
        root, d = on_curve(stem, AT), on_curve(stem, AT, order=1)
        up = d / np.linalg.norm(d)
        right = np.array([-d[1], d[0]])  # d turned by 90°, clockwise on screen
        dx, dy = TIP[t]
        branch = np.array(
            [
                root,
                root + reach * right,
                root + 110 * right / np.linalg.norm(right) + 20 * up,
                root + (150 + dx) * right / np.linalg.norm(right) + (75 + dy) * up,
            ]
        )
        stems.append(key(t, stem))
        branches.append(key(t, branch))
    return scene_text(
        [
            curve_lines(
                "ground",
                ["basis: polyline", 'style: {stroke: "#8b7355", width: 4}'],
                [key(0, np.array([[160, 455], [440, 455]]))],
            ),
            curve_lines("stem", ["basis: bezier", 'style: {stroke: "#2e7d32", width: 9}'], stems),
            curve_lines("branch", ["basis: bezier", 'style: {stroke: "#43a047", width: 6}'], branches),
        ],
        [
            "{name: branch-on-stem, kind: t-junction, a: {curve: stem, at: 0.9}, "
            "b: {curve: branch, at: start}, degrees: 90}"
        ],
    )
