"""Speed and scale without timing: worker processes, shards, streaming, lazy imports, Ctrl-C.

Nothing here asserts a time (``make bench`` measures); these are the properties the
figures rest on: ``--jobs 2`` writes the bytes ``--jobs 1`` writes, shards tile the
frames and merge into the single run's report, frames stream, ``--help`` imports no
heavy library, an interrupted render keeps valid frames and ``--resume`` finishes it.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
import weakref
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))  # the bench package (stress scene, Synfig export) lives beside tests/

from bench.stress import stress_scene  # noqa: E402
from bench.synfig import to_sif  # noqa: E402
from inbetween_cli import pipeline  # noqa: E402
from inbetween_cli.outfolder.manifest import MANIFEST  # noqa: E402
from inbetween_cli.render import svg  # noqa: E402
from inbetween_cli.render.build import FrameBuilder  # noqa: E402
from inbetween_cli.scene.model import Scene  # noqa: E402
from inbetween_cli.timeline import compile_scene  # noqa: E402
from tests.conftest import invoke  # noqa: E402

SAMPLE = ROOT / "samples" / "mickey.yaml"  # attach (linear) and area (not) constraints


def files(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def frame_numbers(folder: Path, ext: str = "svg") -> list[int]:
    return sorted(int(p.stem.split("_")[1]) for p in folder.glob(f"frame_*.{ext}"))


def write_scene(path: Path, **kwargs: object) -> Path:
    data = stress_scene(**kwargs)  # type: ignore[arg-type]
    path.write_text(json.dumps(data), encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def stress_on_twos(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A stress scene (constraints between curve pairs) drawn on twos, 37 frames."""
    data = stress_scene(n=12, k=16, frames=37, width=320, height=180)
    data["timing"]["on"] = 2
    path = tmp_path_factory.mktemp("scenes") / "stress-twos.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    return path


# --- worker processes --------------------------------------------------------------------------


def test_two_workers_write_the_same_bytes_as_one(tmp_path: Path) -> None:
    scene = write_scene(tmp_path / "s.json", n=16, k=16, frames=29, width=320, height=180)
    one, two = tmp_path / "one", tmp_path / "two"
    assert invoke(scene, "-o", one, "--jobs", "1", "-q").exit_code == 0
    assert invoke(scene, "-o", two, "--jobs", "2", "-q").exit_code == 0
    a, b = files(one), files(two)
    assert a.keys() == b.keys() and len([n for n in a if n.startswith("frame_")]) == 2 * 29
    assert [n for n in a if a[n] != b[n]] == []  # frames, report.json, report.md, manifest


def test_frame_points_do_not_depend_on_the_block() -> None:
    # the reason --jobs, --frames and --shard give the same bytes: no BLAS product over frames
    scene = Scene.model_validate(stress_scene(n=30, frames=100))
    builder = FrameBuilder(scene, compile_scene(scene))
    times = pipeline.plan(scene).times
    whole = builder.points(times[:64])
    for size in (1, 3, 8):
        for start in range(0, 64 - size + 1, size):
            part = builder.points(times[start : start + size])
            for name, points in part.items():
                assert np.array_equal(points, whole[name][start : start + size]), (name, size, start)


# --- shards ------------------------------------------------------------------------------------


def render_shards(scene: Path, root: Path, n: int, *extra: str) -> list[Path]:
    folders = []
    for k in range(1, n + 1):
        folder = root / f"shard{k}"
        result = invoke(scene, "-o", folder, "--shard", f"{k}/{n}", "--format", "svg", "-q", *extra)
        assert result.exit_code in (0, 1), result.stderr
        folders.append(folder)
    return folders


@pytest.mark.parametrize("which", ["sample", "stress-on-twos"])
@pytest.mark.parametrize("frames", [None, "5:30"])
def test_shards_tile_the_frames_and_merge_into_the_single_report(
    which: str, frames: str | None, stress_on_twos: Path, tmp_path: Path
) -> None:
    scene = SAMPLE if which == "sample" else stress_on_twos
    extra = ("--frames", frames) if frames else ()
    single = tmp_path / "single"
    code = invoke(scene, "-o", single, "--format", "svg", "-q", *extra).exit_code
    assert code in (0, 1)
    shards = render_shards(scene, tmp_path, 3, *extra)
    numbers = [frame_numbers(folder) for folder in shards]
    for got in numbers:
        assert got and got == list(range(got[0], got[-1] + 1))  # contiguous
    assert sum(numbers, []) == frame_numbers(single)  # the union, in order, without overlap
    for folder in shards:  # the same frames, byte for byte
        for name, data in files(folder).items():
            if name.startswith("frame_"):
                assert (single / name).read_bytes() == data, name
    merged = invoke("report", "merge", *shards)
    assert merged.exit_code == code, merged.stderr
    assert merged.stdout == (single / "report.json").read_text(encoding="utf-8")
    out = tmp_path / "merged"
    assert invoke("report", "merge", *reversed(shards), "-o", out).exit_code == code
    assert (out / "report.json").read_bytes() == (single / "report.json").read_bytes()
    assert (out / "report.md").read_bytes() == (single / "report.md").read_bytes()


def test_merge_refuses_missing_shards_gaps_and_overlaps(stress_on_twos: Path, tmp_path: Path) -> None:
    s1, s2, s3 = render_shards(stress_on_twos, tmp_path, 3)
    whole = tmp_path / "whole"
    assert invoke(stress_on_twos, "-o", whole, "--format", "svg", "-q").exit_code in (0, 1)
    for dirs, why in (
        ((s2, s3), "shard 1/3 is missing"),
        ((s1, s3), "shard 2/3 is missing"),
        ((s1, s1), "shard 1/3 is given twice; shards 2/3, 3/3 are missing"),
        ((whole, s2), "shards 1/3, 3/3 are missing"),
    ):
        result = invoke("report", "merge", *dirs)
        assert result.exit_code == 2, (dirs, result.stdout)
        assert result.stderr.splitlines()[-1] == f"Error: cannot merge: {why}"
    # reports of frame ranges (not shards) must tile
    first, gap, late = tmp_path / "first", tmp_path / "gap", tmp_path / "late"
    for folder, frames in ((first, "0:20"), (gap, "25:36"), (late, "15:36")):
        code = invoke(stress_on_twos, "-o", folder, "--frames", frames, "--format", "svg", "-q").exit_code
        assert code in (0, 1)
    for dirs, word in (((first, gap), "leave a gap"), ((first, late), "overlap")):
        result = invoke("report", "merge", *dirs)
        assert result.exit_code == 2, (dirs, result.stdout)
        assert "cannot merge" in result.stderr and word in result.stderr


# --- streaming ---------------------------------------------------------------------------------


def test_frames_stream(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """2,400 frames: never more than one frame object alive, points built a block at a time."""
    scene = Scene.model_validate(stress_scene(n=4, k=7, frames=2400, width=64, height=36))
    alive: list[weakref.ref[object]] = []  # frames are not hashable (they hold arrays)
    most = [0]
    blocks: list[int] = []
    encode, points = pipeline.encode, FrameBuilder.points

    def counting_encode(frame, fmt):  # type: ignore[no-untyped-def]
        if not any(r() is frame for r in alive):
            alive.append(weakref.ref(frame))
        alive[:] = [r for r in alive if r() is not None]
        most[0] = max(most[0], len(alive))
        return encode(frame, fmt)

    def counting_points(self, times):  # type: ignore[no-untyped-def]
        blocks.append(len(times))
        return points(self, times)

    monkeypatch.setattr(pipeline, "encode", counting_encode)
    monkeypatch.setattr(FrameBuilder, "points", counting_points)
    job = pipeline.plan(scene, formats=("svg",))
    result = pipeline.render(scene, str(tmp_path / "out"), job)
    assert len(result.written) == 2400
    assert most[0] == 1  # each frame is gone before the next is built
    assert sum(blocks) == 2400 and max(blocks) <= pipeline.BLOCK


def test_detection_memory_is_per_block(monkeypatch: pytest.MonkeyPatch) -> None:
    """The checker keeps the output frames' values and a running maximum, not every time."""
    from inbetween_cli.constraints import check as check_module
    from inbetween_cli.timeline import Rig

    scene = Scene.model_validate(stress_scene(n=4, k=7, frames=1200, width=64, height=36))
    asked: list[int] = []
    cvs = Rig.cvs

    def counting_cvs(self, t):  # type: ignore[no-untyped-def]
        asked.append(len(np.atleast_1d(t)))
        return cvs(self, t)

    monkeypatch.setattr(Rig, "cvs", counting_cvs)
    checked = pipeline.check(scene, "s", pipeline.plan(scene))
    assert max(asked) <= check_module.DETECT_BLOCK
    part = checked.results[0].parts[0]
    assert part.frame_residuals.shape == (1200,) and part.positions is not None
    assert part.positions.shape == (1200, 2)


# --- start-up ----------------------------------------------------------------------------------


HEAVY = (
    "numpy",
    "pydantic",
    "PIL",
    "svgwrite",
    "aggdraw",
    "isal",
    "zlib_ng",
    "yaml",
    "svgelements",
    "defusedxml",
    "imageio_ffmpeg",
    "trimesh",
    "distributed",
    "dask",
)
COMMANDS = ["render", "validate", "snap", "import", "sheet", "sweep", "schema"]


@pytest.mark.parametrize(
    "argv", [["--help"], *([name, "--help"] for name in COMMANDS), ["report", "merge", "--help"]]
)
def test_help_imports_no_heavy_library(argv: list[str]) -> None:
    code = (
        "import sys\n"
        "from inbetween_cli.cli import run\n"
        f"run({argv!r})\n"
        f"print('heavy:', sorted({{m.split('.')[0] for m in sys.modules}} & set({HEAVY!r})))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, check=True)
    assert "Usage:" in done.stdout
    assert done.stdout.splitlines()[-1] == "heavy: []"


# --- Ctrl-C ------------------------------------------------------------------------------------


def test_ctrl_c_keeps_finished_frames_and_resume_completes(tmp_path: Path) -> None:
    scene = write_scene(tmp_path / "long.json", n=12, k=16, frames=1200, width=160, height=90)
    out = tmp_path / "out"
    cmd = [
        sys.executable,
        "-m",
        "inbetween_cli",
        str(scene),
        "-o",
        str(out),
        "--jobs",
        "2",
        "--format",
        "png",
    ]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 40
        while time.monotonic() < deadline and len(list(out.glob("frame_*.png"))) < 24:
            assert proc.poll() is None, proc.communicate()
            time.sleep(0.02)
        proc.send_signal(signal.SIGINT)
        _, stderr = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, stderr
    assert f"interrupted: the frames finished so far are in {out}; --resume completes them" in stderr
    assert "Traceback" not in stderr
    kept = sorted(out.glob("frame_*.png"))
    assert 24 <= len(kept) < 1200
    for path in kept:  # every file left is a whole frame
        with Image.open(path) as image:
            image.verify()
    assert not list(out.glob(".inbetween-*")), "temporary files or the lock left behind"
    manifest = json.loads((out / MANIFEST).read_text(encoding="utf-8"))
    assert len(manifest["files"]) == 1200  # pending entries claim every frame

    resumed = subprocess.run([*cmd, "--resume", "-q"], cwd=ROOT, capture_output=True, text=True)
    assert resumed.returncode == 0, resumed.stderr
    assert frame_numbers(out, "png") == list(range(1200))
    last = max(int(p.stem.split("_")[1]) for p in kept)
    check = tmp_path / "check"
    probe = f"{max(0, last - 3)}:{last + 3}"
    assert invoke(scene, "-o", check, "--frames", probe, "--format", "png", "-q").exit_code == 0
    for path in check.glob("frame_*.png"):
        assert (out / path.name).read_bytes() == path.read_bytes(), path.name


# --- writers -----------------------------------------------------------------------------------


def test_fast_svg_writer_equals_svgwrite() -> None:
    from inbetween_cli.render.frame import Frame, FramePath, PathStyle

    scene = Scene.model_validate(stress_scene(n=20, frames=12))
    job = pipeline.plan(scene)
    for frame in FrameBuilder(scene, compile_scene(scene)).frames(job.frames, job.times):
        assert svg.to_svg(frame) == svg.to_svg_reference(frame)
    # numbers where numpy's rounding to thousandths may differ from %.3f's, and odd ones
    awkward = np.array([0.0015, 2.675, -0.0005, -0.0004, 1.0005, -275.5195, 1e16, -0.0, 0.5, -7.25])
    pts = np.stack([awkward, awkward[::-1]], axis=1)
    style = PathStyle((0, 0, 0, 255), 1.5, (10, 20, 30, 128))
    frame = Frame(
        0,
        8,
        8,
        None,
        (FramePath("a", "line", pts, True, style), FramePath("b", "cubic", pts[:7], False, style)),
    )
    assert svg.to_svg(frame) == svg.to_svg_reference(frame)
    assert svg.fast_numbers(awkward) == svg.fmt_numbers(awkward)


def test_synfig_export_is_well_formed() -> None:
    data = stress_scene(n=6, k=16, m=4, frames=24, width=320, height=180)
    root = ET.fromstring(to_sif(data))
    assert root.tag == "canvas" and root.get("width") == "320" and root.get("height") == "180"
    layers = root.findall("layer")
    closed = [c for c in data["curves"].values() if c["closed"]]
    # background, a region per filled (closed) curve, an outline per curve
    assert [la.get("type") for la in layers].count("region") == len(closed)
    assert [la.get("type") for la in layers].count("outline") == len(data["curves"])
    assert layers[0].get("type") == "SolidColor"
    vertices = sum(
        len(c["keys"][0]["cvs"]) // 3 if c["closed"] else (len(c["keys"][0]["cvs"]) - 1) // 3 + 1
        for c in data["curves"].values()
    )
    per_vertex = 3 * 4  # point, t1 and t2, one waypoint per key
    strokes_and_fills = vertices + sum(
        len(c["keys"][0]["cvs"]) // 3 for c in closed
    )  # each closed curve's vertices appear twice (region and outline)
    assert len(root.findall(".//waypoint")) == strokes_and_fills * per_vertex
    for wp in root.iter("waypoint"):
        assert wp.get("before") == wp.get("after") == "auto"  # TCB
    tcb = [wp for wp in root.iter("waypoint") if wp.get("tension") is not None]
    assert tcb, "per-key tension reaches the waypoints"


@pytest.mark.skipif(
    not os.environ.get("INBETWEEN_SYNFIG_TEST"), reason="set INBETWEEN_SYNFIG_TEST=1 to render with synfig"
)
def test_synfig_renders_the_export(tmp_path: Path) -> None:  # pragma: no cover - needs synfig
    sif = tmp_path / "s.sif"
    sif.write_text(to_sif(stress_scene(n=6, frames=8, width=160, height=90)), encoding="utf-8")
    subprocess.run(
        ["synfig", str(sif), "-t", "png", "-o", str(tmp_path / "f.png"), "--time", "0"], check=True
    )
    with Image.open(tmp_path / "f.png") as image:
        assert image.size == (160, 90)
