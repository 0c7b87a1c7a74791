"""``index.html``: a self-contained flip-book of the SVG frames, streamed as they come.

The page works from ``file://`` with nothing fetched (its Content-Security-Policy
forbids every load): the style sheet and the script (``player/player.css``,
``player/player.js``, package data) are inlined, and every frame is a
``<script type="application/json" class="ib-frame">`` record holding its SVG text,
which the script parses as XML (``DOMParser``) when the frame is shown. The player
has play/pause, a scrub bar, the frame number and time (``(n - first) / fps``), arrow
keys, loop, speed, zoom, onion skin (the N previous and next drawings ghosted and
tinted: vermillion before, blue after) and a toggle for the constraint overlay; beside
it each constraint's verdict, the reason of its first failing criterion per part, and
its residual per frame as a chart with the tolerance line and the current frame marked
(with ``--repair``, a repaired constraint's largest CV move per frame as a second line on
an axis of its own); clicking the chart jumps to that frame.

Streaming: :meth:`HtmlPlayerWriter.add` writes one record per call to a temporary
beside the target (:class:`~._base.Output`), so memory stays flat in the number of
frames; consecutive frames with the same SVG text (held drawings) are written once,
and those are the *drawings* the onion skin steps through. :meth:`HtmlPlayerWriter.close`
writes the report, the residual series and the repair moves, then the script, and renames the
temporary over ``index.html``.

Escaping: data goes in as JSON with ``<``, ``>``, ``&`` and the line separators
written as ``\\uXXXX`` escapes (so no ``</script>`` or ``<!--`` can occur in it), every
non-ASCII character escaped too (``ensure_ascii``), non-finite numbers as ``null``;
the title is HTML-escaped; the script sets every text with ``textContent``.
The same calls give the same bytes.
"""

from __future__ import annotations

import html
import json
import math
from functools import lru_cache
from importlib import resources
from typing import Any

from ..errors import RenderError
from ..render.frame import Frame
from ._base import Output

#: File name of the player in the output folder.
FILENAME = "index.html"
_DATA_MARK = "@DATA@"
_JSON_ESCAPES = {"<": "\\u003c", ">": "\\u003e", "&": "\\u0026", "\u2028": "\\u2028", "\u2029": "\\u2029"}
_JSON_ESCAPE_TABLE = str.maketrans(_JSON_ESCAPES)


def json_for_html(value: Any) -> str:
    """``value`` as JSON text that is safe inside an HTML ``<script>`` element.

    ASCII only; ``<``, ``>`` and ``&`` are ``\\u`` escapes, so the text can neither end
    the element (``</script>``) nor open a comment. ``JSON.parse`` reads back ``value``.
    Non-finite floats must have been replaced (see :func:`finite_or_none`).
    """
    text = json.dumps(value, ensure_ascii=True, allow_nan=False, separators=(",", ":"))
    return text.translate(_JSON_ESCAPE_TABLE)


def finite_or_none(value: Any) -> Any:
    """``value`` with every NaN or infinite float (at any depth) replaced by ``None``."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {str(k): finite_or_none(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [finite_or_none(v) for v in value]
    return value


def _text(value: str) -> str:
    """``value`` with lone surrogates (from JSON ``\\ud800`` escapes) replaced, HTML-escaped."""
    return html.escape(value.encode("utf-8", "replace").decode("utf-8"), quote=True)


@lru_cache(maxsize=1)
def _template() -> tuple[str, str]:
    """The page around the data: (head, tail), with the style sheet and script inlined."""
    folder = resources.files(__package__).joinpath("player")
    page = folder.joinpath("player.html").read_text(encoding="utf-8")
    css = folder.joinpath("player.css").read_text(encoding="utf-8")
    js = folder.joinpath("player.js").read_text(encoding="utf-8")
    for name, text, tag in (("player.css", css, "</style"), ("player.js", js, "</script")):
        if tag in text.lower() or "<!--" in text:
            raise AssertionError(f"{name} must not contain {tag} or <!--")
    page = page.replace("@CSS@", css.rstrip("\n")).replace("@JS@", js.rstrip("\n"))
    head, tail = page.split(_DATA_MARK + "\n")
    return head, tail


class HtmlPlayerWriter:
    """Writes ``index.html`` frame by frame: :meth:`add` each frame, then :meth:`close`.

    Parameters
    ----------
    path : str
        The target file (``…/index.html``); written to a temporary beside it until
        :meth:`close`.
    width, height : int
        Canvas size in pixels: the player shows frames at this size (zoom 100 %).
    fps : float
        Output frames per second (``timing.fps``): playback rate and the time shown.
    title : str, optional
        Page title and heading (e.g. the scene file).
    first_frame : int, optional
        The number of the first frame, when known: the first :meth:`add` must match.

    Notes
    -----
    Frames must come in order and contiguous: each :meth:`add` starts at the frame
    after the previous one ended (``frame_number + duration``). ``series`` given to
    :meth:`close` has one value per output frame, in that order.
    """

    def __init__(
        self,
        path: str,
        *,
        width: int,
        height: int,
        fps: float,
        title: str = "inbetween",
        first_frame: int | None = None,
    ) -> None:
        if not (isinstance(width, int) and isinstance(height, int)) or width < 1 or height < 1:
            raise ValueError(f"{path}: canvas must be at least 1×1 whole pixels, not {width}×{height}")
        if not (isinstance(fps, int | float) and math.isfinite(fps) and fps > 0):
            raise ValueError(f"{path}: fps must be a positive number, not {fps!r}")
        self.path = path
        self.width, self.height, self.fps = width, height, float(fps)
        self.count = 0
        self.first: int | None = None
        self._next = first_frame
        self._last_svg: str | None = None
        self._last_overlay: str | None = None
        self._closed = False
        head, _ = _template()
        meta = {"width": width, "height": height, "fps": self.fps, "title": title}
        self._out = Output(path)
        self._out.write(
            head.replace("@TITLE@", _text(title)).encode("ascii", "xmlcharrefreplace")
            + b'<script type="application/json" id="ib-meta">'
            + json_for_html(finite_or_none(meta)).encode("ascii")
            + b"</script>\n"
        )

    def add(
        self, frame_number: int, svg_text: str, overlay_svg_text: str | None = None, duration: int = 1
    ) -> None:
        """Append output frame ``frame_number``, shown for ``duration`` frames.

        Parameters
        ----------
        frame_number : int
            Its number in the scene (the first, then each following one).
        svg_text : str
            The frame as an SVG document (:func:`~inbetween_cli.render.svg.to_svg`).
        overlay_svg_text : str, optional
            The constraint overlay of the frame, an SVG document of the same canvas,
            drawn over the frame when the player's overlay toggle is on.
        duration : int
            Output frames this drawing lasts (held drawings), at least 1.
        """
        self._check_open()
        if isinstance(frame_number, bool) or not isinstance(frame_number, int):
            raise ValueError(f"{self.path}: frame number must be a whole number, not {frame_number!r}")
        if isinstance(duration, bool) or not isinstance(duration, int) or duration < 1:
            raise ValueError(f"{self.path}: frame {frame_number}: duration must be ≥ 1, not {duration!r}")
        if not isinstance(svg_text, str) or (
            overlay_svg_text is not None and not isinstance(overlay_svg_text, str)
        ):
            raise ValueError(f"{self.path}: frame {frame_number}: SVG must be text")
        if self._next is not None and frame_number != self._next:
            after = "as the first frame" if self.first is None else f"after frame {self._next - 1}"
            raise ValueError(f"{self.path}: frame {frame_number} added {after}, expected frame {self._next}")
        if self.first is None:
            self.first = frame_number
        record: dict[str, Any] = {"n": frame_number, "d": duration}
        if svg_text != self._last_svg:
            record["svg"] = svg_text
        if overlay_svg_text is not None:
            if overlay_svg_text == self._last_overlay:
                record["ovsame"] = 1
            else:
                record["ov"] = overlay_svg_text
        self._last_svg, self._last_overlay = svg_text, overlay_svg_text
        self._out.write(
            b'<script type="application/json" class="ib-frame">'
            + json_for_html(record).encode("ascii")
            + b"</script>\n"
        )
        self._next = frame_number + duration
        self.count += duration

    def add_frame(self, frame: Frame, duration: int = 1, overlay: Frame | None = None) -> None:
        """:meth:`add` for a :class:`~inbetween_cli.render.frame.Frame` (and its overlay frame).

        Both are written by :func:`~inbetween_cli.render.svg.to_svg`: the same text as
        the ``frame_NNNN.svg`` files.
        """
        from ..render.svg import to_svg

        if (frame.width, frame.height) != (self.width, self.height):
            raise ValueError(
                f"{self.path}: frame {frame.number} is {frame.width}×{frame.height}, "
                f"the player {self.width}×{self.height}"
            )
        self.add(frame.number, to_svg(frame), None if overlay is None else to_svg(overlay), duration)

    def close(
        self,
        report: Any = None,
        series: dict[str, list[float | None]] | None = None,
        moves: dict[str, list[float | None]] | None = None,
    ) -> None:
        """Write the report, the residual series and the repair moves, the script, and rename over ``path``.

        Parameters
        ----------
        report : dict or Report, optional
            The ``report.json`` object (:class:`~inbetween_cli.report.Report` or its JSON
            dict): each constraint's verdict, figures, parts and criteria.
        series : dict of str to list of float, optional
            Each constraint's residual at each output frame (``count`` values, in the
            report's unit; ``None`` or NaN where not measured), keyed by constraint name.
            Charted against the tolerance from the report.
        moves : dict of str to list of float, optional
            For each constraint that ``--repair`` repaired, the largest CV move (px) at
            each output frame (``count`` values, ``None`` where not measured): charted
            beside its residual, on an axis of its own
            (:func:`~inbetween_cli.anim.feed.repair_moves`).
        """
        self._check_open()
        if self.count == 0:
            self.abort()
            raise RenderError(f"{self.path}: no frames to write")
        if report is not None and hasattr(report, "model_dump"):
            report = report.model_dump(mode="json", by_alias=True)
        if report is not None and not isinstance(report, dict):
            self.abort()
            raise ValueError(
                f"{self.path}: report must be the report.json object, not {type(report).__name__}"
            )
        data: dict[str, Any] = {"frames": self.count, "report": report}
        for key, given in (("series", series), ("moves", moves)):
            pairs = []
            for name, values in (given or {}).items():
                values = list(values)
                if len(values) != self.count:
                    self.abort()
                    raise ValueError(
                        f"{self.path}: {key} {name!r} has {len(values)} values for {self.count} frames"
                    )
                pairs.append([str(name), [None if v is None else float(v) for v in values]])
            if key == "series" or pairs:
                data[key] = pairs
        data = finite_or_none(data)
        _, tail = _template()
        self._out.write(
            b'<script type="application/json" id="ib-data">'
            + json_for_html(data).encode("ascii")
            + b"</script>\n"
            + tail.encode("ascii", "xmlcharrefreplace")
        )
        self._closed = True
        self._out.commit()

    def abort(self) -> None:
        """Remove the temporary; ``path`` is left as it was."""
        if not self._closed:
            self._closed = True
            self._out.discard()

    def _check_open(self) -> None:
        if self._closed:
            raise ValueError(f"{self.path}: the player is already closed")

    def __enter__(self) -> HtmlPlayerWriter:
        return self

    def __exit__(self, kind: object, value: object, traceback: object) -> None:
        if kind is not None or not self._closed:
            self.abort()
