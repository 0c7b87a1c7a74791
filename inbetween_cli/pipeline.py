"""The render job: frames in blocks, each built, drawn and written, in frame order.

No printing here: progress goes to a callback, problems raise
:class:`~inbetween_cli.errors.InbetweenError`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from . import __version__
from .constraints.check import Checker, ConstraintResult
from .constraints.parts import expand
from .outdir import OutputDir, sha256
from .render.build import FrameBuilder
from .render.frame import Frame, Marker
from .report import Report, build_report, to_json, to_markdown
from .scene.model import Scene
from .timeline import Rig, compile_scene, drawing_times, frame_numbers

FORMATS = ("svg", "png")
#: Frames interpolated per matrix product.
BLOCK = 64


def frame_name(number: int, fmt: str) -> str:
    """``frame_0007.svg``; negative frames are ``frame_-0007.svg``."""
    return f"frame_{number:04d}.{fmt}" if number >= 0 else f"frame_-{-number:04d}.{fmt}"


@dataclass(frozen=True)
class RenderPlan:
    """What to render: frame numbers, drawing times and formats."""

    frames: np.ndarray
    times: np.ndarray
    formats: tuple[str, ...]


def plan(
    scene: Scene, first: int | None = None, last: int | None = None, formats: tuple[str, ...] = FORMATS
) -> RenderPlan:
    """Frames ``first..last`` of the scene's range (inclusive) in ``formats``."""
    frames = frame_numbers(scene.timing, first, last)
    return RenderPlan(frames, drawing_times(scene.timing, frames), formats)


def encode(frame: Frame, fmt: str) -> bytes:
    """File bytes of ``frame`` in ``fmt``."""
    if fmt == "svg":
        from .render.svg import to_svg

        return to_svg(frame).encode("utf-8")
    from .render.png import to_png

    return to_png(frame)


#: Extra times measured between consecutive drawings, by default.
SAMPLES = 3


@dataclass(frozen=True)
class Checked:
    """Constraint results of a job and the report built from them."""

    results: list[ConstraintResult]
    report: Report


def check(
    scene: Scene, scene_name: str, job: RenderPlan, samples: int = SAMPLES, rig: Rig | None = None
) -> Checked:
    """Run the checker and detection over the job's frames (and samples between)."""
    rig = rig or compile_scene(scene)
    results: list[ConstraintResult] = []
    if job.frames.shape[0] and scene.constraints:
        every = drawing_times(scene.timing, frame_numbers(scene.timing))
        checker = Checker(rig, job.frames, job.times, samples, scene_times=every)
        results = checker.check_many(expand(scene))
    first = int(job.frames[0]) if job.frames.shape[0] else scene.timing.frames[0]
    last = int(job.frames[-1]) if job.frames.shape[0] else scene.timing.frames[1]
    return Checked(results, build_report(scene_name, (first, last), samples, results))


def overlay_markers(results: list[ConstraintResult], job: RenderPlan) -> dict[int, tuple[Marker, ...]]:
    """Constraint points of every frame: green when within tolerance, red when not."""
    out: dict[int, list[Marker]] = {int(f): [] for f in job.frames}
    for r in results:
        for p in r.parts:
            if p.positions is None:
                continue
            for i, f in enumerate(job.frames):
                x, y = p.positions[i]
                ok = bool(p.frame_residuals[i] <= p.tolerance)
                out[int(f)].append(Marker(float(x), float(y), ok, f"{r.name}: {p.label}"))
    return {f: tuple(m) for f, m in out.items()}


def scene_hash(scene: Scene) -> str:
    """Hash of everything a frame is made from: the scene's content and the tool version."""
    return sha256(f"inbetween {__version__}\n{scene.model_dump_json()}".encode())


@dataclass(frozen=True)
class RenderResult:
    """Names of the files written and of those skipped as up to date (``resume``)."""

    written: list[str]
    skipped: list[str]


def render(
    scene: Scene,
    out_dir: str,
    job: RenderPlan,
    progress: Callable[[int], None] | None = None,
    markers: dict[int, tuple[Marker, ...]] | None = None,
    rig: Rig | None = None,
    report: Report | None = None,
    force: bool = False,
    resume: bool = False,
) -> RenderResult:
    """Render ``job`` (and ``report``) into ``out_dir`` under its manifest and lock.

    Raises
    ------
    RenderError
        Foreign files in the way (without ``force``), another render running, or a
        write that fails; files finished before the failure stay.
    """
    builder = FrameBuilder(scene, rig or compile_scene(scene))
    key = scene_hash(scene)
    overlay = "overlay" if markers else "plain"

    def inputs(name: str) -> str:
        return sha256(f"{key}\n{name}\n{overlay}".encode())

    written: list[str] = []
    skipped: list[str] = []
    with OutputDir(out_dir, key, force) as out:
        todo: list[int] = []
        for i, number in enumerate(job.frames):
            names = [frame_name(int(number), fmt) for fmt in job.formats]
            if resume and all(out.up_to_date(n, inputs(n)) for n in names):
                skipped += names
            else:
                todo.append(i)
        report_files = []
        if report is not None:
            report_files = [
                ("report.json", to_json(report).encode("utf-8")),
                ("report.md", to_markdown(report).encode("utf-8")),
            ]
        out.claim(
            [frame_name(int(job.frames[i]), fmt) for i in todo for fmt in job.formats]
            + [n for n, _ in report_files]
        )
        if progress and skipped:
            progress(len(job.frames) - len(todo))
        index = np.array(todo, dtype=np.int64)
        for start in range(0, index.shape[0], BLOCK):
            block = index[start : start + BLOCK]
            out.pending(
                [
                    (frame_name(int(job.frames[i]), fmt), inputs(frame_name(int(job.frames[i]), fmt)))
                    for i in block
                    for fmt in job.formats
                ]
            )
            for frame in builder.frames(job.frames[block], job.times[block]):
                if markers:
                    frame = dataclasses.replace(frame, markers=markers.get(frame.number, ()))
                for fmt in job.formats:
                    name = frame_name(frame.number, fmt)
                    out.write(name, encode(frame, fmt), inputs(name))
                    written.append(name)
                if progress:
                    progress(1)
            out.flush()
        for name, data in report_files:
            out.write(name, data, inputs(name))
            written.append(name)
    return RenderResult(written, skipped)
