"""``inbetween snap``: move keys' CVs by the least amount so linear constraints hold exactly.

For each curve (curves a constraint depends on first) and each of its keys, the
linear parts whose ``a`` side is on that curve are stacked into ``A Δ = T - A X``
(``A``: basis rows at the parts' parameters; ``T``: the targets computed from the
``b`` sides at the key's time) and solved for the minimum-norm change ``Δ``
(:func:`~.geom.linmap.min_norm_correction`). Quantities inferred from the first key
(tangent scale ``σ``, angle rotation, distance offset) are taken from the scene as
written. An angle or distance whose keys are within 1 % of its restricted form gets that
form exactly (the first key's rotation and magnitude ratio, or offset, turned to
exactly ``degrees`` or stretched to exactly ``value``): it becomes a linear constraint.
Farther from it, snap only makes the value hold in each key, keeping each key's own
direction and length.

The new text is the input with only the numbers that moved replaced in place, so
comments, order and style are kept.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from math import copysign, radians
from typing import Any

import numpy as np

from .constraints.check import Checker
from .constraints.parts import Part, expand
from .geom import shapes
from .geom.linmap import min_norm_correction
from .scene.model import Scene
from .scene.source import Source
from .timeline import Rig, compile_scene, drawing_times, frame_numbers

SNAPPABLE = ("point", "derivative", "angle", "distance")


@dataclass(frozen=True)
class Move:
    """CVs of one key that moved."""

    curve: str
    t: float
    cvs: int
    largest: float
    parts: int


def _snappable(part: Part, dim: int) -> bool:
    if part.kind not in SNAPPABLE or part.a is None or part.b is None or part.moving:
        return False
    return not (part.kind == "angle" and dim != 2)


def _order(scene: Scene, parts: list[Part]) -> list[str]:
    """Curves in dependency order: a ``b`` side before the ``a`` sides that follow it."""
    deps: dict[str, set[str]] = {name: set() for name in scene.curves}
    for p in parts:
        if p.a.curve != p.b.curve:  # type: ignore[union-attr]
            deps[p.a.curve].add(p.b.curve)  # type: ignore[union-attr]
    done: list[str] = []
    visiting: set[str] = set()

    def visit(name: str) -> None:
        if name in done or name in visiting:
            return  # a cycle: keep scene order
        visiting.add(name)
        for d in sorted(deps[name], key=list(scene.curves).index):
            visit(d)
        visiting.discard(name)
        done.append(name)

    for name in scene.curves:
        visit(name)
    return done


def snap_keys(scene: Scene) -> tuple[dict[str, np.ndarray], list[Move]]:
    """Snapped keys of every curve: ``{name: (K, n, dim)}``, and what moved."""
    rig = compile_scene(scene)
    frames = frame_numbers(scene.timing)
    checker = Checker(rig, frames, drawing_times(scene.timing, frames), samples=0)
    parts = [
        p
        for spec in expand(scene)
        for p in spec.parts
        if p.a is not None and _snappable(p, rig.curves[p.a.curve].dim)  # area, inside, outside: no a side
    ]
    params = {id(p): checker.params(p) for p in parts}
    for p in parts:
        if p.kind in ("angle", "distance"):
            params[id(p)]["restricted"] = _near_restricted(checker, p, params[id(p)])
    keys = {name: c.keys.copy() for name, c in rig.curves.items()}
    # the rig of the keys being snapped: its curves hold the arrays updated below, so a
    # curve snapped earlier is seen by the curves that depend on it
    current = Rig({name: dataclasses.replace(c, keys=keys[name]) for name, c in rig.curves.items()})
    moves: list[Move] = []
    for name in _order(scene, parts):
        mine = [p for p in parts if p.a.curve == name]  # type: ignore[union-attr]
        if not mine:
            continue
        curve = rig.curves[name]
        for k, t in enumerate(curve.track.times):
            rows, targets = [], []
            for p in mine:
                row, target = _target(p, params[id(p)], current, t)
                rows.append(row)
                targets.append(target)
            x = keys[name][k]
            delta = min_norm_correction(np.array(rows), x, np.array(targets))
            delta[np.abs(delta) < 1e-12 * max(1.0, float(np.abs(x).max()))] = 0.0
            if np.any(delta):
                keys[name][k] = x + delta  # in place: ``current`` sees it
                norms = np.linalg.norm(delta, axis=1)
                moves.append(Move(name, t, int(np.count_nonzero(norms)), float(norms.max()), len(mine)))
    return keys, moves


def _target(part: Part, params: dict[str, Any], rig: Any, t: float) -> tuple[np.ndarray, np.ndarray]:
    a, b = part.a, part.b
    basis_a = rig.curves[a.curve].basis  # type: ignore[union-attr]
    basis_b = rig.curves[b.curve].basis  # type: ignore[union-attr]
    time = np.array([t])
    order = {"point": 0, "distance": 0, "angle": 1}.get(part.kind, part.order)
    row = a.rows(basis_a, time, order)[0]  # type: ignore[union-attr]
    eb = (b.rows(basis_b, time, order) @ rig.curves[b.curve].cvs(time)[0])[0]  # type: ignore[union-attr]
    if part.kind == "point":
        target = eb if part.matrix is None else np.array(part.matrix) @ eb
        if part.offset is not None:
            target = target + np.array(part.offset)
    elif part.kind == "derivative":
        target = params["sigma"] * (eb if part.matrix is None else np.array(part.matrix) @ eb)
    elif part.kind == "angle":
        if params["restricted"]:  # a' = σ Rot(±θ) b' with the first key's σ and sign
            phi = copysign(radians(float(part.degrees)), params.get("phi", 0.0) or 1.0)  # type: ignore[arg-type]
            target = params["sigma"] * (shapes.rotation(phi) @ eb)
        else:  # this key's own sign and length of a', turned to exactly θ from b'
            ea = row @ rig.curves[a.curve].cvs(time)[0]  # type: ignore[union-attr]
            turn = shapes.signed_angle(ea[None, :2], eb[None, :2])[0] or 1.0
            phi = copysign(radians(float(part.degrees)), turn)  # type: ignore[arg-type]
            length = float(np.linalg.norm(eb))
            target = (float(np.linalg.norm(ea)) / length if length else 0.0) * (shapes.rotation(phi) @ eb)
    elif params["restricted"]:  # distance, restricted form: a = b + τ
        target = eb + np.asarray(params["offset"])
    else:  # distance: along this key's own direction, at exactly the distance
        ea = row @ rig.curves[a.curve].cvs(time)[0]  # type: ignore[union-attr]
        gap = ea - eb
        length = float(np.linalg.norm(gap))
        direction = (
            gap / length if length else np.asarray(params["offset"]) / max(float(params["value"]), 1e-300)
        )
        target = eb + float(params["value"]) * direction
    return row, target


#: How close (relative) the keys must be to an angle's or distance's restricted form
#: for snap to impose that form (making the part linear, hence guaranteed); farther
#: away, snap only makes the value hold in each key.
RESTRICTED_NEAR = 1e-2


def _near_restricted(checker: Checker, part: Part, params: dict[str, Any]) -> bool:
    """Whether every key is within :data:`RESTRICTED_NEAR` of the part's restricted form."""
    keys = checker.key_index(part.curves)
    if part.kind == "angle":
        ea = checker.side(part.a, 1, keys)  # type: ignore[arg-type]
        eb = checker.side(part.b, 1, keys)  # type: ignore[arg-type]
        target = params["sigma"] * eb @ shapes.rotation(float(params.get("phi", 0.0))).T
        size = np.maximum(np.linalg.norm(ea, axis=1), 1e-300)
        return bool(np.all(np.linalg.norm(ea - target, axis=1) / size <= RESTRICTED_NEAR))
    gap = checker.side(part.a, 0, keys) - checker.side(part.b, 0, keys)  # type: ignore[arg-type]
    scale = max(float(params["value"]), float(np.linalg.norm(params["offset"])), 1e-300)
    return bool(np.all(np.linalg.norm(gap - np.asarray(params["offset"]), axis=1) / scale <= RESTRICTED_NEAR))


def rewrite(text: str, source: Source, scene: Scene, keys: dict[str, np.ndarray]) -> str:
    """The scene text with the snapped CVs; every other character is kept as written.

    Each changed number is replaced at its source span (``repr`` of the float, which
    reads back exactly), so comments, order, quoting and layout survive.

    Raises
    ------
    ValueError
        A changed value has no recorded position (cannot happen for parsed text).
    """
    source.resolve()  # JSON positions are read on first use
    edits: list[tuple[int, int, str]] = []
    for name, curve in scene.curves.items():
        for k, key in enumerate(curve.keys):
            for i, cv in enumerate(key.cvs):
                for j, value in enumerate(cv):
                    new = float(keys[name][k, i, j])
                    if new != value:
                        path = ("curves", name, "keys", k, "cvs", i, j)
                        if path not in source.spans:
                            raise ValueError(f"no position for {path}")
                        start, end = source.spans[path]
                        edits.append((start, end, repr(new)))
    out = text
    for start, end, new_text in sorted(edits, reverse=True):
        out = out[:start] + new_text + out[end:]
    return out
