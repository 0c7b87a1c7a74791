"""``inbetween surfaces``: a scene's animated surfaces as one mesh file per frame, measured.

For every output frame (``timing.frames``, drawn on ``timing.on``) every surface's
CVs are interpolated (:func:`.animated.animate_all`: one product per track), sampled
as a mesh (:func:`.animated.mesh`) and measured (:mod:`.measure`); every tie to a
curve is judged by the four criteria (:mod:`.ties`). :func:`build` returns the files'
bytes and the summary; writing them is the caller's.

Files
-----
``frame_NNNN.obj`` (or ``.glb``, ``.stl``): every surface at that frame, one object,
mesh and node per surface, named after it. With a preview, ``frame_NNNN.png``: the
frame's surfaces shaded, in the style's colours. ``surfaces.json``: per surface its grid,
per frame its area (with the quadrature's error estimate) and, when it encloses one,
its volume, with the volume's exact least and largest value over the frames' span
(between frames too, ``volume_range``); and every tie's criteria, verdict and
largest residual. Floats are
written with ``repr`` (shortest round-trip), keys in a fixed order: the same scene
gives the same bytes.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import InbetweenError
from ..scene.load import LoadedScene
from ..timeline import compile_scene, drawing_times, frame_numbers
from . import measure, mesh
from . import preview as shaded
from .animated import PatchMesh, animate_all, compile_surfaces, default_counts
from .animated import mesh as sample_mesh
from .ties import TieResult, check_tie

Array = NDArray[np.float64]

#: Largest number of vertices of one surface's mesh at one frame.
MAX_VERTICES = 4_000_000

#: Summary file written next to the frames.
SUMMARY = "surfaces.json"


def frame_name(number: int, suffix: str) -> str:
    """``frame_0007.obj``; negative frames are ``frame_-0007.obj`` (as the render's frames)."""
    return f"frame_{number:04d}{suffix}" if number >= 0 else f"frame_-{-number:04d}{suffix}"


@dataclass(frozen=True)
class Measures:
    """One surface's measures on every output frame.

    Attributes
    ----------
    area, area_error : ndarray, shape (m,)
    volume : ndarray, shape (m,), or None
        When the surface encloses a volume (:func:`.measure.encloses`).
    volume_range : (float, float, float, float), or None
        Least volume and its time, largest and its time, exact over the span of the
        frames' times, between frames too (:func:`.measure.volume_range`).
    """

    area: Array
    area_error: Array
    volume: Array | None
    volume_range: tuple[float, float, float, float] | None = None


@dataclass(frozen=True)
class Result:
    """What ``inbetween surfaces`` writes.

    Attributes
    ----------
    frames : ndarray of int, shape (m,)
    files : dict of str to bytes
        File name (in the output folder) → bytes, frames first, then :data:`SUMMARY`.
    measures : dict of str to Measures
    ties : list of TieResult
    grids : dict of str to (int, int)
        ``(N_u, N_v)`` per surface.
    """

    frames: NDArray[np.int64]
    files: dict[str, bytes]
    measures: dict[str, Measures]
    ties: list[TieResult]
    grids: dict[str, tuple[int, int]]


def check_ties(loaded: LoadedScene, times: Array) -> list[TieResult]:
    """Every surface's ties judged on ``times``, in scene order."""
    from ..constraints.parts import point_tolerance

    scene = loaded.scene
    rigs = compile_surfaces(scene)
    curves = compile_scene(scene).curves
    tol = point_tolerance(scene)
    out = []
    for rig in rigs.values():
        for i, tie in enumerate(rig.source.constraints):
            out.append(check_tie(i, rig, curves[tie.curve], tie, times, tol))
    return out


def build(
    loaded: LoadedScene,
    suffix: str,
    samples: int | None = None,
    first: int | None = None,
    last: int | None = None,
    preview: tuple[float, float] | None = None,
) -> Result:
    """Meshes, measures and ties of every surface on every output frame.

    Parameters
    ----------
    loaded : LoadedScene
    suffix : str
        One of :data:`.mesh.FORMATS`.
    samples : int, optional
        Mesh samples per segment in both directions (plus one where open); default
        :data:`.animated.PER_SEGMENT`.
    first, last : int, optional
        Narrow the frames (``--frames``).
    preview : (float, float), optional
        Azimuth and elevation: also draw every frame as a shaded ``frame_NNNN.png``
        (:func:`.preview.picture`), all frames in one view fitted to every CV of every
        selected frame (the surfaces lie in their CVs' convex hull).

    Raises
    ------
    InbetweenError
        The scene has no surfaces, no frame is selected, or a mesh is too large.
    """
    scene = loaded.scene
    if not scene.surfaces:
        raise InbetweenError(f"{loaded.path}: the scene has no surfaces (see the `surfaces` field)")
    frames = frame_numbers(scene.timing, first, last)
    if frames.size == 0:
        raise InbetweenError("no frame selected: --frames lies outside the scene's timing.frames")
    times = drawing_times(scene.timing, frames)
    rigs = compile_surfaces(scene)
    grids: dict[str, tuple[int, int]] = {}
    for name, rig in rigs.items():
        if samples is None:
            nu, nv = default_counts(rig.basis)
        else:
            nu, nv = (samples * b.segments + (0 if b.closed else 1) for b in (rig.basis.u, rig.basis.v))
        if nu * nv > MAX_VERTICES:
            raise InbetweenError(
                f"surface {name}: {nu} × {nv} = {nu * nv:,} vertices is more than the {MAX_VERTICES:,} allowed"
            )
        grids[name] = (nu, nv)
    cvs = animate_all(rigs, times)
    files: dict[str, bytes] = {}
    areas = {n: np.zeros(frames.size) for n in rigs}
    errors = {n: np.zeros(frames.size) for n in rigs}
    closed = {n: measure.encloses(r.basis, r.keys) for n, r in rigs.items()}
    volumes = {n: np.zeros(frames.size) for n in rigs if closed[n]}
    colors = {n: _rgba(r.source.style.color) for n, r in rigs.items()}
    fit = np.concatenate([c.reshape(-1, 3) for c in cvs.values()])
    pictures: dict[str, bytes] = {}
    for j, number in enumerate(frames.tolist()):
        meshes: list[PatchMesh] = []
        for name, rig in rigs.items():
            grid = cvs[name][j]
            meshes.append(sample_mesh(name, rig.basis, grid, *grids[name], colors[name]))
            areas[name][j], errors[name][j] = measure.area(rig.basis, grid)
            if closed[name]:
                volumes[name][j] = abs(measure.signed_volume(rig.basis, grid))
        header = f"# inbetween surfaces: frame {number} (t={times[j]:g}), S(u, v) on a grid, v outer, u inner"
        files[frame_name(number, suffix)] = mesh.encode(meshes, suffix, header)
        if preview is not None:
            pictures[frame_name(number, ".png")] = shaded.picture(
                meshes, azimuth=preview[0], elevation=preview[1], fit=fit
            )
    files.update(pictures)
    ranges = {
        n: measure.volume_range(r.basis, r.track, r.keys, float(times[0]), float(times[-1]), times)
        for n, r in rigs.items()
        if closed[n]
    }
    measures = {n: Measures(areas[n], errors[n], volumes.get(n), ranges.get(n)) for n in rigs}
    ties = check_ties(loaded, times)
    files[SUMMARY] = summary_bytes(frames, times, measures, ties, grids)
    return Result(frames, files, measures, ties, grids)


def _rgba(color: str | None) -> tuple[int, int, int, int] | None:
    from ..scene.colors import parse_color

    return None if color is None else parse_color(color)


def summary_bytes(
    frames: NDArray[np.int64],
    times: Array,
    measures: dict[str, Measures],
    ties: list[TieResult],
    grids: dict[str, tuple[int, int]],
) -> bytes:
    """``surfaces.json``: measures per frame and the ties' verdicts (see the module's notes)."""
    surfaces: dict[str, Any] = {}
    for name, m in measures.items():
        rows = []
        for j, number in enumerate(frames.tolist()):
            row: dict[str, Any] = {"frame": number, "t": float(times[j]), "area": float(m.area[j])}
            row["area_error"] = float(m.area_error[j])
            if m.volume is not None:
                row["volume"] = float(m.volume[j])
            rows.append(row)
        exact = None
        if m.volume_range is not None:
            low, low_t, high, high_t = m.volume_range
            exact = {"min": low, "min_t": low_t, "max": high, "max_t": high_t}
        surfaces[name] = {
            "grid": list(grids[name]),
            "encloses_volume": m.volume is not None,
            "volume_range": exact,
            "measured": "area and volume are not linear maps of the CVs: measured on every frame, never guaranteed",
            "frames": rows,
        }
    data = {
        "surfaces": surfaces,
        "constraints": [
            {
                "name": r.name,
                "surface": r.surface,
                "curve": r.curve,
                "map": r.text,
                "verdict": r.verdict,
                "max_residual": r.max_residual,
                "tolerance": r.tolerance,
                "worst_t": r.worst_time,
                "criteria": {
                    k: {"ok": c.ok, "reason": c.reason, "fix": c.fix} for k, c in r.criteria.items()
                },
            }
            for r in ties
        ],
    }
    return (json.dumps(data, indent=2, ensure_ascii=False) + "\n").encode("utf-8")
