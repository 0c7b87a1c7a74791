"""Scene + rig → :class:`~.frame.Frame` objects, a block of frames at a time.

Every curve's SVG path points are a fixed linear map ``P`` of its CVs (exact cubic
Bézier conversion, :attr:`CurveBasis.cubic_pieces`), so for linear methods the path
points of all frames are ``W(t) @ (P ⊗ keys)``: the map is applied to the keys once,
and each frame is one matrix product per group of curves. Curves of degree above 3
are flattened per frame into line segments within :data:`FLATNESS` scene units.
A B-spline with gaps (:attr:`CurveBasis.gaps`, known from its knots) is drawn as one
subpath per connected piece (:attr:`FramePath.moves`).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..errors import RenderError
from ..geom import trajectory
from ..geom.bezier import FlattenLimitError, flatten
from ..scene.colors import parse_color
from ..scene.model import Curve, Scene, Style
from ..timeline import Rig
from .frame import RGBA, Frame, FramePath, PathStyle

Array = NDArray[np.float64]

#: Largest distance, in scene units (pixels), between a curve of degree > 3 and its
#: flattened polyline: a tenth of a pixel is below what anti-aliasing shows.
FLATNESS = 0.1


def path_style(style: Style) -> PathStyle:
    """Resolve colours of a :class:`Style`."""
    stroke = parse_color(style.stroke) if style.stroke is not None else None
    fill = parse_color(style.fill) if style.fill is not None else None
    if style.width == 0:
        stroke = None
    return PathStyle(stroke, float(style.width), fill, style.cap, style.join, float(style.opacity))


def key_styles(curve: Curve) -> list[Style]:
    """Each key's style: the curve's, with the fields the key's own ``style`` sets over it."""
    out = []
    for key in curve.keys:
        if key.style is None:
            out.append(curve.style)
        else:
            given = {f: getattr(key.style, f) for f in key.style.model_fields_set}
            out.append(curve.style.model_copy(update=given))
    return out


@dataclass(frozen=True)
class StyleTrack:
    """A curve's style over time, from the styles at its keys.

    Colours (RGBA components in sRGB space, 0-255), widths and opacities are
    interpolated linearly in time between the two neighbouring keys and held before
    the first key and after the last; ``cap`` and ``join`` hold from the key at or
    before the time (the first key's before it). A colour ``none`` at one of the two
    keys interpolates as the other key's colour with alpha 0 (a fade); ``none`` at
    both is ``none``. Interpolated colours are rounded to whole bytes.

    A cyclic curve (``ends: cyclic``) wraps instead of holding, as its CVs do
    (:func:`~inbetween_cli.geom.trajectory.wrap`): a time is brought into the first
    cycle ``[t_0, t_0 + period)``, and after the last key the style interpolates back to
    the first key's, reached again at ``t_0 + period``.

    Attributes
    ----------
    times : ndarray, shape (J,)
        The ``K`` key times (``J = K``); for a cyclic curve then ``t_0 + period``
        (``J = K + 1``), where the first key's style is repeated in every field below.
    stroke, fill : ndarray, shape (J, 4)
        RGBA of each key (zeros where ``none``).
    stroke_none, fill_none : ndarray of bool, shape (J,)
    width, opacity : ndarray, shape (J,)
    caps, joins : tuple of str, length J
    period : float or None
        The cycle length of a cyclic curve, else ``None`` (held ends).
    """

    times: Array
    stroke: Array
    stroke_none: NDArray[np.bool_]
    fill: Array
    fill_none: NDArray[np.bool_]
    width: Array
    opacity: Array
    caps: tuple[str, ...]
    joins: tuple[str, ...]
    period: float | None = None

    @classmethod
    def of(cls, curve: Curve, period: float | None = None) -> StyleTrack | None:
        """The track of ``curve``, or ``None`` when no key has a style (a constant style).

        ``period``: the cycle length when the curve's ends are cyclic (its CV track's
        :attr:`~inbetween_cli.geom.trajectory.Track.period`), else ``None``.
        """
        if all(k.style is None for k in curve.keys):
            return None
        styles = key_styles(curve)
        times = [float(k.t) for k in curve.keys]
        if period is not None:  # the first key comes round again
            styles.append(styles[0])
            times.append(times[0] + float(period))

        def colors(field: str) -> tuple[Array, NDArray[np.bool_]]:
            parsed = [parse_color(v) if v is not None else None for v in (getattr(s, field) for s in styles)]
            rgba = [c if c is not None else (0, 0, 0, 0) for c in parsed]
            return np.array(rgba, dtype=np.float64), np.array([c is None for c in parsed])

        stroke, stroke_none = colors("stroke")
        fill, fill_none = colors("fill")
        return cls(
            np.array(times),
            stroke,
            stroke_none,
            fill,
            fill_none,
            np.array([float(s.width) for s in styles]),
            np.array([float(s.opacity) for s in styles]),
            tuple(s.cap for s in styles),
            tuple(s.join for s in styles),
            None if period is None else float(period),
        )

    def at(self, t: Array) -> list[PathStyle]:
        """The style at each of the times ``t`` (shape (m,)): a few numbers per time."""
        t = np.asarray(t, dtype=np.float64)
        if self.period is not None:  # as trajectory.wrap: into [t_0, t_0 + period)
            t0 = self.times[0]
            u = t0 + np.mod(t - t0, self.period)
            t = np.where(u >= t0 + self.period, t0, u)
        last = self.times.shape[0] - 1
        j = np.searchsorted(self.times, t, side="right")
        i0, i1 = np.clip(j - 1, 0, last), np.clip(j, 0, last)
        span = self.times[i1] - self.times[i0]
        w = np.where(i1 > i0, (t - self.times[i0]) / np.where(span > 0, span, 1.0), 0.0)
        width = (1 - w) * self.width[i0] + w * self.width[i1]
        opacity = (1 - w) * self.opacity[i0] + w * self.opacity[i1]
        stroke = _mix(self.stroke, self.stroke_none, i0, i1, w)
        fill = _mix(self.fill, self.fill_none, i0, i1, w)
        out = []
        for m in range(t.shape[0]):
            s = stroke[m] if stroke[m] is not None and width[m] != 0 else None
            out.append(
                PathStyle(
                    s,
                    float(width[m]),
                    fill[m],
                    self.caps[int(i0[m])],
                    self.joins[int(i0[m])],
                    float(opacity[m]),
                )
            )
        return out


def _mix(
    rgba: Array, none: NDArray[np.bool_], i0: NDArray[np.intp], i1: NDArray[np.intp], w: Array
) -> list[RGBA | None]:
    """Colours between keys ``i0`` and ``i1`` at weights ``w`` (see :class:`StyleTrack`)."""
    a, b = rgba[i0].copy(), rgba[i1].copy()
    n0, n1 = none[i0], none[i1]
    a[n0, :3] = b[n0, :3]  # none: the other key's colour, transparent
    b[n1, :3] = a[n1, :3]
    a[n0, 3] = 0.0
    b[n1, 3] = 0.0
    mixed = np.clip(np.rint((1 - w)[:, None] * a + w[:, None] * b), 0, 255).astype(np.int64).tolist()
    gone = (n0 & n1) | (n0 & (w == 0)) | (n1 & (w == 1))
    return [None if g else (c[0], c[1], c[2], c[3]) for g, c in zip(gone.tolist(), mixed, strict=True)]


@dataclass(frozen=True)
class _CurvePlan:
    name: str
    kind: str  # "cubic" | "line" | "flat"
    matrix: Array  # path rows (or Bézier pieces for "flat") × CVs
    closed: bool
    style: PathStyle
    rows: int
    moves: tuple[int, ...]  # subpath starts ("cubic", "line"); gap segments ("flat")


class FrameBuilder:
    """Builds frames of one scene.

    Parameters
    ----------
    scene : Scene
    rig : Rig
        The compiled scene.
    flatness : float
        Flattening tolerance for curves of degree above 3.
    """

    def __init__(self, scene: Scene, rig: Rig, flatness: float = FLATNESS) -> None:
        self.scene = scene
        self.rig = rig
        self.flatness = flatness
        canvas = scene.canvas
        self.background = parse_color(canvas.background) if canvas.background is not None else None
        self.plans: dict[str, _CurvePlan] = {}
        #: Curves whose keys carry styles: their style per frame (others keep ``plan.style``).
        self.style_tracks: dict[str, StyleTrack] = {}
        for name, curve in rig.curves.items():
            basis = curve.basis
            cubic, line = basis.cubic_pieces, basis.line_pieces
            if line is not None:
                kind, matrix, moves = "line", line, basis.path_moves(1)
            elif cubic is not None:
                kind, matrix, moves = "cubic", cubic, basis.path_moves(3)
            else:
                kind, matrix, moves = "flat", basis.bezier_pieces, basis.gaps
            self.plans[name] = _CurvePlan(
                name, kind, matrix, basis.closed, path_style(curve.source.style), matrix.shape[0], moves
            )
            track = StyleTrack.of(curve.source, curve.track.period if curve.track.cyclic else None)
            if track is not None:
                self.style_tracks[name] = track
        # for linear tracks, apply each path map to the keys once: points = W @ mapped
        self._mapped: list[tuple[trajectory.Track, tuple[str, ...], Array, tuple[int, ...]]] = []
        for group in rig.groups:
            blocks, offsets = [], [0]
            for name in group.names:
                keys = rig.curves[name].keys[:, :, :2]  # 3D CVs project onto x-y
                mapped = np.einsum("rn,knd->krd", self.plans[name].matrix, keys)
                blocks.append(mapped.reshape(keys.shape[0], -1))
                offsets.append(offsets[-1] + blocks[-1].shape[1])
            self._mapped.append((group.track, group.names, np.concatenate(blocks, axis=1), tuple(offsets)))

    def points(self, times: Array) -> dict[str, Array]:
        """Path points of every curve at ``times``: ``{name: (m, rows, 2)}``."""
        out: dict[str, Array] = {}
        for track, names, mapped, offsets in self._mapped:
            if track.linear:
                # einsum, not BLAS (as in trajectory.interpolate): a frame's points must
                # not depend on which other frames share its block, or --jobs, --frames
                # and --shard would change the bytes of a frame
                values = np.einsum("mk,kc->mc", trajectory.weights(track, times), mapped)
                for i, name in enumerate(names):
                    out[name] = values[:, offsets[i] : offsets[i + 1]].reshape(times.shape[0], -1, 2)
                    correction = self.rig.curves[name].correction
                    if correction is not None:  # --repair: the path map is linear, so map δ(t) too
                        delta = correction.at(times)[:, :, :2]
                        out[name] = out[name] + np.einsum("rn,mnd->mrd", self.plans[name].matrix, delta)
            else:  # nonlinear: interpolate CVs first, then map
                for name in names:
                    cvs = self.rig.curves[name].cvs(times)[:, :, :2]
                    out[name] = np.einsum("rn,mnd->mrd", self.plans[name].matrix, cvs)
        return {name: out[name] for name in self.rig.curves}

    def frames(self, numbers: NDArray[np.int64], times: Array) -> Iterator[Frame]:
        """Frames for frame ``numbers`` showing the drawings at ``times``."""
        times = np.asarray(times, dtype=np.float64)
        points = self.points(times)
        for name, pts in points.items():
            finite = np.isfinite(pts).all(axis=(1, 2))
            if not finite.all():  # never write NaN or infinity into a frame
                i = int(np.argmin(finite))
                raise RenderError(
                    f"curve {name!r} has a point that is not a finite number at frame {int(numbers[i])} "
                    f"(t={times[i]:g}): its keys or their interpolation overflow"
                )
        canvas = self.scene.canvas
        styles = {name: track.at(times) for name, track in self.style_tracks.items()}
        for i, number in enumerate(numbers):
            paths = []
            for name, plan in self.plans.items():
                pts = points[name][i]
                kind, moves = plan.kind, plan.moves
                if kind == "flat":
                    d1 = self.rig.curves[name].basis.degree + 1
                    try:
                        pts, moves = _flatten(pts.reshape(-1, d1, 2), plan.moves, self.flatness)
                    except FlattenLimitError as err:
                        raise RenderError(
                            f"curve {name!r} at frame {int(number)} is too large to draw within "
                            f"{self.flatness:g} units: {err}"
                        ) from None
                    kind = "line"
                if kind == "line" and plan.closed:
                    pts = pts[:-1]
                elif kind == "cubic" and plan.closed:
                    # the last segment ends on the start point; rounding (closed
                    # B-splines) leaves ~1e-13 gaps, which AGG strokes as a notch
                    pts = pts.copy()
                    pts[-1] = pts[0]
                style = styles[name][i] if name in styles else plan.style
                paths.append(FramePath(name, kind, pts, plan.closed, style, moves))
            yield Frame(int(number), canvas.width, canvas.height, self.background, tuple(paths))


def _flatten(pieces: Array, gaps: tuple[int, ...], tolerance: float) -> tuple[Array, tuple[int, ...]]:
    """Flatten Bézier ``pieces`` ``(S, d + 1, 2)`` into a polyline, a subpath after each gap.

    :func:`~inbetween_cli.geom.bezier.flatten` gives ``N`` points per segment (from
    its start) and the last end point; before each gap segment ``g`` the end point
    of segment ``g - 1`` is inserted, and a new subpath starts at segment ``g``.

    Returns
    -------
    points : ndarray, shape (S N + 1 + len(gaps), 2)
    moves : tuple of int
        Indices of the subpath starts after the first.
    """
    flat = flatten(pieces, tolerance)
    if not gaps:
        return flat, ()
    steps = (flat.shape[0] - 1) // pieces.shape[0]
    at = np.asarray(gaps, dtype=np.int64)
    flat = np.insert(flat, at * steps, pieces[at - 1, -1], axis=0)
    return flat, tuple((at * steps + np.arange(1, at.shape[0] + 1)).tolist())
