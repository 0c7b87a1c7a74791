"""Make the keys of one curve compatible: same CV count, corresponding starts and directions.

Keys drawn by hand have different segment counts, start points and directions.
:func:`correspond` refines every key by exact subdivision (:mod:`.refine`), so each key's
drawing is unchanged, and chooses, for closed curves, the start joint and the direction
that make neighbouring keys correspond. What is done to key ``k`` is one matrix
``A_k`` with ``refined_k = A_k @ keys[k]``: a linear map of that key's CVs.

The rules (also stated in :func:`correspond`):

1. **Direction and start** (before refinement, key ``0`` fixed, key ``k`` aligned to the
   aligned key ``k - 1``). Both keys are resampled at ``M`` points evenly spaced in arc
   length from their starts, and the candidate with the smallest sum of squared
   distances between corresponding samples wins; ties go to the smaller shift, then to
   the drawn direction.

   - Closed curves: every joint of key ``k`` in both directions is a candidate start.
     When key ``k`` has fewer segments than the most detailed key it has to be split
     anyway, so any of ``M`` evenly spaced arc-length positions is a candidate too;
     such a start is split off (exactly) only when it beats the best existing joint by
     more than :data:`NEW_START_GAIN` of that joint's cost.
   - Open curves: key ``k`` is reversed only when its reversed cost is below
     ``reverse_ratio`` (default :data:`OPEN_REVERSE_RATIO`) times its drawn cost: a
     stroke drawn the other way round, not a stroke that merely turned.

2. **Where to split** (Bézier and polyline). Let ``S`` be the largest segment count; a
   key with fewer segments is matched against the nearest key (in key order, the earlier
   on a tie) that has ``S``. Joints are placed by relative arc length: each existing joint
   of the key is paired, in order, with one joint of the reference so that the sum of
   squared differences of their relative arc-length positions is least (dynamic
   programming); every unpaired reference joint becomes a new joint of the key, placed in
   the key's segment between the paired neighbours at the same proportion of arc length
   as in the reference. So two keys that both have a joint at a corner keep those
   corners together, and a key of two segments opposite one of four whose joints are at
   arc-length quarters is split at its own arc-length quarters.

3. **B-splines** have one knot vector for all keys. Open ones are first rewritten with
   clamped ends (exact, :func:`.refine.clamp_matrix`), their domain mapped to ``[0, 1]``,
   and every key gets the knots of every other (the union, with multiplicities) by Boehm
   insertion: the common knot vector is explicit. Closed (periodic uniform) B-splines can
   keep uniform knots only when every segment is split into the same whole number of
   parts, so all keys are refined to the least common multiple of their counts (refused
   when that is more than :data:`MAX_PERIODIC_GROWTH` times the largest count), then
   aligned over their joints.

4. **Smooth joints stay smooth** (Bézier and polyline; after rules 1 and 2). A joint is
   *smooth* in a key when both its handles are non-zero and point the same way within
   :data:`SMOOTH_ANGLE`. Any blend of keys (every interpolation here is linear in the
   CVs) is smooth at a joint smooth in every key exactly when the handle ratio
   ``|out| / |in|`` is the same in every key, or the keys' tangents there are parallel.
   Refinement sets ratios: splitting a segment at local ``s`` gives the new joint the
   ratio ``(1 - s) / s`` and scales the handles at the segment's two ends by ``s`` and
   ``1 - s``. So the joints rules 1 and 2 added (a split-off start included) are moved,
   jointly over every refined key, to minimise

   ``Σ_{pairs of keys} Σ_{smooth joints} |ô - î|² + PLACEMENT_WEIGHT · Σ_{added joints} (Δ / L)²``

   where ``ô``, ``î`` are the unit out and in handles of the inbetween halfway between
   the two keys (``|ô - î| = 2 sin(θ/2)``, ``θ`` its kink angle; to first order the
   mismatch of log ratios times the sine of the angle between the two keys' tangents),
   pairs of two unrefined keys left out, and ``Δ`` an added joint's arc-length
   displacement from where rules 1 and 2 put it, ``L`` the curve's length. Each added
   joint stays within :data:`RATIO_WINDOW` of the arc length to the joints beside it in
   its segment of the key as given; projected Gauss–Newton (a few iterations).

   Guaranteed: every key still draws exactly what it drew (the result is exact
   subdivision of the key as given, rebuilt from it); the result is deterministic; every
   added joint stays in its window; and the sum is never larger than at rules 1 and 2's
   placement (a step is taken only when it lowers the sum). Minimised: the sum. Where
   positions that give every smooth joint the same ratio in every key exist within the
   windows, the minimum is zero and Gauss–Newton, started at rules 1 and 2's placement,
   reaches it (ratios equal within about ``1e-9``; every blend of the keys is then
   smooth there). Otherwise a bend remains: one split sets the ratios of three joints
   (the new one and the segment's two ends) and only the pieces' parameters move, so the
   ratios wanted may be out of reach (``samples/drawn/face.svg``'s head: its key of 6
   nodes has equal handles where the circle of 8 has them too, beside a segment that
   must be split). Corners (not smooth in some key) are not constrained; where no smooth
   joint is at stake (corners only, or straight strokes whose tangents stay parallel),
   added joints stay where arc length put them: :data:`PLACEMENT_WEIGHT` is tiny, arc
   length only breaks ties.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from math import lcm

import numpy as np
from numpy.typing import NDArray

from . import bspline, refine
from .basis import BASES, CurveBasis

Array = NDArray[np.float64]

#: Arc-length samples per segment for the arc-length tables (chords of ``1/64`` of a
#: segment: the relative error of a cubic's arc length is ``O(64^-2)``, ample to place
#: joints; exactness of the refinement does not depend on it).
ARC_SAMPLES = 64
#: Samples compared between neighbouring keys: ``16`` per segment of the most detailed
#: key, within these bounds.
MATCH_SAMPLES = (64, 1024)
#: An open key is reversed when its reversed cost is below this fraction of its cost.
OPEN_REVERSE_RATIO = 0.5
#: A closed key's start moves off its joints only when that lowers the cost by this fraction.
NEW_START_GAIN = 0.01
#: Closed B-splines: the common segment count is at most this times the largest count.
MAX_PERIODIC_GROWTH = 4
#: A joint is smooth (G1) when its two handles point within this angle (radians) of each other.
SMOOTH_ANGLE = float(np.radians(1.0))
#: Weight of the arc-length displacement of an added joint (relative to the curve's length)
#: against the mismatch of log handle ratios, both squared (rule 4).
PLACEMENT_WEIGHT = 1e-12
#: Gauss–Newton iterations of rule 4 (it converges in a few).
RATIO_ITERATIONS = 60
#: Gauss–Legendre points per arc-length integral of rule 4.
RATIO_QUADRATURE = 16
_GAUSS = np.polynomial.legendre.leggauss(RATIO_QUADRATURE)
#: Rule 4 moves an added joint at most this fraction of the arc length to its neighbours.
RATIO_WINDOW = 1.0 / 3.0


@dataclass(frozen=True, eq=False)
class KeyChange:
    """What :func:`correspond` did to one key.

    Attributes
    ----------
    segments_before, segments_after : int
    shift : int
        Closed curves: the joint (segment index) of the key as given where the result
        starts; when a new start was split off, the segment that was split. 0 for open
        curves.
    start : float
        The parameter ``u`` of the key as given where the result starts (``shift`` unless
        a new start was split off; for a reversed open curve, ``segments_before``).
    reversed : bool
        The result runs the other way round.
    joints : tuple of float
        For each segment of the result, the parameter ``u`` of the key as given where it
        starts (length ``segments_after``).
    matrix : ndarray, shape (n_after, n_before)
        The result's CVs are ``matrix @ key``.
    """

    segments_before: int
    segments_after: int
    shift: int
    start: float
    reversed: bool
    joints: tuple[float, ...]
    matrix: Array

    @property
    def added(self) -> tuple[float, ...]:
        """Parameters ``u`` of the key as given where new joints were split in."""
        return tuple(u for u in self.joints if u != round(u))

    @property
    def changed(self) -> bool:
        """Anything other than the identity was done."""
        return bool(
            self.segments_after != self.segments_before or self.shift or self.reversed or self.start != 0.0
        )

    def describe(self) -> str:
        """A short summary such as ``"3 -> 4 segments, starts at joint 1, reversed"``."""
        parts = [f"{self.segments_before} -> {self.segments_after} segments"]
        if self.start != self.shift:
            parts.append(f"starts at u={self.start:.6g} (split off)")
        elif self.shift:
            parts.append(f"starts at joint {self.shift}")
        if self.reversed:
            parts.append("reversed")
        return ", ".join(parts)


@dataclass(frozen=True, eq=False)
class Correspondence:
    """Compatible keys of one curve.

    Attributes
    ----------
    keys : tuple of ndarray, each shape (n, dim)
        The refined keys, all with the same shape.
    knots : tuple of float, optional
        The common explicit knot vector (length ``n + degree + 1``) of an open
        B-spline; ``None`` otherwise (closed B-splines keep uniform periodic knots).
    changes : tuple of KeyChange
        Per key, what was done.
    """

    keys: tuple[Array, ...]
    knots: tuple[float, ...] | None
    changes: tuple[KeyChange, ...]

    @property
    def count(self) -> int:
        """CVs per key."""
        return int(self.keys[0].shape[0])

    def basis(self, kind: str, degree: int, closed: bool) -> CurveBasis:
        """The common spatial basis of the refined keys."""
        return CurveBasis(kind, degree, self.count, closed, self.knots)


# ----------------------------------------------------------------------- one key's state


@dataclass
class _Key:
    """A key being worked on: current CVs, map from the input, segment intervals."""

    cvs: Array
    matrix: Array
    # per current segment, (u0, u1) in the key as given
    intervals: list[tuple[float, float]]
    knots: Array | None = None
    shift: int = 0
    start: float = 0.0
    reversed: bool = False

    def permute(self, idx: NDArray[np.int64]) -> None:
        self.cvs = self.cvs[idx]
        self.matrix = self.matrix[idx]

    def apply(self, mat: Array) -> None:
        self.cvs = mat @ self.cvs
        self.matrix = mat @ self.matrix


def _basis(kind: str, degree: int, count: int, closed: bool, knots: Array | None) -> CurveBasis:
    return CurveBasis(kind, degree, count, closed, None if knots is None else tuple(knots.tolist()))


def _arc_table(basis: CurveBasis, cvs: Array) -> tuple[Array, Array]:
    """Dense samples: parameters ``u`` and cumulative arc length (chords).

    Returns
    -------
    u : ndarray, shape (S q + 1,)
    cum : ndarray, shape (S q + 1,)
    """
    segs = basis.segments
    u = np.linspace(0.0, float(segs), segs * ARC_SAMPLES + 1)
    seg = np.minimum(np.arange(u.shape[0]) // ARC_SAMPLES, segs - 1)
    pts = basis.matrix(seg, u - seg) @ cvs
    steps = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    return u, np.concatenate([[0.0], np.cumsum(steps)])


def _fractions(cum: Array, segs: int) -> Array:
    """Relative arc length at each joint ``0..S`` (parameter fractions if degenerate)."""
    total = cum[-1]
    at = cum[::ARC_SAMPLES]
    if not total > 0:
        return np.arange(segs + 1) / segs
    return at / total


def _resample(basis: CurveBasis, cvs: Array, phi: Array) -> Array:
    """Points at relative arc lengths ``phi`` (wrapped for closed curves), shape (m, dim)."""
    u, cum = _arc_table(basis, cvs)
    total = cum[-1]
    frac = cum / total if total > 0 else u / u[-1]
    if basis.closed:
        phi = np.mod(phi, 1.0)
    uu = np.interp(np.clip(phi, 0.0, 1.0), frac, u)
    return basis.at(uu) @ cvs


def _match_count(segments: int) -> int:
    lo, hi = MATCH_SAMPLES
    return int(min(max(16 * segments, lo), hi))


# ----------------------------------------------------------------------- alignment


def _closed_candidates(
    kind: str, degree: int, key: _Key, target: Array, m: int, may_split: bool, knots: Array | None
) -> tuple[float, int, bool, float | None]:
    """Best (cost, joint, reversed, split fraction) of a closed key against ``target``."""
    basis = _basis(kind, degree, key.cvs.shape[0], True, knots)
    u, cum = _arc_table(basis, key.cvs)
    total = cum[-1]
    frac = cum / total if total > 0 else u / u[-1]
    pts = basis.at(u) @ key.cvs
    segs = basis.segments
    joints = frac[::ARC_SAMPLES][:segs]
    step = np.arange(m) / m

    def cost(offset: float, rev: bool) -> float:
        phi = np.mod(offset - step if rev else offset + step, 1.0)
        at = np.stack([np.interp(phi, frac, pts[:, c]) for c in range(pts.shape[1])], axis=1)
        return float(np.sum((at - target) ** 2))

    best = (np.inf, 0, False)
    for j in range(segs):
        for rev in (False, True):
            c = cost(float(joints[j]), rev)
            if c < best[0]:
                best = (c, j, rev)
    if not may_split:
        return best[0], best[1], best[2], None
    free = (np.inf, 0.0, False)
    for off in step:
        for rev in (False, True):
            c = cost(float(off), rev)
            if c < free[0]:
                free = (c, float(off), rev)
    # refine the grid's best offset by the vertex of the parabola through its neighbours
    off, rev, h = free[1], free[2], 1.0 / m
    c0, cm, cp = free[0], cost(off - h, rev), cost(off + h, rev)
    curv = cm - 2.0 * c0 + cp
    if curv > 0:
        shifted = off + 0.5 * h * (cm - cp) / curv
        c = cost(shifted, rev)
        if c < c0:
            free = (c, float(np.mod(shifted, 1.0)), rev)
    if free[0] < best[0] * (1.0 - NEW_START_GAIN):
        return free[0], -1, free[2], free[1]
    return best[0], best[1], best[2], None


def _rotate_closed(kind: str, degree: int, key: _Key, joint: int, rev: bool) -> None:
    """Start a closed key at ``joint``, optionally running backwards (an exact permutation)."""
    n = key.cvs.shape[0]
    segs = len(key.intervals)
    i = np.arange(n)
    if kind == "bspline":
        # segment i uses CVs i..i+p: forward from joint j is a roll; backwards,
        # Q_i = P_{j+p-1-i} gives C_Q(x) = C_P(p + 1 + c - x) starting at joint j
        idx = (joint + degree - 1 - i) % n if rev else (joint + i) % n
    else:
        idx = (degree * joint - i) % n if rev else (degree * joint + i) % n
    key.permute(idx.astype(np.int64))
    iv = key.intervals
    if rev:
        key.intervals = [(iv[(joint - 1 - s) % segs][1], iv[(joint - 1 - s) % segs][0]) for s in range(segs)]
    else:
        key.intervals = [iv[(joint + s) % segs] for s in range(segs)]


def _reverse_open(kind: str, degree: int, key: _Key) -> None:
    n = key.cvs.shape[0]
    key.permute(np.arange(n - 1, -1, -1, dtype=np.int64))
    key.intervals = [(b, a) for a, b in reversed(key.intervals)]
    if key.knots is not None:
        key.knots = 1.0 - key.knots[::-1]


def _split_key(degree: int, closed: bool, key: _Key, cuts: dict[int, list[float]]) -> None:
    """Split Bézier segments of a key (local parameters) and keep the intervals in step."""
    if not cuts:
        return
    key.apply(refine.bezier_refine_matrix(degree, key.cvs.shape[0], closed, cuts))
    out: list[tuple[float, float]] = []
    for s, (a, b) in enumerate(key.intervals):
        bounds = [0.0, *cuts.get(s, []), 1.0]
        out += [(a + lo * (b - a), a + hi * (b - a)) for lo, hi in zip(bounds[:-1], bounds[1:], strict=True)]
    key.intervals = out


def _align(kind: str, degree: int, closed: bool, keys: list[_Key], most: int, reverse_ratio: float) -> None:
    """Rule 1: choose start and direction of each key against the aligned previous key."""
    m = _match_count(most)
    phi = np.arange(m) / m if closed else np.linspace(0.0, 1.0, m)
    for k in range(1, len(keys)):
        prev = keys[k - 1]
        prev_basis = _basis(kind, degree, prev.cvs.shape[0], closed, prev.knots)
        target = _resample(prev_basis, prev.cvs, phi)
        key = keys[k]
        if closed:
            may_split = kind != "bspline" and len(key.intervals) < most
            _, joint, rev, split = _closed_candidates(kind, degree, key, target, m, may_split, key.knots)
            if split is not None:
                basis = _basis(kind, degree, key.cvs.shape[0], True, None)
                u, cum = _arc_table(basis, key.cvs)
                uu = float(np.interp(split, cum / cum[-1], u))
                seg = min(int(np.floor(uu)), basis.segments - 1)
                s = uu - seg
                if 1e-9 < s < 1.0 - 1e-9:
                    a, b = key.intervals[seg]
                    start = a + s * (b - a)
                    _split_key(degree, True, key, {seg: [s]})
                    _rotate_closed(kind, degree, key, seg + 1, rev)
                    key.shift, key.start, key.reversed = seg, start, rev
                    continue
                joint = (seg + (1 if s >= 0.5 else 0)) % basis.segments
            _rotate_closed(kind, degree, key, joint, rev)
            key.shift, key.start, key.reversed = joint, float(joint), rev
        else:
            basis = _basis(kind, degree, key.cvs.shape[0], False, key.knots)
            fwd = float(np.sum((_resample(basis, key.cvs, phi) - target) ** 2))
            bwd = float(np.sum((_resample(basis, key.cvs, 1.0 - phi) - target) ** 2))
            if bwd < reverse_ratio * fwd:
                _reverse_open(kind, degree, key)
                key.reversed = True
                key.start = float(len(key.intervals))


# ----------------------------------------------------------------------- refinement


def _pair_joints(g: Array, f: Array) -> list[int]:
    """Order-preserving pairing of ``g`` (m values) with distinct entries of ``f`` (q >= m).

    Minimises ``Σ (f[j_i] - g_i)²`` over strictly increasing ``j``; ties go to the
    earlier index. Returns the indices ``j``.
    """
    m, q = g.shape[0], f.shape[0]
    if m == 0:
        return []
    cost = (g[:, None] - f[None, :]) ** 2
    dp = np.full((m, q), np.inf)
    back = np.zeros((m, q), dtype=np.int64)
    dp[0] = cost[0]
    idx = np.arange(q)
    for i in range(1, m):
        prev = dp[i - 1]
        run = np.minimum.accumulate(prev)
        # earliest index attaining the running minimum (ties to the earlier joint)
        first = prev < np.concatenate([[np.inf], run[:-1]])
        arg = np.maximum.accumulate(np.where(first, idx, -1))
        dp[i, 1:] = cost[i, 1:] + run[:-1]
        back[i, 1:] = arg[:-1]
    j = int(np.argmin(dp[m - 1]))
    out = [j]
    for i in range(m - 1, 0, -1):
        j = int(back[i, j])
        out.append(j)
    return out[::-1]


def _segment_inverse(basis: CurveBasis, cvs: Array, seg: int, w: Array) -> Array:
    """Local parameters where segment ``seg`` reaches fractions ``w`` of its arc length."""
    s = np.linspace(0.0, 1.0, ARC_SAMPLES + 1)
    pts = basis.matrix(np.full(s.shape[0], seg), s) @ cvs
    cum = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
    if not cum[-1] > 0:
        return w
    return np.interp(w, cum / cum[-1], s)


def _plan_splits(kind: str, degree: int, closed: bool, key: _Key, ref_fracs: Array) -> dict[int, list[float]]:
    """Rule 2: local split parameters per segment of ``key`` to match ``ref_fracs`` (0..1)."""
    basis = _basis(kind, degree, key.cvs.shape[0], closed, None)
    segs = basis.segments
    _, cum = _arc_table(basis, key.cvs)
    g = _fractions(cum, segs)
    f = ref_fracs
    paired = [0, *[1 + j for j in _pair_joints(g[1:-1], f[1:-1])], f.shape[0] - 1]
    cuts: dict[int, list[float]] = {}
    for s in range(segs):
        lo, hi = paired[s], paired[s + 1]
        if hi - lo < 2:
            continue
        inner = f[lo + 1 : hi]
        width = f[hi] - f[lo]
        count = hi - lo - 1
        even = np.arange(1, count + 1) / (count + 1)
        w = (inner - f[lo]) / width if width > 0 else even
        loc = _segment_inverse(basis, key.cvs, s, w)
        gap = 1e-9
        if loc[0] <= gap or loc[-1] >= 1.0 - gap or np.any(np.diff(loc) <= gap):
            loc = even
        cuts[s] = [float(v) for v in loc]
    return cuts


def _reference(counts: list[int], k: int, most: int) -> int:
    best = None
    for r, c in enumerate(counts):
        if c == most and (best is None or abs(r - k) < abs(best - k)):
            best = r
    assert best is not None
    return best


# ----------------------------------------------------------------------- handle ratios (rule 4)


def _log_ratios(cvs: Array, degree: int, closed: bool) -> Array:
    """Per joint, ``log(|out handle| / |in handle|)`` where the joint is smooth, else NaN.

    Joint ``J`` is where segment ``J`` starts (closed: ``J = 0..S-1``; open: entry 0 is
    NaN, the curve's start being no joint). Smooth: both handles longer than ``1e-12``
    of the key's size and their directions within :data:`SMOOTH_ANGLE`.

    Returns
    -------
    ndarray, shape (S,)
    """
    n = cvs.shape[0]
    segs = n // degree if closed else (n - 1) // degree
    out = np.full(segs, np.nan)
    size = float(np.ptp(cvs, axis=0).max()) if n else 0.0
    for j in range(0 if closed else 1, segs):
        i = degree * j
        h_in = cvs[i % n] - cvs[(i - 1) % n]
        h_out = cvs[(i + 1) % n] - cvs[i % n]
        a, b = float(np.linalg.norm(h_in)), float(np.linalg.norm(h_out))
        if not (a > 1e-12 * size and b > 1e-12 * size):
            continue
        if float(h_in @ h_out) > a * b * np.cos(SMOOTH_ANGLE):
            out[j] = np.log(b / a)
    return out


def _segment_arc(basis: CurveBasis, cvs: Array, seg: int) -> tuple[Array, Array]:
    """Local parameters ``s`` of one segment and the arc length from its start (chords)."""
    s = np.linspace(0.0, 1.0, 4 * ARC_SAMPLES + 1)
    pts = basis.matrix(np.full(s.shape[0], seg), s) @ cvs
    return s, np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])


def _windows(basis: CurveBasis, cvs: Array, starts: Array, unknown: list[int]) -> tuple[Array, Array]:
    """Rule 4's bounds on the parameters of the added joints ``unknown``.

    Each stays within :data:`RATIO_WINDOW` of the arc length to the joints beside it in
    its segment of the key as given (as rules 1 and 2 placed them), so no piece shrinks
    below a third of its length.

    Returns
    -------
    lo, hi : ndarray, shape (m,)
    """
    lo = np.empty(len(unknown))
    hi = np.empty(len(unknown))
    for c, j in enumerate(unknown):
        u = float(starts[j])
        seg = min(int(np.floor(u)), basis.segments - 1)
        inside = np.sort(np.array([v - seg for v in starts if seg <= v <= seg + 1] + [0.0, 1.0]))
        s, cum = _segment_arc(basis, cvs, seg)
        here = float(np.interp(u - seg, s, cum))
        left = float(np.interp(inside[inside < u - seg].max(), s, cum))
        right = float(np.interp(inside[inside > u - seg].min(), s, cum))
        a = np.interp(here - RATIO_WINDOW * (here - left), cum, s)
        b = np.interp(here + RATIO_WINDOW * (right - here), cum, s)
        lo[c], hi[c] = seg + min(a, u - seg), seg + max(b, u - seg)
    return lo, hi


@dataclass
class _Moves:
    """One refined key in rule 4: its added joints (the unknowns) and how ratios depend on them."""

    key: _Key
    given: Array
    basis: CurveBasis
    starts: Array
    ends: Array
    unknown: list[int]
    after: list[int]
    offsets: Array
    x0: Array
    lo: Array
    hi: Array
    total: float
    pieces: list[int]  # per piece, its segment of the key as given

    @classmethod
    def of(cls, degree: int, closed: bool, key: _Key, given: Array) -> _Moves | None:
        segs = len(key.intervals)
        starts = np.array([a for a, _ in key.intervals])
        ends = np.array([b for _, b in key.intervals])
        unknown = [j for j in range(segs) if starts[j] != round(starts[j])]
        basis = _basis("bezier", degree, given.shape[0], closed, None)
        total = float(_arc_table(basis, given)[1][-1])
        if not unknown or not total > 0:
            return None
        # piece q runs from joint q to joint q + 1 (closed: mod S; open: the last ends the curve)
        after = [q + 1 if q + 1 < segs else (0 if closed else -1) for q in range(segs)]
        offsets = np.array([ends[q] - starts[after[q]] if after[q] >= 0 else 0.0 for q in range(segs)])
        lo, hi = _windows(basis, given, starts, unknown)
        pieces = [
            min(int(np.floor(min(u, v))), basis.segments - 1) for u, v in zip(starts, ends, strict=True)
        ]
        return cls(
            key, given, basis, starts, ends, unknown, after, offsets, starts[unknown], lo, hi, total, pieces
        )

    def handles(self, x: Array, degree: int) -> tuple[Array, Array, Array, Array]:
        """In and out handles at every joint when the unknowns are ``x``, and their derivatives.

        The piece of a segment from local ``a`` to ``b`` has the handles ``(b - a) C'(a) / d``
        at its start and ``(b - a) C'(b) / d`` at its end.

        Returns
        -------
        h_in, h_out : ndarray, shape (S, dim)
            Joint ``J``'s handles: the end of piece ``J - 1``, the start of piece ``J``.
        d_in, d_out : ndarray, shape (S, dim, m)
        """
        a, b = self.bounds(x)
        seg = np.array(self.pieces, dtype=np.int64)
        la, lb = a - seg, b - seg
        w = (lb - la)[:, None]
        rows = self.basis.matrix
        d1a, d2a = rows(seg, la, 1) @ self.given, rows(seg, la, 2) @ self.given
        d1b, d2b = rows(seg, lb, 1) @ self.given, rows(seg, lb, 2) @ self.given
        start, end = w * d1a / degree, w * d1b / degree
        # d start / d a, d start / d b, d end / d a, d end / d b
        sa, sb = (w * d2a - d1a) / degree, d1a / degree
        ea, eb = -d1b / degree, (d1b + w * d2b) / degree
        segs, dim, m = a.shape[0], self.given.shape[1], len(self.unknown)
        col = {j: c for c, j in enumerate(self.unknown)}
        d_in, d_out = np.zeros((segs, dim, m)), np.zeros((segs, dim, m))
        for j in range(segs):
            p = (j - 1) % segs
            if j in col:
                d_out[j, :, col[j]] += sa[j]
            if self.after[j] in col:
                d_out[j, :, col[self.after[j]]] += sb[j]
            if p in col:
                d_in[j, :, col[p]] += ea[p]
            if self.after[p] in col:
                d_in[j, :, col[self.after[p]]] += eb[p]
        return np.roll(end, 1, axis=0), start, d_in, d_out

    def bounds(self, x: Array) -> tuple[Array, Array]:
        """Starts and ends of the pieces when the unknowns are ``x``."""
        a, b = self.starts.copy(), self.ends.copy()
        segs = a.shape[0]
        for c, j in enumerate(self.unknown):
            a[j] = x[c]
            p = (j - 1) % segs
            if self.after[p] == j:
                b[p] = x[c] + self.offsets[p]
        return a, b

    def placement(self, x: Array) -> tuple[Array, Array]:
        """Arc-length displacement of each unknown from ``x0`` over the length, and its derivative.

        The arc length is the Gauss–Legendre quadrature of the speed.
        """
        seg = np.array([min(int(np.floor(v)), self.basis.segments - 1) for v in self.x0], dtype=np.int64)
        a, b = self.x0 - seg, x - seg
        t = a[:, None] + (b - a)[:, None] * (_GAUSS[0][None, :] + 1.0) / 2.0
        d = self.basis.matrix(np.repeat(seg, t.shape[1]), t.ravel(), 1) @ self.given
        speed = np.linalg.norm(d, axis=1).reshape(t.shape)
        here = np.linalg.norm(self.basis.matrix(seg, b, 1) @ self.given, axis=1)
        return (b - a) / 2.0 * (speed @ _GAUSS[1]) / self.total, here / self.total

    def apply(self, x: Array, degree: int, closed: bool) -> None:
        """Rebuild the key from the key as given with the unknowns at ``x`` (exact subdivision)."""
        if np.array_equal(x, self.x0):
            return
        a, b = self.bounds(x)
        key = self.key
        key.intervals = [(float(u), float(v)) for u, v in zip(a, b, strict=True)]
        pieces = []
        for u, v in key.intervals:
            seg = min(int(np.floor(min(u, v))), self.basis.segments - 1)
            pieces.append((seg, u - seg, v - seg))
        key.matrix = refine.bezier_pieces_matrix(degree, self.given.shape[0], closed, pieces)
        key.cvs = key.matrix @ self.given
        if key.start != key.shift:
            key.start = float(a[0])


def _ratio_pass(degree: int, closed: bool, keys: list[_Key], given: list[Array], fixed: list[bool]) -> None:
    """Rule 4: move the joints refinement added so that neighbouring keys' handle ratios agree.

    The unknowns are the parameters (in each key as given) of the joints rules 1 and 2
    split in, each within its window (:func:`_windows`). Residuals, for each pair of
    neighbouring keys and each joint smooth in every key: ``ô - î``, the unit out and in
    handles of the inbetween halfway between the two keys (``2 sin(θ/2)``, ``θ`` its kink
    angle there; zero exactly when the two keys' handle ratios agree, or their tangents are
    parallel, and then every blend of the two is smooth there), and ``sqrt(PLACEMENT_WEIGHT)``
    times each unknown's arc-length displacement (relative to the curve's length).
    Projected Gauss–Newton over all refined keys at once; then each key is rebuilt from
    the key as given by exact subdivision.

    Parameters
    ----------
    keys : list of _Key
        Refined (same segment count), aligned; changed in place.
    given : list of ndarray, each shape (n_k, dim)
        The keys as given.
    fixed : list of bool
        Keys that were not refined (they had the most segments).
    """
    segs = len(keys[0].intervals)
    ratios = np.stack([_log_ratios(k.cvs, degree, closed) for k in keys])
    smooth = np.flatnonzero(np.all(np.isfinite(ratios), axis=0))
    moves = [
        None if f else _Moves.of(degree, closed, k, g) for k, g, f in zip(keys, given, fixed, strict=True)
    ]
    if smooth.size == 0 or all(m is None for m in moves):
        return
    sizes = [0 if m is None else len(m.unknown) for m in moves]
    first = np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)
    total = int(first[-1])
    x0 = np.concatenate([m.x0 for m in moves if m is not None])
    lo = np.concatenate([m.lo for m in moves if m is not None])
    hi = np.concatenate([m.hi for m in moves if m is not None])
    place = float(np.sqrt(PLACEMENT_WEIGHT))
    # every pair of keys (a blend of several is smooth where they all agree), not both fixed
    pairs = [(a, b) for a in range(len(keys)) for b in range(a + 1, len(keys)) if not (fixed[a] and fixed[b])]
    n, dim = keys[0].cvs.shape
    fixed_handles = []
    at = degree * np.arange(segs)
    for key in keys:
        fixed_handles.append(
            (key.cvs[at % n] - key.cvs[(at - 1) % n], key.cvs[(at + 1) % n] - key.cvs[at % n])
        )

    def unit(v: Array, dv: Array) -> tuple[Array, Array]:
        """``v / |v|`` per row and its derivative ``(I - v̂ v̂ᵀ) dv / |v|`` (0 where ``v = 0``)."""
        size = np.linalg.norm(v, axis=1)
        safe = np.where(size > 0, size, 1.0)
        hat = v / safe[:, None]
        d = (dv - hat[:, :, None] * np.einsum("jd,jdm->jm", hat, dv)[:, None, :]) / safe[:, None, None]
        return hat, np.where((size > 0)[:, None, None], d, 0.0)

    def residuals(x: Array) -> tuple[Array, Array]:
        hs = []
        for k, m in enumerate(moves):
            h_in, h_out = fixed_handles[k]
            d_in = np.zeros((segs, dim, total))
            d_out = np.zeros((segs, dim, total))
            if m is not None:
                h_in, h_out, di, do = m.handles(x[first[k] : first[k + 1]], degree)
                d_in[:, :, first[k] : first[k + 1]] = di
                d_out[:, :, first[k] : first[k + 1]] = do
            hs.append((h_in[smooth], h_out[smooth], d_in[smooth], d_out[smooth]))
        res, jac = [], []
        for a, b in pairs:
            # the halfway inbetween's handles (halved: directions only): out and in directions agree
            o, do = unit(hs[a][1] + hs[b][1], hs[a][3] + hs[b][3])
            i, di = unit(hs[a][0] + hs[b][0], hs[a][2] + hs[b][2])
            res.append((o - i).ravel())
            jac.append((do - di).reshape(-1, total))
        for k, m in enumerate(moves):
            if m is not None:
                r, d = m.placement(x[first[k] : first[k + 1]])
                rows = np.zeros((sizes[k], total))
                rows[:, first[k] : first[k + 1]] = np.diag(d)
                res.append(place * r)
                jac.append(place * rows)
        return np.concatenate(res), np.concatenate(jac, axis=0)

    x = x0.copy()
    f, jac = residuals(x)
    cost = float(f @ f)
    for _ in range(RATIO_ITERATIONS):
        # unknowns held at a bound that the step would cross are left out, then re-solved
        free = np.ones(total, dtype=bool)
        while True:
            step = np.zeros(total)
            if free.any():
                step[free] = np.linalg.lstsq(jac[:, free], -f, rcond=None)[0]
            out = free & (((x <= lo) & (step < 0)) | ((x >= hi) & (step > 0)))
            if not out.any():
                break
            free &= ~out
        t, accepted = 1.0, False
        while t > 1e-8:
            trial = np.clip(x + t * step, lo, hi)
            f2, jac2 = residuals(trial)
            c2 = float(f2 @ f2)
            if c2 < cost:
                accepted = True
                break
            t *= 0.5
        if not accepted:
            break
        moved = float(np.abs(trial - x).max())
        gain = cost - c2
        x, f, jac, cost = trial, f2, jac2, c2
        if moved < 1e-15 or gain <= 1e-16 * cost:
            break
    for k, m in enumerate(moves):
        if m is not None:
            m.apply(x[first[k] : first[k + 1]], degree, closed)


# ----------------------------------------------------------------------- entry point


def _check_keys(keys: Sequence[Array]) -> list[Array]:
    if len(keys) == 0:
        raise ValueError("a curve needs at least one key")
    out = [np.asarray(k, dtype=np.float64) for k in keys]
    dims = {a.shape[1] if a.ndim == 2 else -1 for a in out}
    if len(dims) != 1 or -1 in dims:
        raise ValueError("every key must be an (n, dim) array with the same dim")
    for i, a in enumerate(out):
        if not np.all(np.isfinite(a)):
            raise ValueError(f"key {i} has a coordinate that is not finite")
    return out


def _key_knots(
    knots: str | Sequence[float] | Sequence[Sequence[float]] | None, i: int, n: int, p: int
) -> Array:
    if knots is None or knots == "clamped":
        return bspline.clamped_knots(n, p)
    if knots == "uniform":
        return bspline.uniform_knots(n, p)
    if isinstance(knots, str):
        raise ValueError(f"knots must be 'clamped', 'uniform' or a vector, not {knots!r}")
    seq = list(knots)
    vec = seq[i] if seq and isinstance(seq[0], Sequence) else seq
    t = np.asarray(vec, dtype=np.float64)
    if t.ndim != 1 or t.shape[0] != n + p + 1:
        raise ValueError(f"key {i}: a degree {p} B-spline with {n} CVs needs {n + p + 1} knots, got {t.size}")
    if np.any(np.diff(t) < 0) or not np.all(np.isfinite(t)):
        raise ValueError(f"key {i}: knots must be finite and non-decreasing")
    if not t[n] > t[p]:
        raise ValueError(f"key {i}: the knot vector's domain [t_p, t_n] is empty")
    return t


def correspond(
    keys: Sequence[Array],
    *,
    basis: str,
    degree: int,
    closed: bool,
    knots: str | Sequence[float] | Sequence[Sequence[float]] | None = None,
    align: bool = True,
    reverse_ratio: float = OPEN_REVERSE_RATIO,
    match_ratios: bool = True,
) -> Correspondence:
    """Refine and align the keys of one curve so that they all have the same CVs count.

    Keys with fewer segments are refined by exact subdivision (de Casteljau for Bézier and
    polyline segments, Boehm knot insertion for B-splines), so every key draws exactly
    what it drew before; closed keys are rotated (cyclic shift of their segments) and
    possibly reversed so that neighbouring keys correspond, and open keys are reversed
    when drawn the other way round. The rules:

    1. Start and direction, key ``0`` fixed, key ``k`` against the aligned key ``k - 1``:
       least sum of squared distances between samples evenly spaced in arc length
       (``16`` per segment, 64 to 1024); ties go to the smaller shift, then to the drawn
       direction. Closed: any joint, either way round; a key that must be split anyway
       may also start at a new point split off where it fits best (only when that lowers
       the cost by more than 1 %). Open: reversed only when reversing divides the cost by
       more than ``1 / reverse_ratio``.
    2. Bézier and polyline splits: against the nearest key with the most segments, the
       key's joints are paired in order with reference joints at the closest relative
       arc lengths (least squares); each unpaired reference joint becomes a new joint at
       the same proportion of arc length between its paired neighbours.
    3. B-splines: open ones are clamped, mapped to the domain ``[0, 1]`` and given the
       union of all keys' knots (one explicit knot vector); closed (periodic uniform)
       ones are split evenly to the least common multiple of the counts.
    4. Bézier and polyline: the joints rules 1 and 2 added move (each less than a third
       of the way to its neighbours in arc length) so that, at joints smooth in every
       key, the keys' handle ratios agree and inbetweens stay smooth: least squares of
       the kink of the inbetween halfway between every two keys, arc length breaking
       ties. Exact where such positions exist; otherwise least bend.

    Parameters
    ----------
    keys : sequence of ndarray, each shape (n_k, dim)
        The CVs of each key, in key order; counts may differ.
    basis : {"bezier", "bspline", "polyline"}
    degree : int
        Segment degree (1 for a polyline).
    closed : bool
    knots : {"clamped", "uniform"} or sequence of float or sequence of sequences, optional
        Open B-splines: the knot rule of the keys (default clamped), one explicit vector
        (used by every key, so they must share a count), or one vector per key.
    align : bool
        Choose start points and directions (rule 1). Without it the keys keep theirs.
    reverse_ratio : float
        Open curves: reverse a key when its reversed cost is below this fraction of its
        drawn cost (0 never reverses).
    match_ratios : bool
        Apply rule 4 (default). Without it the added joints stay where rules 1 and 2 put
        them.

    Returns
    -------
    Correspondence
        Refined keys with one shape, the common knot vector of an open B-spline, and per
        key a :class:`KeyChange` whose ``matrix`` maps the key as given to the result.

    Raises
    ------
    ValueError
        Inconsistent input (counts that fit no curve of this basis, bad knots), or closed
        B-splines whose common uniform refinement would be too large.
    """
    if basis not in BASES:
        raise ValueError(f"basis must be one of {', '.join(BASES)}, not {basis!r}")
    if basis == "polyline" and degree != 1:
        raise ValueError(f"a polyline has degree 1, not {degree}")
    if degree < 1:
        raise ValueError(f"degree must be at least 1, got {degree}")
    arrays = _check_keys(keys)
    kind = "bezier" if basis == "polyline" else basis
    if kind == "bspline" and closed:
        return _correspond_periodic(arrays, degree, align)
    if kind == "bspline":
        return _correspond_open_bspline(arrays, degree, knots, align, reverse_ratio)
    return _correspond_bezier(arrays, degree, closed, align, reverse_ratio, match_ratios)


def _start(arrays: list[Array], segs: list[int]) -> list[_Key]:
    return [
        _Key(a.copy(), np.eye(a.shape[0]), [(float(s), float(s + 1)) for s in range(n)])
        for a, n in zip(arrays, segs, strict=True)
    ]


def _finish(
    keys: list[_Key],
    originals: list[Array],
    before: list[int],
    knots: tuple[float, ...] | None,
    closed: bool,
) -> Correspondence:
    changes = tuple(
        KeyChange(
            segments_before=b,
            segments_after=len(k.intervals),
            shift=k.shift,
            start=k.start,
            reversed=k.reversed,
            # a closed key's parameter wraps: its end u = S is its start u = 0
            joints=tuple(float(a % b) if closed else float(a) for a, _ in k.intervals),
            matrix=k.matrix,
        )
        for k, b in zip(keys, before, strict=True)
    )
    # the result is the matrix applied to the key as given (not the steps' rounding)
    refined = tuple(np.einsum("ij,jk->ik", c.matrix, a) for c, a in zip(changes, originals, strict=True))
    return Correspondence(refined, knots, changes)


def _correspond_bezier(
    arrays: list[Array], degree: int, closed: bool, align: bool, reverse_ratio: float, match_ratios: bool
) -> Correspondence:
    from .bezier import segment_count

    segs = []
    for i, a in enumerate(arrays):
        n = a.shape[0]
        fits = n % degree == 0 if closed else (n - 1) % degree == 0
        if not fits or n < (2 if closed else degree + 1):
            form = f"{degree}·S" if closed else f"{degree}·S + 1"
            raise ValueError(
                f"key {i}: {'a closed' if closed else 'an open'} degree {degree} curve has {form} CVs, not {n}"
            )
        segs.append(segment_count(degree, n, closed))
    before = list(segs)
    most = max(segs)
    keys = _start(arrays, segs)
    if align and len(keys) > 1:
        _align("bezier", degree, closed, keys, most, reverse_ratio)
    counts = [len(k.intervals) for k in keys]
    fracs = []
    for k in keys:
        b = _basis("bezier", degree, k.cvs.shape[0], closed, None)
        fracs.append(_fractions(_arc_table(b, k.cvs)[1], b.segments))
    for i, key in enumerate(keys):
        if counts[i] < most:
            ref = _reference(counts, i, most)
            _split_key(degree, closed, key, _plan_splits("bezier", degree, closed, key, fracs[ref]))
    if match_ratios and most > min(before):
        _ratio_pass(degree, closed, keys, arrays, [c == most for c in before])
    return _finish(keys, arrays, before, None, closed)


def _correspond_open_bspline(
    arrays: list[Array],
    degree: int,
    knots: str | Sequence[float] | Sequence[Sequence[float]] | None,
    align: bool,
    reverse_ratio: float,
) -> Correspondence:
    p = degree
    keys: list[_Key] = []
    before = []
    for i, a in enumerate(arrays):
        n = a.shape[0]
        if n < p + 1:
            raise ValueError(f"key {i}: a degree {p} B-spline needs at least {p + 1} CVs, got {n}")
        t = _key_knots(knots, i, n, p)
        segs = int(bspline.spans(t, p).shape[0])
        before.append(segs)
        tc, clamp = refine.clamp_matrix(t, p)
        tn = refine.normalise_knots(tc, p)
        # intervals in the key's own parameter u: span joints are its knot values
        # one interval (u0, u1) per span, in the key's own parameter u
        keys.append(_Key(clamp @ a, clamp, [(float(j), float(j + 1)) for j in range(segs)], knots=tn))
    if align and len(keys) > 1:
        _align("bspline", p, False, keys, max(before), reverse_ratio)
    common = refine.merged_knots([k.knots for k in keys if k.knots is not None], p)
    for key in keys:
        assert key.knots is not None
        # the knots as u of the key as given: each old span [j, j+1] maps affinely
        old = key.knots
        spans_old = bspline.spans(old, p)
        add = refine.knots_to_insert(old, common, p)
        if add:
            t2, ins = refine.insert_knots_matrix(old, p, add)
            key.apply(ins)
            key.knots = t2
        new_spans = bspline.spans(common, p)
        joints = []
        for sp in new_spans:
            x = common[sp]
            j = int(np.searchsorted(old[spans_old], x, side="right")) - 1
            a0, b0 = old[spans_old[j]], old[spans_old[j] + 1]
            ua, ub = key.intervals[j]
            joints.append(ua + (x - a0) / (b0 - a0) * (ub - ua))
        ends = [*joints[1:], key.intervals[-1][1]]
        key.intervals = list(zip(joints, ends, strict=True))
    return _finish(keys, arrays, before, tuple(common.tolist()), False)


def _correspond_periodic(arrays: list[Array], degree: int, align: bool) -> Correspondence:
    p = degree
    counts = []
    for i, a in enumerate(arrays):
        if a.shape[0] < max(p, 2):
            raise ValueError(
                f"key {i}: a closed degree {p} B-spline needs at least {max(p, 2)} CVs, got {a.shape[0]}"
            )
        counts.append(a.shape[0])
    target = lcm(*counts)
    if target > MAX_PERIODIC_GROWTH * max(counts):
        raise ValueError(
            "closed B-spline keys with "
            + ", ".join(str(c) for c in sorted(set(counts)))
            + f" segments: keeping uniform knots needs {target} segments per key (the least common "
            f"multiple), more than {MAX_PERIODIC_GROWTH} times the largest count; redraw the keys with "
            "counts that divide each other, or use a Bézier or an open B-spline"
        )
    keys = _start(arrays, counts)
    for key, n in zip(keys, counts, strict=True):
        m = target // n
        if m > 1:
            key.apply(refine.periodic_refine_matrix(n, p, m))
            key.intervals = [(j / m, (j + 1) / m) for j in range(target)]
    if align and len(keys) > 1:
        _align("bspline", p, True, keys, target, OPEN_REVERSE_RATIO)
        for key, n in zip(keys, counts, strict=True):
            # the start in the key as given: a joint, or a point 1/m along a segment
            key.start = key.intervals[0][0] % n
            key.shift = int(np.floor(key.start)) % n
    return _finish(keys, arrays, counts, None, True)
