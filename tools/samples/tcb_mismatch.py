"""A TCB mismatch breaks conformity: a mouse whose tail has its own tension.

A mouse scurries right (keys at t=0, 24, 48). Its tail (an open cubic Bézier) is
attached to the body (a closed cubic Bézier ellipse) at body parameter 2.6, the
bottom of the rump, and leaves along the body's outline (attach: point + tangent).
Both curves use tcb with the same key times, but the tail's key at t=24 has tension
0.2 and the body's has 0: the trajectories differ, and between the keys the tail's
root drifts up to 5.8 px from body(2.6), along the outline (red in --overlay).

Expected verdict: tail-on-body violated (conformity: tail and body have different
tension at t=24 (0.2 vs 0)). Drawn to three decimals, then snapped with
`inbetween snap` (the full-precision numbers are the CVs it moved).
"""

from __future__ import annotations

import numpy as np

from .shapes import on_curve, oval
from .text import curve_lines, key, scene_text

SNAP = True
MOUSE_AT = 2.6
MOUSE = {0: (240.0, 330.0), 24: (390.0, 316.0), 48: (540.0, 330.0)}  # body centres
#: The tail in the attachment frame: along the body's tangent (backwards), then
#: across it (down). CV 1 is set by the tangent (30 px at t=0).
TAIL = {
    0: [[0, 0], [30, 0], [58, -14], [84, -10], [110, -6], [134, 18], [158, 8]],
    24: [[0, 0], [30, 0], [60, 12], [86, 2], [112, -8], [132, -32], [156, -28]],
    48: [[0, 0], [30, 0], [56, -18], [82, -20], [108, -22], [136, 4], [160, -8]],
}


def text() -> str:
    """The scene, after its opening comment."""
    bodies = {t: oval(c, 80, 45, -135) for t, c in MOUSE.items()}
    d0 = on_curve(bodies[0], MOUSE_AT, True, 1)
    reach = 30.0 / np.linalg.norm(d0)  # tail'(0) = 3 reach · body'(2.6)
    tails = {}
    for t, body in bodies.items():
        root, d = on_curve(body, MOUSE_AT, True), on_curve(body, MOUSE_AT, True, 1)
        e1 = d / np.linalg.norm(d)
        e2 = np.array([-e1[1], e1[0]])
        local = np.array(TAIL[t], dtype=np.float64)
        tail = root + local[:, :1] * e1 + local[:, 1:] * e2
        tail[1] = root + reach * d
        tails[t] = tail
    grey = 'style: {stroke: "#4a4a58", width: 3, fill: "#a9a9b8"}'
    return scene_text(
        [
            curve_lines(
                "ground",
                ["basis: polyline", 'style: {stroke: "#8b7355", width: 3}'],
                [key(0, np.array([[20, 377], [620, 377]]))],
            ),
            curve_lines(
                "tail",
                ["basis: bezier", 'style: {stroke: "#d98c8c", width: 4}'],
                [key(t, c, ", tension: 0.2" if t == 24 else "") for t, c in tails.items()],
                comment="the only difference from the body's keys: tension 0.2 at t=24",
            ),
            curve_lines(
                "body", ["basis: bezier", "closed: true", grey], [key(t, c) for t, c in bodies.items()]
            ),
            curve_lines(
                "ear",
                ["basis: bezier", "closed: true", 'style: {stroke: "#4a4a58", width: 3, fill: "#f2b8c6"}'],
                [key(t, oval((c[0] + 42, c[1] - 40), 17, 17, -135)) for t, c in MOUSE.items()],
            ),
            curve_lines(
                "eye",
                ["basis: bezier", "closed: true", 'style: {stroke: none, fill: "#222222"}'],
                [key(t, oval((c[0] + 58, c[1] - 12), 4, 4, -135)) for t, c in MOUSE.items()],
            ),
        ],
        ["{name: tail-on-body, kind: attach, a: {curve: tail, at: start}, b: {curve: body, at: 2.6}}"],
    )
