"""Animated patches: a constraint true in the keys is true on every frame (§7.5)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from inbetween_cli.geom import trajectory
from inbetween_cli.geom.basis import CurveBasis
from inbetween_cli.geom.trajectory import Track
from inbetween_cli.surface.patch import PatchBasis, animate

PATCH = PatchBasis(CurveBasis("bspline", 3, 6), CurveBasis("bezier", 3, 7))
TIMES = (0.0, 10.0, 24.0, 31.0)


def test_point_rows_and_iso_lines_agree_with_evaluation() -> None:
    rng = np.random.RandomState(1234)
    cvs = rng.normal(size=(6, 7, 3))
    u, v = np.array([0.0, 0.7, 2.5, 3.0]), np.array([0.0, 0.3, 1.0, 2.0])
    grid = PATCH.evaluate(cvs, u, v)
    rows = PATCH.point_rows(np.repeat(u, 4), np.tile(v, 4))
    np.testing.assert_allclose(rows @ cvs.reshape(42, 3), grid.reshape(16, 3), atol=1e-13)
    iso = PATCH.iso_u(0.7) @ cvs.reshape(42, 3)  # the iso-line's CVs, a v-basis curve
    np.testing.assert_allclose(PATCH.v.at(v) @ iso, grid[1], atol=1e-13)


@settings(max_examples=40, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    u0=st.floats(0.0, 3.0),
    v0=st.floats(0.0, 2.0),
    tension=st.lists(st.floats(-0.9, 0.9), min_size=4, max_size=4),
    method=st.sampled_from(["linear", "catmull-rom", "tcb", "natural"]),
)
def test_constraints_true_in_the_keys_are_true_on_every_frame(
    seed: int, u0: float, v0: float, tension: list[float], method: str
) -> None:
    """Random patch keys; a curve lying on each key's iso-line u0, a point at (u0, v0)."""
    rng = np.random.RandomState(seed)
    keys = rng.normal(scale=10.0, size=(4, 6, 7, 3))
    iso = PATCH.iso_u(u0)
    curve_keys = np.stack([iso @ k.reshape(42, 3) for k in keys])  # (K, 7, 3): on the surface
    point_row = PATCH.point_rows(np.array([u0]), np.array([v0]))
    dot_keys = np.stack([point_row @ k.reshape(42, 3) for k in keys])  # (K, 1, 3)
    track = Track(TIMES, method, tension=tuple(tension) if method == "tcb" else ())
    t = np.linspace(-2.0, 33.0, 71)
    grids = animate(track, keys, t)
    curves = trajectory.interpolate(track, curve_keys.reshape(4, -1), t).reshape(-1, 7, 3)
    dots = trajectory.interpolate(track, dot_keys.reshape(4, -1), t).reshape(-1, 1, 3)
    for f in range(t.shape[0]):
        flat = grids[f].reshape(42, 3)
        assert np.abs(iso @ flat - curves[f]).max() <= 1e-11
        assert np.abs(point_row @ flat - dots[f]).max() <= 1e-11


def test_non_conformal_tracks_break_it() -> None:
    """The curve on a different tension from the patch's leaves the surface between keys."""
    rng = np.random.RandomState(1234)
    keys = rng.normal(scale=10.0, size=(4, 6, 7, 3))
    iso = PATCH.iso_u(1.3)
    curve_keys = np.stack([iso @ k.reshape(42, 3) for k in keys])
    t = np.linspace(0.0, 31.0, 32)
    grids = animate(Track(TIMES, "tcb"), keys, t)
    curves = trajectory.interpolate(Track(TIMES, "tcb", tension=(0, 0.5, 0, 0)), curve_keys.reshape(4, -1), t)
    gap = max(np.abs(iso @ grids[f].reshape(42, 3) - curves[f].reshape(7, 3)).max() for f in range(32))
    assert gap > 0.1
