"""``inbetween snap``: move keys' CVs by the least amount so linear constraints hold exactly.

For each curve (curves a constraint depends on first) and each of its keys, the
linear parts whose ``a`` side is on that curve are stacked into ``A Δ = T - A X``
(``A``: basis rows at the parts' parameters; ``T``: the targets computed from the
``b`` sides at the key's time) and solved for the minimum-norm change ``Δ``
(:func:`~.geom.linmap.min_norm_correction`). Each part's kind gives its row and target
(:meth:`~.constraints.kinds.base.Part.snap_target`). Quantities inferred from the first key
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
from typing import Any

import numpy as np

from .constraints.check import Checker
from .constraints.kinds import PairPart
from .constraints.parts import expand
from .geom.linmap import min_norm_correction
from .scene.model import Scene
from .scene.source import Source
from .timeline import Rig, compile_scene, drawing_times, frame_numbers


@dataclass(frozen=True)
class Move:
    """CVs of one key that moved."""

    curve: str
    t: float
    cvs: int
    largest: float
    parts: int


def _order(scene: Scene, parts: list[PairPart[Any]]) -> list[str]:
    """Curves in dependency order: a ``b`` side before the ``a`` sides that follow it."""
    deps: dict[str, set[str]] = {name: set() for name in scene.curves}
    for p in parts:
        if p.a.curve != p.b.curve:
            deps[p.a.curve].add(p.b.curve)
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
    # the kinds that snap (point, derivative, angle, distance) are between two points;
    # area, inside and outside have no a side
    parts = [p for spec in expand(scene) for p in spec.parts if isinstance(p, PairPart) and p.snappable(rig)]
    plans = {id(p): p.prepare_snap(checker, p.params(checker)) for p in parts}
    keys = {name: c.keys.copy() for name, c in rig.curves.items()}
    # the rig of the keys being snapped: its curves hold the arrays updated below, so a
    # curve snapped earlier is seen by the curves that depend on it
    current = Rig({name: dataclasses.replace(c, keys=keys[name]) for name, c in rig.curves.items()})
    moves: list[Move] = []
    for name in _order(scene, parts):
        mine = [p for p in parts if p.a.curve == name]
        if not mine:
            continue
        curve = rig.curves[name]
        for k, t in enumerate(curve.track.times):
            rows, targets = [], []
            for p in mine:
                row, target = p.snap_target(plans[id(p)], current, t)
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
