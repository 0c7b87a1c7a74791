"""Weights as exact polynomials in time (geom/polytime.py) and exact polynomial extrema (geom/polymax.py)."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.polynomial import Chebyshev, Polynomial

from inbetween_cli.geom import polymax, polytime
from inbetween_cli.geom.trajectory import Track, weights

TIMES = (0.0, 5.0, 12.0, 30.0, 31.5)


def track(method: str, eased: bool, seed: int = 1234) -> Track:
    rng = np.random.RandomState(seed)
    k = len(TIMES)
    params = {name: tuple(rng.uniform(-1, 1, k)) for name in ("tension", "continuity", "bias")}
    if eased:
        params.update(ease_in=tuple(rng.uniform(0, 1, k)), ease_out=tuple(rng.uniform(0, 1, k)))
    return Track(TIMES, method, **params)


@pytest.mark.parametrize("eased", [False, True])
@pytest.mark.parametrize("method", ["step", "linear", "catmull-rom", "tcb", "natural"])
def test_weight_polynomials_reproduce_weights(method: str, eased: bool) -> None:
    tr = track(method, eased)
    want = {"step": 0, "linear": 1}.get(method, 3) * (3 if eased and method != "step" else 1)
    for lo, hi in polytime.pieces(np.array(TIMES), -3.0, 40.0):
        w = polytime.weight_poly(tr, lo, hi)
        assert w is not None
        between_keys = TIMES[0] <= lo and hi <= TIMES[-1]
        assert w.degree == (want if between_keys else 0)
        t = np.linspace(lo, hi, 2001)[1:-1]
        np.testing.assert_allclose(w(t), weights(tr, t), rtol=0, atol=1e-13)
        # the power series in (t - lo) gives the same weights
        m = w.monomial()
        power = (t - lo)[:, None] ** np.arange(m.shape[0])
        np.testing.assert_allclose(power @ m, weights(tr, t), rtol=0, atol=1e-11)


def test_degree_is_read_off_the_method() -> None:
    assert polytime.degree(track("tcb", True), 5.0, 12.0) == 9
    assert polytime.degree(track("linear", True), 5.0, 12.0) == 3
    assert polytime.degree(track("natural", False), 5.0, 12.0) == 3
    assert polytime.degree(track("step", True), 5.0, 12.0) == 0
    assert polytime.degree(track("tcb", True), 31.5, 40.0) == 0  # after the last key: held
    assert polytime.degree(track("tcb", True), -2.0, 0.0) == 0  # before the first


def test_nonlinear_method_has_no_weight_polynomial() -> None:
    assert polytime.weight_poly(Track(TIMES, "clamped"), 5.0, 12.0) is None


def test_a_fit_across_a_key_raises() -> None:
    with pytest.raises(polytime.PolyFitError, match="not a polynomial of degree 3"):
        polytime.weight_poly(track("tcb", False), 4.0, 6.0)


def test_step_fits_its_interval_open_at_the_next_key() -> None:
    w = polytime.weight_poly(track("step", False), 5.0, 12.0)
    assert w is not None
    np.testing.assert_array_equal(w(np.array([5.0, 11.999])), [[0, 1, 0, 0, 0]] * 2)


def test_maximize_finds_interior_maxima() -> None:
    p = Polynomial([0.0, 0.0, 1.0, -1.0])  # s² − s³: max 4/27 at 2/3
    value, at = polymax.maximize(p)
    assert value == pytest.approx(4 / 27, rel=1e-15)
    assert at == pytest.approx(2 / 3, rel=1e-14)
    assert polymax.minimize(p) == (0.0, 0.0)


def test_maximize_double_root_and_ends() -> None:
    p = Polynomial.fromroots([0.3, 0.3, 0.3, 2.0])  # flat inflection at 0.3: the max is an end
    value, at = polymax.maximize(p)
    x = np.linspace(0, 1, 100001)
    assert value >= p(x).max()
    assert at in (0.0, 1.0)
    q = -Polynomial.fromroots([0.4, 0.4])  # −(s − 0.4)²: max 0 at 0.4
    assert polymax.maximize(q)[1] == pytest.approx(0.4, abs=1e-12)


def test_maximize_sqrt_and_ratio() -> None:
    p = Chebyshev([1.0, 0.5, -0.7, 0.2], domain=[2.0, 7.0])
    x = np.linspace(2, 7, 100001)
    value, at = polymax.maximize_sqrt(p, (2.0, 7.0))
    assert value == pytest.approx(np.sqrt(p(x).max()), rel=1e-9)
    num, den = Polynomial([0.0, 1.0]), Polynomial([1.0, 0.0, 1.0])  # s/(1+s²): max ½ at 1
    value, at = polymax.maximize_ratio(num, den, (0.0, 3.0))
    assert (value, at) == (pytest.approx(0.5, rel=1e-15), pytest.approx(1.0, rel=1e-12))


def test_real_roots_inside() -> None:
    np.testing.assert_allclose(
        polymax.real_roots(Polynomial.fromroots([0.25, 0.5, 3.0]), (0.0, 1.0)), [0.25, 0.5]
    )


@pytest.mark.parametrize("seed", range(20))
def test_maximize_random_polynomials_against_dense_samples(seed: int) -> None:
    rng = np.random.RandomState(seed)
    p = Chebyshev(rng.normal(size=rng.randint(1, 19)), domain=[-1.5, 4.0])
    x = np.linspace(-1.5, 4.0, 100001)
    value, at = polymax.maximize(p, (-1.5, 4.0))
    dense = p(x).max()
    scale = np.abs(p.coef).sum()
    assert value >= dense - 1e-14 * scale
    assert value - dense <= 1e-6 * scale  # the grid is within 5.5e-5 of every time
    assert p(at) == value
