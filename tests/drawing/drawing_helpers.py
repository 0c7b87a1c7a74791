"""Shared helpers of the drawing tests (imported as a plain module)."""

from __future__ import annotations

import numpy as np

NS = (
    'xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" '
    'xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" '
    'xmlns:sodipodi="http://sodipodi.sourceforge.net/DTD/sodipodi-0.dtd"'
)


def svg_text(body: str, root: str = 'width="100" height="100"') -> str:
    return f'<?xml version="1.0" encoding="UTF-8"?>\n<svg {NS} {root}>\n{body}\n</svg>\n'


def bezier_points(cvs: np.ndarray, closed: bool, per: int = 50) -> np.ndarray:
    """Points along a chain of cubics (closed: the last segment ends on CV 0)."""
    pts = np.concatenate([cvs, cvs[:1]]) if closed else cvs
    t = np.linspace(0.0, 1.0, per)[:, None]
    out = []
    for i in range(0, pts.shape[0] - 1, 3):
        p0, p1, p2, p3 = pts[i : i + 4]
        out.append((1 - t) ** 3 * p0 + 3 * (1 - t) ** 2 * t * p1 + 3 * (1 - t) * t**2 * p2 + t**3 * p3)
    return np.concatenate(out)
