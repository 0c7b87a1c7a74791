"""Degenerate geometry and extreme numbers: a located error or a documented behaviour.

The behaviours tested here are the ones the README lists under "Robustness":

* coincident CVs (a curve collapsed to a point, a doubled CV) render like any other;
* a zero tangent in a tangent or angle constraint: the angle counts as π, ``a' = σ b'``
  fails unless both are zero, and the keys criterion says plainly which tangent is
  zero at which key (and when a σ inferred there is the cause);
* a self-intersecting closed curve: ``area`` is the net signed area by Green's theorem
  (lobes of opposite orientation subtract), ``inside``/``outside`` use the even–odd
  rule (a pentagram's centre is outside), while drawing fills by SVG's nonzero rule;
* ``natural`` keys so close in time that the spline is ill-conditioned: a located
  error at the key's ``t``; the same keys with a local method render fine;
* numbers beyond ±1e9, frame ranges beyond the limit, canvases beyond the PNG pixel
  limit: located errors or limit messages, before any work;
* coordinates up to the bound render to PNG in bounded time, clipped (nothing on the
  canvas changes), and no frame ever holds NaN or infinity.
"""

from __future__ import annotations

import dataclasses
import json
import math
import re
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from click.testing import Result
from PIL import Image

from inbetween_cli.errors import RenderError
from inbetween_cli.geom import shapes
from inbetween_cli.render import clip, png
from inbetween_cli.render.build import FrameBuilder
from inbetween_cli.render.frame import Frame, FramePath, PathStyle
from inbetween_cli.scene.load import read_scene
from inbetween_cli.timeline import Rig, compile_scene
from tests.conftest import invoke


def scene_text(curves: str, constraints: str = "[]", frames: str = "[0, 4]", size: str = "200, 200") -> str:
    width, height = size.split(", ")
    return (
        f"inbetween: 1\ncanvas: {{width: {width}, height: {height}}}\ntiming: {{frames: {frames}}}\n"
        f"curves:\n{curves}constraints: {constraints}\n"
    )


def write(tmp_path: Path, text: str, name: str = "scene.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def report(path: Path) -> dict[str, Any]:
    result = invoke("validate", path, "--json")
    assert result.exit_code in (0, 1), result.stderr
    return json.loads(result.stdout)["files"][0]["report"]


def part(rep: dict[str, Any], name: str) -> dict[str, Any]:
    (c,) = [c for c in rep["constraints"] if c["name"] == name]
    return c["parts"][0]


def render_ok(path: Path, out: Path, *more: str) -> Result:
    result = invoke("render", path, "-o", out, "--jobs", "1", "-q", *more)
    assert result.exit_code in (0, 1), result.stderr
    return result


# --- coincident CVs ---------------------------------------------------------------------------

COINCIDENT = """\
  dot:
    closed: true
    style: {stroke: "#000000", width: 2, fill: "#ff0000"}
    keys:
      - {t: 0, cvs: [[50, 50], [50, 50], [50, 50], [50, 50], [50, 50], [50, 50]]}
      - {t: 4, cvs: [[60, 50], [60, 50], [60, 50], [60, 50], [60, 50], [60, 50]]}
  kinked:
    basis: bspline
    style: {stroke: "#000000", width: 3}
    keys:
      - {t: 0, cvs: [[10, 150], [60, 100], [60, 100], [60, 100], [110, 150]]}
      - {t: 4, cvs: [[10, 160], [60, 110], [60, 110], [60, 110], [110, 160]]}
  line:
    basis: polyline
    style: {stroke: "#000000", width: 1}
    keys:
      - {t: 0, cvs: [[150, 20], [150, 20], [190, 60]]}
"""


def test_coincident_cvs_render_like_any_other(tmp_path: Path) -> None:
    path = write(tmp_path, scene_text(COINCIDENT, "[{name: dot-area, kind: area, curve: dot}]"))
    out = tmp_path / "out"
    render_ok(path, out)
    for svg in sorted(out.glob("frame_*.svg")):
        text = svg.read_text(encoding="utf-8")
        assert not re.search(r"nan|inf", text, re.IGNORECASE)
        assert 'id="dot"' in text and 'id="kinked"' in text
    for frame in sorted(out.glob("frame_*.png")):
        with Image.open(frame) as image:
            image.load()
    # a curve collapsed to a point encloses nothing, at every frame: area 0 holds as 0
    dot = part(report(path), "dot-area")
    assert dot["max_residual"] <= dot["tolerance"]  # rounding, relative to the zero-area floor
    assert dot["verdict"] == "observed"  # area is never a linear map; measured to hold


# --- zero tangents ---------------------------------------------------------------------------

ZERO = """\
  arm:
    keys:
      - {t: 0, cvs: [[10, 50], [40, 20], [70, 20], [100, 50]]}
      - {t: 4, cvs: [[10, 60], [40, 30], [70, 30], [100, 60]]}
  hand:
    keys:
      - {t: 0, cvs: [[100, 50], [100, 50], [150, 80], [190, 50]]}
      - {t: 4, cvs: [[100, 60], [130, 90], [150, 90], [190, 60]]}
  dot:
    keys:
      - {t: 0, cvs: [[50, 50], [50, 50], [50, 50], [50, 50]]}
      - {t: 4, cvs: [[60, 50], [60, 50], [60, 50], [60, 50]]}
"""
ZERO_CONSTRAINTS = """
  - {name: tangent-inferred, kind: tangent, a: {curve: hand, at: start}, b: {curve: arm, at: end}}
  - {name: tangent-given, kind: tangent, a: {curve: hand, at: start}, b: {curve: arm, at: end}, scale: 1}
  - {name: angle, kind: angle, a: {curve: hand, at: start}, b: {curve: arm, at: end}, degrees: 30}
  - {name: both-zero, kind: tangent, a: {curve: dot, at: 0.5}, b: {curve: dot, at: 0.2}}
  - {name: both-zero-angle, kind: angle, a: {curve: dot, at: 0.5}, b: {curve: dot, at: 0.2}, degrees: 0}
"""


def test_zero_tangent_in_tangent_and_angle_constraints(tmp_path: Path) -> None:
    rep = report(write(tmp_path, scene_text(ZERO, ZERO_CONSTRAINTS)))

    # hand'(0) is zero at t=0 (its first two CVs coincide): σ inferred there is 0,
    # which the key at t=4 (hand' no longer zero) fails
    inferred = part(rep, "tangent-inferred")
    assert inferred["verdict"] == "broken-at-keys"
    assert inferred["criteria"]["keys"]["reason"] == (
        "fails at the key t=4: off by 1 relative, more than the tolerance 1e-06 relative; σ = 0 was inferred "
        "at the first key, where the tangent of hand at start is zero at t=0 (coincident CVs?); give scale: or move those CVs apart"
    )

    # with σ given, the key at t=0 fails: a zero tangent cannot equal σ·(non-zero)
    given = part(rep, "tangent-given")
    assert given["verdict"] == "broken-at-keys"
    assert given["worst_key"] == {"t": 0.0, "residual": 1.0}
    assert given["criteria"]["keys"]["reason"].endswith(
        "; the tangent of hand at start is zero at t=0 (coincident CVs?), so it has no direction"
    )

    # an angle with a zero tangent is undefined and counts as 180°
    angle = part(rep, "angle")
    assert angle["verdict"] == "broken-at-keys"
    assert angle["worst_key"] == {"t": 0.0, "residual": pytest.approx(180.0)}
    assert angle["criteria"]["keys"]["reason"] == (
        "fails at the key t=0: off by 180 degrees, more than the tolerance 6e-05 degrees; the tangent of hand "
        "at start is zero at t=0 (coincident CVs?), so no angle is defined there (it counts as 180°)"
    )

    # both sides zero everywhere: 0 = σ·0 holds; the angle between them is undefined (π)
    assert part(rep, "both-zero")["verdict"] == "guaranteed"
    both = part(rep, "both-zero-angle")
    assert both["verdict"] == "broken-at-keys"
    assert "the tangents of dot at 0.5 and dot at 0.2 are zero at t=0" in both["criteria"]["keys"]["reason"]


# --- self-intersecting closed curves ------------------------------------------------------------

# A(0,0) → B(200,200) → C(200,0) → D(0,100), closed, crosses itself at (66.7, 66.7):
# the lobe X B C has area 13333.3, the lobe D A X 3333.3, of opposite orientation.
EIGHT = [[0, 0], [200, 200], [200, 0], [0, 100]]
STAR = [[100, 10], [152.9, 172.8], [14.4, 72.2], [185.6, 72.2], [47.1, 172.8]]  # a pentagram


def _polyline(name: str, cvs: list[list[float]], closed: bool = True) -> str:
    return (
        f"  {name}:\n    basis: polyline\n    closed: {str(closed).lower()}\n"
        f'    style: {{stroke: "#000000", width: 1, fill: "#ff0000"}}\n'
        f"    keys:\n      - {{t: 0, cvs: {cvs}}}\n      - {{t: 4, cvs: {cvs}}}\n"
    )


def _square(name: str, x: float, y: float, r: float = 3) -> str:
    return _polyline(name, [[x - r, y - r], [x + r, y - r], [x + r, y + r], [x - r, y + r]])


def test_figure_eight_area_is_the_net_signed_area() -> None:
    rig_scene = read_scene_text(scene_text(_polyline("eight", EIGHT)))
    rig = compile_scene(rig_scene)
    curve = rig.curves["eight"]
    signed = float(shapes.signed_area(curve.basis, curve.keys[:1])[0])
    assert signed == pytest.approx(-(40000 / 3 - 10000 / 3))  # lobes subtract: 10000


@pytest.mark.parametrize(
    ("value", "verdict"),
    [(10000, "observed"), (40000 / 3 + 10000 / 3, "broken-at-keys")],
    ids=["net-area-holds", "total-area-does-not"],
)
def test_area_constraint_on_a_figure_eight(tmp_path: Path, value: float, verdict: str) -> None:
    text = scene_text(
        _polyline("eight", EIGHT), f"[{{name: eight-area, kind: area, curve: eight, value: {value}}}]"
    )
    assert part(report(write(tmp_path, text)), "eight-area")["verdict"] == verdict


def test_inside_and_outside_use_the_even_odd_rule(tmp_path: Path) -> None:
    curves = (
        _polyline("star", STAR)
        + _square("tip", 100, 40)  # in a point of the star: covered once
        + _square("centre", 100, 105)  # in the pentagon at the centre: covered twice
        + _polyline("eight", EIGHT)
        + _square("big-lobe", 170, 80)
        + _square("small-lobe", 15, 60)
    )
    constraints = """
  - {name: tip-in-star, kind: inside, curve: tip, of: star}
  - {name: centre-in-star, kind: inside, curve: centre, of: star}
  - {name: centre-out-of-star, kind: outside, curve: centre, of: star}
  - {name: big-lobe-in-eight, kind: inside, curve: big-lobe, of: eight}
  - {name: small-lobe-in-eight, kind: inside, curve: small-lobe, of: eight}
"""
    rep = report(write(tmp_path, scene_text(curves, constraints)))
    assert part(rep, "tip-in-star")["verdict"] == "observed"
    assert part(rep, "centre-in-star")["verdict"] == "broken-at-keys"  # even-odd: the centre is outside
    assert part(rep, "centre-out-of-star")["verdict"] == "observed"
    assert part(rep, "big-lobe-in-eight")["verdict"] == "observed"  # either lobe is inside,
    assert part(rep, "small-lobe-in-eight")["verdict"] == "observed"  # whatever its orientation


def test_drawing_fills_self_intersections_by_the_nonzero_rule(tmp_path: Path) -> None:
    out = tmp_path / "out"
    render_ok(write(tmp_path, scene_text(_polyline("star", STAR), frames="[0, 0]")), out)
    svg = (out / "frame_0000.svg").read_text(encoding="utf-8")
    assert "fill-rule" not in svg  # SVG's default: nonzero
    with Image.open(out / "frame_0000.png") as image:
        assert image.convert("RGB").getpixel((100, 105)) == (255, 0, 0)  # the centre is filled
        assert image.convert("RGB").getpixel((100, 40)) == (255, 0, 0)


def read_scene_text(text: str) -> Any:
    import tempfile

    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "scene.yaml"
        path.write_text(text, encoding="utf-8")
        return read_scene(path).scene


# --- keys close in time --------------------------------------------------------------------

CLOSE = """\
  arc:
    interpolation: {{method: {method}}}
    keys:
      - {{t: 0, cvs: [[4, 40], [10, 10], [30, 10], [36, 40]]}}
      - {{t: 10, cvs: [[4, 40], [10, 10], [30, 10], [36, 40]]}}
      - {{t: {t}, cvs: [[5, 40], [10, 10], [30, 10], [36, 40]]}}
      - {{t: 20, cvs: [[8, 40], [18, 10], [38, 10], [44, 40]]}}
"""


def test_natural_keys_too_close_in_time_are_a_located_error(tmp_path: Path) -> None:
    path = write(tmp_path, scene_text(CLOSE.format(method="natural", t="10.000000001"), frames="[0, 20]"))
    result = invoke("validate", path)
    assert result.exit_code == 2
    assert result.stderr.splitlines() == [
        f"{path}:10:13: curves.arc.keys[2].t: t=10.000000001 is only 1e-09 frames from the key at t=10, "
        "1e+10 times shorter than the interval next to it: natural interpolation through keys this close is "
        "ill-conditioned (a key moved by one unit moves an inbetween by about 5e+09 units); move the keys "
        "apart or use another method, e.g. tcb"
    ]
    assert not (tmp_path / "out").exists()
    assert invoke("render", path, "-o", tmp_path / "out").exit_code == 2
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("method", ["tcb", "linear", "catmull-rom", "clamped", "step"])
def test_keys_close_in_time_render_with_local_methods(tmp_path: Path, method: str) -> None:
    path = write(tmp_path, scene_text(CLOSE.format(method=method, t="10.000000001"), frames="[0, 20]"))
    out = tmp_path / "out"
    render_ok(path, out)
    for svg in out.glob("frame_*.svg"):
        assert not re.search(r"nan|inf", svg.read_text(encoding="utf-8"), re.IGNORECASE)


def test_natural_keys_close_but_not_too_close_render(tmp_path: Path) -> None:
    path = write(tmp_path, scene_text(CLOSE.format(method="natural", t="10.001"), frames="[0, 20]"))
    render_ok(path, tmp_path / "out")


# --- extreme numbers -----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("old", "new", "field", "message"),
    [
        (
            "[4, 40]",
            "[4000000000, 40]",
            "curves.arc.keys[0].cvs[0][0]",
            "expected a number at most 1000000000",
        ),
        ("[4, 40]", "[-1e300, 40]", "curves.arc.keys[0].cvs[0][0]", "expected a number at least -1000000000"),
        ("{t: 20,", "{t: 1e12,", "curves.arc.keys[3].t", "expected a number at most 1000000000"),
        ("frames: [0, 20]", "frames: [0, 1e400]", "timing.frames[1]", "expected a whole number, got inf"),
        ("frames: [0, 20]", "frames: [-5000000000, 20]", "timing.frames[0]", "at least -1000000000"),
        ("width: 200", "width: 10000000000", "canvas.width", "expected a number at most 1000000000"),
    ],
)
def test_numbers_beyond_the_bound_are_located_errors(
    tmp_path: Path, old: str, new: str, field: str, message: str
) -> None:
    text = scene_text(CLOSE.format(method="tcb", t="12"), frames="[0, 20]")
    assert old in text
    result = invoke("validate", write(tmp_path, text.replace(old, new, 1)))
    assert result.exit_code == 2
    (line,) = result.stderr.splitlines()
    assert re.match(rf".*scene\.yaml:\d+:\d+: {re.escape(field)}: .*{re.escape(message)}", line), line


def test_frame_range_beyond_the_limit_is_refused_before_any_work(tmp_path: Path) -> None:
    path = write(tmp_path, scene_text(CLOSE.format(method="tcb", t="12"), frames="[-1000000000, 1000000000]"))
    start = time.monotonic()
    for command in (["validate", path], ["render", path, "-o", tmp_path / "out"]):
        result = invoke(*command)
        assert result.exit_code == 2
        assert (
            "2,000,000,001 frames exceed the limit of 100,000 (raise it with --limit frames=N)"
            in result.stderr
        )
    assert time.monotonic() - start < 5
    assert not (tmp_path / "out").exists()


def test_canvas_beyond_the_png_pixel_limit(tmp_path: Path) -> None:
    path = write(tmp_path, scene_text(COINCIDENT, size="20000, 20000", frames="[0, 0]"))
    result = invoke("render", path, "-o", tmp_path / "out")
    assert result.exit_code == 2
    assert result.stderr.splitlines() == [
        "error: 400,000,000 pixels in a PNG frame (20,000 × 20,000) exceed the limit of 100,000,000 "
        "(raise it with --limit pixels=N)"
    ]
    assert not (tmp_path / "out").exists()
    render_ok(path, tmp_path / "svg", "--format", "svg")  # SVG has no pixels


FAR = """\
  far:
    style: {stroke: "#000000", width: 3, fill: "#3366cc"}
    closed: true
    keys:
      - {t: 0, cvs: [[10, 10], [1000000000, 20], [30, -1000000000], [40, 40], [50, 30], [-1000000000, 1000000000]]}
      - {t: 4, cvs: [[20, 10], [-1000000000, 20], [30, 1000000000], [40, 40], [50, 30], [1000000000, 1000000000]]}
  long:
    basis: polyline
    style: {stroke: "#000000", width: 2}
    keys:
      - {t: 0, cvs: [[-1000000000, 100], [1000000000, 100]]}
"""


def test_coordinates_at_the_bound_render_in_bounded_time(tmp_path: Path) -> None:
    path = write(tmp_path, scene_text(FAR))
    out = tmp_path / "out"
    start = time.monotonic()
    render_ok(path, out)
    assert time.monotonic() - start < 10
    with Image.open(out / "frame_0000.png") as image:
        rgb = image.convert("RGB")
        # the line from x = -1e9 to 1e9 at y = 100 crosses the whole canvas
        assert all(rgb.getpixel((x, 100))[0] < 128 for x in range(0, 200, 10))
        assert rgb.getpixel((100, 190)) == (255, 255, 255)


def _circle(cx: float, cy: float, r: float) -> np.ndarray:
    k = 0.5522847498 * r
    pts = [(cx + r, cy)]
    for i in range(4):
        a0, a1 = i * math.pi / 2, (i + 1) * math.pi / 2
        p0 = np.array([cx + r * math.cos(a0), cy + r * math.sin(a0)])
        p3 = np.array([cx + r * math.cos(a1), cy + r * math.sin(a1)])
        pts += [
            tuple(p0 + k * np.array([-math.sin(a0), math.cos(a0)])),
            tuple(p3 - k * np.array([-math.sin(a1), math.cos(a1)])),
            tuple(p3),
        ]
    pts[-1] = pts[0]
    return np.array(pts)


def _aggdraw_direct(path: FramePath, width: int, height: int) -> np.ndarray:
    """The path drawn by the aggdraw backend straight, without the clipping of ``png.raster``."""
    from inbetween_cli.render.raster import aggdraw_backend

    canvas = aggdraw_backend.Canvas(width, height, "RGB", (255, 255, 255, 255))
    native = canvas.path(path.points, path.kind, path.moves, path.closed)
    canvas.draw(native, path.style.fill, path.style.stroke, path.style.width)
    return np.frombuffer(canvas.pixels(), np.uint8).astype(int)


def test_clipping_far_geometry_changes_nothing_on_the_canvas() -> None:
    """Huge circles through the canvas, drawn clipped and (AGG copes up to ~8e6 px) directly."""
    rng = np.random.default_rng(1989)
    width, height = 64, 48
    for _ in range(40):
        r = rng.uniform(200, 5000)
        angle = rng.uniform(0, 2 * math.pi)
        d = r + rng.uniform(-40, 40)
        pts = _circle(32 + d * math.cos(angle), 24 + d * math.sin(angle), r)
        assert not clip.within(pts, clip.safe_box(width, height))
        path = FramePath(
            "c", "cubic", pts, True, PathStyle((0, 0, 0, 255), float(rng.uniform(0.5, 5)), (200, 30, 30, 255))
        )
        pixels, _ = png.raster(Frame(0, width, height, (255, 255, 255, 255), (path,)), backend="aggdraw")
        drawn = np.frombuffer(pixels, np.uint8).astype(int)
        diff = np.abs(drawn - _aggdraw_direct(path, width, height))
        assert int((diff > 24).sum()) <= 3, "clipping changed the canvas"


def _winding(polygon: list[tuple[float, float]], x: float, y: float) -> int:
    turns = 0.0
    for (x0, y0), (x1, y1) in zip(polygon, polygon[1:] + polygon[:1], strict=True):
        turns += math.atan2(
            (x0 - x) * (y1 - y) - (y0 - y) * (x1 - x), (x0 - x) * (x1 - x) + (y0 - y) * (y1 - y)
        )
    return round(turns / (2 * math.pi))


@pytest.mark.parametrize(("cx", "cy", "winding"), [(100, 105, 2), (100, 40, 1), (100, 195, 0)])
def test_clip_fill_keeps_the_winding_of_a_self_intersecting_outline(
    cx: float, cy: float, winding: int
) -> None:
    """A pentagram a million times the canvas, placed so the canvas sits at (cx, cy) of the star."""
    width, height = 64, 48
    box = clip.safe_box(width, height)
    star = (np.array(STAR, dtype=float) - (cx, cy)) * 1e6 + (width / 2, height / 2)
    filled = clip.fill_outline(clip.edges(star, "line", True), box)
    if winding == 0:
        assert filled is None or _winding([filled[0], *(p for (p,) in filled[1])], 32, 24) == 0
        return
    assert filled is not None
    start, commands, closed = filled
    polygon = [p for (p,) in commands]
    assert closed and all(box[0] <= x <= box[2] and box[1] <= y <= box[3] for x, y in polygon)
    assert abs(_winding(polygon, 32, 24)) == winding


def test_non_finite_points_are_never_written(tmp_path: Path) -> None:
    scene = read_scene_text(scene_text(ZERO))
    rig = compile_scene(scene)
    keys = rig.curves["arm"].keys.copy()
    keys[1, 2, 0] = np.inf
    broken = Rig({**rig.curves, "arm": dataclasses.replace(rig.curves["arm"], keys=keys)})
    builder = FrameBuilder(scene, broken)
    with pytest.raises(
        RenderError, match=r"curve 'arm' has a point that is not a finite number at frame 0 \(t=0\)"
    ):
        list(builder.frames(np.array([0, 1, 2]), np.array([0.0, 1.0, 2.0])))
