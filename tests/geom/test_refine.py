"""Exact refinement (geom/refine.py): every map against evaluation of the original curve."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from inbetween_cli.geom import bezier, bspline, refine
from inbetween_cli.geom.basis import CurveBasis

# CVs are O(1); a blossom of degree <= 7 and one evaluation round to a few ulps each, so
# 1e-12 leaves two to three digits of margin (as in test_bezier.py).
ATOL = 1e-12
RNG = np.random.RandomState(1234)


def _eval_x(knots, degree, cvs, x):
    """B-spline at knot-vector parameters ``x`` (span found by the A2.1 rule)."""
    t = np.asarray(knots)
    n = t.shape[0] - degree - 1
    span = np.clip(np.searchsorted(t, x, side="right") - 1, degree, n - 1)
    # skip empty spans at the right end
    while np.any(t[span + 1] <= t[span]):
        span = np.where(t[span + 1] <= t[span], span - 1, span)
    return bspline.basis_matrix(t, degree, span.astype(np.int64), np.asarray(x, float)) @ cvs


@pytest.mark.parametrize("degree", range(1, 8))
@pytest.mark.parametrize("s", [0.5, 0.1, 0.73])
def test_split_matrix_is_de_casteljau(degree, s):
    nodes = RNG.normal(size=(degree + 1, 2))
    left, right = refine.split_matrix(degree, s)
    t = np.linspace(0.0, 1.0, 21)
    for tt in t:
        np.testing.assert_allclose(
            bezier.de_casteljau(left @ nodes, tt), bezier.de_casteljau(nodes, s * tt), atol=ATOL
        )
        np.testing.assert_allclose(
            bezier.de_casteljau(right @ nodes, tt), bezier.de_casteljau(nodes, s + (1 - s) * tt), atol=ATOL
        )
    np.testing.assert_array_equal(left[-1], right[0])


def test_split_cubic_reference_values():
    # de Casteljau at 1/2 of (0, 1, 2, 3) weights: the classical 1/2, 1/4, 1/8 rows
    left, right = refine.split_matrix(3, 0.5)
    np.testing.assert_allclose(left[1], [0.5, 0.5, 0, 0])
    np.testing.assert_allclose(left[2], [0.25, 0.5, 0.25, 0])
    np.testing.assert_allclose(left[3], [0.125, 0.375, 0.375, 0.125])
    np.testing.assert_allclose(right[1], [0, 0.25, 0.5, 0.25])


@st.composite
def _bezier_case(draw):
    degree = draw(st.integers(1, 5))
    closed = draw(st.booleans())
    segs = draw(st.integers(1, 4))
    count = degree * segs + (0 if closed else 1)
    if closed and count < 2:
        count, segs = 2 * degree, 2
    cuts = {}
    for seg in range(segs):
        vals = draw(st.lists(st.floats(0.01, 0.99), max_size=3, unique=True))
        vals = sorted(vals)
        if all(b - a > 1e-3 for a, b in zip(vals, vals[1:], strict=False)) and vals:
            cuts[seg] = vals
    seed = draw(st.integers(0, 2**31 - 1))
    return degree, closed, count, segs, cuts, seed


@settings(max_examples=60, deadline=None)
@given(_bezier_case())
def test_bezier_refine_keeps_every_point(case):
    degree, closed, count, segs, cuts, seed = case
    cvs = np.random.RandomState(seed).normal(size=(count, 2)) * 100
    mat = refine.bezier_refine_matrix(degree, count, closed, cuts)
    added = sum(len(v) for v in cuts.values())
    assert mat.shape == (count + degree * added, count)
    new = CurveBasis("bezier", degree, mat.shape[0], closed)
    old = CurveBasis("bezier", degree, count, closed)
    assert new.segments == segs + added
    out = mat @ cvs
    t = np.linspace(0.0, 1.0, 9)
    i = 0
    for seg in range(segs):
        bounds = [0.0, *cuts.get(seg, []), 1.0]
        for a, b in zip(bounds[:-1], bounds[1:], strict=True):
            got = new.matrix(np.full(t.shape, i), t) @ out
            want = old.matrix(np.full(t.shape, seg), a + (b - a) * t) @ cvs
            np.testing.assert_allclose(got, want, atol=1e-9 * 100)
            i += 1
    # the map is linear: the matrix applied to a x + b y
    other = np.random.RandomState(seed + 1).normal(size=(count, 2))
    np.testing.assert_allclose(mat @ (2 * cvs - 3 * other), 2 * out - 3 * (mat @ other), atol=1e-9)


def test_polyline_insert_points():
    pts = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 2.0]])
    mat = refine.polyline_refine_matrix(3, False, {0: [0.25, 0.5]})
    np.testing.assert_allclose(mat @ pts, [[0, 0], [1, 0], [2, 0], [4, 0], [4, 2]])
    closed = refine.polyline_refine_matrix(3, True, {2: [0.5]})
    np.testing.assert_allclose(closed @ pts, [[0, 0], [4, 0], [4, 2], [2, 1]])


def test_bezier_refine_rejects_bad_input():
    with pytest.raises(ValueError, match="has 3·S \\+ 1 CVs, not 5"):
        refine.bezier_refine_matrix(3, 5, False, {})
    with pytest.raises(ValueError, match="strictly inside"):
        refine.bezier_refine_matrix(3, 4, False, {0: [1.0]})
    with pytest.raises(ValueError, match="segment 1 does not exist"):
        refine.bezier_refine_matrix(3, 4, False, {1: [0.5]})


@pytest.mark.parametrize("degree", range(0, 6))
@pytest.mark.parametrize("to", [None, 3, 7])
def test_degree_elevation_is_exact(degree, to):
    target = degree + 1 if to is None else to
    if target < degree:
        with pytest.raises(ValueError):
            refine.elevate_matrix(degree, to)
        return
    nodes = RNG.normal(size=(degree + 1, 2))
    elev = refine.elevate_matrix(degree, to)
    assert elev.shape == (target + 1, degree + 1)
    for s in np.linspace(0, 1, 13):
        want = bezier.de_casteljau(nodes, s) if degree > 0 else nodes[0]
        np.testing.assert_allclose(bezier.de_casteljau(elev @ nodes, s), want, atol=ATOL)


def test_lines_and_quadratics_to_cubics_reference():
    np.testing.assert_allclose(refine.elevate_matrix(1, 3), [[1, 0], [2 / 3, 1 / 3], [1 / 3, 2 / 3], [0, 1]])
    np.testing.assert_allclose(
        refine.elevate_matrix(2, 3), [[1, 0, 0], [1 / 3, 2 / 3, 0], [0, 2 / 3, 1 / 3], [0, 0, 1]]
    )


@pytest.mark.parametrize("closed", [False, True])
def test_elevate_curve_matrix(closed):
    cvs = RNG.normal(size=(6 if closed else 7, 2))
    mat = refine.elevate_curve_matrix(2, cvs.shape[0], closed, 3)
    old = CurveBasis("bezier", 2, cvs.shape[0], closed)
    new = CurveBasis("bezier", 3, mat.shape[0], closed)
    u = np.linspace(0, old.segments, 31)
    np.testing.assert_allclose(new.at(u) @ (mat @ cvs), old.at(u) @ cvs, atol=ATOL)


@pytest.mark.parametrize("degree", range(1, 6))
@pytest.mark.parametrize("kind", ["clamped", "uniform", "explicit"])
def test_boehm_insertion_matches_evaluation(degree, kind):
    n = degree + 4
    if kind == "clamped":
        t = bspline.clamped_knots(n, degree)
    elif kind == "uniform":
        t = bspline.uniform_knots(n, degree)
    else:
        t = np.sort(RNG.uniform(0, 5, size=n + degree + 1))
        t[degree + 2] = t[degree + 1]  # a double knot
    cvs = RNG.normal(size=(n, 2))
    lo, hi = t[degree], t[n]
    xs = [lo, lo + 0.3 * (hi - lo), lo + 0.3 * (hi - lo), t[degree + 1], lo + 0.81 * (hi - lo)]
    t2, mat = refine.insert_knots_matrix(t, degree, xs)
    assert mat.shape == (n + len(xs), n)
    assert t2.shape == (t.shape[0] + len(xs),)
    x = np.linspace(lo, hi, 57)
    np.testing.assert_allclose(_eval_x(t2, degree, mat @ cvs, x), _eval_x(t, degree, cvs, x), atol=ATOL)


def test_boehm_single_insertion_reference():
    # cubic, clamped 4 CVs (a Bézier): inserting 1/2 is de Casteljau at 1/2
    t = bspline.clamped_knots(4, 3)
    t2, mat = refine.insert_knot_matrix(t, 3, 0.5)
    np.testing.assert_allclose(t2, [0, 0, 0, 0, 0.5, 1, 1, 1, 1])
    np.testing.assert_allclose(
        mat, [[1, 0, 0, 0], [0.5, 0.5, 0, 0], [0, 0.5, 0.5, 0], [0, 0, 0.5, 0.5], [0, 0, 0, 1]]
    )


def test_insertion_outside_the_domain_is_refused():
    with pytest.raises(ValueError, match="outside the domain"):
        refine.insert_knot_matrix(bspline.uniform_knots(6, 3), 3, 1.0)


@pytest.mark.parametrize("degree", range(1, 6))
def test_clamp_keeps_the_curve(degree):
    n = degree + 3
    for t in [bspline.uniform_knots(n, degree), np.sort(RNG.uniform(-2, 3, size=n + degree + 1))]:
        cvs = RNG.normal(size=(n, 2))
        t2, mat = refine.clamp_matrix(t, degree)
        assert mat.shape == (n, n)
        np.testing.assert_array_equal(t2[: degree + 1], t[degree])
        np.testing.assert_array_equal(t2[-degree - 1 :], t[n])
        x = np.linspace(t[degree], t[n], 41)
        np.testing.assert_allclose(_eval_x(t2, degree, mat @ cvs, x), _eval_x(t, degree, cvs, x), atol=1e-11)


@pytest.mark.parametrize("degree", range(1, 6))
@pytest.mark.parametrize("factor", [1, 2, 3, 4])
def test_periodic_refinement_keeps_uniform_knots(degree, factor):
    n = 5
    cvs = RNG.normal(size=(n, 2))
    mat = refine.periodic_refine_matrix(n, degree, factor)
    assert mat.shape == (factor * n, n)
    old = CurveBasis("bspline", degree, n, True)
    new = CurveBasis("bspline", degree, factor * n, True)
    u = np.linspace(0, n, 61)
    np.testing.assert_allclose(new.at(factor * u) @ (mat @ cvs), old.at(u) @ cvs, atol=ATOL)
    np.testing.assert_allclose(mat.sum(axis=1), 1.0, atol=ATOL)  # affine invariance


def test_periodic_cubic_halving_is_lane_riesenfeld():
    # cubic: edge points (P_i + P_{i+1})/2 and vertex points (P_{i-1} + 6 P_i + P_{i+1})/8
    mat = refine.periodic_refine_matrix(4, 3, 2)
    rows = {tuple(np.round(r * 8, 12)) for r in mat}
    assert (4.0, 4.0, 0.0, 0.0) in rows or (0.0, 4.0, 4.0, 0.0) in rows
    assert any(sorted(r) == [0.0, 1.0, 1.0, 6.0] for r in rows)


def test_merged_knots_union_with_multiplicity():
    a = refine.normalise_knots(bspline.clamped_knots(5, 3), 3)  # 2 segments: 1/2
    b = refine.normalise_knots(bspline.clamped_knots(6, 3), 3)  # 3 segments: 1/3, 2/3
    c = np.array([0, 0, 0, 0, 0.5, 0.5, 1, 1, 1, 1.0])
    merged = refine.merged_knots([a, b, c], 3)
    np.testing.assert_allclose(merged, [0, 0, 0, 0, 1 / 3, 0.5, 0.5, 2 / 3, 1, 1, 1, 1])
    assert refine.knots_to_insert(a, merged, 3) == [1 / 3, 0.5, 2 / 3]
    with pytest.raises(ValueError, match="multiplicity"):
        refine.knots_to_insert(c, a, 3)
