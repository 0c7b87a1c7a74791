"""Small synthetic animations for the animation writers' tests (no scene, no pipeline)."""

from __future__ import annotations

import numpy as np

from inbetween_cli.render.frame import Frame, FramePath, PathStyle

RED, BLUE, BLACK, WHITE = (220, 30, 40, 255), (20, 60, 200, 255), (0, 0, 0, 255), (255, 255, 255, 255)


def circle(cx: float, cy: float, r: float) -> np.ndarray:
    """A closed cubic circle: start point, then 3 points per segment, last point = first."""
    k = 0.5522847498 * r
    p = [(cx + r, cy), (cx + r, cy + k), (cx + k, cy + r), (cx, cy + r), (cx - k, cy + r), (cx - r, cy + k)]
    p += [(cx - r, cy), (cx - r, cy - k), (cx - k, cy - r), (cx, cy - r), (cx + k, cy - r), (cx + r, cy - k)]
    p += [(cx + r, cy)]
    return np.array(p, dtype=np.float64)


def frame(number: int, width: int = 64, height: int = 48, background=WHITE, on: int = 1) -> Frame:
    """Frame ``number``: a red ball with a black outline moving right, a blue line; held ``on`` frames."""
    t = (number // on) * on
    ball = FramePath("ball", "cubic", circle(12 + t % 40, height / 2, 9), True, PathStyle(BLACK, 2.0, RED))
    line = np.array([[4.0, 4.0 + t % 7], [width - 4.0, 8.0], [width - 4.0, height - 4.0]])
    stroke = FramePath("line", "line", line, False, PathStyle(BLUE, 3.0, None))
    return Frame(number, width, height, background, (ball, stroke))


def frames(count: int, first: int = 0, **kw) -> list[Frame]:
    return [frame(first + i, **kw) for i in range(count)]
