"""A vase swept from its cross-sections (thesis §3.3): run `inbetween sweep` on it.

Five keys, each a closed periodic cubic B-spline of 16 CVs in a horizontal x-z plane
at its own height y (3D CVs; y up, as glTF viewers show it): a narrow foot at t=0, the
belly at t=12 and 24, a neck at t=36 and a scalloped, slightly twisted lip at t=48.
TCB interpolation over t is the sweep: `inbetween sweep samples/vase.yaml -o vase.glb`
writes the surface. Played as an animation it is a ring seen edge on, widening and
narrowing as it rises (frames show the x-y projection).

No constraints.
"""

from __future__ import annotations

import numpy as np

from .text import curve_lines, key, scene_text

SNAP = False
CENTRE = (320.0, 0.0)  # x, z of the axis
COUNT = 16
#: t → (height y, radius, scallop depth, twist in degrees)
PROFILE = {
    0: (40.0, 48.0, 0.0, 0.0),
    12: (100.0, 92.0, 0.0, 0.0),
    24: (190.0, 84.0, 0.0, 4.0),
    36: (290.0, 36.0, 0.0, 10.0),
    48: (360.0, 64.0, 0.14, 22.0),
}


def section(y: float, radius: float, scallop: float, twist: float) -> np.ndarray:
    """16 CVs on a circle of ``radius`` at height ``y``, radii modulated by ``cos 8θ``."""
    theta = np.radians(twist) + 2 * np.pi * np.arange(COUNT) / COUNT
    r = radius * (1 + scallop * np.cos(8 * theta))
    return np.c_[CENTRE[0] + r * np.cos(theta), np.full(COUNT, y), CENTRE[1] + r * np.sin(theta)]


def text() -> str:
    """The scene, after its opening comment."""
    keys = [key(t, section(*p)) for t, p in PROFILE.items()]
    return scene_text(
        [
            curve_lines(
                "vase", ["basis: bspline", "closed: true", 'style: {stroke: "#b5651d", width: 3}'], keys
            )
        ],
        [],
    )
