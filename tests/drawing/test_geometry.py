"""Transforms, units and viewBox, basic shapes, and arcs within 0.01 px of the exact ellipse."""

from __future__ import annotations

import math

import numpy as np
import pytest
from drawing_helpers import bezier_points

from inbetween_cli.drawing import ARC_TOLERANCE
from inbetween_cli.drawing.paths import unit_arc_error


def M(a, b, c, d, e, f):
    """SVG matrix(a b c d e f) as 3×3: x' = a x + c y + e, y' = b x + d y + f."""
    return np.array([[a, c, e], [b, d, f], [0, 0, 1]], dtype=float)


def T(tx, ty=0.0):
    return M(1, 0, 0, 1, tx, ty)


def S(sx, sy=None):
    return M(sx, 0, 0, sx if sy is None else sy, 0, 0)


def R(deg, cx=0.0, cy=0.0):
    a = math.radians(deg)
    return T(cx, cy) @ M(math.cos(a), math.sin(a), -math.sin(a), math.cos(a), 0, 0) @ T(-cx, -cy)


def KX(deg):
    return M(1, 0, math.tan(math.radians(deg)), 1, 0, 0)


def KY(deg):
    return M(1, math.tan(math.radians(deg)), 0, 1, 0, 0)


def mapped(m, pts):
    pts = np.asarray(pts, float)
    return pts @ m[:2, :2].T + m[:2, 2]


SEG = np.array([[3.0, 4.0], [13.0, 4.0], [23.0, 9.0], [33.0, -6.0]])
D = "M3 4 C13 4 23 9 33 -6"

TRANSFORMS = {
    "translate(5,7)": T(5, 7),
    "translate(5)": T(5),
    "scale(2,3)": S(2, 3),
    "scale(2)": S(2),
    "rotate(90)": R(90),
    "rotate(30 10 20)": R(30, 10, 20),
    "rotate(-45,5,5)": R(-45, 5, 5),
    "skewX(45)": KX(45),
    "skewY(30)": KY(30),
    "matrix(1 2 3 4 5 6)": M(1, 2, 3, 4, 5, 6),
    "matrix(1,2,3,4,5,6)": M(1, 2, 3, 4, 5, 6),
    "translate(10 0) scale(2)": T(10) @ S(2),
    "scale(2) translate(10 0)": S(2) @ T(10),
    "rotate(90) skewX(30) translate(1,2)": R(90) @ KX(30) @ T(1, 2),
}


@pytest.mark.parametrize("text", list(TRANSFORMS))
def test_each_transform(read, text):
    d = read(f'<path id="p" transform="{text}" d="{D}"/>')
    np.testing.assert_allclose(d.keys[0].curves["p"].cvs, mapped(TRANSFORMS[text], SEG), atol=1e-9)


def test_nested_group_transforms_compose_outer_first(read):
    body = f"""<g transform="translate(100,50)"><g transform="rotate(30)">
      <g transform="scale(2,0.5)"><path id="p" transform="skewX(20)" d="{D}"/></g></g></g>"""
    expected = T(100, 50) @ R(30) @ S(2, 0.5) @ KX(20)
    np.testing.assert_allclose(read(body).keys[0].curves["p"].cvs, mapped(expected, SEG), atol=1e-9)


def test_bad_transform_is_ignored_with_a_warning(read):
    d = read(f'<path id="p" transform="spin(3)" d="{D}"/>')
    np.testing.assert_allclose(d.keys[0].curves["p"].cvs, SEG)
    assert any("spin(3)" in w for w in d.warnings)


@pytest.mark.parametrize(
    ("width", "px"),
    [
        ("100", 100.0),
        ("100px", 100.0),
        ("1in", 96.0),
        ("2.54cm", 96.0),
        ("25.4mm", 96.0),
        ("72pt", 96.0),
        ("6pc", 96.0),
    ],
)
def test_units_of_the_canvas(read, width, px):
    d = read('<path id="p" d="M0 0 L10 10"/>', root=f'width="{width}" height="{width}" viewBox="0 0 10 10"')
    assert d.width == pytest.approx(px) and d.height == pytest.approx(px)
    np.testing.assert_allclose(d.keys[0].curves["p"].cvs[-1], [px, px])


def test_viewbox_offset_and_scale(read):
    d = read('<path id="p" d="M10 20 L110 70"/>', root='width="200mm" height="100mm" viewBox="10 20 100 50"')
    k = 200 * 96 / 25.4 / 100
    assert d.width == pytest.approx(200 * 96 / 25.4)
    np.testing.assert_allclose(d.keys[0].curves["p"].cvs[[0, -1]], [[0, 0], [100 * k, 50 * k]])


def test_viewbox_alone_gives_the_canvas(read):
    d = read('<path id="p" d="M0 0 L1 1"/>', root='viewBox="0 0 320 240"')
    assert (d.width, d.height) == (320, 240)


def test_viewbox_aspect_meet_centres(read):
    d = read('<path id="p" d="M0 0 L100 100"/>', root='width="200" height="100" viewBox="0 0 100 100"')
    np.testing.assert_allclose(d.keys[0].curves["p"].cvs[[0, -1]], [[50, 0], [150, 100]])


def test_stroke_width_scales_with_the_transform(read):
    d = read(
        '<g transform="scale(2,8)"><path id="p" stroke="black" stroke-width="3" d="M0 0 L1 1"/></g>',
        root='width="100" height="100" viewBox="0 0 50 50"',
    )
    assert d.keys[0].curves["p"].style.width == pytest.approx(3 * 4 * 2)


def test_lengths_with_units_in_shapes(read):
    d = read('<line id="l" x1="1in" y1="0" x2="2in" y2="10mm"/>')
    np.testing.assert_allclose(d.keys[0].curves["l"].cvs[[0, -1]], [[96, 0], [192, 96 / 25.4 * 10]])


# ------------------------------------------------------------------ shapes


def test_rect(read):
    c = read('<rect id="r" x="1" y="2" width="10" height="5"/>').keys[0].curves["r"]
    assert c.closed and c.segments == 4
    np.testing.assert_allclose(c.cvs[::3], [[1, 2], [11, 2], [11, 7], [1, 7]])
    np.testing.assert_allclose(c.cvs[1], [1 + 10 / 3, 2])


def test_rounded_rect(read):
    c = read('<rect id="r" x="0" y="0" width="40" height="20" rx="5"/>').keys[0].curves["r"]  # ry = rx
    pts = bezier_points(c.cvs, True, 400)
    assert pts[:, 0].min() == pytest.approx(0, abs=1e-9) and pts[:, 0].max() == pytest.approx(40, abs=1e-9)
    # a corner: points near (0, 0) lie on the circle about (5, 5) of radius 5
    corner = pts[(pts[:, 0] < 5) & (pts[:, 1] < 5)]
    assert len(corner) > 10
    assert np.abs(np.hypot(corner[:, 0] - 5, corner[:, 1] - 5) - 5).max() < ARC_TOLERANCE
    assert c.segments == 8
    np.testing.assert_allclose(c.cvs[0], [5, 0])


def test_rounded_rect_radii_clamped_and_no_zero_sides(read):
    c = read('<rect id="r" width="10" height="10" rx="50" ry="50"/>').keys[0].curves["r"]
    pts = bezier_points(c.cvs, True, 200)
    assert np.abs(np.hypot(pts[:, 0] - 5, pts[:, 1] - 5) - 5).max() < ARC_TOLERANCE
    assert c.segments == 4  # four arcs, no zero-length side


@pytest.mark.parametrize(
    ("element", "cx", "cy", "rx", "ry"),
    [
        ('<circle id="s" cx="50" cy="40" r="30"/>', 50, 40, 30, 30),
        ('<ellipse id="s" cx="50" cy="40" rx="30" ry="10"/>', 50, 40, 30, 10),
        ('<ellipse id="s" cx="5" cy="4" rx="3"/>', 5, 4, 3, 3),
    ],
)
def test_circle_and_ellipse(read, element, cx, cy, rx, ry):
    c = read(element).keys[0].curves["s"]
    assert c.closed and c.segments % 4 == 0
    np.testing.assert_allclose(c.cvs[0], [cx + rx, cy])
    pts = bezier_points(c.cvs, True, 200)
    # distance to the ellipse, measured along the normal direction approximately
    u = np.hypot((pts[:, 0] - cx) / rx, (pts[:, 1] - cy) / ry)
    assert np.abs(u - 1).max() * max(rx, ry) < ARC_TOLERANCE


def test_line_polyline_polygon(read):
    d = (
        read(
            '<line id="l" x1="0" y1="0" x2="9" y2="3"/>'
            '<polyline id="pl" points="0,0 10,0 10 10"/>'
            '<polygon id="pg" points="0 0,10 0,10 10 5-5"/>'
        )
        .keys[0]
        .curves
    )
    assert not d["l"].closed and d["l"].cvs.shape == (4, 2)
    np.testing.assert_allclose(d["l"].cvs[1], [3, 1])
    assert not d["pl"].closed and d["pl"].cvs.shape == (7, 2)
    assert d["pg"].closed and d["pg"].cvs.shape == (12, 2)
    np.testing.assert_allclose(d["pg"].cvs[9], [5, -5])


def test_degenerate_shapes_draw_nothing_with_a_warning(read):
    d = read('<rect id="z" width="0" height="5"/><circle id="c" r="5"/>')
    assert list(d.keys[0].curves) == ["c"]
    assert any('id="z"' in w and "draws nothing" in w for w in d.warnings)


# ------------------------------------------------------------------ arcs


def test_unit_arc_error_formula_bounds_the_quarter_circle():
    t = np.linspace(0, 1, 20001)[:, None]
    k = 4 / 3 * math.tan(math.pi / 8)
    p0, p1, p2, p3 = np.array([[1, 0], [1, k], [k, 1], [0, 1]], float)
    b = (1 - t) ** 3 * p0 + 3 * (1 - t) ** 2 * t * p1 + 3 * (1 - t) * t**2 * p2 + t**3 * p3
    radial = np.hypot(b[:, 0], b[:, 1]) - 1
    assert radial.min() > -1e-12
    assert radial.max() <= unit_arc_error(math.pi / 2) < radial.max() * (1 + 1e-3)


def _arc_case(cx, cy, rx, ry, phi, theta1, dtheta):
    """Endpoint form (F.6.4) of an arc given by its centre form."""
    c, s = math.cos(math.radians(phi)), math.sin(math.radians(phi))

    def point(th):
        x, y = rx * math.cos(th), ry * math.sin(th)
        return cx + c * x - s * y, cy + s * x + c * y

    (x0, y0), (x1, y1) = point(theta1), point(theta1 + dtheta)
    large = 1 if abs(dtheta) > math.pi else 0
    sweep = 1 if dtheta > 0 else 0
    d = f"M{x0!r} {y0!r} A{rx!r} {ry!r} {phi!r} {large} {sweep} {x1!r} {y1!r}"
    return d, point


ARCS = [
    (50, 50, 40, 40, 0, 0.0, math.pi / 2),
    (50, 50, 40, 20, 30, 0.3, 2.5),
    (10, 20, 300, 100, -70, 1.0, -4.0),  # large arc, negative sweep
    (0, 0, 5, 50, 45, -2.0, 5.9),
]
FRAMES = [
    ("", np.eye(3)),
    ("scale(20)", S(20)),
    ("skewX(40) rotate(20)", KX(40) @ R(20)),
    ("matrix(3 1 -2 0.5 7 9)", M(3, 1, -2, 0.5, 7, 9)),
    ("skewY(-60) scale(4,0.3)", KY(-60) @ S(4, 0.3)),
]


@pytest.mark.parametrize("arc", ARCS)
@pytest.mark.parametrize(("text", "matrix"), FRAMES)
def test_arcs_within_tolerance_of_the_exact_ellipse_after_transform(read, arc, text, matrix):
    d, point = _arc_case(*arc)
    c = (
        read(f'<path id="a" transform="{text}" d="{d}"/>', root='width="100" height="100"')
        .keys[0]
        .curves["a"]
    )
    pts = bezier_points(c.cvs, False, 100)
    theta1, dtheta = arc[5], arc[6]
    # each cubic point against the exact ellipse near the angle it maps back to
    inv = np.linalg.inv(matrix)
    local = mapped(inv, pts)
    cx, cy, rx, ry, phi = arc[:5]
    cos, sin = math.cos(math.radians(phi)), math.sin(math.radians(phi))
    x = (cos * (local[:, 0] - cx) + sin * (local[:, 1] - cy)) / rx
    y = (-sin * (local[:, 0] - cx) + cos * (local[:, 1] - cy)) / ry
    guess = np.arctan2(y, x)
    window = np.linspace(-0.02, 0.02, 801)
    worst = 0.0
    for q, g in zip(pts, guess, strict=True):
        th = g + window
        exact = mapped(matrix, np.array([point(t) for t in th]))
        worst = max(worst, float(np.hypot(*(exact - q).T).min()))
    assert worst <= ARC_TOLERANCE
    # the ends are exact and the arc covers the whole sweep
    np.testing.assert_allclose(c.cvs[0], mapped(matrix, [point(theta1)]).ravel(), atol=1e-9)
    np.testing.assert_allclose(c.cvs[-1], mapped(matrix, [point(theta1 + dtheta)]).ravel(), atol=1e-9)
    unwrapped = np.unwrap(guess)
    assert unwrapped[-1] - unwrapped[0] == pytest.approx(dtheta, abs=1e-6)


def test_arc_pieces_grow_with_the_transform_scale(read):
    small = read('<path id="a" d="M0 0 A10 10 0 0 1 20 0"/>').keys[0].curves["a"]
    big = read('<path id="a" transform="scale(100)" d="M0 0 A10 10 0 0 1 20 0"/>').keys[0].curves["a"]
    assert big.segments > small.segments >= 2
