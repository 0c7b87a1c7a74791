"""MP4 video, streamed: H.264 (x264), yuv420p, constant frame rate, through ffmpeg.

The encoder is the ffmpeg binary that the ``imageio-ffmpeg`` package ships
(:func:`imageio_ffmpeg.get_ffmpeg_exe`), installed with the ``video`` extra
(``pip install 'inbetween[video]'``). Frames are piped to it raw, one at a time, as
they are added: nothing is kept in this process. It runs as a child process started
here rather than through :func:`imageio_ffmpeg.write_frames`, which neither reports
ffmpeg's exit status nor keeps its messages off the terminal: here a failure becomes
a :class:`~inbetween_cli.errors.RenderError` with the end of ffmpeg's messages.

- yuv420p halves the chroma resolution, so both sides must be even: an odd canvas is
  padded by one column or row, a copy of its last one (``1 px`` more, never scaled).
- A transparent canvas (RGBA) is composited over white, video having no alpha.
- A held drawing is its frame sent ``duration`` times: the video is at ``fps``, frame
  ``k`` of the file is output frame ``first + k``.
- Same input, same bytes: x264 on one thread (``threads=1``; its frame threads pick
  different decisions in different runs), ``-fflags +bitexact``,
  ``-flags:v +bitexact`` (no encoder version strings), ``-map_metadata -1`` and no
  creation time. ``+faststart`` moves the index to the front for playing over HTTP.
"""

from __future__ import annotations

import os
import subprocess
from typing import IO, Any

import numpy as np
from numpy.typing import NDArray

from ..errors import RenderError
from ..render.frame import Frame
from ._base import Output, Raster, Sequence, check_raster, raster_of, scratch

#: x264 quality (constant rate factor): 18 is visually lossless for flat line art.
CRF = 18
EXTRA = "video"


def ffmpeg_exe() -> str:
    """Path of the ffmpeg binary of ``imageio-ffmpeg``, or a RenderError naming the extra."""
    try:
        import imageio_ffmpeg
    except ImportError:
        raise RenderError(
            f"mp4 output needs the imageio-ffmpeg package: pip install 'inbetween[{EXTRA}]'"
        ) from None
    try:
        return str(imageio_ffmpeg.get_ffmpeg_exe())
    except RuntimeError as err:
        raise RenderError(f"mp4 output needs ffmpeg: {err}") from None


def padded(width: int, height: int) -> tuple[int, int]:
    """The video's size: ``width``, ``height`` rounded up to even numbers (yuv420p)."""
    return width + width % 2, height + height % 2


def to_video(pixels: Raster) -> NDArray[np.uint8]:
    """An RGB raster ready for the encoder: alpha composited over white, odd sides padded.

    Parameters
    ----------
    pixels : ndarray, shape (h, w, 3 | 4), uint8
        Straight alpha when 4 channels: ``rgb · a + 255 · (1 - a)``, rounded.

    Returns
    -------
    ndarray, shape (h + h % 2, w + w % 2, 3), uint8
        The padding repeats the last row and column.
    """
    if pixels.shape[2] == 4:
        a = pixels[..., 3:4].astype(np.uint16)
        rgb = (pixels[..., :3].astype(np.uint16) * a + 255 * (255 - a) + 127) // 255
        pixels = rgb.astype(np.uint8)
    h, w = pixels.shape[:2]
    if h % 2 or w % 2:
        pixels = np.pad(pixels, ((0, h % 2), (0, w % 2), (0, 0)), mode="edge")
    return np.ascontiguousarray(pixels)


def command(exe: str, size: tuple[int, int], fps: str, target: str) -> list[str]:
    """The ffmpeg command line: raw RGB frames on stdin to an H.264 MP4 at ``target``."""
    w, h = size
    return [
        exe,
        "-nostdin",
        "-hide_banner",
        "-loglevel",
        "error",
        "-y",
        "-f",
        "rawvideo",
        "-pix_fmt",
        "rgb24",
        "-s",
        f"{w}x{h}",
        "-framerate",
        fps,
        "-i",
        "pipe:0",
        "-an",
        "-c:v",
        "libx264",
        "-pix_fmt",
        "yuv420p",
        "-preset",
        "medium",
        "-tune",
        "animation",
        "-crf",
        str(CRF),
        "-threads",
        "1",
        "-x264-params",
        "threads=1:lookahead-threads=1:sliced-threads=0",
        "-r",
        fps,
        "-fps_mode",
        "cfr",
        "-map_metadata",
        "-1",
        "-fflags",
        "+bitexact",
        "-flags:v",
        "+bitexact",
        "-movflags",
        "+faststart",
        "-f",
        "mp4",
        target,
    ]


class Mp4Writer:
    """Writes ``animation.mp4``: see the module's description.

    Parameters
    ----------
    path : str
        The file to write (replaced atomically on :meth:`close`).
    width, height : int
        Canvas size (the video is :func:`padded` to even sides).
    fps : float
        Output frames per second.

    Raises
    ------
    RenderError
        imageio-ffmpeg is not installed (the message names the ``video`` extra).
    """

    #: The writer takes rasters (``add(frame, duration, raster)``).
    wants_raster = True

    def __init__(self, path: str, *, width: int, height: int, fps: float) -> None:
        self.path = path
        self.seq = Sequence(path, width, height, fps)
        self.size = padded(width, height)
        self._exe = ffmpeg_exe()
        self._out: Output | None = None
        self._proc: subprocess.Popen[bytes] | None = None
        self._log: IO[bytes] | None = None

    def add(self, frame: Frame, duration: int = 1, raster: Raster | None = None) -> None:
        """Append ``frame``, shown ``duration`` output frames; ``raster`` is its drawing (drawn if None)."""
        self.seq.step(frame, duration)
        w, h = self.seq.width, self.seq.height
        pixels = raster_of(frame) if raster is None else check_raster(self.path, frame.number, raster, w, h)
        if self._proc is None:
            self._start()
        data = to_video(pixels).tobytes()
        proc = self._proc
        assert proc is not None and proc.stdin is not None
        try:
            for _ in range(duration):
                proc.stdin.write(data)
        except (BrokenPipeError, OSError):
            self._fail()

    def close(self) -> None:
        """Finish the video and rename it into place."""
        self.seq.require_frames()
        proc, out = self._proc, self._out
        assert proc is not None and proc.stdin is not None and out is not None
        try:
            proc.stdin.close()
        except OSError:
            pass
        if proc.wait() != 0:
            self._fail()
        self._close_log()
        out.commit()

    def abort(self) -> None:
        """Stop ffmpeg and remove the temporary: nothing is written."""
        if self._proc is not None:
            if self._proc.poll() is None:
                self._proc.kill()
            self._proc.wait()
            if self._proc.stdin is not None:
                try:
                    self._proc.stdin.close()
                except OSError:
                    pass
        self._close_log()
        if self._out is not None:
            self._out.discard()

    def _start(self) -> None:
        self._out = Output(self.path)
        self._out.file.close()  # ffmpeg writes the temporary; it is renamed on close
        self._log = scratch(self._out.folder)
        rate = self.seq.rate
        fps = f"{rate.numerator}/{rate.denominator}"
        kwargs: dict[str, Any] = {}
        if os.name == "posix":
            kwargs["start_new_session"] = True  # ctrl-c reaches us, and we stop ffmpeg
        try:
            self._proc = subprocess.Popen(
                command(self._exe, self.size, fps, self._out.tmp),
                stdin=subprocess.PIPE,
                stdout=subprocess.DEVNULL,
                stderr=self._log,
                **kwargs,
            )
        except OSError as err:
            self.abort()
            raise RenderError(f"{self.path}: cannot start ffmpeg ({self._exe}): {err}") from None

    def _fail(self) -> None:
        """Raise the RenderError of a failed ffmpeg, with the end of its messages."""
        proc, log = self._proc, self._log
        assert proc is not None
        if proc.poll() is None:
            proc.kill()
        status = proc.wait()
        message = ""
        if log is not None:
            log.seek(0)
            message = log.read()[-2000:].decode("utf-8", "replace").strip()
        self.abort()
        raise RenderError(f"{self.path}: ffmpeg failed (exit status {status}): {message or 'no message'}")

    def _close_log(self) -> None:
        if self._log is not None:
            self._log.close()
            self._log = None
