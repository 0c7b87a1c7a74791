"""``--resume`` and ``--raster``: the rasteriser is one of the inputs of every file drawn into pixels.

A PNG frame (and a GIF, APNG or MP4) drawn by one rasteriser is not up to date for a
render with another: resuming with ``--raster blend2d`` after an aggdraw render draws
the raster files again and keeps the SVG frames, which no rasteriser draws.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from click.testing import CliRunner, Result

from inbetween_cli import pipeline
from inbetween_cli.cli import main
from inbetween_cli.render import raster
from inbetween_cli.scene.load import read_scene

ROOT = Path(__file__).resolve().parent.parent.parent
BALL = ROOT / "samples" / "bouncing-ball.yaml"
SVGS = [f"frame_{n:04d}.svg" for n in range(4)]
PNGS = [f"frame_{n:04d}.png" for n in range(4)]


@pytest.fixture(autouse=True)
def _restore_the_rasteriser(monkeypatch: pytest.MonkeyPatch) -> None:
    """``raster.select`` (and ``--raster``) set ``INBETWEEN_RASTER``: restored after each test."""
    monkeypatch.delenv(raster.ENV, raising=False)


def render(
    out: Path, resume: bool, formats: tuple[str, ...] = ("svg", "png", "gif")
) -> pipeline.RenderResult:
    scene = read_scene(str(BALL)).scene
    return pipeline.render(scene, str(out), pipeline.plan(scene, 0, 3, formats), resume=resume)


def test_resume_with_another_rasteriser_draws_the_raster_files_again(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Without blend2d installed too: a second name for aggdraw stands in for another rasteriser."""
    from inbetween_cli.render.raster import aggdraw_backend

    monkeypatch.setitem(sys.modules, f"{raster.__name__}.other_backend", aggdraw_backend)
    out = tmp_path / "out"
    monkeypatch.setattr(raster, "chosen", lambda: "aggdraw")
    first = render(out, resume=False)
    assert sorted(first.written) == sorted([*SVGS, *PNGS, "animation.gif"])
    again = render(out, resume=True)
    assert again.written == [] and sorted(again.skipped) == sorted([*SVGS, *PNGS, "animation.gif"])
    monkeypatch.setattr(raster, "chosen", lambda: "other")
    other = render(out, resume=True)
    assert sorted(other.written) == sorted([*PNGS, "animation.gif"])
    assert sorted(other.skipped) == SVGS
    assert render(out, resume=True).written == []  # now up to date for the other one


def test_svg_only_renders_do_not_ask_for_a_rasteriser(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def chosen() -> str:
        raise AssertionError("an SVG render asked which rasteriser draws")

    monkeypatch.setattr(raster, "chosen", chosen)
    assert sorted(render(tmp_path / "out", resume=False, formats=("svg",)).written) == SVGS


def invoke(*args: str | Path) -> Result:
    result = CliRunner().invoke(main, [str(a) for a in args], prog_name="inbetween")
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        raise result.exception
    assert "Traceback" not in result.stderr
    return result


@pytest.mark.skipif("blend2d" not in raster.available(), reason="blend2d not installed (the fast extra)")
def test_resume_with_raster_blend2d_after_aggdraw_through_the_command_line(tmp_path: Path) -> None:
    out = tmp_path / "out"
    common = ("render", BALL, "-o", out, "--frames", "0:3", "--format", "svg,png", "--jobs", "1")
    assert invoke(*common, "--raster", "aggdraw").exit_code in (0, 1)
    drawn = {n: (out / n).read_bytes() for n in PNGS}
    res = invoke(*common, "--raster", "aggdraw", "--resume")
    assert "wrote 0 files" in res.stderr or "8 up to date" in res.stderr, res.stderr
    res = invoke(*common, "--raster", "blend2d", "--resume")
    assert "4 up to date" in res.stderr, res.stderr  # the SVG frames
    redrawn = {n: (out / n).read_bytes() for n in PNGS}
    assert redrawn != drawn  # blend2d's anti-aliasing differs from AGG's in some pixels
    res = invoke(*common, "--raster", "blend2d", "--resume")
    assert "8 up to date" in res.stderr, res.stderr
