"""Contact sheets: frames of a scene laid out in a grid, each labelled, in one PNG.

Each cell is a frame drawn by the render package's rasteriser
(:func:`~inbetween_cli.render.png.raster`) at the cell's size: the frame's geometry,
stroke widths and overlay markers are scaled (:func:`scale_frame`) rather than the
drawn picture resampled, so lines stay crisp and the overlay's markers keep their
size. Under each picture a label band holds the frame number and, on a key drawing,
a "key" badge. Labels use Pillow's bundled font (``ImageFont.load_default``), so the
output needs no font file and is byte-identical from run to run.
"""

from __future__ import annotations

import dataclasses
import io
import math
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..render.build import FrameBuilder
from ..render.frame import Frame, FramePath, Marker
from ..render.png import raster
from ..scene.model import Scene
from ..timeline import Rig
from .onion import onion_frames

Array = NDArray[np.float64]
RGB = tuple[int, int, int]

#: Default cell width in pixels, and default number of columns.
CELL_WIDTH = 240
COLUMNS = 6
#: Height of the label band under each picture, of the title band, and the font size.
LABEL_HEIGHT = 20
TITLE_HEIGHT = 24
FONT_SIZE = 13
#: Width of the lines between cells.
GAP = 1
#: Colours: the lines between cells (and empty cells), labels, the key badge and its text.
GRID: RGB = (200, 200, 200)
BAND: RGB = (246, 246, 246)
TEXT: RGB = (34, 34, 34)
KEY: RGB = (230, 120, 0)
KEY_TEXT: RGB = (255, 255, 255)
#: Frames built per call of the frame builder.
BLOCK = 64


@dataclass(frozen=True)
class Cell:
    """One picture of a sheet: the frame, its label, and whether its drawing is a key."""

    frame: Frame
    label: str
    key: bool


@dataclass(frozen=True)
class Layout:
    """Where cells go: ``rows × cols`` cells of ``cell_width × cell_height`` (picture only)."""

    count: int
    rows: int
    cols: int
    cell_width: int
    cell_height: int
    title: bool

    @property
    def width(self) -> int:
        """The sheet's width: the cells and the lines around them."""
        return GAP + self.cols * (self.cell_width + GAP)

    @property
    def height(self) -> int:
        """The sheet's height: title band, cells with their label bands, lines."""
        top = TITLE_HEIGHT if self.title else 0
        return top + GAP + self.rows * (self.cell_height + LABEL_HEIGHT + GAP)

    def origin(self, index: int) -> tuple[int, int]:
        """Top-left pixel of cell ``index`` (row-major)."""
        r, c = divmod(index, self.cols)
        top = TITLE_HEIGHT if self.title else 0
        return GAP + c * (self.cell_width + GAP), top + GAP + r * (self.cell_height + LABEL_HEIGHT + GAP)


def layout(count: int, cols: int, canvas: tuple[int, int], cell_width: int, title: bool = False) -> Layout:
    """The grid of ``count`` cells in at most ``cols`` columns, cells ``cell_width`` wide.

    A cell's picture keeps the canvas's aspect: ``cell_height = max(1, round(h · cell_width / w))``
    for ``canvas = (w, h)``. Fewer cells than ``cols`` give one row of ``count`` columns.
    """
    if count < 1 or cols < 1 or cell_width < 1:
        raise ValueError("a sheet needs at least one cell, one column and one pixel")
    cols = min(cols, count)
    w, h = canvas
    return Layout(count, math.ceil(count / cols), cols, cell_width, max(1, round(h * cell_width / w)), title)


def scale_frame(frame: Frame, width: int, height: int) -> Frame:
    """``frame`` drawn on a ``width × height`` canvas: everything on it scaled by ``width / frame.width``.

    Every tuple field of the frame is scaled item by item, so overlay layers the frame
    gains later are scaled too: a :class:`FramePath` (curves, overlay paths) in its
    points and stroke width; anything else with ``x`` and ``y`` (markers, glyphs,
    labels) in those and in its ``size`` and ``width`` where it has them. The
    rasteriser draws a :class:`Marker` at a fixed size in pixels, so the markers of
    the constraint overlay stay as readable as on a frame. Heights are rounded (see
    :func:`layout`).
    """
    s = width / frame.width
    changes: dict[str, Any] = {"width": width, "height": height}
    for field in dataclasses.fields(frame):
        value = getattr(frame, field.name)
        if isinstance(value, tuple) and value:
            changes[field.name] = tuple(_scaled(item, s) for item in value)
    return dataclasses.replace(frame, **changes)


def _scaled(item: Any, s: float) -> Any:
    """One item of a frame scaled by ``s`` (see :func:`scale_frame`)."""
    if isinstance(item, FramePath):
        style = dataclasses.replace(item.style, width=item.style.width * s)
        return dataclasses.replace(item, points=item.points * s, style=style)
    if not (hasattr(item, "__dataclass_fields__") and hasattr(item, "x") and hasattr(item, "y")):
        return item
    names = {f.name for f in dataclasses.fields(item)}
    return dataclasses.replace(
        item, **{n: getattr(item, n) * s for n in ("x", "y", "size", "width") if n in names}
    )


@lru_cache(maxsize=4)
def font(size: int = FONT_SIZE) -> Any:
    """Pillow's bundled font at ``size`` pixels (a bitmap font before Pillow 10.1)."""
    from PIL import ImageFont

    try:
        return ImageFont.load_default(size=size)
    except TypeError:  # pragma: no cover - Pillow < 10.1 has no scalable default font
        return ImageFont.load_default()


def picture(frame: Frame, width: int, height: int) -> Any:
    """``frame`` drawn at ``width × height`` as an RGB :class:`PIL.Image.Image`, over white."""
    from PIL import Image

    scaled = scale_frame(frame, width, height)
    pixels, mode = raster(scaled)
    image = Image.frombytes(mode, (width, height), pixels)
    if mode == "RGB":
        return image
    white = Image.new("RGB", (width, height), (255, 255, 255))
    white.paste(image, (0, 0), image)
    return white


def draw_label(draw: Any, x: int, y: int, width: int, label: str, key: bool) -> None:
    """The label band of a cell at ``(x, y)``: ``label`` at the left, a "key" badge at the right."""
    f = font()
    draw.rectangle((x, y, x + width - 1, y + LABEL_HEIGHT - 1), fill=BAND)
    draw.text((x + 4, y + LABEL_HEIGHT // 2), label, fill=TEXT, font=f, anchor="lm")
    if key:
        left, _, right, _ = draw.textbbox((0, 0), "key", font=f)
        w = right - left + 10
        box = (x + width - w - 3, y + 3, x + width - 4, y + LABEL_HEIGHT - 4)
        draw.rectangle(box, fill=KEY)
        draw.text(
            ((box[0] + box[2] + 1) // 2, y + LABEL_HEIGHT // 2), "key", fill=KEY_TEXT, font=f, anchor="mm"
        )


def badge_box(grid: Layout, index: int) -> tuple[int, int, int, int]:
    """The region of cell ``index``'s label band where a key badge goes (left, top, right, bottom)."""
    x, y = grid.origin(index)
    y += grid.cell_height
    return x + grid.cell_width // 2, y, x + grid.cell_width, y + LABEL_HEIGHT


def contact_sheet(cells: Iterable[Cell], grid: Layout, title: str = "") -> Any:
    """Draw ``cells`` (``grid.count`` of them, row-major) into one RGB image.

    Cells are drawn one at a time as they come, so only the sheet itself is held.
    """
    from PIL import Image, ImageDraw

    sheet = Image.new("RGB", (grid.width, grid.height), GRID)
    draw = ImageDraw.Draw(sheet)
    if grid.title:
        draw.rectangle((0, 0, grid.width - 1, TITLE_HEIGHT - 1), fill=(255, 255, 255))
        draw.text((6, TITLE_HEIGHT // 2), title, fill=TEXT, font=font(), anchor="lm")
    n = 0
    for n, cell in enumerate(cells, start=1):
        x, y = grid.origin(n - 1)
        sheet.paste(picture(cell.frame, grid.cell_width, grid.cell_height), (x, y))
        draw_label(draw, x, y + grid.cell_height, grid.cell_width, cell.label, cell.key)
    if n != grid.count:
        raise ValueError(f"the layout has {grid.count} cells, {n} were given")
    return sheet


def encode_png(image: Any) -> bytes:
    """PNG bytes of a sheet: RGB, Pillow's encoder at its smallest (``optimize``), no metadata.

    Not a palette: the anti-aliased edges give thousands of colours, and quantising
    them to 256 moved the background and labels off their colours (fast octree
    changed two thirds of the pixels of a mickey sheet, median cut some by 69 levels).
    Pillow's encoder is deterministic for one version of it and of zlib.
    """
    out = io.BytesIO()
    image.save(out, format="PNG", optimize=True)
    return out.getvalue()


def key_times(scene: Scene) -> Array:
    """Sorted key times of every curve of ``scene``, each once."""
    return np.unique(np.array([k.t for c in scene.curves.values() for k in c.keys], dtype=np.float64))


def cells(
    scene: Scene,
    rig: Rig,
    numbers: NDArray[np.int64],
    times: Array,
    onion: int = 0,
    markers: dict[int, tuple[Marker, ...]] | None = None,
    annotate: Callable[[Frame, int], Frame] | None = None,
) -> Iterator[Cell]:
    """The cells of a sheet of frames ``numbers`` (showing the drawings at ``times``).

    A cell is a key when its drawing time equals a key time of some curve
    (:func:`key_times`); with ``onion`` the ``onion`` drawings before and after are
    ghosted (:func:`~.onion.onion_frames`); ``markers`` (the constraint overlay, per
    frame number) are drawn on top, and then ``annotate(frame, i)`` (``i`` indexes
    ``numbers``) may add a review overlay of its own over the onion skin.
    """
    builder = FrameBuilder(scene, rig)
    keys = np.isin(np.asarray(times, dtype=np.float64), key_times(scene))
    for start in range(0, numbers.shape[0], BLOCK):
        block = slice(start, start + BLOCK)
        frames = onion_frames(builder, scene.timing, numbers[block], times[block], onion)
        for i, frame in enumerate(frames, start=start):
            if markers:
                frame = dataclasses.replace(frame, markers=markers.get(frame.number, ()))
            if annotate is not None:
                frame = annotate(frame, i)
            yield Cell(frame, f"frame {frame.number}", bool(keys[i]))
