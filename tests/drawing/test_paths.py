"""Path commands, absolute and relative, held to SVG 1.1 §8.3 (and the S/T reflection rules)."""

from __future__ import annotations

import numpy as np
import pytest
from drawing_helpers import bezier_points

from inbetween_cli.drawing.paths import line_cubic, quad_cubic


def P(*xy):
    return np.array(xy, dtype=float).reshape(-1, 2)


def line(a, b):
    a, b = np.array(a, float), np.array(b, float)
    return np.vstack([a, line_cubic(a, b)])


def quad(a, q, b):
    a, q, b = (np.array(v, float) for v in (a, q, b))
    return np.vstack([a, quad_cubic(a, q, b)])


def chain(*parts):
    out = [parts[0]]
    for p in parts[1:]:
        assert np.allclose(out[-1][-1], p[0])
        out.append(p[1:])
    return np.vstack(out)


CASES = {
    "L": ("M10 20 L30 40", "m10 20 l20 20", line((10, 20), (30, 40))),
    "implicit L after M": ("M10 20 30 40", "m10 20 20 20", line((10, 20), (30, 40))),
    "H": ("M10 20 H30", "m10 20 h20", line((10, 20), (30, 20))),
    "V": ("M10 20 V50", "m10 20 v30", line((10, 20), (10, 50))),
    "C": ("M1 2 C3 4 5 6 7 8", "m1 2 c2 2 4 4 6 6", P(1, 2, 3, 4, 5, 6, 7, 8)),
    "S after C reflects c2": (
        "M0 0 C1 2 3 4 5 6 S9 10 11 12",
        "m0 0 c1 2 3 4 5 6 s4 4 6 6",
        P(0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12),
    ),
    "S after L reflects nothing": (
        "M0 0 L5 6 S9 10 11 12",
        "m0 0 l5 6 s4 4 6 6",
        chain(line((0, 0), (5, 6)), P(5, 6, 5, 6, 9, 10, 11, 12)),
    ),
    "S after T reflects nothing": (
        "M0 0 Q5 0 10 10 T20 20 S30 30 40 40",
        "m0 0 q5 0 10 10 t10 10 s10 10 20 20",
        chain(
            quad((0, 0), (5, 0), (10, 10)),
            quad((10, 10), (15, 20), (20, 20)),
            P(20, 20, 20, 20, 30, 30, 40, 40),
        ),
    ),
    "Q": ("M0 0 Q10 0 10 10", "m0 0 q10 0 10 10", quad((0, 0), (10, 0), (10, 10))),
    "T after Q reflects": (
        "M0 0 Q10 0 10 10 T20 20",
        "m0 0 q10 0 10 10 t10 10",
        chain(quad((0, 0), (10, 0), (10, 10)), quad((10, 10), (10, 20), (20, 20))),
    ),
    "T after C reflects nothing": (
        "M0 0 C0 5 5 10 10 10 T20 20",
        "m0 0 c0 5 5 10 10 10 t10 10",
        chain(P(0, 0, 0, 5, 5, 10, 10, 10), quad((10, 10), (10, 10), (20, 20))),
    ),
    "T after T chains reflections": (
        "M0 0 Q5 -5 10 0 T20 0 T30 0",
        "m0 0 q5 -5 10 0 t10 0 t10 0",
        chain(
            quad((0, 0), (5, -5), (10, 0)), quad((10, 0), (15, 5), (20, 0)), quad((20, 0), (25, -5), (30, 0))
        ),
    ),
    "second subpath m is relative to the first's end": (
        "M0 0 L10 0 M20 5 L30 5",
        "m0 0 l10 0 m10 5 l10 0",
        None,
    ),
}


@pytest.mark.parametrize("name", list(CASES))
def test_command_absolute_and_relative(read, name):
    absolute, relative, expected = CASES[name]
    got = []
    for d in (absolute, relative):
        drawing = read(f'<path id="p" d="{d}" fill="none" stroke="black"/>')
        curves = drawing.keys[0].curves
        got.append([c.cvs for c in curves.values()])
    assert len(got[0]) == len(got[1])
    for a, b in zip(*got, strict=True):
        np.testing.assert_allclose(a, b, atol=1e-12)
    if expected is not None:
        np.testing.assert_allclose(got[0][0], expected, atol=1e-12)


def test_two_subpaths_are_two_curves_named_in_order(read):
    d = read('<path id="p" d="M0 0 L10 0 M20 5 L30 5 M40 0 L50 0"/>')
    assert list(d.keys[0].curves) == ["p", "p-2", "p-3"]
    np.testing.assert_allclose(d.keys[0].curves["p-2"].cvs, line((20, 5), (30, 5)))


def test_close_adds_the_closing_line_and_z_returns_to_the_start(read):
    d = read('<path id="p" d="M0 0 L10 0 L10 10 Z l5 5"/>')
    closed = d.keys[0].curves["p"]
    assert closed.closed and closed.cvs.shape == (9, 2)
    np.testing.assert_allclose(closed.cvs[7:], line_cubic(np.array([10.0, 10]), np.array([0.0, 0]))[:2])
    after = d.keys[0].curves["p-2"]  # after Z, a new subpath starts at the initial point
    assert not after.closed
    np.testing.assert_allclose(after.cvs, line((0, 0), (5, 5)))


def test_relative_z_then_m(read):
    d = read('<path id="p" d="m10 10 l10 0 l0 10 z m5 5 l1 0"/>')
    np.testing.assert_allclose(d.keys[0].curves["p-2"].cvs, line((15, 15), (16, 15)))


def test_closed_path_ending_on_its_start_gets_no_extra_segment(read):
    d = read('<path id="p" d="M0 0C5 0 10 5 10 10C5 10 0 5 0 0Z"/>')
    c = d.keys[0].curves["p"]
    assert c.closed and c.cvs.shape == (6, 2) and c.segments == 2


def test_arc_absolute_relative_and_compressed_flags(read):
    forms = ["M0 0 A5 5 0 0 1 10 0", "m0 0 a5 5 0 0 1 10 0", "M0 0A5 5 0 0110 0", "m0 0a5,5,0,0,1,10,0"]
    got = [read(f'<path id="p" d="{d}"/>').keys[0].curves["p"].cvs for d in forms]
    for g in got[1:]:
        np.testing.assert_allclose(g, got[0], atol=1e-12)
    # sweep 1 (positive angles, clockwise on screen): the half circle about (5, 0) through (5, -5)
    pts = got[0]
    np.testing.assert_allclose(pts[0], [0, 0])
    np.testing.assert_allclose(pts[-1], [10, 0])
    assert pts[:, 1].min() < -4.0  # y down: the upper half


def test_arc_with_too_small_radii_is_scaled_up(read):
    c = read('<path id="p" d="M0 0 A1 1 0 0 1 10 0"/>').keys[0].curves["p"]
    pts = bezier_points(c.cvs, False)
    r = np.hypot(pts[:, 0] - 5, pts[:, 1])
    assert np.abs(r - 5).max() < 0.01


def test_arc_with_zero_radius_is_a_line_and_equal_ends_draw_nothing(read):
    c = read('<path id="p" d="M0 0 A0 5 0 0 1 10 0 A5 5 0 0 1 10 0"/>').keys[0].curves["p"]
    np.testing.assert_allclose(c.cvs, line((0, 0), (10, 0)))


def test_bad_path_data_keeps_what_came_before_with_a_warning(read):
    d = read('<path id="p" d="M0 0 L10 0 L 5 Q"/>')
    assert d.keys[0].curves["p"].cvs.shape == (4, 2)
    assert any("bad path data" in w and 'id="p"' in w for w in d.warnings)
