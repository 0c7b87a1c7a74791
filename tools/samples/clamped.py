"""The nonlinear method `clamped` breaks the theorem: a boat on a choppy sea.

`clamped` has non-overshooting tangents, flat where a coordinate turns back. A boat
rides a choppy sea while the tide rises (keys at t=0, 24, 48): the boat's keel (its
closed hull's parameter 0) is attached to the sea at sea parameter 1.5 and lies along
it (attach: point + tangent). The sea's CVs bob up and down in alternate directions
on top of the tide, so each of them turns back at t=24 (a flat clamped tangent),
while the point sea(1.5), a weighted sum of four of them, rises steadily with the
tide, and so does the keel. Both curves use clamped with the same keys, but clamped
is not linear in the data: between the keys the keel and the sea's point part, by up
to 9.6 px (red in --overlay).

Expected verdict: boat-on-sea violated (unique: superposition on random data fails).
Drawn to three decimals, then snapped with `inbetween snap`.
"""

from __future__ import annotations

import numpy as np

from .shapes import on_curve
from .text import curve_lines, key, scene_text

SNAP = True
#: Tide level and the alternating chop of the sea's CVs at each key.
SEA = {0: (360.0, 15.0), 24: (310.0, -70.0), 48: (260.0, 15.0)}
SEA_AT = 1.5
#: The hull: a closed cubic Bézier from the keel's middle (u = 0) round the bow, along
#: the deck and round the stern.
HULL = np.array(
    [[0, 0], [40, 0], [75, -15], [90, -40], [30, -40], [-30, -40], [-90, -40], [-75, -15], [-40, 0]],
    dtype=np.float64,
)


def text() -> str:
    """The scene, after its opening comment."""
    x = np.linspace(0.0, 640.0, 13)
    chop = (-1.0) ** np.arange(13)
    seas = {t: np.c_[x, level + amp * chop] for t, (level, amp) in SEA.items()}
    keel = {t: on_curve(sea, SEA_AT) for t, sea in seas.items()}
    mast = np.array([[-6, -40], [-6, -150]], dtype=np.float64)
    sail = np.array([[0, -146], [62, -52], [0, -52]], dtype=np.float64)
    return scene_text(
        [
            curve_lines(
                "mast",
                ["basis: polyline", 'style: {stroke: "#5d4037", width: 5}'],
                [key(t, mast + k) for t, k in keel.items()],
            ),
            curve_lines(
                "sail",
                ["basis: polyline", "closed: true", 'style: {stroke: "#90a4ae", width: 2, fill: "#fafafa"}'],
                [key(t, sail + k) for t, k in keel.items()],
            ),
            curve_lines(
                "boat",
                ["basis: bezier", "closed: true", 'style: {stroke: "#4e342e", width: 3, fill: "#a1662f"}'],
                [key(t, HULL + k) for t, k in keel.items()],
            ),
            curve_lines(
                "sea",
                ["basis: bezier", 'style: {stroke: "#1e88e5", width: 5}'],
                [key(t, s) for t, s in seas.items()],
            ),
        ],
        ["{name: boat-on-sea, kind: attach, a: {curve: boat, at: start}, b: {curve: sea, at: 1.5}}"],
        interpolation="interpolation: {method: clamped, ends: natural}",
    )
