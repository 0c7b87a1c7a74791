"""A coincidence (§7.3): a nose attached along a stretch of a snout, not at one point.

The snout is a closed cubic Bézier oval (4 segments, parameter 0..4) that turns and
squashes from key to key (not a rigid motion). The nose is an open cubic Bézier of
two segments: its first segment lies on the snout's front segment, point by point
(coincide: nose from 0 to 1 on snout from 1 to 2), and its second bulges out and back
to where it started. The stretch is whole segments of one degree on both curves, so
the coincidence is the equality of nose CVs 0..3 and snout CVs 3..6: a linear map of
the CVs, and with shared keys and TCB the inbetweens keep the nose on the snout.

Expected verdict: nose-on-snout guaranteed, the gap at round-off level along the
whole stretch on every frame. The nose copies the snout's CVs in every key, so
nothing needs snapping (`inbetween snap` does not move coincide constraints).
"""

from __future__ import annotations

import numpy as np

from .shapes import Array, oval, rotate
from .text import curve_lines, key, scene_text

SNAP = False
CENTRE = np.array([300.0, 250.0])
#: Key time → (rotation in degrees, half width, half height) of the snout.
POSES = {0: (0.0, 150.0, 100.0), 24: (18.0, 132.0, 116.0), 48: (-14.0, 162.0, 90.0)}
TCB = {24: ", tension: 0.1"}
#: The bulb's two middle CVs, in the snout's turned frame (x forward, y down), from the
#: ends of the stretch.
BULB = np.array([[95.0, 10.0], [95.0, -10.0]])


def snout(pose: tuple[float, float, float]) -> Array:
    """The snout's 12 CVs at one key, to three decimals (segment 1 is its front)."""
    angle, rx, ry = pose
    out: Array = np.round(rotate(oval(CENTRE, rx, ry, -135.0), angle, CENTRE), 3)
    return out


def nose(cvs: Array, angle: float) -> Array:
    """The nose's 7 CVs: snout CVs 3..6 (the front segment), then a bulb back to its start."""
    c, s = np.cos(np.radians(angle)), np.sin(np.radians(angle))
    turn = np.array([[c, -s], [s, c]])
    out = np.empty((7, 2))
    out[:4] = cvs[3:7]
    out[4] = np.round(cvs[6] + turn @ BULB[0], 3)
    out[5] = np.round(cvs[3] + turn @ BULB[1], 3)
    out[6] = cvs[3]
    return out


def text() -> str:
    """The scene, after its opening comment."""
    snouts = {t: snout(p) for t, p in POSES.items()}
    noses = {t: nose(snouts[t], POSES[t][0]) for t in POSES}
    assert all(np.array_equal(noses[t][:4], snouts[t][3:7]) for t in POSES)
    return scene_text(
        [
            curve_lines(
                "snout",
                ["basis: bezier", "closed: true", 'style: {stroke: "#3e2723", width: 3, fill: "#d7b899"}'],
                [key(t, c, TCB.get(t, "")) for t, c in snouts.items()],
            ),
            curve_lines(
                "nose",
                ["basis: bezier", 'style: {stroke: "#111111", width: 5, cap: round, join: round}'],
                [key(t, c, TCB.get(t, "")) for t, c in noses.items()],
            ),
        ],
        [
            "{name: nose-on-snout, kind: coincide, a: {curve: nose, from: 0, to: 1}, "
            "b: {curve: snout, from: 1, to: 2}}",
        ],
    )
