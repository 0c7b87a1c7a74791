"""Correspondence of a curve's keys (geom/correspond.py): exact, aligned, deterministic."""

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from inbetween_cli.geom import bspline
from inbetween_cli.geom.basis import CurveBasis
from inbetween_cli.geom.correspond import _log_ratios, correspond

SAMPLE_FACE = Path(__file__).resolve().parent.parent.parent / "samples" / "drawn" / "face.svg"

# "the drawing at every key is unchanged": distance <= 1e-9 x the drawing's size
REL = 1e-9


def _size(cvs):
    return float(np.ptp(cvs, axis=0).max()) or 1.0


def _key_knots(basis, n, degree, knots, i):
    if basis != "bspline":
        return None
    if knots is None or knots == "clamped":
        return tuple(bspline.clamped_knots(n, degree))
    if knots == "uniform":
        return tuple(bspline.uniform_knots(n, degree))
    return tuple(knots[i])


def assert_same_drawing(res, keys, basis, degree, closed, knots=None):
    """Each refined segment is an affine piece of the key as given (``joints`` say which)."""
    kind = "bezier" if basis == "polyline" else basis
    new = CurveBasis(kind, degree, res.count, closed, res.knots)
    t = np.linspace(0.0, 1.0, 17)
    for i, (key, change) in enumerate(zip(keys, res.changes, strict=True)):
        old = CurveBasis(
            kind, degree, key.shape[0], closed, _key_knots(basis, key.shape[0], degree, knots, i)
        )
        assert change.segments_before == old.segments
        assert change.segments_after == new.segments
        # the result is the key's matrix applied to the key (einsum: no BLAS blocking)
        np.testing.assert_array_equal(np.einsum("ij,jk->ik", change.matrix, key), res.keys[i])
        starts = list(change.joints)
        segs = old.segments
        for s in range(new.segments):
            u0 = starts[s]
            if s + 1 < new.segments:
                u1 = starts[s + 1]
            else:
                u1 = change.start if closed else (segs if not change.reversed else 0.0)
            # closed keys wrap: go the short way in the key's direction
            if closed:
                d = (u1 - u0) % segs
                if change.reversed:
                    d = d - segs if d > 0 else d
                    if d == 0:
                        d = -segs if new.segments == 1 else d
                elif d == 0:
                    d = segs if new.segments == 1 else d
                u1 = u0 + d
            want = old.at(np.mod(u0 + (u1 - u0) * t, segs) if closed else u0 + (u1 - u0) * t) @ key
            got = new.matrix(np.full(t.shape, s), t) @ res.keys[i]
            assert np.abs(got - want).max() <= REL * _size(key), (i, s)


# ------------------------------------------------------------------ shapes


def circle(n, start, ccw, radius=100.0, centre=(0.0, 0.0)):
    """A closed cubic Bézier circle of ``n`` arcs starting at angle ``start``."""
    sgn = 1.0 if ccw else -1.0
    h = 4.0 / 3.0 * np.tan(np.pi / (2 * n))
    cvs = []
    for i in range(n):
        a = start + sgn * i * 2 * np.pi / n
        b = a + sgn * 2 * np.pi / n
        p, q = np.array([np.cos(a), np.sin(a)]), np.array([np.cos(b), np.sin(b)])
        tp, tq = sgn * np.array([-np.sin(a), np.cos(a)]), sgn * np.array([-np.sin(b), np.cos(b)])
        cvs += [p, p + h * tp, q - h * tq]
    return np.array(cvs) * radius + np.array(centre)


def arcs(degrees, radius=100.0):
    """A closed cubic Bézier circle of arcs of the given angles, from angle 0 counter-clockwise."""
    cvs, a = [], 0.0
    for th in np.radians(degrees):
        b, h = a + th, 4.0 / 3.0 * np.tan(th / 4)
        p, q = np.array([np.cos(a), np.sin(a)]), np.array([np.cos(b), np.sin(b)])
        tp, tq = np.array([-np.sin(a), np.cos(a)]), np.array([-np.sin(b), np.cos(b)])
        cvs += [p, p + h * tp, q - h * tq]
        a = b
    return np.array(cvs) * radius


def kinks(cvs, degree=3, closed=True):
    """Angle in degrees between the in and out handles at every joint of a curve."""
    n = cvs.shape[0]
    j = np.arange(0 if closed else degree, n if closed else n - 1, degree)
    h_in, h_out = cvs[j] - cvs[j - 1], cvs[(j + 1) % n] - cvs[j]
    cross = np.abs(h_in[:, 0] * h_out[:, 1] - h_in[:, 1] * h_out[:, 0])
    return np.degrees(np.arctan2(cross, np.sum(h_in * h_out, axis=1)))


def max_halfway_kink(keys, smooth=None, closed=True):
    """Largest kink of the inbetweens of neighbouring keys (linear, t = 0.05 .. 0.95)."""
    worst = 0.0
    for a, b in zip(keys[:-1], keys[1:], strict=True):
        for t in np.linspace(0.05, 0.95, 19):
            k = kinks((1 - t) * a + t * b, closed=closed)
            worst = max(worst, float((k if smooth is None else k[smooth]).max()))
    return worst


def line(xs, y=0.0):
    """Open cubic Bézier along the x axis with joints at ``xs`` (CVs at thirds)."""
    cvs = [[xs[0], y]]
    for a, b in zip(xs[:-1], xs[1:], strict=True):
        cvs += [[a + (b - a) / 3, y], [a + 2 * (b - a) / 3, y], [b, y]]
    return np.array(cvs, dtype=float)


# ------------------------------------------------------------------ properties


@st.composite
def _case(draw):
    basis = draw(st.sampled_from(["bezier", "polyline", "bspline"]))
    degree = 1 if basis == "polyline" else draw(st.integers(1, 4))
    closed = draw(st.booleans())
    knots = None
    nkeys = draw(st.integers(1, 4))
    if basis == "bspline" and closed:
        base = draw(st.integers(max(degree, 2), 5))
        segs = [base * draw(st.sampled_from([1, 2])) for _ in range(nkeys)]
        counts = segs
    elif basis == "bspline":
        knots = draw(st.sampled_from([None, "clamped", "uniform"]))
        lo = 1 if knots != "uniform" else 1
        segs = [draw(st.integers(lo, 5)) for _ in range(nkeys)]
        counts = [s + degree for s in segs]
    else:
        segs = [draw(st.integers(1 if not closed or degree > 1 else 2, 5)) for _ in range(nkeys)]
        counts = [degree * s + (0 if closed else 1) for s in segs]
    seed = draw(st.integers(0, 2**31 - 1))
    scale = draw(st.sampled_from([1.0, 1000.0]))
    rng = np.random.RandomState(seed)
    keys = [rng.normal(size=(n, 2)) * scale for n in counts]
    return basis, degree, closed, knots, keys


@settings(max_examples=80, deadline=None)
@given(_case())
def test_refinement_keeps_every_drawing_and_equalises_counts(case):
    basis, degree, closed, knots, keys = case
    res = correspond(keys, basis=basis, degree=degree, closed=closed, knots=knots)
    assert len({k.shape for k in res.keys}) == 1
    assert_same_drawing(res, keys, basis, degree, closed, knots)
    again = correspond(keys, basis=basis, degree=degree, closed=closed, knots=knots)
    for a, b in zip(res.keys, again.keys, strict=True):
        np.testing.assert_array_equal(a, b)  # deterministic
    if basis == "bspline" and not closed:
        assert res.knots is not None and len(res.knots) == res.count + degree + 1
    else:
        assert res.knots is None


def test_refinement_is_a_linear_map_with_the_same_decisions():
    x = [circle(4, np.pi / 2, False), circle(3, np.pi, True, centre=(10, 0))]
    y = [np.random.RandomState(1).normal(size=k.shape) for k in x]
    res = correspond(x, basis="bezier", degree=3, closed=True)
    for k, change in enumerate(res.changes):
        combo = change.matrix @ (2.0 * x[k] - 0.5 * y[k])
        np.testing.assert_allclose(combo, 2.0 * res.keys[k] - 0.5 * (change.matrix @ y[k]), atol=1e-9)


# ------------------------------------------------------------------ closed: start and direction


def test_circle_clockwise_from_top_vs_counter_clockwise_from_left():
    # y grows downward in the scene, but the test only needs two opposite directions
    a = circle(4, np.pi / 2, ccw=False)
    b = circle(4, np.pi, ccw=True, centre=(30.0, 5.0))
    res = correspond([a, b], basis="bezier", degree=3, closed=True)
    change = res.changes[1]
    assert change.reversed
    assert change.shift == 3  # the joint at the top (angle pi/2 is 3 quarter turns ccw from pi)
    basis = CurveBasis("bezier", 3, 12, True)
    u = np.linspace(0, 4, 101)
    pa, pb = basis.at(u) @ res.keys[0], basis.at(u) @ res.keys[1]
    # corresponding points differ by the translation only: no twist, no flip
    np.testing.assert_allclose(pb - pa, np.broadcast_to([30.0, 5.0], pa.shape), atol=1e-9)
    assert res.changes[0].changed is False
    assert "reversed" in change.describe()


def test_rotated_start_with_fewer_segments_is_split_off_where_it_fits():
    a = circle(4, np.pi / 2, ccw=True)
    b = circle(3, 0.3, ccw=True)  # 3 arcs, joints far from the top
    # rule 1 alone: the start is split off at the top
    res = correspond([a, b], basis="bezier", degree=3, closed=True, match_ratios=False)
    change = res.changes[1]
    assert not change.reversed
    assert change.segments_after == 4
    basis = CurveBasis("bezier", 3, 12, True)
    start = basis.at(np.array([0.0])) @ res.keys[1]
    np.testing.assert_allclose(start[0], [0.0, 100.0], atol=0.5)  # the top, within a sample
    assert change.start not in (0.0, 1.0, 2.0)
    assert_same_drawing(res, [a, b], "bezier", 3, True)
    # rule 4 then moves it (and the other added joint) less than a third of the way to
    # the joints beside it (b's at angles 17.2 and 137.2 degrees), for smoother inbetweens
    moved = correspond([a, b], basis="bezier", degree=3, closed=True)
    assert_same_drawing(moved, [a, b], "bezier", 3, True)
    top = basis.at(np.array([0.0])) @ moved.keys[1]
    angle = np.degrees(np.arctan2(top[0, 1], top[0, 0]))
    assert 90.0 - (90.0 - 17.19) / 3 - 0.5 < angle < 90.0 + 0.5
    assert max_halfway_kink(moved.keys) < 0.6 * max_halfway_kink(res.keys)


def test_closed_alignment_chains_through_the_keys():
    keys = [circle(4, np.pi / 2, False), circle(4, np.pi, True), circle(4, 0.0, False)]
    res = correspond(keys, basis="bezier", degree=3, closed=True)
    basis = CurveBasis("bezier", 3, 12, True)
    u = np.linspace(0, 4, 41)
    ref = basis.at(u) @ res.keys[0]
    for k in res.keys[1:]:
        np.testing.assert_allclose(basis.at(u) @ k, ref, atol=1e-9)


def test_without_align_the_keys_keep_their_starts():
    a, b = circle(4, np.pi / 2, False), circle(4, np.pi, True)
    res = correspond([a, b], basis="bezier", degree=3, closed=True, align=False)
    np.testing.assert_array_equal(res.keys[1], b)


def test_ties_go_to_the_smallest_shift():
    # a square polyline against itself: every shift by a whole turn of 4 ties only at 0
    sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    res = correspond([sq, sq.copy()], basis="polyline", degree=1, closed=True)
    assert res.changes[1].shift == 0 and not res.changes[1].reversed


def test_closed_bspline_keys_refined_evenly_and_aligned():
    rng = np.random.RandomState(3)
    a = rng.normal(size=(4, 2)) * 10
    b = np.roll(a, -1, axis=0)[::-1].copy()  # same shape, other start and direction
    res = correspond([a, b[:4]], basis="bspline", degree=3, closed=True)
    np.testing.assert_allclose(res.keys[1], res.keys[0], atol=1e-9)
    assert res.changes[1].reversed
    c = np.random.RandomState(4).normal(size=(8, 2))
    res2 = correspond([a, c], basis="bspline", degree=3, closed=True)
    assert res2.count == 8 and res2.changes[0].segments_after == 8
    assert_same_drawing(res2, [a, c], "bspline", 3, True)


def test_closed_bspline_counts_without_a_small_common_multiple_are_refused():
    rng = np.random.RandomState(5)
    with pytest.raises(ValueError, match="least common multiple"):
        correspond([rng.normal(size=(5, 2)), rng.normal(size=(7, 2))], basis="bspline", degree=3, closed=True)


# ------------------------------------------------------------------ where the splits go


def test_splits_follow_arc_length_not_the_longest_segment():
    four = line([0.0, 1.0, 2.0, 3.0, 4.0])  # joints at arc-length quarters
    two = line([0.0, 3.0, 4.0])  # the longest segment is [0, 3]
    res = correspond([four, two], basis="bezier", degree=3, closed=False)
    pts = CurveBasis("bezier", 3, 13, False).at(np.arange(5.0)) @ res.keys[1]
    np.testing.assert_allclose(pts[:, 0], [0, 1, 2, 3, 4], atol=1e-2)
    np.testing.assert_allclose(res.changes[1].added, [1 / 3, 2 / 3], atol=1e-2)


def test_two_segments_against_four_at_arc_length_quarters_split_at_quarters():
    four = line([0.0, 1.0, 2.0, 3.0, 4.0])
    # two segments whose parameter runs unevenly: CVs bunched toward each start
    two = np.array([[0, 0], [0.1, 0], [0.4, 0], [2, 0], [2.1, 0], [2.4, 0], [4, 0]], dtype=float)
    res = correspond([four, two], basis="bezier", degree=3, closed=False)
    pts = CurveBasis("bezier", 3, 13, False).at(np.arange(5.0)) @ res.keys[1]
    # the key's own quarters of arc length (x = 1 and 3), not its parameter midpoints
    np.testing.assert_allclose(pts[:, 0], [0, 1, 2, 3, 4], atol=1e-2)
    mid = CurveBasis("bezier", 3, 7, False).at(np.array([0.5])) @ two
    assert abs(mid[0, 0] - 1.0) > 0.05  # the parameter midpoint is elsewhere


def test_existing_joints_pair_with_the_nearest_reference_joints():
    ref = line([0.0, 1.0, 2.0, 3.0, 4.0, 5.0])  # fractions 0.2 .. 0.8
    key = line([0.0, 3.9, 5.0])  # its one joint at 0.78: pairs with 0.8
    res = correspond([ref, key], basis="bezier", degree=3, closed=False)
    pts = CurveBasis("bezier", 3, 16, False).at(np.arange(6.0)) @ res.keys[1]
    np.testing.assert_allclose(pts[:, 0], [0, 3.9 / 4, 3.9 / 2, 3 * 3.9 / 4, 3.9, 5], atol=1e-2)


def test_nearest_key_with_most_segments_is_the_reference():
    keys = [line([0, 1, 2, 3, 4.0]), line([0, 4.0]), line([0, 4.0]), line([0, 0.5, 1, 1.5, 4.0])]
    res = correspond(keys, basis="bezier", degree=3, closed=False)
    b = CurveBasis("bezier", 3, 13, False)
    np.testing.assert_allclose((b.at(np.arange(5.0)) @ res.keys[1])[:, 0], [0, 1, 2, 3, 4], atol=1e-2)
    np.testing.assert_allclose((b.at(np.arange(5.0)) @ res.keys[2])[:, 0], [0, 0.5, 1, 1.5, 4], atol=1e-2)


# ------------------------------------------------------------------ smooth joints stay smooth


def test_smooth_joints_stay_smooth_where_the_ratios_can_match():
    # a circle of arcs 45, 135, 45, 135 degrees and an ellipse drawn as two halves: every
    # joint is smooth in both, and splitting each half at s = tan(45°/4) / (tan(45°/4) +
    # tan(135°/4)) gives the halves exactly the circle's handle ratios (an affine map keeps
    # them); arc length (rule 2 alone) splits elsewhere, and the inbetweens bend
    a = arcs([45, 135, 45, 135])
    b = arcs([180, 180]) @ np.diag([1.0, 0.4]) + [300.0, 20.0]
    old = correspond([a, b], basis="bezier", degree=3, closed=True, match_ratios=False)
    assert max_halfway_kink(old.keys) > 2.7  # measured: 2.73 degrees
    res = correspond([a, b], basis="bezier", degree=3, closed=True)
    assert_same_drawing(res, [a, b], "bezier", 3, True)
    assert max_halfway_kink(res.keys) < 1e-9
    lo, hi = np.tan(np.radians(45) / 4), np.tan(np.radians(135) / 4)
    np.testing.assert_allclose(res.changes[1].added, [lo / (lo + hi), 1 + lo / (lo + hi)], atol=1e-9)
    np.testing.assert_allclose(_log_ratios(res.keys[1], 3, True), _log_ratios(a, 3, True), atol=1e-9)
    # the same with the keys the other way round, and with a third key
    rev = correspond([b, a], basis="bezier", degree=3, closed=True)
    assert max_halfway_kink(rev.keys) < 1e-9
    three = correspond([a, b, b + [0.0, 50.0]], basis="bezier", degree=3, closed=True)
    assert max_halfway_kink(three.keys) < 1e-9


def test_open_smooth_joints_stay_smooth_where_the_ratios_can_match():
    # the same arcs, open: 45, 135, 45, 135 degrees against two halves of an ellipse
    a = arcs([45, 135, 45, 135])
    a = np.concatenate([a, a[:1]])
    b = arcs([180, 180]) @ np.diag([1.0, 0.4]) + [300.0, 20.0]
    b = np.concatenate([b, b[:1]])
    old = correspond([a, b], basis="bezier", degree=3, closed=False, match_ratios=False)
    assert max_halfway_kink(old.keys, closed=False) > 2.7  # measured: 2.73 degrees
    res = correspond([a, b], basis="bezier", degree=3, closed=False)
    assert_same_drawing(res, [a, b], "bezier", 3, False)
    assert max_halfway_kink(res.keys, closed=False) < 1e-9


def test_rule_4_handles_and_their_derivatives():
    # the model of the handles (pieces of the key as given) against the refined CVs, and
    # its derivatives against central differences
    from inbetween_cli.geom import correspond as mod

    rng = np.random.RandomState(2)
    for closed in (False, True):
        for degree in (1, 2, 3):
            segs = 3
            n = degree * segs + (0 if closed else 1)
            original = rng.normal(size=(n, 2))
            key = mod._start([original], [segs])[0]
            mod._split_key(degree, closed, key, {0: [0.3], 2: [0.4, 0.7]})
            moves = mod._Moves.of(degree, closed, key, original)
            assert moves is not None and len(moves.unknown) == 3
            h_in, h_out, d_in, d_out = moves.handles(moves.x0, degree)
            m = key.cvs.shape[0]
            at = degree * np.arange(len(key.intervals))
            first = 0 if closed else 1
            np.testing.assert_allclose(
                h_out[first:], (key.cvs[(at + 1) % m] - key.cvs[at % m])[first:], atol=1e-9
            )
            np.testing.assert_allclose(
                h_in[first:], (key.cvs[at % m] - key.cvs[(at - 1) % m])[first:], atol=1e-9
            )
            eps = 1e-6
            for c in range(3):
                dx = np.zeros(3)
                dx[c] = eps
                hi_in, hi_out, _, _ = moves.handles(moves.x0 + dx, degree)
                lo_in, lo_out, _, _ = moves.handles(moves.x0 - dx, degree)
                np.testing.assert_allclose(
                    d_in[first:, :, c], ((hi_in - lo_in) / (2 * eps))[first:], atol=1e-6
                )
                np.testing.assert_allclose(
                    d_out[first:, :, c], ((hi_out - lo_out) / (2 * eps))[first:], atol=1e-6
                )


def test_face_head_bends_much_less_between_its_keys():
    # samples/drawn/face.svg's head: 8 arcs of a circle, then 6 and 6 nodes (one of them
    # a corner), so exact smoothness is out of reach: the refined keys' own ratios differ
    from inbetween_cli.drawing.read import read_drawings

    drawn = read_drawings([SAMPLE_FACE])
    keys = [k.curves["head"].cvs for k in drawn.keys]
    old = correspond(keys, basis="bezier", degree=3, closed=True, match_ratios=False)
    new = correspond(keys, basis="bezier", degree=3, closed=True)
    assert_same_drawing(new, keys, "bezier", 3, True)
    smooth = np.all([np.isfinite(_log_ratios(k, 3, True)) for k in new.keys], axis=0)
    assert smooth.sum() == 6  # the key at t=12 has two corners
    before, after = max_halfway_kink(old.keys, smooth), max_halfway_kink(new.keys, smooth)
    assert before > 15.0  # measured: 16.0 degrees
    assert after < 5.0  # measured: 4.9 degrees


def test_straight_joints_keep_their_arc_length_places():
    # collinear keys cannot bend at a joint whatever its ratios: rule 4 leaves them
    four, two = line([0.0, 1.0, 2.0, 3.0, 4.0]), line([0.0, 3.0, 4.0], y=5.0)
    with_rule = correspond([four, two], basis="bezier", degree=3, closed=False)
    without = correspond([four, two], basis="bezier", degree=3, closed=False, match_ratios=False)
    np.testing.assert_array_equal(with_rule.keys[1], without.keys[1])


def test_corners_are_not_constrained():
    # a square drawn as 4 straight cubics against a circle of 2 halves: every joint of the
    # square is a corner, so the circle's splits stay where arc length puts them
    sq = np.array([[1, 0], [1, 1], [0, 1], [-1, 1], [-1, 0], [-1, -1], [0, -1], [1, -1]], dtype=float)
    square = (
        np.concatenate(
            [
                [p, p + (q - p) / 3, p + 2 * (q - p) / 3]
                for p, q in zip(sq[::2], np.roll(sq[::2], -1, axis=0), strict=True)
            ]
        )
        * 100
    )
    two = arcs([180, 180])
    a = correspond([square, two], basis="bezier", degree=3, closed=True)
    b = correspond([square, two], basis="bezier", degree=3, closed=True, match_ratios=False)
    np.testing.assert_array_equal(a.keys[1], b.keys[1])


# ------------------------------------------------------------------ open: reversal


def test_open_stroke_drawn_backwards_is_reversed():
    a = line([0.0, 1.0, 2.0])
    b = line([2.0, 1.5, 0.0]) + [0.0, 0.1]
    res = correspond([a, b], basis="bezier", degree=3, closed=False)
    assert res.changes[1].reversed
    np.testing.assert_allclose(res.keys[1][0], [0.0, 0.1])
    assert_same_drawing(res, [a, b], "bezier", 3, False)


def test_open_stroke_that_merely_moved_is_not_reversed():
    a = line([0.0, 1.0, 2.0])
    b = line([0.5, 1.5, 2.5]) + [0.0, 0.3]
    res = correspond([a, b], basis="bezier", degree=3, closed=False)
    assert not res.changes[1].reversed
    never = correspond([a, line([2.0, 0.0])], basis="bezier", degree=3, closed=False, reverse_ratio=0.0)
    assert not never.changes[1].reversed


# ------------------------------------------------------------------ open B-splines


def test_open_bspline_keys_share_the_union_of_knots():
    rng = np.random.RandomState(7)
    two, four = rng.normal(size=(5, 2)), rng.normal(size=(7, 2))
    res = correspond([two, four], basis="bspline", degree=3, closed=False, align=False)
    np.testing.assert_allclose(res.knots, [0, 0, 0, 0, 0.25, 0.5, 0.75, 1, 1, 1, 1])
    assert res.changes[0].segments_after == 4
    np.testing.assert_allclose(res.changes[0].added, [0.5, 1.5])
    assert_same_drawing(res, [two, four], "bspline", 3, False)


def test_open_bspline_uniform_and_explicit_knots():
    rng = np.random.RandomState(8)
    a, b = rng.normal(size=(5, 2)), rng.normal(size=(6, 2))
    res = correspond([a, b], basis="bspline", degree=2, closed=False, knots="uniform")
    assert_same_drawing(res, [a, b], "bspline", 2, False, "uniform")
    vecs = [[0, 0, 0, 0.3, 1, 1, 1, 1], [0, 0, 0, 0.5, 0.7, 2, 2, 2, 2]]
    res2 = correspond([a, b], basis="bspline", degree=2, closed=False, knots=vecs)
    assert_same_drawing(res2, [a, b], "bspline", 2, False, vecs)


def test_bad_input_is_a_value_error():
    with pytest.raises(ValueError, match="key 1: an open degree 3 curve has 3·S \\+ 1 CVs, not 5"):
        correspond([np.zeros((4, 2)), np.zeros((5, 2))], basis="bezier", degree=3, closed=False)
    with pytest.raises(ValueError, match="polyline has degree 1"):
        correspond([np.zeros((4, 2))], basis="polyline", degree=3, closed=False)
    with pytest.raises(ValueError, match="needs 8 knots"):
        correspond([np.zeros((4, 2))], basis="bspline", degree=3, closed=False, knots=[0, 1])
    with pytest.raises(ValueError, match="not finite"):
        correspond([np.full((4, 2), np.nan)], basis="bezier", degree=3, closed=False)


def test_joint_pairing_is_the_least_squares_order_preserving_choice():
    from itertools import combinations

    from inbetween_cli.geom.correspond import _pair_joints

    rng = np.random.RandomState(11)
    for _ in range(200):
        q = rng.randint(1, 8)
        m = rng.randint(0, q + 1)
        f = np.sort(rng.uniform(size=q))
        g = np.sort(rng.uniform(size=m))
        got = _pair_joints(g, f)
        best = min(combinations(range(q), m), key=lambda c: (float(np.sum((f[list(c)] - g) ** 2)), c))
        assert np.isclose(np.sum((f[got] - g) ** 2), np.sum((f[list(best)] - g) ** 2))
        assert all(b > a for a, b in zip(got, got[1:], strict=False))


@pytest.mark.parametrize("closed", [False, True])
def test_a_key_shrunk_to_a_point_is_refined_by_parameter(closed):
    keys = [circle(4, 0.0, True), np.zeros((6, 2))] if closed else [line([0, 1, 2, 3.0]), np.zeros((4, 2))]
    for order in (keys, keys[::-1]):
        res = correspond(order, basis="bezier", degree=3, closed=closed)
        assert len({k.shape for k in res.keys}) == 1
        assert_same_drawing(res, order, "bezier", 3, closed)
