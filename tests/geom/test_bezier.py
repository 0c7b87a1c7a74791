"""Bézier basis matrices against de Casteljau and power-basis references."""

from math import comb, factorial

import numpy as np
import pytest
from numpy.polynomial import polynomial as npoly

from inbetween_cli.geom import bezier
from inbetween_cli.geom.basis import CurveBasis

DEGREES = range(1, 8)
# CVs are O(1); one Bernstein/de Casteljau evaluation of degree <= 7 rounds to a few
# ulps of the data scale, so 1e-12 is a tolerance with two to three digits of margin.
ATOL = 1e-12


def _cvs(rng, count, dim=3):
    return rng.normal(size=(count, dim))


def _params(rng, m=25):
    return np.concatenate([[0.0, 1.0, 0.5], rng.uniform(size=m)])


def _de_casteljau_all(nodes, s):
    return np.array([bezier.de_casteljau(nodes, x) for x in s])


def _power_coefficients(nodes):
    """Power-basis coefficients of a Bézier segment, from C(d,j) s^j (1-s)^(d-j)."""
    d = nodes.shape[0] - 1
    coef = np.zeros((d + 1, nodes.shape[1]))
    for j in range(d + 1):
        bern = comb(d, j) * npoly.polymul(npoly.polypow([0.0, 1.0], j), npoly.polypow([1.0, -1.0], d - j))
        coef[: bern.shape[0]] += bern[:, None] * nodes[j][None, :]
    return coef


def _power_derivative(nodes, s, order):
    """``order``-th derivative from the expanded power form (independent of the module)."""
    coef = npoly.polyder(_power_coefficients(nodes), m=order, axis=0)
    # rounding of a power-basis evaluation is bounded by eps * sum |c_i| |s|^i (s <= 1)
    bound = np.abs(coef).sum()
    return npoly.polyval(s, coef).T, bound


def _segment_nodes(cvs, degree, seg, closed):
    idx = degree * seg + np.arange(degree + 1)
    if closed:
        idx = idx % cvs.shape[0]
    return cvs[idx]


@pytest.mark.parametrize("degree", DEGREES)
@pytest.mark.parametrize("closed", [False, True])
@pytest.mark.parametrize("segments", [1, 3])
def test_curve_and_segment_matrix_match_de_casteljau(degree, closed, segments):
    if closed and degree * segments < 2:
        pytest.skip("a closed curve needs at least two CVs")
    rng = np.random.default_rng(1234)
    count = degree * segments + (0 if closed else 1)
    cvs = _cvs(rng, count)
    s = _params(rng)
    assert bezier.segment_count(degree, count, closed) == segments
    for seg in range(segments):
        nodes = _segment_nodes(cvs, degree, seg, closed)
        ref = _de_casteljau_all(nodes, s)
        full = bezier.curve_matrix(degree, count, closed, np.full(s.shape, seg), s)
        np.testing.assert_allclose(full @ cvs, ref, rtol=0, atol=ATOL)
        local = bezier.segment_matrix(degree, s)
        np.testing.assert_allclose(local @ nodes, ref, rtol=0, atol=ATOL)


@pytest.mark.parametrize("degree", DEGREES)
@pytest.mark.parametrize("closed", [False, True])
def test_curve_basis_at_matches_de_casteljau_on_global_parameter(degree, closed):
    rng = np.random.default_rng(1234)
    segments = 4
    count = degree * segments + (0 if closed else 1)
    cvs = _cvs(rng, count, 2)
    basis = CurveBasis("bezier", degree, count, closed)
    u = np.concatenate([np.arange(segments + 1, dtype=float), rng.uniform(0, segments, 30)])
    got = basis.at(u) @ cvs
    seg = np.minimum(np.floor(u).astype(int), segments - 1)
    ref = np.array(
        [
            bezier.de_casteljau(_segment_nodes(cvs, degree, i, closed), x - i)
            for i, x in zip(seg, u, strict=True)
        ]
    )
    np.testing.assert_allclose(got, ref, rtol=0, atol=ATOL)


@pytest.mark.parametrize("degree", DEGREES)
@pytest.mark.parametrize("order", [1, 2, 3])
@pytest.mark.parametrize("closed", [False, True])
def test_derivatives_match_power_form_and_hodograph(degree, order, closed):
    rng = np.random.default_rng(1234)
    segments = 2
    count = degree * segments + (0 if closed else 1)
    cvs = _cvs(rng, count)
    s = _params(rng)
    for seg in range(segments):
        nodes = _segment_nodes(cvs, degree, seg, closed)
        got = bezier.curve_matrix(degree, count, closed, np.full(s.shape, seg), s, order) @ cvs
        local = bezier.segment_matrix(degree, s, order) @ nodes
        if order > degree:
            np.testing.assert_array_equal(got, 0.0)
            np.testing.assert_array_equal(local, 0.0)
            continue
        ref, bound = _power_derivative(nodes, s, order)
        # power-form rounding: eps * sum|c_i| per evaluation; 1e-13 * bound is > 400 eps * bound
        tol = 1e-13 * max(bound, 1.0)
        np.testing.assert_allclose(got, ref, rtol=0, atol=tol)
        np.testing.assert_allclose(local, ref, rtol=0, atol=tol)
        # hodograph: d!/(d-k)! times the Bézier of the k-th differences of the nodes
        hodo = (
            factorial(degree)
            / factorial(degree - order)
            * _de_casteljau_all(np.diff(nodes, n=order, axis=0), s)
        )
        scale = factorial(degree) / factorial(degree - order) * 2**order
        np.testing.assert_allclose(got, hodo, rtol=0, atol=ATOL * scale)


@pytest.mark.parametrize("degree", [2, 5, 7])
def test_first_derivative_matches_central_differences(degree):
    rng = np.random.default_rng(1234)
    nodes = _cvs(rng, degree + 1)
    s = rng.uniform(0.1, 0.9, 20)
    h = 1e-5
    fd = (_de_casteljau_all(nodes, s + h) - _de_casteljau_all(nodes, s - h)) / (2 * h)
    got = bezier.segment_matrix(degree, s, 1) @ nodes
    # central difference truncation is h^2/6 |C'''| <= 1e-10 * d^3 * 8 |P| / 6 ~ 5e-8 for d = 7;
    # rounding adds eps/h ~ 2e-11. 1e-7 bounds both and is still far below |C'| ~ 1.
    np.testing.assert_allclose(got, fd, rtol=0, atol=1e-7)


@pytest.mark.parametrize("degree", DEGREES)
@pytest.mark.parametrize("closed", [False, True])
def test_partition_of_unity(degree, closed):
    rng = np.random.default_rng(1234)
    segments = 3
    count = degree * segments + (0 if closed else 1)
    seg = rng.integers(0, segments, 40)
    s = rng.uniform(size=40)
    rows = bezier.curve_matrix(degree, count, closed, seg, s)
    np.testing.assert_allclose(rows.sum(axis=1), 1.0, rtol=0, atol=ATOL)
    assert np.all(rows >= 0.0)  # Bernstein weights are non-negative on [0, 1]
    for order in (1, 2, 3):
        d_rows = bezier.curve_matrix(degree, count, closed, seg, s, order)
        scale = factorial(degree) / factorial(max(degree - order, 0)) * 2**order
        np.testing.assert_allclose(d_rows.sum(axis=1), 0.0, rtol=0, atol=ATOL * scale)


@pytest.mark.parametrize("degree", DEGREES)
@pytest.mark.parametrize("segments", [1, 2, 5])
def test_closed_curve_last_segment_ends_on_first_cv(degree, segments):
    if degree * segments < 2:
        pytest.skip("a closed curve needs at least two CVs")
    count = degree * segments
    end = bezier.curve_matrix(degree, count, True, np.array([segments - 1]), np.array([1.0]))
    expected = np.zeros((1, count))
    expected[0, 0] = 1.0
    np.testing.assert_allclose(end, expected, rtol=0, atol=ATOL)
    basis = CurveBasis("bezier", degree, count, True)
    np.testing.assert_allclose(basis.at(np.array([float(segments)])), expected, rtol=0, atol=ATOL)
    np.testing.assert_allclose(basis.at(np.array([0.0])), expected, rtol=0, atol=ATOL)
    # and the open curve with the same CVs does not close: its end is the last CV
    open_basis = CurveBasis("bezier", degree, count + 1, False)
    last = open_basis.at(np.array([float(segments)]))
    assert last[0, -1] == pytest.approx(1.0) and last[0, 0] == pytest.approx(0.0)
