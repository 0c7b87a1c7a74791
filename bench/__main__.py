"""``make bench`` (``python -m bench [--quick]``): every figure of the performance targets.

For the film case (1920×1080, 200 curves of 32 CVs, 5 keys, 48 frames) and a small
case (640×360, 20 curves): frames/s for SVG only, PNG only and both through
:func:`inbetween_cli.pipeline.render` (one process); the split of a frame's time,
timing the functions themselves on the same frames; our per-frame PNG time against
the floor (Pillow encoding the same frames at ``compress_level=1`` alone); Pillow's
levels and the zlib encoders against ours; two worker processes against one; peak
RSS of a render of 240 and of 2,400 frames (each a fresh ``inbetween`` process; SVG,
PNG, and a streamed GIF on a small canvas);
``inbetween --help`` start-up; and a pass/fail line per target.

Every figure is measured in this run, side by side: times are the best of a few
repetitions (the least disturbed by other processes), and the load average is
printed before and after. No test asserts a time.
"""

from __future__ import annotations

import argparse
import io
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import zlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from bench import scenes as many_scenes
from bench.stress import stress_scene
from inbetween_cli import pipeline
from inbetween_cli.outfolder.atomic import write_atomic
from inbetween_cli.outfolder.manifest import sha256
from inbetween_cli.render import png, svg
from inbetween_cli.render.build import FrameBuilder
from inbetween_cli.scene.model import Scene
from inbetween_cli.timeline import compile_scene

#: Targets of the "Speed and scale" issue (film case, this machine).
PNG_FPS_1, PNG_FPS_2, FLOOR_RATIO, SVG_FPS, DETECT_SHARE, RSS_GROWTH, HELP_SECONDS = (
    15.0,
    25.0,
    1.5,
    150.0,
    0.05,
    0.10,
    0.3,
)


@dataclass
class Case:
    """A benchmark case: the stress scene at one size."""

    name: str
    n: int
    width: int
    height: int
    frames: int

    def data(self, frames: int | None = None) -> dict[str, Any]:
        return stress_scene(n=self.n, width=self.width, height=self.height, frames=frames or self.frames)

    def scene(self) -> Scene:
        return Scene.model_validate(self.data())


def best(fn: Callable[[], object], repeat: int) -> float:
    """Least wall time of ``repeat`` calls of ``fn``, in seconds."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def load() -> str:
    one, five, _ = os.getloadavg()
    return f"load average {one:.2f} (1 min), {five:.2f} (5 min) on {os.cpu_count()} cores"


def renderer(scene: Scene, formats: tuple[str, ...], jobs: int) -> Callable[[], None]:
    """A call of ``pipeline.render`` of every frame into a fresh folder."""
    rig = compile_scene(scene)
    job = pipeline.plan(scene, formats=formats)

    def once() -> None:
        folder = tempfile.mkdtemp(prefix="inbetween-bench-")
        try:
            pipeline.render(scene, folder, job, rig=rig, jobs=jobs)
        finally:
            shutil.rmtree(folder, ignore_errors=True)

    return once


def render_time(scene: Scene, formats: tuple[str, ...], jobs: int, repeat: int) -> float:
    """Best wall time of ``pipeline.render`` of every frame into a fresh folder."""
    return best(renderer(scene, formats, jobs), repeat)


def side_by_side(a: Callable[[], object], b: Callable[[], object], repeat: int) -> tuple[float, float]:
    """Best times of ``a`` and of ``b``, run in turns so both see the same load."""
    ta, tb = [], []
    for _ in range(repeat):
        for fn, out in ((a, ta), (b, tb)):
            start = time.perf_counter()
            fn()
            out.append(time.perf_counter() - start)
    return min(ta), min(tb)


def file_system(path: str) -> str:
    """The type of the file system ``path`` is on (``/proc/self/mounts``), or ``"unknown"``."""
    try:
        with open("/proc/self/mounts", encoding="utf-8") as fh:
            mounts = [line.split()[1:3] for line in fh]
    except OSError:
        return "unknown"
    path = os.path.realpath(path)
    found = [(m, t) for m, t in mounts if path == m or path.startswith(m.rstrip("/") + "/")]
    return max(found, key=lambda mt: len(mt[0]))[1] if found else "unknown"


def flushing(scene: Scene, formats: tuple[str, ...], repeat: int) -> dict[str, tuple[float, float]]:
    """Best times of ``pipeline.render`` with the files' fsyncs on a background thread
    (as rendered), on the critical path (``atomic.Batch`` without threads, as before),
    and skipped (``INBETWEEN_NO_FSYNC=1``), in turns so all three see the same load:
    ``(wall time, median time the render spent in its writes)`` of each, in seconds.

    The time in writes (handing files over, waiting for them at the end of a block)
    is what the background thread takes off the frame's time; it is the steadier
    figure on a loaded machine, where the thread waits for a core like the render."""
    from inbetween_cli.outfolder import atomic

    spent_writing = [0.0]

    class Timed(atomic.Batch):
        def write(self, path: str, data: bytes) -> None:
            start = time.perf_counter()
            super().write(path, data)
            spent_writing[0] += time.perf_counter() - start

        def __exit__(self, *exc: Any) -> None:
            start = time.perf_counter()
            try:
                super().__exit__(*exc)
            finally:
                spent_writing[0] += time.perf_counter() - start

    once = renderer(scene, formats, 1)
    threads, batch = atomic.THREADS, pipeline.Batch
    saved = os.environ.pop("INBETWEEN_NO_FSYNC", None)
    times: dict[str, list[tuple[float, float]]] = {"background": [], "critical path": [], "none": []}
    pipeline.Batch = Timed  # type: ignore[misc]
    try:
        for _ in range(repeat):
            for mode, spent in times.items():
                atomic.THREADS = 0 if mode == "critical path" else threads
                if mode == "none":
                    os.environ["INBETWEEN_NO_FSYNC"] = "1"
                spent_writing[0] = 0.0
                start = time.perf_counter()
                once()
                spent.append((time.perf_counter() - start, spent_writing[0]))
                os.environ.pop("INBETWEEN_NO_FSYNC", None)
    finally:
        atomic.THREADS, pipeline.Batch = threads, batch  # type: ignore[misc]
        if saved is not None:
            os.environ["INBETWEEN_NO_FSYNC"] = saved
    return {
        mode: (min(w for w, _ in spent), sorted(t for _, t in spent)[len(spent) // 2])
        for mode, spent in times.items()
    }


def pillow_floor(scene: Scene) -> Callable[[], None]:
    """Pillow encoding every frame of the scene at ``compress_level=1``, drawn beforehand."""
    from PIL import Image

    job = pipeline.plan(scene)
    frames = FrameBuilder(scene, compile_scene(scene)).frames(job.frames, job.times)
    size = (scene.canvas.width, scene.canvas.height)
    images = [Image.frombytes(m, size, p) for p, m in (png.raster(f) for f in frames)]

    def once() -> None:
        for image in images:
            image.save(io.BytesIO(), format="PNG", compress_level=1)

    return once


def split(scene: Scene, repeat: int) -> dict[str, float]:
    """Seconds per frame of each stage, timing the functions on the same frames."""
    rig = compile_scene(scene)
    builder = FrameBuilder(scene, rig)
    job = pipeline.plan(scene)
    n = job.frames.shape[0]
    out: dict[str, float] = {}

    out["interpolate (Rig.cvs: W @ keys)"] = best(lambda: rig.cvs(job.times), repeat) / n
    out["evaluate (FrameBuilder.points)"] = best(lambda: builder.points(job.times), repeat) / n
    frames = list(builder.frames(job.frames, job.times))
    out["frames (FrameBuilder.frames)"] = (
        best(lambda: list(builder.frames(job.frames, job.times)), repeat) / n
    )
    out["detect (pipeline.check)"] = best(lambda: pipeline.check(scene, "bench", job, rig=rig), repeat) / n
    out["svg (svg.to_svg)"] = best(lambda: [svg.to_svg(f) for f in frames], repeat) / n
    rasters = [png.raster(f) for f in frames]
    out["draw (png.raster)"] = best(lambda: [png.raster(f) for f in frames], repeat) / n
    w, h = scene.canvas.width, scene.canvas.height
    files = [png.encode(p, w, h, len(m)) for p, m in rasters]
    out["encode (png.encode)"] = best(lambda: [png.encode(p, w, h, len(m)) for p, m in rasters], repeat) / n
    folder = tempfile.mkdtemp(prefix="inbetween-bench-")
    try:

        def write() -> None:
            for i, data in enumerate(files):
                write_atomic(os.path.join(folder, f"f{i}.png"), data)
                sha256(data)

        out["write (write_atomic + SHA-256)"] = best(write, repeat) / n
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    return out


def encoders(scene: Scene, count: int, repeat: int) -> tuple[list[tuple[str, float, float]], float]:
    """(name, ms per frame, MB per frame) of PNG encoders on the same drawn frames; the floor."""
    from PIL import Image

    rig = compile_scene(scene)
    job = pipeline.plan(scene)
    frames = list(FrameBuilder(scene, rig).frames(job.frames[:count], job.times[:count]))
    rasters = [png.raster(f) for f in frames]
    w, h = scene.canvas.width, scene.canvas.height
    images = [Image.frombytes(m, (w, h), p) for p, m in rasters]
    rows = []
    for p, _ in rasters:
        px = np.frombuffer(p, dtype=np.uint8).reshape(h, -1)
        r = np.zeros((h, px.shape[1] + 1), dtype=np.uint8)
        r[:, 1:] = px
        rows.append(r)

    def measure(name: str, fn: Callable[[Any], bytes], items: list[Any]) -> float:
        sizes: list[int] = []
        t = best(lambda: sizes.extend(len(fn(x)) for x in items), repeat) / len(items)
        table.append((name, t * 1000, sizes[-1] / 1e6))
        return t

    def pil(level: int) -> Callable[[Any], bytes]:
        def save(image: Any) -> bytes:
            buf = io.BytesIO()
            image.save(buf, format="PNG", compress_level=level)
            return buf.getvalue()

        return save

    table: list[tuple[str, float, float]] = []
    floor = 0.0
    for level in (0, 1, 6):
        t = measure(f"Pillow compress_level={level}", pil(level), images)
        floor = t if level == 1 else floor
    measure(
        "ours: png.encode (filter none, zlib-ng level 1)",
        lambda r: png.encode(r[0], w, h, len(r[1])),
        rasters,
    )
    from isal import isal_zlib

    for level in (0, 1, 2, 3):
        measure(
            f"  same rows, ISA-L level {level} (IDAT only)",
            lambda r, lv=level: isal_zlib.compress(r, lv),
            rows,
        )
    try:
        from zlib_ng import zlib_ng

        for level in (1, 2):
            measure(
                f"  same rows, zlib-ng level {level} (IDAT only)",
                lambda r, lv=level: zlib_ng.compress(r, lv),
                rows,
            )
    except ImportError:
        table.append(("  zlib-ng: not installed (pip install zlib-ng)", float("nan"), float("nan")))
    measure("  same rows, zlib level 1 (IDAT only)", lambda r: zlib.compress(r, 1), rows)
    return table, floor


#: Runs ``argv[1:]`` and prints its peak RSS (kB) and exit status. A small process of
#: its own, because a child's peak RSS on Linux starts from the RSS of the process
#: that forked it, which for this benchmark is hundreds of megabytes of frames.
_WRAPPER = """
import os, subprocess, sys
proc = subprocess.Popen(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
_, status, usage = os.wait4(proc.pid, 0)
print(usage.ru_maxrss, os.waitstatus_to_exitcode(status))
"""


def child_peak_rss(args: list[str]) -> tuple[float, float]:
    """(peak RSS in MB, wall seconds) of a fresh ``python -m inbetween_cli ARGS``."""
    start = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-c", _WRAPPER, sys.executable, "-m", "inbetween_cli", *args],
        check=True,
        capture_output=True,
        text=True,
    )
    seconds = time.perf_counter() - start
    rss, code = (int(x) for x in done.stdout.split())
    if code not in (0, 1):
        raise RuntimeError(f"inbetween {' '.join(args)} exited {code}")
    return rss / 1024, seconds


def memory(case: Case, counts: tuple[int, int], fmt: str, work: str) -> list[tuple[int, float, float]]:
    out = []
    for count in counts:
        path = os.path.join(work, f"{case.name}-{count}.json")
        with open(path, "w", encoding="utf-8") as fh:
            json.dump(case.data(frames=count), fh)
        folder = os.path.join(work, f"out-{case.name}-{count}-{fmt}")
        rss, seconds = child_peak_rss([path, "-o", folder, "--format", fmt, "-q", "--jobs", "1"])
        shutil.rmtree(folder, ignore_errors=True)
        out.append((count, rss, seconds))
    return out


def startup(repeat: int) -> float:
    exe = shutil.which("inbetween", path=os.path.dirname(sys.executable)) or "inbetween"
    return best(lambda: subprocess.run([exe, "--help"], check=True, stdout=subprocess.DEVNULL), repeat)


#: Targets of issue 15: 2 Dask workers against 1 on the film case (PNG).
DASK_RATIO = 1.7


def dask_workers(film: Case, repeat: int) -> tuple[float, float] | None:
    """Best times of the film case (PNG) on a LocalCluster of 1 and of 2 worker processes, in turns.

    ``None`` without the dask extra. Each cluster is started once, before the
    timing; the scene is scattered in every render, as in ``--executor dask``.
    """
    try:
        from distributed import LocalCluster
    except ImportError:
        return None
    from inbetween_cli.executors import DaskExecutor

    scene = film.scene()
    rig = compile_scene(scene)
    job = pipeline.plan(scene, formats=("png",))
    options = {
        "threads_per_worker": 1,
        "processes": True,
        "host": "127.0.0.1",
        "dashboard_address": "127.0.0.1:0",
    }
    with LocalCluster(n_workers=1, **options) as one, LocalCluster(n_workers=2, **options) as two:
        executors = [DaskExecutor.connect(c.scheduler_address) for c in (one, two)]
        try:

            def on(executor: DaskExecutor) -> Callable[[], None]:
                def once() -> None:
                    folder = tempfile.mkdtemp(prefix="inbetween-bench-")
                    try:
                        pipeline.render(scene, folder, job, rig=rig, executor=executor)
                    finally:
                        shutil.rmtree(folder, ignore_errors=True)

                return once

            on(executors[1])()  # warm: the workers import the renderer
            on(executors[0])()
            return side_by_side(on(executors[0]), on(executors[1]), repeat)
        finally:
            for executor in executors:
                executor.close()


def samples_commands(repeat: int) -> tuple[float, float, int]:
    """Best times of rendering every sample: one ``inbetween`` command for all, one command each (SVG)."""
    return many_scenes.commands(repeat, jobs=1, frames=None, fmt="svg")


#: Target of issue 8: a YAML scene loads in at most this many times the JSON time.
YAML_RATIO = 1.5


def yaml_vs_json(repeat: int) -> tuple[float, float, float, float]:
    """Best times of the film-case scene (200 curves × 96 CVs × 5 keys, about 2 MB) as YAML
    and as JSON: through ``inbetween validate -q`` (a fresh process) and through ``load_scene``.
    """
    import yaml

    from inbetween_cli.scene.load import load_scene

    class Dumper(yaml.SafeDumper):
        pass

    def flow_lists(dumper: yaml.SafeDumper, value: list[Any]) -> yaml.Node:
        flow = all(not isinstance(v, dict) for v in value)  # cvs: [[x, y], ...] as users write
        return dumper.represent_sequence("tag:yaml.org,2002:seq", value, flow_style=flow)

    Dumper.add_representer(list, flow_lists)
    data = stress_scene(n=200, k=96, m=5)
    work = tempfile.mkdtemp(prefix="inbetween-bench-")
    try:
        as_yaml, as_json = os.path.join(work, "film.yaml"), os.path.join(work, "film.json")
        with open(as_yaml, "w", encoding="utf-8") as fh:
            fh.write(yaml.dump(data, Dumper=Dumper, sort_keys=False, width=1 << 30))
        with open(as_json, "w", encoding="utf-8") as fh:
            json.dump(data, fh)
        command = [sys.executable, "-m", "inbetween_cli", "validate", "-q"]

        def validate(path: str) -> Callable[[], None]:
            return lambda: subprocess.run([*command, path], check=True, capture_output=True)

        cli_yaml, cli_json = side_by_side(validate(as_yaml), validate(as_json), repeat)
        load_yaml, load_json = side_by_side(lambda: load_scene(as_yaml), lambda: load_scene(as_json), repeat)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return cli_yaml, cli_json, load_yaml, load_json


def verdict(ok: bool) -> str:
    return "PASS" if ok else "FAIL"


def _film_job(scene: Scene) -> tuple[np.ndarray, np.ndarray]:
    """The frame numbers and drawing times of the film case (its first 12 frames)."""
    job = pipeline.plan(scene)
    return job.frames[:12], job.times[:12]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m bench", description="inbetween performance figures")
    parser.add_argument("--quick", action="store_true", help="fewer frames and repetitions (about a minute)")
    args = parser.parse_args(argv)
    quick = args.quick
    repeat = 2 if quick else 3
    film = Case("film", 200, 1920, 1080, 12 if quick else 48)
    small = Case("small", 20, 640, 360, 48)
    tiny = Case("tiny", 5, 160, 120, 48)
    began = time.perf_counter()
    print(f"inbetween benchmark{' (--quick)' if quick else ''}: {load()}")
    print(f"python {sys.version.split()[0]}, numpy {np.__version__}; times are the best of {repeat} runs\n")

    fps: dict[tuple[str, str], float] = {}
    for case in (film, small):
        scene = case.scene()
        n = case.frames
        print(
            f"== {case.name}: {case.n} curves × 32 CVs, 5 TCB keys, {n} frames at {case.width}×{case.height}"
        )
        # ours and the floor in turns, on the same frames, so both see the same load
        ours, floor_all = side_by_side(renderer(scene, ("png",), 1), pillow_floor(scene), repeat)
        fps[case.name, "PNG only"] = n / ours
        for label, formats in (("SVG only", ("svg",)), ("PNG only", ("png",)), ("SVG + PNG", ("svg", "png"))):
            if (case.name, label) not in fps:
                fps[case.name, label] = n / render_time(scene, formats, 1, repeat)
            rate = fps[case.name, label]
            print(f"  {label:<10} {rate:8.1f} frames/s  ({1000 / rate:6.2f} ms/frame, one process)")
        if case is film:
            where = tempfile.gettempdir()
            print(
                f"  fsync of the files (folder {where}, {file_system(where)}; tmpfs makes it free: "
                "set TMPDIR to a folder on a disk), in turns:"
            )
            for label, formats in (("SVG only", ("svg",)), ("PNG only", ("png",))):
                flush = flushing(scene, formats, repeat)
                shown = ", ".join(f"{mode} {1000 * w / n:.2f}" for mode, (w, _) in flush.items())
                print(
                    f"    {label:<10} ms/frame, fsync {shown}: "
                    f"background {flush['critical path'][0] / flush['background'][0]:.2f}× faster"
                )
                waits = ", ".join(f"{mode} {1000 * t / n:.2f}" for mode, (_, t) in flush.items())
                print(f"    {'':<10} of which writing (the render's own time in writes), ms/frame: {waits}")
        parts = split(scene, repeat)
        print("  split of a frame's time (each function timed alone on the same frames):")
        for name, seconds in parts.items():
            print(f"    {name:<34} {seconds * 1000:7.2f} ms")
        png_frame, floor = ours / n, floor_all / n
        stages = ("frames (FrameBuilder.frames)", "draw (png.raster)", "encode (png.encode)")
        rest = png_frame - sum(parts[k] for k in (*stages, "write (write_atomic + SHA-256)"))
        print(f"    {'rest of a PNG render (manifest, ...)':<34} {rest * 1000:7.2f} ms")
        count = 8 if quick else 16
        table, _ = encoders(scene, count, repeat)
        print(f"  PNG encoders on the same {count} drawn frames:")
        print(f"    {'encoder':<48} {'ms/frame':>9} {'MB/frame':>9}")
        for name, ms, mb in table:
            print(f"    {name:<48} {ms:9.2f} {mb:9.3f}")
        ratio = png_frame / floor
        fps[case.name, "floor ratio"] = ratio
        print(
            f"  our whole PNG frame {png_frame * 1000:.1f} ms vs the floor (Pillow compress_level=1 alone, "
            f"measured in turns with it) {floor * 1000:.1f} ms: ratio {ratio:.2f}"
        )
        share = parts["detect (pipeline.check)"] / png_frame
        fps[case.name, "detect share"] = share
        print(
            f"  constraint detection adds {share * 100:.1f} % to a PNG render ({case.n // 2} attachments)\n"
        )

    film_scene = film.scene()
    one, two = side_by_side(renderer(film_scene, ("png",), 1), renderer(film_scene, ("png",), 2), repeat)
    fps["film", "PNG 1"], fps["film", "PNG 2"] = film.frames / one, film.frames / two
    png_one = min(fps["film", "PNG 1"], fps["film", "PNG only"])  # the lower of the two measurements
    print(
        f"== workers, film case PNG, in turns: --jobs 1 {film.frames / one:.1f} frames/s, --jobs 2 {film.frames / two:.1f}"
    )
    print(f"  speed-up of 2 workers over 1: {one / two:.2f}×\n")
    on_dask = dask_workers(film, repeat)
    if on_dask is None:
        print("== Dask workers: skipped (pip install 'inbetween[dask]')\n")
    else:
        d1, d2 = on_dask
        fps["film", "dask ratio"] = d1 / d2
        print(
            f"== Dask LocalCluster, film case PNG, in turns: 1 worker {film.frames / d1:.1f} frames/s, "
            f"2 workers {film.frames / d2:.1f}"
        )
        print(f"  speed-up of 2 Dask workers over 1: {d1 / d2:.2f}×\n")
    together, each, count = samples_commands(repeat)
    print(
        f"== the {count} samples (SVG), in turns: one command {together:.2f} s, {count} commands {each:.2f} s"
    )
    print(f"  one command for all: {each / together:.2f}× faster\n")
    many_scenes.report(
        repeat
    )  # --jobs 2: one command against one per scene; one pool against a pool per scene
    film_frames = list(FrameBuilder(film_scene, compile_scene(film_scene)).frames(*_film_job(film_scene)))
    print("== rasterisers on the film case (png.raster alone, one thread, in turns)")
    from inbetween_cli.render import raster

    names = raster.available()
    times = {}
    for name in names:
        times[name] = best(lambda name=name: [png.raster(f, name) for f in film_frames], repeat) / len(
            film_frames
        )
        print(f"  {name:<10} {times[name] * 1000:7.2f} ms/frame")
    if "blend2d" in times:
        print(
            f"  aggdraw / blend2d: {times['aggdraw'] / times['blend2d']:.2f}× (default: {raster.default()})\n"
        )
    else:
        print("  blend2d not installed (pip install 'inbetween[fast]'): aggdraw only\n")

    work = tempfile.mkdtemp(prefix="inbetween-bench-")
    try:
        counts = (240, 960) if quick else (240, 2400)
        print(
            f"== peak RSS of a fresh `inbetween` process, {counts[0]} vs {counts[1]} frames (scene load included)"
        )
        growth = []
        for case, fmt, why in (
            (film, "svg", "film case, SVG (PNG at 1080p would take minutes)"),
            (small, "png", "small case, PNG"),
            (tiny, "gif", "tiny case (160×120), GIF only (animation.gif streamed)"),
        ):
            rows = memory(case, counts, fmt, work)
            (n0, r0, s0), (n1, r1, s1) = rows
            growth.append((r1 - r0) / r0)
            print(
                f"  {why}: {n0} frames {r0:.1f} MB ({s0:.1f} s), {n1} frames {r1:.1f} MB ({s1:.1f} s): "
                f"{(r1 - r0) / r0 * 100:+.1f} %, ratio {r1 / r0:.2f}"
            )
    finally:
        shutil.rmtree(work, ignore_errors=True)
    cli_yaml, cli_json, load_yaml, load_json = yaml_vs_json(repeat)
    print("== film-case scene (200 curves × 96 CVs × 5 keys) as YAML vs as JSON, in turns")
    print(
        f"  `inbetween validate -q`: YAML {cli_yaml:.2f} s, JSON {cli_json:.2f} s: {cli_yaml / cli_json:.2f}×"
    )
    print(f"  load_scene: YAML {load_yaml:.2f} s, JSON {load_json:.2f} s: {load_yaml / load_json:.2f}×")
    help_time = startup(5)
    print(f"\n== start-up: `inbetween --help` {help_time * 1000:.0f} ms (best of 5)\n")

    print("== targets (film case, this machine)")
    checks = [
        (
            f"PNG 1920×1080, one process ≥ {PNG_FPS_1:g} frames/s",
            png_one,
            png_one >= PNG_FPS_1,
        ),
        (
            f"PNG 1920×1080, two processes ≥ {PNG_FPS_2:g} frames/s",
            fps["film", "PNG 2"],
            fps["film", "PNG 2"] >= PNG_FPS_2,
        ),
        (
            f"PNG per-frame time ≤ {FLOOR_RATIO:g}× the floor, one process",
            fps["film", "floor ratio"],
            fps["film", "floor ratio"] <= FLOOR_RATIO,
        ),
        (
            f"SVG only, one process ≥ {SVG_FPS:g} frames/s",
            fps["film", "SVG only"],
            fps["film", "SVG only"] >= SVG_FPS,
        ),
        (
            f"constraint detection ≤ {DETECT_SHARE * 100:g} % of a PNG render",
            fps["film", "detect share"] * 100,
            fps["film", "detect share"] <= DETECT_SHARE,
        ),
        (
            f"peak RSS, {counts[1]} frames within {RSS_GROWTH * 100:g} % of {counts[0]} (film, SVG)",
            growth[0] * 100,
            growth[0] <= RSS_GROWTH,
        ),
        (
            f"peak RSS, {counts[1]} frames within {RSS_GROWTH * 100:g} % of {counts[0]} (small, PNG)",
            growth[1] * 100,
            growth[1] <= RSS_GROWTH,
        ),
        (
            f"peak RSS, {counts[1]} frames within {RSS_GROWTH * 100:g} % of {counts[0]} (tiny, GIF)",
            growth[2] * 100,
            growth[2] <= RSS_GROWTH,
        ),
        (f"`inbetween --help` < {HELP_SECONDS:g} s", help_time, help_time < HELP_SECONDS),
        (
            f"YAML scene load ≤ {YAML_RATIO:g}× JSON, `inbetween validate`",
            cli_yaml / cli_json,
            cli_yaml / cli_json <= YAML_RATIO,
        ),
        (
            f"YAML scene load ≤ {YAML_RATIO:g}× JSON, load_scene",
            load_yaml / load_json,
            load_yaml / load_json <= YAML_RATIO,
        ),
    ]
    if ("film", "dask ratio") in fps:
        checks.append(
            (
                f"2 Dask workers ≥ {DASK_RATIO:g}× 1 worker (film, PNG)",
                fps["film", "dask ratio"],
                fps["film", "dask ratio"] >= DASK_RATIO,
            )
        )
    for name, value, ok in checks:
        print(f"  {verdict(ok)}  {name:<60} measured {value:.3g}")
    print(f"\n{load()}; the run took {time.perf_counter() - began:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
