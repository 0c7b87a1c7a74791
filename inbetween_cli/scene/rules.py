"""Rules that relate fields of a valid-typed scene, each naming the exact field.

:func:`check` returns ``(path, message)`` pairs; the loader turns them into located
problems. Geometry facts (segment counts, parameter ranges) come from
:mod:`inbetween_cli.geom`, so the file format and the math cannot disagree.
"""

from __future__ import annotations

import difflib
from types import SimpleNamespace
from typing import Any

from ..geom.basis import CurveBasis
from .model import TIMING_FIELDS, Curve, CurveRange, CurveRef, Scene, SegmentParam

# names, indices, and the key times (floats) of a moving parameter
Path = tuple[str | int | float, ...]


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
    dim = _usual_dimension(curve)
    for k, key in enumerate(curve.keys):
        kp = here + ("keys", k)
        if k and len(key.cvs) != count and curve.correspond == "refine":
            why = expected_counts(curve, len(key.cvs))
            if why:
                out.append((kp + ("cvs",), why))
                continue
        elif k and len(key.cvs) != count:
            out.append(
                (
                    kp + ("cvs",),
                    f"expected {count} control vertices as at t={_fmt(first.t)}, got {len(key.cvs)}; "
                    "or set `correspond: refine` on the curve to refine keys with fewer segments exactly",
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
                        f"expected {dim} coordinates like the curve's other control vertices, got {len(cv)}",
                    )
                )
        if k and key.t <= curve.keys[k - 1].t and curve.timing_of is None:  # else the other curve's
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


def _usual_dimension(curve: Curve) -> int:
    """The number of coordinates most of the curve's CVs have (2 or 3; ties: the first CV's).

    One CV of the wrong size is then the one reported, not every CV that differs from it.
    """
    counts = {2: 0, 3: 0}
    for key in curve.keys:
        for cv in key.cvs:
            if len(cv) in counts:
                counts[len(cv)] += 1
    first = curve.keys[0].cvs[0] if curve.keys[0].cvs else []
    if counts[2] == counts[3]:
        return len(first)
    return 2 if counts[2] > counts[3] else 3


def resolve_param(at: Any, segments: int) -> tuple[int, float]:
    """``at`` (number, ``start``, ``end`` or :class:`SegmentParam`) → ``(segment, local)``.

    A number ``u`` in ``[0, S]`` is segment ``min(floor(u), S - 1)``; ``start`` is
    ``(0, 0)``; ``end`` is ``(S - 1, 1)``.

    Raises
    ------
    ValueError
        The parameter lies outside the curve.
    """
    if at == "start":
        return 0, 0.0
    if at == "end":
        return segments - 1, 1.0
    if isinstance(at, SegmentParam):
        if at.segment >= segments:
            raise ValueError(f"segment {at.segment} does not exist: the curve has segments 0..{segments - 1}")
        return at.segment, float(at.u)
    u = float(at)
    if not 0.0 <= u <= segments:
        raise ValueError(f"parameter {u:g} is outside the curve's range [0, {segments}]")
    seg = min(int(u), segments - 1)
    return seg, u - seg


def _check_name(scene: Scene, name: str, path: Path) -> list[tuple[Path, str]]:
    if name in scene.curves:
        return []
    close = difflib.get_close_matches(name, list(scene.curves), n=1, cutoff=0.5)
    hint = f"did you mean {close[0]!r}?" if close else "curves are " + ", ".join(scene.curves)
    return [(path, f"unknown curve {name!r}; {hint}")]


def _check_range(scene: Scene, ref: CurveRange, path: Path) -> list[tuple[Path, str]]:
    """A range's ends inside its curve's parameter domain, and different."""
    segments = curve_basis(scene.curves[ref.curve]).segments
    ends = []
    for field, at in (("from", ref.from_), ("to", ref.to)):
        try:
            ends.append(sum(resolve_param(at, segments)))
        except ValueError as err:
            return [(path + (field,), str(err))]
    if ends[0] == ends[1]:
        why = f"an empty range: from and to are both parameter {ends[0]:g}; give two different parameters"
        return [(path + ("to",), why)]
    return []


def _check_ref(scene: Scene, ref: CurveRef | CurveRange, path: Path) -> list[tuple[Path, str]]:
    bad = _check_name(scene, ref.curve, path + ("curve",))
    if not bad and isinstance(ref, CurveRange):  # a stretch (coincide's a and b)
        return _check_range(scene, ref, path)
    if bad or not hasattr(ref, "at"):  # a whole curve (contact's a and b) has no parameter
        return bad
    segments = curve_basis(scene.curves[ref.curve]).segments
    if isinstance(ref.at, dict) and not ref.at:
        return [(path + ("at",), "a moving parameter needs at least one {time: parameter} entry")]
    params = list(ref.at.items()) if isinstance(ref.at, dict) else [(None, ref.at)]
    for time, at in params:
        try:
            resolve_param(at, segments)
        except ValueError as err:
            where = path + ("at",) if time is None else path + ("at", time)
            return [(where, str(err))]
    return []


def _dim(scene: Scene, name: str) -> int:
    return len(scene.curves[name].keys[0].cvs[0])


def _check_transform(transform: Any, dim: int, here: Path) -> list[tuple[Path, str]]:
    out: list[tuple[Path, str]] = []
    if transform.translate is not None and len(transform.translate) != dim:
        out.append(
            (
                here + ("translate",),
                f"expected {dim} numbers for a {dim}D curve, got {len(transform.translate)}",
            )
        )
    if transform.matrix is not None:
        m = transform.matrix
        size = dim + 1
        if len(m) != size or any(len(row) != size for row in m):
            out.append(
                (here + ("matrix",), f"expected a {size}×{size} homogeneous matrix for a {dim}D curve")
            )
        elif any(v != (1.0 if j == dim else 0.0) for j, v in enumerate(m[dim])):
            out.append(
                (here + ("matrix",), f"the last row of a homogeneous matrix must be {[0] * dim + [1]}")
            )
        elif transform.translate is not None or transform.rotate or transform.scale != 1.0:
            out.append((here, "give either matrix or scale/rotate/translate, not both"))
    return out


def check_constraint(scene: Scene, index: int, c: Any) -> list[tuple[Path, str]]:
    """Problems of constraint ``index``: unknown curves, parameters, closure, sizes."""
    here: Path = ("constraints", index)
    out: list[tuple[Path, str]] = []
    for field in ("a", "b"):
        ref = getattr(c, field, None)
        if ref is not None:
            out += _check_ref(scene, ref, here + (field,))
    for field in ("curve", "of", "joiner", "on"):
        name = getattr(c, field, None)
        if isinstance(name, str):
            out += _check_name(scene, name, here + (field,))
    if out:
        return out
    if c.kind in ("area", "inside", "outside"):
        target, field = (c.curve, "curve") if c.kind == "area" else (c.of, "of")
        if not scene.curves[target].closed:
            out.append((here + (field,), f"{c.kind} needs a closed curve; {target!r} is open"))
    if c.kind == "two-point-loop":
        segments = curve_basis(scene.curves[c.on]).segments
        for i, at in enumerate(c.at):
            try:
                resolve_param(at, segments)
            except ValueError as err:
                out.append((here + ("at", i), str(err)))
    names = [r.curve for r in (getattr(c, "a", None), getattr(c, "b", None)) if r is not None]
    names += [getattr(c, f) for f in ("joiner", "on", "curve", "of") if isinstance(getattr(c, f, None), str)]
    dims = {n: _dim(scene, n) for n in names}
    if len(set(dims.values())) > 1:
        listed = ", ".join(f"{n} is {d}D" for n, d in dims.items())
        out.append((here, f"curves of different dimensions cannot be related: {listed}"))
    transform = getattr(c, "transform", None)
    if transform is not None and not out:
        out += _check_transform(transform, dims[c.a.curve], here + ("transform",))
    return out


#: Natural interpolation through keys whose neighbouring intervals differ by more than
#: this factor is refused: the spline's amplification (its Lebesgue constant, the
#: condition number of the interpolation) is about half this ratio, so a key moved by
#: one unit would move some inbetween by half a million units or more.
MAX_INTERVAL_RATIO = 1e6
#: Natural interpolation solves a dense keys × keys system; more keys than this in one
#: natural curve would take gigabytes.
MAX_NATURAL_KEYS = 2000


def check_natural(scene: Scene, name: str, curve: Curve) -> list[tuple[Path, str]]:
    """Keys of a ``natural`` curve: not too many, and not so close that the spline is ill-conditioned."""
    if (
        (curve.interpolation.method or scene.interpolation.method) != "natural"
        or len(curve.keys) < 3
        or curve.timing_of is not None  # the other curve's keys, checked there
    ):
        return []
    here: Path = ("curves", name, "keys")
    if len(curve.keys) > MAX_NATURAL_KEYS:
        return [
            (
                here,
                f"natural interpolation of {len(curve.keys):,} keys solves a {len(curve.keys):,}-square system; "
                f"at most {MAX_NATURAL_KEYS:,} keys per natural curve (or use tcb)",
            )
        ]
    times = [float(k.t) for k in curve.keys]
    steps = [b - a for a, b in zip(times, times[1:], strict=False)]
    ratios = [max(a, b) / min(a, b) for a, b in zip(steps, steps[1:], strict=False)]
    worst = max(range(len(ratios)), key=ratios.__getitem__)
    if ratios[worst] <= MAX_INTERVAL_RATIO:
        return []
    k = worst + 1 if steps[worst] < steps[worst + 1] else worst + 2  # the key ending the short interval
    short = min(steps[worst], steps[worst + 1])
    return [
        (
            here + (k, "t"),
            f"t={times[k]:.15g} is only {short:.3g} frames from the key at t={times[k - 1]:.15g}, "
            f"{ratios[worst]:.3g} times shorter than the interval next to it: natural interpolation through keys "
            f"this close is ill-conditioned (a key moved by one unit moves an inbetween by about "
            f"{ratios[worst] / 2:.3g} units); move the keys apart or use another method, e.g. tcb",
        )
    ]


def interpolation_of(curve: Curve, scene: Any, timing: Any) -> tuple[str, str, float | None]:
    """The method, ends and period in effect for ``curve``.

    ``scene`` needs ``interpolation``; ``timing`` (or ``None`` when unknown) gives the
    default period of a cyclic curve: the number of frames in ``timing.frames``. The
    period is ``None`` unless the ends are cyclic.
    """
    method = curve.interpolation.method or scene.interpolation.method
    ends = curve.interpolation.ends or scene.interpolation.ends
    if ends != "cyclic":
        return method, ends, None
    period = curve.interpolation.period or scene.interpolation.period
    if period is None and timing is not None:
        period = float(timing.frames[1] - timing.frames[0] + 1)
    return method, ends, None if period is None else float(period)


def check_cyclic(scene: Any, timing: Any) -> list[tuple[Path, str]]:
    """Periods where they apply, and every cyclic curve's keys within one cycle."""
    out: list[tuple[Path, str]] = []
    inherits = False
    for name, curve in scene.curves.items():
        here: Path = ("curves", name)
        _, ends, period = interpolation_of(curve, scene, timing)
        if curve.timing_of is not None:  # the other curve's keys and interpolation, checked there
            continue
        if ends != "cyclic":
            if curve.interpolation.period is not None:
                out.append(
                    (
                        here + ("interpolation", "period"),
                        f"a period applies to ends: cyclic only; {name} has {ends} ends",
                    )
                )
            continue
        inherits = inherits or curve.interpolation.period is None
        first, last = curve.keys[0].t, curve.keys[-1].t
        if period is None or len(curve.keys) < 2 or last - first < period:
            continue
        if curve.interpolation.period is not None:
            given = f"interpolation.period of {name}"
        elif scene.interpolation.period is not None:
            given = "the scene's interpolation.period"
        else:
            f0, f1 = timing.frames
            given = f"timing.frames {f0}..{f1}, the default period"
        out.append(
            (
                here + ("keys", len(curve.keys) - 1, "t"),
                f"{name} loops (ends: cyclic) every {period:g} frames ({given}), so its keys must lie "
                f"within one cycle, before t={first + period:g}, where its first key (t={first:g}) comes "
                f"round again; this key is at t={last:g}: remove it if it repeats the first drawing, "
                "or set a longer interpolation.period",
            )
        )
    if scene.interpolation.period is not None and not inherits:
        out.append(
            (
                ("interpolation", "period"),
                "a period applies to ends: cyclic only, and no curve that takes the scene's period "
                "has cyclic ends",
            )
        )
    return out


def resolve_timing(curves: Any) -> tuple[Any, list[tuple[Path, str]], dict[str, bool]]:
    """Give the keys of every curve with ``timing_of`` the other curve's timing, in raw data.

    A curve ``a`` with ``timing_of: b`` takes ``b``'s key times, tension, continuity,
    bias and ease (:data:`~.model.TIMING_FIELDS`, key by key in order) and its
    ``interpolation``; chains (``a`` → ``b`` → ``c``) take the timing of their last
    curve. This runs on the parsed file, before validation, so the validated model of
    ``a`` carries the times and parameters like any curve.

    Parameters
    ----------
    curves : Any
        The file's ``curves`` mapping as parsed (left as it is when not a mapping).

    Returns
    -------
    curves : Any
        A new mapping with the timing copied in (the input is not changed).
    problems : list of (path, message)
        Timing fields or ``interpolation`` given on such a curve, unknown curves,
        cycles, and key counts that differ.
    claimed : dict
        ``{name: resolved}`` for every curve with a ``timing_of`` field: ``True`` when its
        keys got the other curve's timing, ``False`` when they could not.
    """
    if not isinstance(curves, dict):
        return curves, [], {}
    refs = {str(n): c["timing_of"] for n, c in curves.items() if isinstance(c, dict) and "timing_of" in c}
    if not refs:
        return curves, [], {}
    problems: list[tuple[Path, str]] = []
    claimed: dict[str, bool] = {}
    out = dict(curves)
    cycles: set[frozenset[str]] = set()
    for name, other in refs.items():
        claimed[name] = False
        here: Path = ("curves", name)
        curve = curves[name]
        if not isinstance(other, str):
            continue  # a type error, reported by validation
        if "interpolation" in curve:
            problems.append(
                (
                    here + ("interpolation",),
                    f"{name} takes its interpolation (method, ends, period) from {other} (timing_of); "
                    "remove it here",
                )
            )
        keys = curve.get("keys")
        for i, key in enumerate(keys if isinstance(keys, list) else []):
            for field in TIMING_FIELDS if isinstance(key, dict) else ():
                if field in key:
                    problems.append(
                        (
                            here + ("keys", i, field),
                            f"{name} takes its key times, tension, continuity, bias and ease from "
                            f"{other} (timing_of): its keys give cvs (and style) only; remove {field}",
                        )
                    )
        if other not in curves:
            close = difflib.get_close_matches(other, [str(n) for n in curves], n=1, cutoff=0.5)
            hint = f"did you mean {close[0]!r}? " if close else ""
            known = ", ".join(str(n) for n in curves if n != name)
            problems.append((here + ("timing_of",), f"unknown curve {other!r}; {hint}curves are {known}"))
            continue
        chain, root = [name], other
        while root in refs and root not in chain:
            chain.append(root)
            root = refs[root]
            if not isinstance(root, str) or root not in curves:
                break
        if not isinstance(root, str) or root not in curves:
            continue  # the curve further on names an unknown curve: reported there
        if root in chain:
            cycle = chain[chain.index(root) :]
            if name in cycle and frozenset(cycle) not in cycles:
                cycles.add(frozenset(cycle))
                loop = " → ".join([*cycle, root])
                problems.append(
                    (
                        here + ("timing_of",),
                        f"timing_of goes round in a cycle ({loop}): one curve must have its own timing",
                    )
                )
            continue
        source = curves[root]
        own, theirs = curve.get("keys"), source.get("keys") if isinstance(source, dict) else None
        if not isinstance(own, list) or not isinstance(theirs, list):
            continue  # reported by validation
        if len(own) != len(theirs):
            via = f" (through {', '.join(chain[1:])})" if len(chain) > 1 else ""
            problems.append(
                (
                    here + ("keys",),
                    f"{name} has {len(own)} key{'s' if len(own) != 1 else ''} but {root}, whose timing it takes"
                    f"{via}, has {len(theirs)}: give {name} one key per key of {root}, in the same order "
                    "(cvs only)",
                )
            )
            continue
        resolved = dict(curve)
        resolved.pop("interpolation", None)
        if "interpolation" in source:
            resolved["interpolation"] = source["interpolation"]
        resolved["keys"] = [
            {
                **{f: v for f, v in mine.items() if f not in TIMING_FIELDS},
                **{f: theirs_key[f] for f in TIMING_FIELDS if f in theirs_key},
            }
            if isinstance(mine, dict) and isinstance(theirs_key, dict)
            else mine
            for mine, theirs_key in zip(own, theirs, strict=True)
        ]
        out[name] = resolved
        claimed[name] = True
    return out, problems, claimed


def hidden_by_timing(path: Path, missing: bool, claimed: dict[str, bool]) -> bool:
    """Whether a validation problem at ``path`` is a consequence of ``timing_of``, not its own.

    A curve that could not take the other's timing has keys without ``t`` (the reason
    is reported); one that did carries the other curve's values, whose problems are
    reported at the other curve.
    """
    if len(path) < 3 or path[0] != "curves" or str(path[1]) not in claimed:
        return False
    copied = (len(path) >= 5 and path[2] == "keys" and path[4] in TIMING_FIELDS) or path[2] == "interpolation"
    if claimed[str(path[1])]:
        return copied
    return missing and len(path) >= 5 and path[2] == "keys" and path[4] == "t"


def _curve_names(c: Any) -> set[str]:
    names = {r.curve for r in (getattr(c, "a", None), getattr(c, "b", None)) if r is not None}
    return names | {
        getattr(c, f) for f in ("joiner", "on", "curve", "of") if isinstance(getattr(c, f, None), str)
    }


def check(scene: Scene) -> list[tuple[Path, str]]:
    """Every cross-field problem of ``scene``."""
    return check_parts(scene, scene.timing, list(enumerate(scene.constraints)))


def check_parts(
    scene: Any, timing: Any, constraints: list[tuple[int, Any]], invalid: frozenset[str] = frozenset()
) -> list[tuple[Path, str]]:
    """Cross-field problems of the parts of a scene that are valid field by field.

    ``scene`` needs ``curves`` (the valid curves) and ``interpolation``; ``timing`` may be
    ``None``; ``constraints`` are ``(index, constraint)`` pairs; ``invalid`` names curves
    that exist but did not validate. Constraints on a curve with problems (or an invalid
    one) are not checked, every other constraint is.
    """
    out: list[tuple[Path, str]] = []
    if timing is not None:
        first, last = timing.frames
        if last < first:
            out.append(
                (("timing", "frames"), f"empty frame range: last frame {last} is before first frame {first}")
            )
    bad = set(invalid)
    for name, curve in scene.curves.items():
        found = check_curve(name, curve) or check_natural(scene, name, curve)
        if found:
            bad.add(name)
            out.extend(found)
    healthy = SimpleNamespace(
        curves={n: c for n, c in scene.curves.items() if n not in bad}, interpolation=scene.interpolation
    )
    out.extend(check_cyclic(healthy, timing))
    from .surfaces import check_surfaces  # the surfaces' own rules (they use this module's)

    out.extend(check_surfaces(scene, timing, bad))
    for index, constraint in constraints:
        if not _curve_names(constraint) & bad:
            out.extend(check_constraint(scene, index, constraint))
    return out


def refine_curve(name: str, curve: Curve) -> tuple[Curve, tuple[Any, ...]]:
    """The curve with ``correspond: refine`` applied, and what was done to each key.

    Every key is refined by :func:`inbetween_cli.geom.correspond.correspond` (exact
    subdivision, so each key draws what it drew; closed curves get corresponding starts
    and directions) and gets the refined CVs; an open B-spline gets the common explicit
    knot vector. A curve without ``correspond: refine`` is returned as is, with no changes.

    Raises
    ------
    ValueError
        ``"key i: ..."`` when key ``i`` cannot be refined, or a problem of the whole curve.
    """
    if curve.correspond != "refine":
        return curve, ()
    import numpy as np

    from ..geom.correspond import correspond

    knots = curve.knots if curve.basis == "bspline" and not curve.closed else None
    result = correspond(
        [np.asarray(k.cvs, dtype=np.float64) for k in curve.keys],
        basis=curve.basis,
        degree=curve.spline_degree,
        closed=curve.closed,
        knots=knots,
    )
    keys = [
        key.model_copy(update={"cvs": cvs.tolist()}) for key, cvs in zip(curve.keys, result.keys, strict=True)
    ]
    update: dict[str, Any] = {"keys": keys}
    if result.knots is not None:
        update["knots"] = [float(v) for v in result.knots]
    return curve.model_copy(update=update), result.changes
