"""The render job: frames in blocks, each built, drawn and written, in frame order.

No printing here: progress goes to a callback, problems raise
:class:`~inbetween_cli.errors.InbetweenError`.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .constraints.check import Checker, ConstraintResult
from .constraints.parts import expand
from .output import ensure_dir, write_atomic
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
        checker = Checker(rig, job.frames, job.times, samples)
        results = [checker.check(spec) for spec in expand(scene)]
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


def write_report(out_dir: str, report: Report) -> list[str]:
    """Write ``report.json`` and ``report.md``; returns their names."""
    ensure_dir(out_dir)
    write_atomic(os.path.join(out_dir, "report.json"), to_json(report).encode("utf-8"))
    write_atomic(os.path.join(out_dir, "report.md"), to_markdown(report).encode("utf-8"))
    return ["report.json", "report.md"]


def render(
    scene: Scene,
    out_dir: str,
    job: RenderPlan,
    progress: Callable[[int], None] | None = None,
    markers: dict[int, tuple[Marker, ...]] | None = None,
    rig: Rig | None = None,
) -> list[str]:
    """Render ``job`` into ``out_dir``; returns the names of the files written."""
    builder = FrameBuilder(scene, rig or compile_scene(scene))
    ensure_dir(out_dir)
    written: list[str] = []
    for start in range(0, job.frames.shape[0], BLOCK):
        block = slice(start, start + BLOCK)
        for frame in builder.frames(job.frames[block], job.times[block]):
            if markers:
                frame = dataclasses.replace(frame, markers=markers.get(frame.number, ()))
            for fmt in job.formats:
                name = frame_name(frame.number, fmt)
                write_atomic(os.path.join(out_dir, name), encode(frame, fmt))
                written.append(name)
            if progress:
                progress(1)
    return written
