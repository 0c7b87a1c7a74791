"""Least movement of keys' CVs so the linear parts hold exactly: the core of ``inbetween snap``.

For each curve (curves a part depends on first) and each of its keys, the snappable
parts whose ``a`` side is on that curve are stacked into ``A Δ = T − A X`` (``A``:
basis rows at the parts' parameters; ``T``: the targets the kinds compute from the
``b`` sides at the key's time, :meth:`~.kinds.base.Part.snap_target`) and solved for
the minimum-norm change ``Δ`` (:func:`~..geom.linmap.min_norm_correction`).

The checker asks it too, to say what ``inbetween snap`` would move when a part fails
at a key (the ``keys`` criterion's fix). New CVs are rounded to the shortest decimal
within ``quantum`` (:func:`shortest`), so the numbers written are short and snapping
a snapped scene moves nothing.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..geom.linmap import min_norm_correction
from ..timeline import Rig
from .evaluate import Evaluator
from .kinds import PairPart

Array = NDArray[np.float64]

#: Snapped CVs are rounded within one of these fractions of the scene's point
#: tolerance, the coarsest that leaves every snapped part within :data:`EXACT_FRACTION`
#: of its tolerance at the keys (``inbetween snap`` tries them in turn).
QUANTUM_FRACTIONS = (1e-4, 1e-6, 1e-8, 1e-10, 1e-12)
#: A snapped part's key residual may be this fraction of its tolerance after rounding:
#: round-off level, so the frames between keys stay within 1e-6 of the tolerance.
EXACT_FRACTION = 1e-7


@dataclass(frozen=True)
class Move:
    """CVs of one key that moved: how many, the largest move, the parts, and which CVs."""

    curve: str
    t: float
    cvs: int
    largest: float
    parts: int
    indices: tuple[int, ...] = ()


def shortest(value: float, quantum: float) -> float:
    """The float of the shortest decimal within ``quantum`` of ``value`` (``value`` when 0).

    ``shortest(457.61693590024, 1e-3) == 457.617``; its ``repr`` is that decimal.
    """
    if quantum <= 0 or not np.isfinite(value):
        return float(value)
    for digits in range(0, 18):
        r = float(f"{value:.{digits}f}")
        if abs(r - value) <= quantum:
            return r
    return float(value)


def order(names: list[str], parts: list[PairPart[Any]]) -> list[str]:
    """Curves in dependency order: a ``b`` side before the ``a`` sides that follow it."""
    deps: dict[str, set[str]] = {name: set() for name in names}
    for p in parts:
        if p.a.curve != p.b.curve:
            deps[p.a.curve].add(p.b.curve)
    done: list[str] = []
    visiting: set[str] = set()

    def visit(name: str) -> None:
        if name in done or name in visiting:
            return  # a cycle: keep scene order
        visiting.add(name)
        for d in sorted(deps[name], key=names.index):
            visit(d)
        visiting.discard(name)
        done.append(name)

    for name in names:
        visit(name)
    return done


def snappable(ev: Evaluator, parts: list[Any]) -> list[PairPart[Any]]:
    """The parts snap moves: between two points (not area or inclusion), at fixed parameters."""
    return [p for p in parts if isinstance(p, PairPart) and p.snappable(ev.rig)]


def snap_rig(
    ev: Evaluator, parts: list[PairPart[Any]], params: dict[int, Any], quantum: float = 0.0
) -> tuple[dict[str, Array], list[Move]]:
    """Snapped keys of every curve of ``ev.rig`` (``{name: (K, n, dim)}``) and what moved.

    Parameters
    ----------
    ev : Evaluator
        Of the scene as written (the inferred σ, rotations and offsets come from it).
    parts : list of PairPart
        The snappable parts (:func:`snappable`).
    params : dict
        ``id(part) → part.params(ev)``.
    quantum : float
        New CVs are rounded to the shortest decimal within this (0: exact floats).
    """
    rig = ev.rig
    plans = {id(p): p.prepare_snap(ev, params[id(p)]) for p in parts}
    keys = {name: c.keys.copy() for name, c in rig.curves.items()}
    # the rig of the keys being snapped: its curves hold the arrays updated below, so a
    # curve snapped earlier is seen by the curves that depend on it
    current = Rig({name: dataclasses.replace(c, keys=keys[name]) for name, c in rig.curves.items()})
    moves: list[Move] = []
    for name in order(list(rig.curves), parts):
        mine = [p for p in parts if p.a.curve == name]
        if not mine:
            continue
        for k, t in enumerate(rig.curves[name].track.times):
            rows, targets = [], []
            for p in mine:
                row, target = p.snap_target(plans[id(p)], current, t)
                rows.append(row)
                targets.append(target)
            x = keys[name][k]
            delta = min_norm_correction(np.array(rows), x, np.array(targets))
            delta[np.abs(delta) < 1e-12 * max(1.0, float(np.abs(x).max()))] = 0.0
            new = x + delta
            if quantum > 0:
                if np.all(np.abs(delta) <= quantum):
                    continue  # already within the rounding: snapping a snapped scene moves nothing
                new = np.vectorize(lambda v: shortest(float(v), quantum))(new)
                new[delta == 0.0] = x[delta == 0.0]
            delta = new - x
            if np.any(delta):
                keys[name][k] = new  # in place: ``current`` sees it
                norms = np.linalg.norm(delta, axis=1)
                moved = tuple(int(i) for i in np.flatnonzero(norms))
                moves.append(Move(name, t, len(moved), float(norms.max()), len(mine), moved))
    return keys, moves
