"""Lottie (bodymovin) JSON of the inbetweened curves, streamed through one spill file.

The animation has the canvas's ``w`` × ``h``, ``fr`` = fps, ``ip`` = the first frame
number and ``op`` = the frame after the last one. Each curve is one shape layer
(the first path of a frame is the bottom layer, as in SVG's painting order, so it is
the last in ``layers``), holding one group: one path shape (``sh``) per subpath of the
curve, its stroke (``st``: colour, opacity, width, butt caps, miter joins with limit
4, SVG's defaults) and fill (``fl``: nonzero, each subpath closed by its chord). A
path's shape is keyed at every drawing with a hold key (``h: 1``), so a player shows
exactly our inbetweens, never its own interpolation; a drawing identical to the
previous one adds no key. An opaque or translucent background is a solid layer at the
bottom.

Lottie paths are cubic, as our frames are: a vertex ``v[k]`` of a Bézier chain
``P0 C1 C2 P1 …`` gets the out tangent ``o[k] = C1 - P_k`` and the in tangent
``i[k] = C2' - P_k`` (both relative to the vertex); a line has zero tangents. A closed
curve whose last point is its first drops that duplicate: ``c: true`` draws the
closing segment with ``o[last]`` and ``i[0]``.

Streaming: a layer holds the keys of all frames, so :meth:`LottieWriter.add` appends
each key's JSON text to an anonymous spill file beside the output and remembers only
its offset and length (16 bytes a key, in :class:`array.array`), plus the last key
of each subpath (to drop repeats). :meth:`LottieWriter.close` writes the JSON
layer by layer, copying each layer's keys from the spill file in order. Memory is
``16 × curves × subpaths × drawings`` bytes of index (200 curves × 2,400 drawings:
7.7 MB) and one frame, instead of the keys themselves (tens of bytes a vertex).
Coordinates are written to 1/1000 unit, colours and opacities to 6 digits (colours
rounded up, see :func:`channel`).
"""

from __future__ import annotations

import json
import math
import os
from array import array
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..render import clip
from ..render.frame import RGBA, Frame, FramePath
from ._base import Output, Raster, Sequence, scratch

#: Lottie specification version written in ``ver`` (1.0.0), and the bodymovin version in ``v``.
SPEC_VERSION, BODYMOVIN_VERSION = 10000, "5.7.0"
_EMPTY = b'{"c":false,"v":[],"i":[],"o":[]}'


def number(x: float, digits: int = 3) -> str:
    """``x`` rounded to ``digits`` decimals, shortest form (``12.5``, ``0``, ``-3``)."""
    text = f"{x:.{digits}f}"
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def _vectors(a: NDArray[np.float64]) -> str:
    return "[" + ",".join(f"[{number(x)},{number(y)}]" for x, y in a.tolist()) + "]"


def bezier(points: NDArray[np.float64], kind: str, closed: bool) -> bytes:
    """Lottie bezier JSON (``c``, ``v``, ``i``, ``o``) of one subpath.

    Parameters
    ----------
    points : ndarray, shape (m, 2)
        ``kind == "cubic"``: ``P0`` then ``C1 C2 P`` per segment (``m = 3n + 1``);
        ``"line"``: one point per vertex.
    kind : {"cubic", "line"}
    closed : bool
    """
    if points.shape[0] == 0:
        return _EMPTY
    if kind == "cubic":
        vertices = points[0::3]
        n = vertices.shape[0]
        out_t = np.zeros_like(vertices)
        in_t = np.zeros_like(vertices)
        out_t[: n - 1] = points[1::3] - vertices[: n - 1]
        in_t[1:] = points[2::3] - vertices[1:]
        if closed and n > 1 and np.array_equal(vertices[-1], vertices[0]):
            in_t[0] = in_t[-1]  # the closing segment's in tangent, at the start vertex
            vertices, in_t, out_t = vertices[:-1], in_t[:-1], out_t[:-1]
    else:
        vertices = points
        in_t = out_t = np.zeros_like(points)
    text = f'{{"c":{"true" if closed else "false"},"v":{_vectors(vertices)},"i":{_vectors(in_t)},"o":{_vectors(out_t)}}}'
    return text.encode("ascii")


def subpaths(path: FramePath) -> list[bytes]:
    """Lottie bezier JSON of each subpath of ``path`` (``Z`` closes the last one, as SVG)."""
    runs = clip.split(path.points, path.moves)
    return [bezier(pts, path.kind, path.closed and i == len(runs) - 1) for i, pts in enumerate(runs)]


def channel(v: int) -> str:
    """Colour channel ``v`` (0-255) as a Lottie 0-1 number that reads back as ``v``.

    ``v / 255`` rounded up at 6 decimals: lottie-web paints ``floor(c * 255)`` (and
    other players round), and rounded to nearest, 125 of the 256 values fall just below
    ``v`` (``#222222``, 34, would be painted 33). Rounded up, ``c * 255`` is within
    0.0003 above ``v``, so floor and round both give ``v``.
    """
    return number(math.ceil(v / 255 * 1_000_000) / 1_000_000, 6)


def _colour(c: RGBA) -> str:
    return "[" + ",".join(channel(v) for v in c[:3]) + ",1]"


def _static(value: str) -> str:
    return f'{{"a":0,"k":{value}}}'


_LAYER_TRANSFORM = (
    '{"o":{"a":0,"k":100},"r":{"a":0,"k":0},"p":{"a":0,"k":[0,0,0]},'
    '"a":{"a":0,"k":[0,0,0]},"s":{"a":0,"k":[100,100,100]}}'
)
_GROUP_TRANSFORM = (
    '{"ty":"tr","nm":"Transform","p":{"a":0,"k":[0,0]},"a":{"a":0,"k":[0,0]},"s":{"a":0,"k":[100,100]},'
    '"r":{"a":0,"k":0},"o":{"a":0,"k":100},"sk":{"a":0,"k":0},"sa":{"a":0,"k":0}}'
)


class _Layer:
    """One curve's layer while the animation is written: its style and the index of its keys."""

    def __init__(self, path: FramePath) -> None:
        self.id = path.id
        self.style = path.style
        self.offsets: list[array[int]] = []  # per subpath slot: where its keys are in the spill file
        self.lengths: list[array[int]] = []
        self.last: list[bytes] = []


class LottieWriter:
    """Writes ``animation.json`` (Lottie): see the module's description.

    Parameters
    ----------
    path : str
        The file to write (replaced atomically on :meth:`close`).
    width, height : int
        Canvas size.
    fps : float
        Output frames per second.
    """

    #: The writer takes the neutral frames (``add(frame, duration)``), not rasters.
    wants_raster = False

    def __init__(self, path: str, *, width: int, height: int, fps: float) -> None:
        self.path = path
        self.seq = Sequence(path, width, height, fps)
        self._layers: dict[str, _Layer] = {}
        self._background: RGBA | None = None
        self._spill: Any = None
        self._size = 0  # bytes in the spill file

    def add(self, frame: Frame, duration: int = 1, raster: Raster | None = None) -> None:
        """Append the drawing ``frame``, shown ``duration`` output frames (``raster`` is ignored)."""
        self.seq.step(frame, duration)
        first = self._spill is None
        if first:
            self._spill = scratch(os.path.dirname(self.path) or ".")
            self._background = frame.background
            for p in frame.paths:
                if p.id in self._layers:
                    raise ValueError(f"{self.path}: frame {frame.number}: two curves named {p.id!r}")
                self._layers[p.id] = _Layer(p)
        seen: set[str] = set()
        for p in frame.paths:
            layer = self._layers.get(p.id)
            if layer is None:
                raise ValueError(
                    f"{self.path}: frame {frame.number}: curve {p.id!r} is not in the first frame"
                )
            seen.add(p.id)
            self._key(layer, frame.number, subpaths(p), first)
        for name in self._layers.keys() - seen:  # a curve left out of this frame is not drawn
            self._key(self._layers[name], frame.number, [], first)

    def _key(self, layer: _Layer, number: int, shapes: list[bytes], first: bool) -> None:
        while len(layer.last) < len(shapes):  # a new subpath: empty until now
            layer.offsets.append(array("Q"))
            layer.lengths.append(array("Q"))
            layer.last.append(b"")
            if not first:
                self._append(layer, len(layer.last) - 1, self.seq.first or 0, _EMPTY)
        for slot in range(len(layer.last)):
            shape = shapes[slot] if slot < len(shapes) else _EMPTY
            if shape != layer.last[slot]:
                self._append(layer, slot, number, shape)

    def _append(self, layer: _Layer, slot: int, number: int, shape: bytes) -> None:
        data = b'{"t":%d,"h":1,"s":[%s]}' % (number, shape)
        self._spill.write(data)
        layer.offsets[slot].append(self._size)
        layer.lengths[slot].append(len(data))
        layer.last[slot] = shape
        self._size += len(data)

    def close(self) -> None:
        """Write the JSON and rename it into place."""
        self.seq.require_frames()
        seq = self.seq
        assert seq.first is not None and seq.end is not None
        fps = number(seq.fps, 6)
        spill = self._spill
        spill.flush()
        out = Output(self.path)
        try:
            head = (
                f'{{"v":"{BODYMOVIN_VERSION}","ver":{SPEC_VERSION},"nm":"inbetween",'
                f'"fr":{fps},"ip":{seq.first},"op":{seq.end},"w":{seq.width},"h":{seq.height},'
                f'"ddd":0,"assets":[],"layers":['
            )
            out.write(head.encode("utf-8"))
            layers = list(self._layers.values())[::-1]  # the first path is painted first: bottom
            for index, layer in enumerate(layers, start=1):
                if index > 1:
                    out.write(b",")
                self._write_layer(out, spill, layer, index)
            if self._background is not None and self._background[3] > 0:
                r, g, b, a = self._background
                transform = _LAYER_TRANSFORM.replace('"k":100}', '"k":' + number(a / 2.55, 6) + "}", 1)
                solid = (
                    f'{{"ddd":0,"ind":{len(layers) + 1},"ty":1,"nm":"background","sr":1,"ks":{transform},'
                    f'"ao":0,"sw":{seq.width},"sh":{seq.height},"sc":"#{r:02x}{g:02x}{b:02x}",'
                    f'"ip":{seq.first},"op":{seq.end},"st":0,"bm":0}}'
                )
                out.write((b"," if layers else b"") + solid.encode("ascii"))
            out.write(b"]}\n")
        except BaseException:
            out.discard()
            spill.close()
            raise
        spill.close()
        out.commit()

    def abort(self) -> None:
        """Drop the animation: nothing is written, the scratch data is removed."""
        if self._spill is not None:
            self._spill.close()

    def _write_layer(self, out: Output, spill: Any, layer: _Layer, index: int) -> None:
        """Write one shape layer, its keys copied one at a time from the spill file."""
        seq = self.seq
        assert seq.first is not None and seq.end is not None
        style = layer.style
        name = json.dumps(layer.id).encode()
        styles: list[bytes] = []
        if style.stroke is not None:
            stroke = (
                f'{{"ty":"st","nm":"stroke","c":{_static(_colour(style.stroke))},'
                f'"o":{_static(number(style.stroke[3] / 2.55, 6))},"w":{_static(number(style.width, 6))},'
                f'"lc":1,"lj":1,"ml":4}}'
            )
            styles.append(stroke.encode("ascii"))
        if style.fill is not None:
            fill = (
                f'{{"ty":"fl","nm":"fill","c":{_static(_colour(style.fill))},'
                f'"o":{_static(number(style.fill[3] / 2.55, 6))},"r":1}}'
            )
            styles.append(fill.encode("ascii"))
        out.write(
            b'{"ddd":0,"ind":%d,"ty":4,"nm":%s,"sr":1,"ks":%s,"ao":0,"ip":%d,"op":%d,"st":0,"bm":0,'
            b'"shapes":[{"ty":"gr","nm":%s,"np":%d,"it":['
            % (
                index,
                name,
                _LAYER_TRANSFORM.encode(),
                seq.first,
                seq.end,
                name,
                len(layer.offsets) + len(styles),
            )
        )
        for slot in range(len(layer.offsets)):
            out.write(b'{"ty":"sh","nm":"path %d","ks":{"a":1,"k":[' % (slot + 1))
            for k, (offset, length) in enumerate(zip(layer.offsets[slot], layer.lengths[slot], strict=True)):
                spill.seek(offset)
                out.write((b"," if k else b"") + spill.read(length))
            out.write(b"]}},")
        out.write(b"".join(s + b"," for s in styles) + _GROUP_TRANSFORM.encode("ascii") + b"]}]}")
