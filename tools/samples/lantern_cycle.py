"""A lantern swinging on its cord, looping seamlessly (ends: cyclic).

- lantern: a closed cubic Bézier oval (12 CVs). Four keys a quarter-cycle apart
  (t = 0, 6, 12, 18): swung 25° to one side, hanging straight, 25° to the other,
  straight again; each key is the first drawing rotated about the pivot. With ends: cyclic and the
  default period (the 24 frames of timing.frames 0..23), the key after t=18 is t=0
  again at t=24: frame 23 leads on to frame 0 with no jump in position or velocity,
  so the 24 frames play as an endless loop.
- tassel: an open cubic Bézier hanging from the lantern's bottom, attached (point
  and tangent) at lantern parameter 2.5. It says timing_of: lantern, so its keys
  give CVs only: it takes the lantern's key times, tension and interpolation (the
  cyclic ends too), and the two interpolate with the same weights by construction.
- cord: a polyline from the pivot to the lantern's top, timing_of: lantern as well.

Expected verdicts: tassel-on-lantern (attach) guaranteed, its conformity criterion
saying the tassel takes its timing from the lantern (timing_of).
"""

from __future__ import annotations

import numpy as np

from .shapes import Array, attached, oval, rotate
from .text import cvs_text, key, scene_text

SNAP = True
PIVOT = np.array([320.0, 30.0])
CENTRE = np.array([320.0, 250.0])
RX, RY = 70.0, 90.0
#: Key time → swing in degrees (y down: positive turns clockwise on screen).
SWING = {0: -25.0, 6: 0.0, 12: 25.0, 18: 0.0}
TENSION = {0: ", tension: 0.2", 12: ", tension: 0.2"}  # a touch of hang at the ends of the swing
U_ATTACH = 2.5
SIGMA = 0.3
#: The tassel in the attachment frame: along lantern'(2.5) (leftward at the bottom), and the outward normal (down).
TASSEL_LOCAL = np.array([[0, 0], [0, 0], [-4, 55], [8, 105]], dtype=np.float64)
FIELDS = [
    "inbetween: 1",
    'canvas: {width: 640, height: 480, background: "#10162b"}',
    "timing: {fps: 24, frames: [0, 23], on: 1}",
    "interpolation: {method: tcb, ends: cyclic}",
]


def lantern(degrees: float) -> Array:
    """The lantern's CVs swung by ``degrees`` about the pivot (rounded to thousandths)."""
    return np.round(rotate(oval(CENTRE, RX, RY, -135), degrees, PIVOT), 3)


def tassel(body: Array) -> Array:
    """The tassel attached at ``body(2.5)`` along ``σ · body'(2.5)`` (rounded: snapping makes it exact)."""
    return np.round(attached(body, U_ATTACH, TASSEL_LOCAL, SIGMA), 3)


def cord(degrees: float) -> Array:
    """The cord: the pivot, then the lantern's top."""
    top = rotate(np.array([CENTRE - [0.0, RY]]), degrees, PIVOT)[0]
    return np.round(np.array([PIVOT, top]), 3)


def taking(name: str, fields: list[str], cvs: list[Array], comment: str) -> list[str]:
    """YAML lines of a curve with ``timing_of``: its keys give ``cvs`` only."""
    lines = [f"  {name}:", f"    # {comment}"] + [f"    {f}" for f in fields] + ["    keys:"]
    return lines + [f"      - {{cvs: {cvs_text(c)}}}" for c in cvs]


def text() -> str:
    """The scene, after its opening comment."""
    bodies = {t: lantern(d) for t, d in SWING.items()}
    lantern_lines = [
        "  lantern:",
        "    closed: true",
        '    style: {stroke: "#ffb347", width: 3, fill: "#ffd27f"}',
    ]
    lantern_lines.append("    keys:")
    for t, body in bodies.items():
        t_, cvs, extra, _ = key(t, body, TENSION.get(t, ""))
        lantern_lines.append(f"      - {{t: {t_:g}, cvs: {cvs_text(cvs)}{extra}}}")
    return scene_text(
        [
            taking(
                "cord",
                ["basis: polyline", "timing_of: lantern", 'style: {stroke: "#c9c9c9", width: 2}'],
                [cord(d) for d in SWING.values()],
                "key times, tension and the cyclic ends come from the lantern",
            ),
            lantern_lines,
            taking(
                "tassel",
                ["timing_of: lantern", 'style: {stroke: "#e2504c", width: 4, cap: round}'],
                [tassel(b) for b in bodies.values()],
                "attached to the lantern; same timing by construction",
            ),
        ],
        [
            "{name: tassel-on-lantern, kind: attach, a: {curve: tassel, at: start}, "
            f"b: {{curve: lantern, at: {U_ATTACH}}}}}"
        ],
        fields=FIELDS,
    )
