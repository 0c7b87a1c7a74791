"""A branching tube: a trunk and a branch swept from cross-sections, attached (§3.3, §4.5).

Both curves are closed cubic Bézier circles in horizontal x-z planes (3D CVs, y up),
one key every 16 frames at heights rising with t: the trunk tapers and leans, and the
branch, a circle of half the trunk's radius, touches the trunk's circle at trunk
parameter 0 with the same tangent (an attach, tangent scale 2 in every key) while its
plane tilts up about that tangent, 0° → 60°, so the branch peels away from the trunk.
`inbetween sweep samples/branch-tube.yaml -o tube.glb` writes both surfaces; the
theorem carries the attach to every row of the sweep, so they meet along the seam
u = 0 exactly (and share their tangent planes there).

Expected verdict: branch-on-trunk guaranteed. Drawn to three decimals, then snapped
with `inbetween snap`.
"""

from __future__ import annotations

import numpy as np

from .shapes import KAPPA
from .text import curve_lines, key, scene_text

SNAP = True
#: t → (height y, trunk centre x, trunk radius, branch tilt in degrees)
KEYS = {
    0: (40.0, 300.0, 44.0, 0.0),
    16: (150.0, 310.0, 38.0, 20.0),
    32: (260.0, 326.0, 33.0, 42.0),
    48: (370.0, 346.0, 28.0, 60.0),
}


def unit_circle() -> np.ndarray:
    """12 CVs (X, Z) of a closed cubic Bézier unit circle, joint j at 90° j, counter-clockwise."""
    out = []
    for j in range(4):
        a0, a1 = np.pi / 2 * j, np.pi / 2 * (j + 1)
        p0, p1 = np.array([np.cos(a0), np.sin(a0)]), np.array([np.cos(a1), np.sin(a1)])
        t0, t1 = np.array([-np.sin(a0), np.cos(a0)]), np.array([-np.sin(a1), np.cos(a1)])
        out += [p0, p0 + KAPPA * t0, p1 - KAPPA * t1]
    return np.array(out)


def text() -> str:
    """The scene, after its opening comment."""
    c = unit_circle()
    trunks, branches = [], []
    for t, (y, x, radius, tilt) in KEYS.items():
        trunk = np.c_[x + radius * c[:, 0], np.full(12, y), radius * c[:, 1]]
        root = trunk[0]  # trunk parameter 0, tangent +z
        phi = np.radians(tilt)
        out = np.array([np.cos(phi), np.sin(phi), 0.0])  # away from the trunk, tilted up
        r = radius / 2
        centre = root + r * out
        branch = centre - r * np.outer(c[:, 0], out) + r * np.outer(c[:, 1], [0.0, 0.0, 1.0])
        trunks.append(key(t, trunk))
        branches.append(key(t, branch))
    return scene_text(
        [
            curve_lines(
                "trunk", ["basis: bezier", "closed: true", 'style: {stroke: "#6d4c41", width: 4}'], trunks
            ),
            curve_lines(
                "branch", ["basis: bezier", "closed: true", 'style: {stroke: "#8d6e63", width: 3}'], branches
            ),
        ],
        ["{name: branch-on-trunk, kind: attach, a: {curve: trunk, at: 0}, b: {curve: branch, at: 0}}"],
    )
