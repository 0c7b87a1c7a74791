"""``coincide``: a stretch of one curve lies on a stretch of another, point by point (§7.3).

With ``a`` running from ``u₀`` to ``u₁`` on curve ``r`` and ``b`` from ``v₀`` to ``v₁``
on curve ``s``, the constraint is ``r(u₀ + λ (u₁ − u₀)) = s(v₀ + λ (v₁ − v₀))`` for every
``λ`` in ``[0, 1]``: a nose attached along a stretch of the snout, not at one point. A
range with ``to < from`` runs backwards.

Residual: the largest gap ``|r(u(λ)) − s(v(λ))|`` in px over :data:`SAMPLES` values of
``λ`` on each *piece* of ``[0, 1]`` (cut where either side crosses a joint of its curve,
both ends included).

At fixed ranges it is a linear map of the CVs ``A x = 0`` (Hardock 1989, §7.3):

- **whole segments of equal degree** (both ranges start and end at joints and span as
  many segments, the curves have the same degree): segment ``j`` of ``a``'s range lies
  on segment ``j`` of ``b``'s (its CVs in reverse order when exactly one range runs
  backwards), and the coincidence is the equality of their Bézier CVs, in order. For a
  Bézier curve those are its CVs; for a B-spline, the exact Bézier conversion of the
  segment (:attr:`~inbetween_cli.geom.basis.CurveBasis.bezier_pieces`), linear in its
  CVs. The segments' parameters correspond one to one because the global parameter
  runs over each segment from 0 to 1 whatever its knot spacing.
- **any other ranges**: on each piece both sides are polynomials in ``λ`` of degree at
  most ``D`` (the larger degree: a segment's restriction to a sub-interval is its exact
  subdivision), so they are equal on the piece exactly when they agree at ``D + 1``
  distinct values of ``λ``: ``D + 1`` rows of basis values per piece.

Either way the keys must hold it, and the theorem's other criteria decide like for any
linear part. ``inbetween snap`` does not move it: snap solves one row per part, a
coincidence has many.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import ceil, floor
from typing import TYPE_CHECKING, Any

import numpy as np

from ...geom.basis import CurveBasis
from ...scene.rules import resolve_param
from ..criteria import Criterion
from ..where import Where
from ..words import fmt, param_text
from .base import Array, LinearMap, Part, expands, register

if TYPE_CHECKING:
    from ..evaluate import Evaluator
    from ..parts import Builder

#: Values of λ measured on each piece of [0, 1] (both ends included).
SAMPLES = 16
#: Joints of the two sides closer than this (in λ) cut the range once.
MERGE = 1e-9
#: Rows of the linear map that differ by less than this are one row (a joint's CV).
SAME_ROW = 1e-12


@dataclass(frozen=True)
class Stretch:
    """A parameter range of a curve: ``u(λ) = lo + λ (hi − lo)``.

    Attributes
    ----------
    curve : str
    lo, hi : float
        Global parameters at ``λ = 0`` and ``λ = 1`` (``hi < lo`` runs backwards).
    text : str
        As a user says it: ``nose from 0 to 1``.
    """

    curve: str
    lo: float
    hi: float
    text: str

    def u(self, lam: Array) -> Array:
        """The global parameter at each ``λ``; shape as ``lam``."""
        return self.lo + np.asarray(lam, dtype=np.float64) * (self.hi - self.lo)

    def joints(self) -> list[float]:
        """The ``λ`` where the range crosses a joint of its curve (strictly inside)."""
        a, b = min(self.lo, self.hi), max(self.lo, self.hi)
        return [(k - self.lo) / (self.hi - self.lo) for k in range(floor(a) + 1, ceil(b))]

    def whole(self) -> bool:
        """Whether it starts and ends at joints."""
        return float(self.lo).is_integer() and float(self.hi).is_integer()

    def segment(self, basis: CurveBasis, lam0: float, lam1: float) -> int:
        """The segment of the curve holding the piece ``[lam0, lam1]`` of the range."""
        mid = float(self.u(np.array([(lam0 + lam1) / 2]))[0])
        return int(min(max(floor(mid), 0), basis.segments - 1))

    def rows(self, basis: CurveBasis, seg: int, lam: Array) -> Array:
        """Basis rows at ``λ`` of one piece, in its segment ``seg``; shape (m, n)."""
        local = self.u(lam) - seg
        return basis.matrix(np.full(local.shape[0], seg, dtype=np.int64), local)


def pieces(a: Stretch, b: Stretch) -> list[tuple[float, float]]:
    """``[0, 1]`` cut at every joint of either side (joints within :data:`MERGE` merged)."""
    cuts = sorted([0.0, 1.0, *a.joints(), *b.joints()])
    kept = [cuts[0]]
    for c in cuts[1:]:
        if c - kept[-1] > MERGE:
            kept.append(c)
    kept[-1] = 1.0
    return list(zip(kept[:-1], kept[1:], strict=True))


def sampled_rows(
    ba: CurveBasis, a: Stretch, bb: CurveBasis, b: Stretch, per_piece: int, chebyshev: bool = False
) -> tuple[Array, Array, Array]:
    """Rows of both sides at ``per_piece`` values of ``λ`` on every piece, its ends included.

    Equally spaced: the residual's (:data:`SAMPLES` per piece). Chebyshev–Lobatto
    points, ``D + 1`` per piece: the rows of the linear map (well conditioned for any
    degree up to 12).

    Returns
    -------
    lam : ndarray, shape (m,)
    rows_a : ndarray, shape (m, n_a)
    rows_b : ndarray, shape (m, n_b)
    """
    lams, ra, rb = [], [], []
    for lam0, lam1 in pieces(a, b):
        if chebyshev:
            x = (1.0 - np.cos(np.pi * np.arange(per_piece) / (per_piece - 1))) / 2
        else:
            x = np.linspace(0.0, 1.0, per_piece)
        lam = lam0 + (lam1 - lam0) * x
        lams.append(lam)
        ra.append(a.rows(ba, a.segment(ba, lam0, lam1), lam))
        rb.append(b.rows(bb, b.segment(bb, lam0, lam1), lam))
    return np.concatenate(lams), np.concatenate(ra), np.concatenate(rb)


def whole_segments(ba: CurveBasis, a: Stretch, bb: CurveBasis, b: Stretch) -> bool:
    """Whether both ranges are whole segments, as many on each side, of equal degree."""
    return a.whole() and b.whole() and abs(a.hi - a.lo) == abs(b.hi - b.lo) and ba.degree == bb.degree


def piece_rows(basis: CurveBasis, st: Stretch) -> Array:
    """The Bézier CVs of the range's segments, in the range's order: shape ((d + 1) · k, n).

    Segment by segment from ``lo`` to ``hi``; a backwards range takes each segment's
    Bézier CVs in reverse order.
    """
    d = basis.degree
    lo, hi = int(st.lo), int(st.hi)
    segs = range(lo, hi) if hi > lo else range(lo - 1, hi - 1, -1)
    out = []
    for seg in segs:
        rows = basis.bezier_pieces[(d + 1) * seg : (d + 1) * (seg + 1)]
        out.append(rows if hi > lo else rows[::-1])
    return np.concatenate(out)


def distinct(rows_a: Array, rows_b: Array) -> tuple[Array, Array]:
    """The row pairs without repeats (a joint's CV, shared by two segments, is one row)."""
    both = np.concatenate([rows_a, rows_b], axis=1)
    keep: list[int] = []
    for i in range(both.shape[0]):
        if not any(float(np.max(np.abs(both[i] - both[j]))) <= SAME_ROW for j in keep):
            keep.append(i)
    return rows_a[keep], rows_b[keep]


@dataclass(frozen=True, eq=False)
class CoincideParams:
    """The residual's ``λ`` (shape (m,)) and both sides' basis rows there, (m, n_a) and (m, n_b)."""

    lam: Array
    rows_a: Array
    rows_b: Array


@register
@dataclass(frozen=True, kw_only=True)
class CoincidePart(Part[CoincideParams]):
    """``a``'s range lies on ``b``'s, point by point (px)."""

    kind = "coincide"
    unit = "px"
    a: Stretch
    b: Stretch

    @property
    def curves(self) -> tuple[str, ...]:
        """``a``'s and ``b``'s curves, without repeats."""
        return tuple(dict.fromkeys((self.a.curve, self.b.curve)))

    @property
    def marker(self) -> Where | None:
        """The middle of ``a``'s range."""
        u = (self.a.lo + self.a.hi) / 2  # inside [0, S): never the last joint
        return Where(self.a.curve, f"{self.a.curve} at {u:g}", floor(u), u - floor(u))

    @classmethod
    def default_tolerance(cls, point_tolerance: float) -> float:
        """The scene's point tolerance."""
        return point_tolerance

    def params(self, ev: Evaluator) -> CoincideParams:
        """The residual's rows (nothing is inferred from the keys)."""
        ba, bb = ev.rig.curves[self.a.curve].basis, ev.rig.curves[self.b.curve].basis
        lam, ra, rb = sampled_rows(ba, self.a, bb, self.b, SAMPLES)
        return CoincideParams(lam, ra, rb)

    def gaps(self, ev: Evaluator, idx: slice | Array, params: CoincideParams) -> Array:
        """``|r(u(λ)) − s(v(λ))|`` at each time and sampled ``λ``; shape (m, k)."""
        pa = np.einsum("kn,mnd->mkd", params.rows_a, ev.cvs_at(self.a.curve, idx))
        pb = np.einsum("kn,mnd->mkd", params.rows_b, ev.cvs_at(self.b.curve, idx))
        gap: Array = np.linalg.norm(pa - pb, axis=2)
        return gap

    def residual(self, ev: Evaluator, idx: slice | Array, params: CoincideParams) -> Array:
        """The largest gap over the sampled ``λ``; shape (m,)."""
        out: Array = self.gaps(ev, idx, params).max(axis=1)
        return out

    def key_note(self, ev: Evaluator, idx: Array, params: CoincideParams) -> str:
        """Where along the range the gap is largest."""
        gap = self.gaps(ev, idx, params)[0]
        k = int(np.argmax(gap))
        lam = params.lam[k : k + 1]
        u, v = float(self.a.u(lam)[0]), float(self.b.u(lam)[0])
        return f"; the largest gap is {fmt(float(gap[k]))} px, between {self.a.curve} at {u:g} and {self.b.curve} at {v:g}"

    def linear(self, ev: Evaluator, params: CoincideParams) -> Criterion:
        """Always, at fixed ranges; the reason says which form."""
        ba, bb = ev.rig.curves[self.a.curve].basis, ev.rig.curves[self.b.curve].basis
        if whole_segments(ba, self.a, bb, self.b):
            order = "in reverse order" if (self.a.hi > self.a.lo) != (self.b.hi > self.b.lo) else "in order"
            return Criterion(
                True,
                f"{self.a.text} and {self.b.text} lie on each other at fixed ranges: kept by interpolation",
                detail=f"whole segments of degree {ba.degree}: their Bézier CVs are equal, {order}, a linear "
                "map of the CVs (A x = 0)",
            )
        degree = max(ba.degree, bb.degree)
        return Criterion(
            True,
            f"{self.a.text} and {self.b.text} lie on each other at fixed ranges: kept by interpolation",
            detail=f"not whole segments of one degree: between joints both are polynomials of degree {degree} "
            f"along the range, equal where they agree at {degree + 1} points, a linear map of the CVs (A x = 0)",
        )

    def linear_map(self, ev: Evaluator, params: CoincideParams) -> LinearMap | None:
        """``R_a X_a − R_b X_b = 0``: equal Bézier CVs, or equal points at ``D + 1`` values per piece.

        Repeated rows (a joint's CV) appear once; on one curve the two terms are one,
        ``(R_a − R_b) X = 0``, without its zero rows.
        """
        ba, bb = ev.rig.curves[self.a.curve].basis, ev.rig.curves[self.b.curve].basis
        if whole_segments(ba, self.a, bb, self.b):
            ra, rb = piece_rows(ba, self.a), piece_rows(bb, self.b)
        else:
            _, ra, rb = sampled_rows(ba, self.a, bb, self.b, max(ba.degree, bb.degree) + 1, chebyshev=True)
        ra, rb = distinct(ra, rb)
        dim = ev.rig.curves[self.a.curve].dim
        eye = np.eye(dim)
        if self.a.curve == self.b.curve:
            r = ra - rb
            r = r[np.max(np.abs(r), axis=1) > SAME_ROW]
            return LinearMap(((self.a.curve, r, eye),), np.zeros((r.shape[0], dim)))
        return LinearMap(((self.a.curve, ra, eye), (self.b.curve, rb, -eye)), np.zeros((ra.shape[0], dim)))


def stretch(builder: Builder, ref: Any) -> Stretch:
    """The range a scene reference (``curve``, ``from``, ``to``) names."""
    segments = builder.bases[ref.curve].segments
    lo = sum(resolve_param(ref.from_, segments))
    hi = sum(resolve_param(ref.to, segments))
    text = f"{ref.curve} from {param_text(ref.from_)} to {param_text(ref.to)}"
    return Stretch(ref.curve, float(lo), float(hi), text)


@expands("coincide")
def _coincide(builder: Builder, c: Any) -> list[CoincidePart]:
    a, b = stretch(builder, c.a), stretch(builder, c.b)
    tol = builder.tol(CoincidePart, c.tolerance, CoincidePart.unit)
    return [CoincidePart(label=f"coincide: {a.text} on {b.text}", tolerance=tol, a=a, b=b)]
