"""Rules of a scene's ``surfaces``: grids, degrees, key order and ties, each naming its field.

:func:`check_surfaces` returns ``(path, message)`` pairs like
:func:`inbetween_cli.scene.rules.check`; :func:`patch_bases` gives a checked
surface's two curve bases (rows along ``u``, columns along ``v``).
"""

from __future__ import annotations

from typing import Any

from ..geom.basis import CurveBasis
from .model import Curve, Patch, PatchIso, PatchPoint
from .rules import Path, _check_name, curve_basis, expected_counts, interpolation_of, resolve_param


def _direction(patch: Patch, axis: int) -> Curve:
    """A curve with the surface's basis in direction ``axis`` (0: u, 1: v), for the count rules."""
    return Curve.model_construct(
        basis=patch.basis, degree=patch.degrees[axis], closed=patch.closures[axis], knots=None, keys=[]
    )


def patch_bases(patch: Patch) -> tuple[CurveBasis, CurveBasis]:
    """``(B_u, B_v)`` of a checked surface: rows along ``u``, columns along ``v``."""
    rows = len(patch.keys[0].cvs)
    columns = len(patch.keys[0].cvs[0])
    out = []
    for axis, count in enumerate((rows, columns)):
        out.append(CurveBasis(patch.basis, patch.degrees[axis], count, patch.closures[axis], None))
    return out[0], out[1]


def iso_value(value: Any, segments: int) -> float:
    """An iso-line's parameter: a number in ``[0, S]``, ``start`` (0) or ``end`` (``S``).

    Raises
    ------
    ValueError
        Outside the range.
    """
    if value == "start":
        return 0.0
    if value == "end":
        return float(segments)
    v = float(value)
    if not 0.0 <= v <= segments:
        raise ValueError(f"parameter {v:g} is outside the surface's range [0, {segments}]")
    return v


def check_grid(name: str, patch: Patch) -> list[tuple[Path, str]]:
    """Rows × columns equal across keys, 3D CVs, counts that fit the degrees, increasing times."""
    here: Path = ("surfaces", name)
    out: list[tuple[Path, str]] = []
    first = patch.keys[0]
    rows = len(first.cvs)
    columns = len(first.cvs[0]) if first.cvs else 0
    for k, key in enumerate(patch.keys):
        kp = here + ("keys", k)
        if k and key.t <= patch.keys[k - 1].t:
            what = "duplicates" if key.t == patch.keys[k - 1].t else "comes before"
            out.append(
                (
                    kp + ("t",),
                    f"key times must increase: t={key.t:g} {what} the previous key's t={patch.keys[k - 1].t:g}",
                )
            )
        if len(key.cvs) != rows:
            out.append(
                (
                    kp + ("cvs",),
                    f"expected {rows} rows of control vertices as at t={first.t:g}, got {len(key.cvs)}",
                )
            )
            continue
        for r, row in enumerate(key.cvs):
            if len(row) != columns:
                out.append(
                    (
                        kp + ("cvs", r),
                        f"expected {columns} control vertices in every row, as in row 0 at t={first.t:g}, got {len(row)}",
                    )
                )
                continue
            for c, cv in enumerate(row):
                if len(cv) != 3:
                    out.append(
                        (
                            kp + ("cvs", r, c),
                            f"a surface's control vertex is [x, y, z], got {len(cv)} numbers",
                        )
                    )
    if out:
        return out
    for axis, (count, word) in enumerate(((rows, "rows (along u)"), (columns, "columns (along v)"))):
        why = expected_counts(_direction(patch, axis), count)
        if why:
            out.append((here + ("keys", 0, "cvs") + (() if axis == 0 else (0,)), f"{word}: {why}"))
    return out


def check_timing(scene: Any, timing: Any, name: str, patch: Patch) -> list[tuple[Path, str]]:
    """A cyclic surface's keys lie within one cycle; a period only with cyclic ends."""
    here: Path = ("surfaces", name)
    _, ends, period = interpolation_of(patch, scene, timing)  # type: ignore[arg-type]  # a Patch has a curve's timing fields
    if ends != "cyclic":
        if patch.interpolation.period is not None:
            return [
                (
                    here + ("interpolation", "period"),
                    f"a period applies to ends: cyclic only; {name} has {ends} ends",
                )
            ]
        return []
    first, last = patch.keys[0].t, patch.keys[-1].t
    if period is not None and len(patch.keys) > 1 and last - first >= period:
        return [
            (
                here + ("keys", len(patch.keys) - 1, "t"),
                f"{name} loops (ends: cyclic) every {period:g} frames, so its keys must lie within one cycle, "
                f"before t={first + period:g}; this key is at t={last:g}",
            )
        ]
    return []


def check_ties(scene: Any, name: str, patch: Patch, bad: set[str]) -> list[tuple[Path, str]]:
    """Each tie names a 3D curve, parameters inside both, and (iso) a curve in that direction's basis."""
    out: list[tuple[Path, str]] = []
    bu, bv = patch_bases(patch)
    for i, tie in enumerate(patch.constraints):
        here: Path = ("surfaces", name, "constraints", i)
        found = _check_name(scene, tie.curve, here + ("curve",))
        if found:
            out += found
            continue
        if tie.curve in bad:
            continue
        curve = scene.curves[tie.curve]
        if len(curve.keys[0].cvs[0]) != 3:
            out.append((here + ("curve",), f"a surface is tied to 3D curves only; {tie.curve!r} is 2D"))
            continue
        if isinstance(tie, PatchPoint):
            for j, (param, basis) in enumerate(zip(tie.uv, (bu, bv), strict=True)):
                try:
                    iso_value(param, basis.segments)
                except ValueError as err:
                    out.append((here + ("uv", j), str(err)))
            try:
                resolve_param(tie.at, curve_basis(curve).segments)
            except ValueError as err:
                out.append((here + ("at",), str(err)))
        elif isinstance(tie, PatchIso):
            if (tie.u is None) == (tie.v is None):
                out.append((here, "give exactly one of u (the iso-line u = value, along v) or v (along u)"))
                continue
            field, value, fixed, along = ("u", tie.u, bu, bv) if tie.u is not None else ("v", tie.v, bv, bu)
            try:
                iso_value(value, fixed.segments)
            except ValueError as err:
                out.append((here + (field,), str(err)))
            shown = value if isinstance(value, str) else f"{value:g}"
            cb = curve_basis(curve)
            want = (along.kind, along.degree, along.count, along.closed)
            got = (cb.kind, cb.degree, cb.count, cb.closed)
            if curve.basis == "polyline" or got != want or cb.knots is not None:
                out.append(
                    (
                        here + ("curve",),
                        f"the iso-line {field} = {shown} is a {'closed ' if along.closed else ''}degree-{along.degree} "
                        f"{along.kind} of {along.count} control vertices; {tie.curve!r} is a "
                        f"{'closed ' if curve.closed else ''}degree-{curve.spline_degree} {curve.basis} of {cb.count}"
                        + (" with explicit knots" if cb.knots is not None else ""),
                    )
                )
    return out


def check_surfaces(scene: Any, timing: Any, bad: set[str]) -> list[tuple[Path, str]]:
    """Every problem of the scene's surfaces (none when the scene has no ``surfaces``).

    ``bad`` names curves with problems of their own: ties to them are not checked.
    """
    out: list[tuple[Path, str]] = []
    for name, patch in getattr(scene, "surfaces", {}).items():
        found = check_grid(name, patch)
        if not found:
            found = check_timing(scene, timing, name, patch) + check_ties(scene, name, patch, bad)
        out += found
    return out
