"""Angle and distance in their restricted forms (thesis §6.3.4, §6.4.3): a pendulum in a cart.

A pendulum hangs from the roof of an accelerating cart, tilted back by a steady 20°.
The bob's top point stays 120 from the pivot (distance) and the bob's tangent there
makes 20° with the roof (angle); the rod is attached to the pivot and to the bob
(points). The cart carries everything along (a translation with a bump, keys at t=0,
24, 48), so the offset from the pivot to the bob (a = b + τ, the same τ in every
key) and the rotation and length ratio between the two tangents (a' = σ·Rot(φ)·b')
are the same in every key: linear (affine) maps, kept by the theorem. All curves
share keys and TCB.

Expected verdicts: all four guaranteed. Drawn to three decimals, then snapped with
`inbetween snap`. Compare angle-distance-free.yaml.
"""

from __future__ import annotations

import numpy as np

from .shapes import Array, line_cvs, oval, rotate
from .text import Key, curve_lines, key, scene_text

SNAP = True
CART = {0: (190.0, 120.0), 24: (320.0, 108.0), 48: (470.0, 120.0)}  # the pivot
BOB_R = 24.0
ROD_STYLE = 'style: {stroke: "#455a64", width: 4}'
BOB_STYLE = 'style: {stroke: "#263238", width: 3, fill: "#ffb300"}'


def pendulum(pivot: Array, length: float, swing: float) -> tuple[Array, Array]:
    """Rod (a straight cubic) and bob (a circle, ``u = 0`` on top) swung by ``swing`` degrees."""
    bob = oval((pivot[0], pivot[1] + length + BOB_R), BOB_R, BOB_R, -90)
    bob[0] = pivot + [0, length]
    rod = line_cvs(pivot, pivot + [0, length])
    rod, bob = rotate(rod, swing, pivot), rotate(bob, swing, pivot)
    rod[3] = bob[0]
    return rod, bob


def pendulum_constraints(ceiling: str, length: float, degrees: float) -> list[str]:
    """The four constraints of both pendulum samples."""
    return [
        f"{{name: rod-on-{ceiling}, kind: point, a: {{curve: rod, at: start}}, b: {{curve: {ceiling}, at: 0.5}}}}",
        "{name: rod-on-bob, kind: point, a: {curve: rod, at: end}, b: {curve: bob, at: start}}",
        f"{{name: bob-distance, kind: distance, a: {{curve: bob, at: start}}, b: {{curve: {ceiling}, at: 0.5}}, "
        f"value: {length:g}}}",
        f"{{name: bob-angle, kind: angle, a: {{curve: bob, at: start}}, b: {{curve: {ceiling}, at: 0.5}}, "
        f"degrees: {degrees:g}}}",
    ]


def text() -> str:
    """The scene, after its opening comment."""
    keys: dict[str, list[Key]] = {n: [] for n in ("cart", "wheel_a", "wheel_b", "roof", "rod", "bob")}
    for t, (x, y) in CART.items():
        p = np.array([x, y])
        rod, bob = pendulum(p, 120.0, 20.0)
        box = p + np.array([[-130, -14], [130, -14], [130, 190], [-130, 190]], dtype=np.float64)
        keys["cart"].append(key(t, box))
        keys["wheel_a"].append(key(t, oval((x - 80, y + 206), 26, 26, -135)))
        keys["wheel_b"].append(key(t, oval((x + 80, y + 206), 26, 26, -135)))
        keys["roof"].append(key(t, line_cvs(p + [-120, 0], p + [120, 0])))
        keys["rod"].append(key(t, rod))
        keys["bob"].append(key(t, bob))
    wheel = ["basis: bezier", "closed: true", 'style: {stroke: "#263238", width: 4, fill: "#78909c"}']
    return scene_text(
        [
            curve_lines(
                "road",
                ["basis: polyline", 'style: {stroke: "#8d6e63", width: 4}'],
                [key(0, np.array([[10, 346], [630, 346]]))],
            ),
            curve_lines(
                "cart",
                ["basis: polyline", "closed: true", 'style: {stroke: "#1565c0", width: 4, fill: "#e3f2fd"}'],
                keys["cart"],
            ),
            curve_lines("wheel_a", wheel, keys["wheel_a"]),
            curve_lines("wheel_b", wheel, keys["wheel_b"]),
            curve_lines("roof", ["basis: bezier", 'style: {stroke: "#1565c0", width: 6}'], keys["roof"]),
            curve_lines("rod", ["basis: bezier", ROD_STYLE], keys["rod"]),
            curve_lines("bob", ["basis: bezier", "closed: true", BOB_STYLE], keys["bob"]),
        ],
        pendulum_constraints("roof", 120.0, 20.0),
    )
