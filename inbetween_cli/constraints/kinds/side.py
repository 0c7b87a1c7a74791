"""``above`` / ``below``: a curve stays on one side of ``of`` (a floor, a ceiling), measured vertically.

``of`` may be open (a line, a polyline, a curve) or closed. "Above" is the side of
smaller y, as the canvas is drawn (y grows downward). A point ``p`` of the curve is
*below* ``of`` when, at ``p.x``, some point of ``of`` has a smaller y than ``p.y``;
outside the x-span of ``of`` there is no constraint. Where ``of`` passes over ``p.x``
more than once (a fold, a closed curve), the strictest crossing counts: the highest
for ``above``, the lowest for ``below``.

Residual: the penetration depth, in px (scene units), the largest vertical distance by
which points sampled along the curve (:data:`SIDE_SAMPLES` per segment) lie past
``of`` (flattened to a polyline within :data:`FLATNESS`); 0 when none does. An
inequality over every point of the curve, never a linear map: only measured.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from .base import Array, expands, register
from .inclusion import OutlinePart, expand_outline

if TYPE_CHECKING:
    from ..parts import Builder

#: Points sampled per segment of the curve.
SIDE_SAMPLES = 64
#: Flattening tolerance of ``of``'s polyline, in scene units.
FLATNESS = 0.01


def vertical_depth(points: Array, polyline: Array, above: bool) -> float:
    """How far ``points`` (q, 2) reach vertically past ``polyline`` (e, 2) on the wrong side.

    ``above``: a point is wrong where it is lower (larger y) than the highest crossing
    of the polyline at its x; else where it is higher than the lowest crossing. Points
    outside the polyline's x-span count as 0.

    Returns
    -------
    float
        The largest depth, in the points' unit; 0 when no point is past the polyline.
    """
    if polyline.shape[0] < 2 or points.shape[0] == 0:
        return 0.0
    x0, y0 = polyline[:-1, 0], polyline[:-1, 1]
    x1, y1 = polyline[1:, 0], polyline[1:, 1]
    px, py = points[:, :1], points[:, 1:2]  # (q, 1)
    lo, hi = np.minimum(x0, x1), np.maximum(x0, x1)
    spans = (px >= lo) & (px <= hi)  # (q, e)
    dx = x1 - x0
    flat = dx == 0
    frac = np.where(flat, 0.0, (px - x0) / np.where(flat, 1.0, dx))
    y = y0 + frac * (y1 - y0)
    if above:  # a vertical edge spans its whole y range: its highest point counts
        y = np.where(flat, np.minimum(y0, y1), y)
        floor = np.where(spans, y, np.inf).min(axis=1)
        depth = py[:, 0] - floor
    else:
        y = np.where(flat, np.maximum(y0, y1), y)
        ceiling = np.where(spans, y, -np.inf).max(axis=1)
        depth = ceiling - py[:, 0]
    depth = np.where(np.isfinite(depth), depth, 0.0)
    return float(max(depth.max(), 0.0))


@dataclass(frozen=True, kw_only=True)
class SidePart(OutlinePart):
    """``curve`` stays above (or below) ``of``, measured vertically."""

    above: ClassVar[bool]
    samples = SIDE_SAMPLES
    flatness = FLATNESS
    polygon = False

    @property
    def noun(self) -> str:  # type: ignore[override]  # the kind's own name: "above", "below"
        """The kind's name."""
        return self.kind

    def depth(self, points: Array, outline: Array) -> float:
        """Vertical penetration depth (:func:`vertical_depth`)."""
        return vertical_depth(points, outline, self.above)


@register
@dataclass(frozen=True, kw_only=True)
class AbovePart(SidePart):
    """``curve`` stays above ``of`` (smaller y)."""

    kind = "above"
    above = True


@register
@dataclass(frozen=True, kw_only=True)
class BelowPart(SidePart):
    """``curve`` stays below ``of`` (larger y)."""

    kind = "below"
    above = False


@expands("above", "below")
def _side(builder: Builder, c: Any) -> list[OutlinePart]:
    return expand_outline(builder, c, {"above": AbovePart, "below": BelowPart})
