"""A walk cycle: a stick figure walks right, two steps every 24 frames, drawn on twos.

The legs are open polylines (hip, knee, ankle, toe) posed by two-link inverse
kinematics and interpolated linearly, the near leg keyed every 4 frames and the far
leg every 3; the spine and the rubber-hose arms are quadratic B-splines and the head a
periodic cubic B-spline, keyed every 6 frames, with the scene's catmull-rom. The hip
bobs, lowest at each contact; the feet stay planted while in stance.

No constraints. A JSON scene: this text is its description field.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .shapes import Array
from .text import json_scene

SNAP = False
WALK_CYCLE = 24.0  # frames per cycle (two steps)
STEP = 100.0  # hip advance per step, px
GROUND_Y = 420.0
THIGH = SHIN = 86.0


def hip(t: float) -> Array:
    """Hip position: constant speed, lowest at each contact, highest at each passing."""
    return np.array([110.0 + STEP / (WALK_CYCLE / 2) * t, 252.0 + 5.0 * np.cos(2 * np.pi * t / 12)])


def ankle(t: float, offset: float) -> tuple[Array, float]:
    """Ankle position and swing progress (0 in stance) of a leg with phase ``offset``."""
    phase = (t / WALK_CYCLE + offset) % 1.0
    cycle = np.floor(t / WALK_CYCLE + offset)
    t_strike = (cycle - offset) * WALK_CYCLE  # this cycle's heel strike
    plant = hip(t_strike)[0] + 0.6 * STEP
    if phase < 0.6:
        return np.array([plant, GROUND_Y - 10]), 0.0
    s = (phase - 0.6) / 0.4
    ease = s * s * (3 - 2 * s)
    return np.array([plant + 2 * STEP * ease, GROUND_Y - 10 - 30 * np.sin(np.pi * s)]), s


def leg(t: float, offset: float) -> Array:
    """Hip, knee, ankle, toe of one leg at time ``t`` (two-link inverse kinematics)."""
    h = hip(t)
    a, s = ankle(t, offset)
    d = a - h
    dist = min(float(np.linalg.norm(d)), THIGH + SHIN - 0.5)
    along = (THIGH**2 - SHIN**2 + dist**2) / (2 * dist)
    up = np.sqrt(max(THIGH**2 - along**2, 0.0))
    u = d / np.linalg.norm(d)
    n = np.array([u[1], -u[0]])  # the normal on the walking (+x) side for a downward leg
    if n[0] < 0:
        n = -n
    knee = h + along * u + up * n
    pitch = np.radians(-25.0 * np.sin(np.pi * s))  # toes lift during the swing
    foot = np.array([[np.cos(pitch), -np.sin(pitch)], [np.sin(pitch), np.cos(pitch)]]) @ [30.0, 10.0]
    return np.array([h, knee, a, a + foot])


def spine(t: float) -> Array:
    """Hip, mid-back, neck: one quadratic B-spline segment leaning into the walk."""
    h = hip(t)
    return np.array([h, h + [2, -55], h + [12, -108]])


def head(t: float) -> Array:
    """Six CVs of a periodic cubic B-spline head above the neck."""
    c = spine(t)[2] + [8, -27]
    ang = np.radians(np.arange(6) * 60.0)
    out: Array = c + np.c_[np.cos(ang), np.sin(ang)] * (26 / 0.87)
    return out


def arm(t: float, offset: float) -> Array:
    """Shoulder, elbow, hand of a rubber-hose arm swinging against the same-side leg."""
    shoulder = spine(t)[2] + [0, 10]
    swing = np.radians(28.0 * np.cos(2 * np.pi * (t / WALK_CYCLE + offset)))
    down = np.array([np.sin(swing), np.cos(swing)])
    elbow = shoulder + 56 * down
    fore = np.radians(28.0 * np.cos(2 * np.pi * (t / WALK_CYCLE + offset)) + 25.0)
    hand = elbow + 50 * np.array([np.sin(fore), np.cos(fore)])
    return np.array([shoulder, elbow, hand])


def every(step: float) -> list[float]:
    """Key times 0, step, 2 step, ... up to 48."""
    return [float(t) for t in np.arange(0, 48 + 1e-9, step)]


def text() -> str:
    """The whole JSON scene, its description from this module's docstring (on one line)."""
    far, near = "#8a8f98", "#1f2a3a"
    curves: dict[str, tuple[dict[str, Any], list[tuple[float, Array]]]] = {
        "ground": (
            {"basis": "polyline", "style": {"stroke": "#6b5b45", "width": 3}},
            [(0, np.array([[20, GROUND_Y], [620, GROUND_Y]]))],
        ),
        "arm_far": (
            {"basis": "bspline", "degree": 2, "style": {"stroke": far, "width": 5}},
            [(t, arm(t, 0.0)) for t in every(6)],
        ),
        "leg_far": (
            {
                "basis": "polyline",
                "style": {"stroke": far, "width": 6},
                "interpolation": {"method": "linear"},
            },
            [(t, leg(t, 0.5)) for t in every(3)],
        ),
        "spine": (
            {"basis": "bspline", "degree": 2, "style": {"stroke": near, "width": 7}},
            [(t, spine(t)) for t in every(6)],
        ),
        "head": (
            {"basis": "bspline", "closed": True, "style": {"stroke": near, "width": 4, "fill": "wheat"}},
            [(t, head(t)) for t in every(6)],
        ),
        "leg_near": (
            {
                "basis": "polyline",
                "style": {"stroke": near, "width": 6},
                "interpolation": {"method": "linear"},
            },
            [(t, leg(t, 0.0)) for t in every(4)],
        ),
        "arm_near": (
            {"basis": "bspline", "degree": 2, "style": {"stroke": near, "width": 5}},
            [(t, arm(t, 0.5)) for t in every(6)],
        ),
    }
    assert __doc__
    fields = {
        "inbetween": 1,
        "description": " ".join(__doc__.split())
        + " Generated by tools/samples/walk_cycle.py (make samples).",
        "canvas": {"width": 640, "height": 480, "background": "#eef3f7"},
        "timing": {"fps": 24, "frames": [0, 48], "on": 2},
        "interpolation": {"method": "catmull-rom", "ends": "natural"},
    }
    return json_scene(fields, curves)
