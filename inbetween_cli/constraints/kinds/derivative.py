"""``derivative`` (``tangent`` is order 1): ``a^(k) = σ M b^(k)`` at two points.

Residual ``|a^(k) − σ M b^(k)| / max(|a^(k)|, |σ M b^(k)|, floor)``, relative. ``σ``
is given (``scale:``) or the least-squares ratio at the first key,
``σ = ⟨a^(k), M b^(k)⟩ / |M b^(k)|²``. At fixed parameters a linear map of the CVs
(docs/theory.md; Hardock 1989, eq. 4.5, Mickey's nose).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.polynomial import Chebyshev

from ...geom import polymax, polytime
from ..bounds import exact_bound, norm1, product, side_poly
from ..criteria import Criterion
from ..words import primed
from .base import Array, LinearMap, PairPart, expands, mapped, register
from .tangent import tangent_floor, zero_tangent_note

if TYPE_CHECKING:
    from ...timeline import Rig
    from ..bounds import Bound
    from ..evaluate import Evaluator
    from ..parts import Builder
    from ..where import Where

#: Relative tolerance of derivative (tangent) equalities: far below what the eye
#: sees, far above the ~1e-15 round-off of the guaranteed case.
DERIVATIVE_TOLERANCE = 1e-6


@dataclass(frozen=True)
class DerivativeParams:
    """``floor``: magnitude that counts as zero; ``sigma``: the scale ``σ``."""

    floor: float
    sigma: float


@register
@dataclass(frozen=True, kw_only=True)
class DerivativePart(PairPart[DerivativeParams]):
    """``a^(k) = σ M b^(k)``, ``k = order``; ``scale`` ``σ`` inferred when ``None``."""

    kind = "derivative"
    unit = "relative"
    glyph = "directions"
    scale: float | None = None
    matrix: tuple[tuple[float, ...], ...] | None = None

    @classmethod
    def default_tolerance(cls, point_tolerance: float) -> float:
        """:data:`DERIVATIVE_TOLERANCE`."""
        return DERIVATIVE_TOLERANCE

    @classmethod
    def between(
        cls,
        builder: Builder,
        a: Where,
        b: Where,
        order: int,
        scale: float | None,
        override: float | None,
        primary: str,
    ) -> DerivativePart:
        """``a^(k) = σ b^(k)``; ``primary``: unit of ``override``."""
        what = "tangent" if order == 1 else f"derivative {order}"
        sigma = "σ" if scale is None else f"{scale:g}"
        label = f"{what}: {primed(a.text)} = {sigma} · {primed(b.text)}"
        return cls(
            label=label, tolerance=builder.tol(cls, override, primary), a=a, b=b, order=order, scale=scale
        )

    def sigma(self, ev: Evaluator) -> float:
        """``σ``: given, or least squares at the first key."""
        if self.scale is not None:
            return float(self.scale)
        i = ev.first_key(self.curves)
        ea = ev.side(self.a, self.order, i)[0]
        eb = mapped(self.matrix, ev.side(self.b, self.order, i))[0]
        denom = float(eb @ eb)
        return float(ea @ eb) / denom if denom > 0 else 1.0

    def params(self, ev: Evaluator) -> DerivativeParams:
        """The floor and ``σ``."""
        return DerivativeParams(tangent_floor(ev, self, self.order), self.sigma(ev))

    def residual(self, ev: Evaluator, idx: slice | Array, params: DerivativeParams) -> Array:
        """Relative ``|a^(k) − σ M b^(k)|``; shape (m,)."""
        ea = ev.side(self.a, self.order, idx)
        eb = params.sigma * mapped(self.matrix, ev.side(self.b, self.order, idx))
        size = np.maximum(np.maximum(np.linalg.norm(ea, axis=1), np.linalg.norm(eb, axis=1)), params.floor)
        return np.linalg.norm(ea - eb, axis=1) / size

    def repair_residual(self, ev: Evaluator, idx: slice | Array, params: DerivativeParams) -> Array:
        """``(a^(k) − σ M b^(k)) / max(|a^(k)|, |σ M b^(k)|, floor)``; shape (m, dim)."""
        ea = ev.side(self.a, self.order, idx)
        eb = params.sigma * mapped(self.matrix, ev.side(self.b, self.order, idx))
        size = np.maximum(np.maximum(np.linalg.norm(ea, axis=1), np.linalg.norm(eb, axis=1)), params.floor)
        return (ea - eb) / size[:, None]

    def linear(self, ev: Evaluator, params: DerivativeParams) -> Criterion:
        """Always a linear map ``A x = 0`` at fixed parameters."""
        what = "tangent equality" if self.order == 1 else f"equality of derivatives of order {self.order}"
        return Criterion(
            True,
            f"{what} at fixed parameters: kept by interpolation",
            detail="a linear map of the CVs (A x = 0)",
        )

    def linear_map(self, ev: Evaluator, params: DerivativeParams) -> LinearMap | None:
        """``a^(k) − σ M b^(k) = 0``."""
        dim = ev.rig.curves[self.a.curve].dim
        m = np.eye(dim) if self.matrix is None else np.array(self.matrix)
        return self.pair_map(ev, params.sigma * m, None)

    def bound(self, ev: Evaluator, params: DerivativeParams, span: tuple[float, float]) -> Bound | None:
        """Exact: ``g/D`` with ``g = |a^(k) − σ M b^(k)|²`` and ``D = max(|a^(k)|², |σ M b^(k)|², floor²)``.

        Each piece is cut where two of the three cross (real roots of their
        differences), and on each part ``D`` is one polynomial: the maximum of the
        ratio is at an end or a root of ``g' D − g D'``.
        """
        return exact_bound(ev, self, params, span, lambda rig, lo, hi: self._peaks(rig, params, lo, hi))

    def _peaks(self, rig: Rig, params: DerivativeParams, lo: float, hi: float) -> list[float]:
        """``g / max(A, B, floor²)``: its exact maximum on each part where one of the three is largest.

        ``g = |a^(k) − σ M b^(k)|²``, ``A = |a^(k)|²``, ``B = |σ M b^(k)|²``; the parts are
        cut at the real roots of ``A − B``, ``A − floor²`` and ``B − floor²``.
        """
        k, sigma, floor = self.order, params.sigma, params.floor

        def scaled(b: Array) -> Array:
            return sigma * mapped(self.matrix, b)

        a, b = side_poly(rig, self.a, k, lo, hi), side_poly(rig, self.b, k, lo, hi)
        factor = 1.0 + abs(sigma) * (1.0 + norm1(self.matrix))
        g = product(
            lambda ea, eb: np.sum((ea - scaled(eb)) ** 2, axis=1), (a, b), 2 * max(a.degree, b.degree), factor
        )
        na = product(lambda ea: np.sum(ea**2, axis=1), (a,), 2 * a.degree)
        nb = product(lambda eb: np.sum(scaled(eb) ** 2, axis=1), (b,), 2 * b.degree, factor)
        fl = Chebyshev([floor * floor], domain=[lo, hi])
        cuts = np.concatenate(
            [polymax.real_roots(u - v, (lo, hi)) for u, v in ((na, nb), (na, fl), (nb, fl))]
        )
        out = [float(c) for c in cuts]
        for c0, c1 in polytime.pieces(cuts, lo, hi):
            mid = np.array([(c0 + c1) / 2.0])
            den = max((na, nb, fl), key=lambda d: float(d(mid)[0]))
            if float(den(mid)[0]) > 0:  # else g = 0 there too (a, b and the floor all zero)
                out.append(polymax.maximize_ratio(g, den, (c0, c1))[1])
        return out

    def key_note(self, ev: Evaluator, idx: Array, params: DerivativeParams) -> str:
        """A zero derivative has no direction."""
        return zero_tangent_note(
            ev, self, idx, self.order, params.floor, params.sigma, self.scale is None, "it has no direction"
        )

    def snap_target(self, plan: object, rig: Rig, t: float) -> tuple[Array, Array]:
        """``a^(k)`` onto ``σ M b^(k)`` with the σ of the scene as written."""
        assert isinstance(plan, DerivativeParams)
        row, eb = self.snap_sides(rig, t)
        return row, plan.sigma * (eb if self.matrix is None else np.array(self.matrix) @ eb)


@expands("tangent", "derivative")
def _derivative(builder: Builder, c: Any) -> list[DerivativePart]:
    order = getattr(c, "order", 1)
    return [
        DerivativePart.between(
            builder, builder.where(c.a), builder.where(c.b), order, c.scale, c.tolerance, DerivativePart.unit
        )
    ]
