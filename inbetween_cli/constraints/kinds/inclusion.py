"""``inside`` / ``outside``: a curve lies inside (outside) a closed curve ``of``.

Residual: the penetration depth, in px (scene units), of points sampled along the curve
(:data:`INCLUSION_SAMPLES` per segment) against ``of`` flattened to a polygon
(:func:`~inbetween_cli.geom.shapes.penetration`). An inequality over every point of
the curve, never a linear map: only measured (docs/theory.md; Hardock 1989, §4.9).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from ...geom import shapes
from ...geom.bezier import flatten
from ..criteria import Criterion
from ..words import FIX_INEQUALITY
from .base import Array, NoParams, Part, expands, register

if TYPE_CHECKING:
    from ..evaluate import Evaluator
    from ..parts import Builder

#: Points sampled per segment to measure inclusion.
INCLUSION_SAMPLES = 16
#: Flattening tolerance of the ``of`` curve's polygon, in scene units.
FLATNESS = 0.05


@dataclass(frozen=True, kw_only=True)
class InclusionPart(Part[NoParams]):
    """``curve`` lies on the ``inside`` (or outside) of the closed curve ``of``."""

    unit = "px"
    inside: ClassVar[bool]
    curve: str
    of: str

    @property
    def curves(self) -> tuple[str, ...]:
        """The curve and ``of``, without repeats."""
        return tuple(dict.fromkeys((self.curve, self.of)))

    @classmethod
    def default_tolerance(cls, point_tolerance: float) -> float:
        """The scene's point tolerance."""
        return point_tolerance

    def params(self, ev: Evaluator) -> NoParams:
        """Nothing is inferred."""
        return NoParams()

    def residual(self, ev: Evaluator, idx: slice | Array, params: NoParams) -> Array:
        """Penetration depth at each time; shape (m,). One polygon per time, points vectorized."""
        basis = ev.rig.curves[self.curve].basis
        u = np.linspace(0.0, basis.segments, basis.segments * INCLUSION_SAMPLES + 1)
        pts = np.einsum("qn,mnd->mqd", basis.at(u), ev.cvs_at(self.curve, idx)[..., :2])
        of_rig = ev.rig.curves[self.of]
        pieces = np.einsum("rn,mnd->mrd", of_rig.basis.bezier_pieces, ev.cvs_at(self.of, idx)[..., :2])
        d1 = of_rig.basis.degree + 1
        out = np.empty(pts.shape[0])
        for i in range(pts.shape[0]):
            polygon = flatten(pieces[i].reshape(-1, d1, 2), FLATNESS)[:-1]
            out[i] = shapes.penetration(pts[i], polygon, self.inside)
        return out

    def linear(self, ev: Evaluator, params: NoParams) -> Criterion:
        """Never: an inequality."""
        return Criterion(
            False,
            'inclusion is an inequality over every point of the curve, not a linear map (docs/theory.md, "What is not a linear map")',
            FIX_INEQUALITY,
        )


@register
@dataclass(frozen=True, kw_only=True)
class InsidePart(InclusionPart):
    """``curve`` lies inside ``of``."""

    kind = "inside"
    inside = True


@register
@dataclass(frozen=True, kw_only=True)
class OutsidePart(InclusionPart):
    """``curve`` lies outside ``of``."""

    kind = "outside"
    inside = False


@expands("inside", "outside")
def _inclusion(builder: Builder, c: Any) -> list[InclusionPart]:
    cls = InsidePart if c.kind == "inside" else OutsidePart
    tol = builder.tol(cls, c.tolerance, cls.unit)
    return [cls(label=f"{c.kind}: {c.curve} {c.kind} {c.of}", tolerance=tol, curve=c.curve, of=c.of)]
