"""B-spline bases (CurveBasis kind "bspline") against a naive Cox–de Boor reference."""

import numpy as np
import pytest

from inbetween_cli.geom import bezier, bspline
from inbetween_cli.geom.basis import CurveBasis

# B-spline basis values lie in [0, 1]; the reference and the module round differently
# by a few ulps, so values are compared at 1e-14. Derivative rows are compared relative
# to their size (see the tests).
ATOL = 1e-14


def cox_de_boor(knots, degree, i, x, span):
    """Naive recursion for N_{i,degree}(x) on the polynomial piece of ``span``.

    ``N_{i,0}`` is 1 on ``span`` only, so ``x`` at either end of the span evaluates that
    span's polynomial (a left or right limit at a joint). 0/0 terms are 0.
    """
    if degree == 0:
        return 1.0 if i == span else 0.0
    out = 0.0
    d1 = knots[i + degree] - knots[i]
    if d1 > 0:
        out += (x - knots[i]) / d1 * cox_de_boor(knots, degree - 1, i, x, span)
    d2 = knots[i + degree + 1] - knots[i + 1]
    if d2 > 0:
        out += (knots[i + degree + 1] - x) / d2 * cox_de_boor(knots, degree - 1, i + 1, x, span)
    return out


def cox_de_boor_deriv(knots, degree, i, x, span, order):
    """``order``-th derivative of N_{i,degree}: N' = p N_{i,p-1}/(t_{i+p}-t_i) - p N_{i+1,p-1}/(...)."""
    if order == 0:
        return cox_de_boor(knots, degree, i, x, span)
    if order > degree:
        return 0.0
    out = 0.0
    d1 = knots[i + degree] - knots[i]
    if d1 > 0:
        out += degree / d1 * cox_de_boor_deriv(knots, degree - 1, i, x, span, order - 1)
    d2 = knots[i + degree + 1] - knots[i + 1]
    if d2 > 0:
        out -= degree / d2 * cox_de_boor_deriv(knots, degree - 1, i + 1, x, span, order - 1)
    return out


def ref_rows(knots, degree, count, span, x, order=0):
    return np.array(
        [
            [cox_de_boor_deriv(knots, degree, i, xx, sp, order) for i in range(count)]
            for sp, xx in zip(span, x, strict=True)
        ]
    )


def nonempty_spans(knots, degree, count):
    return [i for i in range(degree, count) if knots[i + 1] > knots[i]]


def explicit_knots(rng, count, degree, clamped=False):
    """Random non-decreasing knots with a double interior knot (when there is room).

    Unclamped by default: the ``degree + 1`` end knots are distinct random values.
    """
    inner = np.sort(rng.uniform(0.5, 9.5, count - degree - 1))
    if inner.shape[0] >= 3:
        inner[1] = inner[2]
    if clamped:
        return np.concatenate([np.zeros(degree + 1), inner, np.full(degree + 1, 10.0)])
    lo = np.sort(rng.uniform(-2.0, 0.0, degree + 1))
    hi = np.sort(rng.uniform(10.0, 12.0, degree + 1))
    return np.concatenate([lo, inner, hi])


def make_basis(kind, degree, count, rng):
    if kind == "clamped":
        return CurveBasis("bspline", degree, count)
    if kind == "uniform":
        return CurveBasis("bspline", degree, count, knots=tuple(np.arange(count + degree + 1.0)))
    if kind == "explicit":
        return CurveBasis("bspline", degree, count, knots=tuple(explicit_knots(rng, count, degree)))
    assert kind == "closed"
    return CurveBasis("bspline", degree, count, closed=True)


def span_geometry(basis):
    """Knots, span index and width of every segment of an open basis (from the definition)."""
    d, n = basis.degree, basis.count
    if basis.knots is None:
        s = n - d
        knots = np.concatenate([np.zeros(d + 1), np.arange(1.0, s), np.full(d + 1, float(s))])
    else:
        knots = np.asarray(basis.knots)
    spans = nonempty_spans(knots, d, n)
    widths = np.array([knots[i + 1] - knots[i] for i in spans])
    return knots, np.array(spans), widths


def closed_reference(basis, seg, local, order=0):
    """Closed uniform B-spline: segment i is the cardinal B-spline on CVs i..i+d (mod n)."""
    d, n = basis.degree, basis.count
    knots = np.arange(2 * d + 2, dtype=float)
    out = np.zeros((len(seg), n))
    for r, (i, s) in enumerate(zip(seg, local, strict=True)):
        for j in range(d + 1):
            out[r, (i + j) % n] += cox_de_boor_deriv(knots, d, j, d + s, d, order)
    return out


def reference_matrix(basis, seg, local, order=0):
    if basis.closed:
        return closed_reference(basis, seg, local, order)
    knots, spans, widths = span_geometry(basis)
    span = spans[seg]
    x = knots[span] + local * widths[seg]
    return ref_rows(knots, basis.degree, basis.count, span, x, order) * (widths[seg] ** order)[:, None]


KINDS = ["clamped", "uniform", "explicit", "closed"]
DEGREES = [1, 2, 3, 4, 5]


def _samples(rng, segments, m=30):
    seg = np.concatenate([np.arange(segments), np.arange(segments), rng.integers(0, segments, m)])
    local = np.concatenate([np.zeros(segments), np.ones(segments), rng.uniform(size=m)])
    return seg, local


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("degree", DEGREES)
def test_partition_of_unity(kind, degree):
    rng = np.random.default_rng(1234)
    basis = make_basis(kind, degree, degree + 5, rng)
    seg, local = _samples(rng, basis.segments)
    rows = basis.matrix(seg, local)
    np.testing.assert_allclose(rows.sum(axis=1), 1.0, rtol=0, atol=ATOL)
    assert np.all(rows >= -ATOL)
    u = np.linspace(0.0, basis.segments, 57)
    np.testing.assert_allclose(basis.at(u).sum(axis=1), 1.0, rtol=0, atol=ATOL)
    for order in range(1, degree + 1):
        d_rows = basis.matrix(seg, local, order)
        scale = np.abs(d_rows).sum(axis=1).max()
        np.testing.assert_allclose(d_rows.sum(axis=1), 0.0, rtol=0, atol=1e-13 * scale)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("degree", DEGREES)
def test_basis_matrix_matches_naive_cox_de_boor(kind, degree):
    rng = np.random.default_rng(1234)
    basis = make_basis(kind, degree, degree + 6, rng)
    seg, local = _samples(rng, basis.segments)
    np.testing.assert_allclose(
        basis.matrix(seg, local), reference_matrix(basis, seg, local), rtol=0, atol=ATOL
    )


def test_basis_matrix_module_function_matches_reference_on_random_knots():
    rng = np.random.default_rng(1234)
    for degree in DEGREES:
        count = degree + 7
        knots = explicit_knots(rng, count, degree)
        spans = np.array(nonempty_spans(knots, degree, count))
        span = rng.choice(spans, 40)
        x = knots[span] + rng.uniform(size=40) * (knots[span + 1] - knots[span])
        got = bspline.basis_matrix(knots, degree, span, x)
        np.testing.assert_allclose(got, ref_rows(knots, degree, count, span, x), rtol=0, atol=ATOL)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("degree", DEGREES)
def test_derivatives_match_reference_derivative_formula(kind, degree):
    rng = np.random.default_rng(1234)
    basis = make_basis(kind, degree, degree + 6, rng)
    seg, local = _samples(rng, basis.segments)
    for order in range(1, degree + 2):
        got = basis.matrix(seg, local, order)
        ref = reference_matrix(basis, seg, local, order)
        # derivative rows grow like p!/(p-k)! (width / knot spacing)^k and each recursion
        # level adds a few ulps with cancellation: 1e-13 relative to their size
        scale = max(np.abs(ref).max(), 1.0)
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-13 * scale)


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("degree", [2, 3, 5])
def test_first_derivative_matches_finite_differences_of_reference(kind, degree):
    rng = np.random.default_rng(1234)
    basis = make_basis(kind, degree, degree + 5, rng)
    seg = rng.integers(0, basis.segments, 20)
    local = rng.uniform(0.1, 0.9, 20)
    h = 1e-6
    fd = (reference_matrix(basis, seg, local + h) - reference_matrix(basis, seg, local - h)) / (2 * h)
    got = basis.matrix(seg, local, 1)
    # central differences (in the segment's local parameter): truncation h^2/6 |N'''| with
    # |N'''| <= ~1e3 on these knots gives < 2e-10; rounding eps/h ~ 2e-10. 1e-8 bounds both.
    np.testing.assert_allclose(got, fd, rtol=0, atol=1e-8)


@pytest.mark.parametrize("degree", DEGREES)
def test_clamped_ends_interpolate_first_and_last_cv(degree):
    rng = np.random.default_rng(1234)
    count = degree + 4
    for basis in (
        CurveBasis("bspline", degree, count),
        CurveBasis("bspline", degree, count, knots=tuple(explicit_knots(rng, count, degree, clamped=True))),
    ):
        ends = basis.at(np.array([0.0, float(basis.segments)]))
        expected = np.zeros((2, count))
        expected[0, 0] = expected[1, -1] = 1.0
        np.testing.assert_allclose(ends, expected, rtol=0, atol=ATOL)


@pytest.mark.parametrize("degree", [2, 3, 4])
def test_uniform_knots_do_not_interpolate_ends(degree):
    basis = CurveBasis("bspline", degree, degree + 4, knots=tuple(np.arange(2 * degree + 5.0)))
    assert basis.at(np.array([0.0]))[0, 0] < 0.9


def _eq_2_11b(s):
    return np.stack(
        [(1 - s) ** 3 / 6, (3 * s**3 - 6 * s**2 + 4) / 6, (-3 * s**3 + 3 * s**2 + 3 * s + 1) / 6, s**3 / 6],
        axis=1,
    )


@pytest.mark.parametrize("closed", [False, True])
def test_uniform_cubic_equals_thesis_eq_2_11b(closed):
    rng = np.random.default_rng(1234)
    count = 8
    if closed:
        basis = CurveBasis("bspline", 3, count, closed=True)
    else:
        basis = CurveBasis("bspline", 3, count, knots=tuple(bspline.uniform_knots(count, 3)))
    assert basis.segments == (count if closed else count - 3)
    s = np.concatenate([[0.0, 1.0], rng.uniform(size=20)])
    weights = _eq_2_11b(s)
    for seg in range(basis.segments):
        rows = basis.matrix(np.full(s.shape, seg), s)
        expected = np.zeros_like(rows)
        for j in range(4):
            expected[:, (seg + j) % count] += weights[:, j]
        np.testing.assert_allclose(rows, expected, rtol=0, atol=ATOL)


def _joint_widths(basis):
    if basis.closed:
        return np.ones(basis.segments)
    return span_geometry(basis)[2]


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("degree", DEGREES)
def test_c_d_minus_1_continuity_at_interior_knots(kind, degree):
    rng = np.random.default_rng(1234)
    if kind == "explicit":  # simple interior knots only: a double knot lowers continuity
        count = degree + 6
        inner = np.sort(rng.uniform(0.5, 9.5, count - degree - 1))
        knots = np.concatenate([np.zeros(degree + 1), inner, np.full(degree + 1, 10.0)])
        basis = CurveBasis("bspline", degree, count, knots=tuple(knots))
    else:
        basis = make_basis(kind, degree, degree + 6, rng)
    segs = basis.segments
    widths = _joint_widths(basis)
    left = np.arange(segs - 1)
    if basis.closed:
        left = np.arange(segs)  # includes the joint where the curve closes
    right = (left + 1) % segs
    jumps = []
    for order in range(degree + 1):
        # derivatives are per unit u; divide by width^order to compare in knot units
        lo = basis.matrix(left, np.ones(left.shape), order) / (widths[left] ** order)[:, None]
        hi = basis.matrix(right, np.zeros(left.shape), order) / (widths[right] ** order)[:, None]
        scale = max(np.abs(lo).max(), 1.0)
        if order < degree:
            np.testing.assert_allclose(lo, hi, rtol=0, atol=1e-13 * scale)
        else:
            jumps.append(np.abs(lo - hi).max() / scale)
    # the degree-th derivative is piecewise constant and does jump at simple knots
    assert jumps[0] > 1e-3


@pytest.mark.parametrize("degree", [2, 3, 4])
def test_double_knot_lowers_continuity_by_one(degree):
    count = degree + 5
    inner = np.array([2.0, 4.0, 4.0, 7.0])  # the joint at 4 has multiplicity 2
    knots = np.concatenate([np.zeros(degree + 1), inner, np.full(degree + 1, 10.0)])
    basis = CurveBasis("bspline", degree, count, knots=tuple(knots))
    assert basis.segments == 4
    # segments: [0,2], [2,4], [4,7], [7,10]; the double knot is between segments 1 and 2
    w = np.array([2.0, 2.0, 3.0, 3.0])
    for order in range(degree):
        lo = basis.matrix(np.array([1]), np.array([1.0]), order) / w[1] ** order
        hi = basis.matrix(np.array([2]), np.array([0.0]), order) / w[2] ** order
        if order <= degree - 2:
            np.testing.assert_allclose(lo, hi, rtol=0, atol=1e-13 * max(np.abs(lo).max(), 1.0))
        else:
            assert np.abs(lo - hi).max() > 1e-3


def test_closed_bspline_is_periodic_and_shift_invariant():
    rng = np.random.default_rng(1234)
    count, degree = 7, 3
    basis = CurveBasis("bspline", degree, count, closed=True)
    s = rng.uniform(size=10)
    first = basis.matrix(np.zeros(10, dtype=int), s)
    for seg in range(1, count):
        shifted = np.roll(first, seg, axis=1)
        np.testing.assert_allclose(basis.matrix(np.full(10, seg), s), shifted, rtol=0, atol=ATOL)
    np.testing.assert_allclose(
        basis.matrix(np.array([count - 1]), np.array([1.0])),
        basis.matrix(np.array([0]), np.array([0.0])),
        rtol=0,
        atol=ATOL,
    )


def test_bezier_pieces_of_bspline_are_evaluable_by_de_casteljau():
    # cross-check with the Bézier module: a clamped B-spline with one segment is a Bézier
    rng = np.random.default_rng(1234)
    for degree in DEGREES:
        basis = CurveBasis("bspline", degree, degree + 1)
        cvs = rng.normal(size=(degree + 1, 2))
        s = rng.uniform(size=15)
        ref = np.array([bezier.de_casteljau(cvs, x) for x in s])
        np.testing.assert_allclose(basis.matrix(np.zeros(15, dtype=int), s) @ cvs, ref, rtol=0, atol=1e-13)
