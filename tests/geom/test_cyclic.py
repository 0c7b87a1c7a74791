"""Cyclic ends: the keys repeat every ``period`` frames, seamlessly (docs/theory.md)."""

import numpy as np
import pytest

from inbetween_cli.geom import trajectory
from inbetween_cli.geom.trajectory import LINEAR_METHODS, METHODS, Track

TIMES = (2.0, 5.0, 9.5, 14.0, 17.0)
PERIOD = 20.0  # the segment from the last key back to the first is 5 frames long
RNG = np.random.default_rng(1989)
TENSION = tuple(RNG.uniform(-0.8, 0.8, 5))
CONTINUITY = tuple(RNG.uniform(-0.8, 0.8, 5))
BIAS = tuple(RNG.uniform(-0.8, 0.8, 5))
EASE_IN = tuple(RNG.uniform(0.0, 1.0, 5))
EASE_OUT = tuple(RNG.uniform(0.0, 1.0, 5))
KEYS = RNG.normal(size=(5, 3))


def cyclic(method: str, params: bool = True, easing: bool = False, times=TIMES, period=PERIOD) -> Track:
    k = len(times)
    return Track(
        tuple(times),
        method,
        "cyclic",
        TENSION[:k] if params else (),
        CONTINUITY[:k] if params else (),
        BIAS[:k] if params else (),
        EASE_IN[:k] if easing else (),
        EASE_OUT[:k] if easing else (),
        period=period,
    )


def unrolled(track: Track, copies: int = 3) -> Track:
    """The same keys repeated ``copies`` times, ``period`` apart, on an open track."""
    assert track.period is not None
    k = len(track.times)
    times = tuple(t + c * track.period for c in range(copies) for t in track.times)

    def rep(values: tuple[float, ...]) -> tuple[float, ...]:
        return values * copies if values else ()

    return Track(
        times,
        track.method,
        "natural",
        rep(track.tension),
        rep(track.continuity),
        rep(track.bias),
        rep(track.ease_in),
        rep(track.ease_out),
    ), k


# --- local methods: the cyclic track is the middle copy of the unrolled one ------------------


@pytest.mark.parametrize("method", ["step", "linear", "catmull-rom", "tcb", "clamped"])
@pytest.mark.parametrize("easing", [False, True])
def test_cyclic_equals_the_middle_copy_of_the_unrolled_keys(method, easing):
    # a local method's tangents use the neighbours only: in the middle copy, the
    # neighbours of the first and last keys are the other copies' last and first keys,
    # exactly the wrapped neighbours
    track = cyclic(method, easing=easing)
    open_track, k = unrolled(track)
    t = np.linspace(TIMES[0], TIMES[0] + PERIOD, 201)[:-1]
    got = trajectory.interpolate(track, KEYS, t)
    want = trajectory.interpolate(open_track, np.concatenate([KEYS] * 3), t + PERIOD)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)


def test_tcb_cyclic_against_a_hand_computed_seam_tangent():
    # catmull-rom at key 0: neighbours are the last key (5 frames before) and key 1 (3 after)
    track = cyclic("catmull-rom", params=False)
    t_out, t_in = trajectory.tcb.tangent_maps(
        np.asarray(TIMES), np.zeros(5), np.zeros(5), np.zeros(5), "cyclic", PERIOD
    )
    n_prev, n_next = 5.0, 3.0
    chord = (KEYS[1] - KEYS[4]) / 2  # (Δ₋ + Δ₊)/2
    np.testing.assert_allclose(t_out[0] @ KEYS, chord * 2 * n_next / (n_prev + n_next), atol=1e-15)
    np.testing.assert_allclose(t_in[0] @ KEYS, chord * 2 * n_prev / (n_prev + n_next), atol=1e-15)
    assert track.cyclic


# --- natural: the periodic cubic spline ------------------------------------------------------


def periodic_spline_reference(times, period, keys, t):
    """The periodic C² cubic through the keys, solved densely for all 4K coefficients.

    On segment ``j`` (from key ``j`` to key ``j + 1`` wrapped, length ``h_j``), ``p_j(x) =
    a + b x + c x² + d x³`` with ``x = t - t_j``; conditions: the values at both ends, and
    equal first and second derivatives where each segment meets the next (the last meets
    the first).
    """
    k = len(times)
    h = np.diff(np.append(times, times[0] + period))
    a = np.zeros((4 * k, 4 * k))
    rhs = np.zeros((4 * k, keys.shape[1]))
    row = 0
    for j in range(k):
        nxt = (j + 1) % k
        c = 4 * j
        a[row, c] = 1.0
        rhs[row] = keys[j]
        row += 1
        a[row, c : c + 4] = [1.0, h[j], h[j] ** 2, h[j] ** 3]
        rhs[row] = keys[nxt]
        row += 1
        n = 4 * nxt
        a[row, c : c + 4] = [0.0, 1.0, 2 * h[j], 3 * h[j] ** 2]
        a[row, n + 1] -= 1.0
        row += 1
        a[row, c : c + 4] = [0.0, 0.0, 2.0, 6 * h[j]]
        a[row, n + 2] -= 2.0
        row += 1
    coef = np.linalg.solve(a, rhs).reshape(k, 4, -1)
    u = times[0] + np.mod(t - times[0], period)
    seg = np.searchsorted(np.asarray(times), u, side="right") - 1
    x = (u - np.asarray(times)[seg])[:, None]
    c = coef[seg]
    return c[:, 0] + c[:, 1] * x + c[:, 2] * x**2 + c[:, 3] * x**3


@pytest.mark.parametrize("times", [TIMES, (0.0, 7.0), (1.0, 2.0, 10.0)])
def test_natural_cyclic_is_the_periodic_spline(times):
    track = cyclic("natural", params=False, times=times)
    keys = KEYS[: len(times)]
    t = np.linspace(-30.0, 50.0, 321)
    got = trajectory.interpolate(track, keys, t)
    want = periodic_spline_reference(times, PERIOD, keys, t)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-11)


def test_natural_cyclic_condition_number_is_finite_and_small():
    assert 1.0 < trajectory.condition_number(cyclic("natural")) < 100.0


# --- the seam ---------------------------------------------------------------------------------


def derivatives_at_seam(track: Track, h: float = 1e-3) -> tuple[np.ndarray, np.ndarray]:
    """Second-order one-sided derivatives just before and just after the loop point."""
    end = TIMES[0] + PERIOD
    before = trajectory.interpolate(track, KEYS, np.array([end, end - h, end - 2 * h]))
    after = trajectory.interpolate(track, KEYS, np.array([end, end + h, end + 2 * h]))
    left = (3 * before[0] - 4 * before[1] + before[2]) / (2 * h)
    right = (-3 * after[0] + 4 * after[1] - after[2]) / (2 * h)
    return left, right


@pytest.mark.parametrize("method", ["catmull-rom", "tcb", "natural", "clamped"])
def test_velocity_is_continuous_across_the_loop_point(method):
    # continuity ≠ 0 makes a corner at a key on purpose: keep tension and bias only
    track = Track(TIMES, method, "cyclic", TENSION, (), BIAS, period=PERIOD)
    left, right = derivatives_at_seam(track)
    scale = float(np.abs(left).max())
    np.testing.assert_allclose(left, right, rtol=0, atol=1e-5 * scale)
    # played in a loop, the same keys on an open track jump in velocity: not vacuous
    open_track = Track(TIMES, method, "natural", TENSION, (), BIAS)
    h = 1e-3
    ends = trajectory.interpolate(
        open_track, KEYS, np.array([TIMES[-1] - h, TIMES[-1], TIMES[0], TIMES[0] + h])
    )
    assert np.abs((ends[1] - ends[0]) / h - (ends[3] - ends[2]) / h).max() > 1e-2 * scale


def test_frame_after_the_cycle_shows_the_first_frame_exactly():
    track = Track((0.0, 8.0, 16.0), "tcb", "cyclic", (0.3, 0.0, -0.2), period=24.0)
    frames = np.arange(0.0, 24.0)
    one = trajectory.interpolate(track, KEYS[:3], frames)
    later = trajectory.interpolate(track, KEYS[:3], np.concatenate([frames + 24.0, frames - 48.0]))
    np.testing.assert_array_equal(later[:24], one)
    np.testing.assert_array_equal(later[24:], one)
    np.testing.assert_array_equal(trajectory.interpolate(track, KEYS[:3], np.array([24.0])), KEYS[:1])


def test_natural_second_derivative_is_continuous_across_the_loop_point():
    track = cyclic("natural", params=False)
    end, h = TIMES[0] + PERIOD, 1e-2
    v = trajectory.interpolate(track, KEYS, end + h * np.arange(-3.0, 4.0))
    left = v[3] - 2 * v[2] + v[1]
    right = v[5] - 2 * v[4] + v[3]
    np.testing.assert_allclose(left / h**2, right / h**2, rtol=0, atol=0.05 * np.abs(left / h**2).max())


# --- linearity: the checker's guarantees -------------------------------------------------------


@pytest.mark.parametrize("method", LINEAR_METHODS)
@pytest.mark.parametrize("easing", [False, True])
def test_cyclic_weights_are_linear_sum_to_one_and_hit_the_keys(method, easing):
    track = cyclic(method, easing=easing)
    t = np.linspace(-40.0, 60.0, 401)
    w = trajectory.weights(track, t)
    np.testing.assert_allclose(w.sum(axis=1), 1.0, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(trajectory.weights(track, np.asarray(TIMES)), np.eye(5))
    x, y = RNG.normal(size=(5, 2)), RNG.normal(size=(5, 2))
    lhs = trajectory.interpolate(track, 0.7 * x - 1.3 * y, t)
    rhs = 0.7 * trajectory.interpolate(track, x, t) - 1.3 * trajectory.interpolate(track, y, t)
    np.testing.assert_allclose(lhs, rhs, rtol=0, atol=1e-12)
    np.testing.assert_allclose(w, trajectory.weights(track, t + 3 * PERIOD), rtol=0, atol=1e-12)


def test_one_and_two_cyclic_keys():
    for method in METHODS:
        one = Track((3.0,), method, "cyclic", period=10.0)
        np.testing.assert_array_equal(
            trajectory.interpolate(one, KEYS[:1], np.array([0.0, 5.0])), KEYS[[0, 0]]
        )
    two = cyclic("tcb", params=False, times=(0.0, 4.0), period=10.0)
    values = trajectory.interpolate(two, KEYS[:2], np.array([0.0, 4.0, 10.0, 14.0]))
    np.testing.assert_allclose(values, KEYS[[0, 1, 0, 1]], rtol=0, atol=1e-15)


def test_a_cyclic_track_needs_a_period_longer_than_its_keys():
    with pytest.raises(ValueError, match="need a period"):
        Track((0.0, 1.0), "tcb", "cyclic")
    with pytest.raises(ValueError, match="more than the keys' span"):
        Track((0.0, 24.0), "tcb", "cyclic", period=24.0)
    with pytest.raises(ValueError, match="cyclic ends only"):
        Track((0.0, 1.0), "tcb", "natural", period=24.0)
    # the period is part of the track: different cycles are different tracks
    assert cyclic("tcb") != cyclic("tcb", period=PERIOD + 1)


def test_conformity_words_and_fixes_come_from_one_walk_over_the_differences() -> None:
    """A period mismatch has its reason and its fix; every reason has a fix."""
    from inbetween_cli.constraints.words import conformity_fixes, differences, track_differences

    a, b = cyclic("tcb", period=PERIOD), cyclic("tcb", period=PERIOD + 6)
    assert [d.what for d in differences(a, b)] == ["period"]
    assert track_differences("tail", a, "body", b) == [
        f"tail loops every {PERIOD:g} frames, body every {PERIOD + 6:g}"
    ]
    assert conformity_fixes("tail", a, "body", b, lambda t: 0.0) == [
        f"use period: {PERIOD + 6:g} for both (tail loops every {PERIOD:g} frames)"
    ]
    c = cyclic("tcb", params=False)
    diffs = differences(a, c)
    assert diffs and len(track_differences("a", a, "c", c)) == len(
        conformity_fixes("a", a, "c", c, lambda t: 0.0)
    )
