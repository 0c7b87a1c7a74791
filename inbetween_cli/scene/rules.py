"""Rules that relate fields of a valid-typed scene, each naming the exact field.

:func:`check` returns ``(path, message)`` pairs; the loader turns them into located
problems. Geometry facts (segment counts, parameter ranges) come from
:mod:`inbetween_cli.geom`, so the file format and the math cannot disagree.
"""

from __future__ import annotations

from ..geom.basis import CurveBasis
from .model import Curve, Scene

Path = tuple[str | int, ...]


def _fmt(t: float) -> str:
    return f"{t:g}"


def expected_counts(curve: Curve, count: int) -> str | None:
    """Why ``count`` CVs do not fit the curve's basis, or ``None`` when they do."""
    d = curve.spline_degree
    kind = curve.basis
    if kind == "polyline":
        need = 3 if curve.closed else 2
        return (
            None
            if count >= need
            else f"a {'closed ' if curve.closed else ''}polyline needs at least {need} control vertices, got {count}"
        )
    if kind == "bezier":
        if curve.closed:
            if count >= max(d, 2) and count % d == 0:
                return None
            return f"a closed degree-{d} Bézier needs a multiple of {d} control vertices ({d}·n), got {count}"
        if count >= d + 1 and (count - 1) % d == 0:
            return None
        return f"an open degree-{d} Bézier needs {d}·n + 1 control vertices ({d + 1}, {2 * d + 1}, {3 * d + 1}, ...), got {count}"
    if isinstance(curve.knots, list):
        return (
            None
            if count >= d + 1
            else f"a degree-{d} B-spline needs at least {d + 1} control vertices, got {count}"
        )
    need = d if curve.closed else d + 1
    if count >= need:
        return None
    return f"a {'closed ' if curve.closed else ''}degree-{d} B-spline needs at least {need} control vertices, got {count}"


def curve_basis(curve: Curve) -> CurveBasis:
    """The :class:`CurveBasis` of a checked curve."""
    knots = None
    count = len(curve.keys[0].cvs)
    d = curve.spline_degree
    if curve.basis == "bspline" and not curve.closed:
        if isinstance(curve.knots, list):
            knots = tuple(curve.knots)
        elif curve.knots == "uniform":
            knots = tuple(float(i) for i in range(count + d + 1))
    kind = "bezier" if curve.basis == "polyline" else curve.basis
    return CurveBasis(kind, d, count, curve.closed, knots)


def check_curve(name: str, curve: Curve) -> list[tuple[Path, str]]:
    """Problems of one curve: degree, knots, CV counts and sizes, key order."""
    out: list[tuple[Path, str]] = []
    here: Path = ("curves", name)
    if curve.basis == "polyline" and curve.degree not in (None, 1):
        out.append((here + ("degree",), f"a polyline has degree 1, got {curve.degree}"))
        return out
    if curve.knots is not None and (curve.basis != "bspline" or curve.closed):
        out.append((here + ("knots",), "knots apply to open B-splines only"))
    first = curve.keys[0]
    count = len(first.cvs)
    dim = len(first.cvs[0]) if first.cvs else 0
    for k, key in enumerate(curve.keys):
        kp = here + ("keys", k)
        if k and len(key.cvs) != count:
            out.append(
                (
                    kp + ("cvs",),
                    f"expected {count} control vertices as at t={_fmt(first.t)}, got {len(key.cvs)}",
                )
            )
            continue
        for i, cv in enumerate(key.cvs):
            if len(cv) not in (2, 3):
                out.append(
                    (kp + ("cvs", i), f"a control vertex is [x, y] or [x, y, z], got {len(cv)} numbers")
                )
            elif len(cv) != dim:
                out.append(
                    (
                        kp + ("cvs", i),
                        f"expected {dim} coordinates like the first control vertex, got {len(cv)}",
                    )
                )
        if k and key.t <= curve.keys[k - 1].t:
            what = "duplicates" if key.t == curve.keys[k - 1].t else "comes before"
            out.append(
                (
                    kp + ("t",),
                    f"key times must increase: t={_fmt(key.t)} {what} the previous key's t={_fmt(curve.keys[k - 1].t)}",
                )
            )
    if out:
        return out
    why = expected_counts(curve, count)
    if why:
        out.append((here + ("keys", 0, "cvs"), why))
        return out
    if isinstance(curve.knots, list):
        d = curve.spline_degree
        knots = curve.knots
        if len(knots) != count + d + 1:
            out.append(
                (
                    here + ("knots",),
                    f"expected {count + d + 1} knots (control vertices + degree + 1), got {len(knots)}",
                )
            )
        elif any(b < a for a, b in zip(knots, knots[1:], strict=False)):
            out.append((here + ("knots",), "knots must not decrease"))
        elif not knots[count] > knots[d]:
            out.append((here + ("knots",), f"the domain [knots[{d}], knots[{count}]] is empty"))
    return out


def check(scene: Scene) -> list[tuple[Path, str]]:
    """Every cross-field problem of ``scene``, in file order."""
    out: list[tuple[Path, str]] = []
    first, last = scene.timing.frames
    if last < first:
        out.append(
            (("timing", "frames"), f"empty frame range: last frame {last} is before first frame {first}")
        )
    for name, curve in scene.curves.items():
        out.extend(check_curve(name, curve))
    return out
