"""The PNG encoder: decoded by Pillow, the file holds the raster's pixels exactly.

One small golden file pins the bytes (frame 5 of golden/scene.yaml, 120×90). Its
bytes depend on the deflate library's version (zlib-ng); when a change to the output
is intended, regenerate it and look at it::

    INBETWEEN_UPDATE_GOLDEN=1 .venv/bin/python -m pytest tests/render/test_png.py
"""

from __future__ import annotations

import io
import os
import struct
import zlib
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from inbetween_cli.render import png
from inbetween_cli.render.build import FrameBuilder
from inbetween_cli.scene.load import load_scene
from inbetween_cli.timeline import compile_scene

GOLDEN = Path(__file__).parent / "golden"
EXPECTED = GOLDEN / "small.png"


def _decode(data: bytes) -> tuple[str, np.ndarray]:
    image = Image.open(io.BytesIO(data))
    image.load()
    return image.mode, np.asarray(image)


def _chunks(data: bytes) -> list[bytes]:
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    kinds, i = [], 8
    while i < len(data):
        (length,) = struct.unpack(">I", data[i : i + 4])
        kind, body = data[i + 4 : i + 8], data[i + 8 : i + 8 + length]
        (crc,) = struct.unpack(">I", data[i + 8 + length : i + 12 + length])
        assert crc == zlib.crc32(kind + body)
        kinds.append(kind)
        i += 12 + length
    return kinds


@pytest.mark.parametrize("channels, mode", [(3, "RGB"), (4, "RGBA")])
@pytest.mark.parametrize("width, height", [(1, 1), (7, 3), (64, 33)])
def test_encode_decodes_to_the_same_pixels(channels: int, mode: str, width: int, height: int) -> None:
    rng = np.random.default_rng(1234 + width)
    pixels = rng.integers(0, 256, size=(height, width, channels), dtype=np.uint8)
    data = png.encode(pixels.tobytes(), width, height, channels)
    assert _chunks(data) == [b"IHDR", b"IDAT", b"IEND"]
    got_mode, got = _decode(data)
    assert got_mode == mode
    np.testing.assert_array_equal(got, pixels)


def _golden_frame():  # type: ignore[no-untyped-def]
    scene = load_scene(GOLDEN / "scene.yaml")
    builder = FrameBuilder(scene, compile_scene(scene))
    return next(builder.frames(np.array([5]), np.array([5.0])))


def test_file_holds_the_raster_pixel_for_pixel() -> None:
    frame = _golden_frame()
    pixels, mode = png.raster(frame)
    got_mode, got = _decode(png.to_png(frame))
    assert got_mode == mode == "RGB"  # the golden scene's background is opaque
    expected = np.frombuffer(pixels, dtype=np.uint8).reshape(frame.height, frame.width, len(mode))
    np.testing.assert_array_equal(got, expected)
    assert (expected != expected[0, 0]).any()  # something is drawn


def test_golden_png_byte_for_byte(raster_backend: str) -> None:
    if raster_backend != "aggdraw":
        pytest.skip("the golden file is aggdraw's (the reference backend)")
    data = png.to_png(_golden_frame())
    if os.environ.get("INBETWEEN_UPDATE_GOLDEN"):
        EXPECTED.write_bytes(data)
    assert data == EXPECTED.read_bytes()


def test_same_pixels_same_bytes_wherever_the_buffer_lives() -> None:
    pixels = np.random.default_rng(7).integers(0, 4, size=(40, 50, 3), dtype=np.uint8).tobytes()
    first = png.encode(pixels, 50, 40, 3)
    for offset in range(1, 17):
        shifted = memoryview(bytearray(offset) + pixels)[offset:]
        assert png.encode(bytes(shifted), 50, 40, 3) == first
