"""The rasteriser backends (render/raster): the registry, --raster, the same picture, the same bytes."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from inbetween_cli.render import png, raster
from inbetween_cli.render.build import FrameBuilder
from inbetween_cli.scene.load import load_scene
from inbetween_cli.timeline import compile_scene
from tests.conftest import invoke

SAMPLES = Path(__file__).parents[2] / "samples"


def test_registry_lists_aggdraw_and_checks_names(raster_backend: str) -> None:
    assert "aggdraw" in raster.available()
    assert raster.default() == raster.available()[0]
    with pytest.raises(ValueError, match="unknown rasteriser 'nope'"):
        raster.check("nope")
    assert raster.chosen() == raster_backend


def test_unknown_raster_option_exits_2_and_writes_nothing(tmp_path: Path, raster_backend: str) -> None:
    out = tmp_path / "out"
    result = invoke("render", SAMPLES / "mickey.yaml", "-o", out, "--format", "png", "--raster", "nope")
    assert result.exit_code == 2
    assert "unknown rasteriser 'nope'" in result.stderr
    assert not out.exists()


def _frame(name: str, number: int):  # type: ignore[no-untyped-def]
    scene = load_scene(SAMPLES / name)
    return next(
        FrameBuilder(scene, compile_scene(scene)).frames(np.array([number]), np.array([float(number)]))
    )


@pytest.mark.parametrize("name", ["gallery.yaml", "mickey.yaml", "vase.yaml", "join.yaml"])
def test_backends_draw_the_same_picture(name: str, raster_backend: str) -> None:
    """Within 0.25/255 mean absolute difference per channel of aggdraw's picture."""
    frame = _frame(name, 5)
    ours = np.frombuffer(png.raster(frame, raster_backend)[0], np.uint8).astype(int)
    reference = np.frombuffer(png.raster(frame, "aggdraw")[0], np.uint8).astype(int)
    assert np.abs(ours - reference).mean() <= 0.25


def test_same_bytes_in_a_fresh_process(raster_backend: str) -> None:
    code = (
        "import hashlib, numpy as np; from inbetween_cli.render import png;"
        "from inbetween_cli.scene.load import load_scene; from inbetween_cli.render.build import FrameBuilder;"
        "from inbetween_cli.timeline import compile_scene;"
        f"s = load_scene({str(SAMPLES / 'gallery.yaml')!r});"
        "f = next(FrameBuilder(s, compile_scene(s)).frames(np.array([5]), np.array([5.0])));"
        f"print(hashlib.sha256(png.to_png(f, backend={raster_backend!r})).hexdigest())"
    )
    runs = {
        subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
        for _ in range(2)
    }
    import hashlib

    assert runs == {
        hashlib.sha256(png.to_png(_frame("gallery.yaml", 5), backend=raster_backend)).hexdigest() + "\n"
    }
