"""Curves with gaps: a B-spline knot of multiplicity above the degree starts a new subpath.

At an interior knot of multiplicity ``m > p`` an open B-spline is discontinuous; the
drawn path (SVG and PNG) must move there, never stroke across. The SVG path data is
parsed back into subpaths of cubics and lines and compared with the curve's own
evaluation (:meth:`CurveBasis.matrix`).
"""

from __future__ import annotations

import json
import re

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from inbetween_cli.geom.basis import CurveBasis
from inbetween_cli.render import png
from inbetween_cli.render.build import FLATNESS, FrameBuilder
from inbetween_cli.render.frame import Frame, FramePath, PathStyle
from inbetween_cli.render.svg import path_data, to_svg, to_svg_reference
from inbetween_cli.scene.load import read_scene
from inbetween_cli.timeline import compile_scene
from tests.conftest import invoke

#: Numbers are written with 3 decimals: a Bézier point of rounded CVs is within
#: 5e-4 per coordinate of the exact one (its weights sum to one), under 1e-3 apart.
ROUNDING = 1e-3
HYP = settings(max_examples=150, deadline=None, derandomize=True, database=None)

#: The example of issue 8, item 3: two cubic pieces, nothing shared.
EXAMPLE_KNOTS = [0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2]
EXAMPLE_CVS = [[10, 10], [40, 10], [40, 40], [10, 40], [140, 110], [170, 110], [170, 140], [140, 140]]

_TOKEN = re.compile(r"[MCLZ]|-?\d+(?:\.\d+)?")


def parse_path(d: str) -> tuple[list[tuple[np.ndarray, list[np.ndarray]]], bool]:
    """Our own path data (absolute ``M``, ``C``, ``L``, ``Z``) → subpaths and whether it closes.

    Each subpath is its start point and its segments, each segment the array of its
    points from the current point: 4 for ``C``, 2 for ``L``.
    """
    tokens = _TOKEN.findall(d)
    assert "".join(tokens) == d.replace(" ", ""), f"unexpected text in {d!r}"
    subpaths: list[tuple[np.ndarray, list[np.ndarray]]] = []
    closed, i, current = False, 0, None

    def numbers(count: int) -> np.ndarray:
        nonlocal i
        values = np.array([float(t) for t in tokens[i : i + count]])
        assert values.shape == (count,), d
        i += count
        return values.reshape(-1, 2)

    while i < len(tokens):
        command = tokens[i]
        i += 1
        assert not closed, "Z is the last command"
        if command == "M":
            current = numbers(2)[0]
            subpaths.append((current, []))
        elif command == "C":
            assert current is not None
            pts = numbers(6)
            subpaths[-1][1].append(np.vstack([current, pts]))
            current = pts[-1]
        elif command == "L":
            assert current is not None
            pts = numbers(2)
            subpaths[-1][1].append(np.vstack([current, pts]))
            current = pts[-1]
        else:
            assert command == "Z"
            closed = True
    return subpaths, closed


def _bezier(points: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Points of the Bézier ``points`` (any degree) at ``s`` (de Casteljau)."""
    out = np.repeat(points[None], s.shape[0], axis=0)
    for _ in range(points.shape[0] - 1):
        out = out[:, :-1] * (1 - s)[:, None, None] + out[:, 1:] * s[:, None, None]
    return out[:, 0]


def _scene_json(degree: int, knots: list[float], cvs: list[list[float]], **style: object) -> str:
    curve = {
        "basis": "bspline",
        "degree": degree,
        "knots": knots,
        "style": style or {"stroke": "black", "width": 1},
        "keys": [{"t": 0, "cvs": cvs}],
    }
    return json.dumps(
        {
            "inbetween": 1,
            "canvas": {"width": 200, "height": 150},
            "timing": {"fps": 24, "frames": [0, 1]},
            "curves": {"c": curve},
        }
    )


def _frame(text: str) -> tuple[Frame, CurveBasis]:
    """Frame 0 of a JSON scene (validated as a scene file is), and its curve's basis."""
    scene = read_scene("scene.json", text).scene
    rig = compile_scene(scene)
    frame = next(FrameBuilder(scene, rig).frames(np.array([0]), np.array([0.0])))
    return frame, rig.curves["c"].basis


@st.composite
def knot_vectors(draw: st.DrawFn) -> tuple[int, list[float]]:
    """A degree and a knot vector scene validation accepts, multiplicities up to ``p + 2``."""
    p = draw(st.integers(1, 5))
    values = draw(st.lists(st.integers(0, 40), min_size=2, max_size=6, unique=True))
    values.sort()
    knots: list[float] = []
    for j, v in enumerate(values):
        ends = j in (0, len(values) - 1)
        if ends:
            m = draw(st.sampled_from([p + 1, p + 1, p + 2, 1, p]))
        else:  # a gap (p + 1) half the time
            m = draw(st.one_of(st.just(p + 1), st.integers(1, p + 2)))
        knots += [v / 4] * m
    n = len(knots) - p - 1
    assume(n >= p + 1 and knots[n] > knots[p])
    return p, knots


def _check_against_evaluation(basis: CurveBasis, cvs: np.ndarray, d: str) -> None:
    """Every drawn subpath is one run of segments, every drawn point on the curve."""
    subpaths, closed = parse_path(d)
    assert not closed
    runs = basis.runs
    assert len(subpaths) == len(runs), (d, basis.gaps)
    s = np.linspace(0.0, 1.0, 9)
    for (start, drawn), (first, stop) in zip(subpaths, runs, strict=True):
        # the subpath starts where its first segment starts: never a stroke from the last gap
        begin = basis.matrix(np.array([first]), np.array([0.0])) @ cvs
        assert np.linalg.norm(start - begin[0]) <= ROUNDING
        count = stop - first
        if basis.degree <= 3:  # exact: one drawn segment per segment of the curve
            assert len(drawn) == count
            for j, seg in enumerate(drawn):
                assert seg.shape[0] == (4 if basis.degree > 1 else 2)
                curve = basis.matrix(np.full(s.shape, first + j), s) @ cvs
                np.testing.assert_array_less(np.linalg.norm(_bezier(seg, s) - curve, axis=1), ROUNDING)
        else:  # flattened: N lines per segment, vertices on the curve, chords within FLATNESS
            assert all(seg.shape[0] == 2 for seg in drawn)
            steps, rest = divmod(len(drawn), count)
            assert rest == 0 and steps >= 1
            i = np.arange(len(drawn) + 1)
            seg, local = (
                first + np.minimum(i // steps, count - 1),
                i / steps - np.minimum(i // steps, count - 1),
            )
            vertices = np.vstack([drawn[0][0]] + [line[1] for line in drawn])
            np.testing.assert_array_less(
                np.linalg.norm(vertices - basis.matrix(seg, local) @ cvs, axis=1), ROUNDING
            )
            mids = np.array([line.mean(axis=0) for line in drawn])
            seg, local = seg[:-1], local[:-1] + 0.5 / steps
            np.testing.assert_array_less(
                np.linalg.norm(mids - basis.matrix(seg, local) @ cvs, axis=1), FLATNESS + ROUNDING
            )


@HYP
@given(spline=knot_vectors(), data=st.data())
def test_drawn_path_follows_the_evaluated_curve(spline: tuple[int, list[float]], data: st.DataObject) -> None:
    p, knots = spline
    n = len(knots) - p - 1
    seed = data.draw(st.integers(0, 2**32 - 1))
    cvs = np.round(np.random.default_rng(seed).uniform(-100, 100, size=(n, 2)), 3)
    frame, basis = _frame(_scene_json(p, knots, cvs.tolist()))
    # the gaps are where the knot multiplicity exceeds the degree
    values, mult = np.unique(knots, return_counts=True)
    inner = (values > knots[p]) & (values < knots[n])
    assert len(basis.gaps) == int(np.count_nonzero(mult[inner] > p))
    (path,) = frame.paths
    d = path_data(path)
    assert to_svg(frame) == to_svg_reference(frame)  # the fast writer agrees with svgwrite
    assert f'd="{d}"' in to_svg(frame)
    _check_against_evaluation(basis, cvs, d)


def test_the_example_of_the_issue_moves_between_its_pieces(tmp_path) -> None:
    scene = tmp_path / "gap.json"
    scene.write_text(_scene_json(3, EXAMPLE_KNOTS, EXAMPLE_CVS), encoding="utf-8")
    result = invoke("render", scene, "-o", tmp_path / "out", "--format", "svg", "--frames", "0", "-q")
    assert result.exit_code == 0, result.output
    svg = (tmp_path / "out" / "frame_0000.svg").read_text(encoding="utf-8")
    assert 'd="M10 10C40 10 40 40 10 40M140 110C170 110 170 140 140 140"' in svg


def test_basis_records_the_gap_of_the_example() -> None:
    basis = CurveBasis("bspline", 3, 8, knots=tuple(float(k) for k in EXAMPLE_KNOTS))
    assert basis.gaps == (1,)
    assert basis.runs == ((0, 1), (1, 2))
    assert basis.path_moves(3) == (4,)
    rows = basis.cubic_pieces
    assert rows is not None
    np.testing.assert_allclose(rows @ np.array(EXAMPLE_CVS, dtype=float), EXAMPLE_CVS, atol=1e-12)


@pytest.mark.parametrize(
    ("degree", "knots", "gaps"),
    [
        (3, (0, 0, 0, 0, 1, 1, 1, 2, 2, 2, 2), ()),  # multiplicity 3 = degree: continuous
        (3, (0, 0, 0, 0, 1, 1, 1, 1, 1, 2, 2, 2, 2), (1,)),  # degree + 2: one CV without effect
        (1, (0, 0, 1, 1, 2, 3, 3, 4, 4), (1, 3)),
        (2, (0, 0, 0, 1, 2, 2, 2, 3, 3, 3), (2,)),
        (4, (0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 2, 2, 2, 2, 2), (1,)),
    ],
)
def test_gaps_from_knot_multiplicity(degree: int, knots: tuple[float, ...], gaps: tuple[int, ...]) -> None:
    basis = CurveBasis("bspline", degree, len(knots) - degree - 1, knots=knots)
    assert basis.gaps == gaps


def test_connected_curves_have_no_moves() -> None:
    for basis in (
        CurveBasis("bezier", 3, 10),
        CurveBasis("polyline", 1, 5, closed=True),
        CurveBasis("bspline", 3, 7, closed=True),
        CurveBasis("bspline", 5, 9),
    ):
        assert basis.gaps == () and basis.path_moves(3) == ()
        assert len(basis.runs) == 1


def test_degree_one_gap_keeps_both_ends() -> None:
    """A polyline-like B-spline with a doubled knot: P1 and P2 both drawn, no line between."""
    cvs = [[10, 10], [50, 10], [100, 100], [150, 100]]
    frame, _ = _frame(_scene_json(1, [0, 0, 1, 1, 2, 2], cvs))
    assert path_data(frame.paths[0]) == "M10 10L50 10M100 100L150 100"


# PNG: the same geometry as the SVG --------------------------------------------------

#: Left piece near x 10-60, right piece near x 140-190: nothing belongs in 70 <= x < 130.
WIDE_CVS = [[10, 20], [60, 20], [60, 130], [10, 130], [190, 20], [140, 20], [140, 130], [190, 130]]
GAP_COLUMNS = slice(70, 130)


def _pixels(frame: Frame) -> np.ndarray:
    data, mode = png.raster(frame)
    return np.frombuffer(data, dtype=np.uint8).reshape(frame.height, frame.width, len(mode))


def _split_frame(frame: Frame) -> Frame:
    """The same frame with each subpath of its one path drawn as its own path."""
    (path,) = frame.paths
    bounds = (0, *path.moves, path.points.shape[0])
    parts = tuple(
        FramePath(f"{path.id}{k}", path.kind, path.points[a:b], False, path.style)
        for k, (a, b) in enumerate(zip(bounds[:-1], bounds[1:], strict=True))
    )
    return Frame(frame.number, frame.width, frame.height, frame.background, parts)


@pytest.mark.parametrize("degree", [1, 3, 5])
def test_png_draws_nothing_in_the_gap(degree: int) -> None:
    if degree == 1:
        knots, cvs = [0, 0, 1, 2, 3, 3, 4, 5, 6, 6], WIDE_CVS  # doubled knot 3: P3 | P4
    else:
        knots = [0] * (degree + 1) + [1] * (degree + 1) + [2] * (degree + 1)
        cvs = WIDE_CVS[:4] + [WIDE_CVS[3]] * (degree - 3) + WIDE_CVS[4:] + [WIDE_CVS[7]] * (degree - 3)
    frame, basis = _frame(_scene_json(degree, knots, cvs, stroke="black", width=12))
    assert basis.gaps and frame.paths[0].moves
    pixels = _pixels(frame)
    assert (pixels[:, GAP_COLUMNS] == 255).all(), "a stroke crosses the gap"
    assert (pixels[:, : GAP_COLUMNS.start] < 128).any() and (pixels[:, GAP_COLUMNS.stop :] < 128).any()
    np.testing.assert_array_equal(pixels, _pixels(_split_frame(frame)))


def test_png_fills_each_piece_by_itself() -> None:
    """Fill of an open curve with a gap: each subpath closed by its chord, nonzero over all."""
    knots = [0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2]
    frame, _ = _frame(_scene_json(3, knots, WIDE_CVS, fill="#0000ff", stroke="none"))
    pixels = _pixels(frame)
    assert (pixels[:, GAP_COLUMNS] == 255).all(), "the fill bridges the gap"
    assert tuple(pixels[75, 35]) == (0, 0, 255)  # inside the left piece's C
    assert tuple(pixels[75, 165]) == (0, 0, 255)  # inside the right piece's mirrored C
    np.testing.assert_array_equal(pixels, _pixels(_split_frame(frame)))


def test_png_fill_of_overlapping_pieces_is_nonzero() -> None:
    """Two pieces drawn as the same square: nonzero keeps the overlap filled (even-odd would not)."""
    square = [[40, 40], [160, 40], [160, 110], [40, 110]]
    cvs = square + square[:1] + square + square[:1]
    knots = [0, 0, 1, 2, 3, 4, 4, 5, 6, 7, 8, 8]
    frame, basis = _frame(_scene_json(1, knots, cvs, fill="#0000ff", stroke="none"))
    assert basis.gaps == (4,)
    assert path_data(frame.paths[0]) == "M40 40L160 40L160 110L40 110L40 40M40 40L160 40L160 110L40 110L40 40"
    assert tuple(_pixels(frame)[75, 100]) == (0, 0, 255)


def test_png_clipped_path_keeps_the_gap() -> None:
    """A path reaching far off the canvas is clipped subpath by subpath (render.clip)."""
    cvs = [*WIDE_CVS[:4], [1e7, 75], *WIDE_CVS[4:7]]  # the right piece starts 10 million px away
    frame, _ = _frame(_scene_json(3, EXAMPLE_KNOTS, cvs, stroke="black", width=12, fill="#0000ff"))
    pixels = _pixels(frame)
    assert (pixels[:, GAP_COLUMNS] == 255).all()
    assert tuple(pixels[75, 35]) == (0, 0, 255)
    assert (pixels[:, GAP_COLUMNS.stop :] < 255).any()  # the right piece is drawn


def test_svg_path_with_moves_in_both_writers() -> None:
    style = PathStyle((0, 0, 0, 255), 1.0, (255, 0, 0, 128))
    pts = np.array([[0, 0], [1, 1], [2, 1], [3, 0], [10, 10], [11, 11], [12, 11], [13, 10.5]], dtype=float)
    path = FramePath("g", "cubic", pts, False, style, moves=(4,))
    assert path_data(path) == "M0 0C1 1 2 1 3 0M10 10C11 11 12 11 13 10.5"
    line = FramePath("l", "line", pts, False, style, moves=(2, 5))
    assert path_data(line) == "M0 0L1 1M2 1L3 0L10 10M11 11L12 11L13 10.5"
    frame = Frame(0, 20, 20, (255, 255, 255, 255), (path, line))
    assert to_svg(frame) == to_svg_reference(frame)
