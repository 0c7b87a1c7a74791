"""Scene → control vertices at any time: the compiled rig.

Each curve gets a spatial :class:`~.geom.basis.CurveBasis` and a temporal
:class:`~.geom.trajectory.Track`. Curves whose tracks are equal form a *group*: their
keys are stacked column-wise into one ``(K, c)`` matrix, so all CVs of every curve
of the group at the times ``t`` are one product ``W(t) @ keys``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from .geom import trajectory
from .geom.basis import CurveBasis
from .geom.trajectory import Track
from .scene.model import Curve, Scene, Timing
from .scene.rules import curve_basis, interpolation_of

Array = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class Correction:
    """A curve's CV corrections at some drawing times, piecewise linear in time between them.

    ``δ(t)`` is ``deltas[i]`` at ``times[i]``, linear between neighbouring times and zero
    outside ``[times[0], times[-1]]``: what ``--repair`` adds to the interpolated CVs
    (:mod:`~inbetween_cli.constraints.repair`). Linear in time, so a correction that
    keeps a linear map of the CVs at every tabulated time keeps it in between too.

    Attributes
    ----------
    times : ndarray, shape (T,)
        Increasing drawing times.
    deltas : ndarray, shape (T, n, dim)
        Correction of every CV at each of them (zero at keys and unrepaired drawings).
    """

    times: Array
    deltas: Array

    def at(self, t: Array) -> Array:
        """``δ(t)``; shape (m, n, dim). Exactly ``deltas[i]`` at ``times[i]``."""
        t = np.asarray(t, dtype=np.float64)
        times, deltas = self.times, self.deltas
        out = np.zeros((t.shape[0], *deltas.shape[1:]))
        if times.shape[0] == 0:
            return out
        inside = (t >= times[0]) & (t <= times[-1])
        ti = t[inside]
        i = np.clip(np.searchsorted(times, ti, side="right") - 1, 0, times.shape[0] - 1)
        j = np.minimum(i + 1, times.shape[0] - 1)
        span = times[j] - times[i]
        w = np.where(span > 0, (ti - times[i]) / np.where(span > 0, span, 1.0), 0.0)[:, None, None]
        out[inside] = np.where(w == 0.0, deltas[i], (1.0 - w) * deltas[i] + w * deltas[j])
        return out


@dataclass(frozen=True)
class CurveRig:
    """One compiled curve.

    Attributes
    ----------
    name : str
    basis : CurveBasis
    track : Track
    keys : ndarray, shape (K, n, dim)
        CVs at each key.
    source : Curve
        The scene model it came from (style, closure).
    correction : Correction, optional
        Added to the interpolated CVs (``--repair``); ``None``: the CVs are ``W(t) @ keys``.
    """

    name: str
    basis: CurveBasis
    track: Track
    keys: Array
    source: Curve
    correction: Correction | None = None

    @property
    def dim(self) -> int:
        """Coordinates per CV (2, or 3 for swept surfaces)."""
        return int(self.keys.shape[2])

    def cvs(self, t: Array) -> Array:
        """CVs at times ``t``; shape (m, n, dim)."""
        k, n, dim = self.keys.shape
        t = np.asarray(t, dtype=np.float64)
        values = trajectory.interpolate(self.track, self.keys.reshape(k, n * dim), t).reshape(-1, n, dim)
        if self.correction is not None:
            values = values + self.correction.at(t)
        return values


def track_of(curve: Curve, scene: Scene) -> Track:
    """The :class:`Track` of a curve: its keys' times and parameters, method, ends and period.

    A cyclic curve's period defaults to the number of frames in ``timing.frames``. A curve
    with ``timing_of`` carries the other curve's times, parameters and interpolation
    (the loader copied them), so the two get equal tracks and share a group.
    """
    keys = curve.keys
    method, ends, period = interpolation_of(curve, scene, scene.timing)

    def col(name: str) -> tuple[float, ...]:
        values = tuple(float(getattr(k, name)) for k in keys)
        return values if any(values) else ()

    return Track(
        times=tuple(float(k.t) for k in keys),
        method=method,
        ends=ends,
        tension=col("tension"),
        continuity=col("continuity"),
        bias=col("bias"),
        ease_in=col("ease_in"),
        ease_out=col("ease_out"),
        period=period,
    )


@dataclass(frozen=True)
class Group:
    """Curves sharing one track: ``W(t) @ keys`` gives all their CVs at once.

    Attributes
    ----------
    track : Track
    names : tuple of str
    keys : ndarray, shape (K, c)
        Stacked, flattened keys of the curves, in ``names`` order.
    offsets : tuple of int
        Column where each curve starts in ``keys`` (plus the total at the end).
    """

    track: Track
    names: tuple[str, ...]
    keys: Array
    offsets: tuple[int, ...]


@dataclass(frozen=True)
class Rig:
    """A compiled scene: every curve's basis, track and keys."""

    curves: dict[str, CurveRig]

    def timing_source(self, name: str) -> str | None:
        """The curve whose timing ``name`` takes through ``timing_of`` (followed to its end), or ``None``."""
        seen = {name}
        other = self.curves[name].source.timing_of
        while other is not None and other in self.curves and other not in seen:
            seen.add(other)
            name, other = other, self.curves[other].source.timing_of
        return name if len(seen) > 1 else None

    @cached_property
    def groups(self) -> tuple[Group, ...]:
        """Curves grouped by equal tracks, in scene order of first appearance."""
        by_track: dict[Track, list[CurveRig]] = {}
        for rig in self.curves.values():
            by_track.setdefault(rig.track, []).append(rig)
        out = []
        for track, rigs in by_track.items():
            flat = [r.keys.reshape(r.keys.shape[0], -1) for r in rigs]
            offsets = np.concatenate([[0], np.cumsum([f.shape[1] for f in flat])])
            out.append(
                Group(
                    track,
                    tuple(r.name for r in rigs),
                    np.concatenate(flat, axis=1),
                    tuple(int(o) for o in offsets),
                )
            )
        return tuple(out)

    def cvs(self, t: Array) -> dict[str, Array]:
        """CVs of every curve at times ``t``: ``{name: (m, n, dim)}``, one product per group."""
        t = np.asarray(t, dtype=np.float64)
        out: dict[str, Array] = {}
        for group in self.groups:
            values = trajectory.interpolate(group.track, group.keys, t)
            for i, name in enumerate(group.names):
                rig = self.curves[name]
                _, n, dim = rig.keys.shape
                out[name] = values[:, group.offsets[i] : group.offsets[i + 1]].reshape(-1, n, dim)
                if rig.correction is not None:
                    out[name] = out[name] + rig.correction.at(t)
        return {name: out[name] for name in self.curves}

    @property
    def corrected(self) -> bool:
        """Whether a curve carries a :class:`Correction` (``--repair``)."""
        return any(c.correction is not None for c in self.curves.values())


def compile_scene(scene: Scene) -> Rig:
    """Compile a validated scene into a :class:`Rig`."""
    curves = {}
    for name, curve in scene.curves.items():
        basis: CurveBasis = curve_basis(curve)
        keys = np.array([k.cvs for k in curve.keys], dtype=np.float64)
        curves[name] = CurveRig(name, basis, track_of(curve, scene), keys, curve)
    return Rig(curves)


def frame_numbers(timing: Timing, first: int | None = None, last: int | None = None) -> NDArray[np.int64]:
    """Output frame numbers, inclusive, optionally narrowed to ``[first, last]``."""
    lo, hi = timing.frames
    lo = lo if first is None else max(lo, first)
    hi = hi if last is None else min(hi, last)
    if hi < lo:  # e.g. --frames beyond the scene's range, however far
        return np.zeros(0, dtype=np.int64)
    return np.arange(lo, hi + 1, dtype=np.int64)


def drawing_times(timing: Timing, frames: NDArray[np.int64]) -> Array:
    """Time of the drawing shown on each frame: ``on`` > 1 holds each drawing ``on`` frames.

    ``t(f) = f0 + on · floor((f - f0) / on)`` with ``f0`` the scene's first frame.
    """
    f0 = timing.frames[0]
    return (f0 + timing.on * ((frames - f0) // timing.on)).astype(np.float64)
