"""The animated outputs of one render, fed its frames in order: the one place that picks their writers.

:class:`AnimationFeed` opens one writer per animated format asked for
(:func:`~inbetween_cli.anim.open_writer`, and
:class:`~inbetween_cli.anim.html.HtmlPlayerWriter` for ``html``), and takes every
output frame of the job in frame order (:meth:`AnimationFeed.add`). Consecutive
frames showing the same drawing (``timing.on`` > 1: the same drawing time) are
merged into one ``add`` with their duration, so a held drawing is drawn once. The
raster of a drawing is drawn once (:func:`~._base.raster_of`) for every writer that
wants one. With an overlay, the player gets each drawing's review layer (the
overlay's paths, glyphs and labels, without the curves or the background).

Everything here is a function of the frames fed: the render pipeline builds and
draws them in its own process, in order, whichever worker processes write the
still frames, so the files are the same bytes for any ``--jobs``.
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Sequence
from typing import Any

from ..constraints.check import ConstraintResult
from ..render.frame import Frame
from ..render.overlay import Overlay
from ..timeline import Rig
from . import FILE_NAMES, AnimationWriter, open_writer, raster_of
from .html import FILENAME as HTML_FILE
from .html import HtmlPlayerWriter

#: Animated formats, in the order their files are written.
ANIMATED = ("gif", "apng", "mp4", "lottie", "html")


def file_name(fmt: str) -> str:
    """The file of animated format ``fmt`` in the output folder (``animation.gif``, ``index.html``)."""
    return HTML_FILE if fmt == "html" else FILE_NAMES[fmt]


def _worst_per_frame(parts: Sequence[tuple[list[float], float]], tolerance: float) -> list[float | None]:
    """Per frame, the largest of ``parts``' residuals, each scaled to ``tolerance`` (NaN: unmeasured)."""
    out: list[float | None] = []
    for values in zip(*(v for v, _ in parts), strict=True):
        scaled = []
        for v, (_, tol) in zip(values, parts, strict=True):
            if v is None or not math.isfinite(v):
                continue
            scaled.append(v * tolerance / tol if tol > 0 and tol != tolerance else v)
        out.append(max(scaled) if scaled else None)
    return out


def constraint_series(
    report: dict[str, Any], results: list[ConstraintResult], frames: Sequence[int]
) -> dict[str, list[float | None]]:
    """Each constraint's residual at each of ``frames``, in the unit of its headline figures.

    The value at a frame is the largest over the constraint's parts that share the
    unit of its headline part (``report`` constraint ``unit``), each part's residual
    scaled by ``tolerance / part tolerance`` so that the chart's tolerance line (the
    constraint's ``tolerance``) is crossed exactly when some part exceeds its own; a
    part of another unit (a tangent's degrees beside a point's px) is left out, its
    figures are in the report's table. Values come from each part's ``series`` in the
    report (``{"frames": [...], "residual": [...]}``) when it has one, else from the
    checker's ``frame_residuals``; ``None`` where a frame was not measured.

    Parameters
    ----------
    report : dict
        The ``report.json`` object.
    results : list of ConstraintResult
        The checker's results of the same job (in the report's order).
    frames : sequence of int
        The job's output frame numbers, in order.

    Returns
    -------
    dict of str to list
        ``len(frames)`` values per constraint name.
    """
    frames = [int(f) for f in frames]
    by_name = {r.name: r for r in results}
    out: dict[str, list[float | None]] = {}
    for c in report.get("constraints", []):
        unit, tolerance = c.get("unit"), float(c.get("tolerance", 0.0))
        result = by_name.get(c["name"])
        parts: list[tuple[list[float], float]] = []
        for i, p in enumerate(c.get("parts", [])):
            if p.get("unit") != unit:
                continue
            series = p.get("series")
            if series is not None:
                at = dict(zip(series["frames"], series["residual"], strict=True))
                values = [at.get(f, math.nan) for f in frames]
            elif result is not None and i < len(result.parts):
                residuals = [float(v) for v in result.parts[i].frame_residuals]
                values = residuals + [math.nan] * (len(frames) - len(residuals))
            else:
                continue
            parts.append(
                ([math.nan if v is None else float(v) for v in values[: len(frames)]], float(p["tolerance"]))
            )
        out[c["name"]] = _worst_per_frame(parts, tolerance) if parts else [None] * len(frames)
    return out


def repair_moves(report: dict[str, Any], frames: Sequence[int]) -> dict[str, list[float | None]]:
    """Each repaired constraint's largest CV move (px) at each of ``frames``.

    The value at a frame is the largest over the constraint's parts that have a
    ``repair`` in the report of that part's ``repair.moves``, which holds one move per
    frame of the part's ``series.frames``. ``None`` where no repaired part was measured
    at a frame (the frame is not in its series, or its move is missing or not finite).
    A constraint with no repaired part (no ``repair`` in any part, ``--repair`` not
    asked for) is left out.

    Parameters
    ----------
    report : dict
        The ``report.json`` object.
    frames : sequence of int
        The job's output frame numbers, in order.

    Returns
    -------
    dict of str to list
        ``len(frames)`` values (px, or ``None``) per repaired constraint name, in the
        report's order.
    """
    frames = [int(f) for f in frames]
    out: dict[str, list[float | None]] = {}
    for c in report.get("constraints", []):
        per_part: list[dict[int, float]] = []
        for p in c.get("parts", []):
            repair, series = p.get("repair"), p.get("series")
            if not repair or not series:
                continue
            at: dict[int, float] = {}
            for f, m in zip(series.get("frames", []), repair.get("moves") or [], strict=False):
                if m is not None and math.isfinite(float(m)):
                    at[int(f)] = float(m)
            per_part.append(at)
        if not per_part:
            continue
        values: list[float | None] = []
        for f in frames:
            known = [at[f] for at in per_part if f in at]
            values.append(max(known) if known else None)
        out[c["name"]] = values
    return out


class AnimationFeed:
    """The animated files of one render: :meth:`add` every output frame in order, then :meth:`close`.

    Parameters
    ----------
    formats : sequence of str
        Animated formats (:data:`ANIMATED`) to write, each once.
    folder : str
        The output folder.
    width, height : int
        Canvas size.
    fps : float
        ``timing.fps``.
    title : str
        The player's title (the scene file).
    overlay : Overlay, optional
        The review overlay: the player gets each drawing's overlay layer.
    rig : Rig, optional
        The compiled scene (needed with ``overlay``).

    Raises
    ------
    RenderError
        A format needs a package that is not installed (mp4: the ``video`` extra);
        writers already opened are aborted.
    """

    def __init__(
        self,
        formats: Sequence[str],
        folder: str,
        *,
        width: int,
        height: int,
        fps: float,
        title: str = "inbetween",
        overlay: Overlay | None = None,
        rig: Rig | None = None,
    ) -> None:
        self.writers: list[AnimationWriter] = []
        self.player: HtmlPlayerWriter | None = None
        self.overlay, self.rig = overlay, rig
        self._pending: tuple[Frame, int, float, int] | None = None  # frame, job index, time, duration
        try:
            for fmt in formats:
                if fmt == "html":
                    path = os.path.join(folder, HTML_FILE)
                    self.player = HtmlPlayerWriter(path, width=width, height=height, fps=fps, title=title)
                else:
                    self.writers.append(open_writer(fmt, folder, width=width, height=height, fps=fps))
        except BaseException:
            self.abort()
            raise
        self.rasters = any(w.wants_raster for w in self.writers)

    def add(self, frame: Frame, index: int, time: float) -> None:
        """Output frame ``frame``, the job's frame ``index``, showing the drawing at ``time``.

        A frame showing the same drawing as the one before it lengthens that one.
        """
        pending = self._pending
        if pending is not None and pending[2] == time and pending[0].number + pending[3] == frame.number:
            self._pending = (pending[0], pending[1], pending[2], pending[3] + 1)
            return
        self._flush()
        self._pending = (frame, index, time, 1)

    def _flush(self) -> None:
        if self._pending is None:
            return
        frame, index, time, duration = self._pending
        self._pending = None
        raster = raster_of(frame) if self.rasters else None
        for w in self.writers:
            w.add(frame, duration, raster if w.wants_raster else None)
        if self.player is not None:
            layer = None
            if self.overlay is not None:
                assert self.rig is not None
                review = self.overlay.annotate(frame, index, time, self.rig)
                layer = dataclasses.replace(review, paths=(), background=None)
            self.player.add_frame(frame, duration, layer)

    def close(self, report: Any = None, series: dict[str, list[float | None]] | None = None) -> None:
        """Finish every file and rename them into place.

        The player gets ``report``, ``series`` and, for each constraint that ``--repair``
        repaired, its CV moves per frame (:func:`repair_moves` of the report).
        """
        try:
            self._flush()
            for w in self.writers:
                w.close()
            if self.player is not None:
                moves = None
                if report is not None and hasattr(report, "model_dump"):
                    report = report.model_dump(mode="json", by_alias=True)
                if isinstance(report, dict) and self.player.first is not None:
                    first = self.player.first
                    moves = repair_moves(report, range(first, first + self.player.count)) or None
                self.player.close(report, series, moves)
        except BaseException:
            self.abort()
            raise

    def abort(self) -> None:
        """Drop every file being written; files from an earlier render stay as they were."""
        for w in self.writers:
            w.abort()
        if self.player is not None:
            self.player.abort()
