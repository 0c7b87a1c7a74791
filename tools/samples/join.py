"""A join (thesis §4.8): a hammock slung between two palm trunks that sway independently.

The joiner `hammock` (one cubic Bézier) starts on the left trunk at parameter 0.55
and ends on the right trunk at 0.55 (join: two points, no angle). The trunks sway
independently in the wind, each bending its own way (not a rigid motion), and the
hammock's sag changes: point parts need no restricted form, only shared keys and
TCB.

Expected verdict: hammock guaranteed. Drawn to three decimals, then snapped with
`inbetween snap`.
"""

from __future__ import annotations

import numpy as np

from .shapes import Array, on_curve
from .text import Key, curve_lines, key, scene_text

SNAP = True
AT = 0.55
TRUNKS = {
    "trunk_l": (120.0, {0: 0.0, 24: 34.0, 48: -22.0}),
    "trunk_r": (520.0, {0: 0.0, 24: -26.0, 48: 30.0}),
}
SAG = {0: 0.0, 24: 28.0, 48: -12.0}


def trunk_cvs(x: float, sway: float, lean: float) -> Array:
    """4 CVs of a trunk rising from the ground at ``x``, leaning and bent by ``sway``."""
    h = np.linspace(0.0, 1.0, 4)
    out: Array = np.c_[x + lean * 40 * h + sway * h**2, 440 - 320 * h]
    return out


def palm_crown(top: Array, sway: float) -> Array:
    """A closed polyline star of palm leaves around a trunk's top, tilted with the sway."""
    ang = np.radians(np.arange(14) * 360.0 / 14 + sway * 0.6)
    rad = np.where(np.arange(14) % 2 == 0, 62.0, 16.0)
    out: Array = top + np.c_[rad * np.cos(ang), 0.55 * rad * np.sin(ang)]
    return out


def text() -> str:
    """The scene, after its opening comment."""
    trunks: dict[str, list[Key]] = {name: [] for name in TRUNKS}
    crowns: dict[str, list[Key]] = {name: [] for name in TRUNKS}
    hammock: list[Key] = []
    for t in SAG:
        ends = []
        for name, (x, sways) in TRUNKS.items():
            cvs = trunk_cvs(x, sways[t], -1.0 if name == "trunk_l" else 1.0)
            trunks[name].append(key(t, cvs))
            crowns[name].append(key(t, palm_crown(cvs[-1], sways[t])))
            ends.append(on_curve(cvs, AT))
        left, right = ends
        hammock.append(key(t, np.array([left, left + [70, 95 + SAG[t]], right + [-70, 95 + SAG[t]], right])))
    trunk_style = 'style: {stroke: "#6d4c41", width: 12}'
    crown_style = 'style: {stroke: "#2e7d32", width: 3, fill: "#66bb6a"}'
    return scene_text(
        [
            curve_lines(
                "ground",
                ["basis: polyline", 'style: {stroke: "#c2a878", width: 6}'],
                [key(0, np.array([[20, 442], [620, 442]]))],
            ),
            curve_lines("trunk_l", ["basis: bezier", trunk_style], trunks["trunk_l"]),
            curve_lines("trunk_r", ["basis: bezier", trunk_style], trunks["trunk_r"]),
            curve_lines("crown_l", ["basis: polyline", "closed: true", crown_style], crowns["trunk_l"]),
            curve_lines("crown_r", ["basis: polyline", "closed: true", crown_style], crowns["trunk_r"]),
            curve_lines("hammock", ["basis: bezier", 'style: {stroke: "#c62828", width: 6}'], hammock),
        ],
        [
            "{name: hammock, kind: join, joiner: hammock, a: {curve: trunk_l, at: 0.55}, "
            "b: {curve: trunk_r, at: 0.55}}"
        ],
    )
