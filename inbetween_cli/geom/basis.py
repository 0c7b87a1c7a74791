"""One curve's spatial basis: segments, parameters and basis matrices.

A curve's parameter ``u`` runs over ``[0, S]`` for ``S`` segments; segment ``i``
covers ``[i, i + 1]`` and ``u = i + s`` has local parameter ``s``. At a joint
``u = i`` belongs to segment ``i`` (the last joint ``u = S`` to segment ``S - 1``);
pass ``(segment, local)`` explicitly to pick the other side of a joint.
Derivatives are taken with respect to ``u``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from math import comb, factorial

import numpy as np
from numpy.typing import NDArray

from . import bezier, bspline

Array = NDArray[np.float64]
IntArray = NDArray[np.int64]

BASES = ("bezier", "bspline", "polyline")


@dataclass(frozen=True)
class CurveBasis:
    """The spatial basis of a curve with ``count`` CVs.

    Attributes
    ----------
    kind : {"bezier", "bspline", "polyline"}
    degree : int
        Polynomial degree ``d`` of each segment (1 for a polyline).
    count : int
        Number of CVs ``n``.
    closed : bool
    knots : tuple of float, optional
        Full knot vector of an open B-spline (length ``n + d + 1``). Closed B-splines
        are periodic with uniform knots and take none.
    """

    kind: str
    degree: int
    count: int
    closed: bool = False
    knots: tuple[float, ...] | None = None

    @cached_property
    def _knots(self) -> Array:
        if self.closed:
            # periodic: CVs P_0..P_{n-1}, P_0..P_{d-1} on uniform knots, domain [d, n + d]
            return bspline.uniform_knots(self.count + self.degree, self.degree)
        if self.knots is None:
            return bspline.clamped_knots(self.count, self.degree)
        return np.asarray(self.knots, dtype=np.float64)

    @cached_property
    def _spans(self) -> IntArray:
        return bspline.spans(self._knots, self.degree)

    @property
    def segments(self) -> int:
        """Number of segments ``S``: the parameter runs over ``[0, S]``."""
        if self.kind == "bspline":
            if self.closed:
                return self.count
            return int(self._spans.shape[0])
        return bezier.segment_count(self.degree, self.count, self.closed)

    def locate(self, u: Array) -> tuple[IntArray, Array]:
        """Split global parameters into ``(segment, local)``.

        Parameters
        ----------
        u : array_like, shape (m,)
            Values in ``[0, S]`` (clipped).

        Returns
        -------
        seg : ndarray of int, shape (m,)
        local : ndarray, shape (m,)
        """
        u = np.clip(np.asarray(u, dtype=np.float64), 0.0, float(self.segments))
        seg = np.minimum(np.floor(u).astype(np.int64), self.segments - 1)
        return seg, u - seg

    def matrix(self, seg: IntArray, local: Array, order: int = 0) -> Array:
        """Basis rows: ``matrix(seg, local, k) @ cvs`` is the ``k``-th derivative.

        Parameters
        ----------
        seg : array_like of int, shape (m,)
        local : array_like, shape (m,)
        order : int

        Returns
        -------
        ndarray, shape (m, n)
        """
        seg = np.asarray(seg, dtype=np.int64)
        local = np.asarray(local, dtype=np.float64)
        if self.kind != "bspline":
            return bezier.curve_matrix(self.degree, self.count, self.closed, seg, local, order)
        knots = self._knots
        if self.closed:
            span = seg + self.degree
        else:
            span = self._spans[seg]
        width = knots[span + 1] - knots[span]
        x = knots[span] + local * width
        rows = bspline.basis_matrix(knots, self.degree, span, x, order) * (width**order)[:, None]
        if self.closed:
            folded = rows[:, : self.count].copy()
            folded[:, : self.degree] += rows[:, self.count :]
            return folded
        return rows

    def at(self, u: Array, order: int = 0) -> Array:
        """Basis rows at global parameters ``u``; shape (m, n)."""
        seg, local = self.locate(u)
        return self.matrix(seg, local, order)

    @cached_property
    def bezier_pieces(self) -> Array:
        """Exact conversion of every segment to a Bézier of the same degree.

        Each segment is a polynomial of degree ``d`` in its local parameter ``s``:
        ``f(s) = Σ_i a_i s^i`` with ``a_i = f^(i)(0)/i!``, and its Bézier CVs are
        ``b_j = Σ_{i<=j} C(j,i)/C(d,i) a_i`` (Farin, §5.6). Linear in the CVs.

        Returns
        -------
        ndarray, shape (S * (d + 1), n)
            Rows ``j + (d + 1) i`` give Bézier CV ``j`` of segment ``i``.
        """
        d, segs = self.degree, self.segments
        if self.kind != "bspline":
            seg = np.repeat(np.arange(segs), d + 1)
            cv = np.tile(np.arange(d + 1), segs)
            out = np.zeros((segs * (d + 1), self.count))
            out[np.arange(seg.shape[0]), (d * seg + cv) % self.count] = 1.0
            return out
        seg = np.arange(segs)
        zero = np.zeros(segs)
        power = [self.matrix(seg, zero, i) / factorial(i) for i in range(d + 1)]
        out = np.zeros((segs, d + 1, self.count))
        for j in range(d + 1):
            for i in range(j + 1):
                out[:, j] += comb(j, i) / comb(d, i) * power[i]
        return out.reshape(segs * (d + 1), self.count)

    @cached_property
    def gaps(self) -> tuple[int, ...]:
        """Segments that do not start where the previous segment ends, in order.

        Only an open B-spline has them: at an interior knot of multiplicity ``m``
        the curve is ``C^{p-m}``, so where ``m > p`` (the segments on either side
        of it use disjoint CVs) the curve jumps and the next segment starts a new
        piece of the path. Known from the knot vector alone: a gap is drawn as a
        move even in a frame where its two ends happen to coincide. Bézier curves,
        polylines and closed (periodic uniform) B-splines have none.

        Returns
        -------
        tuple of int
            Indices ``i`` (``0 < i < S``) of the segments that start a new piece.
        """
        if self.kind != "bspline" or self.closed:
            return ()
        # consecutive non-empty spans s_a < s_b meet at a knot of multiplicity s_b - s_a
        mult = np.diff(self._spans)
        return tuple(int(i) + 1 for i in np.flatnonzero(mult > self.degree))

    @property
    def runs(self) -> tuple[tuple[int, int], ...]:
        """Segment ranges ``[first, stop)`` of the curve's connected pieces (split at :attr:`gaps`)."""
        bounds = (0, *self.gaps, self.segments)
        return tuple(zip(bounds[:-1], bounds[1:], strict=True))

    def path_moves(self, per_segment: int) -> tuple[int, ...]:
        """Where pieces after the first start in a path of ``per_segment`` points per segment.

        The path holds, for each piece of :attr:`runs`, its start point and then
        ``per_segment`` points per segment (3 for :attr:`cubic_pieces`, 1 for
        :attr:`line_pieces`).

        Returns
        -------
        tuple of int
            Point indices of the starts of the second and later pieces (SVG ``M``).
        """
        out, at = [], 0
        for first, stop in self.runs[:-1]:
            at += 1 + per_segment * (stop - first)
            out.append(at)
        return tuple(out)

    def _path_rows(self, pieces: Array) -> Array:
        """Path rows of Bézier ``pieces`` ``(S, k + 1, n)``: per run, its start then ``k`` rows a segment."""
        rows = []
        for first, stop in self.runs:
            rows.append(pieces[first, 0][None])
            rows.append(pieces[first:stop, 1:].reshape(-1, self.count))
        return np.concatenate(rows, axis=0)

    @cached_property
    def cubic_pieces(self) -> Array | None:
        """Exact cubic Bézier path matrix when the degree is 2 or 3, else ``None``.

        Returns
        -------
        ndarray, shape (3 S + R, n)
            For each of the ``R`` connected pieces (:attr:`runs`; one unless the
            curve has :attr:`gaps`): its start point, then three CVs per segment
            (``C`` command operands). The starts after the first are at
            ``path_moves(3)``.
        """
        d, segs = self.degree, self.segments
        if d not in (2, 3):
            return None
        pieces = self.bezier_pieces.reshape(segs, d + 1, self.count)
        if d == 2:  # degree elevation: exact
            b0, b1, b2 = pieces[:, 0], pieces[:, 1], pieces[:, 2]
            pieces = np.stack([b0, (b0 + 2 * b1) / 3, (2 * b1 + b2) / 3, b2], axis=1)
        return self._path_rows(pieces)

    @cached_property
    def line_pieces(self) -> Array | None:
        """Polyline path matrix when the degree is 1, else ``None``.

        Returns
        -------
        ndarray, shape (S + R, n)
            For each of the ``R`` connected pieces (:attr:`runs`): its start point,
            then one end point per segment (``L`` operands); later starts at
            ``path_moves(1)``.
        """
        if self.degree != 1:
            return None
        return self._path_rows(self.bezier_pieces.reshape(self.segments, 2, self.count))
