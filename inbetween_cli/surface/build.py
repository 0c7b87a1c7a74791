"""A scene's curves to swept surfaces: selection, defaults and located errors."""

from __future__ import annotations

from ..errors import InbetweenError, Problem, SceneError
from ..scene.load import LoadedScene
from ..timeline import compile_scene
from .sweep import Surface, sweep

#: Default ``N`` per segment (plus one on an open curve, so every joint is on the grid).
U_PER_SEGMENT = 16

#: Largest number of vertices of one surface.
MAX_VERTICES = 4_000_000


def default_u_count(segments: int, closed: bool) -> int:
    """``16 S`` on a closed curve, ``16 S + 1`` on an open one."""
    return U_PER_SEGMENT * segments + (0 if closed else 1)


def default_t_count(first: float, last: float) -> int:
    """One row per frame of the keys' span, at least 2: ``⌈last - first⌉ + 1``."""
    return max(2, int(-(-(last - first) // 1)) + 1)


def surfaces(
    loaded: LoadedScene, names: list[str] | None, u_count: int | None, t_count: int | None
) -> list[Surface]:
    """Sweep the selected curves of a loaded scene, in scene order.

    Parameters
    ----------
    loaded : LoadedScene
    names : list of str, optional
        Curves to sweep (each once, in the order given); by default every curve with
        at least two keys.
    u_count, t_count : int, optional
        ``N`` and ``M``; by default :func:`default_u_count` and :func:`default_t_count`
        per curve.

    Raises
    ------
    InbetweenError
        An unknown curve name, nothing to sweep, or a grid over :data:`MAX_VERTICES`.
    SceneError
        A selected curve with one key, a closed curve with ``N < 3``, or an open
        B-spline with gaps; located at the curve.
    """
    scene = loaded.scene
    rig = compile_scene(scene)
    if names is None:
        chosen = [n for n, c in scene.curves.items() if len(c.keys) >= 2]
        if not chosen:
            raise InbetweenError("no curve has two keys or more: nothing to sweep")
    else:
        unknown = [n for n in names if n not in scene.curves]
        if unknown:
            known = ", ".join(scene.curves)
            raise InbetweenError(f"--curves: no curve named {', '.join(unknown)} (the scene has {known})")
        chosen = list(dict.fromkeys(names))
    problems = []
    for name in chosen:
        curve, basis = scene.curves[name], rig.curves[name].basis
        where = loaded.source.locate(("curves", name), key=True)
        if len(curve.keys) < 2:
            problems.append(
                Problem(loaded.path, *where, f"curves.{name}.keys", "a sweep needs two keys or more, got 1")
            )
        elif basis.gaps:
            problems.append(
                Problem(
                    loaded.path,
                    *where,
                    f"curves.{name}.knots",
                    "a curve with gaps (a knot of multiplicity above the degree) cannot be swept into one surface",
                )
            )
        elif basis.closed and u_count is not None and u_count < 3:
            problems.append(
                Problem(
                    loaded.path,
                    *where,
                    f"curves.{name}",
                    f"a closed curve needs --u-samples of 3 or more, got {u_count}",
                )
            )
    if problems:
        raise SceneError(problems)
    out = []
    for name in chosen:
        c = rig.curves[name]
        n = u_count if u_count is not None else default_u_count(c.basis.segments, c.basis.closed)
        m = t_count if t_count is not None else default_t_count(c.track.times[0], c.track.times[-1])
        if n * m > MAX_VERTICES:
            raise InbetweenError(
                f"curve {name}: {n} × {m} = {n * m:,} vertices is more than the {MAX_VERTICES:,} allowed"
            )
        out.append(sweep(name, c.basis, c.track, c.keys, n, m))
    return out
