"""Flattening of degree > 3 Bézier pieces (geom.bezier.flatten, used by render.build) stays within FLATNESS."""

import numpy as np
import pytest

from inbetween_cli.geom.basis import CurveBasis
from inbetween_cli.geom.bezier import MAX_FLAT_POINTS, FlattenLimitError, flatten
from inbetween_cli.render.build import FLATNESS


def _dense(pieces, m):
    """Vectorised de Casteljau of every piece at m + 1 uniform parameters."""
    s = np.linspace(0.0, 1.0, m + 1)[None, :, None]
    out = []
    for nodes in pieces:
        pts = np.repeat(nodes[:, None, :], s.shape[1], axis=1)
        while pts.shape[0] > 1:
            pts = (1.0 - s) * pts[:-1] + s * pts[1:]
        out.append(pts[0])
    return np.concatenate(out, axis=0)


def _distance_to_polyline(points, poly):
    """Euclidean distance from each point to the nearest segment of the polyline."""
    a, b = poly[:-1], poly[1:]
    ab = b - a
    best = np.full(points.shape[0], np.inf)
    for i0 in range(0, points.shape[0], 2000):
        p = points[i0 : i0 + 2000, None, :]
        den = np.maximum((ab**2).sum(axis=1), 1e-300)
        lam = np.clip(((p - a) * ab).sum(axis=2) / den, 0.0, 1.0)
        d = np.linalg.norm(p - (a + lam[..., None] * ab), axis=2)
        best[i0 : i0 + 2000] = d.min(axis=1)
    return best


def _degree5_pieces(rng, segments, scale):
    basis = CurveBasis("bezier", 5, 5 * segments + 1)
    cvs = rng.uniform(0.0, scale, size=(basis.count, 2))
    return (basis.bezier_pieces @ cvs).reshape(segments, 6, 2)


@pytest.mark.parametrize("tolerance", [FLATNESS, 1.0, 0.02])
@pytest.mark.parametrize("scale", [50.0, 400.0])
def test_flattened_degree5_bezier_within_tolerance(tolerance, scale):
    rng = np.random.default_rng(1234)
    segments = 3
    pieces = _degree5_pieces(rng, segments, scale)
    poly = flatten(pieces, tolerance)
    steps = (poly.shape[0] - 1) // segments
    assert poly.shape == (segments * steps + 1, 2)
    # vertices lie on the curve: piece i at s = j / steps, and the last CV at the end
    dense = _dense(pieces, steps)
    on_curve = np.concatenate([dense.reshape(segments, steps + 1, 2)[:, :-1].reshape(-1, 2), pieces[-1, -1:]])
    np.testing.assert_allclose(poly, on_curve, rtol=0, atol=1e-12 * scale)
    # the whole curve, sampled 16 times per chord, is within tolerance of the polyline;
    # the deviation peaks near mid-chord and is flat there (quadratic in the offset), so the sampled
    # maximum is the true one to well under 1 %, while the margin observed is ~40 %
    curve = _dense(pieces, 16 * steps)
    dist = _distance_to_polyline(curve, poly)
    assert dist.max() <= tolerance
    # and the step count is not wildly conservative: a quarter of the steps (16x the
    # chord error, since it scales as 1/N^2) exceeds the tolerance
    quarter = dense.reshape(segments, steps + 1, 2)[:, :-1][:, ::4].reshape(-1, 2)
    coarse = np.concatenate([quarter, pieces[-1, -1:]])
    assert _distance_to_polyline(curve, coarse).max() > tolerance


def test_flatten_of_a_straight_piece_is_one_segment():
    line = np.linspace([0.0, 0.0], [10.0, 5.0], 6)[None]  # collinear, evenly spaced CVs
    np.testing.assert_allclose(flatten(line, FLATNESS), [[0.0, 0.0], [10.0, 5.0]], rtol=0, atol=1e-12)


def test_huge_curve_stays_within_tolerance():
    """At 200,000 units the old cap of 1,024 steps per piece was 0.49 units off."""
    rng = np.random.default_rng(1234)
    pieces = _degree5_pieces(rng, 2, 200_000.0)
    poly = flatten(pieces, FLATNESS)
    steps = (poly.shape[0] - 1) // 2
    assert steps > 1024
    # distance of 8 samples inside each chord's interval to that chord (an upper bound
    # of the distance to the polyline)
    curve = _dense(pieces, 8 * steps).reshape(2, 8 * steps + 1, 2)[:, :-1].reshape(-1, 8, 2)
    a, b = poly[:-1][:, None], poly[1:][:, None]
    lam = np.clip(((curve - a) * (b - a)).sum(axis=2) / ((b - a) ** 2).sum(axis=2), 0.0, 1.0)
    dist = np.linalg.norm(curve - (a + lam[..., None] * (b - a)), axis=2)
    assert dist.max() <= FLATNESS


def test_flattening_that_needs_too_many_points_is_refused():
    rng = np.random.default_rng(1234)
    pieces = _degree5_pieces(rng, 3, 1e12)
    with pytest.raises(FlattenLimitError, match=f"more than {MAX_FLAT_POINTS:,}"):
        flatten(pieces, FLATNESS)
