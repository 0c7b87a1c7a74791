"""Exact refinement of curves: every operation is a linear map of the CVs.

Each function returns a matrix ``A`` (and, for B-splines, the new knot vector) with
``A @ cvs`` the CVs of the same drawing described with more segments (or a higher
degree). Because refinement is a matrix applied to each key's CVs, interpolating the
refined keys over time is the same linear machinery as before, and constraints written
on a refined scene are checked like any other.

- Bézier segments are split by de Casteljau's algorithm in its blossom form: the CVs
  of the piece ``[a, b]`` of a degree-``d`` segment are the blossom values
  ``b_j = P(a, …, a, b, …, b)`` (``d - j`` times ``a``, ``j`` times ``b``) (Ramshaw 1989;
  Farin, *Curves and Surfaces for CAGD*, §4.5). Polylines are Béziers of degree 1.
- B-splines get knots by Boehm's algorithm (Boehm, "Inserting new knots into B-spline
  curves", CAD 12(4), 1980; Piegl & Tiller, *The NURBS Book*, Algorithm A5.1).
- Periodic uniform B-splines are refined by a whole factor ``m`` with the subdivision
  mask of the uniform B-spline, which keeps the knots uniform (Lane & Riesenfeld 1980).
- Degree elevation: ``Q_j = j/(d+1) P_{j-1} + (1 - j/(d+1)) P_j`` (Farin, §6.1).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from math import comb

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


# --------------------------------------------------------------------------- Bézier


def blossom_matrix(degree: int, params: Sequence[float]) -> Array:
    """Row of the blossom of a degree-``d`` segment at ``params`` (``d`` values).

    Parameters
    ----------
    degree : int
        ``d >= 1``.
    params : sequence of float, length d
        The blossom's arguments (their order does not matter).

    Returns
    -------
    ndarray, shape (d + 1,)
        ``w`` with ``w @ P`` the blossom value; ``params = (s, …, s)`` gives the point
        ``C(s)``.
    """
    if len(params) != degree:
        raise ValueError(f"a degree {degree} blossom takes {degree} parameters, not {len(params)}")
    rows = np.eye(degree + 1)
    for t in params:
        rows = (1.0 - t) * rows[:-1] + t * rows[1:]
    return rows[0]


def subsegment_matrix(degree: int, a: float, b: float) -> Array:
    """CVs of the piece ``[a, b]`` of one Bézier segment, as a matrix of its CVs.

    Parameters
    ----------
    degree : int
    a, b : float
        Local parameters, normally ``0 <= a < b <= 1``.

    Returns
    -------
    ndarray, shape (d + 1, d + 1)
        ``M`` with ``M @ P`` the CVs of the segment restricted to ``[a, b]`` and
        reparametrised to ``[0, 1]``; row ``j`` is the blossom ``P(a^{d-j}, b^j)``.
    """
    return np.stack([blossom_matrix(degree, [a] * (degree - j) + [b] * j) for j in range(degree + 1)])


def split_matrix(degree: int, s: float) -> tuple[Array, Array]:
    """Split one Bézier segment at local parameter ``s`` (de Casteljau).

    Returns
    -------
    left, right : ndarray, shape (d + 1, d + 1)
        CVs of the pieces ``[0, s]`` and ``[s, 1]`` as matrices of the segment's CVs;
        ``left[-1] == right[0]`` is the point ``C(s)``.
    """
    if not 0.0 < s < 1.0:
        raise ValueError(f"split parameter must lie strictly inside (0, 1), got {s!r}")
    return subsegment_matrix(degree, 0.0, s), subsegment_matrix(degree, s, 1.0)


def _normalise_splits(splits: Mapping[int, Sequence[float]], segments: int) -> dict[int, list[float]]:
    out: dict[int, list[float]] = {}
    for seg, params in splits.items():
        if not 0 <= int(seg) < segments:
            raise ValueError(f"segment {seg} does not exist: the curve has {segments} segments")
        vals = sorted(float(s) for s in params)
        if any(not 0.0 < s < 1.0 for s in vals):
            raise ValueError(f"split parameters of segment {seg} must lie strictly inside (0, 1)")
        if any(b <= a for a, b in zip(vals, vals[1:], strict=False)):
            raise ValueError(f"split parameters of segment {seg} must be distinct")
        if vals:
            out[int(seg)] = vals
    return out


def bezier_refine_matrix(
    degree: int, count: int, closed: bool, splits: Mapping[int, Sequence[float]]
) -> Array:
    """Split segments of a piecewise Bézier (or polyline) at local parameters.

    Parameters
    ----------
    degree, count, closed
        Degree ``d``, CV count ``n`` and closure: open curves have ``d·S + 1`` CVs,
        closed ones ``d·S`` (the last segment ends on the first CV).
    splits : mapping int -> sequence of float
        For a segment index, the local parameters in ``(0, 1)`` where it is split.

    Returns
    -------
    ndarray, shape (n + d·K, n)
        ``A`` with ``A @ cvs`` the refined CVs, ``K`` the number of splits. Segment
        ``i`` of the input becomes ``len(splits[i]) + 1`` consecutive segments; the
        curve's points are unchanged.
    """
    from .bezier import segment_count

    if degree < 1:
        raise ValueError(f"degree must be at least 1, got {degree}")
    expected_ok = count % degree == 0 if closed else (count - 1) % degree == 0
    if not expected_ok or count < (2 if closed else degree + 1):
        form = f"{degree}·S" if closed else f"{degree}·S + 1"
        raise ValueError(
            f"{'a closed' if closed else 'an open'} degree {degree} curve has {form} CVs, not {count}"
        )
    segments = segment_count(degree, count, closed)
    cuts = _normalise_splits(splits, segments)
    pieces: list[tuple[int, float, float]] = []
    for seg in range(segments):
        bounds = [0.0, *cuts.get(seg, []), 1.0]
        pieces += [(seg, a, b) for a, b in zip(bounds[:-1], bounds[1:], strict=True)]
    return bezier_pieces_matrix(degree, count, closed, pieces)


def bezier_pieces_matrix(
    degree: int, count: int, closed: bool, pieces: Sequence[tuple[int, float, float]]
) -> Array:
    """A piecewise Bézier made of pieces of the segments of another (exact).

    Parameters
    ----------
    degree, count, closed
        Degree ``d``, CV count ``n`` and closure of the curve the pieces are cut from
        (``d·S + 1`` CVs open, ``d·S`` closed).
    pieces : sequence of (int, float, float)
        ``(segment, a, b)``: the part of that segment from local parameter ``a`` to ``b``
        (``b < a`` runs it backwards), in order; each piece must end where the next one
        starts (for a closed result, the last where the first starts).

    Returns
    -------
    ndarray, shape (d·P + 1, n) open or (d·P, n) closed
        ``A`` with ``A @ cvs`` the CVs of the curve made of the ``P`` pieces; piece ``i``
        is its segment ``i``, CVs the blossoms ``P(a^{d-j}, b^j)``.
    """
    from .bezier import segment_count

    segments = segment_count(degree, count, closed)
    rows: list[Array] = []
    for seg, a, b in pieces:
        if not 0 <= int(seg) < segments:
            raise ValueError(f"segment {seg} does not exist: the curve has {segments} segments")
        cols = (degree * int(seg) + np.arange(degree + 1)) % count
        sub = subsegment_matrix(degree, float(a), float(b))
        block = np.zeros((degree + 1, count))
        for j, c in enumerate(cols.tolist()):
            block[:, c] += sub[:, j]
        if not closed and not rows:
            rows.append(block[:1])
        rows.append(block[:degree] if closed else block[1:])
    return np.concatenate(rows, axis=0)


def polyline_refine_matrix(count: int, closed: bool, splits: Mapping[int, Sequence[float]]) -> Array:
    """Insert points on polyline segments: :func:`bezier_refine_matrix` with degree 1."""
    return bezier_refine_matrix(1, count, closed, splits)


def elevate_matrix(degree: int, to: int | None = None) -> Array:
    """Exact degree elevation of one Bézier segment.

    Parameters
    ----------
    degree : int
        Input degree ``d >= 0``.
    to : int, optional
        Target degree (default ``d + 1``), at least ``d``.

    Returns
    -------
    ndarray, shape (to + 1, d + 1)
        ``E`` with ``E @ P`` the CVs of the same polynomial segment in degree ``to``;
        one step is ``Q_j = j/(d+1) P_{j-1} + (1 - j/(d+1)) P_j`` (Farin, §6.1). A line
        ``(A, B)`` becomes the cubic ``(A, (2A+B)/3, (A+2B)/3, B)``, a quadratic
        ``(A, B, C)`` the cubic ``(A, (A+2B)/3, (2B+C)/3, C)``.
    """
    target = degree + 1 if to is None else to
    if target < degree or degree < 0:
        raise ValueError(f"cannot elevate degree {degree} to {target}")
    # closed form: Q_j = Σ_i C(d, i) C(r, j - i) / C(d + r, j) P_i, r = target - d
    r = target - degree
    out = np.zeros((target + 1, degree + 1))
    for j in range(target + 1):
        for i in range(max(0, j - r), min(degree, j) + 1):
            out[j, i] = comb(degree, i) * comb(r, j - i) / comb(target, j)
    return out


def elevate_curve_matrix(degree: int, count: int, closed: bool, to: int) -> Array:
    """Degree elevation of every segment of a piecewise Bézier.

    Returns
    -------
    ndarray, shape (to·S + 1, n) open or (to·S, n) closed
    """
    from .bezier import segment_count

    segments = segment_count(degree, count, closed)
    elev = elevate_matrix(degree, to)
    rows: list[Array] = []
    for seg in range(segments):
        cols = (degree * seg + np.arange(degree + 1)) % count
        block = np.zeros((to + 1, count))
        for j, c in enumerate(cols.tolist()):
            block[:, c] += elev[:, j]
        if not closed and not rows:
            rows.append(block[:1])
        rows.append(block[:to] if closed else block[1:])
    return np.concatenate(rows, axis=0)


# --------------------------------------------------------------------------- B-splines


def insert_knot_matrix(knots: Array, degree: int, x: float) -> tuple[Array, Array]:
    """Insert one knot ``x`` into a B-spline (Boehm 1980; Piegl & Tiller A5.1, r = 1).

    With ``t_k <= x < t_{k+1}`` the new CVs are ``Q_i = P_i`` for ``i <= k - p``,
    ``Q_i = α_i P_i + (1 - α_i) P_{i-1}`` with ``α_i = (x - t_i)/(t_{i+p} - t_i)`` for
    ``k - p < i <= k``, and ``Q_i = P_{i-1}`` for ``i > k``.

    Parameters
    ----------
    knots : ndarray, shape (n + p + 1,)
    degree : int
        ``p``.
    x : float
        In the domain ``[t_p, t_n)``.

    Returns
    -------
    new_knots : ndarray, shape (n + p + 2,)
    matrix : ndarray, shape (n + 1, n)
    """
    t = np.asarray(knots, dtype=np.float64)
    p = degree
    n = t.shape[0] - p - 1
    if n < p + 1:
        raise ValueError(f"a degree {p} B-spline needs at least {p + 1} CVs, got {n}")
    if not t[p] <= x < t[n]:
        raise ValueError(f"knot {x!r} lies outside the domain [{t[p]!r}, {t[n]!r})")
    k = int(np.searchsorted(t, x, side="right")) - 1
    out = np.zeros((n + 1, n))
    for i in range(n + 1):
        if i <= k - p:
            out[i, i] = 1.0
        elif i > k:
            out[i, i - 1] = 1.0
        else:
            alpha = (x - t[i]) / (t[i + p] - t[i])
            out[i, i] = alpha
            out[i, i - 1] = 1.0 - alpha
    return np.insert(t, k + 1, x), out


def insert_knots_matrix(knots: Array, degree: int, xs: Sequence[float]) -> tuple[Array, Array]:
    """Insert several knots (repeats raise the multiplicity), one at a time.

    Returns
    -------
    new_knots : ndarray, shape (n + p + 1 + len(xs),)
    matrix : ndarray, shape (n + len(xs), n)
    """
    t = np.asarray(knots, dtype=np.float64)
    n = t.shape[0] - degree - 1
    total = np.eye(n)
    for x in sorted(float(v) for v in xs):
        t, step = insert_knot_matrix(t, degree, x)
        total = step @ total
    return t, total


def _clamp_left(knots: Array, degree: int) -> tuple[Array, Array]:
    p = degree
    t = np.asarray(knots, dtype=np.float64)
    a = t[p]
    mult = int(np.count_nonzero(t[1 : p + 1] == a))  # t_p = a, so mult >= 1
    t2, ins = insert_knots_matrix(t, p, [a] * (p - mult))
    drop = p - mult
    t3 = t2[drop:].copy()
    t3[0] = a
    return t3, ins[drop:]


def clamp_matrix(knots: Array, degree: int) -> tuple[Array, Array]:
    """Rewrite a B-spline on its domain with clamped ends (``p + 1`` equal end knots).

    The domain's end knots are inserted until they have multiplicity ``p``; the CVs
    and knots outside the domain, which no longer affect it, are dropped. The curve on
    ``[t_p, t_n]`` is unchanged and the CV count stays ``n``.

    Returns
    -------
    new_knots : ndarray, shape (n + p + 1,)
    matrix : ndarray, shape (n, n)
    """
    t = np.asarray(knots, dtype=np.float64)
    tl, left = _clamp_left(t, degree)
    # the right end: mirror the parameter, clamp the left end, mirror back
    mirrored = -tl[::-1]
    tr, right = _clamp_left(mirrored, degree)
    flip_in = np.eye(left.shape[0])[::-1]
    flip_out = np.eye(right.shape[0])[::-1]
    return -tr[::-1], flip_out @ right @ flip_in @ left


def periodic_refine_matrix(count: int, degree: int, factor: int) -> Array:
    """Split every segment of a closed (periodic uniform) B-spline into ``factor`` equal ones.

    The cardinal B-spline satisfies ``N(x) = Σ_k a_k N(m x - k)`` with ``a_k`` the
    coefficients of ``(1 + z + … + z^{m-1})^{p+1} / m^p`` (Lane & Riesenfeld 1980), so
    the refined CVs on uniform knots of spacing ``1/m`` are ``Q_j = Σ_i a_{j + (m-1)p - m i}
    P_{i mod n}``; the first new segment is the first ``1/m`` of the old first segment.

    Returns
    -------
    ndarray, shape (m n, n)
    """
    if factor < 1:
        raise ValueError(f"refinement factor must be at least 1, got {factor}")
    m, p = factor, degree
    poly = np.ones(1)
    for _ in range(p + 1):
        poly = np.convolve(poly, np.ones(m))
    mask = poly / float(m) ** p
    out = np.zeros((m * count, count))
    for j in range(m * count):
        base = j + (m - 1) * p
        # a index k = base - m i in [0, (m - 1)(p + 1)]
        lo = -(-(base - (m - 1) * (p + 1)) // m)
        hi = base // m
        for i in range(lo, hi + 1):
            out[j, i % count] += mask[base - m * i]
    return out


def normalise_knots(knots: Array, degree: int) -> Array:
    """Knots mapped affinely so that the domain ``[t_p, t_n]`` becomes ``[0, 1]``.

    An affine change of parameter leaves the curve's points unchanged.
    """
    t = np.asarray(knots, dtype=np.float64)
    n = t.shape[0] - degree - 1
    a, b = t[degree], t[n]
    if not b > a:
        raise ValueError("the knot vector's domain is empty")
    out = (t - a) / (b - a)
    out[degree] = 0.0
    out[n] = 1.0
    return out


def merged_knots(vectors: Sequence[Array], degree: int) -> Array:
    """The union, with multiplicities, of clamped knot vectors on the domain ``[0, 1]``.

    Every interior value appears as often as in the vector that has it most often.

    Returns
    -------
    ndarray, shape (N + p + 1,)
    """
    mult: dict[float, int] = {}
    for t in vectors:
        vals, counts = np.unique(np.asarray(t)[degree + 1 : -(degree + 1)], return_counts=True)
        for v, c in zip(vals.tolist(), counts.tolist(), strict=True):
            mult[v] = max(mult.get(v, 0), c)
    inner = [v for v in sorted(mult) for _ in range(mult[v])]
    return np.array([0.0] * (degree + 1) + inner + [1.0] * (degree + 1))


def knots_to_insert(knots: Array, target: Array, degree: int) -> list[float]:
    """Knots missing from ``knots`` (same domain) to reach ``target``, with multiplicity."""
    have: dict[float, int] = {}
    for v in np.asarray(knots).tolist():
        have[v] = have.get(v, 0) + 1
    want: dict[float, int] = {}
    for v in np.asarray(target).tolist():
        want[v] = want.get(v, 0) + 1
    for v, c in have.items():
        if want.get(v, 0) < c:
            raise ValueError(f"knot {v!r} has multiplicity {c}, more than the target's {want.get(v, 0)}")
    return [v for v in sorted(want) for _ in range(want[v] - have.get(v, 0))]
