"""A seeded stress-scene generator for the benchmarks.

``stress_scene(n=200, k=32, m=5, frames=48, width=1920, height=1080)`` returns a scene
(plain data, ready for ``Scene.model_validate`` or ``json.dump``) with ``n`` cubic-Bézier
curves (every other one closed and filled) of ``k`` CVs, ``m`` keys with per-key TCB,
and ``n // 2`` attachments between curve pairs (made to hold at every key, so they are
guaranteed).
"""

from __future__ import annotations

from typing import Any

import numpy as np


def _blob(rng: np.random.Generator, center: np.ndarray, radius: float, k: int, closed: bool) -> np.ndarray:
    """``k`` CVs of a wobbly loop (closed) or arc (open) around ``center``."""
    count = k
    if closed:
        angles = np.linspace(0, 2 * np.pi, count, endpoint=False)
    else:
        angles = np.linspace(0, 1.5 * np.pi, count)
    r = radius * (1 + 0.25 * rng.standard_normal(count))
    return center + np.stack([r * np.cos(angles), r * np.sin(angles)], axis=1)


def stress_scene(
    n: int = 200,
    k: int = 32,
    m: int = 5,
    frames: int = 48,
    width: int = 1920,
    height: int = 1080,
    seed: int = 1989,
    constraints: bool = True,
) -> dict[str, Any]:
    """The stress scene as plain data (see module docstring)."""
    rng = np.random.default_rng(seed)
    times = np.linspace(0, frames - 1, m).round(3)
    curves: dict[str, Any] = {}
    for i in range(n):
        closed = i % 2 == 0
        count = k - (k % 3) if closed else 3 * ((k - 1) // 3) + 1  # cubic Bézier counts
        center = rng.uniform([0.1 * width, 0.1 * height], [0.9 * width, 0.9 * height])
        base = _blob(rng, center, rng.uniform(20, 60), count, closed)
        keys = []
        for j, t in enumerate(times):
            angle = rng.uniform(-0.5, 0.5)
            rot = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
            cvs = (base - center) @ rot.T + center + rng.uniform(-40, 40, 2)
            key: dict[str, Any] = {"t": float(t), "cvs": cvs.round(3).tolist()}
            if 0 < j < m - 1:
                key.update(
                    tension=round(float(rng.uniform(-0.5, 0.5)), 2),
                    continuity=round(float(rng.uniform(-0.5, 0.5)), 2),
                    bias=round(float(rng.uniform(-0.5, 0.5)), 2),
                )
            keys.append(key)
        color = "#" + "".join(f"{int(c):02x}" for c in rng.integers(40, 220, 3))
        style: dict[str, Any] = {"stroke": "#202020", "width": 2}
        if closed:
            style["fill"] = color
        curves[f"c{i:03d}"] = {"basis": "bezier", "degree": 3, "closed": closed, "style": style, "keys": keys}
    cons = []
    if constraints:
        names = list(curves)
        for i in range(1, n, 2):  # open curve i starts on closed curve i - 1 at parameter 1
            a, b = names[i], names[i - 1]
            for j, key in enumerate(curves[a]["keys"]):
                host = curves[b]["keys"][j]
                key["cvs"][0] = list(host["cvs"][3])  # closed cubic Bézier at u = 1 is CV 3
                for name in ("tension", "continuity", "bias"):  # conformity: same TCB
                    if name in host:
                        key[name] = host[name]
            cons.append({"kind": "point", "a": {"curve": a, "at": "start"}, "b": {"curve": b, "at": 1}})
    return {
        "inbetween": 1,
        "canvas": {"width": width, "height": height, "background": "#ffffff"},
        "timing": {"fps": 24, "frames": [0, frames - 1]},
        "interpolation": {"method": "tcb", "ends": "natural"},
        "curves": curves,
        "constraints": cons,
    }
