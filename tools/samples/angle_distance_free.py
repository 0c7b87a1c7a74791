"""Angle and distance NOT in their restricted forms: a pendulum swings ±40°.

The pendulum swings under a fixed ceiling (keys at t=0, 24, 48: left, right, left).
In every key the bob's top point is exactly 240 from the pivot and the bob's tangent
there makes exactly 40° with the ceiling (unsigned), and the rod's ends are on the
pivot and the bob. But the offset from the pivot turns (a = b + τ with one τ fails)
and the rotation between the tangents flips from +40° to -40° (a' = σ·Rot(φ)·b'
fails). Interpolated CVs move along chords, not arcs: between the keys the bob rises
towards the pivot (the rod shrinks with it, still attached) and its tangent turns
level with the ceiling (0°).

Expected verdicts: rod-on-ceiling and rod-on-bob guaranteed; bob-distance and
bob-angle violated (linear: the restricted form fails at t=24). Snapping leaves it
as it is: far from the restricted forms, snap only makes each key's value exact, and
the bob's first CVs and the rod's end are written at full precision so they already
are. Compare angle-distance.yaml.
"""

from __future__ import annotations

import numpy as np

from .angle_distance import BOB_STYLE, ROD_STYLE, pendulum, pendulum_constraints
from .shapes import line_cvs
from .text import curve_lines, key, scene_text

SNAP = False
SWING = {0: 40.0, 24: -40.0, 48: 40.0}
PIVOT = np.array([320.0, 70.0])


def text() -> str:
    """The scene, after its opening comment."""
    rods, bobs = [], []
    for t, swing in SWING.items():
        rod, bob = pendulum(PIVOT, 240.0, swing)
        rods.append(key(t, rod, "", (3,)))
        bobs.append(key(t, bob, "", (0, 1)))
    ceiling = line_cvs(PIVOT + [-150, 0], PIVOT + [150, 0])
    return scene_text(
        [
            curve_lines(
                "ceiling",
                ["basis: bezier", 'style: {stroke: "#5d4037", width: 8}'],
                [key(t, ceiling) for t in SWING],
                comment="static, but keyed at the rod's key times: conformity compares weights, and a\n"
                "one-key curve's weights differ from a three-key curve's",
            ),
            curve_lines("rod", ["basis: bezier", ROD_STYLE], rods),
            curve_lines("bob", ["basis: bezier", "closed: true", BOB_STYLE], bobs),
        ],
        pendulum_constraints("ceiling", 240.0, 40.0),
    )
