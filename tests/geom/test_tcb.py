"""Kochanek–Bartels tangents (1984 convention), step-size adjustment and end conditions."""

import numpy as np
import pytest
from numpy.polynomial import polynomial as npoly

from inbetween_cli.geom import tcb, trajectory
from inbetween_cli.geom.trajectory import Track

ATOL = 1e-12  # keys are O(1); tangents are 3-term combinations of them
# Derivatives below come from an exact cubic least-squares fit to 9 samples of a segment
# (the segments are cubics in local time, so the fit is exact up to rounding). The fit's
# Vandermonde matrix on [0, 1] has condition ~1e3, so fitted derivatives carry errors of
# ~1e3 eps * |data| ~ 1e-13; 1e-11 keeps a margin of 100.
FIT_ATOL = 1e-11


def _segment_fit(track, keys, k):
    """Power coefficients (in local time s of segment k) of the interpolated values."""
    times = np.asarray(track.times)
    s = np.linspace(0.0, 1.0, 9)
    t = times[k] + s * (times[k + 1] - times[k])
    values = trajectory.interpolate(track, keys, t)
    coef = npoly.polyfit(s, values, 3)
    np.testing.assert_allclose(npoly.polyval(s, coef).T, values, rtol=0, atol=FIT_ATOL)  # it is a cubic
    return coef


def _deriv(coef, s, order=1):
    return npoly.polyval(s, npoly.polyder(coef, m=order, axis=0))


def _params(k, tension=0.0, continuity=0.0, bias=0.0):
    return tuple(np.full(k, tension)), tuple(np.full(k, continuity)), tuple(np.full(k, bias))


def test_continuity_minus_one_gives_chords_as_tangents():
    rng = np.random.default_rng(1234)
    k = 6
    times = np.arange(k) * 2.5  # uniform keys: the step-size factors are 1
    keys = rng.normal(size=(k, 3))
    zeros = np.zeros(k)
    t_out, t_in = tcb.tangent_maps(times, zeros, np.full(k, -1.0), zeros, "natural")
    for i in range(1, k - 1):
        np.testing.assert_allclose(t_out[i] @ keys, keys[i + 1] - keys[i], rtol=0, atol=ATOL)
        np.testing.assert_allclose(t_in[i] @ keys, keys[i] - keys[i - 1], rtol=0, atol=ATOL)
    # the Hermite segments use them: the curve leaves key i along the next chord and
    # arrives along the previous one (a corner), so interior segments are straight lines
    tens, cont, bias = _params(k, continuity=-1.0)
    track = Track(tuple(times), "tcb", "natural", tens, cont, bias)
    for i in range(1, k - 1):
        after = _segment_fit(track, keys, i)
        before = _segment_fit(track, keys, i - 1)
        np.testing.assert_allclose(_deriv(after, 0.0), keys[i + 1] - keys[i], rtol=0, atol=FIT_ATOL)
        np.testing.assert_allclose(_deriv(before, 1.0), keys[i] - keys[i - 1], rtol=0, atol=FIT_ATOL)
    # χ = +1 is the mirror: outgoing along the previous chord, incoming along the next
    t_out, t_in = tcb.tangent_maps(times, zeros, np.full(k, 1.0), zeros, "natural")
    for i in range(1, k - 1):
        np.testing.assert_allclose(t_out[i] @ keys, keys[i] - keys[i - 1], rtol=0, atol=ATOL)
        np.testing.assert_allclose(t_in[i] @ keys, keys[i + 1] - keys[i], rtol=0, atol=ATOL)


def test_tension_one_gives_zero_interior_tangents():
    rng = np.random.default_rng(1234)
    k = 7
    times = np.cumsum(rng.uniform(0.5, 5.0, k))
    cont, bias = rng.uniform(-1, 1, k), rng.uniform(-1, 1, k)
    for ends in tcb.OPEN_ENDS:
        t_out, t_in = tcb.tangent_maps(times, np.ones(k), cont, bias, ends)
        np.testing.assert_array_equal(t_out[1:-1], 0.0)
        np.testing.assert_array_equal(t_in[1:-1], 0.0)


@pytest.mark.parametrize("ends", tcb.OPEN_ENDS)
def test_catmull_rom_equals_tcb_with_zero_parameters_on_uneven_keys(ends):
    rng = np.random.default_rng(1234)
    for _ in range(5):
        k = int(rng.integers(2, 8))
        times = tuple(np.cumsum(rng.uniform(0.3, 10.0, k)))
        t = np.linspace(times[0] - 1, times[-1] + 1, 200)
        cr = trajectory.weights(Track(times, "catmull-rom", ends), t)
        tens, cont, bias = _params(k)
        tc = trajectory.weights(Track(times, "tcb", ends, tens, cont, bias), t)
        np.testing.assert_allclose(cr, tc, rtol=0, atol=ATOL)


def test_catmull_rom_tangent_is_half_the_wide_chord_on_uniform_keys():
    rng = np.random.default_rng(1234)
    k = 6
    times = tuple(np.arange(k) * 3.0)
    keys = rng.normal(size=(k, 2))
    track = Track(times, "catmull-rom")
    for i in range(1, k - 1):
        expected = (keys[i + 1] - keys[i - 1]) / 2
        np.testing.assert_allclose(_deriv(_segment_fit(track, keys, i), 0.0), expected, rtol=0, atol=FIT_ATOL)
        np.testing.assert_allclose(
            _deriv(_segment_fit(track, keys, i - 1), 1.0), expected, rtol=0, atol=FIT_ATOL
        )


def test_step_size_adjustment_against_hand_computation():
    rng = np.random.default_rng(1234)
    times = np.array([0.0, 1.0, 4.0, 4.5])
    keys = rng.normal(size=(4, 2))
    tau, chi, beta = rng.uniform(-1, 1, 4), rng.uniform(-1, 1, 4), rng.uniform(-1, 1, 4)
    t_out, t_in = tcb.tangent_maps(times, tau, chi, beta, "natural")
    track = Track(tuple(times), "tcb", "natural", tuple(tau), tuple(chi), tuple(beta))
    for k, (n_prev, n_next) in {1: (1.0, 3.0), 2: (3.0, 0.5)}.items():
        dm, dp = keys[k] - keys[k - 1], keys[k + 1] - keys[k]
        ta, c, b = tau[k], chi[k], beta[k]
        out_plain = (1 - ta) * (1 + c) * (1 + b) / 2 * dm + (1 - ta) * (1 - c) * (1 - b) / 2 * dp
        in_plain = (1 - ta) * (1 - c) * (1 + b) / 2 * dm + (1 - ta) * (1 + c) * (1 - b) / 2 * dp
        out_expected = out_plain * 2 * n_next / (n_prev + n_next)
        in_expected = in_plain * 2 * n_prev / (n_prev + n_next)
        np.testing.assert_allclose(t_out[k] @ keys, out_expected, rtol=0, atol=ATOL)
        np.testing.assert_allclose(t_in[k] @ keys, in_expected, rtol=0, atol=ATOL)
        # and the curve's local-time derivatives at the key are those tangents
        np.testing.assert_allclose(
            _deriv(_segment_fit(track, keys, k), 0.0), out_expected, rtol=0, atol=FIT_ATOL
        )
        np.testing.assert_allclose(
            _deriv(_segment_fit(track, keys, k - 1), 1.0), in_expected, rtol=0, atol=FIT_ATOL
        )


def test_step_size_adjustment_makes_catmull_rom_c1_in_real_time():
    rng = np.random.default_rng(1234)
    times = np.cumsum(rng.uniform(0.2, 8.0, 7))
    keys = rng.normal(size=(7, 2))
    track = Track(tuple(times), "catmull-rom")
    h = np.diff(times)
    for k in range(1, 6):
        left = _deriv(_segment_fit(track, keys, k - 1), 1.0) / h[k - 1]
        right = _deriv(_segment_fit(track, keys, k), 0.0) / h[k]
        np.testing.assert_allclose(left, right, rtol=0, atol=FIT_ATOL / min(h))


@pytest.mark.parametrize("method", ["tcb", "catmull-rom"])
def test_natural_ends_have_zero_second_derivative(method):
    rng = np.random.default_rng(1234)
    for k in (3, 4, 7):
        times = tuple(np.cumsum(rng.uniform(0.5, 6.0, k)))
        keys = rng.normal(size=(k, 2))
        tens, cont, bias = (tuple(rng.uniform(-1, 1, k)) for _ in range(3))
        track = Track(times, method, "natural", tens, cont, bias)
        first, last = _segment_fit(track, keys, 0), _segment_fit(track, keys, k - 2)
        # second derivatives from the fit: Vandermonde error ~1e3 eps times 2nd-derivative scale
        np.testing.assert_allclose(_deriv(first, 0.0, 2), 0.0, rtol=0, atol=10 * FIT_ATOL)
        np.testing.assert_allclose(_deriv(last, 1.0, 2), 0.0, rtol=0, atol=10 * FIT_ATOL)
        # not trivially: the second derivative at the far end of the first segment is not 0
        assert np.abs(_deriv(first, 1.0, 2)).max() > 1e-6


@pytest.mark.parametrize("method", ["tcb", "catmull-rom"])
def test_zero_velocity_ends_have_zero_tangents(method):
    rng = np.random.default_rng(1234)
    for k in (2, 3, 6):
        times = np.cumsum(rng.uniform(0.5, 6.0, k))
        tens, cont, bias = (rng.uniform(-1, 1, k) for _ in range(3))
        t_out, t_in = tcb.tangent_maps(times, tens, cont, bias, "zero-velocity")
        np.testing.assert_array_equal(t_out[0], 0.0)
        np.testing.assert_array_equal(t_in[-1], 0.0)
        keys = rng.normal(size=(k, 2))
        track = Track(tuple(times), method, "zero-velocity", tuple(tens), tuple(cont), tuple(bias))
        np.testing.assert_allclose(_deriv(_segment_fit(track, keys, 0), 0.0), 0.0, rtol=0, atol=FIT_ATOL)
        np.testing.assert_allclose(_deriv(_segment_fit(track, keys, k - 2), 1.0), 0.0, rtol=0, atol=FIT_ATOL)


def test_two_keys_natural_tcb_is_linear():
    rng = np.random.default_rng(1234)
    times = (2.0, 7.5)
    tens, cont, bias = (tuple(rng.uniform(-1, 1, 2)) for _ in range(3))
    t = np.linspace(2.0, 7.5, 23)
    s = (t - 2.0) / 5.5
    for method in ("tcb", "catmull-rom"):
        w = trajectory.weights(Track(times, method, "natural", tens, cont, bias), t)
        np.testing.assert_allclose(w, np.stack([1 - s, s], axis=1), rtol=0, atol=ATOL)
    # contrast: zero-velocity ends on two keys give the smoothstep 3s^2 - 2s^3
    w = trajectory.weights(Track(times, "tcb", "zero-velocity", tens, cont, bias), t)
    smooth = 3 * s**2 - 2 * s**3
    np.testing.assert_allclose(w, np.stack([1 - smooth, smooth], axis=1), rtol=0, atol=ATOL)


def test_unknown_end_condition_is_rejected():
    with pytest.raises(ValueError, match="end condition"):
        tcb.tangent_maps(np.arange(3.0), np.zeros(3), np.zeros(3), np.zeros(3), "periodic")
