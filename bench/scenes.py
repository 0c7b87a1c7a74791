"""Many scenes in one command (``inbetween SCENE... -o DIR``): what sharing the workers gains.

Two rows, each measured side by side in one run (best of a few repetitions, in turns):

- :func:`commands`: every sample of ``samples/`` through ``inbetween`` with ``--jobs 2``
  (their first 24 frames, SVG and PNG, the default formats), as one command for all against one command per
  scene (Python's start-up, the imports and a pool of worker processes per scene);
- :func:`pools`: the same scenes rendered in this process through
  :func:`inbetween_cli.pipeline.render` with two workers: a pool of two processes made
  for each scene (one render after another, as a command per scene does), one pool kept
  for every scene but the renders one after another (the workers wait at each scene's
  end), and one pool with the renders overlapping (:meth:`~inbetween_cli.executors.LocalExecutor.in_turn`,
  what ``inbetween SCENE... -o DIR`` does). Run on the samples and on a batch of
  mid-sized stress scenes (3 blocks of 8 frames each, so a scene's end is a large share).

``python -m bench.scenes [--quick]`` prints these rows alone; ``make bench`` prints them too.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from typing import Any

from bench.stress import stress_scene
from inbetween_cli import pipeline
from inbetween_cli.executors import LocalExecutor
from inbetween_cli.scene.load import read_scene
from inbetween_cli.scene.model import Scene
from inbetween_cli.timeline import compile_scene

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
JOBS = 2
#: Frames rendered of each scene (3 blocks of 8: a scene's end is a fair share of its time).
FRAMES = 24


def sample_paths() -> list[str]:
    """Every scene file of ``samples/``, sorted."""
    folder = os.path.join(ROOT, "samples")
    return sorted(os.path.join(folder, n) for n in os.listdir(folder) if n.endswith((".yaml", ".json")))


def side_by_side(fns: list[Callable[[], object]], repeat: int) -> list[float]:
    """Best wall time of each of ``fns``, run in turns so all see the same load."""
    times: list[list[float]] = [[] for _ in fns]
    for _ in range(repeat):
        for fn, out in zip(fns, times, strict=True):
            start = time.perf_counter()
            fn()
            out.append(time.perf_counter() - start)
    return [min(t) for t in times]


def commands(
    repeat: int, jobs: int = JOBS, frames: int | None = FRAMES, fmt: str | None = None
) -> tuple[float, float, int]:
    """Best times of every sample through ``inbetween --jobs N``: one command, one per scene.

    ``frames``: each scene's first that many frames (``None``: all); ``fmt``: ``--format``
    (``None``: the default).
    """
    scenes = sample_paths()
    exe = shutil.which("inbetween", path=os.path.dirname(sys.executable)) or "inbetween"

    def run(args: list[str]) -> None:
        more = ["-q", "--jobs", str(jobs), "--force"]
        more += ["--frames", f"0:{frames - 1}"] if frames is not None else []
        more += ["--format", fmt] if fmt is not None else []
        done = subprocess.run([exe, *args, *more], capture_output=True)
        if done.returncode not in (0, 1):
            raise RuntimeError(f"inbetween {' '.join(args)} exited {done.returncode}: {done.stderr!r}")

    def together() -> None:
        folder = tempfile.mkdtemp(prefix="inbetween-bench-")
        try:
            run([*scenes, "-o", folder])
        finally:
            shutil.rmtree(folder, ignore_errors=True)

    def each() -> None:
        folder = tempfile.mkdtemp(prefix="inbetween-bench-")
        try:
            for scene in scenes:
                run([scene, "-o", os.path.join(folder, os.path.splitext(os.path.basename(scene))[0])])
        finally:
            shutil.rmtree(folder, ignore_errors=True)

    one, many = side_by_side([together, each], repeat)
    return one, many, len(scenes)


def _jobs(scenes: list[Scene], frames: int) -> list[tuple[Scene, Any, Any]]:
    out = []
    for s in scenes:
        first = s.timing.frames[0]
        out.append((s, pipeline.plan(s, first, first + frames - 1), compile_scene(s)))
    return out


def pools(
    scenes: list[Scene], repeat: int, jobs: int = JOBS, frames: int = FRAMES
) -> tuple[float, float, float]:
    """Best times of rendering the first ``frames`` of ``scenes`` with ``jobs`` workers.

    A pool per scene, one pool for all (renders one after another), one pool with the
    renders overlapping.
    """
    planned = _jobs(scenes, frames)

    def into_fresh(body: Callable[[str], None]) -> Callable[[], None]:
        def once() -> None:
            folder = tempfile.mkdtemp(prefix="inbetween-bench-")
            try:
                body(folder)
            finally:
                shutil.rmtree(folder, ignore_errors=True)

        return once

    def per_scene(folder: str) -> None:
        for i, (scene, job, rig) in enumerate(planned):
            pipeline.render(scene, os.path.join(folder, str(i)), job, rig=rig, jobs=jobs)

    def shared(overlap: bool) -> Callable[[str], None]:
        def body(folder: str) -> None:
            executor = LocalExecutor(jobs, pipeline.start_method(), shared=True)
            try:
                tasks = [
                    lambda i=i, s=s, j=j, r=r: pipeline.render(
                        s, os.path.join(folder, str(i)), j, rig=r, executor=executor
                    )
                    for i, (s, j, r) in enumerate(planned)
                ]
                if overlap:
                    for _, failure in executor.in_turn(tasks):
                        if failure is not None:
                            raise failure
                else:
                    for task in tasks:
                        task()
            finally:
                executor.close()

        return body

    a, b, c = side_by_side(
        [into_fresh(per_scene), into_fresh(shared(False)), into_fresh(shared(True))], repeat
    )
    return a, b, c


def batch(count: int) -> list[Scene]:
    """``count`` stress scenes of 20 curves at 640×360, 24 frames each (3 blocks of 8), seeds apart."""
    return [
        Scene.model_validate(stress_scene(n=20, width=640, height=360, frames=24, seed=1989 + i))
        for i in range(count)
    ]


def report(repeat: int) -> dict[str, float]:
    """Measure and print the rows; their ratios by name (for the targets' lines)."""
    out: dict[str, float] = {}
    one, many, count = commands(repeat)
    out["one command"] = many / one
    print(
        f"== the {count} samples (frames 0-{FRAMES - 1}, SVG + PNG, --jobs {JOBS}), in turns: "
        f"one command {one:.2f} s, "
        f"{count} commands {many:.2f} s: one command {many / one:.2f}× faster"
    )
    samples = [read_scene(p).scene for p in sample_paths()]
    for label, scenes in ((f"the {count} samples", samples), ("6 stress scenes at 640×360", batch(6))):
        per, kept, turns = pools(scenes, repeat)
        out[f"{label}: overlap"] = per / turns
        print(
            f"== {label} (frames 0-{FRAMES - 1}) in one process, {JOBS} workers, in turns: a pool per scene {per:.2f} s, "
            f"one pool {kept:.2f} s ({per / kept:.2f}×), one pool with the scenes overlapping "
            f"{turns:.2f} s ({per / turns:.2f}×)"
        )
    print()
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m bench.scenes", description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repetitions")
    args = parser.parse_args(argv)
    one, five, _ = os.getloadavg()
    print(f"load average {one:.2f} (1 min), {five:.2f} (5 min) on {os.cpu_count()} cores")
    report(2 if args.quick else 3)
    one, five, _ = os.getloadavg()
    print(f"load average {one:.2f} (1 min), {five:.2f} (5 min) on {os.cpu_count()} cores")
    return 0


if __name__ == "__main__":
    sys.exit(main())
