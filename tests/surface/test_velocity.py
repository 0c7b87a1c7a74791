"""Exact time derivatives of the trajectories: sums, differences, reproduction."""

from __future__ import annotations

import numpy as np
import pytest

from inbetween_cli.geom import trajectory
from inbetween_cli.geom.trajectory import Track
from inbetween_cli.surface import velocity

TIMES = (0.0, 10.0, 16.0, 30.0, 41.0)
TRACKS = [
    Track(TIMES, "linear"),
    Track(TIMES, "catmull-rom"),
    Track(
        TIMES,
        "tcb",
        tension=(0.3, -0.2, 0.5, 0.1, 0.0),
        continuity=(0, 0.4, -0.5, 0.2, 0),
        bias=(0, -0.3, 0.6, 0, 0.2),
    ),
    Track(TIMES, "tcb", ends="zero-velocity"),
    Track(TIMES, "natural"),
    Track(TIMES, "natural", ends="zero-velocity"),
    Track(TIMES[:2], "natural"),
    Track(TIMES, "catmull-rom", ease_in=(0, 0.5, 1.0, 0.2, 0.7), ease_out=(0.8, 0.1, 0, 0.6, 0)),
]
IDS = ["linear", "catmull-rom", "tcb", "tcb-zero", "natural", "natural-zero", "natural-2", "eased"]


def inner_times(track: Track) -> np.ndarray:
    """Times strictly inside segments (central differences straddle no key)."""
    rng = np.random.RandomState(1234)
    t = rng.uniform(track.times[0], track.times[-1], 200)
    near = np.min(np.abs(t[:, None] - np.asarray(track.times)[None]), axis=1)
    return t[near > 1e-3]


@pytest.mark.parametrize("track", TRACKS, ids=IDS)
def test_rows_sum_to_zero(track: Track) -> None:
    """The weights sum to one at every time, so their rates sum to zero."""
    r = velocity.rate_weights(track, np.linspace(track.times[0], track.times[-1], 97))
    np.testing.assert_allclose(r.sum(axis=1), 0.0, atol=1e-14)


@pytest.mark.parametrize("track", TRACKS, ids=IDS)
def test_rates_match_central_differences(track: Track) -> None:
    t = inner_times(track)
    h = 1e-5  # error h² |W'''| / 6, well under the tolerance; rounding eps/h ≈ 1e-11
    fd = (trajectory.weights(track, t + h) - trajectory.weights(track, t - h)) / (2 * h)
    np.testing.assert_allclose(velocity.rate_weights(track, t), fd, atol=1e-8)


def test_clamped_rates_match_central_differences() -> None:
    track = Track(TIMES, "clamped", tension=(0, 0.2, 0, 0.5, 0))
    keys = np.random.RandomState(1234).normal(size=(5, 6))
    t = inner_times(track)
    h = 1e-5
    fd = (trajectory.interpolate(track, keys, t + h) - trajectory.interpolate(track, keys, t - h)) / (2 * h)
    np.testing.assert_allclose(velocity.rates(track, keys, t), fd, atol=1e-7)


@pytest.mark.parametrize("method", ["linear", "catmull-rom", "tcb"])
def test_data_linear_in_time_has_its_slope_exactly(method: str) -> None:
    """Evenly spaced keys on a line in time: Hermite with natural ends reproduces it."""
    times = (0.0, 8.0, 16.0, 24.0)
    keys = np.array([[1.0 + 0.25 * t, -2.0 * t] for t in times])
    t = np.linspace(0.0, 24.0, 61)
    got = velocity.rates(Track(times, method), keys, t)
    np.testing.assert_allclose(got, np.broadcast_to([0.25, -2.0], got.shape), rtol=0, atol=1e-13)


def test_step_and_single_key_have_zero_rates() -> None:
    assert not velocity.rate_weights(Track(TIMES, "step"), np.array([1.0, 12.0])).any()
    assert not velocity.rate_weights(Track((3.0,), "tcb"), np.array([1.0, 12.0])).any()


def test_held_times_have_zero_rates() -> None:
    r = velocity.rate_weights(Track(TIMES, "tcb"), np.array([-5.0, 50.0]))
    assert not r.any()


def test_last_key_time_is_the_end_of_the_last_segment() -> None:
    """At t_last the derivative is the last segment's incoming one (not zero)."""
    track = Track(TIMES, "linear")
    keys = np.array([[0.0], [1.0], [1.0], [2.0], [13.0]])
    got = velocity.rates(track, keys, np.array([41.0, 10.0]))
    np.testing.assert_allclose(got[:, 0], [1.0, 0.0])


@pytest.mark.parametrize("method", ["linear", "catmull-rom", "tcb", "natural"])
def test_cyclic_rates_match_central_differences(method: str) -> None:
    """Tracks with ``ends="cyclic"`` (a period), where the trajectory module offers them."""
    if "period" not in Track.__dataclass_fields__:
        pytest.skip("this trajectory module has no cyclic ends")
    track = Track(TIMES, method, ends="cyclic", period=50.0, tension=(0.2, 0, -0.3, 0, 0.1))  # type: ignore[call-arg]
    t = inner_times(track)
    h = 1e-5
    fd = (trajectory.weights(track, t + h) - trajectory.weights(track, t - h)) / (2 * h)
    np.testing.assert_allclose(velocity.rate_weights(track, t), fd, atol=1e-8)
