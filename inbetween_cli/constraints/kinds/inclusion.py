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
from ..words import FIX_INEQUALITY, NOT_LINEAR
from .base import Array, NoParams, Part, expands, register

if TYPE_CHECKING:
    from ..evaluate import Evaluator
    from ..parts import Builder

#: Points sampled per segment to measure inclusion.
INCLUSION_SAMPLES = 16
#: Flattening tolerance of the ``of`` curve's polygon, in scene units.
FLATNESS = 0.05


@dataclass(frozen=True, kw_only=True)
class OutlinePart(Part[NoParams]):
    """``curve`` measured against the outline of ``of``: a penetration depth in px, never linear.

    Shared by inside/outside and above/below (:mod:`.side`): points sampled along ``curve``
    (:attr:`samples` per segment) against ``of`` flattened within :attr:`flatness`, one
    outline per time; a subclass gives :meth:`depth` (and :attr:`noun` for the words).
    """

    unit = "px"
    #: Points sampled per segment of ``curve``.
    samples: ClassVar[int]
    #: Flattening tolerance of ``of``, in scene units.
    flatness: ClassVar[float]
    #: Drop the outline's repeated last vertex (a closed polygon) before :meth:`depth`.
    polygon: ClassVar[bool]
    #: What the linear criterion's reason calls this kind of part.
    noun: ClassVar[str]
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

    def depth(self, points: Array, outline: Array) -> float:
        """Penetration depth of ``points`` (q, 2) past ``outline`` (r, 2)."""
        raise NotImplementedError

    def residual(self, ev: Evaluator, idx: slice | Array, params: NoParams) -> Array:
        """Penetration depth at each time; shape (m,). One outline per time, points vectorized."""
        basis = ev.rig.curves[self.curve].basis
        u = np.linspace(0.0, basis.segments, basis.segments * self.samples + 1)
        pts = np.einsum("qn,mnd->mqd", basis.at(u), ev.cvs_at(self.curve, idx)[..., :2])
        of_rig = ev.rig.curves[self.of]
        pieces = np.einsum("rn,mnd->mrd", of_rig.basis.bezier_pieces, ev.cvs_at(self.of, idx)[..., :2])
        d1 = of_rig.basis.degree + 1
        out = np.empty(pts.shape[0])
        for i in range(pts.shape[0]):
            outline = flatten(pieces[i].reshape(-1, d1, 2), self.flatness)
            out[i] = self.depth(pts[i], outline[:-1] if self.polygon else outline)
        return out

    def linear(self, ev: Evaluator, params: NoParams) -> Criterion:
        """Never: an inequality."""
        return Criterion(
            False,
            f"{self.noun} can break between keys: an inequality that every point of the curve must meet "
            "is not kept by interpolation",
            FIX_INEQUALITY,
            detail=f"an inequality over every point of the curve, not a linear map ({NOT_LINEAR})",
        )


def expand_outline(builder: Builder, c: Any, classes: dict[str, type[OutlinePart]]) -> list[OutlinePart]:
    """The one part of a ``curve``/``of`` constraint, of the class its kind names."""
    cls = classes[c.kind]
    tol = builder.tol(cls, c.tolerance, cls.unit)
    return [cls(label=f"{c.kind}: {c.curve} {c.kind} {c.of}", tolerance=tol, curve=c.curve, of=c.of)]


@dataclass(frozen=True, kw_only=True)
class InclusionPart(OutlinePart):
    """``curve`` lies on the ``inside`` (or outside) of the closed curve ``of``."""

    inside: ClassVar[bool]
    samples = INCLUSION_SAMPLES
    flatness = FLATNESS
    polygon = True
    noun = "inclusion"

    def depth(self, points: Array, outline: Array) -> float:
        """Even–odd penetration depth (:func:`shapes.penetration`)."""
        return float(shapes.penetration(points, outline, self.inside))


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
def _inclusion(builder: Builder, c: Any) -> list[OutlinePart]:
    return expand_outline(builder, c, {"inside": InsidePart, "outside": OutsidePart})
