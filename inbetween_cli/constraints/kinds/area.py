"""``area``: a closed curve encloses ``value`` (``A₀``, the first key's when not given).

Residual ``100 · | |A(t)| − A₀ | / max(A₀, floor)``, in percent of ``A₀``, with ``A`` the signed area of
the curve (:func:`~inbetween_cli.geom.shapes.signed_area`). Quadratic in the CVs, so
never a linear map: only measured (docs/theory.md; Hardock 1989, §4.11).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ...geom import polymax, polytime, shapes
from ..bounds import cv_poly, exact_bound, extrema
from ..criteria import Criterion
from ..words import FIX_QUADRATIC, NOT_LINEAR, fmt
from .base import Array, Part, expands, register

if TYPE_CHECKING:
    from ...timeline import Rig
    from ..bounds import Bound
    from ..evaluate import Evaluator
    from ..parts import Builder

#: Tolerance of areas, in percent of A₀: keys drawn at 3 decimals of a pixel on a
#: 100 px shape already differ by ~2e-3 %.
AREA_TOLERANCE = 0.01
#: Area references smaller than this fraction of the curve's squared extent (and
#: than this many square scene units) count as zero (see :meth:`AreaPart.params`).
AREA_FLOOR = 1e-9


@dataclass(frozen=True)
class AreaParams:
    """``floor``: the area that counts as zero; ``value``: ``A₀``."""

    floor: float
    value: float


@register
@dataclass(frozen=True, kw_only=True)
class AreaPart(Part[AreaParams]):
    """``curve`` encloses ``value``."""

    kind = "area"
    unit = "% of A₀"
    curve: str
    value: float | None = None

    @property
    def curves(self) -> tuple[str, ...]:
        """The curve."""
        return (self.curve,)

    @classmethod
    def default_tolerance(cls, point_tolerance: float) -> float:
        """:data:`AREA_TOLERANCE`."""
        return AREA_TOLERANCE

    def params(self, ev: Evaluator) -> AreaParams:
        """``A₀`` (given, or at the first key) and the floor ``AREA_FLOOR · max(extent², 1)``.

        A reference area below a billionth of the curve's squared extent (a curve
        collapsed to a point, a figure-eight whose lobes cancel) counts as zero: the
        residual is then relative to that floor, not to rounding noise.
        """
        keys = ev.rig.curves[self.curve].keys[..., :2]
        extent = float(np.ptp(keys.reshape(-1, 2), axis=0).max()) if keys.size else 0.0
        floor = AREA_FLOOR * max(extent * extent, 1.0)
        if self.value is not None:
            return AreaParams(floor, float(self.value))
        i = ev.first_key(self.curves)
        return AreaParams(
            floor,
            float(abs(shapes.signed_area(ev.rig.curves[self.curve].basis, ev.cvs_at(self.curve, i))[0])),
        )

    def residual(self, ev: Evaluator, idx: slice | Array, params: AreaParams) -> Array:
        """``100 · | |A| − A₀ | / max(A₀, floor)`` (percent); shape (m,)."""
        area = np.abs(shapes.signed_area(ev.rig.curves[self.curve].basis, ev.cvs_at(self.curve, idx)))
        return 100.0 * np.abs(area - params.value) / max(params.value, params.floor)

    def note(self, params: AreaParams) -> str:
        """``A₀`` in square pixels."""
        return f"A₀ = {fmt(params.value)} px²"

    def bound(self, ev: Evaluator, params: AreaParams, span: tuple[float, float]) -> Bound | None:
        """Exact: ``A(t)`` is quadratic in the CVs, a polynomial of degree ``2 d`` on each piece.

        It is interpolated from the exact area (Green's theorem, exact Gauss–Legendre,
        see :func:`~inbetween_cli.geom.shapes.signed_area`) at ``2 d + 1`` times;
        ``| |A| − A₀ | / max(A₀, floor)`` is largest at an end of the range of ``|A|``
        on the piece.
        """
        return exact_bound(ev, self, params, span, self._peaks)

    def _peaks(self, rig: Rig, lo: float, hi: float) -> list[float]:
        """``| |A| − A₀ |`` is largest where ``A`` is smallest or largest, or where it is 0."""
        basis = rig.curves[self.curve].basis
        x, deg = cv_poly(rig, self.curve, lo, hi)
        size = float(np.abs(x.coef).sum())
        area = polytime.fit(lambda t: shapes.signed_area(basis, x(t)), lo, hi, 2 * deg, size * size).scalar()
        return extrema(area, lo, hi) + [float(r) for r in polymax.real_roots(area, (lo, hi))[:1]]

    def linear(self, ev: Evaluator, params: AreaParams) -> Criterion:
        """Never: quadratic in the CVs."""
        return Criterion(
            False,
            f"{self.curve}'s area can change between keys: an area is not kept by interpolation",
            FIX_QUADRATIC,
            detail=f"an area is quadratic in the CVs, not a linear map ({NOT_LINEAR})",
        )


@expands("area")
def _area(builder: Builder, c: Any) -> list[AreaPart]:
    shown = "A₀" if c.value is None else f"{c.value:g}"
    tol = builder.tol(AreaPart, c.tolerance, AreaPart.unit)
    return [AreaPart(label=f"area: {c.curve} encloses {shown}", tolerance=tol, curve=c.curve, value=c.value)]
