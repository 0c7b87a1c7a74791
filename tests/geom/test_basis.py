"""CurveBasis bookkeeping: segment counts, locate, exact Bézier / cubic conversions."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from inbetween_cli.geom import bezier
from inbetween_cli.geom.basis import CurveBasis

# points of O(1) CVs from a conversion (power basis -> Bézier) and from the basis rows
# agree to a few ulps per operation; 1e-12 leaves ample margin for degree <= 5.
ATOL = 1e-12

HYP = settings(max_examples=60, deadline=None, derandomize=True, database=None)


@pytest.mark.parametrize(
    ("basis", "expected"),
    [
        (CurveBasis("bezier", 3, 10), 3),  # d n + 1 CVs
        (CurveBasis("bezier", 3, 9, closed=True), 3),  # d n CVs
        (CurveBasis("bezier", 5, 6), 1),
        (CurveBasis("bezier", 2, 12, closed=True), 6),
        (CurveBasis("polyline", 1, 5), 4),
        (CurveBasis("polyline", 1, 5, closed=True), 5),
        (CurveBasis("bspline", 3, 7), 4),  # clamped: n - d
        (CurveBasis("bspline", 2, 3), 1),
        (CurveBasis("bspline", 3, 7, knots=tuple(float(i) for i in range(11))), 4),  # uniform
        # repeated interior knot: the empty span [1, 1) is not a segment
        (CurveBasis("bspline", 3, 7, knots=(0, 0, 0, 0, 1, 1, 2, 3, 3, 3, 3)), 3),
        (CurveBasis("bspline", 3, 7, closed=True), 7),  # periodic: one segment per CV
        (CurveBasis("bspline", 1, 4, closed=True), 4),
    ],
)
def test_segment_counts(basis, expected):
    assert basis.segments == expected
    assert basis.bezier_pieces.shape == (expected * (basis.degree + 1), basis.count)


@HYP
@given(
    segments=st.integers(1, 12),
    frac=st.lists(st.floats(0.0, 1.0, allow_nan=False), min_size=1, max_size=20),
)
def test_locate_splits_global_parameter(segments, frac):
    basis = CurveBasis("bezier", 2, 2 * segments + 1)
    assert basis.segments == segments
    u = np.concatenate([np.asarray(frac) * segments, np.arange(segments + 1, dtype=float)])
    seg, local = basis.locate(u)
    assert seg.dtype.kind == "i"
    assert np.all((seg >= 0) & (seg <= segments - 1))
    assert np.all((local >= 0.0) & (local <= 1.0))
    np.testing.assert_allclose(seg + local, u, rtol=0, atol=1e-12 * segments)
    # joints belong to the segment they start, except u = S which is the end of the last one
    at_joint = u == np.floor(u)
    inner = at_joint & (u < segments)
    np.testing.assert_array_equal(seg[inner], u[inner].astype(int))
    np.testing.assert_array_equal(local[inner], 0.0)
    last = u == segments
    np.testing.assert_array_equal(seg[last], segments - 1)
    np.testing.assert_array_equal(local[last], 1.0)


def test_locate_clips_outside_domain():
    basis = CurveBasis("bspline", 3, 7)
    seg, local = basis.locate(np.array([-0.5, 4.5]))
    np.testing.assert_array_equal(seg, [0, 3])
    np.testing.assert_array_equal(local, [0.0, 1.0])


def _bases():
    yield CurveBasis("polyline", 1, 6)
    yield CurveBasis("polyline", 1, 6, closed=True)
    for d in (1, 2, 3, 4, 5):
        yield CurveBasis("bezier", d, 3 * d + 1)
        yield CurveBasis("bezier", d, 3 * d, closed=True)
        yield CurveBasis("bspline", d, d + 5)
        yield CurveBasis("bspline", d, d + 5, knots=tuple(float(i) for i in range(2 * d + 6)))
        yield CurveBasis("bspline", d, d + 4, closed=True)
        # a double interior knot (multiplicity <= d keeps the curve continuous)
        inner = [1.0, 2.5, 2.5] if d > 1 else [1.0, 2.5, 6.0]
        yield CurveBasis("bspline", d, d + 4, knots=tuple([0.0] * (d + 1) + inner + [8.0] * (d + 1)))


BASES = list(_bases())


def _ids(b):
    return f"{b.kind}-d{b.degree}-n{b.count}-{'closed' if b.closed else 'open'}-{'k' if b.knots else ''}"


@pytest.mark.parametrize("basis", BASES, ids=_ids)
def test_bezier_pieces_reproduce_curve(basis):
    rng = np.random.default_rng(1234)
    cvs = rng.normal(size=(basis.count, 2))
    d = basis.degree
    pieces = (basis.bezier_pieces @ cvs).reshape(basis.segments, d + 1, 2)
    u = np.concatenate([np.arange(basis.segments + 1, dtype=float), rng.uniform(0, basis.segments, 40)])
    seg, local = basis.locate(u)
    ref = np.array([bezier.de_casteljau(pieces[i], s) for i, s in zip(seg, local, strict=True)])
    np.testing.assert_allclose(basis.at(u) @ cvs, ref, rtol=0, atol=ATOL)
    # consecutive pieces join (the pieces form one continuous path)
    np.testing.assert_allclose(pieces[1:, 0], pieces[:-1, -1], rtol=0, atol=ATOL)


@pytest.mark.parametrize("basis", [b for b in BASES if b.degree in (2, 3)], ids=_ids)
def test_cubic_pieces_exact_for_degree_2_and_3(basis):
    rng = np.random.default_rng(1234)
    cvs = rng.normal(size=(basis.count, 2))
    rows = basis.cubic_pieces
    assert rows is not None
    assert rows.shape == (3 * basis.segments + 1, basis.count)
    path = rows @ cvs
    u = np.concatenate([np.arange(basis.segments + 1, dtype=float), rng.uniform(0, basis.segments, 40)])
    seg, local = basis.locate(u)
    ref = np.array([bezier.de_casteljau(path[3 * i : 3 * i + 4], s) for i, s in zip(seg, local, strict=True)])
    np.testing.assert_allclose(basis.at(u) @ cvs, ref, rtol=0, atol=ATOL)
    if basis.closed:
        np.testing.assert_allclose(path[-1], path[0], rtol=0, atol=ATOL)


@pytest.mark.parametrize("basis", [b for b in BASES if b.degree > 3], ids=_ids)
def test_cubic_pieces_none_above_degree_3(basis):
    assert basis.cubic_pieces is None


@pytest.mark.parametrize(
    "basis",
    [
        CurveBasis("bspline", 3, 8, knots=(0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2)),
        CurveBasis("bspline", 2, 9, knots=(0, 0, 0, 1, 1, 1, 2, 2, 3, 3, 3, 3)),
        CurveBasis("bspline", 3, 9, knots=(0, 0, 0, 0, 1, 1, 1, 1, 1, 2, 2, 2, 2)),  # multiplicity p + 2
        CurveBasis("bspline", 1, 6, knots=(0, 0, 1, 1, 2, 3, 3, 4)),
    ],
    ids=_ids,
)
def test_path_rows_start_each_piece_after_a_gap(basis):
    """At a knot of multiplicity above the degree the path starts again (no shared point)."""
    assert basis.gaps
    rng = np.random.default_rng(99)
    cvs = rng.normal(size=(basis.count, 2))
    per = 1 if basis.degree == 1 else 3
    rows = basis.line_pieces if basis.degree == 1 else basis.cubic_pieces
    assert rows is not None
    assert rows.shape == (per * basis.segments + len(basis.runs), basis.count)
    path = rows @ cvs
    starts = (0, *basis.path_moves(per))
    s = np.linspace(0, 1, 7)
    for start, (first, stop) in zip(starts, basis.runs, strict=True):
        for j in range(stop - first):
            seg = path[start + per * j : start + per * j + per + 1]
            ref = basis.matrix(np.full(s.shape, first + j), s) @ cvs
            got = np.array([bezier.de_casteljau(seg, x) for x in s])
            np.testing.assert_allclose(got, ref, rtol=0, atol=ATOL)
    ends = basis.matrix(np.array(basis.gaps) - 1, np.ones(len(basis.gaps))) @ cvs
    begins = basis.matrix(np.array(basis.gaps), np.zeros(len(basis.gaps))) @ cvs
    assert (np.linalg.norm(ends - begins, axis=1) > 1e-3).all()  # a real jump
