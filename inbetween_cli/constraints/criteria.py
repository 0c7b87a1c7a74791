"""The four association criteria (avoidance), judged for any part kind.

For every primitive part, four criteria decide whether the inbetweening theorem
(docs/theory.md; Hardock 1989, §5.6) guarantees it:

1. ``linear``: it is a linear map equality ``A x = b`` of the CVs at fixed parameters
   (the kind says, :meth:`~.kinds.base.Part.linear`); affine (``b ≠ 0``) only counts
   when every frame's weights sum to one (extension A, :func:`affine`).
2. ``keys``: it holds at every key of the curves involved, within tolerance.
3. ``conformity``: the curves involved are interpolated with the same weights
   (extension B: only the support matters, and all CVs of a curve share its track).
4. ``unique``: each involved interpolation is linear in the data (superposition on
   random data) and unique (condition number of a global system), judged by what it
   does, not by its name (extension C).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ..geom import trajectory
from ..geom.linmap import support
from . import words
from .evaluate import Evaluator

if TYPE_CHECKING:
    from .kinds.base import Part

Array = NDArray[np.float64]

#: Two curves' weights agree when they differ by less than this (weights are O(1)).
CONFORMITY_EPS = 1e-12
#: Superposition error, relative to the data, below which a method counts as linear.
LINEARITY_EPS = 1e-9
#: A global system with a larger condition number is treated as singular: solving
#: it loses more than 10 of the 16 significant digits.
MAX_CONDITION = 1e10


@dataclass(frozen=True)
class Criterion:
    """One criterion's outcome: a plain reason, the math behind it, and what to do when it fails.

    ``reason`` is the plain statement an animator reads (curves, keys, px, degrees);
    ``detail`` the math on a line of its own (the formula or linear map, the support
    CVs, the citation of docs/theory.md), or ``None``; ``fix`` is ``None`` when the
    criterion holds.
    """

    ok: bool
    reason: str
    fix: str | None = None
    detail: str | None = None


def linear(ev: Evaluator, part: Part[Any], params: Any) -> Criterion:
    """Criterion 1: a moving parameter is no fixed map; else the kind decides."""
    if part.moving:
        where = next(w for w, _ in part.sides if w.moving is not None)
        return Criterion(
            False,
            words.moving_parameter(where.curve, where.text),
            words.FIX_MOVING,
            detail=words.moving_detail(where.curve),
        )
    return part.linear(ev, params)


def affine(ev: Evaluator, part: Part[Any], text: str, detail: str | None = None) -> Criterion:
    """Criterion 1 for an affine map ``A x = b``, ``b ≠ 0`` (extension A).

    It is kept by interpolation only if every frame's weights sum to one,
    ``Σ_λ α_λ(t) = 1``, for every curve involved: measured, not assumed. ``text`` is
    the plain statement of the map, ``detail`` its math (or ``None``).
    """
    worst, name = 0.0, ""
    for n in part.curves:
        w = ev.tracks.weights(ev.rig.curves[n].track)
        dev = float(np.max(np.abs(w.sum(axis=1) - 1.0))) if w.size else 0.0
        if dev > worst or not name:
            worst, name = dev, n
    if worst <= CONFORMITY_EPS:
        return Criterion(True, words.weights_sum(text, worst), detail=words.weights_sum_detail(detail, worst))
    track = ev.rig.curves[name].track
    return Criterion(
        False,
        words.weights_do_not_sum(text, name, worst),
        words.fix_weights(name, track.method),
        detail=words.weights_do_not_sum_detail(detail, name, worst),
    )


def keys(ev: Evaluator, part: Part[Any], params: Any) -> tuple[Criterion, float, float]:
    """Criterion 2, with the worst key's time and residual (the earliest among equals)."""
    idx = ev.key_index(part.curves)
    key_res = part.residual(ev, idx, params)
    kw = int(np.argmax(key_res))
    t_key = float(ev.times[idx][kw])
    detail = words.keys_detail(t_key, key_res[kw], part.unit, part.tolerance)
    if bool(key_res[kw] <= part.tolerance):
        c = Criterion(True, words.keys_hold(part.curves, t_key, key_res[kw], part.unit), detail=detail)
    else:
        note = part.key_note(ev, idx[kw : kw + 1], params)
        reason = words.keys_fail(t_key, key_res[kw], part.unit, part.tolerance) + note
        # the fix names what `inbetween snap` moves; the checker fills it in (check.py)
        fix = words.fix_keys_unsnappable(part.curves, t_key, part.kind)
        c = Criterion(False, reason, fix, detail=detail)
    return c, t_key, float(key_res[kw])


def conformity(ev: Evaluator, part: Part[Any]) -> Criterion:
    """Criterion 3: equal weights for the curves involved.

    A curve with one key does not move. With ``x_S`` constant and the moving side's
    weights summing to one, ``A_R x_R(t) = Σ α_λ A_R x_R,λ = Σ α_λ (b − A_S x_S) =
    b − A_S x_S``: conformal with any such track (extension A).
    """
    names = part.curves
    if len(names) == 1:
        return Criterion(True, words.one_curve(names[0]), detail=words.ONE_CURVE_DETAIL)
    static = [n for n in names if len(ev.rig.curves[n].track.times) == 1]
    moving = [n for n in names if n not in static]
    note, note_detail = "", ""
    if static:
        if not moving:
            return Criterion(True, words.none_moves(names))
        for n in moving:
            dev = float(np.max(np.abs(ev.tracks.weights(ev.rig.curves[n].track).sum(axis=1) - 1.0)))
            if dev > CONFORMITY_EPS:
                track = ev.rig.curves[n].track
                return Criterion(
                    False,
                    words.static_but_unsummed(static[0], n, dev),
                    words.fix_weights(n, track.method),
                    detail=words.static_but_unsummed_detail(n, dev),
                )
        note, note_detail = words.static_note(static, moving), words.static_note_detail(moving)
        if len(moving) == 1:
            return Criterion(True, words.static_conformal(note), detail=note_detail)
        names = tuple(moving)
    tracks = [ev.rig.curves[n].track for n in names]
    union = sorted({t for tr in tracks for t in tr.times})
    expanded = []
    for tr in tracks:
        w = ev.tracks.weights(tr)
        full = np.zeros((w.shape[0], len(union)))
        full[:, [union.index(t) for t in tr.times]] = w
        expanded.append(full)
    diff = max(float(np.max(np.abs(e - expanded[0]))) for e in expanded[1:])
    sup = _support_text(ev, part)
    if diff <= CONFORMITY_EPS:
        sources = {n: ev.rig.timing_source(n) for n in names}  # timing_of: equal by construction
        return Criterion(
            True,
            words.same_weights(names, sup, note, sources),
            detail=words.same_weights_detail(sup, note_detail),
        )
    reasons, fixes = [], []
    for other in names[1:]:
        ta, tb = ev.rig.curves[names[0]].track, ev.rig.curves[other].track
        reasons += words.track_differences(names[0], ta, other, tb)
        fixes += words.conformity_fixes(names[0], ta, other, tb, ev.tracks.superposition_error)
    fix = "; ".join(fixes) or words.FIX_SAME_TRACK
    return Criterion(
        False,
        words.different_weights(reasons, diff, sup),
        fix,
        detail=words.different_weights_detail(diff, sup),
    )


def _support_text(ev: Evaluator, part: Part[Any]) -> str:
    """The CVs each side's basis row touches at the first key (``nose CVs 9, 10, 11``)."""
    out = []
    for w, order in part.sides:
        basis = ev.rig.curves[w.curve].basis
        t0 = np.array([ev.rig.curves[w.curve].track.times[0]])
        idx = support(w.rows(basis, t0, order)[0])
        out.append(f"{w.curve} CVs {', '.join(str(i) for i in idx)}")
    if not out:
        return ", ".join(f"all CVs of {n}" for n in part.curves)
    return "; ".join(out)


def linearity(ev: Evaluator, name: str) -> Criterion:
    """Criterion 4 for one curve's track: superposition, then the condition number."""
    track = ev.rig.curves[name].track
    error = ev.tracks.superposition_error(track)  # computed once per track
    if not np.isfinite(error) or error > LINEARITY_EPS:
        return Criterion(
            False,
            words.not_superposable(name, track.method, error),
            words.fix_nonlinear(track.method),
            detail=words.not_superposable_detail(error, track.method),
        )
    cond = trajectory.condition_number(track)
    if cond > MAX_CONDITION:
        return Criterion(
            False,
            words.ill_conditioned(name, track.method, cond, MAX_CONDITION),
            words.fix_ill_conditioned(name),
            detail=words.ill_conditioned_detail(cond, MAX_CONDITION),
        )
    shown = cond if track.method == "natural" else None
    return Criterion(
        True,
        words.linear_and_unique(name, track.method, error, shown),
        detail=words.linear_and_unique_detail(name, error, shown),
    )


def unique(ev: Evaluator, part: Part[Any]) -> Criterion:
    """Criterion 4 for every curve involved: the first failure, or every curve's reason."""
    each = [linearity(ev, n) for n in part.curves]
    bad = [c for c in each if not c.ok]
    if bad:
        return bad[0]
    by_method: dict[str, list[str]] = {}
    for n in part.curves:
        by_method.setdefault(ev.rig.curves[n].track.method, []).append(n)
    reason = "; ".join(words.linear_and_unique_all(ns, m) for m, ns in by_method.items())
    return Criterion(True, reason, detail="; ".join(c.detail or "" for c in each))
