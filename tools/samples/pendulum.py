"""A pendulum swinging ±40° (§7.1): its rod length kept by --repair, its bob attached throughout.

The rod is a straight cubic from the pivot to the bob; keys at t=0, 24, 48 swing it left,
right, left under a static ceiling. The pivot is pinned: a point constraint from the
rod's start to itself whose matrix maps every point onto the pivot (guaranteed, since
every key starts there). The bob is a stub one pixel long drawn as a disc (a 40 px
stroke with round caps), attached to the rod's end (attach: point and tangent, so its
direction follows the rod too); both share keys and TCB, so the theorem keeps them
together. The rod's length (a distance between the pivot and the bob) is 200 in every
key, but interpolated CVs move along chords, not arcs: between the keys the bob rises
towards the pivot and the rod shrinks, by up to 47 px at the bottom of the swing.

Expected verdicts: pivot and bob-on-rod guaranteed; rod-length violated (linear: a
distance is not kept by interpolation). With --repair, rod-length is repaired: the least
change of each frame's CVs moves the rod's end and the bob out along the rod (to within
half the tolerance) while the pivot and bob-on-rod stay guaranteed, at round-off. The
pivot's pin is what keeps the least change from moving the pivot and the ceiling too.
Drawn to three decimals, then snapped with `inbetween snap` (the bob's second CV).
Compare angle-distance-free.yaml.
"""

from __future__ import annotations

import numpy as np

from .shapes import line_cvs, rotate
from .text import curve_lines, key, scene_text

SNAP = True
PIVOT = np.array([240.0, 40.0])
LENGTH = 200.0
#: The bob: a stub this long along the rod, drawn with a round-capped stroke BOB_W wide (a disc).
STUB = 1.0
BOB_W = 40
SWING = {0: 40.0, 24: -40.0, 48: 40.0}
FIELDS = [
    "inbetween: 1",
    'canvas: {width: 480, height: 320, background: "#ffffff"}',
    "timing: {fps: 24, frames: [0, 48], on: 1}",
    "interpolation: {method: tcb, ends: natural}",
]


def text() -> str:
    """The scene, after its opening comment."""
    rods, bobs = [], []
    for t, swing in SWING.items():
        rod = rotate(line_cvs(PIVOT, PIVOT + [0, LENGTH]), swing, PIVOT)
        bob = rotate(np.array([PIVOT + [0, LENGTH], PIVOT + [0, LENGTH + STUB]]), swing, PIVOT)
        rod[0] = PIVOT
        bob[0] = rod[3]
        rods.append(key(t, rod, "", (3,)))
        bobs.append(key(t, bob, "", (0,)))
    ceiling = line_cvs(PIVOT + [-120, 0], PIVOT + [120, 0])
    return scene_text(
        [
            curve_lines(
                "ceiling",
                ["basis: bezier", 'style: {stroke: "#5d4037", width: 8}'],
                [key(0, ceiling)],
            ),
            curve_lines("rod", ["basis: bezier", 'style: {stroke: "#455a64", width: 4}'], rods),
            curve_lines(
                "bob",
                ["basis: polyline", f'style: {{stroke: "#ffb300", width: {BOB_W}, cap: round}}'],
                bobs,
                comment="a stub drawn as a disc (a wide stroke with round caps): attached at its start and\n"
                "along the rod, so it follows the rod's end as a whole when repair moves it",
            ),
        ],
        [
            "{name: pivot, kind: point, a: {curve: rod, at: start}, b: {curve: rod, at: start}, "
            f"transform: {{matrix: [[0, 0, {PIVOT[0]:g}], [0, 0, {PIVOT[1]:g}], [0, 0, 1]]}}}}",
            "{name: bob-on-rod, kind: attach, a: {curve: bob, at: start}, b: {curve: rod, at: end}}",
            f"{{name: rod-length, kind: distance, a: {{curve: bob, at: start}}, b: {{curve: rod, at: start}}, "
            f"value: {LENGTH:g}}}",
        ],
        fields=FIELDS,
    )
