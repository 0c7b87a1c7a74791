"""Trajectory methods: weights matrices, linearity, clamped (nonlinear), natural, easing."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.polynomial import polynomial as npoly

from inbetween_cli.geom import trajectory
from inbetween_cli.geom.tcb import OPEN_ENDS as ENDS
from inbetween_cli.geom.trajectory import LINEAR_METHODS, Track

HYP = settings(max_examples=25, deadline=None, derandomize=True, database=None)
# Fitted derivatives: exact cubic least-squares fit to 9 samples of one segment; the
# Vandermonde matrix on [0, 1] has condition ~1e3, so errors are ~1e3 eps * |data|;
# 1e-11 keeps a margin of ~100 for O(1) data.
FIT_ATOL = 1e-11


@st.composite
def tracks(draw, method, ends, min_keys=2, max_keys=6, params=True, easing=None):
    k = draw(st.integers(min_keys, max_keys))
    start = draw(st.floats(-100.0, 100.0))
    gaps = draw(st.lists(st.floats(0.25, 25.0), min_size=k - 1, max_size=k - 1))
    times = tuple(float(x) for x in np.cumsum([start, *gaps]))

    def per_key(lo, hi):
        return tuple(draw(st.lists(st.floats(lo, hi), min_size=k, max_size=k)))

    tension, continuity, bias = ((), (), ())
    if params:
        tension, continuity, bias = per_key(-1.0, 1.0), per_key(-1.0, 1.0), per_key(-1.0, 1.0)
    use_easing = draw(st.booleans()) if easing is None else easing
    ease_in, ease_out = (per_key(0.0, 1.0), per_key(0.0, 1.0)) if use_easing else ((), ())
    return Track(times, method, ends, tension, continuity, bias, ease_in, ease_out)


def sample_times(track, m=61):
    times = np.asarray(track.times)
    return np.concatenate([np.linspace(times[0] - 3.0, times[-1] + 3.0, m), times])


def _scale(w):
    return max(1.0, float(np.abs(w).sum(axis=1).max()))


LINEAR_CASES = [(m, e) for m in LINEAR_METHODS for e in ENDS]


@pytest.mark.parametrize(("method", "ends"), LINEAR_CASES)
@HYP
@given(data=st.data())
def test_weight_rows_sum_to_one(method, ends, data):
    track = data.draw(tracks(method, ends))
    w = trajectory.weights(track, sample_times(track))
    assert w.shape == (61 + len(track.times), len(track.times))
    # a K-term sum rounds to K eps sum|w|; 1e-12 sum|w| is > 100x that
    np.testing.assert_allclose(w.sum(axis=1), 1.0, rtol=0, atol=1e-12 * _scale(w))


@pytest.mark.parametrize(("method", "ends"), LINEAR_CASES)
@HYP
@given(data=st.data())
def test_weights_at_key_times_are_identity(method, ends, data):
    track = data.draw(tracks(method, ends))
    w = trajectory.weights(track, np.asarray(track.times))
    np.testing.assert_array_equal(w, np.eye(len(track.times)))  # keys are hit exactly


@pytest.mark.parametrize(("method", "ends"), LINEAR_CASES)
@HYP
@given(data=st.data(), a=st.floats(-3.0, 3.0), b=st.floats(-3.0, 3.0))
def test_superposition(method, ends, data, a, b):
    track = data.draw(tracks(method, ends))
    rng = np.random.default_rng(1234)
    k = len(track.times)
    x, y = rng.normal(size=(k, 4)), rng.normal(scale=10.0, size=(k, 4))
    t = sample_times(track)
    lhs = trajectory.interpolate(track, a * x + b * y, t)
    rhs = a * trajectory.interpolate(track, x, t) + b * trajectory.interpolate(track, y, t)
    scale = _scale(trajectory.weights(track, t)) * (abs(a) * np.abs(x).max() + abs(b) * np.abs(y).max())
    np.testing.assert_allclose(lhs, rhs, rtol=0, atol=1e-12 * max(scale, 1.0))


@pytest.mark.parametrize("method", trajectory.METHODS)
@pytest.mark.parametrize("ends", ENDS)
def test_times_outside_key_range_hold_end_keys(method, ends):
    rng = np.random.default_rng(1234)
    times = tuple(np.cumsum(rng.uniform(0.5, 5.0, 5)))
    keys = rng.normal(size=(5, 2))
    track = Track(times, method, ends, tuple(rng.uniform(-1, 1, 5)), ease_in=tuple(rng.uniform(0, 1, 5)))
    before = np.array([times[0] - 100.0, times[0] - 1e-9])
    after = np.array([times[-1] + 1e-9, times[-1] + 100.0])
    np.testing.assert_array_equal(trajectory.interpolate(track, keys, before), keys[[0, 0]])
    np.testing.assert_array_equal(trajectory.interpolate(track, keys, after), keys[[-1, -1]])
    if method in LINEAR_METHODS:
        w = trajectory.weights(track, np.concatenate([before, after]))
        np.testing.assert_array_equal(w, np.eye(5)[[0, 0, 4, 4]])


def test_single_key_is_constant():
    keys = np.array([[1.5, -2.0]])
    for method in trajectory.METHODS:
        out = trajectory.interpolate(Track((3.0,), method), keys, np.array([0.0, 3.0, 9.0]))
        np.testing.assert_array_equal(out, keys[[0, 0, 0]])


# --- clamped: the nonlinear method --------------------------------------------------------


def test_clamped_is_not_a_weights_method():
    with pytest.raises(ValueError, match="not linear"):
        trajectory.weights(Track((0.0, 1.0, 2.0), "clamped"), np.array([0.5]))
    assert not Track((0.0, 1.0), "clamped").linear


@pytest.mark.parametrize("ends", ENDS)
def test_clamped_breaks_superposition(ends):
    # x is monotone (non-zero tangent at the middle key); x + y has an extremum there,
    # so its middle tangent is clamped to zero while the sum of the tangents is not.
    track = Track((0.0, 1.0, 2.0), "clamped", ends)
    x = np.array([[0.0], [1.0], [2.0]])
    y = np.array([[0.0], [0.0], [-4.0]])
    t = np.linspace(0.0, 2.0, 41)
    together = trajectory.interpolate(track, x + y, t)
    apart = trajectory.interpolate(track, x, t) + trajectory.interpolate(track, y, t)
    np.testing.assert_allclose(together[::20], apart[::20], rtol=0, atol=1e-12)  # keys agree
    assert np.abs(together - apart).max() > 0.05  # but the inbetweens do not


@pytest.mark.parametrize("ends", ENDS)
@HYP
@given(data=st.data())
def test_clamped_hits_keys_exactly(ends, data):
    track = data.draw(tracks("clamped", ends))
    rng = np.random.default_rng(1234)
    keys = rng.normal(size=(len(track.times), 3))
    np.testing.assert_array_equal(trajectory.interpolate(track, keys, np.asarray(track.times)), keys)


@st.composite
def monotone_keys(draw, k):
    steps = draw(st.lists(st.one_of(st.just(0.0), st.floats(0.0, 10.0)), min_size=k - 1, max_size=k - 1))
    start = draw(st.floats(-10.0, 10.0))
    sign = draw(st.sampled_from([-1.0, 1.0]))
    return start + sign * np.cumsum([0.0, *steps])


@pytest.mark.parametrize("ends", ENDS)
@HYP
@given(data=st.data())
def test_clamped_does_not_overshoot_monotone_data(ends, data):
    # tension in [0, 1] scales the (already limited) slopes down; negative tension scales
    # them up past the Fritsch–Carlson bound and is not covered by this claim
    track = data.draw(tracks("clamped", ends, params=False))
    k = len(track.times)
    tension = tuple(data.draw(st.lists(st.floats(0.0, 1.0), min_size=k, max_size=k)))
    track = Track(track.times, "clamped", ends, tension, ease_in=track.ease_in, ease_out=track.ease_out)
    keys = data.draw(monotone_keys(k))[:, None]
    times = np.asarray(track.times)
    for i in range(k - 1):
        t = np.linspace(times[i], times[i + 1], 101)
        v = trajectory.interpolate(track, keys, t)[:, 0]
        lo, hi = min(keys[i, 0], keys[i + 1, 0]), max(keys[i, 0], keys[i + 1, 0])
        tol = 1e-12 * max(1.0, np.abs(keys).max())
        assert v.min() >= lo - tol and v.max() <= hi + tol


@pytest.mark.parametrize("ends", ENDS)
@HYP
@given(data=st.data())
def test_clamped_segments_stay_within_their_keys_for_any_data(ends, data):
    # every segment's end slopes are 0 or of the chord's sign and at most 3x the chord
    # slope, so each segment is monotone: in particular an extremum key is not overshot
    track = data.draw(tracks("clamped", ends, params=False))
    k = len(track.times)
    tension = tuple(data.draw(st.lists(st.floats(0.0, 1.0), min_size=k, max_size=k)))
    track = Track(track.times, "clamped", ends, tension, ease_in=track.ease_in, ease_out=track.ease_out)
    keys = np.asarray(data.draw(st.lists(st.floats(-10.0, 10.0), min_size=k, max_size=k)))[:, None]
    times = np.asarray(track.times)
    tol = 1e-12 * max(1.0, np.abs(keys).max())
    for i in range(k - 1):
        v = trajectory.interpolate(track, keys, np.linspace(times[i], times[i + 1], 101))[:, 0]
        assert v.min() >= min(keys[i, 0], keys[i + 1, 0]) - tol
        assert v.max() <= max(keys[i, 0], keys[i + 1, 0]) + tol


def test_clamped_extremum_key_is_flat():
    rng = np.random.default_rng(1234)
    times = tuple(np.cumsum(rng.uniform(0.5, 3.0, 5)))
    keys = np.array([[0.0], [2.0], [-1.0], [3.0], [2.5]])  # extrema at keys 1, 2, 3
    track = Track(times, "clamped")
    h = np.diff(times)
    for i in (1, 2, 3):
        after = _real_deriv(_segment_fit(track, keys, i), 0.0, 1, h[i])
        before = _real_deriv(_segment_fit(track, keys, i - 1), 1.0, 1, h[i - 1])
        np.testing.assert_allclose([after, before], 0.0, rtol=0, atol=FIT_ATOL / min(h))


def test_linear_methods_do_overshoot_where_clamped_does_not():
    # the reason clamped exists: Catmull-Rom overshoots a step in monotone data
    track = Track((0.0, 1.0, 2.0, 3.0), "catmull-rom")
    keys = np.array([[0.0], [0.0], [1.0], [1.0]])
    t = np.linspace(0.0, 3.0, 301)
    assert trajectory.interpolate(track, keys, t).min() < -1e-3
    clamped = trajectory.interpolate(Track(track.times, "clamped"), keys, t)
    assert clamped.min() >= 0.0 and clamped.max() <= 1.0


# --- natural: the global C² spline ----------------------------------------------------------


def _segment_fit(track, keys, k):
    times = np.asarray(track.times)
    s = np.linspace(0.0, 1.0, 9)
    values = trajectory.interpolate(track, keys, times[k] + s * (times[k + 1] - times[k]))
    coef = npoly.polyfit(s, values, 3)
    np.testing.assert_allclose(npoly.polyval(s, coef).T, values, rtol=0, atol=FIT_ATOL)
    return coef


def _real_deriv(coef, s, order, h):
    return npoly.polyval(s, npoly.polyder(coef, m=order, axis=0)) / h**order


@pytest.mark.parametrize("ends", ENDS)
def test_natural_is_c2_at_interior_keys(ends):
    rng = np.random.default_rng(1234)
    for k in (3, 5, 8):
        times = np.cumsum(rng.uniform(0.5, 4.0, k))
        keys = rng.normal(size=(k, 2))
        track = Track(tuple(times), "natural", ends)
        h = np.diff(times)
        third_jump = 0.0
        for i in range(1, k - 1):
            left, right = _segment_fit(track, keys, i - 1), _segment_fit(track, keys, i)
            for order in (0, 1, 2):
                lo = _real_deriv(left, 1.0, order, h[i - 1])
                hi = _real_deriv(right, 0.0, order, h[i])
                # fitted local derivatives err by FIT_ATOL; real-time ones by FIT_ATOL / h^order
                np.testing.assert_allclose(lo, hi, rtol=0, atol=10 * FIT_ATOL / min(h) ** order)
            third_jump = max(
                third_jump,
                np.abs(_real_deriv(left, 1.0, 3, h[i - 1]) - _real_deriv(right, 0.0, 3, h[i])).max(),
            )
        assert third_jump > 1e-3  # a genuine cubic spline, not a smoother curve


def _thomas(sub, diag, sup, rhs):
    """Tridiagonal solve (no pivoting; the spline systems are diagonally dominant)."""
    n = diag.shape[0]
    c, d = np.zeros(n), np.zeros((n,) + rhs.shape[1:])
    c[0], d[0] = sup[0] / diag[0], rhs[0] / diag[0]
    for i in range(1, n):
        den = diag[i] - sub[i] * c[i - 1]
        c[i] = sup[i] / den if i < n - 1 else 0.0
        d[i] = (rhs[i] - sub[i] * d[i - 1]) / den
    out = np.zeros_like(d)
    out[-1] = d[-1]
    for i in range(n - 2, -1, -1):
        out[i] = d[i] - c[i] * out[i + 1]
    return out


def natural_reference(times, keys, t, ends):
    """Cubic spline through the keys from its slopes m (a different unknown than M).

    C² at interior keys: m_{k-1}/h_{k-1} + 2 m_k (1/h_{k-1} + 1/h_k) + m_{k+1}/h_k =
    3 (δ_{k-1}/h_{k-1} + δ_k/h_k); natural ends 2 m_0 + m_1 = 3 δ_0 (and mirror);
    zero-velocity ends m = 0.
    """
    k = times.shape[0]
    h = np.diff(times)
    delta = np.diff(keys, axis=0) / h[:, None]
    sub, diag, sup = np.zeros(k), np.zeros(k), np.zeros(k)
    rhs = np.zeros_like(keys)
    for i in range(1, k - 1):
        sub[i], diag[i], sup[i] = 1 / h[i - 1], 2 * (1 / h[i - 1] + 1 / h[i]), 1 / h[i]
        rhs[i] = 3 * (delta[i - 1] / h[i - 1] + delta[i] / h[i])
    if ends == "natural":
        diag[0], sup[0], rhs[0] = 2.0, 1.0, 3 * delta[0]
        sub[-1], diag[-1], rhs[-1] = 1.0, 2.0, 3 * delta[-1]
    else:
        diag[0] = diag[-1] = 1.0
    m = _thomas(sub, diag, sup, rhs)
    seg = np.clip(np.searchsorted(times, t, side="right") - 1, 0, k - 2)
    hh = h[seg][:, None]
    s = ((t - times[seg]) / h[seg])[:, None]
    return (
        (1 + 2 * s) * (1 - s) ** 2 * keys[seg]
        + s**2 * (3 - 2 * s) * keys[seg + 1]
        + s * (1 - s) ** 2 * hh * m[seg]
        - s**2 * (1 - s) * hh * m[seg + 1]
    )


@pytest.mark.parametrize("ends", ENDS)
@HYP
@given(data=st.data())
def test_natural_matches_independent_spline_reference(ends, data):
    track = data.draw(tracks("natural", ends, params=False, easing=False))
    rng = np.random.default_rng(1234)
    times = np.asarray(track.times)
    keys = rng.normal(size=(times.shape[0], 3))
    t = np.concatenate([np.linspace(times[0], times[-1], 97), times])
    ref = natural_reference(times, keys, t, ends)
    # both are O(1) data through O(1) weights; the two solves round differently by
    # ~cond * eps with cond <= ~1e3 for gap ratios up to 100
    np.testing.assert_allclose(trajectory.interpolate(track, keys, t), ref, rtol=0, atol=1e-12)


def test_natural_end_conditions():
    rng = np.random.default_rng(1234)
    for k in (2, 3, 6):
        times = np.cumsum(rng.uniform(0.5, 4.0, k))
        keys = rng.normal(size=(k, 2))
        h = np.diff(times)
        nat = Track(tuple(times), "natural", "natural")
        zv = Track(tuple(times), "natural", "zero-velocity")
        first, last = _segment_fit(nat, keys, 0), _segment_fit(nat, keys, k - 2)
        np.testing.assert_allclose(
            _real_deriv(first, 0.0, 2, h[0]), 0.0, rtol=0, atol=10 * FIT_ATOL / h[0] ** 2
        )
        np.testing.assert_allclose(
            _real_deriv(last, 1.0, 2, h[-1]), 0.0, rtol=0, atol=10 * FIT_ATOL / h[-1] ** 2
        )
        first, last = _segment_fit(zv, keys, 0), _segment_fit(zv, keys, k - 2)
        np.testing.assert_allclose(_real_deriv(first, 0.0, 1, h[0]), 0.0, rtol=0, atol=FIT_ATOL / h[0])
        np.testing.assert_allclose(_real_deriv(last, 1.0, 1, h[-1]), 0.0, rtol=0, atol=FIT_ATOL / h[-1])


# --- easing ---------------------------------------------------------------------------------


@HYP
@given(ease_out=st.floats(0.0, 1.0), ease_in=st.floats(0.0, 1.0))
def test_ease_is_monotone_with_prescribed_ends(ease_out, ease_in):
    s = np.linspace(0.0, 1.0, 2001)
    e = trajectory.ease(s, np.full(s.shape, ease_out), np.full(s.shape, ease_in))
    assert e[0] == 0.0 and e[-1] == 1.0
    # e' >= 0 analytically; consecutive values may only tie (or differ by rounding, ~eps)
    assert np.all(np.diff(e) >= -4e-16)
    assert np.all((e >= 0.0) & (e <= 1.0))
    coef = npoly.polyfit(s[::100], e[::100], 3)  # e is a cubic: the fit is exact
    slope = npoly.polyder(coef)
    assert npoly.polyval(0.0, slope) == pytest.approx(1.0 - ease_out, abs=1e-11)
    assert npoly.polyval(1.0, slope) == pytest.approx(1.0 - ease_in, abs=1e-11)


def test_ease_zero_is_identity():
    s = np.linspace(0.0, 1.0, 11)
    np.testing.assert_allclose(trajectory.ease(s, np.zeros(11), np.zeros(11)), s, rtol=0, atol=1e-15)


@pytest.mark.parametrize("method", ["linear", "catmull-rom", "tcb", "natural"])
def test_easing_is_a_time_remap_of_the_weights(method):
    rng = np.random.default_rng(1234)
    k = 5
    times = np.cumsum(rng.uniform(0.5, 5.0, k))
    ease_out, ease_in = rng.uniform(0, 1, k), rng.uniform(0, 1, k)
    tens = tuple(rng.uniform(-1, 1, k))
    plain = Track(tuple(times), method, tension=tens)
    eased = Track(tuple(times), method, tension=tens, ease_in=tuple(ease_in), ease_out=tuple(ease_out))
    t = rng.uniform(times[0], times[-1], 50)
    seg = np.searchsorted(times, t, side="right") - 1
    h = times[seg + 1] - times[seg]
    s = (t - times[seg]) / h
    e = trajectory.ease(s, ease_out[seg], ease_in[seg + 1])
    w_eased = trajectory.weights(eased, t)
    np.testing.assert_allclose(w_eased, trajectory.weights(plain, times[seg] + e * h), rtol=0, atol=1e-12)
    assert np.abs(w_eased - trajectory.weights(plain, t)).max() > 1e-3  # easing does something
    np.testing.assert_allclose(w_eased.sum(axis=1), 1.0, rtol=0, atol=1e-12 * _scale(w_eased))
    np.testing.assert_array_equal(trajectory.weights(eased, times), np.eye(k))


def test_full_ease_starts_and_stops_at_rest():
    track = Track((0.0, 2.0), "linear", ease_in=(1.0, 1.0), ease_out=(1.0, 1.0))
    keys = np.array([[0.0], [1.0]])
    coef = _segment_fit(track, keys, 0)
    np.testing.assert_allclose(_real_deriv(coef, np.array([0.0, 1.0]), 1, 2.0), 0.0, rtol=0, atol=FIT_ATOL)


# --- condition number -----------------------------------------------------------------------


@pytest.mark.parametrize("method", ["step", "linear", "catmull-rom", "tcb", "clamped"])
@pytest.mark.parametrize("ends", ENDS)
def test_condition_number_is_one_for_local_methods(method, ends):
    rng = np.random.default_rng(1234)
    times = tuple(np.cumsum(rng.uniform(0.1, 20.0, 6)))
    assert trajectory.condition_number(Track(times, method, ends)) == 1.0


@pytest.mark.parametrize("ends", ENDS)
@HYP
@given(data=st.data())
def test_condition_number_above_one_for_natural_with_three_keys_or_more(ends, data):
    track = data.draw(tracks("natural", ends, min_keys=3, params=False, easing=False))
    cond = trajectory.condition_number(track)
    assert np.isfinite(cond) and cond > 1.0


def test_condition_number_of_two_key_natural_tracks():
    # natural ends on two keys: the system is M = 0 (identity); zero-velocity ends solve
    # [[2h, h], [h, 2h]] M = ..., whose condition number is 3 for any h
    assert trajectory.condition_number(Track((0.0, 4.0), "natural", "natural")) == 1.0
    assert trajectory.condition_number(Track((0.0, 4.0), "natural", "zero-velocity")) == pytest.approx(3.0)


def test_two_key_natural_spline_honours_end_condition():
    t = np.linspace(1.0, 3.0, 21)
    s = (t - 1.0) / 2.0
    lin = trajectory.weights(Track((1.0, 3.0), "natural", "natural"), t)
    np.testing.assert_allclose(lin, np.stack([1 - s, s], axis=1), rtol=0, atol=1e-15)
    # zero velocity at both ends of a single cubic: the smoothstep 3 s^2 - 2 s^3
    zv = trajectory.weights(Track((1.0, 3.0), "natural", "zero-velocity"), t)
    smooth = 3 * s**2 - 2 * s**3
    np.testing.assert_allclose(zv, np.stack([1 - smooth, smooth], axis=1), rtol=0, atol=1e-14)


def _natural_weights_solving_each_call(track: Track, t: np.ndarray) -> np.ndarray:
    """The ``natural`` weights as computed before the operator was cached (reference)."""
    times = np.asarray(track.times, dtype=np.float64)
    a, r = trajectory.natural_system(times, track.ends)
    e = np.linalg.solve(a, r)
    seg, s = trajectory.locate(times, t, track)
    m = np.arange(t.shape[0])
    h = (times[seg + 1] - times[seg])[:, None]
    b = s[:, None]
    lo = 1.0 - b
    w = h**2 / 6.0 * ((lo**3 - lo) * e[seg] + (b**3 - b) * e[seg + 1])
    np.add.at(w, (m, seg), lo[:, 0])
    np.add.at(w, (m, seg + 1), b[:, 0])
    return w


@pytest.mark.parametrize("ends", ENDS)
def test_natural_weights_unchanged_by_the_cached_operator(ends):
    rng = np.random.RandomState(1234)
    times = tuple(np.cumsum(rng.uniform(0.5, 3.0, 12)).tolist())
    track = Track(times, "natural", ends, ease_in=tuple(rng.uniform(0, 1, 12)), ease_out=())
    t = np.linspace(times[0] - 1, times[-1] + 1, 97)
    np.testing.assert_array_equal(trajectory.weights(track, t), _natural_weights_solving_each_call(track, t))


def test_natural_system_is_solved_once_per_track(monkeypatch):
    calls = []
    solve = np.linalg.solve

    def counting(a, b):
        calls.append(a.shape)
        return solve(a, b)

    monkeypatch.setattr(np.linalg, "solve", counting)
    track = Track((0.0, 3.0, 4.0, 9.0, 12.0), "natural", "zero-velocity")
    blocks = [np.linspace(0, 12, 64) + k for k in range(5)]
    first = [trajectory.weights(track, t) for t in blocks]
    assert len(calls) == 1
    again = Track(track.times, "natural", "zero-velocity")  # another track: its own solve
    trajectory.weights(again, blocks[0])
    assert len(calls) == 2
    for t, w in zip(blocks, first, strict=True):
        np.testing.assert_array_equal(trajectory.weights(track, t), w)
    assert len(calls) == 2
    assert not track.natural_operator.flags.writeable


@pytest.mark.parametrize("method", ["tcb", "clamped"])
@pytest.mark.parametrize("ends", ENDS)
@pytest.mark.parametrize("count", [2, 4])
def test_end_keys_tension_has_no_effect(method, ends, count):
    """End keys' tangents come from ``ends`` alone, in ``tcb`` and in ``clamped`` alike."""
    rng = np.random.RandomState(1234)
    times = tuple(np.cumsum(rng.uniform(0.5, 3.0, count)).tolist())
    keys = rng.uniform(-100, 100, (count, 3))
    t = np.linspace(times[0], times[-1], 41)
    inner = [0.3] * (count - 2)
    plain = Track(times, method, ends, tension=tuple([0.0, *inner, 0.0]))
    tense = Track(times, method, ends, tension=tuple([0.9, *inner, -0.7]))
    np.testing.assert_array_equal(
        trajectory.interpolate(tense, keys, t), trajectory.interpolate(plain, keys, t)
    )
