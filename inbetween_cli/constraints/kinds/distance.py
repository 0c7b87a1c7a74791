"""``distance``: the distance between two points is ``value`` (``δ``, the first key's when not given).

Residual ``| |a − b| − δ |`` in px (scene units). A distance is not a linear map, but its
restricted form ``a = b + τ`` (the first key's offset vector, stretched to ``δ``) is an
affine one: when that form holds at every key the part is affine, kept when the weights
sum to one (docs/theory.md; Hardock 1989, §4.9).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..bounds import exact_bound, extrema, product, side_poly
from ..criteria import Criterion, affine
from ..words import FIX_QUADRATIC, NOT_LINEAR, at_t, fmt
from .base import RESTRICTED_NEAR, Array, LinearMap, PairPart, expands, register

if TYPE_CHECKING:
    from ...timeline import Rig
    from ..bounds import Bound
    from ..evaluate import Evaluator
    from ..parts import Builder


@dataclass(frozen=True, eq=False)
class DistanceParams:
    """``value`` ``δ``, and ``offset`` ``τ`` (dim,): the first key's ``a − b``, of length ``δ``."""

    value: float
    offset: Array


@dataclass(frozen=True)
class DistanceSnap:
    """Snap's plan: the parameters, and whether the keys are near the restricted form."""

    params: DistanceParams
    restricted: bool


@register
@dataclass(frozen=True, kw_only=True)
class DistancePart(PairPart[DistanceParams]):
    """``|a − b| = value``; ``value`` inferred from the first key when ``None``."""

    kind = "distance"
    unit = "px"
    value: float | None = None

    @classmethod
    def default_tolerance(cls, point_tolerance: float) -> float:
        """The scene's point tolerance."""
        return point_tolerance

    def params(self, ev: Evaluator) -> DistanceParams:
        """``δ`` (given, or ``|a − b|`` at the first key) and ``τ``."""
        i = ev.first_key(self.curves)
        gap = (ev.side(self.a, 0, i) - ev.side(self.b, 0, i))[0]
        length = float(np.linalg.norm(gap))
        value = float(self.value) if self.value is not None else length
        return DistanceParams(value, gap if self.value is None or length == 0 else gap * (value / length))

    def residual(self, ev: Evaluator, idx: slice | Array, params: DistanceParams) -> Array:
        """``| |a − b| − δ |``; shape (m,)."""
        gap = np.linalg.norm(ev.side(self.a, 0, idx) - ev.side(self.b, 0, idx), axis=1)
        return np.abs(gap - params.value)

    def linear(self, ev: Evaluator, params: DistanceParams) -> Criterion:
        """Affine when ``a = b + τ`` holds at every key (and the weights sum to one)."""
        keys = ev.key_index(self.curves)
        gap = ev.side(self.a, 0, keys) - ev.side(self.b, 0, keys)
        tau = np.asarray(params.offset)
        r = np.linalg.norm(gap - tau, axis=1)
        worst = int(np.argmax(r))
        shown = ", ".join(fmt(v) for v in tau)
        if r[worst] <= self.tolerance:
            return affine(
                ev,
                self,
                f"the offset between the two points is the same ({shown}) px at every key",
                f"restricted form a = b + τ with τ = ({shown}) holds at every key: an affine map",
            )
        return Criterion(
            False,
            "a distance is not kept by interpolation, and here the offset vector between the two points "
            f"changes between keys (by {fmt(r[worst])} px at {at_t(ev.times[keys][worst])})",
            detail=f"|a − b| is not a linear map of the CVs; its restricted form a = b + τ (τ = ({shown}) px from "
            f"the first key) fails at {at_t(ev.times[keys][worst])} by {fmt(r[worst])} px ({NOT_LINEAR})",
            fix="keep a − b the same vector at every key (then `inbetween snap` makes it exact); otherwise it "
            + FIX_QUADRATIC,
        )

    def linear_map(self, ev: Evaluator, params: DistanceParams) -> LinearMap | None:
        """The restricted form ``a − b = τ``."""
        return self.pair_map(ev, None, np.asarray(params.offset))

    def bound(self, ev: Evaluator, params: DistanceParams, span: tuple[float, float]) -> Bound | None:
        """Exact: with ``|a − b| = √p``, on a piece ``√p`` takes every value of ``[√min p, √max p]``.

        So ``| √p − δ |`` is largest at one of those two ends: where ``p`` is smallest
        or largest.
        """
        return exact_bound(ev, self, params, span, self._peaks)

    def _peaks(self, rig: Rig, lo: float, hi: float) -> list[float]:
        """Where ``p = |a − b|²`` is smallest and largest on the piece ``[lo, hi]``."""

        def dist2(a: Array, b: Array) -> Array:
            return np.sum((a - b) ** 2, axis=1)

        a, b = side_poly(rig, self.a, 0, lo, hi), side_poly(rig, self.b, 0, lo, hi)
        return extrema(product(dist2, (a, b), 2 * max(a.degree, b.degree)), lo, hi)

    def prepare_snap(self, ev: Evaluator, params: DistanceParams) -> DistanceSnap:
        """Whether every key is within :data:`RESTRICTED_NEAR` of ``a = b + τ``."""
        keys = ev.key_index(self.curves)
        gap = ev.side(self.a, 0, keys) - ev.side(self.b, 0, keys)
        scale = max(params.value, float(np.linalg.norm(params.offset)), 1e-300)
        near = bool(
            np.all(np.linalg.norm(gap - np.asarray(params.offset), axis=1) / scale <= RESTRICTED_NEAR)
        )
        return DistanceSnap(params, near)

    def snap_target(self, plan: object, rig: Rig, t: float) -> tuple[Array, Array]:
        """Near the restricted form: ``a = b + τ``; else along this key's own direction, at exactly ``δ``."""
        assert isinstance(plan, DistanceSnap)
        row, eb = self.snap_sides(rig, t)
        params = plan.params
        if plan.restricted:
            return row, eb + np.asarray(params.offset)
        ea = row @ rig.curves[self.a.curve].cvs(np.array([t]))[0]
        gap = ea - eb
        length = float(np.linalg.norm(gap))
        direction = gap / length if length else np.asarray(params.offset) / max(params.value, 1e-300)
        return row, eb + params.value * direction


@expands("distance")
def _distance(builder: Builder, c: Any) -> list[DistancePart]:
    a, b = builder.where(c.a), builder.where(c.b)
    shown = "δ" if c.value is None else f"{c.value:g}"
    label = f"distance: |{a.text} - {b.text}| = {shown}"
    tol = builder.tol(DistancePart, c.tolerance, DistancePart.unit)
    return [DistancePart(label=label, tolerance=tol, a=a, b=b, value=c.value)]
