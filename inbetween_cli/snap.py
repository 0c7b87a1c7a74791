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
comments, order and style are kept; each is the shortest decimal within a
ten-thousandth of the point tolerance (:mod:`.constraints.snapping`), so snapping a
snapped scene moves nothing. The solving is :func:`~.constraints.snapping.snap_rig`.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from .constraints.check import Checker
from .constraints.parts import expand, point_tolerance
from .constraints.snapping import EXACT_FRACTION, QUANTUM_FRACTIONS, Move, shortest, snap_rig, snappable
from .scene.model import Scene
from .scene.source import Source
from .timeline import Rig, compile_scene, drawing_times, frame_numbers

__all__ = ["Move", "rewrite", "shortest", "snap_keys"]


def _checker(rig: Rig, scene: Scene) -> Checker:
    frames = frame_numbers(scene.timing)
    return Checker(rig, frames, drawing_times(scene.timing, frames), samples=0)


def _key_residuals(rig: Rig, scene: Scene, parts: list[Any]) -> list[float]:
    """Each part's largest residual at its keys, in ``rig``."""
    ev = _checker(rig, scene)
    return [float(np.max(p.residual(ev, ev.key_index(p.curves), p.params(ev)))) for p in parts]


def snap_keys(scene: Scene, shorten: bool = True) -> tuple[dict[str, np.ndarray], list[Move]]:
    """Snapped keys of every curve: ``{name: (K, n, dim)}``, and what moved.

    With ``shorten``, new CVs are the shortest decimals within a fraction of the point
    tolerance (:func:`~.constraints.snapping.shortest`): the coarsest of
    ``QUANTUM_FRACTIONS`` that leaves every snapped part's keys within ``EXACT_FRACTION``
    of its tolerance (or as exact as unrounded snapping gets them), else exact floats.
    A key already within the rounding of its snapped CVs does not move.
    """
    rig = compile_scene(scene)
    checker = _checker(rig, scene)
    parts = snappable(checker, [p for spec in expand(scene) for p in spec.parts])
    params = {id(p): p.params(checker) for p in parts}
    exact = snap_rig(checker, parts, params)
    if not shorten or not exact[1]:
        return exact

    def rig_of(keys: dict[str, np.ndarray]) -> Rig:
        return Rig({n: dataclasses.replace(c, keys=keys[n]) for n, c in rig.curves.items()})

    before = _key_residuals(rig_of(exact[0]), scene, parts)
    for fraction in QUANTUM_FRACTIONS:
        short = snap_rig(checker, parts, params, point_tolerance(scene) * fraction)
        after = _key_residuals(rig_of(short[0]), scene, parts)
        if all(
            b <= max(a, EXACT_FRACTION * p.tolerance) for a, b, p in zip(before, after, parts, strict=True)
        ):
            return short
    return exact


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
