"""``point``: a point of one curve equals a point of another, ``a = M b + τ``.

Residual ``|a(t) − (M b(t) + τ)|`` in px (scene units: one is a PNG pixel) (``M`` identity and ``τ`` zero
unless a transform is given). At fixed parameters it is the linear map
``A x = τ`` of the CVs (docs/theory.md; Hardock 1989, eq. 4.5), affine when ``τ ≠ 0``.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import radians
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.polynomial import Chebyshev
from numpy.polynomial import chebyshev as C

from ...geom import polymax
from ...geom.polytime import TimePoly
from ..bounds import exact_bound, norm1, product, side_poly
from ..criteria import Criterion, affine
from .base import Array, LinearMap, NoParams, PairPart, expands, mapped, register

if TYPE_CHECKING:
    from ...timeline import Rig
    from ..bounds import Bound
    from ..evaluate import Evaluator
    from ..parts import Builder
    from ..where import Where


@register
@dataclass(frozen=True, kw_only=True)
class PointPart(PairPart[NoParams]):
    """``a = M b + τ``: ``matrix`` ``M`` (dim × dim) and ``offset`` ``τ`` (dim,), or ``None``."""

    kind = "point"
    unit = "px"
    matrix: tuple[tuple[float, ...], ...] | None = None
    offset: tuple[float, ...] | None = None

    @classmethod
    def default_tolerance(cls, point_tolerance: float) -> float:
        """The scene's point tolerance."""
        return point_tolerance

    @classmethod
    def between(
        cls,
        builder: Builder,
        a: Where,
        b: Where,
        override: float | None,
        primary: str = "px",
        transform: Any = None,
    ) -> PointPart:
        """``a = b`` (or ``a = M b + τ`` with a scene ``transform``); ``primary``: unit of ``override``."""
        matrix = offset = None
        if transform is not None:
            dim = len(builder.scene.curves[a.curve].keys[0].cvs[0])
            matrix, offset = _transform(transform, dim)
        label = f"point: {a.text} = {b.text}" + (" (transformed)" if transform is not None else "")
        return cls(
            label=label, tolerance=builder.tol(cls, override, primary), a=a, b=b, matrix=matrix, offset=offset
        )

    def params(self, ev: Evaluator) -> NoParams:
        """Nothing is inferred."""
        return NoParams()

    def residual(self, ev: Evaluator, idx: slice | Array, params: NoParams) -> Array:
        """``|a − (M b + τ)|``; shape (m,)."""
        return np.linalg.norm(self.repair_residual(ev, idx, params), axis=1)

    def repair_residual(self, ev: Evaluator, idx: slice | Array, params: NoParams) -> Array:
        """``a − (M b + τ)``; shape (m, dim)."""
        ea = ev.side(self.a, 0, idx)
        target = mapped(self.matrix, ev.side(self.b, 0, idx))
        if self.offset is not None:
            target = target + np.array(self.offset)
        return ea - target

    def linear(self, ev: Evaluator, params: NoParams) -> Criterion:
        """A linear map ``A x = 0``, or affine with a translation."""
        if self.offset is not None and any(v != 0 for v in self.offset):
            return affine(
                ev, self, "a point moved by a transform with a translation", "an affine map A x = b, b ≠ 0"
            )
        return Criterion(
            True,
            "point equality at fixed parameters: kept by interpolation",
            detail="a linear map of the CVs (A x = 0)",
        )

    def linear_map(self, ev: Evaluator, params: NoParams) -> LinearMap | None:
        """``a − M b = τ``."""
        m = None if self.matrix is None else np.array(self.matrix)
        return self.pair_map(ev, m, None if self.offset is None else np.array(self.offset))

    def bound(self, ev: Evaluator, params: NoParams, span: tuple[float, float]) -> Bound | None:
        """Exact: ``|a − (M b + τ)| = √q`` with ``q`` the squared gap, so ``max √q = √max q``."""
        return exact_bound(ev, self, params, span, self._peaks)

    def _peaks(self, rig: Rig, lo: float, hi: float) -> list[float]:
        """Where ``q = |a − (M b + τ)|²`` is largest on the piece ``[lo, hi]``."""
        offset = np.array(self.offset) if self.offset is not None else 0.0
        factor = 1.0 + norm1(self.matrix) + float(np.abs(offset).sum())

        def gap2(a: Array, b: Array) -> Array:
            return np.sum((a - mapped(self.matrix, b) - offset) ** 2, axis=1)

        a, b = side_poly(rig, self.a, 0, lo, hi), side_poly(rig, self.b, 0, lo, hi)
        if self.a.moving is None and self.b.moving is None:  # the gap is a polynomial: square it exactly
            return [polymax.maximize(_gap_squared(a, b, self.matrix, offset), (lo, hi))[1]]
        return [polymax.maximize(product(gap2, (a, b), 2 * max(a.degree, b.degree), factor), (lo, hi))[1]]

    def snap_target(self, plan: object, rig: Rig, t: float) -> tuple[Array, Array]:
        """``a`` onto ``M b + τ``."""
        row, eb = self.snap_sides(rig, t)
        target = eb if self.matrix is None else np.array(self.matrix) @ eb
        if self.offset is not None:
            target = target + np.array(self.offset)
        return row, target


def _gap_squared(
    a: TimePoly, b: TimePoly, matrix: tuple[tuple[float, ...], ...] | None, offset: Array | float
) -> Chebyshev:
    """``|a − (M b + τ)|²`` from the sides' coefficients: Chebyshev products, no fit."""
    n = max(a.coef.shape[0], b.coef.shape[0])
    gap = np.zeros((n, a.coef.shape[1]))
    gap[: a.coef.shape[0]] += a.coef
    gap[: b.coef.shape[0]] -= mapped(matrix, b.coef)
    gap[0] -= offset
    q: Array = np.zeros(1)
    for d in range(gap.shape[1]):
        q = np.asarray(C.chebadd(q, C.chebmul(gap[:, d], gap[:, d])), dtype=np.float64)
    return Chebyshev(q, domain=[a.lo, a.hi])


@expands("point")
def _point(builder: Builder, c: Any) -> list[PointPart]:
    return [
        PointPart.between(builder, builder.where(c.a), builder.where(c.b), c.tolerance, "px", c.transform)
    ]


def _transform(transform: Any, dim: int) -> tuple[tuple[tuple[float, ...], ...], tuple[float, ...]]:
    """``(M, τ)`` of a :class:`~inbetween_cli.scene.model.Transform` for ``dim``-D CVs.

    A ``matrix`` gives ``[M | τ]`` (dim × (dim + 1)); else ``M = s · Rot(θ)`` in the
    first two coordinates (``s · I`` beyond) and ``τ = translate``.
    """
    matrix = getattr(transform, "matrix", None)
    if matrix is not None:
        m = np.array(matrix, dtype=np.float64)
        lin, off = m[:dim, :dim], m[:dim, dim]
    else:
        angle = radians(float(transform.rotate))
        c, s = np.cos(angle), np.sin(angle)
        lin = np.eye(dim) * float(transform.scale)
        lin[:2, :2] = float(transform.scale) * np.array([[c, -s], [s, c]])
        translate = transform.translate or [0.0] * dim
        off = np.array(translate, dtype=np.float64)
    return tuple(tuple(float(v) for v in row) for row in lin), tuple(float(v) for v in off)
