"""``render --format gif,apng,mp4,lottie,html`` and ``--onion``: every file read back by another reader.

The readers are independent of the writers: Pillow for GIF and APNG (frame count and
durations), ffmpeg (imageio-ffmpeg's binary) decoding the MP4 (frame count, fps,
size), the Lottie specification's JSON schema (lottie-specs) with ``fr`` and
``op - ip``, and the player's data parsed as JSON.
"""

from __future__ import annotations

import importlib.util
import io
import json
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from inbetween_cli.render.frame import Frame, FramePath, PathStyle
from inbetween_cli.render.png import to_png, unpremultiply
from tests.conftest import invoke

SAMPLES = Path(__file__).resolve().parent.parent / "samples"
MICKEY = SAMPLES / "mickey.yaml"
HAS_FFMPEG = importlib.util.find_spec("imageio_ffmpeg") is not None
ALL = "png,gif,apng,mp4,lottie,html" if HAS_FFMPEG else "png,gif,apng,lottie,html"
ANIMATIONS = ["animation.gif", "animation.apng", "animation.json", "index.html"] + (
    ["animation.mp4"] if HAS_FFMPEG else []
)

TWOS = """\
inbetween: 1
canvas: {width: 63, height: 47, background: "#ffffff"}
timing: {fps: 12, frames: [0, 9], "on": 2}
curves:
  arc:
    style: {stroke: "#222222", width: 2}
    keys:
      - {t: 0, cvs: [[4, 40], [10, 10], [30, 10], [36, 40]]}
      - {t: 8, cvs: [[8, 40], [18, 10], [38, 10], [44, 40]]}
  box:
    basis: polyline
    closed: true
    style: {stroke: none, fill: "#3366cc"}
    keys:
      - {t: 0, cvs: [[50, 5], [60, 5], [60, 15]]}
      - {t: 8, cvs: [[40, 25], [50, 25], [50, 35]]}
"""


def files(folder: Path) -> dict[str, bytes]:
    """Every file under ``folder`` by relative path (``/``-separated), the manifest included."""
    return {
        p.relative_to(folder).as_posix(): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()
    }


def gif_or_apng(path: Path) -> tuple[int, list[float]]:
    """Frame count and per-frame durations (ms) as Pillow reads them."""
    with Image.open(path) as image:
        durations = []
        for k in range(image.n_frames):
            image.seek(k)
            durations.append(float(image.info["duration"]))
        return image.n_frames, durations


def mp4_info(path: Path) -> tuple[int, str, str]:
    """Frames decoded by ffmpeg, the stream's fps and size as ffmpeg reports them."""
    import imageio_ffmpeg

    run = subprocess.run(
        [imageio_ffmpeg.get_ffmpeg_exe(), "-hide_banner", "-i", str(path), "-map", "0:v", "-f", "null", "-"],
        capture_output=True,
        text=True,
        check=True,
    )
    frames = int(re.findall(r"frame=\s*(\d+)", run.stderr)[-1])
    stream = next(line for line in run.stderr.splitlines() if "Video:" in line)
    fps = re.search(r"([\d.]+) fps", stream)
    size = re.search(r", (\d+x\d+)", stream)
    assert fps and size, stream
    return frames, fps[1], size[1]


def lottie(path: Path) -> dict:
    jsonschema = pytest.importorskip("jsonschema")
    lottie_specs = pytest.importorskip("lottie_specs", reason="the Lottie schema comes from lottie-specs")
    doc = json.loads(path.read_text(encoding="utf-8"))
    jsonschema.Draft202012Validator(lottie_specs.load_specs()).validate(doc)
    return doc


def player_data(path: Path) -> tuple[list[dict], dict]:
    """The player's frame records and its data (report, series), parsed as JSON."""
    text = path.read_text(encoding="ascii")
    records = [
        json.loads(m)
        for m in re.findall(r'<script type="application/json" class="ib-frame">(.*?)</script>', text)
    ]
    data = re.search(r'<script type="application/json" id="ib-data">(.*?)</script>', text)
    assert data
    return records, json.loads(data[1])


@pytest.fixture(scope="module")
def mickey(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """The issue's command on one process and on two, and the stills alone."""
    base = tmp_path_factory.mktemp("anim")
    out = {}
    for name, extra in (("one", ("--format", ALL, "-j", "1")), ("two", ("--format", ALL, "-j", "2"))):
        res = invoke(MICKEY, "-o", base / name, "--overlay", "-q", *extra)
        assert res.exit_code == 1, res.stderr  # head-area is violated
        out[name] = base / name
    res = invoke(MICKEY, "-o", base / "plain", "--format", "png", "-q", "-j", "1")
    out["plain"] = base / "plain"
    return out


def test_the_issue_command_writes_every_file(mickey: dict[str, Path]) -> None:
    names = files(mickey["one"])
    for name in ANIMATIONS:
        assert name in names, name
    assert sum(1 for n in names if re.fullmatch(r"frame_\d{4}\.png", n)) == 49
    assert sum(1 for n in names if n.startswith("overlay/")) == 49
    manifest = json.loads(names["inbetween-manifest.json"])["files"]
    for name in ANIMATIONS:
        assert manifest[name]["sha256"] is not None, name


def test_frames_are_the_same_with_animations(mickey: dict[str, Path]) -> None:
    one, plain = files(mickey["one"]), files(mickey["plain"])
    for name, data in plain.items():
        if name.startswith("frame_"):
            assert one[name] == data, name


def test_gif_and_apng_read_back_by_pillow(mickey: dict[str, Path]) -> None:
    for name in ("animation.gif", "animation.apng"):
        count, durations = gif_or_apng(mickey["one"] / name)
        assert count == 49, name  # every drawing of mickey differs
        assert abs(sum(durations) - 49 * 1000 / 24) <= 10, (name, sum(durations))
        assert max(durations) - min(durations) <= 10, name


@pytest.mark.skipif(not HAS_FFMPEG, reason="mp4 needs the video extra (imageio-ffmpeg)")
def test_mp4_read_back_by_ffmpeg(mickey: dict[str, Path]) -> None:
    assert mp4_info(mickey["one"] / "animation.mp4") == (49, "24", "640x480")


def test_lottie_validates_and_has_the_frames(mickey: dict[str, Path]) -> None:
    doc = lottie(mickey["one"] / "animation.json")
    assert doc["fr"] == 24
    assert doc["op"] - doc["ip"] == 49
    assert (doc["w"], doc["h"]) == (640, 480)


def test_player_has_frames_overlay_report_and_series(mickey: dict[str, Path]) -> None:
    records, data = player_data(mickey["one"] / "index.html")
    assert [r["n"] for r in records] == list(range(49))
    assert all("ov" in r or "ovsame" in r for r in records)  # the overlay layer of every frame
    assert data["frames"] == 49
    assert [c["name"] for c in data["report"]["constraints"]] == ["nose-on-head", "head-area"]
    series = dict(data["series"])
    assert set(series) == {"nose-on-head", "head-area"} and all(len(v) == 49 for v in series.values())
    area = data["report"]["constraints"][1]
    assert max(series["head-area"]) == pytest.approx(area["max_residual"], rel=0.05)  # % of A0, as the report
    assert series["head-area"][0] == pytest.approx(0.0, abs=1e-6)  # a key


def test_every_file_the_same_bytes_for_any_jobs(mickey: dict[str, Path]) -> None:
    one, two = files(mickey["one"]), files(mickey["two"])
    assert one.keys() == two.keys()
    for name in one:
        assert one[name] == two[name], name


@pytest.fixture
def twos(tmp_path: Path) -> Path:
    path = tmp_path / "twos.yaml"
    path.write_text(TWOS, encoding="utf-8")
    return path


def test_on_twos_holds_each_drawing_two_frames(twos: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    assert invoke(twos, "-o", out, "--format", ALL, "-q", "-j", "1").exit_code == 0
    for name in ("animation.gif", "animation.apng"):
        count, durations = gif_or_apng(out / name)
        assert count == 5, name  # drawings at 0, 2, 4, 6, 8, frames 0..9
        assert abs(sum(durations) - 10 * 1000 / 12) <= 10, name
        assert all(abs(d - 2000 / 12) <= 10 for d in durations), (name, durations)
    if HAS_FFMPEG:
        assert mp4_info(out / "animation.mp4") == (10, "12", "64x48")  # odd sides padded
    doc = lottie(out / "animation.json")
    assert (doc["fr"], doc["op"] - doc["ip"]) == (12, 10)
    records, data = player_data(out / "index.html")
    assert [(r["n"], r["d"]) for r in records] == [(0, 2), (2, 2), (4, 2), (6, 2), (8, 2)]
    assert data["frames"] == 10
    # the GIF's frame k is the PNG of the drawing's first frame
    with Image.open(out / "animation.gif") as gif:
        gif.seek(2)
        shown = np.asarray(gif.convert("RGB"))
    with Image.open(out / "frame_0004.png") as png:
        assert np.array_equal(shown, np.asarray(png.convert("RGB")))


def test_onion_writes_review_frames_and_the_frames_stay_clean(twos: Path, tmp_path: Path) -> None:
    plain, one, two = tmp_path / "plain", tmp_path / "one", tmp_path / "two"
    assert invoke(twos, "-o", plain, "-q", "-j", "1").exit_code == 0
    assert invoke(twos, "-o", one, "--onion", "1", "-q", "-j", "1").exit_code == 0
    assert invoke(twos, "-o", two, "--onion", "1", "-q", "-j", "2").exit_code == 0
    a, b, clean = files(one), files(two), files(plain)
    assert a == b
    onion = sorted(n for n in a if n.startswith("onion/"))
    assert onion == sorted(f"onion/frame_{n:04d}.{f}" for n in range(10) for f in ("svg", "png"))
    for name, data in clean.items():
        if name != "inbetween-manifest.json":
            assert a[name] == data, name
    assert b"onion-" not in a["frame_0004.svg"]
    ghosts = a["onion/frame_0004.svg"].decode()
    assert 'id="onion-prev1-arc"' in ghosts and 'id="onion-next1-arc"' in ghosts  # drawings 2 and 6
    assert 'id="onion-prev1-' not in a["onion/frame_0000.svg"].decode()
    manifest = json.loads(a["inbetween-manifest.json"])["files"]
    assert all(manifest[n]["sha256"] for n in onion)


def test_resume_keeps_an_animation_that_is_up_to_date_and_rewrites_a_stale_one(
    twos: Path, tmp_path: Path
) -> None:
    out = tmp_path / "out"
    args = (twos, "-o", out, "--format", "svg,gif,html", "-j", "1")
    assert invoke(*args, "-q").exit_code == 0
    before = files(out)
    res = invoke(*args, "--resume")
    assert "wrote 2 files for 10 frames" in res.stderr  # the reports; 12 up to date
    assert "12 up to date" in res.stderr
    (out / "frame_0003.svg").unlink()
    res = invoke(*args, "--resume")
    assert "wrote 3 files" in res.stderr  # the frame and the reports: the animations are complete
    (out / "animation.gif").unlink()
    res = invoke(*args, "--resume")
    assert "wrote 3 files" in res.stderr  # the whole GIF again, from every frame; no frame written
    assert files(out) == before
    res = invoke(twos, "-o", out, "--format", "svg,gif,html", "-j", "1", "--frames", "2:9", "--resume")
    assert "animation.gif" in json.loads((out / "inbetween-manifest.json").read_text())["files"]
    with Image.open(out / "animation.gif") as gif:
        assert gif.n_frames == 4  # other frames: made again


def test_a_foreign_animation_file_is_refused_without_force(twos: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / "index.html").write_text("mine", encoding="utf-8")
    res = invoke(twos, "-o", out, "--format", "svg,html", "-q")
    assert res.exit_code == 2
    assert "index.html" in res.stderr and "--force" in res.stderr
    assert sorted(p.name for p in out.iterdir()) == ["index.html"]
    assert (out / "index.html").read_text(encoding="utf-8") == "mine"
    assert invoke(twos, "-o", out, "--format", "svg,html", "-q", "--force").exit_code == 0
    assert (out / "index.html").read_text(encoding="ascii").startswith("<!DOCTYPE html>")


def test_animated_formats_alone_write_no_frames(twos: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    assert invoke(twos, "-o", out, "--format", "gif", "--onion", "1", "-q").exit_code == 0
    assert sorted(files(out)) == ["animation.gif", "inbetween-manifest.json", "report.json", "report.md"]


def test_shard_refuses_animated_formats(twos: Path, tmp_path: Path) -> None:
    res = invoke(twos, "-o", tmp_path / "out", "--format", "png,apng", "--shard", "1/2")
    assert res.exit_code == 2
    assert "cannot write apng for one shard: an animation needs every frame" in res.stderr
    assert not (tmp_path / "out").exists()


def _square(fill: tuple[int, int, int, int]) -> Frame:
    points = np.array([[0.0, 0.0], [16.0, 0.0], [16.0, 16.0], [0.0, 16.0]])
    return Frame(0, 16, 16, None, (FramePath("sq", "line", points, True, PathStyle(None, 1.0, fill)),))


def test_transparent_canvas_png_is_straight_alpha() -> None:
    """AGG's RGBA buffer is premultiplied: a 50 % fill must not come out half as dark."""
    with Image.open(io.BytesIO(to_png(_square((200, 100, 50, 128))))) as image:
        assert image.mode == "RGBA"
        r, g, b, a = np.asarray(image)[8, 8].tolist()
    assert 127 <= a <= 128
    assert abs(r - 200) <= 2 and abs(g - 100) <= 2 and abs(b - 50) <= 2, (
        r,
        g,
        b,
    )  # premultiplied: 99, 49, 24
    with Image.open(io.BytesIO(to_png(_square((200, 100, 50, 255))))) as image:
        assert np.asarray(image)[8, 8].tolist() == [200, 100, 50, 255]


def test_unpremultiply_rounds_exactly() -> None:
    c = np.arange(256, dtype=np.uint32)
    for a in (1, 2, 37, 127, 128, 254, 255):
        premultiplied = (c * a + 127) // 255  # rounded premultiplication
        pixels = np.stack([premultiplied, premultiplied, premultiplied, np.full(256, a)], axis=1)
        back = np.frombuffer(unpremultiply(pixels.astype(np.uint8).tobytes()), np.uint8).reshape(-1, 4)
        expected = np.minimum((premultiplied * 255 + a // 2) // a, 255)
        assert np.array_equal(back[:, 0], expected), a
        assert np.array_equal(back[:, 3], np.full(256, a)), a
    assert unpremultiply(bytes([9, 9, 9, 0])) == bytes(4)
