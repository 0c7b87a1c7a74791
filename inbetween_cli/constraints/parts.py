"""Scene constraints → primitive parts (docs/theory.md; Hardock 1989, §4).

Each scene constraint expands, through the expansion its kind registered
(:func:`~.kinds.base.expands`: a part kind's own module, or :mod:`.composites`),
into the primitive parts of :mod:`.kinds`. :class:`Builder` is what an expansion
asks: the points a scene reference names, the curves' ends, and the tolerances.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from math import sqrt
from typing import Any

import numpy as np

from ..scene.model import CurveRef, Scene
from ..scene.rules import curve_basis, resolve_param
from . import composites  # noqa: F401  (registers the composite kinds)
from .kinds import SCENE_KINDS, Part
from .where import Where
from .words import param_text

__all__ = [
    "POINT_TOLERANCE_FRACTION",
    "Builder",
    "ConstraintSpec",
    "Part",
    "Where",
    "expand",
    "point_tolerance",
]

#: Default point tolerance as a fraction of the canvas diagonal.
POINT_TOLERANCE_FRACTION = 1e-6


@dataclass(frozen=True)
class ConstraintSpec:
    """A constraint of the scene and its primitive parts."""

    index: int
    name: str
    kind: str
    parts: tuple[Part[Any], ...] = field(default=())


def point_tolerance(scene: Scene) -> float:
    """Scene-level point tolerance: ``tolerance:`` or 1e-6 × the canvas diagonal."""
    if scene.tolerance is not None:
        return float(scene.tolerance)
    # the product's rounding noise (0.0007999999999999999 for 800 px) is dropped: 12 digits
    return float(f"{POINT_TOLERANCE_FRACTION * sqrt(scene.canvas.width**2 + scene.canvas.height**2):.12g}")


class Builder:
    """What an expansion asks of the scene: points on curves and tolerances."""

    def __init__(self, scene: Scene) -> None:
        self.scene = scene
        self.point_tol = point_tolerance(scene)
        self.bases = {name: curve_basis(c) for name, c in scene.curves.items()}

    def where(self, ref: CurveRef) -> Where:
        """The point a scene reference names: fixed, or moving when ``at`` is keyed by time."""
        basis = self.bases[ref.curve]
        if isinstance(ref.at, dict):
            moving = []
            for time, at in sorted(ref.at.items()):
                seg, local = resolve_param(at, basis.segments)
                moving.append((float(time), seg + local))
            if len({u for _, u in moving}) == 1:  # the same parameter at every time: fixed
                segs, locals_ = basis.locate(np.array([moving[0][1]]))
                return Where(ref.curve, f"{ref.curve} at {moving[0][1]:g}", int(segs[0]), float(locals_[0]))
            shown = ", ".join(f"{u:g} at t={t:g}" for t, u in moving)
            return Where(ref.curve, f"{ref.curve} at ({shown})", moving=tuple(moving))
        seg, local = resolve_param(ref.at, basis.segments)
        return Where(ref.curve, f"{ref.curve} at {param_text(ref.at)}", seg, local)

    def end(self, curve: str, which: str) -> Where:
        """The ``start`` or ``end`` of a curve."""
        segs = self.bases[curve].segments
        seg, local = (0, 0.0) if which == "start" else (segs - 1, 1.0)
        return Where(curve, f"{curve} at {which}", seg, local)

    def on(self, curve: str, at: object) -> Where:
        """The point of ``curve`` at the parameter ``at``."""
        seg, local = resolve_param(at, self.bases[curve].segments)
        return Where(curve, f"{curve} at {param_text(at)}", seg, local)

    def tol(self, kind: type[Part[Any]], override: float | None, primary: str) -> float:
        """A part's tolerance: the constraint's ``override`` if given in its unit (``primary``), else the kind's default."""
        if override is not None and kind.unit == primary:
            return float(override)
        return kind.default_tolerance(self.point_tol)

    def expand(self, index: int, c: Any) -> ConstraintSpec:
        """The parts of the scene's constraint number ``index``.

        Raises
        ------
        ValueError
            No expansion is registered for ``c.kind`` (the scene model admits none such).
        """
        fn = SCENE_KINDS.get(c.kind)
        if fn is None:
            raise ValueError(f"no expansion for constraint kind {c.kind!r}")
        return ConstraintSpec(index, c.name or f"{c.kind}-{index}", c.kind, tuple(fn(self, c)))


def expand(scene: Scene) -> tuple[ConstraintSpec, ...]:
    """Every constraint of a validated scene, expanded into parts."""
    builder = Builder(scene)
    return tuple(builder.expand(i, c) for i, c in enumerate(scene.constraints))
