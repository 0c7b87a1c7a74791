"""The render job: frames in blocks, each built, drawn and written, in frame order.

No printing here: progress goes to a callback, problems raise
:class:`~inbetween_cli.errors.InbetweenError`.
"""

from __future__ import annotations

import multiprocessing
import os
import re
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from . import __version__
from .anim.feed import ANIMATED as ANIMATED_FORMATS
from .anim.feed import AnimationFeed, constraint_series, file_name
from .constraints.check import Checker, ConstraintResult
from .constraints.parts import expand
from .errors import RenderError
from .executors import Executor, LocalExecutor
from .limits import DEFAULT, LimitExceeded, Limits, exceeded
from .outfolder.atomic import Batch, ensure_dir
from .outfolder.manifest import OutputFolder, file_sha256, sha256
from .render.build import FrameBuilder
from .render.frame import Frame, Marker
from .render.overlay import Overlay, plan_overlay
from .report import Report, build_report, to_json, to_markdown
from .review.onion import onion_frames
from .scene.model import Scene
from .timeline import Rig, compile_scene, drawing_times, frame_numbers

#: Still formats: one file per frame, ``frame_NNNN.svg`` / ``.png`` (the default).
FORMATS = ("svg", "png")
#: Animated formats: one file per render (:mod:`~inbetween_cli.anim.feed`).
ANIMATED = ANIMATED_FORMATS
#: Every format ``--format`` takes.
ALL_FORMATS = FORMATS + ANIMATED
#: Formats drawn into pixels (the ``pixels`` limit applies to them).
RASTER_FORMATS = ("png", "gif", "apng", "mp4")
#: Subfolder of the review frames with the constraint overlay (``--overlay``).
OVERLAY_DIR = "overlay"
#: Subfolder of the review frames with the onion skin (``--onion N``).
ONION_DIR = "onion"
#: Frames interpolated per matrix product.
BLOCK = 64


def frame_name(number: int, fmt: str) -> str:
    """``frame_0007.svg``; negative frames are ``frame_-0007.svg``."""
    return f"frame_{number:04d}.{fmt}" if number >= 0 else f"frame_-{-number:04d}.{fmt}"


@dataclass(frozen=True)
class RenderPlan:
    """What to render: frame numbers, drawing times and formats (still and animated)."""

    frames: np.ndarray
    times: np.ndarray
    formats: tuple[str, ...]
    shard: tuple[int, int] | None = None

    @property
    def stills(self) -> tuple[str, ...]:
        """The still formats among :attr:`formats`: one file per frame."""
        return tuple(f for f in self.formats if f in FORMATS)

    @property
    def animated(self) -> tuple[str, ...]:
        """The animated formats among :attr:`formats`: one file for the job."""
        return tuple(f for f in self.formats if f in ANIMATED)


def shard_slice(count: int, shard: tuple[int, int]) -> slice:
    """Frames of shard ``K`` of ``N`` (1-based) among ``count``: contiguous blocks.

    Shard ``K`` gets ``[⌊(K-1)·count/N⌋, ⌊K·count/N⌋)``: the blocks tile the frames in
    order, differ in size by at most one frame, and need no coordination.
    """
    k, n = shard
    return slice((k - 1) * count // n, k * count // n)


def check_limits(scene: Scene, selected: int, frames: int, formats: tuple[str, ...], limits: Limits) -> None:
    """Refuse a job over ``limits``: ``selected`` frames asked for, ``frames`` of them in this job.

    Raises
    ------
    LimitExceeded
        More frames than ``limits.frames`` selected, a frame of more pixels than
        ``limits.pixels`` (only when ``formats`` holds a raster format: png, gif,
        apng, mp4), or more CV evaluations
        (``frames`` × CVs of one frame) than ``limits.work``.
    """
    if selected > limits.frames:
        raise LimitExceeded(exceeded("frames", selected, limits.frames, "frames"))
    pixels = scene.canvas.width * scene.canvas.height
    drawn = [f for f in RASTER_FORMATS if f in formats]
    if drawn and pixels > limits.pixels:
        what = f"pixels in a {drawn[0].upper()} frame ({scene.canvas.width:,} × {scene.canvas.height:,})"
        raise LimitExceeded(exceeded(what, pixels, limits.pixels, "pixels"))
    cvs = sum(len(c.keys[0].cvs) for c in scene.curves.values())
    if frames * cvs > limits.work:
        what = f"CV evaluations ({frames:,} frames × {cvs:,} CVs)"
        raise LimitExceeded(exceeded(what, frames * cvs, limits.work, "work"))


def plan(
    scene: Scene,
    first: int | None = None,
    last: int | None = None,
    formats: tuple[str, ...] = FORMATS,
    shard: tuple[int, int] | None = None,
    limits: Limits = DEFAULT,
) -> RenderPlan:
    """Frames ``first..last`` of the scene's range (inclusive) in ``formats``, or one shard of them.

    ``formats`` is ``()`` for a job that only measures (``validate``). The resource
    limits are enforced here, before any array of frames is made, so every caller of
    the render gets them.

    Raises
    ------
    LimitExceeded
        The job asks for more than ``limits`` allow (see :func:`check_limits`).
    RenderError
        ``shard`` with an animated format: an animation needs every frame.
    """
    animated = [f for f in formats if f in ANIMATED]
    if shard is not None and animated:
        raise RenderError(
            f"--shard cannot write {', '.join(animated)}: an animation needs every frame; "
            "render the animated formats without --shard (or with --frames)"
        )
    lo, hi = scene.timing.frames
    lo = lo if first is None else max(lo, first)
    hi = hi if last is None else min(hi, last)
    selected = max(0, hi - lo + 1)
    count = selected
    if shard is not None:
        part = shard_slice(selected, shard)
        count = part.stop - part.start
    check_limits(scene, selected, count, formats, limits)
    frames = frame_numbers(scene.timing, first, last)
    if shard is not None:
        frames = frames[shard_slice(frames.shape[0], shard)]
    return RenderPlan(frames, drawing_times(scene.timing, frames), formats, shard)


def encode(frame: Frame, fmt: str) -> bytes:
    """File bytes of ``frame`` in ``fmt``."""
    if fmt == "svg":
        from .render.svg import to_svg

        return to_svg(frame).encode("utf-8")
    from .render.png import to_png

    return to_png(frame)


#: ``report.shard-2-of-3.json``: a shard's partial report, named so shards share a folder.
SHARD_REPORT = re.compile(r"report\.shard-([1-9][0-9]*)-of-([1-9][0-9]*)\.json")


def report_names(shard: tuple[int, int] | None) -> tuple[str, str]:
    """The report files of a job: ``report.json``/``.md``, or a shard's ``report.shard-K-of-N.*``.

    Each shard's partial report has its own name, so the shards of a job can be
    rendered one after another into one folder and merged from there.
    """
    if shard is None:
        return "report.json", "report.md"
    stem = f"report.shard-{shard[0]}-of-{shard[1]}"
    return f"{stem}.json", f"{stem}.md"


def find_reports(folder: str) -> list[str]:
    """The reports ``report merge`` reads from ``folder``: its shards' if any, else ``report.json``.

    Shard reports come in shard order (``N``, then ``K``). A folder holding shard
    reports and a ``report.json`` (their merge, written there) gives the shards'.

    Raises
    ------
    FileNotFoundError
        ``folder`` holds neither.
    """
    shards = []
    for name in os.listdir(folder):
        m = SHARD_REPORT.fullmatch(name)
        if m:
            shards.append((int(m[2]), int(m[1]), name))
    if shards:
        return [os.path.join(folder, name) for _, _, name in sorted(shards)]
    path = os.path.join(folder, "report.json")
    if not os.path.isfile(path):
        raise FileNotFoundError(f"{folder}: no report.json nor report.shard-K-of-N.json")
    return [path]


#: Extra times measured between consecutive drawings, by default.
SAMPLES = 3


@dataclass(frozen=True)
class Checked:
    """Constraint results of a job, the report built from them, and the rig to draw.

    ``rig`` is the compiled scene with ``--repair``'s corrections, when it made any
    (else the rig checked).
    """

    results: list[ConstraintResult]
    report: Report
    rig: Rig | None = None


def check(
    scene: Scene,
    scene_name: str,
    job: RenderPlan,
    samples: int = SAMPLES,
    rig: Rig | None = None,
    repair: bool = False,
) -> Checked:
    """Run the checker and detection over the job's frames (and samples between).

    With ``repair``, the violated parts are repaired over the scene's whole frame range
    (:mod:`~inbetween_cli.constraints.repair`) and checked again; :attr:`Checked.rig`
    is then the rig the frames must be drawn from.
    """
    rig = rig or compile_scene(scene)
    results: list[ConstraintResult] = []
    if job.frames.shape[0] and scene.constraints:
        numbers = frame_numbers(scene.timing)
        every = drawing_times(scene.timing, numbers)
        checker = Checker(rig, job.frames, job.times, samples, scene_times=every)
        if repair:
            results, repaired = checker.check_repaired(expand(scene), numbers, every)
            rig = repaired.rig
        else:
            results = checker.check_many(expand(scene))
    first = int(job.frames[0]) if job.frames.shape[0] else scene.timing.frames[0]
    last = int(job.frames[-1]) if job.frames.shape[0] else scene.timing.frames[1]
    shard = f"{job.shard[0]}/{job.shard[1]}" if job.shard else None
    report = build_report(
        scene_name,
        (first, last),
        samples,
        results,
        shard,
        fps=scene.timing.fps,
        scene_sha256=scene_hash(scene),
        canvas=(scene.canvas.width, scene.canvas.height),
    )
    return Checked(results, report, rig)


def overlay_name(number: int, fmt: str) -> str:
    """``overlay/frame_0007.svg``: the review frame of ``frame_0007.svg`` (``/`` on every system)."""
    return f"{OVERLAY_DIR}/{frame_name(number, fmt)}"


def onion_name(number: int, fmt: str) -> str:
    """``onion/frame_0007.svg``: frame 7 with its neighbouring drawings ghosted (``--onion``)."""
    return f"{ONION_DIR}/{frame_name(number, fmt)}"


def overlay_plan(scene: Scene, checked: Checked, job: RenderPlan, rig: Rig | None = None) -> Overlay:
    """The review overlay of ``job`` (see :mod:`~inbetween_cli.render.overlay`) from its checked results."""
    rig = rig or compile_scene(scene)
    parts = [p for spec in expand(scene) for p in spec.parts] if checked.results else []
    canvas = (scene.canvas.width, scene.canvas.height)
    return plan_overlay(parts, checked.results, rig, job.frames, job.times, canvas)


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
    # failing markers last, drawn on top: parts at the same point (attach: point and
    # tangent) must not hide a red marker under a green one
    return {f: tuple(sorted(m, key=lambda k: k.ok, reverse=True)) for f, m in out.items()}


def scene_hash(scene: Scene) -> str:
    """Hash of everything a frame is made from: the scene's content and the tool version."""
    return sha256(f"inbetween {__version__}\n{scene.model_dump_json()}".encode())


@dataclass(frozen=True)
class RenderResult:
    """Names of the files written and of those skipped as up to date (``resume``)."""

    written: list[str]
    skipped: list[str]


#: Frames per task handed to a worker process.
WORKER_BLOCK = 8
#: Seconds between manifest saves while rendering (and once at the end).
FLUSH_EVERY = 2.0


@dataclass(frozen=True)
class State:
    """What every block of a render needs (picklable, for worker processes).

    Attributes
    ----------
    builder : FrameBuilder
    job : RenderPlan
    overlay : Overlay or None
        Review frames into ``overlay/`` (``--overlay``).
    onion : int
        Drawings ghosted before and after each frame into ``onion/`` (``--onion``); 0: none.
    out_dir : str
    """

    builder: FrameBuilder
    job: RenderPlan
    overlay: Overlay | None
    onion: int
    out_dir: str


#: A block of frames: indices into the job, and names among theirs not to write (up to date).
Block = tuple[NDArray[np.int64], frozenset[str]]
#: A block's files: ``(name, sha256)`` of each, in the order written.
Done = list[tuple[str, str]]


def _trimmer() -> Callable[[int], int] | None:
    """The C library's ``malloc_trim`` (glibc), or ``None`` where it has none.

    Only Linux has glibc; elsewhere (and on musl) there is nothing to call. On Windows
    ``ctypes.CDLL(None)`` raises ``TypeError``; on macOS the C library has no
    ``malloc_trim``; a Python without ctypes raises ``ImportError``.
    """
    if not sys.platform.startswith("linux"):
        return None
    try:
        import ctypes

        trim: Callable[[int], int] = ctypes.CDLL(None).malloc_trim
        return trim
    except (ImportError, OSError, AttributeError, TypeError):
        return None


_TRIM: list[Callable[[int], int] | None] = []
#: Frames between two :func:`release_memory` calls.
TRIM_EVERY = 16


def release_memory() -> None:
    """Give the C heap's free pages back to the system (glibc ``malloc_trim``).

    Each frame allocates and frees buffers of a few sizes (the drawing, its bytes,
    the encoder's rows and output) in C, outside Python's allocator. glibc keeps
    the freed memory, and with these sizes interleaved its heap fragments: measured
    on 2,400 PNG frames at 640×360, the process grew by a fifth; trimming every
    :data:`TRIM_EVERY` frames halves that, for about half a millisecond a call.
    """
    if not _TRIM:
        _TRIM.append(_trimmer())
    trim = _TRIM[0]
    if trim is not None:
        trim(0)


def _block_files(state: State, task: Block) -> Iterator[tuple[str, bytes]]:
    """Build and encode the still files of ``task`` (indices into the job): ``(name, bytes)``.

    Each frame in the job's still formats; with an overlay its review frame too, as
    ``overlay/…``; with onion skin its onion frame, as ``onion/…``. Names in the task's
    set (up to date, ``resume``) are not made.
    """
    builder, job, overlay = state.builder, state.job, state.overlay
    block, skip = task
    stills = job.stills
    frames = builder.frames(job.frames[block], job.times[block])
    onions: Iterator[Frame] | None = None
    if state.onion and stills:
        timing = builder.scene.timing
        onions = onion_frames(builder, timing, job.frames[block], job.times[block], state.onion)
    indices = block.tolist()
    for i, frame in enumerate(frames):  # no zip: its reused tuple would keep the last frame alive
        index = indices[i]
        for fmt in stills:
            name = frame_name(frame.number, fmt)
            if name not in skip:
                yield name, encode(frame, fmt)
        if overlay is not None:
            names = [overlay_name(frame.number, fmt) for fmt in stills]
            if any(n not in skip for n in names):
                review = overlay.annotate(frame, index, float(job.times[index]), builder.rig)
                for name, fmt in zip(names, stills, strict=True):
                    if name not in skip:
                        yield name, encode(review, fmt)
        if onions is not None:
            ghosted = next(onions)
            for fmt in stills:
                name = onion_name(frame.number, fmt)
                if name not in skip:
                    yield name, encode(ghosted, fmt)
        if i % TRIM_EVERY == TRIM_EVERY - 1:
            release_memory()


def _write_files(out_dir: str, files: Iterator[tuple[str, bytes]] | list[tuple[str, bytes]]) -> Done:
    """Write ``files`` into ``out_dir``: ``(name, sha256)`` of each, once it is on the disk.

    Each file is written atomically and durably on a background thread
    (:class:`~inbetween_cli.outfolder.atomic.Batch`) while the next one is made, and
    the folders are flushed once at the end: the files returned are complete and
    durable, bytes and renames.

    Raises
    ------
    RenderError
        A write fails (disk full, no permission); its ``done`` holds the files
        written before it.
    """
    names: dict[str, str] = {}
    batch = Batch()
    try:
        with batch:
            for name, data in files:
                path = os.path.join(out_dir, *name.split("/"))
                names[path] = name
                batch.write(path, data)
    except RenderError as err:  # disk full, no permission: the files done so far are recorded
        err.done = [(names[p], digest) for p, digest in batch.done]  # type: ignore[attr-defined]  # read back with getattr by the caller
        raise
    return [(names[p], digest) for p, digest in batch.done]


def _render_block(state: State, task: Block) -> Done:
    """Build, encode and write the still files of ``task`` here (this process or a local worker)."""
    done = _write_files(state.out_dir, _block_files(state, task))
    release_memory()
    return done


def _encode_block(state: State, task: Block) -> list[tuple[str, bytes]]:
    """The still files of ``task`` as bytes, for this process to write (a Dask worker's task)."""
    files = list(_block_files(state, task))
    release_memory()
    return files


def start_method() -> str:
    """How worker processes start: ``fork`` only on Linux before Python 3.14, else safely.

    ``fork`` is the fastest (the workers share the parent's compiled scene) and is safe
    on Linux for this single-threaded parent. macOS forbids forking a process that may
    have used system frameworks (Python defaults to ``spawn`` there), and Python 3.14
    stops defaulting to ``fork`` for the same reason: there ``forkserver`` is used where
    the system has it, else ``spawn`` (Windows). Workers receive their state by
    pickling under those, and write the same bytes.
    """
    methods = multiprocessing.get_all_start_methods()
    if sys.platform.startswith("linux") and sys.version_info < (3, 14) and "fork" in methods:
        return "fork"
    return "forkserver" if "forkserver" in methods else "spawn"


def _blocks_in_order(state: State, blocks: list[Block], executor: Executor) -> Iterator[Done]:
    """``(name, sha256)`` of every block's files, in frame order, from ``executor``.

    Local workers write their files themselves; a remote executor's (Dask) return
    their bytes, written here as each block comes back in order.
    """
    if not executor.remote:
        yield from executor.in_order(_render_block, state, blocks)
        return
    for files in executor.in_order(_encode_block, state, blocks):
        yield _write_files(state.out_dir, files)


def render(
    scene: Scene,
    out_dir: str,
    job: RenderPlan,
    progress: Callable[[int], None] | None = None,
    overlay: Overlay | None = None,
    rig: Rig | None = None,
    report: Report | None = None,
    force: bool = False,
    resume: bool = False,
    jobs: int = 1,
    onion: int = 0,
    results: list[ConstraintResult] | None = None,
    title: str = "inbetween",
    executor: Executor | None = None,
) -> RenderResult:
    """Render ``job`` (and ``report``) into ``out_dir`` under its manifest and lock.

    Still formats give one file per frame; animated formats (:data:`ANIMATED`) one
    file each (:func:`~inbetween_cli.anim.feed.file_name`), fed every frame in frame
    order by this process (:class:`~inbetween_cli.anim.feed.AnimationFeed`), so their
    memory stays flat and their bytes do not depend on ``jobs``. With ``overlay``
    (:func:`overlay_plan`), every frame's review frame is written as well,
    ``overlay/frame_NNNN.*`` in the still formats, and the HTML player gets its
    overlay layer; with ``onion`` > 0, ``onion/frame_NNNN.*`` show each frame with
    the ``onion`` drawings before and after it ghosted. The frames themselves are the
    same bytes either way. With ``jobs > 1`` the still files are built, drawn,
    encoded and written by that many worker processes, a few frames at a time;
    results are recorded in frame order and the files are the same bytes as with
    one process. ``resume`` writes only the files that are missing, changed or made
    from other inputs; an animated file is all or nothing: when it is not up to date
    it is written again in full (every frame is built for it, only stale still files
    are written). ``executor`` runs the blocks instead of ``jobs`` local processes
    (:mod:`~inbetween_cli.executors`: a Dask cluster's workers return the files'
    bytes and this process writes them, in the same order, the same bytes). ``results`` (the checker's) give the player's residual series
    when the report's parts carry none; ``title`` is the player's.

    Raises
    ------
    RenderError
        Foreign files in the way (without ``force``), another render running, a
        write that fails, animated formats with a shard, or a format whose package
        is missing (mp4); files finished before the failure stay.
    """
    builder = FrameBuilder(scene, rig or compile_scene(scene))
    key = scene_hash(scene)
    if job.shard is not None and job.animated:
        raise RenderError(f"--shard cannot write {', '.join(job.animated)}: an animation needs every frame")
    stills = job.stills
    animations = {file_name(fmt): fmt for fmt in job.animated}
    first = int(job.frames[0]) if job.frames.shape[0] else 0
    last = int(job.frames[-1]) if job.frames.shape[0] else -1
    report_json = to_json(report).encode("utf-8") if report is not None else b""
    drawn = ""  # the rasteriser, an input of every file drawn into pixels (--raster)
    if any(f in RASTER_FORMATS for f in job.formats):
        from .render import raster

        drawn = f" raster={raster.chosen()}"

    repaired = builder.rig.corrected

    def inputs(name: str) -> str:
        if name in animations:  # made from every frame of the job (and the player from the report)
            made = f"animation {first}..{last}"
            if animations[name] == "html":
                made += f" overlay={overlay is not None} report={sha256(report_json)}"
        elif name.startswith(OVERLAY_DIR + "/"):
            made = "overlay"
        elif name.startswith(ONION_DIR + "/"):
            made = f"onion {onion}"
        else:
            made = "plain"
        if name.endswith(".png") or animations.get(name) in RASTER_FORMATS:
            made += drawn
        if repaired:  # --repair moved CVs: the same scene draws other pictures
            made += " repaired"
        return sha256(f"{key}\n{name}\n{made}".encode())

    def names_of(number: int) -> list[str]:
        names = [frame_name(number, fmt) for fmt in stills]
        if overlay is not None:
            names += [overlay_name(number, fmt) for fmt in stills]
        if onion:
            names += [onion_name(number, fmt) for fmt in stills]
        return names

    written: list[str] = []
    skipped: list[str] = []
    with OutputFolder(out_dir, key, force) as out:
        stale = [n for n in animations if not (resume and out.up_to_date(n, inputs(n)))]
        skipped += [n for n in animations if n not in stale]
        todo: list[int] = []
        kept: dict[int, frozenset[str]] = {}  # up to date among the names of a frame in todo
        wanted: list[str] = []
        for i, number in enumerate(job.frames):
            names = names_of(int(number))
            fresh = [n for n in names if resume and out.up_to_date(n, inputs(n))]
            skipped += fresh
            if len(fresh) < len(names) or stale:  # a stale animation needs every frame
                todo.append(i)
                kept[i] = frozenset(fresh)
                wanted += [n for n in names if n not in kept[i]]
        report_files = []
        if report is not None:
            json_name, md_name = report_names(job.shard)
            report_files = [(json_name, report_json), (md_name, to_markdown(report).encode("utf-8"))]
        out.claim(wanted + stale + [n for n, _ in report_files])
        for sub, on in ((OVERLAY_DIR, overlay is not None), (ONION_DIR, onion > 0)):
            if on and any(n.startswith(sub + "/") for n in wanted):
                ensure_dir(os.path.join(out_dir, sub))
        feed = None
        if stale:  # opened before anything is written: a missing package (mp4) stops the render here
            feed = AnimationFeed(
                [animations[n] for n in stale],
                out_dir,
                width=scene.canvas.width,
                height=scene.canvas.height,
                fps=scene.timing.fps,
                title=title,
                overlay=overlay,
                rig=builder.rig,
            )
        try:
            out.pending([(n, inputs(n)) for n in wanted + stale])  # claimed before any is written
            if progress and len(todo) < len(job.frames):
                progress(len(job.frames) - len(todo))
            index = np.array(todo, dtype=np.int64)
            runner = executor or LocalExecutor(jobs, start_method())
            size = BLOCK if runner.workers <= 1 else WORKER_BLOCK
            blocks: list[Block] = []
            for s in range(0, index.shape[0], size):
                part = index[s : s + size]
                blocks.append((part, frozenset().union(*(kept[int(i)] for i in part))))
            saved = time.monotonic()
            state = State(builder, job, overlay, onion if stills else 0, out_dir)
            try:
                for (block, _), done in zip(blocks, _blocks_in_order(state, blocks, runner), strict=False):
                    for name, digest in done:
                        out.record(name, digest, inputs(name))
                        written.append(name)
                    if feed is not None:  # the same frames, built again here, in frame order
                        frames = builder.frames(job.frames[block], job.times[block])
                        for i, frame in zip(block.tolist(), frames, strict=True):
                            feed.add(frame, i, float(job.times[i]))
                    if progress:
                        progress(int(block.shape[0]))
                    if time.monotonic() - saved > FLUSH_EVERY:
                        out.flush()
                        saved = time.monotonic()
            except RenderError as err:
                for name, digest in getattr(err, "done", []):  # the files finished before it failed
                    out.record(name, digest, inputs(name))
                raise
            if feed is not None:
                series = None
                if report is not None and "html" in job.animated:
                    doc = report.model_dump(mode="json", by_alias=True)
                    series = constraint_series(doc, results or [], job.frames.tolist())
                feed.close(report, series)
                feed = None
                for name in stale:
                    made = file_sha256(os.path.join(out_dir, name))
                    if made is None:
                        raise RenderError(f"{os.path.join(out_dir, name)}: cannot be read back")
                    out.record(name, made, inputs(name))
                    written.append(name)
        finally:
            if feed is not None:
                feed.abort()
        for name, data in report_files:
            out.write(name, data, inputs(name))
            written.append(name)
    return RenderResult(written, skipped)
