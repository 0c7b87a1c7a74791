"""``inbetween sheet``: grid, labels, key badges, onion skin, overlay, determinism, errors."""

from __future__ import annotations

import io
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from inbetween_cli.render.frame import Frame, FramePath, Marker, PathStyle
from inbetween_cli.review import sheet
from tests.conftest import TWO_CURVES, invoke

TINY = (
    TWO_CURVES
    + "constraints:\n  - {name: ends, kind: attach, a: {curve: arc, at: start}, b: {curve: box, at: 0}}\n"
)
KEYS = {0, 4, 8}


@pytest.fixture
def tiny(tmp_path: Path) -> Path:
    path = tmp_path / "tiny.yaml"
    path.write_text(TINY, encoding="utf-8")
    return path


def _sheet(tiny: Path, *args: str) -> tuple[bytes, np.ndarray]:
    out = tiny.parent / "sheet.png"
    out.unlink(missing_ok=True)
    result = invoke("sheet", tiny, "-o", out, "-q", *args)
    assert result.exit_code == 0, result.stderr
    data = out.read_bytes()
    return data, np.asarray(Image.open(io.BytesIO(data)).convert("RGB")).astype(int)


def _grid(count: int, cols: int, cell_width: int) -> sheet.Layout:
    return sheet.layout(count, cols, (64, 48), cell_width, title=True)


@pytest.mark.parametrize(
    ("args", "count", "rows", "cols"),
    [
        ([], 9, 2, 6),
        (["--every", "2"], 5, 1, 5),
        (["--every", "2", "--cols", "2"], 5, 3, 2),
        (["--every", "3", "--cols", "1"], 3, 3, 1),
        (["--frames", "2:5", "--cols", "3"], 4, 2, 3),
        (["--every", "100"], 1, 1, 1),
    ],
)
def test_grid_size(tiny: Path, args: list[str], count: int, rows: int, cols: int) -> None:
    _, pixels = _sheet(tiny, "--cell-width", "64", *args)
    grid = _grid(count, int(args[args.index("--cols") + 1]) if "--cols" in args else 6, 64)
    assert (grid.rows, grid.cols) == (rows, cols)
    assert pixels.shape[:2] == (grid.height, grid.width)


def test_cell_width_scales_cells_keeping_the_aspect(tiny: Path) -> None:
    _, pixels = _sheet(tiny, "--cell-width", "128", "--every", "4")
    grid = _grid(3, 6, 128)
    assert grid.cell_height == 96
    assert pixels.shape[:2] == (grid.height, grid.width)


def _near(pixels: np.ndarray, color: tuple[int, int, int], box: tuple[int, int, int, int]) -> bool:
    """Whether ``box`` of ``pixels`` holds a pixel within 12 of ``color`` in every channel."""
    x0, y0, x1, y1 = box
    region = pixels[y0:y1, x0:x1]
    return bool((np.abs(region - np.array(color)).max(axis=2) <= 12).any())


def test_labels_and_key_badges(tiny: Path) -> None:
    _, pixels = _sheet(tiny, "--cell-width", "96", "--cols", "3")
    grid = _grid(9, 3, 96)
    for i in range(9):
        x, y = grid.origin(i)
        band = pixels[
            y + grid.cell_height : y + grid.cell_height + sheet.LABEL_HEIGHT, x : x + grid.cell_width // 2
        ]
        assert (np.abs(band - np.array(sheet.TEXT)).max(axis=2) <= 40).sum() > 20, (
            f"no label text in cell {i}"
        )
        assert _near(pixels, sheet.KEY, sheet.badge_box(grid, i)) == (i in KEYS), f"cell {i}"
    # the frame's own picture holds no badge colour
    x, y = grid.origin(0)
    assert not _near(pixels, sheet.KEY, (x, y, x + grid.cell_width, y + grid.cell_height))


def test_keys_on_twos_are_the_drawings_at_key_times(tmp_path: Path) -> None:
    path = tmp_path / "twos.yaml"
    path.write_text(TINY.replace("frames: [0, 8]}", "frames: [0, 8], on: 3}"), encoding="utf-8")
    _, pixels = _sheet(path, "--cell-width", "64", "--cols", "9")
    grid = _grid(9, 9, 64)
    # drawings at 0, 0, 0, 3, 3, 3, 6, 6, 6: only the drawing at 0 is a key (4 and 8 are not drawn)
    marked = [i for i in range(9) if _near(pixels, sheet.KEY, sheet.badge_box(grid, i))]
    assert marked == [0, 1, 2]


def test_onion_changes_the_pictures_only_when_asked(tiny: Path) -> None:
    plain, a = _sheet(tiny, "--cell-width", "128", "--cols", "3")
    zero, _ = _sheet(tiny, "--cell-width", "128", "--cols", "3", "--onion", "0")
    assert zero == plain
    _, b = _sheet(tiny, "--cell-width", "128", "--cols", "3", "--onion", "2")
    grid = _grid(9, 3, 128)
    top = sheet.TITLE_HEIGHT
    assert (a[top:] != b[top:]).any()
    for i in range(9):
        x, y = grid.origin(i)
        cell = (slice(y, y + grid.cell_height), slice(x, x + grid.cell_width))
        assert (a[cell] != b[cell]).any(), f"no ghost in cell {i}"
        band = (
            slice(y + grid.cell_height, y + grid.cell_height + sheet.LABEL_HEIGHT),
            slice(x, x + grid.cell_width),
        )
        assert (a[band] == b[band]).all(), "labels do not change"
    # ghosts in the tints: something reddish before, bluish after (frame 4 of 0..8)
    x, y = grid.origin(4)
    cell = b[y : y + grid.cell_height, x : x + grid.cell_width]
    assert ((cell[..., 0] - cell[..., 2]) > 40).any() and ((cell[..., 2] - cell[..., 0]) > 40).any()


def test_overlay_draws_markers(tiny: Path) -> None:
    _, a = _sheet(tiny, "--cell-width", "128")
    _, b = _sheet(tiny, "--cell-width", "128", "--overlay")
    grid = _grid(9, 6, 128)
    x, y = grid.origin(0)
    cell = (slice(y, y + grid.cell_height), slice(x, x + grid.cell_width))
    assert (a[cell] != b[cell]).any()


def test_same_bytes_every_run(tiny: Path, tmp_path: Path) -> None:
    args = ("--cell-width", "96", "--onion", "1", "--overlay", "--every", "2")
    first, _ = _sheet(tiny, *args)
    second, _ = _sheet(tiny, *args)
    assert first == second
    out = tmp_path / "fresh.png"  # a fresh process: no state shared with this one
    cmd = [sys.executable, "-m", "inbetween_cli", "sheet", str(tiny), "-o", str(out), "-q", *args]
    subprocess.run(cmd, check=True, cwd=tmp_path)
    assert out.read_bytes() == first


def test_refuses_to_overwrite_without_force(tiny: Path) -> None:
    out = tiny.parent / "sheet.png"
    out.write_bytes(b"mine")
    result = invoke("sheet", tiny, "-o", out)
    assert result.exit_code == 2
    assert "sheet.png exists; use --force to overwrite it" in result.stderr
    assert out.read_bytes() == b"mine"
    assert invoke("sheet", tiny, "-o", out, "--force", "-q").exit_code == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert invoke("sheet", tiny, "-o", tiny, "--force").exit_code == 2  # never the scene itself
    assert tiny.read_text(encoding="utf-8") == TINY


def test_bad_scene_is_a_located_error_and_writes_nothing(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(TINY.replace("width: 64,", "widht: 64,"), encoding="utf-8")
    out = tmp_path / "sheet.png"
    result = invoke("sheet", bad, "-o", out)
    assert result.exit_code == 2
    assert result.stderr.startswith(f"{bad}:2:10: canvas.widht: unknown field 'widht'")
    assert not out.exists()
    assert [p.name for p in tmp_path.iterdir()] == ["bad.yaml"]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--every", "0"], "--every"),
        (["--cols", "0"], "--cols"),
        (["--cell-width", "2"], "--cell-width"),
        (["--onion", "-1"], "--onion"),
        (["--frames", "20:30"], "'20:30' selects no frame of the scene's range 0:8"),
        (["--frames", "x"], "--frames"),
        (["--limit", "pixels=1000"], "pixels in the sheet"),
    ],
)
def test_bad_options_exit_2(tiny: Path, args: list[str], message: str) -> None:
    out = tiny.parent / "sheet.png"
    result = invoke("sheet", tiny, "-o", out, *args)
    assert result.exit_code == 2
    assert message in result.stderr
    assert not out.exists()


def test_missing_scene_and_unwritable_output_exit_2(tiny: Path, tmp_path: Path) -> None:
    result = invoke("sheet", tmp_path / "nope.yaml", "-o", tmp_path / "a.png")
    assert result.exit_code == 2 and "nope.yaml" in result.stderr
    result = invoke("sheet", tiny, "-o", tmp_path / "no" / "such" / "a.png")
    assert result.exit_code == 2
    assert "cannot write" in result.stderr


def test_layout_arithmetic() -> None:
    grid = sheet.layout(7, 3, (640, 480), 200)
    assert (grid.rows, grid.cols, grid.cell_height) == (3, 3, 150)
    assert grid.width == 1 + 3 * 201 and grid.height == 1 + 3 * (150 + sheet.LABEL_HEIGHT + 1)
    assert grid.origin(4) == (1 + 201, 1 + 150 + sheet.LABEL_HEIGHT + 1)
    with pytest.raises(ValueError):
        sheet.layout(0, 3, (640, 480), 200)


@dataclass(frozen=True)
class _Glyph:
    x: float
    y: float
    size: float
    width: float
    shape: str = "tick"


@dataclass(frozen=True)
class _FrameWithGlyphs(Frame):
    glyphs: tuple[_Glyph, ...] = ()


def test_scale_frame_scales_everything_drawn() -> None:
    pts = np.array([[10.0, 20.0], [30.0, 40.0]])
    path = FramePath("p", "line", pts, False, PathStyle((0, 0, 0, 255), 4.0, None))
    frame = _FrameWithGlyphs(
        3, 200, 100, None, (path,), (Marker(50.0, 60.0, True),), glyphs=(_Glyph(8.0, 6.0, 10.0, 2.0),)
    )
    small = sheet.scale_frame(frame, 100, 50)
    assert (small.number, small.width, small.height) == (3, 100, 50)
    np.testing.assert_array_equal(small.paths[0].points, pts / 2)
    assert small.paths[0].style.width == 2.0
    assert (small.markers[0].x, small.markers[0].y) == (25.0, 30.0)
    assert isinstance(small, _FrameWithGlyphs)
    assert small.glyphs == (_Glyph(4.0, 3.0, 5.0, 1.0),)


def test_cells_take_an_annotation_over_the_onion_skin(tiny: Path) -> None:
    from inbetween_cli.scene.load import read_scene
    from inbetween_cli.timeline import compile_scene, drawing_times, frame_numbers

    scene = read_scene(tiny).scene
    numbers = frame_numbers(scene.timing)
    times = drawing_times(scene.timing, numbers)
    seen: list[tuple[int, int]] = []

    def annotate(frame: Frame, i: int) -> Frame:
        seen.append((frame.number, i))
        assert frame.paths[0].id.startswith("onion-")  # the ghosts are already there
        return frame

    out = list(sheet.cells(scene, compile_scene(scene), numbers, times, onion=1, annotate=annotate))
    assert len(out) == 9 and seen == [(n, n) for n in range(9)]
    assert [c.key for c in out] == [n in KEYS for n in range(9)]


def test_repair_draws_the_repaired_frames(tmp_path: Path) -> None:
    """``--repair``: the cells between keys are drawn from the repaired CVs, the keys as drawn."""
    pendulum = Path(__file__).resolve().parent.parent.parent / "samples" / "pendulum.yaml"
    scene = tmp_path / "pendulum.yaml"
    scene.write_text(pendulum.read_text(encoding="utf-8"), encoding="utf-8")
    args = ("--frames", "0:8", "--every", "4", "--cell-width", "96", "--cols", "3")
    _, plain = _sheet(scene, *args)
    _, fixed = _sheet(scene, *args, "--repair")
    grid = sheet.layout(3, 3, (480, 320), 96, title=True)
    for i, moved in enumerate([False, True, True]):  # frames 0 (a key), 4 and 8
        x, y = grid.origin(i)
        cell = (slice(y, y + grid.cell_height), slice(x, x + grid.cell_width))
        assert (plain[cell] != fixed[cell]).any() == moved, f"cell {i}"
